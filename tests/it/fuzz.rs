//! Fuzzing the readers (proptest): random bytes and mutations of the small real-format corpus
//! in `tests/fuzz/corpus/` (an afmformats excerpt of the shipped JPK curve, CSV/TSV/semicolon
//! curves, a history, a scenario and an experiment file). Whatever the bytes, a reader returns
//! a curve that passes its own checks or an error that names the file; it never panics. Curves
//! that read are then fed through the objective and one short fit, which must not panic
//! either. Failing inputs proptest finds are kept in `proptest-regressions/`.

use std::path::{Path, PathBuf};

use adhfit::afm::{ForceCurve, MIN_POINTS};
use adhfit::contact::Model;
use adhfit::fit::{fit, Experiment, FileExperiments, FitOptions, Objective, Quantity};
use adhfit::io::{read_history, ExperimentFile, ForceHistory, Scenario};
use proptest::prelude::*;

use crate::objective::{free, scenario};

const CORPUS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fuzz/corpus");

fn seed(name: &str) -> Vec<u8> {
    std::fs::read(Path::new(CORPUS).join(name)).expect("corpus file")
}

/// Tokens that make readers work hard: non-numbers, overflow, delimiters, units, quotes,
/// segment names, metadata markers, multibyte text.
const TOKENS: [&str; 22] = [
    "nan",
    "inf",
    "-inf",
    "1e400",
    "-0",
    "",
    ",",
    ";",
    "\t",
    "\n",
    "\r\n",
    "\"",
    "#",
    "approach",
    "retract",
    "2",
    "_nm",
    "_pN",
    "# BEGIN METADATA",
    "# END METADATA",
    "µ",
    "{",
];

/// One edit of the text.
#[derive(Clone, Debug)]
enum Edit {
    Flip(usize, u8),
    Insert(usize, Vec<u8>),
    Token(usize, usize),
    Delete(usize, usize),
    DuplicateLine(usize),
    Truncate(usize),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Edit::Flip(i, b)),
        (any::<usize>(), prop::collection::vec(any::<u8>(), 1..8))
            .prop_map(|(i, v)| Edit::Insert(i, v)),
        (any::<usize>(), 0..TOKENS.len()).prop_map(|(i, t)| Edit::Token(i, t)),
        (any::<usize>(), 1usize..40).prop_map(|(i, n)| Edit::Delete(i, n)),
        any::<usize>().prop_map(Edit::DuplicateLine),
        any::<usize>().prop_map(Edit::Truncate),
    ]
}

fn apply(mut b: Vec<u8>, edits: &[Edit]) -> Vec<u8> {
    for e in edits {
        let n = b.len().max(1);
        match e {
            Edit::Flip(i, x) => {
                if !b.is_empty() {
                    b[i % n] = *x;
                }
            }
            Edit::Insert(i, v) => {
                let at = i % (b.len() + 1);
                b.splice(at..at, v.iter().copied());
            }
            Edit::Token(i, t) => {
                // Replace the field (up to the next delimiter) at i by the token.
                let at = i % (b.len() + 1);
                let end = b[at..]
                    .iter()
                    .position(|c| b",;\t\n".contains(c))
                    .map_or(b.len(), |p| at + p);
                b.splice(at..end, TOKENS[*t].bytes());
            }
            Edit::Delete(i, k) => {
                let at = i % (b.len() + 1);
                let end = (at + k).min(b.len());
                b.drain(at..end);
            }
            Edit::DuplicateLine(i) => {
                let lines: Vec<&[u8]> = b.split(|&c| c == b'\n').collect();
                let l = lines[i % lines.len()].to_vec();
                let at = i % (b.len() + 1);
                let mut ins = l;
                ins.push(b'\n');
                b.splice(at..at, ins);
            }
            Edit::Truncate(i) => b.truncate(i % (b.len() + 1)),
        }
    }
    b
}

fn write(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

/// A curve that read must pass the reader's own promises.
fn check_curve(c: &ForceCurve, path: &Path) {
    assert!(
        c.h.len() == c.force.len() && c.h.len() >= MIN_POINTS,
        "{path:?}"
    );
    assert!(
        c.retract_start > 0 && c.retract_start < c.h.len(),
        "{path:?}"
    );
    assert!(
        c.h.iter().chain(&c.force).all(|v| v.is_finite()),
        "{path:?}"
    );
}

/// The error names the file it is about.
fn check_error(e: &adhfit::Error, path: &Path) {
    let m = e.to_string();
    let name = path.file_name().unwrap().to_string_lossy();
    assert!(
        m.contains(name.as_ref()),
        "error does not name the file: {m}"
    );
}

/// A curve that read goes through the objective, its Jacobian and a short fit without
/// panicking (errors are fine: the data may be nonsense).
pub(crate) fn through_the_fit(c: ForceCurve) {
    let sc = scenario();
    let Ok(obj) = Objective::from_scenario(
        &sc,
        Model::AD2,
        free(&[Quantity::FL, Quantity::EStar]),
        vec![Experiment::force_curve(c)],
    ) else {
        return;
    };
    let u = vec![0.0; obj.cols()];
    let _ = obj.residuals(&u);
    let _ = obj.jacobian(&u);
    let opts = FitOptions {
        max_iterations: 3,
        ..FitOptions::default()
    };
    let _ = fit(&obj, &opts);
}

fn read_curve(dir: &Path, name: &str, bytes: &[u8], deep: bool) {
    let p = write(dir, name, bytes);
    match adhfit::io::read_curve(&p) {
        Ok(c) => {
            check_curve(&c, &p);
            if deep {
                through_the_fit(c);
            }
        }
        Err(e) => check_error(&e, &p),
    }
}

pub(crate) fn fuzz_cases() -> u32 {
    std::env::var("ADHFIT_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(300)
}

const CURVES: [&str; 4] = [
    "afm_small.tab",
    "comma_segment_names.csv",
    "semicolon_separation.csv",
    "tab_no_segment.tsv",
];

#[test]
fn the_corpus_reads() {
    for name in CURVES {
        let c = adhfit::io::read_curve(&Path::new(CORPUS).join(name)).expect(name);
        check_curve(&c, Path::new(name));
    }
    read_history(&Path::new(CORPUS).join("history.csv")).unwrap();
    Scenario::load(&Path::new(CORPUS).join("scenario.toml")).unwrap();
    let exp = Path::new(CORPUS).join("experiment.toml");
    let f = ExperimentFile::load(&exp).unwrap();
    assert_eq!(f.experiments(&exp, 0.0).unwrap().len(), 4);
}

proptest! {
    // ADHFIT_FUZZ_CASES=100000 for a long run; 300 per property in the test suite.
    #![proptest_config(crate::common::proptest_config(fuzz_cases()))]

    #[test]
    fn curve_reader_survives_mutated_real_files(
        which in 0..CURVES.len(),
        edits in prop::collection::vec(edit(), 1..6),
        deep in prop::bool::weighted(0.1),
    ) {
        let dir = tempfile::tempdir().unwrap();
        let bytes = apply(seed(CURVES[which]), &edits);
        read_curve(dir.path(), CURVES[which], &bytes, deep);
    }

    #[test]
    fn curve_reader_survives_random_bytes(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        let dir = tempfile::tempdir().unwrap();
        read_curve(dir.path(), "random.csv", &bytes, false);
        // The same bytes after an afmformats header.
        let mut afm = b"# BEGIN METADATA\n# {\"spring constant\": 0.02}\n# END METADATA\n".to_vec();
        afm.extend(&bytes);
        read_curve(dir.path(), "random.tab", &afm, false);
    }

    #[test]
    fn toml_and_history_readers_survive_mutations(
        edits in prop::collection::vec(edit(), 1..6),
    ) {
        let dir = tempfile::tempdir().unwrap();
        let p = write(dir.path(), "scenario.toml", &apply(seed("scenario.toml"), &edits));
        match Scenario::load(&p) {
            // A scenario that loads gives a valid scene and options for every model.
            Ok(sc) => {
                for m in Model::PRESETS {
                    let scene = sc.scene(m);
                    prop_assert!(scene.is_ok(), "{:?}", scene.err());
                    let _ = sc.options(&scene.unwrap());
                }
            }
            Err(e) => check_error(&e, &p),
        }
        let p = write(dir.path(), "history.csv", &apply(seed("history.csv"), &edits));
        match read_history(&p) {
            Ok(ForceHistory { t, f_n, f_t }) => {
                for v in [Some(&t), f_n.as_ref(), f_t.as_ref()].into_iter().flatten() {
                    prop_assert!(v.len() == t.len() && v.iter().all(|x| x.is_finite()));
                }
            }
            Err(e) => check_error(&e, &p),
        }
        // The experiment file, with its data files next to it.
        for name in ["semicolon_separation.csv", "history.csv"] {
            std::fs::copy(Path::new(CORPUS).join(name), dir.path().join(name)).unwrap();
        }
        let text = String::from_utf8_lossy(&seed("experiment.toml"))
            .replace("../../../data/scenarios/paper_silica.toml", "scenario.toml");
        std::fs::copy(Path::new(CORPUS).join("scenario.toml"), dir.path().join("scenario.toml"))
            .unwrap();
        let p = write(dir.path(), "experiment.toml", &apply(text.into_bytes(), &edits));
        match ExperimentFile::load(&p) {
            Ok(f) => {
                let _ = f.bounds(&p);
                let _ = f.experiments(&p, 1e-9);
            }
            Err(e) => check_error(&e, &p),
        }
    }
}
