//! The approach/retract split of curves recorded without segments (issue 28): at the turning
//! point of the height, where the instrument's own segments and nanite 4.2.3 split them. The
//! numbers are nanite's test_preproc.py's for spot3-0192 (2000 approach points as the file
//! gives them; 2006 after `correct_split_approach_retract`) and the Asylum notes' `Indexes`.

use std::path::Path;

use adhfit::io::{CurveFile, ReadOptions};

use crate::asylum_ibw::{set_key, with_note, SIN, U3};
use crate::common::shipped;

const SPOT3: &str = "data/jpk/fmt-jpk-fd_spot3-0192.jpk-force";

/// spot3-0192 as `adhfit convert` writes it: the spring constant and the rows (header first).
fn spot3_table(dir: &Path) -> (f64, Vec<Vec<String>>) {
    let f = CurveFile::open(&shipped(SPOT3), &ReadOptions::default()).unwrap();
    let out = dir.join("spot3.csv");
    adhfit::io::convert(&f, None, &out).unwrap();
    let k = f.meta(0).unwrap().spring_constant_n_m.unwrap();
    let text = std::fs::read_to_string(&out).unwrap();
    let rows = (text.lines().filter(|l| !l.starts_with('#')))
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    (k, rows)
}

/// The retract start of a CSV of spot3's column `from` written as column `name` with the
/// force, no segment column, the spring constant in a comment.
fn split_of(dir: &Path, k: f64, rows: &[Vec<String>], from: &str, name: &str) -> usize {
    let col = |c: &str| rows[0].iter().position(|x| x == c).unwrap();
    let (d, f) = (col(from), col("force_n"));
    let mut text = format!("# spring_constant_n_m = {k:e}\n{name},force_N\n");
    for r in &rows[1..] {
        text += &format!("{},{}\n", r[d], r[f]);
    }
    let p = dir.join(format!("{name}.csv"));
    std::fs::write(&p, text).unwrap();
    let c = CurveFile::open(&p, &ReadOptions::default())
        .unwrap()
        .curve(0)
        .unwrap();
    assert_eq!(c.h.len(), rows.len() - 1, "{name}");
    c.retract_start
}

/// spot3-0192's heights without its segments: the piezo height turns at point 2000, where
/// the file's own segments (and nanite's approach before any split) put the retract; the
/// measured height, which lags the piezo, turns at 2006, nanite's split after
/// `correct_split_approach_retract`. A tip-position column keeps the rule of before, the
/// retract after the maximum overlap (the deepest tip position, point 2008).
#[test]
fn heights_without_segments_split_where_the_instrument_and_nanite_split() {
    let dir = tempfile::tempdir().unwrap();
    let (k, rows) = spot3_table(dir.path());
    let file = CurveFile::open(&shipped(SPOT3), &ReadOptions::default()).unwrap();
    assert_eq!(file.curve(0).unwrap().retract_start, 2000);
    assert_eq!(
        split_of(dir.path(), k, &rows, "height_piezo_m", "piezo_m"),
        2000
    );
    assert_eq!(
        split_of(dir.path(), k, &rows, "height_measured_m", "height_m"),
        2006
    );
    assert_eq!(
        split_of(dir.path(), k, &rows, "tip_position_m", "tip_m"),
        2009
    );
}

/// An Asylum wave whose note lacks `Indexes` (afmformats reads every such curve as one
/// approach) splits at its piezo height's turning point: on the Hauck curve where its
/// `Indexes` split it (5058 approach points), on the silicon-nitride curve 2 points before
/// (1007 against 1009: its piezo height reaches its extreme two samples before the note's
/// last approach index); the file's metadata (`adhfit info`) shows the two segments.
#[test]
fn an_asylum_wave_without_indexes_splits_at_its_piezo_turn() {
    let dir = tempfile::tempdir().unwrap();
    for (path, want) in [(U3, 5058), (SIN, 1007)] {
        let b = std::fs::read(shipped(path)).unwrap();
        let own = CurveFile::open(&shipped(path), &ReadOptions::default()).unwrap();
        let own = own.curve(0).unwrap().retract_start;
        let bare = with_note(&b, |n| {
            set_key(&set_key(n, "Indexes", None), "Direction", None)
        });
        let p = dir.path().join("bare.ibw");
        std::fs::write(&p, &bare).unwrap();
        let f = CurveFile::open(&p, &ReadOptions::default()).unwrap();
        let c = f.curve(0).unwrap();
        assert_eq!(c.retract_start, want, "{path}");
        assert!(own.abs_diff(want) <= 2, "{path}: the note splits at {own}");
        let segments: Vec<(String, usize)> = (f.meta(0).unwrap().segments.iter())
            .map(|s| (s.name.clone(), s.points))
            .collect();
        assert_eq!(segments[0], ("approach".to_string(), want), "{path}");
        assert_eq!(segments[1].0, "retract", "{path}");
    }
}
