//! The curve CSV writer: a pure serialiser of a [`ForceCurve`] in the layout the CSV reader
//! reads back (`h_nm,force_nN,segment`).

use std::io::Write;
use std::path::Path;

use crate::afm::ForceCurve;
use adhfit_core::error::{Error, Result};

/// Writes `curve` as CSV with the header `h_nm,force_nN,segment` (overlap [nm], force [nN],
/// `approach`/`retract`); [`crate::io::read_curve`] reads it back.
///
/// # Errors
/// [`Error::Io`] (path `<output>`) if writing fails.
pub fn write_csv(curve: &ForceCurve, w: impl Write) -> Result<()> {
    let io = |source| Error::Io {
        path: Path::new("<output>").to_path_buf(),
        source,
    };
    let mut w = std::io::BufWriter::new(w);
    writeln!(w, "h_nm,force_nN,segment").map_err(io)?;
    for (i, (h, f)) in curve.h.iter().zip(&curve.force).enumerate() {
        let seg = ["approach", "retract"][usize::from(i >= curve.retract_start)];
        writeln!(w, "{},{},{seg}", h * 1e9, f * 1e9).map_err(io)?;
    }
    w.flush().map_err(io)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::curves::open::read_curve;
    use crate::io::curves::test_support::read_ok;
    use approx::assert_relative_eq;

    const EXAMPLE: &str = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/afm/force-save-example.tab"
    );

    #[test]
    fn write_csv_round_trip() {
        let c = read_curve(Path::new(EXAMPLE)).unwrap();
        let mut out = Vec::new();
        write_csv(&c, &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert!(text.starts_with("h_nm,force_nN,segment\n"));
        let back = read_ok(&text);
        assert_eq!((back.h.len(), back.retract_start), (8400, c.retract_start));
        let pairs = back
            .h
            .iter()
            .zip(&c.h)
            .chain(back.force.iter().zip(&c.force));
        pairs.for_each(|(a, b)| assert_relative_eq!(a, b, max_relative = 1e-14, epsilon = 0.0));
    }
}
