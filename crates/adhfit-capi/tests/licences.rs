//! The licence check of what the LAMMPS plugin links: every crate in the normal dependency
//! tree of adhfit-capi (as `cargo tree -p adhfit-capi -e normal` resolves it, with the
//! features of this crate alone) must offer a GPL-2-compatible licence, because LAMMPS is
//! GPL-2.0 and the plugin links this crate statically.
//!
//! The allow list: MIT, BSD-2-Clause, BSD-3-Clause, 0BSD, ISC, Zlib, Unlicense, CC0-1.0,
//! Unicode-3.0, Unicode-DFS-2016, BSL-1.0. An `OR` expression passes if one of its options
//! does ("MIT OR Apache-2.0"); an `AND` expression needs all of its parts. Anything else
//! fails: Apache-2.0 alone (GPL-2 cannot take its patent and indemnity terms), MPL-2.0,
//! GPL-3.0, LGPL-3.0, a missing licence.

use std::process::Command;

/// Licences a GPL-2.0 program may include.
const ALLOWED: &[&str] = &[
    "MIT",
    "BSD-2-Clause",
    "BSD-3-Clause",
    "0BSD",
    "ISC",
    "Zlib",
    "Unlicense",
    "CC0-1.0",
    "Unicode-3.0",
    "Unicode-DFS-2016",
    "BSL-1.0",
];

/// Whether an SPDX expression offers a GPL-2-compatible choice (`OR` binds weaker than
/// `AND`, parentheses group; the old `A/B` spelling is `A OR B`).
fn compatible(expr: &str) -> bool {
    let spaced = expr
        .replace('(', " ( ")
        .replace(')', " ) ")
        .replace('/', " OR ");
    let tokens: Vec<&str> = spaced.split_whitespace().collect();
    let mut pos = 0;
    let ok = or_expr(&tokens, &mut pos);
    ok && pos == tokens.len()
}

fn or_expr(t: &[&str], pos: &mut usize) -> bool {
    let mut ok = and_expr(t, pos);
    while t.get(*pos) == Some(&"OR") {
        *pos += 1;
        ok |= and_expr(t, pos);
    }
    ok
}

fn and_expr(t: &[&str], pos: &mut usize) -> bool {
    let mut ok = atom(t, pos);
    while t.get(*pos) == Some(&"AND") {
        *pos += 1;
        ok &= atom(t, pos);
    }
    ok
}

fn atom(t: &[&str], pos: &mut usize) -> bool {
    match t.get(*pos) {
        Some(&"(") => {
            *pos += 1;
            let ok = or_expr(t, pos);
            if t.get(*pos) == Some(&")") {
                *pos += 1;
                ok
            } else {
                false
            }
        }
        Some(id) => {
            *pos += 1;
            // `X WITH exception` keeps X's verdict (exceptions only add permissions).
            if t.get(*pos) == Some(&"WITH") {
                *pos += 2;
            }
            ALLOWED.contains(id)
        }
        None => false,
    }
}

/// `name version<TAB>licence` of each crate in the normal tree, with `extra` cargo arguments.
fn tree(extra: &[&str]) -> Vec<(String, String)> {
    let out = Command::new(env!("CARGO"))
        .args([
            "tree",
            "-p",
            "adhfit-capi",
            "-e",
            "normal",
            "--prefix",
            "none",
        ])
        .args(["--format", "{p}\t{l}", "--no-dedupe"])
        .args(extra)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo tree runs");
    assert!(
        out.status.success(),
        "cargo tree failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut rows: Vec<(String, String)> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .filter_map(|l| {
            let (p, lic) = l.split_once('\t')?;
            Some((p.trim().to_string(), lic.trim().to_string()))
        })
        .collect();
    rows.sort();
    rows.dedup();
    rows
}

fn refused(rows: &[(String, String)]) -> Vec<String> {
    rows.iter()
        .filter(|(p, lic)| {
            // The workspace's own crates are "MIT OR Apache-2.0" like every other; a crate
            // without a licence field is refused.
            !compatible(lic) || p.is_empty()
        })
        .map(|(p, lic)| format!("{p}: {lic:?}"))
        .collect()
}

#[test]
fn the_expressions_are_read_as_spdx() {
    assert!(compatible("MIT OR Apache-2.0"));
    assert!(compatible("Apache-2.0 OR MIT"));
    assert!(compatible("MIT/Apache-2.0"));
    assert!(compatible("(MIT OR Apache-2.0) AND Unicode-3.0"));
    assert!(compatible("Apache-2.0 OR BSL-1.0"));
    assert!(compatible("Unlicense OR MIT"));
    assert!(!compatible("Apache-2.0"));
    assert!(!compatible("Apache-2.0 WITH LLVM-exception"));
    assert!(!compatible("MPL-2.0"));
    assert!(!compatible("GPL-3.0-or-later"));
    assert!(!compatible("MIT AND Apache-2.0"));
    assert!(!compatible(""));
    assert!(!compatible("(MIT"));
}

#[test]
fn what_the_plugin_links_is_gpl2_compatible() {
    let rows = tree(&[]);
    assert!(
        rows.iter().any(|(p, _)| p.starts_with("adhfit-core ")),
        "the tree lists the core: {rows:?}"
    );
    let bad = refused(&rows);
    assert!(
        bad.is_empty(),
        "GPL-2-incompatible crates in the tree: {bad:?}"
    );
}

#[test]
fn the_check_fails_if_dual_numbers_entered_the_tree() {
    // With the core's feature `dual`, num-dual brings nalgebra, simba and approx
    // (Apache-2.0 only): the check must name them.
    let rows = tree(&["--features", "adhfit-core/dual"]);
    let bad = refused(&rows);
    for name in ["nalgebra ", "simba ", "approx "] {
        assert!(
            bad.iter().any(|b| b.starts_with(name)),
            "{name} is not refused: {bad:?}"
        );
    }
}
