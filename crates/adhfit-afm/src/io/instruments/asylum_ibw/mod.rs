//! Asylum Research / Oxford Instruments force curves saved as Igor binary waves (`.ibw`;
//! OTHER-FORMATS.md §2.1), format name `asylum-ibw`: the wave file ([`wave`]), its note
//! ([`note`]) and the curve made of them ([`read`]).
//!
//! **The file.** An Igor binary wave of version 5 (either byte order), a two-dimensional
//! wave of float32 or float64 values, one row per sample, its columns named by the labels of
//! dimension 1: `Raw` (the piezo's Z), `Defl` (the deflection) and `ZSnsr` (the Z sensor's
//! height), all in metres, then a note of CR-separated `Key:Value` lines. It is recognised by
//! content: the header's version and checksum (and the sizes it states must fit the file);
//! a file named `.ibw` with a known version but a damaged header is refused saying why.
//! Versions 1–3 (one-dimensional, without labels) are refused with their version, name and
//! point count, as are text, integer and complex waves, waves of other than two dimensions,
//! and data in another unit than metres.
//!
//! **The columns, as afmformats 0.18.7 (`fmt_igor`, through igor2) makes them, bit for
//! bit:** height (piezo) = −`Raw` (or −`Height`), height (measured) = −`ZSnsr` (or
//! −`ZSensor`), force = `Defl` (or `Deflection`) × spring constant [N]; float32 values are
//! widened to f64 exactly, and the force of a float32 wave is the float32 product of the value
//! and the spring constant rounded to float32 (numpy's float32 array × Python float). A wave
//! without a piezo column reads without height (piezo) (afmformats refuses it). Beyond
//! afmformats, time [s] = `sfA[0]`·i + `sfB[0]`, the wave's own scaling of its rows, where
//! its unit is `s` (the samples: 5·10⁻⁴ s, 1 / `NumPtsPerSec`); afmformats gives no time.
//!
//! **The metadata.** The spring constant is the note's `SpringConstant` [N/m] and the
//! sensitivity its `InvOLS` [m/V] (metadata only: the deflection is in metres already).
//! Unlike afmformats, which refuses overrides, `--spring-constant` replaces the note's (and
//! scales the force with it: the user's calibration is the better one) and `--sensitivity`
//! replaces `InvOLS`; a note without `SpringConstant` is refused asking for
//! `--spring-constant`. `recorded` is `Date` (`YYYY-MM-DD`) with `Time` on a 24-hour clock
//! (`10:47:31`) or a 12-hour one (`6:18:49 PM` → 18:18:49; 12 AM is 00, where afmformats
//! reads 12 PM as 24 and 12 AM as 12), null where either is missing or in another form: a
//! force-map curve has neither and still reads (afmformats needs both). The imaging mode is
//! force–distance; the curve number is 1, as afmformats numbers it. The note's `XLVDT`/
//! `YLVDT` are not read as a position: no reader we could check against reads them.
//!
//! **The segments (afmformats puts every point in segment 0).** From the note's `Indexes`,
//! the index of each segment's last point after a first 0 (`0,1008,2015`: points 0–1008
//! and 1009–2015), with `Direction`, per index `NaN` for the first, then 1 = approach,
//! −1 = retract and 0 = a dwell or the move away, read as a pause (which the fit skips).
//! Durations are points / `NumPtsPerSec`. Without `Indexes` the reader gives one approach,
//! as afmformats reads it, which the instrument dispatch then splits at the turning point of
//! the piezo height where it comes back (`InstrumentCurve::split_at_turn`). Broken `Indexes`/`Direction`, or
//! `SpringConstant`, `InvOLS` or `NumPtsPerSec` that are not positive numbers, are refused
//! naming the key.

pub(crate) mod note;
pub(crate) mod read;
#[cfg(test)]
pub(crate) mod test_support;
pub(crate) mod wave;
