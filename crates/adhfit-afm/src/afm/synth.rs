//! Synthetic AFM approach/retract curves from known parameters (docs/model.md §9): for twin
//! experiments, demos, and planning how many loads and points an experiment needs.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

use crate::afm::curve::ForceCurve;
use adhfit_core::contact::{path_force, NormalModel, Params};
use adhfit_core::error::{Error, Result};

/// What to synthesise.
#[derive(Clone, Debug, PartialEq)]
pub struct SynthOptions {
    /// Maximum force F_U [N] at the turning point (F_H(h_U) − F_L, > 0).
    pub max_load: f64,
    /// Points per segment (approach and retract), ≥ 5.
    pub points: usize,
    /// Standard deviation [N] of white Gaussian force noise (0: none).
    pub noise: f64,
    /// Seed of the noise.
    pub seed: u64,
    /// Contact point in data coordinates [m]: the data overlap is h + contact_offset.
    pub contact_offset: f64,
    /// Force baseline [N] added to every point.
    pub force_offset: f64,
    /// Far end of the path [m] before contact (> a_F0); default max(3 a_F0, h_U / 2).
    pub start_gap: Option<f64>,
}

impl Default for SynthOptions {
    fn default() -> Self {
        SynthOptions {
            max_load: 1e-6,
            points: 1000,
            noise: 0.0,
            seed: 1,
            contact_offset: 0.0,
            force_offset: 0.0,
            start_gap: None,
        }
    }
}

/// The maximum overlap h_U [m] at which the loading force F_H − F_L reaches `load` [N].
pub fn overlap_at_load(p: &Params<f64>, load: f64) -> f64 {
    ((load + p.f_l) / p.hertz_k()).powf(2.0 / 3.0)
}

/// A curve of `opts.points` equally spaced points from the far end to h_U and as many back,
/// with the quasi-static force of `model` plus offsets and noise.
pub fn synthesize(
    name: &str,
    p: &Params<f64>,
    model: NormalModel,
    opts: &SynthOptions,
) -> Result<ForceCurve> {
    if !(opts.max_load.is_finite() && opts.max_load > 0.0) {
        return Err(Error::param(
            "max_load",
            format!("must be > 0 N (got {})", opts.max_load),
        ));
    }
    if opts.points < crate::afm::curve::MIN_POINTS {
        return Err(Error::param(
            "points",
            format!(
                "need at least {} per segment",
                crate::afm::curve::MIN_POINTS
            ),
        ));
    }
    if !(opts.noise.is_finite() && opts.noise >= 0.0) {
        return Err(Error::param(
            "noise",
            format!("must be ≥ 0 N (got {})", opts.noise),
        ));
    }
    p.validate()?;
    let h_u = overlap_at_load(p, opts.max_load);
    let far = opts.start_gap.unwrap_or((3.0 * p.a_f0).max(0.5 * h_u));
    if !(far.is_finite() && far > p.a_f0) {
        return Err(Error::param(
            "start_gap",
            format!("must exceed a_F0 = {:e} m (got {far:e})", p.a_f0),
        ));
    }
    let n = opts.points;
    let span = h_u + far;
    let up = (0..n).map(|i| -far + span * i as f64 / (n - 1) as f64);
    let down = (1..=n).map(|i| h_u - span * i as f64 / n as f64);
    let h: Vec<f64> = up.chain(down).collect();
    let mut f = path_force(p, model, &h);
    let mut rng = ChaCha8Rng::seed_from_u64(opts.seed);
    if opts.noise > 0.0 {
        let d = Normal::new(0.0, opts.noise).map_err(|e| Error::param("noise", e.to_string()))?;
        for x in &mut f {
            *x += d.sample(&mut rng);
        }
    }
    for x in &mut f {
        *x += opts.force_offset;
    }
    let h = h.into_iter().map(|h| h + opts.contact_offset).collect();
    ForceCurve::new(name, h, f, n)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn turning_point_carries_the_requested_load_and_pull_off_matches_eq_7() {
        let p = Params::reference_case();
        let opts = SynthOptions {
            max_load: 1.9e-6,
            points: 4001,
            ..SynthOptions::default()
        };
        let c = synthesize("t", &p, NormalModel::AD, &opts).unwrap();
        let f_max = c.force.iter().fold(f64::MIN, |a, &x| a.max(x));
        assert_relative_eq!(f_max, 1.9e-6, max_relative = 1e-12, epsilon = 0.0);
        // Pull-off F_A = F_L + 2W/(a_F0 + h_U) (eq. 7, docs/model.md §9), reached at h = 0.
        let h_u = overlap_at_load(&p, 1.9e-6);
        let f_a = p.f_l + 2.0 * p.w / (p.a_f0 + h_u);
        let f_min = c.force[c.retract_start..]
            .iter()
            .fold(f64::MAX, |a, &x| a.min(x));
        assert_relative_eq!(-f_min, f_a, max_relative = 1e-3, epsilon = 0.0);
    }

    #[test]
    fn noise_has_the_requested_spread_and_the_seed_repeats_it() {
        let p = Params::reference_case();
        let quiet = synthesize("q", &p, NormalModel::AD, &SynthOptions::default()).unwrap();
        let opts = SynthOptions {
            noise: 1e-9,
            seed: 7,
            ..SynthOptions::default()
        };
        let a = synthesize("a", &p, NormalModel::AD, &opts).unwrap();
        let b = synthesize("b", &p, NormalModel::AD, &opts).unwrap();
        assert_eq!(a.force, b.force);
        let n = a.force.len() as f64;
        let var: f64 = a
            .force
            .iter()
            .zip(&quiet.force)
            .map(|(x, y)| (x - y) * (x - y))
            .sum::<f64>()
            / n;
        // 2000 samples: the sample σ is within ~5 % of the true σ with high probability.
        assert_relative_eq!(var.sqrt(), 1e-9, max_relative = 0.08, epsilon = 0.0);
    }
}
