//! The force noise of a curve from its baseline (issue 13, "Noise"): on synthetic curves with
//! AR(1) noise of known marginal σ and ρ the estimate recovers both, and the standard error
//! of E* corrected for the autocorrelation (Newey–West long-run variance) matches the scatter
//! of E* over independent noise realisations, which the white-noise formula underestimates.

use adhfit::afm::{baseline_noise, synthesize, ForceCurve, NoiseMethod, Segments, SynthOptions};
use adhfit::contact::Model;
use adhfit::fit::{fit, Experiment, FitOptions, FitReport, Kind, Objective, Quantity};
use adhfit::io::Scenario;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

use crate::objective::free;

/// Marginal force noise σ [N] of the synthetic curves.
const SIGMA: f64 = 20e-12;

/// Independent noise realisations per ρ for the scatter of E*.
const REALISATIONS: usize = 40;

/// A soft-sample curve without noise (the shipped probe/sample scenario, Hertz-like loading
/// to 2 nN, 4000 points per segment, the approach three quarters baseline), and the
/// scenario.
fn clean_curve() -> (ForceCurve, Scenario) {
    let sc = Scenario::load("data/scenarios/afm_soft_sample.toml".as_ref()).unwrap();
    let p = sc.scene(Model::AD2).unwrap().params;
    let h_u = adhfit::afm::overlap_at_load(&p, 2e-9);
    let opts = SynthOptions {
        max_load: 2e-9,
        points: 4000,
        noise: 0.0,
        contact_offset: -3e-6,
        force_offset: 0.3e-9,
        start_gap: Some(3.0 * h_u),
        ..SynthOptions::default()
    };
    let c = synthesize("soft", &p, Model::AD2.normal, &opts).unwrap();
    (c, sc)
}

/// Stationary AR(1) noise e_i = ρ e_{i−1} + w_i of marginal standard deviation `sigma`.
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

fn noisy(clean: &ForceCurve, rho: f64, seed: u64) -> ForceCurve {
    let mut c = clean.clone();
    for (f, e) in c.force.iter_mut().zip(ar1(clean.h.len(), rho, SIGMA, seed)) {
        *f += e;
    }
    c
}

/// Fits E* (with contact point and baseline) to the approach of `c`, the noise estimated.
fn fit_e_star(c: ForceCurve, sc: &Scenario) -> FitReport {
    let mut ex = Experiment::force_curve(c);
    if let Kind::ForceCurve(t) = &mut ex.kind {
        t.range.segments = Segments::Approach;
    }
    let obj = Objective::from_scenario(sc, Model::AD2, free(&[Quantity::EStar]), vec![ex]).unwrap();
    let r = fit(&obj, &FitOptions::default()).unwrap();
    assert!(r.converged, "{}", r.reason);
    r
}

/// σ within 10 % of the true marginal σ and the lag-1 autocorrelation within 0.06 of ρ, for
/// white noise and AR(1) noise with ρ = 0.5 and 0.8, five seeds each. About 3000 baseline
/// points: σ scatters by sqrt((1 + ρ²)/(1 − ρ²)/(2 · 0.97 n)) ≤ 2.8 % (ρ = 0.8), ρ̂ by
/// sqrt((1 − ρ²)/n) ≤ 0.018, so both tolerances are above 3.5 of those spreads. The old
/// second-difference estimate is far off for correlated noise (it sees only the
/// high-frequency part: 0.38 σ at ρ = 0.8), which the test shows too.
#[test]
fn baseline_noise_recovers_sigma_and_rho_of_correlated_noise() {
    let (clean, _) = clean_curve();
    for rho in [0.0, 0.5, 0.8] {
        for seed in 0..5 {
            let c = noisy(&clean, rho, 100 + seed);
            let est = baseline_noise(&c);
            assert_eq!(est.method, NoiseMethod::Baseline);
            assert!(est.points > 2500, "{} baseline points", est.points);
            assert!(
                (est.sigma / SIGMA - 1.0).abs() < 0.10,
                "ρ = {rho}, seed {seed}: σ {:e} vs {SIGMA:e}",
                est.sigma
            );
            assert!(
                (est.autocorrelation[0] - rho).abs() < 0.06,
                "ρ = {rho}, seed {seed}: ρ̂ {:?}",
                est.autocorrelation
            );
            let old = adhfit::afm::noise_estimate(&c.force);
            if rho >= 0.8 {
                assert!(old < 0.5 * SIGMA, "second differences {old:e}");
            }
        }
    }
}

/// The standard error of E* against the scatter of E* over 40 independent realisations of
/// AR(1) noise: the empirical standard deviation of 40 values is itself uncertain by about
/// 1/sqrt(2 · 39) = 11 %, so the mean reported (corrected) standard error must be within
/// 35 % (3 of those) of it, for white noise and ρ = 0.5 and 0.8. The white-noise standard
/// error (the corrected one divided by the reported `std_error_inflation`) is off by
/// sqrt((1 + ρ)/(1 − ρ)) = 1.73 and 3: the corrected one must be closer to the scatter, by at
/// least a factor 2 in log ratio at ρ = 0.8.
#[test]
fn inflated_std_error_matches_the_scatter_of_e_star() {
    let (clean, sc) = clean_curve();
    for rho in [0.0, 0.5, 0.8] {
        let mut values = Vec::new();
        let (mut se, mut se_white) = (0.0, 0.0);
        for seed in 0..REALISATIONS as u64 {
            let r = fit_e_star(noisy(&clean, rho, 1000 + seed), &sc);
            let e = &r.parameters[0].1;
            let infl = r.nuisance[0].1.std_error_inflation;
            values.push(e.value);
            se += e.std_error.unwrap() / REALISATIONS as f64;
            se_white += e.std_error.unwrap() / infl / REALISATIONS as f64;
        }
        let n = values.len() as f64;
        let mean = values.iter().sum::<f64>() / n;
        let sd = (values.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (n - 1.0)).sqrt();
        let (lc, lw) = ((se / sd).ln(), (se_white / sd).ln());
        eprintln!("ρ = {rho}: scatter {sd:.4e}, corrected se {se:.4e}, white se {se_white:.4e}");
        assert!(
            (se / sd - 1.0).abs() < 0.35,
            "ρ = {rho}: corrected se {se:e} vs scatter {sd:e}"
        );
        if rho > 0.0 {
            assert!(lc.abs() < lw.abs(), "ρ = {rho}: corrected {lc}, white {lw}");
        }
        if rho >= 0.8 {
            assert!(
                2.0 * lc.abs() < lw.abs(),
                "ρ = {rho}: corrected {lc}, white {lw}"
            );
        }
    }
}
