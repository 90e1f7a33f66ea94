//! Fit defects of issue 11: bounds that bind, settings checked before fitting, the iteration
//! limit, implausible units, and the options no other test exercised (`--initial`,
//! `--starts`, `--noise`, `--retract-offset`, exit 1).

use std::path::{Path, PathBuf};

use adhfit::contact::Model;
use adhfit::fit::{
    fit, Bounds, Experiment, FitOptions, FitPlan, FitReport, Free, Objective, Quantity,
};
use adhfit::io::Scenario;

const SILICA: &str = "data/scenarios/paper_silica.toml";
const CURVE_1UN: &str = "data/curves/silica_1uN.csv";

/// A plan on the silica scenario freeing `free`, with `bounds`.
fn plan(free: &[Quantity], bounds: &[(Quantity, Bounds)]) -> FitPlan {
    FitPlan {
        scenario: Some(SILICA.into()),
        free: free.to_vec(),
        bounds: bounds.to_vec(),
        ..FitPlan::default()
    }
}

/// The objective and options of `plan` on `curves`.
fn objective(plan: &FitPlan, curves: &[&str]) -> (Objective, FitOptions) {
    let curves: Vec<PathBuf> = curves.iter().map(PathBuf::from).collect();
    plan.prepare().unwrap().objective(&curves).unwrap()
}

/// The fitted value of `name`.
fn value(r: &FitReport, name: &str) -> f64 {
    r.parameters
        .iter()
        .find(|(n, _)| n == name)
        .unwrap()
        .1
        .value
}

/// The report as JSON (the `--output` layout).
fn json(r: &FitReport) -> serde_json::Value {
    serde_json::to_value(r).unwrap()
}

/// Item 1: with F_L bounded to [1, 3] nN the data want F_L ≈ 4.7 nN (the unbounded fit), so
/// the constrained minimum is on the upper bound. The fit must end there, with a cost no
/// higher than that of a fit with F_L fixed at 3 nN in the scenario (an independent objective
/// that has only a_F0 free), and report F_L as at its bound, not as undetermined.
#[test]
fn a_bound_that_binds_is_reached_and_reported() {
    let bounds = [(Quantity::FL, Bounds { lo: 1e-9, hi: 3e-9 })];
    let (obj, opts) = objective(&plan(&[Quantity::AF0, Quantity::FL], &bounds), &[CURVE_1UN]);
    let r = fit(&obj, &opts).unwrap();
    // F_L fixed at the bound in the scenario instead.
    let mut sc = Scenario::load(SILICA.as_ref()).unwrap();
    sc.contact.adhesion_force_n = 3e-9;
    let curve = adhfit::io::read_curve_with(Path::new(CURVE_1UN), &Default::default()).unwrap();
    let a_f0 = vec![Free {
        quantity: Quantity::AF0,
        bounds: None,
    }];
    let fixed_obj =
        Objective::from_scenario(&sc, Model::AD2, a_f0, vec![Experiment::force_curve(curve)])
            .unwrap();
    let fixed = fit(&fixed_obj, &FitOptions::default()).unwrap();
    assert!(fixed.converged, "{}", fixed.reason);
    assert!(
        r.cost <= fixed.cost * (1.0 + 1e-9),
        "bounded fit cost {} > cost {} with F_L fixed at the bound",
        r.cost,
        fixed.cost
    );
    let fl = value(&r, "F_L");
    assert!((fl / 3e-9 - 1.0).abs() < 1e-9, "F_L = {fl:e}");
    let j = json(&r);
    assert_eq!(j["parameters"]["F_L"]["at_bound"], "upper", "{j:#}");
    assert!(j["parameters"]["a_F0"]["at_bound"].is_null());
    assert!(r.converged, "{}", r.reason);
    assert!(
        r.warnings.iter().any(|w| w.contains("upper bound")),
        "{:?}",
        r.warnings
    );
    for w in &r.warnings {
        assert!(
            !w.contains("no experiment depends") && !w.contains("not determine"),
            "{w}"
        );
    }
    // a_F0 keeps a standard error (conditional on F_L at the bound).
    let a = &r.parameters[0].1;
    assert!(a.std_error.is_some_and(|s| s > 0.0 && s < 0.01 * a.value));
    assert!(!r.table().contains("undetermined"), "{}", r.table());
}

fn adhfit() -> assert_cmd::Command {
    assert_cmd::Command::cargo_bin("adhfit").unwrap()
}

/// A temporary directory with copies of the silica scenario and the 1 µN curve (CLI tests
/// never run on the shipped inputs in place); returns it with the copies' paths.
fn copies() -> (tempfile::TempDir, String, String) {
    let dir = tempfile::tempdir().unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let sc = dir.path().join("paper_silica.toml");
    let cv = dir.path().join("silica_1uN.csv");
    std::fs::copy(root.join(SILICA), &sc).unwrap();
    std::fs::copy(root.join(CURVE_1UN), &cv).unwrap();
    let s = |p: PathBuf| p.to_str().unwrap().to_string();
    (dir, s(sc), s(cv))
}

/// Item 2: settings that cannot be meant are refused with exit 2 and the flag named, before
/// any output (each of these ran, or was silently dropped, before).
#[test]
fn bad_fit_settings_exit_2_naming_the_flag() {
    let (dir, sc, cv) = copies();
    let out = dir.path().join("fit.json");
    for (extra, flag) in [
        (
            vec!["--free", "a_F0,F_L", "--initial", "F_L=-1e-9"],
            "--initial",
        ),
        (
            vec!["--free", "a_F0,F_L", "--initial", "F_L=0"],
            "--initial",
        ),
        (
            vec!["--free", "a_F0,F_L,E_star", "--initial", "E_star=-5"],
            "--initial",
        ),
        // A start for, or bounds on, a parameter that is not free.
        (
            vec!["--free", "a_F0,F_L", "--initial", "E_star=5e10"],
            "--initial",
        ),
        (
            vec!["--free", "a_F0,F_L", "--bounds", "E_star=1e9:1e12"],
            "--bounds",
        ),
        // A start outside the bounds.
        (
            vec![
                "--free",
                "a_F0,F_L",
                "--initial",
                "F_L=5e-9",
                "--bounds",
                "F_L=1e-9:3e-9",
            ],
            "--initial",
        ),
        (vec!["--free", "a_F0,F_L", "--stride", "0"], "--stride"),
        (
            vec!["--free", "a_F0,F_L", "--max-indentation=-1e-9"],
            "--max-indentation",
        ),
        // A range too small to hold points in contact (gave E* = inf with exit 0).
        (
            vec!["--free", "a_F0,F_L,E_star", "--max-indentation", "1e-15"],
            "--max-indentation",
        ),
        (vec!["--free", "a_F0,F_L", "--noise", "0"], "--noise"),
        (vec!["--free", "a_F0,F_L", "--noise=-1e-9"], "--noise"),
    ] {
        let a = adhfit()
            .args(["fit", &cv, "--scenario", &sc])
            .args(&extra)
            .arg("--output")
            .arg(&out)
            .assert()
            .code(2)
            .stdout(predicates::str::is_empty());
        let err = String::from_utf8_lossy(&a.get_output().stderr).to_string();
        assert!(err.contains(flag), "{extra:?}: {err}");
        assert!(!out.exists(), "{extra:?} wrote {}", out.display());
    }
    // A batch refuses a bad noise once, before fitting any curve (it failed each curve).
    let batch = dir.path().join("batch");
    std::fs::create_dir(&batch).unwrap();
    std::fs::copy(&cv, batch.join("a.csv")).unwrap();
    std::fs::copy(&cv, batch.join("b.csv")).unwrap();
    let a = adhfit()
        .args(["fit", "--batch", batch.to_str().unwrap(), "--scenario", &sc])
        .args(["--free", "a_F0,F_L", "--noise=-1e-9", "--quiet"])
        .arg("--output")
        .arg(&out)
        .assert()
        .code(2);
    let err = String::from_utf8_lossy(&a.get_output().stderr).to_string();
    assert!(err.contains("--noise") && !err.contains("a.csv"), "{err}");
    assert!(!out.exists());
}

/// Item 2: the same checks in the library, so a batch refuses a bad noise once in
/// `FitPlan::prepare` (before any curve is read) and an experiment file's keys are checked
/// like the flags.
#[test]
fn the_plan_refuses_bad_settings_before_reading_curves() {
    let mut p = plan(&[Quantity::AF0, Quantity::FL], &[]);
    p.curve.noise = Some(-1e-9);
    let e = p.prepare().unwrap_err();
    assert!(
        e.to_string().contains("--noise") && !e.is_computation(),
        "{e}"
    );
    p.curve.noise = Some(f64::NAN);
    assert!(p.prepare().is_err());
    let dir = tempfile::tempdir().unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    std::fs::copy(root.join(SILICA), dir.path().join("s.toml")).unwrap();
    let file = dir.path().join("e.toml");
    std::fs::write(
        &file,
        "scenario = \"s.toml\"\nfree = [\"a_F0\", \"F_L\"]\n\n[[curve]]\nfile = \"missing.csv\"\nstride = 0\n",
    )
    .unwrap();
    let p = FitPlan {
        experiment: Some(file.clone()),
        ..FitPlan::default()
    };
    let e = p.prepare().unwrap_err().to_string();
    assert!(e.contains("stride") && e.contains("e.toml"), "{e}");
    std::fs::write(
        &file,
        "scenario = \"s.toml\"\nfree = [\"a_F0\"]\nbounds = { F_L = [1e-9, 3e-9] }\n",
    )
    .unwrap();
    let e = p.prepare().unwrap_err().to_string();
    assert!(e.contains("bounds") && e.contains("F_L is not free"), "{e}");
}

/// Item 3: `max_iterations` limits the iterations of each start over all its passes. The
/// default fit of the 1 µN curve converges in N iterations; a limit of N gives the same fit,
/// N − 1 stops it (not converged, the limit named), 0 leaves it at the start, and with three
/// starts no more than 3 × the limit are spent.
#[test]
fn the_iteration_limit_counts_every_pass_of_a_start() {
    let free = [Quantity::AF0, Quantity::FL, Quantity::EStar];
    let (obj, opts) = objective(&plan(&free, &[]), &[CURVE_1UN]);
    let full = fit(&obj, &opts).unwrap();
    assert!(full.converged, "{}", full.reason);
    let n = full.effort.iterations;
    assert!(n >= 2 && n <= opts.max_iterations, "{n}");
    let with = |limit: u64, starts: usize| {
        let o = FitOptions {
            max_iterations: limit,
            starts,
            ..opts.clone()
        };
        fit(&obj, &o).unwrap()
    };
    let exact = with(n, 1);
    assert!(
        exact.converged && exact.effort.iterations == n,
        "{}",
        exact.table()
    );
    assert_eq!(exact.solution, full.solution);
    for limit in [n - 1, 5, 2, 1] {
        let r = with(limit, 1);
        assert!(!r.converged, "limit {limit}: {}", r.table());
        assert!(
            r.reason.contains(&format!("iteration limit {limit}")),
            "{}",
            r.reason
        );
        assert!(
            r.effort.iterations <= limit,
            "limit {limit}: {}",
            r.effort.iterations
        );
        assert_eq!(r.effort.max_iterations, limit);
    }
    let zero = with(0, 1);
    assert_eq!(zero.effort.iterations, 0);
    for (_, e) in &zero.parameters {
        assert_eq!(e.value.to_bits(), e.initial.to_bits());
    }
    let three = with(4, 3);
    assert!(
        three.effort.iterations <= 3 * 4,
        "{}",
        three.effort.iterations
    );
}

/// Item 3 on the command line: a limit of 5 (printed "19 iterations … converged" before) and
/// of 2 end "NOT converged" with exit 1, the limit named and the report still written.
#[test]
fn the_iteration_limit_on_the_command_line() {
    let (dir, sc, cv) = copies();
    for limit in ["5", "2"] {
        let out = dir.path().join(format!("fit{limit}.json"));
        let a = adhfit()
            .args(["fit", &cv, "--scenario", &sc, "--free", "a_F0,F_L,E_star"])
            .args(["--max-iterations", limit, "--output"])
            .arg(&out)
            .assert()
            .code(1);
        let table = String::from_utf8_lossy(&a.get_output().stdout).to_string();
        assert!(
            table.contains("NOT converged") && table.contains(&format!("iteration limit {limit}")),
            "{table}"
        );
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
        assert_eq!(v["converged"], false);
        let it = v["effort"]["iterations"].as_u64().unwrap();
        assert!(
            it <= limit.parse().unwrap(),
            "{it} iterations for limit {limit}"
        );
    }
}

/// Item 4: a header whose unit is wrong by a factor 1000^k (the 1 µN curve's `h_nm`
/// relabelled `h_m`: an indentation of 0.8 m on a 0.6 µm sphere, which fitted to a_F0 =
/// 0.34 m with exit 0; or `force_nN` relabelled `force_N`: 1000 N, beyond the Hertz force
/// (4/3) E* R² ≈ 0.019 N at h = R) is refused before fitting with exit 2, naming the file,
/// the column and the likely unit.
#[test]
fn a_wrong_unit_in_a_header_is_refused_naming_the_column() {
    let (dir, sc, cv) = copies();
    let text = std::fs::read_to_string(&cv).unwrap();
    for (from, to, unit) in [("h_nm", "h_m", "nm"), ("force_nN", "force_N", "nN")] {
        assert!(text.contains(from));
        let bad = dir.path().join(format!("{to}.csv"));
        std::fs::write(&bad, text.replacen(from, to, 1)).unwrap();
        let a = adhfit()
            .args(["fit", bad.to_str().unwrap(), "--scenario", &sc])
            .args(["--free", "a_F0,F_L,E_star"])
            .assert()
            .code(2)
            .stdout(predicates::str::is_empty());
        let err = String::from_utf8_lossy(&a.get_output().stderr).to_string();
        assert!(
            err.contains(&format!("{to}.csv"))
                && err.contains(&format!("column \"{to}\""))
                && err.contains(&format!("look like {unit}")),
            "{err}"
        );
    }
}

/// Item 4: every shipped curve (and the test curve) passes the unit check against its
/// scenario, so the check refuses only what is implausible.
#[test]
fn shipped_curves_pass_the_unit_check() {
    use adhfit::afm::check_units;
    let silica = Scenario::load(SILICA.as_ref()).unwrap();
    let p = silica.scene(Model::AD2).unwrap().params;
    for c in [
        "data/curves/silica_0.5uN.csv",
        CURVE_1UN,
        "data/curves/silica_2uN.csv",
        "tests/data/good_small.csv",
    ] {
        let curve = adhfit::io::read_curve_with(Path::new(c), &Default::default()).unwrap();
        assert!(curve.columns.is_some(), "{c}");
        check_units(&curve, p.r_eff, p.e_star, None).unwrap_or_else(|e| panic!("{c}: {e}"));
    }
    let soft = Scenario::load("data/scenarios/afm_soft_sample.toml".as_ref()).unwrap();
    let p = soft.scene(Model::AD2).unwrap().params;
    let curve = adhfit::io::read_curve_with(
        Path::new("data/afm/force-save-example.tab"),
        &Default::default(),
    )
    .unwrap();
    check_units(&curve, p.r_eff, p.e_star, None).unwrap();
}

/// The standard error of `name`.
fn se(r: &FitReport, name: &str) -> f64 {
    let e = &r.parameters.iter().find(|(n, _)| n == name).unwrap().1;
    e.std_error.expect("standard error")
}

const AFS: [Quantity; 3] = [Quantity::AF0, Quantity::FL, Quantity::EStar];

/// Item 5: `nuisance.std_errors` is an object keyed like the nuisance values, in their order.
#[test]
fn nuisance_standard_errors_are_keyed_by_name() {
    let (_dir, sc, cv) = copies();
    let a = adhfit()
        .args(["fit", &cv, "--scenario", &sc, "--free", "a_F0,F_L,E_star"])
        .args(["--retract-offset", "--baseline-slope", "--json"])
        .assert()
        .success();
    let v: serde_json::Value = serde_json::from_slice(&a.get_output().stdout).unwrap();
    let n = v["nuisance"].as_object().unwrap().values().next().unwrap();
    let se = n["std_errors"]
        .as_object()
        .expect("std_errors is an object");
    let order = [
        "contact_offset",
        "force_offset",
        "baseline_slope",
        "retract_offset",
    ];
    let mut keys: Vec<&str> = se.keys().map(String::as_str).collect();
    keys.sort_unstable();
    let mut want = order.to_vec();
    want.sort_unstable();
    assert_eq!(keys, want);
    // The order as written (serde_json's Value sorts its keys).
    let text = String::from_utf8_lossy(&a.get_output().stdout).to_string();
    let block = &text[text.find("\"std_errors\"").unwrap()..];
    let at: Vec<usize> = order
        .iter()
        .map(|k| block.find(&format!("\"{k}\"")).unwrap())
        .collect();
    assert!(at.windows(2).all(|w| w[0] < w[1]), "{block}");
    for k in order {
        assert!(n[k].is_number(), "{k}: {n}");
        assert!(se[k].as_f64().is_some_and(|s| s > 0.0), "{k}: {n}");
    }
}

/// Item 6, `--noise`: with σ given the residuals are in units of σ, so for σ and 2σ the
/// minimum is the same, the cost falls by exactly 4 (χ² ∝ 1/σ²) and every standard error
/// doubles (absolute σ: (JᵀJ)⁻¹ with J ∝ 1/σ). Before, the errors were rescaled by s² and
/// did not depend on the σ given.
#[test]
fn a_given_noise_scales_the_errors_and_the_cost_exactly() {
    let fitted = |sigma: f64| {
        let mut p = plan(&AFS, &[]);
        p.curve.noise = Some(sigma);
        let (obj, opts) = objective(&p, &[CURVE_1UN]);
        let r = fit(&obj, &opts).unwrap();
        assert!(r.converged, "{}", r.reason);
        r
    };
    let (a, b) = (fitted(2e-9), fitted(4e-9));
    assert!(
        (a.cost / b.cost - 4.0).abs() < 1e-6 * 4.0,
        "{} / {}",
        a.cost,
        b.cost
    );
    for q in AFS {
        let n = q.name();
        assert!((value(&a, n) / value(&b, n) - 1.0).abs() < 1e-6, "{n}");
        let ratio = se(&b, n) / se(&a, n);
        assert!(
            (ratio - 2.0).abs() < 1e-4,
            "{n}: standard errors ratio {ratio}"
        );
    }
}

/// Item 6, `--initial`: a start a factor 3 off in every parameter is used (with no
/// iterations the fit stays there) and reaches the minimum of the default start within a
/// hundredth of the standard errors.
#[test]
fn a_given_start_is_used_and_reaches_the_same_minimum() {
    let (obj, opts) = objective(&plan(&AFS, &[]), &[CURVE_1UN]);
    let default = fit(&obj, &opts).unwrap();
    let start: Vec<(Quantity, f64)> = AFS
        .iter()
        .zip([3.0, 1.0 / 3.0, 3.0])
        .map(|(&q, f)| (q, f * value(&default, q.name())))
        .collect();
    let mut p = plan(&AFS, &[]);
    p.initial = start.clone();
    p.max_iterations = Some(0);
    let (obj0, opts0) = objective(&p, &[CURVE_1UN]);
    let stay = fit(&obj0, &opts0).unwrap();
    for (q, x) in &start {
        let e = &stay
            .parameters
            .iter()
            .find(|(n, _)| n == q.name())
            .unwrap()
            .1;
        assert!((e.initial / x - 1.0).abs() < 1e-12 && (e.value / x - 1.0).abs() < 1e-12);
    }
    p.max_iterations = None;
    let (obj1, opts1) = objective(&p, &[CURVE_1UN]);
    let r = fit(&obj1, &opts1).unwrap();
    assert!(r.converged, "{}", r.reason);
    for q in AFS {
        let n = q.name();
        let d = (value(&r, n) - value(&default, n)).abs();
        assert!(
            d <= 0.01 * se(&default, n),
            "{n}: {d:e} vs {:e}",
            se(&default, n)
        );
    }
}

/// Item 6, `--starts`: more starts include the first, so the best of them is never worse than
/// one start, and they are counted.
#[test]
fn more_starts_are_never_worse_than_one() {
    for curve in [CURVE_1UN, "data/curves/silica_0.5uN.csv"] {
        let mut p = plan(&AFS, &[]);
        let (obj, opts) = objective(&p, &[curve]);
        let one = fit(&obj, &opts).unwrap();
        p.starts = Some(4);
        let (obj4, opts4) = objective(&p, &[curve]);
        let four = fit(&obj4, &opts4).unwrap();
        assert!(four.effort.starts >= 4, "{}", four.effort.starts);
        assert!(
            four.cost <= one.cost * (1.0 + 1e-12),
            "{curve}: {} > {}",
            four.cost,
            one.cost
        );
    }
}

/// Item 6, `--retract-offset`: a synthetic curve (σ = 2 nN) whose retract rows are shifted
/// by r₀ = 5 nN (cantilever drag) gives back r₀ within 3 standard errors, and a fit without
/// the option misses the curve (RMS above 2σ: the offset is 2.5 σ).
#[test]
fn a_retract_offset_is_recovered_within_three_standard_errors() {
    use adhfit::afm::{synthesize, SynthOptions};
    let sc = Scenario::load(SILICA.as_ref()).unwrap();
    let p = sc.scene(Model::AD2).unwrap().params;
    let (sigma, r0) = (2e-9, 5e-9);
    let opts = SynthOptions {
        max_load: 1e-6,
        points: 400,
        noise: sigma,
        seed: 7,
        contact_offset: 1e-9,
        force_offset: 1e-9,
        ..SynthOptions::default()
    };
    let mut c = synthesize("drag", &p, Model::AD2.normal, &opts).unwrap();
    let rs = c.retract_start;
    c.force[rs..].iter_mut().for_each(|f| *f += r0);
    let run = |with: bool| {
        let mut e = Experiment::force_curve(c.clone());
        if let adhfit::fit::Kind::ForceCurve(t) = &mut e.kind {
            t.sigma = Some(sigma);
            t.retract_offset = with;
        }
        let free = AFS
            .iter()
            .map(|&quantity| Free {
                quantity,
                bounds: None,
            })
            .collect();
        let obj = Objective::from_scenario(&sc, Model::AD2, free, vec![e]).unwrap();
        fit(&obj, &FitOptions::default()).unwrap()
    };
    let r = run(true);
    assert!(r.converged, "{}", r.reason);
    let n = &r.nuisance[0].1;
    let got = n.retract_offset.unwrap();
    let s = n
        .std_errors
        .iter()
        .find(|(k, _)| k == "retract_offset")
        .and_then(|(_, s)| *s)
        .unwrap();
    assert!((got - r0).abs() <= 3.0 * s, "{got:e} ± {s:e} vs {r0:e}");
    // The retract offset is the difference of two baselines measured by n = 400 points each
    // (σ given): its error cannot beat σ·sqrt(2/n) (two independent means) and, with the other
    // coordinates sharing the points, should not exceed it by more than 3×.
    let floor = sigma * (2.0 / 400.0f64).sqrt();
    assert!(
        s >= 0.99 * floor && s <= 3.0 * floor,
        "{s:e} vs σ·sqrt(2/n) = {floor:e}"
    );
    let without = run(false);
    assert!(
        without.experiments[0].rms > 1.1 * sigma,
        "{}",
        without.experiments[0].rms
    );
}
