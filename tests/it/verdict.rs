//! Verdicts of issue 13 (`fit::verdict`): every reason triggered by a curve made for it, the
//! JSON `status` and `reasons`, and the exit codes 0 (good), 3 (poor), 1 (failed) with
//! `--accept-poor`.

use adhfit::afm::{synthesize, ForceCurve, SynthOptions};
use adhfit::contact::Model;
use adhfit::fit::{fit, Bounds, FitModel, FitPlan, FitReport, QualityTerms, Quantity, Verdict};
use adhfit::io::Scenario;
use predicates::prelude::*;

const SILICA: &str = "data/scenarios/paper_silica.toml";
const CURVE_1UN: &str = "data/curves/silica_1uN.csv";

fn root(p: &str) -> String {
    format!("{}/{p}", env!("CARGO_MANIFEST_DIR"))
}

/// An AnD curve of the silica scenario with 2 nN noise (as the shipped curves), contact at 0.
fn curve(seed: u64) -> ForceCurve {
    let sc = Scenario::load(root(SILICA).as_ref()).unwrap();
    let p = sc.scene(Model::AND).unwrap().params;
    let opts = SynthOptions {
        points: 400,
        noise: 2e-9,
        seed,
        ..SynthOptions::default()
    };
    synthesize("synthetic", &p, Model::AND.normal, &opts).unwrap()
}

/// The points of `c` that `keep` keeps (on each segment).
fn only(c: &ForceCurve, keep: impl Fn(usize, f64) -> bool) -> ForceCurve {
    let mut h = Vec::new();
    let mut f = Vec::new();
    let mut retract_start = 0;
    for i in 0..c.h.len() {
        if i == c.retract_start {
            retract_start = h.len();
        }
        if keep(i, c.h[i]) {
            h.push(c.h[i]);
            f.push(c.force[i]);
        }
    }
    ForceCurve::new("cut", h, f, retract_start).unwrap()
}

/// The report of an AnD fit of `curves` on the silica scenario freeing `free`.
fn fit_with(plan: FitPlan, curves: Vec<ForceCurve>) -> FitReport {
    let prepared = plan.prepare().unwrap();
    let (obj, opts) = prepared.objective_for(curves).unwrap();
    fit(&obj, &opts).unwrap()
}

fn plan(free: &[Quantity]) -> FitPlan {
    FitPlan {
        scenario: Some(root(SILICA).into()),
        model: Some(FitModel::Preset(Model::AND)),
        free: free.to_vec(),
        ..FitPlan::default()
    }
}

/// The names that open the reasons.
fn reasons(r: &FitReport) -> Vec<&str> {
    (r.reasons.iter())
        .map(|s| s.split_once(':').unwrap().0)
        .collect()
}

/// Every reason is also a warning, and the JSON carries both keys.
fn consistent(r: &FitReport) {
    for reason in &r.reasons {
        let (_, text) = reason.split_once(": ").unwrap();
        assert!(r.warnings.iter().any(|w| w == text), "{reason}");
    }
    let v = serde_json::to_value(r).unwrap();
    assert_eq!(v["status"], r.status.name());
    assert_eq!(v["reasons"].as_array().unwrap().len(), r.reasons.len());
    assert!(v["converged"].is_boolean() && v["warnings"].is_array());
}

#[test]
fn a_clean_fit_is_good_with_no_reasons() {
    let r = fit_with(plan(&[Quantity::EStar, Quantity::FL]), vec![curve(1)]);
    consistent(&r);
    assert_eq!(r.status, Verdict::Good, "{:?}", r.warnings);
    assert!(r.reasons.is_empty());
    assert!(r.table().contains("verdict: good"));
}

#[test]
fn not_converging_fails() {
    let mut p = plan(&[Quantity::EStar, Quantity::FL]);
    p.max_iterations = Some(1);
    let r = fit_with(p, vec![curve(2)]);
    consistent(&r);
    assert!(!r.converged);
    assert_eq!(r.status, Verdict::Failed);
    assert!(reasons(&r).contains(&"not_converged"), "{:?}", r.reasons);
}

#[test]
fn a_bound_that_binds_is_poor() {
    let mut p = plan(&[Quantity::EStar, Quantity::FL]);
    p.bounds = vec![(Quantity::FL, Bounds { lo: 1e-9, hi: 2e-9 })];
    let r = fit_with(p, vec![curve(3)]);
    consistent(&r);
    assert_eq!(r.status, Verdict::Poor);
    assert_eq!(reasons(&r), ["at_bound"], "{:?}", r.reasons);
    assert!(r.reasons[0].contains("F_L = 2.0000e-9"), "{:?}", r.reasons);
    assert!(r.table().contains("verdict: poor (1 reason: at_bound)"));
}

#[test]
fn a_parameter_the_data_do_not_determine_is_poor() {
    // mu: normal force curves carry no information on friction.
    let r = fit_with(plan(&[Quantity::EStar, Quantity::Mu]), vec![curve(4)]);
    consistent(&r);
    assert_eq!(r.status, Verdict::Poor);
    assert!(reasons(&r).contains(&"undetermined"), "{:?}", r.reasons);
}

#[test]
fn a_misfit_beyond_the_noise_is_a_warning_with_its_size_and_poor_when_strict() {
    // The curve's noise is 2 nN; weighed as if it were 0.2 nN its RMS is 10× the noise. Since
    // issue 24 the values of such a fit count as usable (a determined minimum): the misfit
    // is a warning that gives its size; `--strict` (today's reading before) makes it poor.
    let mut p = plan(&[Quantity::EStar, Quantity::FL]);
    p.curve.noise = Some(2e-10);
    let r = fit_with(p.clone(), vec![curve(5)]);
    consistent(&r);
    assert_eq!(r.status, Verdict::Good, "{:?}", r.reasons);
    let w = (r.warnings.iter()).find(|w| w.contains("the model does not describe this curve"));
    assert!(
        w.is_some_and(|w| w.contains("× the noise estimate 2.000e-10 N")),
        "{:?}",
        r.warnings
    );
    p.strict = true;
    let r = fit_with(p, vec![curve(5)]);
    consistent(&r);
    assert_eq!(r.status, Verdict::Poor);
    assert_eq!(reasons(&r), ["misfit"], "{:?}", r.reasons);
    assert!(r.reasons[0].contains("× the noise estimate 2.000e-10 N"));
}

#[test]
fn few_points_in_contact_are_poor() {
    // The baseline and only the first few points past the contact point (h = 0).
    let c = curve(6);
    let step = c.h[1] - c.h[0];
    let cut = only(&c, |_, h| h < step.abs());
    let r = fit_with(plan(&[Quantity::EStar]), vec![cut]);
    consistent(&r);
    assert!(reasons(&r).contains(&"few_in_contact"), "{:?}", r.reasons);
    assert_eq!(r.status, Verdict::Poor);
    // The handful of points does not hold E* either: it runs off to 0.
    assert!(reasons(&r).contains(&"ran_away"), "{:?}", r.reasons);
}

#[test]
fn a_parameter_that_runs_away_is_poor() {
    // Baseline up to 0.2 nm before contact: E* is free to run off (to 1e28 Pa).
    let c = curve(8);
    let cut = only(&c, |_, h| h < -2e-10);
    let r = fit_with(plan(&[Quantity::EStar]), vec![cut]);
    consistent(&r);
    assert!(reasons(&r).contains(&"ran_away"), "{:?}", r.reasons);
    assert!(r
        .reasons
        .iter()
        .any(|x| x.starts_with("ran_away: E_star ran away")));
    assert_eq!(r.status, Verdict::Poor);
}

#[test]
fn a_rank_deficient_fit_is_poor() {
    // Only points well in contact (F_L is a force offset there) and a critical velocity (which
    // fixes W = k_H a_F0 F_L): only combinations of F_L and k_H are determined.
    fit_cmd(&[
        "--free",
        "F_L,k_H",
        "--vcrit",
        "0.05",
        "--segment",
        "approach",
    ])
    .args(["--force-window", "1e-7:inf", "--json"])
    .assert()
    .code(3)
    .stdout(predicate::str::contains(
        "rank_deficient: the data determine only combinations of F_L, k_H",
    ));
}

#[test]
fn a_contact_point_outside_the_data_is_poor() {
    // Only points well in contact: the curve does not show where contact begins.
    let c = curve(7);
    let deepest = c.h.iter().fold(f64::NEG_INFINITY, |a, &h| a.max(h));
    let cut = only(&c, |_, h| h > 0.3 * deepest);
    let r = fit_with(plan(&[Quantity::EStar]), vec![cut]);
    consistent(&r);
    assert!(
        reasons(&r).contains(&"contact_outside_data"),
        "{:?}",
        r.reasons
    );
    assert_eq!(r.status, Verdict::Poor);
}

#[test]
fn a_range_holding_only_baseline_is_poor() {
    // Only baseline points, 0.5 nm and more before contact (a_F0 = 0.34 nm): the fit puts the
    // contact point past the data, and no fitted point is in contact.
    let c = curve(8);
    let cut = only(&c, |_, h| h < -5e-10);
    let r = fit_with(plan(&[Quantity::EStar]), vec![cut]);
    consistent(&r);
    assert!(reasons(&r).contains(&"baseline_only"), "{:?}", r.reasons);
    assert_eq!(r.status, Verdict::Poor);
}

fn adhfit() -> assert_cmd::Command {
    let mut c = assert_cmd::Command::cargo_bin("adhfit").unwrap();
    c.current_dir(env!("CARGO_MANIFEST_DIR"));
    c
}

fn fit_cmd(extra: &[&str]) -> assert_cmd::Command {
    let mut c = adhfit();
    c.args(["fit", CURVE_1UN, "--scenario", SILICA, "--quiet"])
        .args(extra);
    c
}

#[test]
fn exit_codes_follow_the_verdict() {
    // Good: 0, nothing on stderr.
    fit_cmd(&["--free", "a_F0,F_L,E_star"])
        .assert()
        .code(0)
        .stderr(predicate::str::is_empty());
    // Poor: 3, and said on stderr; --accept-poor: 0, still said.
    let bound = ["--free", "a_F0,F_L", "--bounds", "F_L=1e-9:3e-9"];
    fit_cmd(&bound)
        .assert()
        .code(3)
        .stderr(predicate::str::contains(
            "verdict: poor (1 reason: at_bound)",
        ));
    let mut args = bound.to_vec();
    args.push("--accept-poor");
    fit_cmd(&args)
        .assert()
        .code(0)
        .stderr(predicate::str::contains("at_bound: F_L"));
    // Failed: 1, also with --accept-poor.
    fit_cmd(&[
        "--free",
        "a_F0,F_L,E_star",
        "--max-iterations",
        "1",
        "--accept-poor",
    ])
    .assert()
    .code(1)
    .stderr(
        predicate::str::contains("verdict: failed").and(predicate::str::contains(
            "not_converged: the optimiser did not converge",
        )),
    );
    // The JSON on stdout holds the verdict.
    let out = fit_cmd(&bound).arg("--json").assert().code(3);
    let v: serde_json::Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
    assert_eq!(v["status"], "poor");
    assert!(v["reasons"][0]
        .as_str()
        .unwrap()
        .starts_with("at_bound: F_L"));
}

#[test]
fn a_batch_exits_with_its_worst_verdict() {
    let dir = tempfile::tempdir().unwrap();
    let summary = dir.path().join("s.csv");
    let batch = |extra: &[&str]| {
        let mut c = adhfit();
        c.args(["fit", "--batch", "--jobs", "2", "--scenario", SILICA])
            .args(["data/curves/silica_0.5uN.csv", "data/curves/silica_2uN.csv"])
            .args(extra);
        c
    };
    batch(&["--free", "a_F0,F_L,E_star"])
        .assert()
        .code(0)
        .stdout(predicate::str::contains(
            "2 curves: 2 good, 0 poor, 0 failed (2 converged, 0 not)",
        ));
    let bound = ["--free", "a_F0,F_L", "--bounds", "F_L=1e-9:3e-9", "--force"];
    batch(&bound)
        .arg("--summary")
        .arg(&summary)
        .assert()
        .code(3)
        .stdout(predicate::str::contains("0 good, 2 poor, 0 failed"))
        .stderr(predicate::str::contains(
            "silica_2uN.csv: poor: at_bound: F_L",
        ));
    let mut r = csv::Reader::from_path(&summary).unwrap();
    let h = r.headers().unwrap().clone();
    let col = |name: &str| h.iter().position(|x| x == name).unwrap();
    let (status, verdict, why) = (col("status"), col("verdict"), col("reasons"));
    for row in r.records() {
        let row = row.unwrap();
        assert_eq!(&row[status], "converged");
        assert_eq!(&row[verdict], "poor");
        let why: Vec<String> = serde_json::from_str(&row[why]).unwrap();
        assert!(why[0].starts_with("at_bound: F_L"), "{why:?}");
    }
    let mut args = bound.to_vec();
    args.push("--accept-poor");
    batch(&args).assert().code(0);
}

/// The silica scenario with `from` replaced by `to` (e.g. a value set to 0), in `dir`.
fn scenario_with(dir: &std::path::Path, from: &str, to: &str) -> std::path::PathBuf {
    let text = std::fs::read_to_string(root(SILICA)).unwrap();
    assert!(text.contains(from), "{from}");
    let p = dir.join("scenario.toml");
    std::fs::write(&p, text.replace(from, to)).unwrap();
    p
}

#[test]
fn a_zero_start_the_data_do_not_move_is_poor() {
    // µ = 0 in the scenario: ln µ has no start, the fit starts it from the stand-in 0.3, and
    // a normal force curve cannot move it (it carries no friction).
    let dir = tempfile::tempdir().unwrap();
    let sc = scenario_with(
        dir.path(),
        "friction_coefficient = 0.3",
        "friction_coefficient = 0.0",
    );
    let mut p = plan(&[Quantity::EStar, Quantity::Mu]);
    p.scenario = Some(sc);
    let r = fit_with(p, vec![curve(11)]);
    consistent(&r);
    assert_eq!(r.status, Verdict::Poor);
    assert!(reasons(&r).contains(&"zero_start"), "{:?}", r.reasons);
    let mu = &r.parameters.iter().find(|(n, _)| n == "mu").unwrap().1;
    assert_eq!((mu.initial, mu.value), (0.3, 0.3));
    // Never "ran away from its start (0 → 0)".
    assert!(r
        .warnings
        .iter()
        .all(|w| !w.contains("0.0000e0 → 0.0000e0")));
}

#[test]
fn a_zero_in_the_scenario_starts_from_the_data() {
    // F_L = 0 in the scenario and a jump-in hidden in the 2 nN noise (F_L = 5 nN < 5σ): F_L
    // starts from the largest depth the noise can hide, 2.5σ, not from 0 (where ln F_L would
    // be stuck), and the curve pulls it to its true 5 nN.
    let dir = tempfile::tempdir().unwrap();
    let sc = scenario_with(
        dir.path(),
        "adhesion_force_n = 5e-9 ",
        "adhesion_force_n = 0.0 ",
    );
    let mut p = plan(&[Quantity::EStar, Quantity::FL]);
    p.scenario = Some(sc);
    let r = fit_with(p, vec![curve(12)]);
    consistent(&r);
    let fl = &r.parameters.iter().find(|(n, _)| n == "F_L").unwrap().1;
    let sigma = r.nuisance[0].1.noise;
    assert!(
        (fl.initial / (2.5 * sigma) - 1.0).abs() < 1e-9,
        "{:e}",
        fl.initial
    );
    let se = fl.std_error.unwrap();
    assert!(
        (fl.value - 5e-9).abs() < 4.0 * se,
        "F_L {:e} ± {se:e}",
        fl.value
    );
    assert!(
        r.warnings.iter().all(|w| !w.contains("no start")),
        "{:?}",
        r.warnings
    );
    assert_eq!(r.status, Verdict::Good, "{:?}", r.reasons);
}

#[test]
fn the_tabor_parameter_is_reported_with_adhesion_and_warns_in_jkr() {
    // The silica curve: μ_T = (R W_a²/(E*² a_F0³))^{1/3} with W_a = F_L/(2πR), from the
    // fitted values, and DMT (the paper's values give 0.0265).
    // (a_F0 stays the scenario's: the 400-point curve has hardly a point in its 0.34 nm
    // range, so a free a_F0 would be undetermined, and so would μ_T.)
    let r = fit_with(plan(&[Quantity::EStar, Quantity::FL]), vec![curve(13)]);
    let t = r.tabor.as_ref().expect("adhesion is fitted");
    let v = |n: &str| r.parameters.iter().find(|(x, _)| x == n).unwrap().1.value;
    let (fl, a, e) = (v("F_L"), 0.336e-9_f64, v("E_star"));
    let w_a = fl / (2.0 * std::f64::consts::PI * 0.6e-6);
    let mu = (0.6e-6 * w_a * w_a / (e * e * a.powi(3))).cbrt();
    assert!((t.value - mu).abs() < 1e-9 * mu, "{} vs {mu}", t.value);
    assert!(
        t.value < 0.1 && serde_json::to_value(t).unwrap()["regime"] == "dmt",
        "{t:?} {:?}",
        r.parameters
    );
    assert!(r.warnings.iter().all(|w| !w.contains("JKR")));
    // No adhesion free: no Tabor parameter.
    assert!(fit_with(plan(&[Quantity::EStar]), vec![curve(13)])
        .tabor
        .is_none());
    // A soft sample (E = 3.9 MPa, E* = 2.0 MPa) with the same adhesion is deep in JKR: the
    // true μ_T = 0.0265 × (38.6 GPa / 2.0 MPa)^{2/3} ≈ 19; the fit warns (the verdict stays
    // with the fit).
    let dir = tempfile::tempdir().unwrap();
    let sc = scenario_with(
        dir.path(),
        "youngs_modulus_pa = 75e9",
        "youngs_modulus_pa = 3.9e6",
    );
    let soft = Scenario::load(&sc).unwrap();
    let p = soft.scene(Model::AND).unwrap().params;
    let opts = SynthOptions {
        points: 400,
        noise: 1e-10,
        seed: 14,
        max_load: 2e-8,
        ..SynthOptions::default()
    };
    let c = synthesize("soft", &p, Model::AND.normal, &opts).unwrap();
    let mut pl = plan(&[Quantity::EStar, Quantity::FL]);
    pl.scenario = Some(sc);
    let truth = adhfit::fit::tabor(p.r_eff, p.e_star, p.f_l, p.a_f0).unwrap();
    assert!(truth.value > 5.0, "{}", truth.value);
    let r = fit_with(pl, vec![c]);
    let t = r.tabor.as_ref().unwrap();
    assert!(
        (t.value / truth.value - 1.0).abs() < 0.2,
        "{} vs {}",
        t.value,
        truth.value
    );
    assert!(
        r.warnings.iter().any(|w| w.contains("JKR regime")),
        "{:?}",
        r.warnings
    );
}

#[test]
fn the_quality_rating_follows_its_terms() {
    // A clean fit rates high; the same curve weighed with a 10× too small noise (misfit 10×,
    // q_fit = (1.5/10)² = 0.0225) rates low. Since issue 24 each rating is the weighted
    // geometric mean 10 q_fit^(2/5) (q_struct q_depth q_cover)^(1/5) of its terms (it was
    // 10 × their product).
    let mean = |t: &QualityTerms| {
        10.0 * t.misfit.powf(0.4) * (t.structure * t.depth * t.coverage).powf(0.2)
    };
    let good = fit_with(plan(&[Quantity::EStar, Quantity::FL]), vec![curve(15)]);
    let e = &good.experiments[0];
    let t = e.quality_terms.unwrap();
    assert!(e.quality.unwrap() >= 8.0, "{:?} {t:?}", e.quality);
    assert!((e.quality.unwrap() - mean(&t)).abs() <= 0.05 + 1e-12);
    assert_eq!(t.misfit, 1.0);
    let mut p = plan(&[Quantity::EStar, Quantity::FL]);
    p.curve.noise = Some(2e-10);
    let bad = fit_with(p, vec![curve(15)]);
    let tb = bad.experiments[0].quality_terms.unwrap();
    let rho = bad.experiments[0].rms / 2e-10;
    assert!((tb.misfit - (1.5 / rho).powi(2)).abs() < 1e-12);
    assert!((bad.experiments[0].quality.unwrap() - mean(&tb)).abs() <= 0.05 + 1e-12);
    // The misfit alone caps the rating at 10 (1.5/ρ)^(4/5) (the other terms are ≤ 1): 2.19
    // at ρ = 10.
    assert!(bad.experiments[0].quality.unwrap() <= 10.0 * (1.5 / rho).powf(0.8) + 0.05);
    // Depth: the largest fitted force above the baseline over σ, log10(s)/2 — the curve is
    // loaded to 1 µN with 2 nN noise: s ≈ 500, full marks.
    assert_eq!(t.depth, 1.0);
    // A failed fit rates 0.
    let mut p = plan(&[Quantity::EStar, Quantity::FL]);
    p.max_iterations = Some(1);
    let failed = fit_with(p, vec![curve(15)]);
    assert_eq!(failed.experiments[0].quality, Some(0.0));
}

#[test]
fn a_parameter_the_fixed_values_hold_at_zero_is_a_zero_start_not_a_runaway() {
    // F_L = 0 and W = 0 fixed: k_H = W/(a_F0 F_L) starts at 0 and ln k_H cannot move.
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(root(SILICA))
        .unwrap()
        .replace("adhesion_force_n = 5e-9 ", "adhesion_force_n = 0.0 ")
        .replace("hysteresis_energy_j = 0.5e-15", "hysteresis_energy_j = 0.0");
    let sc = dir.path().join("zero.toml");
    std::fs::write(&sc, text).unwrap();
    let mut p = plan(&[Quantity::EStar, Quantity::KH]);
    p.scenario = Some(sc);
    p.model = Some(FitModel::Preset(Model::AD2));
    let r = fit_with(p, vec![curve(16)]);
    consistent(&r);
    assert!(reasons(&r).contains(&"zero_start"), "{:?}", r.reasons);
    assert!(!reasons(&r).contains(&"ran_away"), "{:?}", r.reasons);
    assert_eq!(r.status, Verdict::Poor);
}
