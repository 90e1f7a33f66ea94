//! `fit --batch --shard K/N`: the N shards of a batch hold each of its curves once, curve i in
//! shard i mod N + 1 (file order, then curve order), and a bad K/N is a usage error.

use assert_cmd::Command;
use predicates::prelude::*;

fn shipped(rel: &str) -> String {
    format!("{}/{rel}", env!("CARGO_MANIFEST_DIR"))
}

/// `adhfit fit --batch` of the shipped map (3 curves) and a JPK curve with a Hertz probe,
/// run in a temporary directory; `extra` appended.
fn batch(dir: &std::path::Path, extra: &[&str]) -> Command {
    let mut c = Command::cargo_bin("adhfit").unwrap();
    c.current_dir(dir)
        .args(["fit", "--batch", "--quiet", "--jobs", "2"])
        .arg(shipped(
            "data/jpk/fmt-jpk-fd_map-data-reference-points.jpk-force-map",
        ))
        .arg(shipped("data/jpk/force-save-example.jpk-force"))
        .args([
            "--radius", "5e-6", "--model", "hertz", "--free", "E", "--json",
        ])
        .args(extra);
    c
}

/// The `file` of each row the batch prints.
fn files(c: &mut Command) -> Vec<String> {
    let out = c.output().unwrap();
    // A share exits 1 if it holds a failed curve, 3 if a poor one, else 0 (the verdicts of
    // the map's curves changed with issue 24; the partition does not depend on them).
    let code = out.status.code();
    assert!(
        matches!(code, Some(0 | 1 | 3)),
        "{code:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let rows: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    (rows.as_array().unwrap().iter())
        .map(|r| r["file"].as_str().unwrap().to_string())
        .collect()
}

#[test]
fn shards_partition_the_batch_round_robin() {
    let dir = tempfile::tempdir().unwrap();
    let whole = files(&mut batch(dir.path(), &[]));
    assert_eq!(whole.len(), 4);
    for n in [2, 3] {
        let mut seen = Vec::new();
        for k in 1..=n {
            let share = files(&mut batch(dir.path(), &["--shard", &format!("{k}/{n}")]));
            let want: Vec<String> = (whole.iter().enumerate())
                .filter(|(i, _)| i % n == k - 1)
                .map(|(_, f)| f.clone())
                .collect();
            assert_eq!(share, want, "shard {k}/{n}");
            seen.extend(share);
        }
        seen.sort();
        let mut all = whole.clone();
        all.sort();
        assert_eq!(seen, all, "the {n} shards hold each curve once");
    }
}

#[test]
fn a_bad_shard_is_a_usage_error() {
    let dir = tempfile::tempdir().unwrap();
    for bad in ["0/2", "3/2", "1/0", "two/3"] {
        batch(dir.path(), &["--shard", bad])
            .assert()
            .code(2)
            .stderr(predicate::str::contains("--shard"));
    }
    Command::cargo_bin("adhfit")
        .unwrap()
        .current_dir(dir.path())
        .args(["fit", &shipped("data/curves/silica_1uN.csv")])
        .args(["--scenario", &shipped("data/scenarios/paper_silica.toml")])
        .args(["--free", "E_star", "--shard", "1/2"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--shard belongs to --batch"));
}
