//! The report's curves as one compact string ([`encode`]): each sketch's points quantised to
//! 16-bit integers over the sketch's own ranges, little-endian, all curves one after another,
//! deflated (zlib, RFC 1950: 40 % smaller on noisy curves) and then base64 (the page reads it
//! with `atob`, `DecompressionStream("deflate")` and a `DataView`, `assets/data.js`). Per
//! curve:
//!
//! | bytes | what |
//! | --- | --- |
//! | u16 | n, the kept points (0: no curve, nothing follows) |
//! | u16 | the first retract point |
//! | u16 | the model's pull-off point (65535: none) |
//! | f32 × 9 | x range [m], force range [N], zoom window [m], fitted overlap range [m] (NaN: none), pull-off depth F_A [N] |
//! | u16 × n | overlap, over the x range |
//! | u16 × n | measured force, over the force range |
//! | u16 × n | model force, over the force range |
//! | ⌈n/8⌉ bytes | in the fit: bit i % 8 of byte i / 8 |
//!
//! A value maps to round(65534 (v − lo) / (hi − lo)); 65535 is a value that is not finite.
//! The force range spans data and model, so the residual model − data keeps (hi − lo) /
//! 65534 of resolution: 0.03 pN on a 2 nN curve.

use std::io::Write;

use flate2::write::ZlibEncoder;
use flate2::Compression;

use crate::report::sketch::CurveSketch;
use adhfit_core::error::{Error, Result};

/// The code of a value that is not finite.
const NOT_FINITE: u16 = u16::MAX;
/// The largest code of a finite value.
const TOP: f64 = 65534.0;

/// The smallest and largest finite values of `v` (0, 1 if none; widened if equal).
fn span<'a>(v: impl Iterator<Item = &'a f64>) -> (f64, f64) {
    let (lo, hi) = v
        .filter(|x| x.is_finite())
        .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
    match (lo <= hi, hi > lo) {
        (false, _) => (0.0, 1.0),
        (true, true) => (lo, hi),
        (true, false) => (
            lo - 0.5 * lo.abs().max(1e-30),
            hi + 0.5 * hi.abs().max(1e-30),
        ),
    }
}

/// Appends the codes of `v` over `(lo, hi)`.
fn quantise(out: &mut Vec<u8>, v: &[f64], (lo, hi): (f64, f64)) {
    for &x in v {
        let code = match x.is_finite() {
            true => (TOP * (x - lo) / (hi - lo)).round().clamp(0.0, TOP) as u16,
            false => NOT_FINITE,
        };
        out.extend(code.to_le_bytes());
    }
}

/// Appends one curve (or the marker of none).
fn curve(out: &mut Vec<u8>, s: Option<&CurveSketch>) {
    // A sketch keeps at most a few hundred points; one of more than 65535 is not drawn.
    let Some(s) = s.filter(|s| s.x.len() <= usize::from(u16::MAX - 1)) else {
        out.extend(0u16.to_le_bytes());
        return;
    };
    let n = s.x.len();
    let u16_of = |i: usize| u16::try_from(i).unwrap_or(NOT_FINITE);
    out.extend(u16_of(n).to_le_bytes());
    out.extend(u16_of(s.retract_start).to_le_bytes());
    out.extend(
        s.pull_off
            .map_or(NOT_FINITE, |p| u16_of(p.at))
            .to_le_bytes(),
    );
    let x = span(s.x.iter());
    let y = span(s.data.iter().chain(&s.model));
    let fitted = s.fitted.map_or((f64::NAN, f64::NAN), |f| (f.lo, f.hi));
    let floats = [
        x.0,
        x.1,
        y.0,
        y.1,
        s.zoom.lo,
        s.zoom.hi,
        fitted.0,
        fitted.1,
        s.pull_off.map_or(f64::NAN, |p| p.force_n),
    ];
    for f in floats {
        out.extend((f as f32).to_le_bytes());
    }
    quantise(out, &s.x, x);
    quantise(out, &s.data, y);
    quantise(out, &s.model, y);
    let mut bits = vec![0u8; n.div_ceil(8)];
    for (i, _) in s.in_fit.iter().enumerate().filter(|(_, f)| **f) {
        bits[i / 8] |= 1 << (i % 8);
    }
    out.extend(bits);
}

/// The sketches (a curve without one is marked as none) in the binary layout above,
/// deflated, base64.
///
/// # Errors
/// [`Error::Fit`] if deflating fails (it works in memory).
pub(crate) fn encode(sketches: &[Option<&CurveSketch>]) -> Result<String> {
    let mut out = Vec::new();
    for s in sketches {
        curve(&mut out, *s);
    }
    let mut z = ZlibEncoder::new(Vec::with_capacity(out.len() / 2), Compression::default());
    let packed = z
        .write_all(&out)
        .and_then(|()| z.finish())
        .map_err(|e| Error::Fit(format!("packing the report's curves: {e}")))?;
    Ok(base64(&packed))
}

/// Standard base64 (RFC 4648, with padding), as `atob` reads it.
fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            match k <= chunk.len() {
                true => s.push(char::from(ALPHABET[((n >> (18 - 6 * k)) & 63) as usize])),
                false => s.push('='),
            }
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::zoom::Span;

    #[test]
    fn base64_matches_rfc_4648_test_vectors() {
        // RFC 4648 §10.
        for (plain, coded) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(plain.as_bytes()), coded, "{plain}");
        }
    }

    /// Decodes the base64 of [`base64`] (the test's own reader).
    fn unbase64(s: &str) -> Vec<u8> {
        let val = |c: u8| match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' => 62,
            _ => 63,
        };
        let mut out = Vec::new();
        for q in s.as_bytes().chunks(4) {
            let pad = q.iter().filter(|&&c| c == b'=').count();
            let n = (q.iter().take(4 - pad)).fold(0u32, |n, &c| (n << 6) | u32::from(val(c)))
                << (6 * pad);
            out.extend(&[(n >> 16) as u8, (n >> 8) as u8, n as u8][..3 - pad]);
        }
        out
    }

    #[test]
    fn a_curve_decodes_to_its_points_within_the_quantisation_step() {
        let x: Vec<f64> = (0..7).map(|i| -2e-7 + 1e-7 * f64::from(i)).collect();
        let data = vec![1e-10, 0.0, -1e-10, 0.0, 5e-10, 1.5e-9, 2e-9];
        let model = vec![0.0, 0.0, 0.0, 0.0, 4e-10, 1.4e-9, f64::NAN];
        let s = CurveSketch {
            x: x.clone(),
            data: data.clone(),
            model: model.clone(),
            in_fit: vec![false, true, true, true, true, true, false],
            retract_start: 5,
            zoom: Span {
                lo: -1e-7,
                hi: 4e-7,
            },
            fitted: None,
            pull_off: None,
            points: 1000,
        };
        let mut bytes = Vec::new();
        let packed = unbase64(&encode(&[None, Some(&s)]).unwrap());
        std::io::Read::read_to_end(&mut flate2::read::ZlibDecoder::new(&packed[..]), &mut bytes)
            .unwrap();
        let u16_at = |k: usize| u16::from_le_bytes([bytes[k], bytes[k + 1]]);
        let f32_at = |k: usize| f32::from_le_bytes(bytes[k..k + 4].try_into().unwrap());
        assert_eq!(u16_at(0), 0, "the curve without a sketch");
        let h = 2;
        assert_eq!(
            (u16_at(h), u16_at(h + 2), u16_at(h + 4)),
            (7, 5, NOT_FINITE)
        );
        let f = h + 6;
        let (x0, x1, y0, y1) = (f32_at(f), f32_at(f + 4), f32_at(f + 8), f32_at(f + 12));
        assert!(f32_at(f + 24).is_nan(), "no fitted range");
        let p = f + 36;
        // Independent decode: code / 65534 over the range; the step is (hi − lo) / 65534.
        let at = |series: usize, i: usize, lo: f32, hi: f32| {
            let code = u16_at(p + 2 * (series * 7 + i));
            (code != NOT_FINITE)
                .then(|| f64::from(lo) + f64::from(code) / TOP * (f64::from(hi) - f64::from(lo)))
        };
        let step_y = (2e-9 + 1e-10) / TOP;
        for i in 0..7 {
            approx::assert_abs_diff_eq!(at(0, i, x0, x1).unwrap(), x[i], epsilon = 7e-7 / TOP);
            approx::assert_abs_diff_eq!(at(1, i, y0, y1).unwrap(), data[i], epsilon = step_y);
            match model[i].is_finite() {
                true => approx::assert_abs_diff_eq!(
                    at(2, i, y0, y1).unwrap(),
                    model[i],
                    epsilon = step_y
                ),
                false => assert!(at(2, i, y0, y1).is_none()),
            }
        }
        let bits = bytes[p + 2 * 21];
        assert_eq!(bits, 0b0011_1110);
        assert_eq!(bytes.len(), p + 2 * 21 + 1);
    }
}
