//! Helpers of the curve readers' unit tests: a small valid CSV, edits of it, and reading text
//! through a temporary `curve.csv`.

use crate::afm::ForceCurve;
use crate::io::base::options::ReadOptions;
use crate::io::curves::open::read_curve_with;
use adhfit_core::error::Result;

/// Header, six approach rows (h −5 … 5 nm), six retract rows (5 … −5 nm); comma-separated.
pub(crate) fn good() -> Vec<String> {
    let row = |i: i32| {
        let (h, seg) = [(2 * i - 5, "approach"), (17 - 2 * i, "retract")][(i / 6) as usize];
        format!("{h},{},{seg}", f64::from(h) * 0.5 - f64::from(i / 6) * 0.2)
    };
    let mut v = vec!["h_nm,force_nN,segment".to_string()];
    v.extend((0..12).map(row));
    v
}

/// `good()` with line `n` (1-based) replaced by `line`.
pub(crate) fn edit(n: usize, line: &str) -> String {
    let mut v = good();
    v[n - 1] = line.into();
    v.join("\n")
}

/// Reads `text` as the file `curve.csv`.
pub(crate) fn read_str(text: &str, opts: &ReadOptions) -> Result<ForceCurve> {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("curve.csv"), text).unwrap();
    read_curve_with(&dir.path().join("curve.csv"), opts)
}

/// Reads `text` with default options; it must read.
pub(crate) fn read_ok(text: &str) -> ForceCurve {
    read_str(text, &ReadOptions::default()).unwrap()
}

/// Reading each text fails with a parse error naming the file and containing each
/// `|`-separated part of the wanted message.
macro_rules! fails {
    ($($text:expr => $want:expr;)*) => {$({
        let e = $crate::io::curves::test_support::read_str(
            &$text,
            &$crate::io::base::options::ReadOptions::default(),
        )
        .unwrap_err();
        let msg = e.to_string();
        assert!(matches!(e, adhfit_core::error::Error::Parse { .. }), "{msg}");
        for w in $want.split('|').chain(["curve.csv: "]) {
            assert!(msg.contains(w), "{msg:?} lacks {w:?}");
        }
    })*};
}
pub(crate) use fails;
