//! The force noise of one curve, read off its baseline: the far part of the approach, before
//! the contact (and before any attraction), with its linear tilt removed. Its robust standard
//! deviation is the curve's σ; the autocorrelation of the same residuals at lags 1..=[`LAGS`]
//! says how far the points are from independent, and their long-run variance (Newey–West)
//! how much less information they carry than as many independent points, which the standard
//! errors of a fit need ([`NoiseEstimate::variance_inflation`]). Where the baseline is too short the estimate falls
//! back to second differences of the whole curve ([`noise_estimate`]), without an
//! autocorrelation. docs/model.md §9.

use serde::Serialize;

use crate::afm::curve::ForceCurve;
use crate::afm::features::{features, noise_estimate};
use crate::afm::robust::{median, resolution_floor, robust_scale, CLIP};

/// Number of autocorrelation lags reported (1..=LAGS).
pub(super) const LAGS: usize = 5;

/// Fewest baseline points from which σ and the autocorrelation are estimated; shorter
/// baselines fall back to second differences.
pub(super) const MIN_BASELINE_POINTS: usize = 50;

/// The largest lag-1 autocorrelation used to choose the bandwidth: closer to 1 the baseline
/// is drift, not noise.
const MAX_RHO: f64 = 0.97;

/// Where a curve's force noise σ comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum NoiseMethod {
    /// Given by the user (`--noise`, `noise_n`): nothing estimated.
    Given,
    /// Robust standard deviation of the detrended baseline ([`baseline_noise`]).
    Baseline,
    /// Second differences of the whole curve ([`noise_estimate`]): the baseline was too short.
    SecondDifferences,
}

impl NoiseMethod {
    /// The name in reports: `given`, `baseline`, `second_differences`.
    pub fn name(self) -> &'static str {
        match self {
            NoiseMethod::Given => "given",
            NoiseMethod::Baseline => "baseline",
            NoiseMethod::SecondDifferences => "second_differences",
        }
    }
}

/// The force noise of one curve.
#[derive(Clone, Debug, PartialEq)]
pub struct NoiseEstimate {
    /// Force noise σ [N]: the marginal standard deviation of one point.
    pub sigma: f64,
    /// Autocorrelation [1] of the baseline residuals at lags 1..=[`LAGS`] points; empty for
    /// [`NoiseMethod::SecondDifferences`].
    pub autocorrelation: Vec<f64>,
    /// How σ was estimated (`Baseline` or `SecondDifferences`).
    pub method: NoiseMethod,
    /// Number of baseline points used (0 for second differences).
    pub points: usize,
    /// The ratio [1] of the noise's long-run variance to its variance, at least 1
    /// ([`long_run_factor`]); 1 for second differences.
    pub long_run: LongRun,
}

/// The long-run variance of a correlated series relative to its variance, by Newey–West.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct LongRun {
    /// 1 + 2 Σ_k w_k ρ_k [1] (Bartlett weights w_k = 1 − k/S), floored at 1.
    pub factor: f64,
    /// The bandwidth S [points] of the Bartlett kernel (lags k < S enter).
    pub bandwidth: f64,
}

impl LongRun {
    /// Independent points: factor 1, bandwidth 0.
    pub const WHITE: LongRun = LongRun {
        factor: 1.0,
        bandwidth: 0.0,
    };
}

impl NoiseEstimate {
    /// The factor [1] by which correlated noise inflates the variance of least-squares
    /// estimates over the white-noise formula s² (JᵀJ)⁻¹: the long-run variance ratio
    /// 2π S(0)/σ² of the baseline noise ([`long_run_factor`]), at least 1; 1 without an
    /// autocorrelation.
    ///
    /// For a parameter whose Jacobian column varies slowly over the noise's correlation
    /// length, var θ̂ = (white-noise variance) × Σ_k ρ_k (all lags k), so n correlated points
    /// carry the information of n/Σ_k ρ_k independent ones; for AR(1) noise Σ_k ρ_k =
    /// (1 + ρ)/(1 − ρ). Force curves are sampled densely, so the Hertz, contact and baseline
    /// columns are smooth on that scale. Low-frequency noise (drift) on scales beyond the
    /// bandwidth is not counted.
    pub fn variance_inflation(&self) -> f64 {
        self.long_run.factor
    }
}

/// The indices `0..end` of the baseline of `curve`: the approach points before the contact by
/// more than a tenth of the distance from the first point to the contact, so that neither
/// the contact nor a short-range attractive tail enters (the attraction range that
/// [`features`] reads off a noisy approach is not reliable enough to widen the margin: one
/// deep noise point far out sets it; a longer tail is clipped by [`robust_scale`]). The
/// contact is the onset of repulsion of [`features`] (force noise `sigma` [N] as a floor of
/// its σ), or its jump-in where that lies in the second half of the way to the onset (a deep
/// noise point far out is not a jump-in).
pub(super) fn baseline_end(curve: &ForceCurve, sigma: f64) -> usize {
    let ha = &curve.h[..curve.retract_start.min(curve.h.len())];
    let Some(&first) = ha.first() else {
        return 0;
    };
    let ft = features(curve, sigma);
    let onset = ft.onset;
    let jump_in = ft
        .f_l
        .map(|_| ft.contact)
        .filter(|&c| c < onset && c > first + 0.5 * (onset - first));
    let contact = jump_in.unwrap_or(onset);
    let margin = 0.1 * (contact - first);
    ha.iter()
        .position(|&h| h >= contact - margin)
        .unwrap_or(ha.len())
}

/// The noise of `curve` from its baseline ([`baseline_end`]): σ [N] is the [`robust_scale`]
/// of the residuals of a straight line fitted to force against distance there (real
/// baselines tilt), the autocorrelation that of the same residuals. With fewer than
/// [`MIN_BASELINE_POINTS`] baseline points, σ from second differences ([`noise_estimate`])
/// and no autocorrelation. σ is floored at the [`resolution_floor`] (noise-free data).
pub fn baseline_noise(curve: &ForceCurve) -> NoiseEstimate {
    let f = &curve.force;
    let floor = resolution_floor(f);
    let fallback = noise_estimate(f);
    let end = baseline_end(curve, fallback);
    if end < MIN_BASELINE_POINTS {
        return NoiseEstimate {
            sigma: fallback,
            autocorrelation: Vec::new(),
            method: NoiseMethod::SecondDifferences,
            points: 0,
            long_run: LongRun::WHITE,
        };
    }
    let r = detrended(&curve.h[..end], &f[..end]);
    let sigma = robust_scale(&r);
    let (autocorrelation, long_run) = if sigma > floor {
        // Spikes would dominate the products: winsorise at the clip.
        let w: Vec<f64> = r
            .iter()
            .map(|x| x.clamp(-CLIP * sigma, CLIP * sigma))
            .collect();
        (autocorrelation(&w, LAGS), long_run_factor(&w))
    } else {
        (vec![0.0; LAGS], LongRun::WHITE)
    };
    NoiseEstimate {
        sigma: sigma.max(floor),
        autocorrelation,
        method: NoiseMethod::Baseline,
        points: end,
        long_run,
    }
}

/// The long-run variance ratio of the series `x` (residuals, in time order) by the
/// Newey–West estimator: 1 + 2 Σ_{k<S} (1 − k/S) ρ_k with Bartlett weights and the bandwidth
/// S = 1.1447 (α n)^{1/3}, α = 4ρ²/((1 − ρ)²(1 + ρ)²) from the lag-1 autocorrelation ρ
/// (clamped to ±0.97): the automatic bandwidth of Andrews (Econometrica 59, 817, 1991) with
/// its AR(1) plug-in, at most n/3. Floored at 1, so that a fit's standard errors are never
/// shrunk below the white-noise ones. For AR(1) noise it tends to (1 + ρ)/(1 − ρ), for
/// oscillating noise (negative ρ at some lags) it stays near 1 where the AR(1) formula would
/// inflate.
pub(super) fn long_run_factor(x: &[f64]) -> LongRun {
    let n = x.len();
    let rho = autocorrelation(x, 1)[0].clamp(-MAX_RHO, MAX_RHO);
    let alpha = 4.0 * rho * rho / ((1.0 - rho).powi(2) * (1.0 + rho).powi(2));
    let s = (1.1447 * (alpha * n as f64).cbrt()).min(n as f64 / 3.0);
    if s.is_nan() || s <= 1.0 {
        return LongRun {
            factor: 1.0,
            bandwidth: s.max(0.0),
        };
    }
    let lags = s.ceil() as usize - 1;
    let acf = autocorrelation(x, lags);
    let sum: f64 = acf
        .iter()
        .enumerate()
        .map(|(i, r)| (1.0 - (i + 1) as f64 / s) * r)
        .sum();
    LongRun {
        factor: (1.0 + 2.0 * sum).max(1.0),
        bandwidth: s,
    }
}

/// The residuals [N] of `f` [N] about a straight line in `h` [m], fitted by least squares,
/// then refitted without the points beyond 5 robust σ of the first fit (a spike must not tilt
/// the line).
fn detrended(h: &[f64], f: &[f64]) -> Vec<f64> {
    let line = |keep: &dyn Fn(usize) -> bool| {
        let idx: Vec<usize> = (0..h.len()).filter(|&i| keep(i)).collect();
        let n = idx.len().max(1) as f64;
        let hm = idx.iter().map(|&i| h[i]).sum::<f64>() / n;
        let fm = idx.iter().map(|&i| f[i]).sum::<f64>() / n;
        let sxx: f64 = idx.iter().map(|&i| (h[i] - hm) * (h[i] - hm)).sum();
        let sxy: f64 = idx.iter().map(|&i| (h[i] - hm) * (f[i] - fm)).sum();
        let slope = if sxx > 0.0 { sxy / sxx } else { 0.0 };
        (0..h.len())
            .map(|i| f[i] - fm - slope * (h[i] - hm))
            .collect::<Vec<f64>>()
    };
    let first = line(&|_| true);
    let mut dev: Vec<f64> = first.iter().map(|x| x.abs()).collect();
    let s = 1.4826 * median(&mut dev);
    if s > 0.0 {
        line(&|i| first[i].abs() <= 5.0 * s)
    } else {
        first
    }
}

/// The sample autocorrelation ρ_k = Σ_i x_i x_{i+k} / Σ_i x_i² [1] at lags k = 1..=`lags` of
/// the values `x` about their mean (the standard, biased-to-zero estimator; 0 where the
/// series is constant or shorter than the lag).
pub fn autocorrelation(x: &[f64], lags: usize) -> Vec<f64> {
    let n = x.len();
    let mean = x.iter().sum::<f64>() / n.max(1) as f64;
    let d: Vec<f64> = x.iter().map(|v| v - mean).collect();
    let c0: f64 = d.iter().map(|v| v * v).sum();
    (1..=lags)
        .map(|k| {
            if c0 <= 0.0 || k >= n {
                return 0.0;
            }
            d.iter().zip(&d[k..]).map(|(a, b)| a * b).sum::<f64>() / c0
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use rand_distr::{Distribution, Normal};

    fn ar1(n: usize, rho: f64, sigma: f64, seed: u64) -> Vec<f64> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let w = Normal::new(0.0, sigma * (1.0 - rho * rho).sqrt()).unwrap();
        let mut e = Normal::new(0.0, sigma).unwrap().sample(&mut rng);
        (0..n)
            .map(|_| {
                let out = e;
                e = rho * e + w.sample(&mut rng);
                out
            })
            .collect()
    }

    /// White noise: the clipped standard deviation is σ within 1 % for 10⁵ samples (its
    /// spread is about 1/sqrt(2 · 0.97 · 10⁵) = 0.23 %), so a wrong truncation factor
    /// (0.3 %) is marginal but a missing one in the clip or a MAD factor fails; 1 % of spikes
    /// of 50 σ move it by less than 3 %.
    #[test]
    fn robust_scale_is_sigma_for_normal_data_and_ignores_spikes() {
        let x = ar1(100_000, 0.0, 2e-9, 3);
        let s = robust_scale(&x);
        assert!((s / 2e-9 - 1.0).abs() < 0.01, "{s:e}");
        let spiked: Vec<f64> = x
            .iter()
            .enumerate()
            .map(|(i, v)| if i % 100 == 7 { v + 1e-7 } else { *v })
            .collect();
        let s = robust_scale(&spiked);
        assert!((s / 2e-9 - 1.0).abs() < 0.03, "{s:e}");
        assert!(robust_scale(&[]) == 0.0 && robust_scale(&[1.0; 10]) == 0.0);
    }

    /// AR(1) series of 2·10⁴ points: ρ_k = ρ^k within 0.03 (the estimate's spread is about
    /// sqrt((1 − ρ²)/n) < 0.007); the inflation (1 + ρ)/(1 − ρ) follows ρ_1.
    #[test]
    fn autocorrelation_of_ar1_noise_is_rho_to_the_lag() {
        for (rho, seed) in [(0.0, 1), (0.5, 2), (0.8, 3)] {
            let x = ar1(20_000, rho, 1.0, seed);
            let a = autocorrelation(&x, LAGS);
            for (k, &v) in a.iter().enumerate() {
                let want = f64::powi(rho, k as i32 + 1);
                assert!((v - want).abs() < 0.03, "ρ = {rho}, lag {}: {v}", k + 1);
            }
        }
        assert_eq!(autocorrelation(&[1.0; 4], 2), vec![0.0, 0.0]);
    }

    /// The Newey–West factor of AR(1) series of 2·10⁴ points is (1 + ρ)/(1 − ρ) within 20 %
    /// (Bartlett's bias at Andrews' bandwidth is about −2ρ/((1 − ρ)² S), −5 % at ρ = 0.8; its
    /// spread sqrt(4S/3n) about 8 %); white noise gives 1 within 10 % (floored at 1), and an
    /// alternating series (ρ = −0.5) exactly 1.
    #[test]
    fn long_run_factor_of_ar1_noise_is_the_ar1_inflation() {
        for (rho, seed) in [(0.0, 4), (0.5, 5), (0.8, 6), (-0.5, 7)] {
            let x = ar1(20_000, rho, 1.0, seed);
            let lr = long_run_factor(&x);
            let want = ((1.0 + rho) / (1.0 - rho)).max(1.0);
            let tol = if rho > 0.0 { 0.2 } else { 0.1 };
            assert!(
                (lr.factor / want - 1.0).abs() < tol && lr.factor >= 1.0,
                "ρ = {rho}: {lr:?}, want {want}"
            );
        }
        assert_eq!(
            long_run_factor(&[1.0; 10]),
            LongRun {
                factor: 1.0,
                bandwidth: 0.0
            }
        );
    }

    /// A tilted baseline with AR(1) noise ahead of a contact ramp: σ within 5 %, the tilt
    /// (10 σ across the baseline) removed, the ramp (Hertz-like, 1000 σ) left out.
    #[test]
    fn baseline_noise_removes_the_tilt_and_stops_before_contact() {
        let n = 4000;
        let noise = ar1(2 * n, 0.6, 1e-10, 9);
        let h: Vec<f64> = (0..n)
            .map(|i| -1e-6 + 1.5e-6 * i as f64 / (n - 1) as f64)
            .chain((1..=n).map(|i| 0.5e-6 - 1.5e-6 * i as f64 / n as f64))
            .collect();
        let f: Vec<f64> = h
            .iter()
            .zip(&noise)
            .map(|(&x, e)| 1e-3 * (x + 1e-6) + 300.0 * x.max(0.0) * x.max(0.0).sqrt() + e)
            .collect();
        let c = ForceCurve::new("t", h, f, n).unwrap();
        let est = baseline_noise(&c);
        assert_eq!(est.method, NoiseMethod::Baseline);
        assert!((est.sigma / 1e-10 - 1.0).abs() < 0.05, "{:e}", est.sigma);
        assert!(
            (est.autocorrelation[0] - 0.6).abs() < 0.05,
            "{:?}",
            est.autocorrelation
        );
        assert!(
            est.points > n / 4 && est.points < 2 * n / 3,
            "{}",
            est.points
        );
    }
}
