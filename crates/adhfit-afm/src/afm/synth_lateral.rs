//! Synthetic AFM lateral force records (friction loops, docs/model.md §10), the twins of measured
//! ones: for each held normal load a triangle ramp of the base position ±A over a number of
//! cycles, the lateral force of the quasi-static path ([`lateral_path`]) plus offset and
//! Gaussian noise, written in the lateral CSV layout (issue 14's contract: `contact`,
//! `record`, `x_m`, `force_lat_N`, `force_normal_N`).

use std::io::Write;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

use adhfit_core::contact::{lateral_path, LateralContact, LateralRecord, Model, Params};
use adhfit_core::error::{Error, Result};

/// How the records are made.
#[derive(Clone, Debug, PartialEq)]
pub struct LateralSynthOptions {
    /// Normal load set points [N], one record each, in order.
    pub loads: Vec<f64>,
    /// All records in one contact (a load sequence: a load below the running maximum is held on
    /// the AD unloading branch), instead of a fresh contact per record.
    pub within_contact: bool,
    /// Ramp amplitude A [m]: the base moves 0 → +A → −A → 0 per cycle.
    pub amplitude: f64,
    /// Cycles per record (≥ 1).
    pub cycles: usize,
    /// Samples per cycle (≥ 8, a multiple of 4 keeps the turning points).
    pub points_per_cycle: usize,
    /// Lateral stiffness of lever and tip in series [N/m]; `None`: a rigid lever.
    pub k_lat: Option<f64>,
    /// Initial tangential force [N] of each fresh contact (clipped to ±F_c).
    pub f_init: f64,
    /// Lateral force offset [N] added to every sample (the instrument's zero).
    pub force_offset: f64,
    /// Standard deviation of Gaussian lateral-force noise [N].
    pub noise: f64,
    /// Noise seed.
    pub seed: u64,
}

impl Default for LateralSynthOptions {
    /// Loads 20, 50, 100 nN in fresh contacts, A = 1 nm, 2 cycles of 200 points, rigid lever,
    /// no offset, no noise.
    fn default() -> Self {
        LateralSynthOptions {
            loads: vec![20e-9, 50e-9, 100e-9],
            within_contact: false,
            amplitude: 1e-9,
            cycles: 2,
            points_per_cycle: 200,
            k_lat: None,
            f_init: 0.0,
            force_offset: 0.0,
            noise: 0.0,
            seed: 1,
        }
    }
}

/// One synthetic record: its contact and record ids, load, base positions and forces.
#[derive(Clone, Debug, PartialEq)]
pub struct SyntheticRecord {
    /// Contact id (records of one contact share it).
    pub contact: usize,
    /// Record id (one per held load).
    pub record: usize,
    /// Normal load set point [N].
    pub load: f64,
    /// Base positions [m].
    pub x: Vec<f64>,
    /// Lateral force on the tip [N] (docs/model.md §2 sign), with offset and noise.
    pub force: Vec<f64>,
    /// The noise-free force of the path [N].
    pub clean: Vec<f64>,
}

/// The triangle ramp 0 → +A → −A → 0, `cycles` times, `n` samples per cycle (the start at 0
/// not repeated between cycles).
pub fn triangle(amplitude: f64, cycles: usize, n: usize) -> Vec<f64> {
    (0..cycles * n)
        .map(|j| {
            let s = (j % n) as f64 / n as f64;
            // 0..1/4 up to A, 1/4..3/4 down to −A, 3/4..1 back to 0.
            let t = if s < 0.25 {
                4.0 * s
            } else if s < 0.75 {
                2.0 - 4.0 * s
            } else {
                4.0 * s - 4.0
            };
            amplitude * t
        })
        .chain(std::iter::once(0.0))
        .collect()
}

/// The records of `opts` for the parameters `p` and contact model `model` (its friction limit
/// decides F_c, docs/model.md §10).
///
/// # Errors
/// Settings out of range (no loads, A ≤ 0, fewer than 8 points per cycle, no cycle, noise < 0,
/// k_lat ≤ 0, non-finite values) or a load the contact cannot hold ([`lateral_path`]).
pub fn synthesize_lateral(
    p: &Params<f64>,
    model: Model,
    opts: &LateralSynthOptions,
) -> Result<Vec<SyntheticRecord>> {
    let bad = |field: &str, why: String| Err(Error::param(field, why));
    if opts.loads.is_empty() || opts.loads.iter().any(|l| !l.is_finite()) {
        return bad("loads", "give one or more finite loads [N]".into());
    }
    if !(opts.amplitude.is_finite() && opts.amplitude > 0.0) {
        return bad(
            "amplitude",
            format!("must be > 0 m (got {})", opts.amplitude),
        );
    }
    if opts.cycles == 0 || opts.points_per_cycle < 8 {
        return bad(
            "points",
            "need at least 1 cycle of at least 8 points".to_string(),
        );
    }
    if !(opts.noise.is_finite() && opts.noise >= 0.0) {
        return bad("noise", format!("must be ≥ 0 N (got {})", opts.noise));
    }
    if !(opts.f_init.is_finite() && opts.force_offset.is_finite()) {
        return bad(
            "f_init",
            "the initial force and offset must be finite".into(),
        );
    }
    let x = triangle(opts.amplitude, opts.cycles, opts.points_per_cycle);
    let groups: Vec<Vec<(usize, f64)>> = match opts.within_contact {
        true => vec![opts.loads.iter().copied().enumerate().collect()],
        false => (opts.loads.iter().copied().enumerate())
            .map(|r| vec![r])
            .collect(),
    };
    let mut rng = ChaCha8Rng::seed_from_u64(opts.seed);
    let normal = Normal::new(0.0, opts.noise.max(f64::MIN_POSITIVE))
        .map_err(|e| Error::param("noise", e.to_string()))?;
    let mut out = Vec::new();
    for (contact, group) in groups.iter().enumerate() {
        let records: Vec<LateralRecord<'_>> = (group.iter())
            .map(|&(_, load)| LateralRecord { load, x: &x })
            .collect();
        let path = lateral_path(
            p,
            model,
            opts.k_lat,
            &LateralContact {
                f_init: opts.f_init,
                records: &records,
            },
        )?;
        for (&(record, load), response) in group.iter().zip(path) {
            let force = (response.force.iter())
                .map(|f| {
                    let e = if opts.noise > 0.0 {
                        normal.sample(&mut rng)
                    } else {
                        0.0
                    };
                    f + opts.force_offset + e
                })
                .collect();
            out.push(SyntheticRecord {
                contact,
                record,
                load,
                x: x.clone(),
                force,
                clean: response.force,
            });
        }
    }
    Ok(out)
}

/// The columns of a lateral CSV, in order.
pub(super) const LATERAL_COLUMNS: [&str; 5] =
    ["contact", "record", "x_m", "force_lat_N", "force_normal_N"];

/// Writes `records` as a lateral CSV: the header [`LATERAL_COLUMNS`], a row per sample, floats
/// in their shortest round-trip form.
///
/// # Errors
/// Writing fails.
pub fn write_lateral_csv<W: Write>(records: &[SyntheticRecord], w: &mut W) -> Result<()> {
    let io = |e: std::io::Error| Error::Io {
        path: std::path::PathBuf::from("(lateral CSV)"),
        source: e,
    };
    writeln!(w, "{}", LATERAL_COLUMNS.join(",")).map_err(io)?;
    for r in records {
        for (x, f) in r.x.iter().zip(&r.force) {
            writeln!(w, "{},{},{x:e},{f:e},{:e}", r.contact, r.record, r.load).map_err(io)?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ramp_turns_at_plus_and_minus_a() {
        let x = triangle(2.0, 2, 8);
        assert_eq!(x.len(), 17);
        let want = [0.0, 1.0, 2.0, 1.0, 0.0, -1.0, -2.0, -1.0, 0.0];
        for (a, b) in x.iter().zip(want.iter().chain(&want[1..])) {
            assert!((a - b).abs() < 1e-12, "{x:?}");
        }
    }
}
