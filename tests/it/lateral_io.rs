//! The lateral-record CSV reader (issue 14): units converted exactly as the curve reader converts
//! them, the lever sign, contacts and records grouped in file order, one error per bad input
//! naming file, line and column, mutated and random bytes never panic, and the shipped example
//! (`data/lateral/example.csv`, made by an independent script from docs/model.md §10's closed form)
//! agrees with the library's lateral path.

use std::path::{Path, PathBuf};

use adhfit::contact::{lateral_path, LateralContact, Model, Params};
use adhfit::io::{read_lateral, LateralFile, LateralReadOptions, LateralSign, Scenario};
use approx::assert_abs_diff_eq;
use proptest::prelude::*;

/// `text` written as `lateral.csv` in a fresh directory (kept alive by the returned guard).
fn write(text: &[u8]) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("lateral.csv");
    std::fs::write(&p, text).unwrap();
    (dir, p)
}

fn read(text: &str, sign: LateralSign) -> adhfit::Result<LateralFile> {
    let (_dir, p) = write(text.as_bytes());
    read_lateral(&p, &LateralReadOptions { sign })
}

/// A valid file: contact 7 with records a (20 nN, 3 samples) and b (50 nN, 2 samples), contact
/// 8 with record a (100 nN, 2 samples); a comment and a blank line inside.
const GOOD: &str = "# lateral\n\
    contact,record,segment,cycle,x_nm,force_lat_nN,force_normal_nN\n\
    7,a,trace,0,0,0,20\n\
    7,a,trace,0,0.5,-3.25,20\n\
    7,a,retrace,1,0.25,1.5,20\n\
    # load raised\n\
    \n\
    7,b,retrace,1,0.25,1.5,50\n\
    7,b,retrace,1,-0.5,12.125,50\n\
    8,a,trace,0,0,0,100\n\
    8,a,trace,0,1,-31.5,100\n";

/// `GOOD` with file line `n` (1-based) replaced by `line`.
fn edit(n: usize, line: &str) -> String {
    let mut v: Vec<&str> = GOOD.lines().collect();
    v[n - 1] = line;
    v.join("\n")
}

/// Reading `text` fails with a parse error naming the file and containing every `|`-separated
/// part of `want`.
fn fails(text: &str, want: &str) {
    let e = read(text, LateralSign::Tip).unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, adhfit::Error::Parse { .. }), "{msg}");
    for w in want.split('|').chain(["lateral.csv: "]) {
        assert!(msg.contains(w), "{msg:?} lacks {w:?}");
    }
}

#[test]
fn units_convert_exactly_as_the_curve_reader_converts() {
    // The same numbers as a curve (h_nm, force_nN) and as a lateral record (x_nm, force_lat_nN,
    // force_normal_nN): the SI values must agree to the bit.
    let h = [
        -5.0, -3.1, -1.7, 0.3, 2.9, 5.0, 3.3, 1.1, -0.7, -2.9, -5.0, -5.0,
    ];
    let f = [
        0.0, 0.13, -2.7, 3.3, 11.1, 17.9, 9.7, 0.1, -1.3, -0.9, -0.1, 0.0,
    ];
    let seg = |i: usize| if i < 6 { "approach" } else { "retract" };
    let curve: String = (0..12)
        .map(|i| format!("{},{},{}\n", h[i], f[i], seg(i)))
        .collect();
    let (_d, cp) = write(format!("h_nm,force_nN,segment\n{curve}").as_bytes());
    let c = adhfit::io::read_curve(&cp).unwrap();
    let lat: String = (0..12)
        .map(|i| format!("1,1,{},{},{}\n", h[i], f[i], f[5]))
        .collect();
    let l = read(
        &format!("contact,record,x_nm,force_lat_nN,force_normal_nN\n{lat}"),
        LateralSign::Tip,
    )
    .unwrap();
    let r = &l.contacts[0].records[0];
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&r.x), bits(&c.h));
    assert_eq!(bits(&r.force), bits(&c.force));
    assert_eq!(r.load.to_bits(), c.force[5].to_bits());
    // Other prefixes, any case: 250 pm = 2.5e-10 m, 40 pN = 4e-11 N, 0.02 uN = 2e-8 N.
    let l = read(
        "CONTACT\tRecord\tX_PM\tForce_Lat_pN\tforce_normal_UN\n1\t1\t250\t40\t0.02\n\
         1\t1\t0\t0\t0.02\n",
        LateralSign::Tip,
    )
    .unwrap();
    let r = &l.contacts[0].records[0];
    assert_abs_diff_eq!(r.x[0], 2.5e-10, epsilon = 1e-25);
    assert_abs_diff_eq!(r.force[0], 4e-11, epsilon = 1e-26);
    assert_abs_diff_eq!(r.load, 2e-8, epsilon = 1e-23);
}

#[test]
fn the_lever_sign_negates_the_lateral_force_only() {
    let tip = read(GOOD, LateralSign::Tip).unwrap();
    let lever = read(GOOD, LateralSign::Lever).unwrap();
    for (ct, cl) in tip.contacts.iter().zip(&lever.contacts) {
        for (rt, rl) in ct.records.iter().zip(&cl.records) {
            let neg: Vec<u64> = rt.force.iter().map(|f| (-f).to_bits()).collect();
            let got: Vec<u64> = rl.force.iter().map(|f| f.to_bits()).collect();
            assert_eq!(got, neg);
            assert_eq!((rt.x.clone(), rt.load), (rl.x.clone(), rl.load));
        }
    }
    // −3.25 nN on the tip in the file.
    assert_abs_diff_eq!(
        tip.contacts[0].records[0].force[1],
        -3.25e-9,
        epsilon = 1e-24
    );
}

#[test]
fn contacts_and_records_group_in_file_order() {
    let f = read(GOOD, LateralSign::Tip).unwrap();
    /// A record as (id, sample lines); a contact as (id, records).
    type Shape<'a> = Vec<(&'a str, Vec<(&'a str, Vec<usize>)>)>;
    let shape: Shape<'_> = (f.contacts.iter())
        .map(|c| {
            let recs = (c.records.iter())
                .map(|r| (r.id.as_str(), r.lines.clone()))
                .collect();
            (c.id.as_str(), recs)
        })
        .collect();
    assert_eq!(
        shape,
        [
            ("7", vec![("a", vec![3, 4, 5]), ("b", vec![8, 9])]),
            ("8", vec![("a", vec![10, 11])]),
        ]
    );
    let b = &f.contacts[0].records[1];
    assert_abs_diff_eq!(b.load, 50e-9, epsilon = 1e-24);
    assert_eq!(
        b.segment.as_deref(),
        Some(&["retrace".to_string(), "retrace".into()][..])
    );
    assert_eq!(
        f.contacts[0].records[0].cycle.as_deref(),
        Some(&[0u32, 0, 1][..])
    );
    // The physics input: loads and positions of each record, in order.
    let recs = f.contacts[0].records();
    let loads: Vec<f64> = recs.iter().map(|r| r.load * 1e9).collect();
    assert_abs_diff_eq!(loads[0], 20.0, epsilon = 1e-12);
    assert_abs_diff_eq!(loads[1], 50.0, epsilon = 1e-12);
    assert_eq!(recs[1].x, &b.x[..]);
}

#[test]
fn a_missing_column_lists_the_contract() {
    fails(
        &GOOD.replace("force_normal_nN", "load_nN"),
        "line 2: no force_normal_<unit> column (a lateral file needs the columns contact, \
         record, x_<unit>, force_lat_<unit> and force_normal_<unit>|columns found: \"contact\"",
    );
    fails(
        &GOOD.replace("contact,", "id,"),
        "line 2: no contact column",
    );
}

#[test]
fn an_unknown_unit_is_refused() {
    fails(
        &GOOD.replace("x_nm", "x_furlong"),
        "line 2, column \"x_furlong\": unknown length unit \"furlong\" (use m, mm, um, nm, pm)",
    );
    fails(
        &GOOD.replace("force_lat_nN", "force_lat_kg"),
        "line 2, column \"force_lat_kg\": unknown force unit \"kg\"",
    );
}

#[test]
fn a_non_finite_force_is_refused() {
    fails(
        &edit(4, "7,a,trace,0,0.5,NaN,20"),
        "line 4, column \"force_lat_nN\": \"NaN\" is not finite",
    );
    fails(
        &edit(9, "7,b,retrace,1,-0.5,12.125,inf"),
        "line 9, column \"force_normal_nN\": \"inf\" is not finite",
    );
}

#[test]
fn a_non_finite_or_missing_x_is_refused() {
    fails(
        &edit(5, "7,a,retrace,1,-inf,1.5,20"),
        "line 5, column \"x_nm\": \"-inf\" is not finite",
    );
    fails(
        &edit(5, "7,a,retrace,1,abc,1.5,20"),
        "line 5, column \"x_nm\": \"abc\" is not a number",
    );
}

#[test]
fn a_record_reused_after_another_is_refused() {
    let text = GOOD.replace("8,a,trace,0,0,0,100", "7,a,trace,0,0,0,20");
    let text = text.replace("8,a,trace,0,1,-31.5,100", "7,a,trace,0,1,-31.5,20");
    fails(
        &text,
        "line 10, column \"record\": record a of contact 7 again, after another record (its rows \
         began on line 3",
    );
}

#[test]
fn a_contact_reused_after_another_is_refused() {
    let text = format!("{GOOD}7,c,trace,0,0,0,20\n7,c,trace,0,1,0,20\n");
    fails(
        &text,
        "line 12, column \"contact\": contact 7 again, after another contact (its rows began on \
         line 3",
    );
}

#[test]
fn a_record_of_one_sample_is_refused() {
    // Record b cut to one sample (line 9 moved to a new record c).
    fails(
        &edit(9, "7,c,retrace,1,-0.5,12.125,50"),
        "line 8, column \"record\": record b of contact 7 has 1 sample (a record needs at least 2",
    );
    // The last record of the file.
    let text: String = GOOD.lines().take(10).map(|l| format!("{l}\n")).collect();
    fails(
        &text,
        "line 10, column \"record\": record a of contact 8 has 1 sample",
    );
}

#[test]
fn a_varying_load_within_a_record_is_refused() {
    fails(
        &edit(5, "7,a,retrace,1,0.25,1.5,21"),
        "line 5, column \"force_normal_nN\": load set point 21 differs from the record's on \
         line 3",
    );
    // Rounding is not a change: 20 and 20.000001 nN (5e-8 relative).
    let f = read(
        &edit(5, "7,a,retrace,1,0.25,1.5,20.000001"),
        LateralSign::Tip,
    )
    .unwrap();
    assert_eq!(f.contacts[0].records[0].x.len(), 3);
}

#[test]
fn an_empty_file_or_one_without_rows_is_refused() {
    fails("", "no header line: the file is empty");
    fails("# only a comment\n\n", "no header line");
    fails(
        "contact,record,x_nm,force_lat_nN,force_normal_nN\n# none\n",
        "line 1: no data rows after the header",
    );
}

#[test]
fn a_row_of_the_wrong_width_or_an_empty_id_is_refused() {
    fails(
        &edit(4, "7,a,trace,0,0.5,-3.25"),
        "line 4: 6 fields, but the header on line 2 has 7 columns (column \"force_normal_nN\" is \
         missing)",
    );
    fails(
        &edit(4, ",a,trace,0,0.5,-3.25,20"),
        "line 4, column \"contact\": empty contact id",
    );
    fails(
        &edit(4, "7,a,trace,x,0.5,-3.25,20"),
        "line 4, column \"cycle\": \"x\" is not a cycle number",
    );
}

/// The reference silica pair from its scenario file (docs/model.md §8), for `model`.
fn silica(model: Model) -> Params<f64> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/data/scenarios/paper_silica.toml"
    );
    let sc = Scenario::load(Path::new(path)).unwrap();
    sc.scene(model).unwrap().params
}

#[test]
fn the_example_file_reads_and_matches_the_lateral_path() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/data/lateral/example.csv");
    let f = read_lateral(Path::new(path), &LateralReadOptions::default()).unwrap();
    let shape: Vec<Vec<(f64, usize)>> = (f.contacts.iter())
        .map(|c| c.records.iter().map(|r| (r.load, r.x.len())).collect())
        .collect();
    // README: 41 samples of the first ramp + 160 of the cycle; record 2 starts at +A.
    assert_eq!(
        shape,
        [vec![(20e-9, 201), (50e-9, 161)], vec![(100e-9, 201)]]
    );
    // The script's closed form against the library's path, AD1 and AD2 alike on the loading
    // branch, with the README's k_lat = 100 N/m and f_init = 0. Tolerance: the file's 10
    // significant digits of forces up to 31.5 nN (≤ 5e-9 nN = 5e-18 N rounding) and
    // the path's own rounding (≈ 1e-16 of 31.5 nN).
    for model in [Model::AD1, Model::AD2] {
        let p = silica(model);
        for c in &f.contacts {
            let recs = c.records();
            let contact = LateralContact {
                f_init: 0.0,
                records: &recs,
            };
            let out = lateral_path(&p, model, Some(100.0), &contact).unwrap();
            for (r, o) in c.records.iter().zip(&out) {
                for (j, (&got, &want)) in r.force.iter().zip(&o.force).enumerate() {
                    let line = r.lines[j];
                    assert!(
                        (got - want).abs() < 1e-16,
                        "line {line}: {got:e} vs {want:e} N"
                    );
                }
            }
        }
    }
}

/// A valid file's bytes with edits: byte flips, insertions, deletions, truncation, a token.
#[derive(Clone, Debug)]
enum Edit {
    Flip(usize, u8),
    Insert(usize, Vec<u8>),
    Delete(usize, usize),
    Truncate(usize),
    Token(usize, usize),
}

const TOKENS: [&str; 12] = [
    "nan", "inf", "1e400", "", ",", "\n", "#", "7", "8", "_pN", "µ", "\"",
];

fn edits() -> impl Strategy<Value = Vec<Edit>> {
    let one = prop_oneof![
        (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Edit::Flip(i, b)),
        (any::<usize>(), prop::collection::vec(any::<u8>(), 1..6))
            .prop_map(|(i, v)| Edit::Insert(i, v)),
        (any::<usize>(), 1usize..30).prop_map(|(i, n)| Edit::Delete(i, n)),
        any::<usize>().prop_map(Edit::Truncate),
        (any::<usize>(), 0..TOKENS.len()).prop_map(|(i, t)| Edit::Token(i, t)),
    ];
    prop::collection::vec(one, 1..6)
}

fn apply(mut b: Vec<u8>, edits: &[Edit]) -> Vec<u8> {
    for e in edits {
        let at = |i: &usize, b: &Vec<u8>| i % (b.len() + 1);
        match e {
            Edit::Flip(i, x) if !b.is_empty() => {
                let n = b.len();
                b[i % n] = *x;
            }
            Edit::Flip(..) => {}
            Edit::Insert(i, v) => {
                let a = at(i, &b);
                b.splice(a..a, v.iter().copied());
            }
            Edit::Delete(i, k) => {
                let a = at(i, &b);
                let end = (a + k).min(b.len());
                b.drain(a..end);
            }
            Edit::Truncate(i) => {
                let a = at(i, &b);
                b.truncate(a);
            }
            Edit::Token(i, t) => {
                let a = at(i, &b);
                let end =
                    (b[a..].iter().position(|c| b",\n".contains(c))).map_or(b.len(), |p| a + p);
                b.splice(a..end, TOKENS[*t].bytes());
            }
        }
    }
    b
}

/// Whatever the bytes: a file that reads keeps the reader's promises, an error names the file.
fn check(bytes: &[u8]) {
    let (_dir, p) = write(bytes);
    for sign in [LateralSign::Tip, LateralSign::Lever] {
        match read_lateral(&p, &LateralReadOptions { sign }) {
            Ok(f) => {
                assert!(!f.contacts.is_empty());
                let mut last = 0;
                for c in &f.contacts {
                    assert!(!c.records.is_empty());
                    for r in &c.records {
                        let n = r.x.len();
                        assert!(n >= 2 && r.force.len() == n && r.lines.len() == n);
                        assert!(r.x.iter().chain(&r.force).all(|v| v.is_finite()));
                        assert!(r.load.is_finite());
                        assert!(r.lines.iter().all(|&l| l > last) && r.lines.is_sorted());
                        last = r.lines[n - 1];
                    }
                }
            }
            Err(e) => assert!(e.to_string().contains("lateral.csv"), "{e}"),
        }
    }
}

proptest! {
    #![proptest_config(crate::common::proptest_config(crate::fuzz::fuzz_cases()))]

    #[test]
    fn the_reader_survives_mutated_files(edits in edits(), example in prop::bool::ANY) {
        let seed = match example {
            true => std::fs::read(concat!(env!("CARGO_MANIFEST_DIR"), "/data/lateral/example.csv"))
                .unwrap(),
            false => GOOD.as_bytes().to_vec(),
        };
        check(&apply(seed, &edits));
    }

    #[test]
    fn the_reader_survives_random_bytes(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        check(&bytes);
        // The same bytes after a valid header and row.
        let mut b = GOOD.as_bytes()[..GOOD.find("7,a,trace,0,0.5").unwrap()].to_vec();
        b.extend(&bytes);
        check(&b);
    }
}
