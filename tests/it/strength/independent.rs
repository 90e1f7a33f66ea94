//! An independent generator of quasi-static force curves, written here from the equations alone
//! (docs/model.md §4 and §9) with no library law: approach eq. 1, loading
//! eq. 3 with Hertz eq. 4, AD unloading eq. 8 with F_d0 from eq. 7 at the path's running maximum
//! h_U, detachment eq. 9, the cut-off at h = −a_F0, and the rules docs/model.md §4 fixes (a reload
//! follows the unloading curve back up; passing h_U resumes loading; a re-touch starts a new
//! cycle; leaving the range ends it). The curve twins fit data made by this generator, so a
//! wrong law in `contact::path::path_force` cannot confirm itself.

use adhfit::afm::ForceCurve;
use adhfit::contact::{path_force, Model, NormalModel, Params};
use adhfit::fit::{fit, CurveTarget, Experiment, FitOptions, Kind, Objective, Quantity};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

/// The few numbers the normal law needs, copied out of `Params` so that nothing else of the
/// library is used: R_eff [m], E* [Pa], a_F0 [m], F_L [N], W [J].
#[derive(Clone, Copy, Debug)]
pub(super) struct Law {
    pub r: f64,
    pub e_star: f64,
    pub a: f64,
    pub f_l: f64,
    pub w: f64,
    /// Whether the adhesion hysteresis (AD) is on; AnD otherwise.
    pub dissipative: bool,
}

impl Law {
    pub(super) fn of(p: &Params<f64>, model: NormalModel) -> Law {
        Law {
            r: p.r_eff,
            e_star: p.e_star,
            a: p.a_f0,
            f_l: p.f_l,
            w: p.w,
            dissipative: model == NormalModel::AD,
        }
    }

    /// Hertz (eq. 4): (4/3) E* sqrt(R) h^{3/2}.
    fn hertz(&self, h: f64) -> f64 {
        4.0 / 3.0 * self.e_star * self.r.sqrt() * h.powf(1.5)
    }

    /// F_d0 = 2W/(a_F0 + h_U) (eq. 7), 0 without hysteresis.
    fn f_d0(&self, h_u: f64) -> f64 {
        if self.dissipative {
            2.0 * self.w / (self.a + h_u)
        } else {
            0.0
        }
    }

    /// The attraction −F a_F0²/(a_F0 + |h|)² (eqs. 1 and 9).
    fn attraction(&self, f: f64, h: f64) -> f64 {
        -f * self.a * self.a / ((self.a + h.abs()) * (self.a + h.abs()))
    }

    /// The force [N] at each overlap of the path `h` [m], in order.
    pub(super) fn path(&self, h: &[f64]) -> Vec<f64> {
        let mut st = Cycle::default();
        h.iter().map(|&x| self.force(&mut st, x)).collect()
    }

    /// The force [N] at overlap `x` [m] next on a path whose history is `st` (updated).
    pub(super) fn force(&self, st: &mut Cycle, x: f64) -> f64 {
        if x <= -self.a {
            // Outside the range: no force, the cycle is over.
            *st = Cycle::default();
            return 0.0;
        }
        if x >= 0.0 {
            let hu = match st.h_u {
                Some(hu) if !st.out => hu.max(x),
                _ => x, // first touch, or a re-touch: a new cycle
            };
            *st = Cycle {
                h_u: Some(hu),
                out: false,
            };
            if x >= hu {
                self.hertz(x) - self.f_l // loading, eq. 3
            } else {
                // Unloading (eq. 8; F_d0 = 0 for AnD), also on a reload below h_U.
                self.hertz(x) - self.f_l - self.dissipation(hu, x)
            }
        } else {
            match st.h_u {
                None => self.attraction(self.f_l, x), // approach, eq. 1
                Some(hu) => {
                    st.out = true;
                    self.attraction(self.f_l + self.f_d0(hu), x) // detachment, eq. 9
                }
            }
        }
    }

    /// F_d = F_d0 (h_U − h)/h_U (eq. 8) [N].
    pub(super) fn dissipation(&self, h_u: f64, x: f64) -> f64 {
        self.f_d0(h_u) * (h_u - x) / h_u
    }

    /// Hertz (eq. 4) [N], 0 out of contact.
    pub(super) fn hertz_force(&self, x: f64) -> f64 {
        if x > 0.0 {
            self.hertz(x)
        } else {
            0.0
        }
    }

    /// h_U at which the loading force F_H − F_L equals `load` [N].
    pub(super) fn overlap_at(&self, load: f64) -> f64 {
        ((load + self.f_l) / (4.0 / 3.0 * self.e_star * self.r.sqrt())).powf(2.0 / 3.0)
    }
}

/// Where a path is in its contact cycle: `h_u` is the running maximum overlap h_U [m] once
/// touched (None before contact), `out` whether that contact has ended (the next touch is a new
/// cycle).
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Cycle {
    pub h_u: Option<f64>,
    pub out: bool,
}

/// An approach/retract curve of `n` points per segment from a gap of max(3 a_F0, h_U/2) to the
/// overlap where the load is `load` [N] and back, shifted by `contact` [m] in h and `offset`
/// [N] in force, with white Gaussian noise of σ = `noise` [N] (seed `seed`).
#[allow(clippy::too_many_arguments)]
pub(super) fn curve(
    law: &Law,
    load: f64,
    n: usize,
    noise: f64,
    seed: u64,
    contact: f64,
    offset: f64,
) -> ForceCurve {
    let h_u = law.overlap_at(load);
    let far = (3.0 * law.a).max(0.5 * h_u);
    let span = h_u + far;
    let up = (0..n).map(|i| -far + span * i as f64 / (n - 1) as f64);
    let down = (1..=n).map(|i| h_u - span * i as f64 / n as f64);
    let h: Vec<f64> = up.chain(down).collect();
    let mut f = law.path(&h);
    if noise > 0.0 {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let d = Normal::new(0.0, noise).unwrap();
        f.iter_mut().for_each(|x| *x += d.sample(&mut rng) + offset);
    } else {
        f.iter_mut().for_each(|x| *x += offset);
    }
    let h = h.into_iter().map(|x| x + contact).collect();
    ForceCurve::new(format!("independent {load:e}"), h, f, n).unwrap()
}

/// A force-curve experiment on an independent curve (σ known when `sigma` is given).
pub(super) fn experiment(c: ForceCurve, sigma: Option<f64>, slope: bool) -> Experiment {
    Experiment {
        name: c.name.clone(),
        weight: 1.0,
        kind: Kind::ForceCurve(CurveTarget {
            curve: c,
            sigma,
            baseline_slope: slope,
            retract_offset: slope,
            range: Default::default(),
            contact: Default::default(),
            tip: None,
            jkr: false,
            baseline: Default::default(),
            weight_cp: None,
            smoothing: None,
        }),
    }
}

/// Paths that visit every branch and every rule: plain approach/retract, a reload from inside
/// the unloading branch past h_U, a turn inside the detachment zone and a re-touch, and a
/// second approach after leaving the range.
fn paths(a: f64) -> Vec<Vec<f64>> {
    let seg = |from: f64, to: f64, n: usize| -> Vec<f64> {
        (1..=n)
            .map(|i| from + (to - from) * i as f64 / n as f64)
            .collect()
    };
    let chain = |legs: &[(f64, f64)]| -> Vec<f64> {
        let mut v = vec![legs[0].0];
        for &(x, y) in legs {
            v.extend(seg(x, y, 997));
        }
        v
    };
    vec![
        chain(&[(-3.0 * a, 1.3e-9), (1.3e-9, -3.0 * a)]),
        // Reload: unload to 0.5 nm, reload past h_U = 1 nm to 2 nm, unload out.
        chain(&[
            (-2.0 * a, 1e-9),
            (1e-9, 0.5e-9),
            (0.5e-9, 2e-9),
            (2e-9, -2.0 * a),
        ]),
        // Reload that stays below h_U, then out.
        chain(&[
            (-2.0 * a, 1e-9),
            (1e-9, 0.2e-9),
            (0.2e-9, 0.8e-9),
            (0.8e-9, -2.0 * a),
        ]),
        // Turn inside the detachment zone, re-touch (new cycle), leave, approach again.
        chain(&[
            (-2.0 * a, 1e-9),
            (1e-9, -0.5 * a),
            (-0.5 * a, 0.6e-9),
            (0.6e-9, -2.0 * a),
            (-2.0 * a, 0.3e-9),
            (0.3e-9, -2.0 * a),
        ]),
    ]
}

#[test]
fn independent_generator_equals_path_force_point_by_point() {
    let p = Params::reference_case();
    for normal in [NormalModel::AD, NormalModel::AnD] {
        let law = Law::of(&p, normal);
        for (k, h) in paths(p.a_f0).iter().enumerate() {
            let ours = law.path(h);
            let lib = path_force(&p, normal, h);
            // Relative 1e-12 of each point, with a floor of 1e-12 of the path's largest |F|
            // where F_H − F_L cancels to near zero.
            let scale = ours.iter().fold(0.0f64, |m, f| m.max(f.abs()));
            for (i, (a, b)) in ours.iter().zip(&lib).enumerate() {
                assert!(
                    (a - b).abs() <= 1e-12 * a.abs().max(b.abs()) + 1e-12 * scale,
                    "{normal:?} path {k} point {i} h = {:e}: independent {a:e}, library {b:e}",
                    h[i]
                );
            }
        }
    }
}

#[test]
fn independent_generator_has_the_closed_form_loop_work_and_pull_off() {
    // Self-check of the generator against docs/model.md §4/§9 closed forms, so that agreement with
    // the library is not agreement between two copies of one mistake.
    let p = Params::reference_case();
    let law = Law::of(&p, NormalModel::AD);
    let c = curve(&law, 1.9e-6, 100_001, 0.0, 0, 0.0, 0.0);
    // Pull-off F_A = F_L + 2W/(a_F0 + h_U) at h = 0, h_U = 1.3165 nm for F_U = 1.9 µN.
    let h_u = law.overlap_at(1.9e-6);
    assert!((h_u - 1.3165e-9).abs() < 1e-3 * 1.3165e-9, "h_U {h_u:e}");
    let f_min = c.force[c.retract_start..]
        .iter()
        .fold(f64::MAX, |m, &f| m.min(f));
    let f_a = p.f_l + 2.0 * p.w / (p.a_f0 + h_u);
    assert!((-f_min - f_a).abs() < 1e-3 * f_a, "{f_min:e} vs {f_a:e}");
    // Loop work ∮ F dh = W (trapezoid on the fine grid, cut-off crossed both ways).
    let w: f64 = (1..c.h.len())
        .map(|i| 0.5 * (c.force[i] + c.force[i - 1]) * (c.h[i] - c.h[i - 1]))
        .sum();
    assert!((w - p.w).abs() < 1e-3 * p.w, "loop work {w:e}");
}

/// Three noisy curves made by the independent generator, fitted by the library from a start a
/// factor 2 off: every parameter within 3 standard errors of the truth, residuals at the noise.
#[test]
fn independent_twin_three_curves_recover_the_truth_within_three_standard_errors() {
    let sc = crate::objective::scenario();
    let p = sc.scene(Model::AD2).unwrap().params;
    let law = Law::of(&p, NormalModel::AD);
    let noise = 2e-9;
    let qs = [Quantity::AF0, Quantity::FL, Quantity::KH, Quantity::EStar];
    let ex = [0.5e-6, 1e-6, 2e-6]
        .iter()
        .enumerate()
        .map(|(i, &l)| {
            experiment(
                curve(&law, l, 400, noise, 20 + i as u64, 0.7e-9, 2e-9),
                None,
                false,
            )
        })
        .collect();
    let obj = Objective::from_scenario(&sc, Model::AD2, crate::objective::free(&qs), ex).unwrap();
    let initial = qs
        .iter()
        .enumerate()
        .map(|(i, &q)| {
            (
                q,
                obj.set.value_of(&p, q) * if i % 2 == 0 { 2.0 } else { 0.5 },
            )
        })
        .collect();
    let r = fit(
        &obj,
        &FitOptions {
            initial,
            ..FitOptions::default()
        },
    )
    .unwrap();
    assert!(r.converged, "{}", r.reason);
    for &q in &qs {
        let truth = obj.set.value_of(&p, q);
        let e = &r.parameters.iter().find(|(n, _)| n == q.name()).unwrap().1;
        let se = e.std_error.unwrap();
        assert!(
            (e.value - truth).abs() <= 3.0 * se,
            "{q}: {:e} ± {se:e}, truth {truth:e}",
            e.value
        );
    }
    for (name, n) in &r.nuisance {
        let se = |i: usize| n.std_errors[i].1.expect("nuisance standard error");
        assert!(
            (n.contact_offset - 0.7e-9).abs() <= 3.0 * se(0),
            "{name}: contact {:e} ± {:e}",
            n.contact_offset,
            se(0)
        );
        assert!(
            (n.force_offset - 2e-9).abs() <= 3.0 * se(1),
            "{name}: offset {:e} ± {:e}",
            n.force_offset,
            se(1)
        );
    }
    for e in &r.experiments {
        // 800 residuals of σ = 2 nN: the rms is σ within a few 1/sqrt(2·800) = 2.5 %.
        assert!(
            (e.rms / noise - 1.0).abs() < 0.1,
            "{}: rms {:e}",
            e.name,
            e.rms
        );
    }
}

/// Noise-free independent curves: the library's fit reaches the truth to 1e-6 (the two laws
/// agree to 1e-12, so any larger error is the fit's).
#[test]
fn independent_twin_noise_free_recovers_the_truth_to_1e_6() {
    let sc = crate::objective::scenario();
    let p = sc.scene(Model::AD2).unwrap().params;
    let law = Law::of(&p, NormalModel::AD);
    let qs = [Quantity::AF0, Quantity::FL, Quantity::KH, Quantity::EStar];
    let ex = [0.5e-6, 2e-6]
        .iter()
        .map(|&l| experiment(curve(&law, l, 400, 0.0, 0, 0.7e-9, 2e-9), Some(1e-9), true))
        .collect();
    let obj = Objective::from_scenario(&sc, Model::AD2, crate::objective::free(&qs), ex).unwrap();
    let initial = qs
        .iter()
        .enumerate()
        .map(|(i, &q)| {
            (
                q,
                obj.set.value_of(&p, q) * if i % 2 == 0 { 2.0 } else { 0.5 },
            )
        })
        .collect();
    let r = fit(
        &obj,
        &FitOptions {
            initial,
            ..FitOptions::default()
        },
    )
    .unwrap();
    assert!(r.converged, "{}", r.reason);
    for q in qs {
        let truth = obj.set.value_of(&p, q);
        let v = r
            .parameters
            .iter()
            .find(|(n, _)| n == q.name())
            .unwrap()
            .1
            .value;
        assert!(
            ((v - truth) / truth).abs() < 1e-6,
            "{q}: {v:e} vs {truth:e}"
        );
    }
}
