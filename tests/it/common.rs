//! Fixtures: the reference case and parameter sets around it.

use adhfit::contact::{effective_modulus, Model, Params};
use adhfit::impact::{simulate, Geometry, Method, Options, Scene, Start, Summary};

/// The reference case scaled to a silica-like sphere of radius `r` [m] and modulus `e` [Pa] on
/// the same material (F_L ∝ R as in DMT, W ∝ R², G_eff ∝ E).
pub(crate) fn params(r: f64, e: f64) -> Params<f64> {
    let p = Params::reference_case();
    let k = r / p.r_eff;
    let m = p.m_eff * k.powi(3);
    Params {
        r_eff: r,
        m_eff: m,
        inertia: 0.4 * m * r * r,
        lever: r,
        e_star: effective_modulus(e, 0.17, e, 0.17),
        g_eff: p.g_eff * e / 75e9,
        f_l: p.f_l * k,
        w: p.w * k * k,
        ..p
    }
}

/// The reference case of docs/model.md §8.
pub(crate) fn reference() -> Params<f64> {
    Params::reference_case()
}

/// An oblique scene.
pub(crate) fn oblique(p: Params<f64>, model: Model) -> Scene<f64> {
    Scene {
        params: p,
        model,
        geometry: Geometry::ObliquePlane,
        z0: p.lever,
    }
}

/// A start at the range edge.
pub(crate) fn start(p: &Params<f64>, v_n: f64, v_t: f64) -> Start<f64> {
    Start {
        gap: p.a_f0,
        v_n,
        v_t,
        omega: 0.0,
    }
}

/// Dormand–Prince options at `tol`.
pub(crate) fn dopri(tol: f64) -> Options {
    Options::new(Method::Dopri5 { tol })
}

/// Simulates and returns the summary.
pub(crate) fn run(scene: &Scene<f64>, s: &Start<f64>, opts: &Options) -> Summary {
    simulate(scene, s, opts, &mut ()).expect("simulation").0
}

/// The parameter sets of the closed-form tests: reference, smaller and larger particles, softer
/// material, with their impact velocities (v_N0, v_T0).
pub(crate) fn parameter_sets() -> Vec<(&'static str, Params<f64>, f64, f64)> {
    vec![
        ("reference", reference(), 1.0, 1.0),
        ("small R = 0.1 um", params(0.1e-6, 75e9), 3.0, 1.0),
        ("large R = 10 um", params(10e-6, 75e9), 0.5, 0.3),
        ("soft E = 1 GPa", params(0.6e-6, 1e9), 2.0, 2.5),
    ]
}

/// Proptest configuration for every property test: `cases` cases from a fixed seed (the same
/// inputs on every run, so a CI failure reproduces; `PROPTEST_RNG_SEED` picks another), reading the committed regressions in
/// `tests/proptest-regressions/` but never writing into the tree (a new failure is printed).
pub(crate) fn proptest_config(cases: u32) -> proptest::test_runner::Config {
    use proptest::test_runner::{Config, FileFailurePersistence, RngSeed};
    Config {
        cases,
        // PROPTEST_RNG_SEED=N explores other inputs by hand (e.g. a long fuzz run).
        rng_seed: std::env::var("PROPTEST_RNG_SEED")
            .ok()
            .and_then(|s| s.parse().ok())
            .map_or(RngSeed::Fixed(0x11ad_f170), RngSeed::Fixed),
        failure_persistence: Some(Box::new(ReadOnlyRegressions(
            FileFailurePersistence::SourceParallel("proptest-regressions"),
        ))),
        ..Config::default()
    }
}

/// Committed regression seeds, read and re-run first; new failures are printed, not saved.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ReadOnlyRegressions(pub proptest::test_runner::FileFailurePersistence);

impl proptest::test_runner::FailurePersistence for ReadOnlyRegressions {
    fn load_persisted_failures2(
        &self,
        source_file: Option<&'static str>,
    ) -> Vec<proptest::test_runner::PersistedSeed> {
        self.0.load_persisted_failures2(source_file)
    }

    fn save_persisted_failure2(
        &mut self,
        source_file: Option<&'static str>,
        seed: proptest::test_runner::PersistedSeed,
        shrunken_value: &dyn std::fmt::Debug,
    ) {
        eprintln!(
            "proptest failure in {source_file:?} (not saved into the tree): cc {seed} # \
             shrinks to {shrunken_value:?}"
        );
    }

    fn box_clone(&self) -> Box<dyn proptest::test_runner::FailurePersistence> {
        Box::new(self.clone())
    }

    fn eq(&self, other: &dyn proptest::test_runner::FailurePersistence) -> bool {
        other
            .as_any()
            .downcast_ref::<Self>()
            .is_some_and(|o| o == self)
    }

    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}

/// A shipped file (`rel` relative to the repository root).
pub(crate) fn shipped(rel: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// The `adhfit` command run in `dir`, killed after two minutes (a reader that hangs on bad
/// input fails its test instead of the suite).
pub(crate) fn adhfit_in(dir: &std::path::Path) -> assert_cmd::Command {
    let mut c = assert_cmd::Command::cargo_bin("adhfit").unwrap();
    c.current_dir(dir);
    c.timeout(std::time::Duration::from_secs(120));
    c
}

/// `adhfit ARGS` run in the repository: (exit code, the JSON report on stdout or `Null`,
/// stderr).
pub(crate) fn json_run<S: AsRef<std::ffi::OsStr>>(
    args: impl IntoIterator<Item = S>,
) -> (Option<i32>, serde_json::Value, String) {
    let out = adhfit_in(&shipped("")).args(args).output().unwrap();
    let v = serde_json::from_slice(&out.stdout).unwrap_or(serde_json::Value::Null);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    (out.status.code(), v, err)
}

/// A JSON number, or a panic naming the value.
pub(crate) fn num(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}
