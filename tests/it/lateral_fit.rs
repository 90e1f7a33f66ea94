//! Lateral force records as fit experiments (docs/model.md §10): twin experiments from synthetic
//! records with noise, offsets and initial forces, fitted through the plan as `adhfit fit
//! --lateral` does. The truth is the paper's silica pair (docs/model.md §8: G_eff = 5.838 GPa,
//! µ = 0.3, F_L = 5 nN); recovered values must lie within 3 standard errors of it, and what
//! the data cannot tell must be said.

use std::path::{Path, PathBuf};

use adhfit::afm::{
    synthesize, synthesize_lateral, write_lateral_csv, LateralSynthOptions, SynthOptions,
};
use adhfit::contact::{Model, Params};
use adhfit::fit::{
    fit_curves, initial_coordinates, FitModel, FitPlan, FitReport, LateralOptions, Quantity,
    Verdict,
};
use adhfit::io::Scenario;

fn root(p: &str) -> String {
    format!("{}/{p}", env!("CARGO_MANIFEST_DIR"))
}

fn scenario() -> PathBuf {
    PathBuf::from(root("data/scenarios/paper_silica.toml"))
}

/// The paper's silica parameters.
fn silica() -> Params<f64> {
    let sc = Scenario::load(&scenario()).unwrap();
    sc.scene(Model::AD2).unwrap().params
}

/// Records of `model` at `loads` with 20 pN noise, a 0.3 nN offset and 1 nN initial force,
/// written to `dir/name`; amplitude 0.3 nm (a few times F_c/k_eff at these loads), 2 cycles
/// of 400 points.
fn records(
    dir: &Path,
    name: &str,
    model: Model,
    loads: &[f64],
    within_contact: bool,
    k_lat: Option<f64>,
    seed: u64,
) -> PathBuf {
    let opts = LateralSynthOptions {
        loads: loads.to_vec(),
        within_contact,
        amplitude: 0.3e-9,
        cycles: 2,
        points_per_cycle: 400,
        k_lat,
        f_init: 1e-9,
        force_offset: 0.3e-9,
        noise: 20e-12,
        seed,
    };
    let recs = synthesize_lateral(&silica(), model, &opts).unwrap();
    let path = dir.join(name);
    let mut f = std::fs::File::create(&path).unwrap();
    write_lateral_csv(&recs, &mut f).unwrap();
    path
}

/// The plan of `adhfit fit --scenario paper_silica --lateral FILES [--k-lat K] --free FREE
/// --model MODEL`.
fn plan(files: Vec<PathBuf>, k_lat: Option<f64>, free: &[Quantity], model: FitModel) -> FitPlan {
    FitPlan {
        scenario: Some(scenario()),
        lateral: LateralOptions {
            files,
            k_lat,
            ..LateralOptions::default()
        },
        free: free.to_vec(),
        model: Some(model),
        ..FitPlan::default()
    }
}

fn fit(plan: &FitPlan) -> FitReport {
    let prepared = plan.prepare().unwrap();
    fit_curves(&prepared, Vec::new()).unwrap().report
}

/// Asserts that `name` is within 3 standard errors of `truth` (and has an error).
fn within_3_se(r: &FitReport, name: &str, truth: f64) {
    let (_, e) = r
        .parameters
        .iter()
        .find(|(n, _)| n == name)
        .unwrap_or_else(|| panic!("{name} not fitted"));
    let se = e
        .std_error
        .unwrap_or_else(|| panic!("{name} has no error: {:?}", r.warnings));
    assert!(
        (e.value - truth).abs() <= 3.0 * se,
        "{name} = {:e} ± {se:e}, truth {truth:e}; {:?}",
        e.value,
        r.warnings
    );
}

fn correlation(r: &FitReport, a: &str, b: &str) -> f64 {
    let i = r.free.iter().position(|n| n == a).unwrap();
    let j = r.free.iter().position(|n| n == b).unwrap();
    r.correlation[i][j]
}

/// (a) k_lat known, three loads: G_eff and µ within 3 standard errors, a good fit whose
/// residuals match the noise.
#[test]
fn known_lever_three_loads_recovers_g_eff_and_mu() {
    let dir = tempfile::tempdir().unwrap();
    let p = silica();
    for seed in [1, 2] {
        let f = records(
            dir.path(),
            "a.csv",
            Model::AD2,
            &[20e-9, 50e-9, 100e-9],
            false,
            Some(150.0),
            seed,
        );
        let free = [Quantity::GEff, Quantity::Mu];
        let r = fit(&plan(
            vec![f],
            Some(150.0),
            &free,
            FitModel::Preset(Model::AD2),
        ));
        assert_eq!(r.status, Verdict::Good, "{:?}", r.warnings);
        within_3_se(&r, "G_eff", p.g_eff);
        within_3_se(&r, "mu", p.mu);
        assert_eq!(r.experiments.len(), 3, "one experiment per fresh contact");
        for e in &r.experiments {
            assert_eq!(e.kind, "lateral_curve");
            // White noise of 20 pN: the RMS is σ to within a few percent (n = 801).
            assert!((e.rms / 20e-12 - 1.0).abs() < 0.1, "rms {:e}", e.rms);
            assert!(e.r2.unwrap() > 0.999);
            let l = e.lateral.as_ref().unwrap();
            assert_eq!((l.k_lat_n_m, l.k_lat_from), (Some(150.0), "fit"));
            for rec in &l.records {
                // Loading branch: F_c = µ (F_N + F_L) (docs/model.md §10) at the fitted µ.
                assert_eq!(rec.branch, "loading");
                let mu = r.parameters[1].1.value;
                let f_c = mu * (rec.load_n + p.f_l);
                assert!((rec.friction_n / f_c - 1.0).abs() < 1e-9);
                // The offset is recovered to well within the noise.
                assert!((rec.force_offset_n - 0.3e-9).abs() < 5e-12);
                // 1/k_eff = 1/k_T + 1/k_lat.
                let k_eff = 1.0 / (1.0 / rec.contact_stiffness_n_m + 1.0 / 150.0);
                assert!((rec.stick_slope_n_m / k_eff - 1.0).abs() < 1e-12);
            }
            assert!((l.initial_force_n - 1e-9).abs() < 0.05e-9, "{l:?}");
        }
    }
}

/// (b) k_lat free, three loads spread widely: G_eff, µ and k_lat within 3 standard errors,
/// with their strong correlation reported.
#[test]
fn free_lever_wide_loads_separates_g_eff_and_k_lat() {
    let dir = tempfile::tempdir().unwrap();
    let p = silica();
    let f = records(
        dir.path(),
        "b.csv",
        Model::AD2,
        &[5e-9, 60e-9, 500e-9],
        false,
        Some(150.0),
        3,
    );
    let free = [Quantity::GEff, Quantity::Mu, Quantity::KLat];
    let r = fit(&plan(vec![f], None, &free, FitModel::Preset(Model::AD2)));
    assert!(r.converged, "{:?}", r.warnings);
    within_3_se(&r, "G_eff", p.g_eff);
    within_3_se(&r, "mu", p.mu);
    within_3_se(&r, "k_lat", 150.0);
    let rho = correlation(&r, "G_eff", "k_lat");
    assert!(rho < -0.9, "ρ(G_eff, k_lat) = {rho}");
    assert!(
        r.warnings
            .iter()
            .any(|w| w.contains("G_eff and k_lat are strongly correlated")),
        "{:?}",
        r.warnings
    );
}

/// (c) k_lat free, one load: the report says G_eff and k_lat are not separable, and the
/// verdict is poor.
#[test]
fn free_lever_one_load_is_not_separable() {
    let dir = tempfile::tempdir().unwrap();
    let f = records(
        dir.path(),
        "c.csv",
        Model::AD2,
        &[50e-9],
        false,
        Some(150.0),
        4,
    );
    let free = [Quantity::GEff, Quantity::Mu, Quantity::KLat];
    let r = fit(&plan(vec![f], None, &free, FitModel::Preset(Model::AD2)));
    assert_eq!(r.status, Verdict::Poor);
    assert!(
        r.reasons
            .iter()
            .any(|w| w.starts_with("rank_deficient: G_eff and k_lat are not separable")),
        "{:?}",
        r.reasons
    );
    // µ is still determined by the plateaus.
    within_3_se(&r, "mu", silica().mu);
}

/// (d) One contact through 20 → 50 → 100 → 50 → 20 nN: the lowered loads sit on the AD
/// unloading branch, where AD1 (F_c = µ F_H, remembering the maximum load) and AD2 (F_c =
/// µ (F_N + F_L)) differ. `auto` fits both: records made with one limit reject the other by
/// a ΔBIC far beyond 10 (very strong evidence), and the cost ratio says so.
#[test]
fn a_load_sequence_tells_ad1_from_ad2() {
    let dir = tempfile::tempdir().unwrap();
    let loads = [20e-9, 50e-9, 100e-9, 50e-9, 20e-9];
    for (made, other) in [(Model::AD2, "AD1"), (Model::AD1, "AD2")] {
        let f = records(dir.path(), "d.csv", made, &loads, true, None, 5);
        let free = [Quantity::GEff, Quantity::Mu];
        let r = fit(&plan(vec![f], None, &free, FitModel::Auto));
        let sel = r.model_selection.as_ref().unwrap();
        assert_eq!(sel.chosen, made.to_string());
        assert_eq!(r.model, made.to_string());
        let wrong = sel.candidates.iter().find(|c| c.model == other).unwrap();
        assert!(wrong.delta_bic.is_none_or(|d| d > 10.0), "{wrong:?}");
        assert!(sel.cost_ratio.unwrap() > 10.0, "{sel:?}");
        assert_eq!(r.status, Verdict::Good, "{:?}", r.warnings);
        within_3_se(&r, "G_eff", silica().g_eff);
        within_3_se(&r, "mu", silica().mu);
        let l = r.experiments[0].lateral.as_ref().unwrap();
        let branches: Vec<&str> = l.records.iter().map(|x| x.branch).collect();
        assert_eq!(
            branches,
            ["loading", "loading", "loading", "unloading", "unloading"]
        );
        assert!(!r.warnings.iter().any(|w| w.contains("loading branch")));
    }
}

/// Loading-branch records cannot tell the limits apart: the costs are the same, and the
/// report says which protocol would tell them.
#[test]
fn loading_only_records_cannot_tell_the_limits() {
    let dir = tempfile::tempdir().unwrap();
    let f = records(
        dir.path(),
        "e.csv",
        Model::AD1,
        &[20e-9, 50e-9, 100e-9],
        true,
        None,
        6,
    );
    let free = [Quantity::GEff, Quantity::Mu];
    let r = fit(&plan(vec![f], None, &free, FitModel::Auto));
    let ratio = r.model_selection.as_ref().unwrap().cost_ratio.unwrap();
    assert!((ratio - 1.0).abs() < 1e-6, "cost ratio {ratio}");
    assert!(
        r.warnings
            .iter()
            .any(|w| w.contains("cannot tell the friction limits apart")
                && w.contains("lower the load within one contact")),
        "{:?}",
        r.warnings
    );
}

/// (e) One AFM session: two normal force curves (0.5 and 1 µN, 2 nN noise) and lateral
/// records at three loads with a known lever calibrate all six parameters a_F0, F_L, k_H,
/// E*, G_eff and µ.
#[test]
fn a_joint_session_recovers_all_six_parameters() {
    let dir = tempfile::tempdir().unwrap();
    let p = silica();
    let curves: Vec<_> = [(0.5e-6, 11), (1e-6, 12)]
        .into_iter()
        .map(|(max_load, seed)| {
            let opts = SynthOptions {
                max_load,
                points: 1000,
                noise: 2e-9,
                seed,
                contact_offset: 2e-9,
                force_offset: 1e-9,
                ..SynthOptions::default()
            };
            synthesize(&format!("curve{seed}"), &p, Model::AD2.normal, &opts).unwrap()
        })
        .collect();
    let f = records(
        dir.path(),
        "joint.csv",
        Model::AD2,
        &[20e-9, 50e-9, 100e-9],
        false,
        Some(150.0),
        7,
    );
    let free = [
        Quantity::AF0,
        Quantity::FL,
        Quantity::KH,
        Quantity::EStar,
        Quantity::GEff,
        Quantity::Mu,
    ];
    let plan = plan(vec![f], Some(150.0), &free, FitModel::Preset(Model::AD2));
    let prepared = plan.prepare().unwrap();
    let r = fit_curves(&prepared, curves).unwrap().report;
    assert!(r.converged, "{:?}", r.warnings);
    let k_h = p.w / (p.a_f0 * p.f_l);
    for (name, truth) in [
        ("a_F0", p.a_f0),
        ("F_L", p.f_l),
        ("k_H", k_h),
        ("E_star", p.e_star),
        ("G_eff", p.g_eff),
        ("mu", p.mu),
    ] {
        within_3_se(&r, name, truth);
    }
    let kinds: Vec<&str> = r.experiments.iter().map(|e| e.kind).collect();
    assert_eq!(
        kinds,
        [
            "force_curve",
            "force_curve",
            "lateral_curve",
            "lateral_curve",
            "lateral_curve"
        ]
    );
}

/// Dual Jacobians of lateral experiments (parameters, lever, initial force; the offsets in
/// closed form) equal central differences to 1e-6 of each column's largest entry, at a point
/// where no sample is within 1e-4 F_c of a stick/slip switch (checked here from the f64
/// path, so the differences stay on one smooth piece).
#[test]
fn lateral_jacobians_equal_central_differences() {
    let dir = tempfile::tempdir().unwrap();
    let f = records(
        dir.path(),
        "j.csv",
        Model::AD1,
        &[20e-9, 100e-9, 50e-9],
        true,
        Some(150.0),
        8,
    );
    let free = [
        Quantity::GEff,
        Quantity::Mu,
        Quantity::KLat,
        Quantity::FL,
        Quantity::EStar,
        Quantity::KH,
    ];
    let plan = plan(vec![f], None, &free, FitModel::Preset(Model::AD1));
    let prepared = plan.prepare().unwrap();
    let (obj, opts) = prepared.objective_for(Vec::new()).unwrap();
    let mut u = initial_coordinates(&obj, &opts);
    // Off the guess, so nothing sits where the data put it.
    for (i, d) in [0.03, -0.02, 0.05, 0.01, -0.01, 0.02].iter().enumerate() {
        u[i] += d;
    }
    assert!(kink_margin(&obj, &u) > 1e-4, "a sample sits at a switch");
    let (_, jd) = obj.jacobian(&u).unwrap();
    let jf = obj.jacobian_fd(&u, 1e-6).unwrap();
    let rows = vec![true; obj.rows()];
    let worst = crate::objective::compare(&jd, &jf, &rows);
    assert!(worst < 1e-6, "worst {worst:e}");
    // The comparison can fail: a dropped or scaled column does.
    for j in 0..obj.cols() {
        let mut off = jd.clone();
        off.iter_mut().for_each(|r| r[j] *= 1.0 + 1e-4);
        let scale = jf.iter().map(|r| r[j].abs()).fold(0.0, f64::max);
        if scale > 0.0 {
            assert!(
                crate::objective::compare(&off, &jf, &rows) > 1e-5,
                "column {j}"
            );
        }
    }
}

/// The smallest distance, relative to F_c, of any sample's trial force (or a load change's
/// kept force) from the friction limit: how far every sample is from a stick/slip switch.
fn kink_margin(obj: &adhfit::fit::Objective, u: &[f64]) -> f64 {
    use adhfit::contact::{lateral_path, LateralContact};
    let p = obj.params(u);
    let mut margin = f64::INFINITY;
    for (k, e) in obj.experiments.iter().enumerate() {
        let t = e.lateral().unwrap();
        let v = obj.nuisance_values(k, u)[0];
        let recs = t.contact.records();
        let first = adhfit::contact::LoadControl::fresh(obj.model().normal)
            .hold(&p, recs[0].load)
            .unwrap();
        let fc1 = adhfit::contact::friction_force(&p, obj.model().limit, &first);
        let f_init = fc1 * v.tanh();
        let k_lat = t.k_lat.or(Some(p.k_lat).filter(|k| k.is_finite()));
        let contact = LateralContact {
            f_init,
            records: &recs,
        };
        let resp = lateral_path(&p, obj.model(), k_lat, &contact).unwrap();
        let mut prev: Option<(f64, f64)> = None;
        for (rec, r) in recs.iter().zip(&resp) {
            let (mut x0, mut f0) = prev.unwrap_or((rec.x[0], f_init));
            margin = margin.min((f0.abs() - r.f_c).abs() / r.f_c);
            for (&x, &f) in rec.x.iter().zip(&r.force) {
                let trial = f0 - r.k_eff * (x - x0);
                if x != x0 {
                    margin = margin.min((trial.abs() - r.f_c).abs() / r.f_c);
                }
                (x0, f0) = (x, f);
            }
            prev = Some((x0, f0));
        }
    }
    margin
}

/// Loops whose amplitude is below the stick range (A < F_c/k_eff: every sample sticks) show
/// k_eff but not F_c, which they bound only from below (a limit that clips the loop's noisy
/// extremes fits as well as the true one): G_eff is determined, the fit is poor, and the
/// report says why.
#[test]
fn loops_that_never_slide_leave_mu_undetermined() {
    let dir = tempfile::tempdir().unwrap();
    let opts = LateralSynthOptions {
        loads: vec![20e-9, 50e-9],
        amplitude: 0.01e-9,
        noise: 20e-12,
        ..LateralSynthOptions::default()
    };
    let p = silica();
    let recs = synthesize_lateral(&p, Model::AD2, &opts).unwrap();
    // The premise: at 20 nN, F_c/k_eff is far above the amplitude.
    let k_t = 8.0 * p.g_eff * (p.r_eff * ((20e-9 + p.f_l) / p.hertz_k()).powf(2.0 / 3.0)).sqrt();
    assert!(p.mu * (20e-9 + p.f_l) / k_t > 2.0 * opts.amplitude);
    let path = dir.path().join("stick.csv");
    write_lateral_csv(&recs, &mut std::fs::File::create(&path).unwrap()).unwrap();
    let free = [Quantity::GEff, Quantity::Mu];
    let r = fit(&plan(vec![path], None, &free, FitModel::Preset(Model::AD2)));
    assert_eq!(r.status, Verdict::Poor);
    within_3_se(&r, "G_eff", p.g_eff);
    assert!(
        r.reasons
            .iter()
            .any(|w| w.starts_with("undetermined: no lateral record slides")),
        "{:?}",
        r.reasons
    );
}
