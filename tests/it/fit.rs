//! Twin experiments (data synthesised from known parameters, fitted from a perturbed start),
//! identifiability warnings, the shipped real curve, and the optimiser choice.

use adhfit::contact::Model;
use adhfit::fit::FileExperiments;
use adhfit::fit::{
    fit, Experiment, FitOptions, FitReport, Kind, Measured, Objective, Observable, Quantity,
};
use adhfit::impact::{integrate, lift_start, Start, OM, VN, VX};
use adhfit::io::ExperimentFile;

use crate::objective::{curve, free, scenario};

fn value(r: &FitReport, name: &str) -> (f64, f64) {
    let e = &r.parameters.iter().find(|(n, _)| n == name).unwrap().1;
    (e.value, e.std_error.expect("standard error"))
}

/// Starting values a factor 2 off the truth, alternating up and down.
fn off(p: &adhfit::contact::Params<f64>, qs: &[Quantity], obj: &Objective) -> Vec<(Quantity, f64)> {
    qs.iter()
        .enumerate()
        .map(|(i, &q)| {
            (
                q,
                obj.set.value_of(p, q) * if i % 2 == 0 { 2.0 } else { 0.5 },
            )
        })
        .collect()
}

/// Every fitted parameter lies within 3 of its reported standard errors of the truth `p`.
fn within_three_standard_errors(
    r: &FitReport,
    obj: &Objective,
    p: &adhfit::contact::Params<f64>,
    qs: &[Quantity],
) {
    for &q in qs {
        let truth = obj.set.value_of(p, q);
        let (v, se) = value(r, q.name());
        assert!(
            (v - truth).abs() <= 3.0 * se,
            "{q}: {v:e} ± {se:e}, truth {truth:e}"
        );
    }
}

/// Standard errors of the free parameters predicted from the fitted point alone:
/// s·sqrt(diag (JᵀJ)⁻¹) over all coordinates (free and nuisance), J by central finite
/// differences of the residuals, s² the reported residual variance. In the optimiser's
/// logarithmic coordinates, so a parameter x gets x·σ_u. Curves whose noise was estimated
/// carry the documented variance inflation of their correlated noise (`std_error_inflation`
/// squared, `NoiseEstimate::variance_inflation`) on their rows: the covariance is the
/// sandwich (JᵀJ)⁻¹ (Σ_k f_k J_kᵀ J_k) (JᵀJ)⁻¹, which is (JᵀJ)⁻¹ for white noise (f_k = 1).
fn linearised_std_errors(obj: &Objective, r: &FitReport) -> Vec<f64> {
    let x: Vec<f64> = r.parameters.iter().map(|(_, e)| e.value).collect();
    let p = obj.set.params(&x);
    let mut u = obj.coordinates(&p);
    for (k, (_, n)) in r.nuisance.iter().enumerate() {
        let mut v = vec![n.contact_offset, n.force_offset];
        v.extend(n.baseline_slope);
        v.extend(n.retract_offset);
        u.extend(obj.nuisance_coordinates(k, &v, p.a_f0));
    }
    let jac = obj.jacobian_fd(&u, 1e-6).unwrap();
    let (m, n) = (jac.len(), u.len());
    let j = nalgebra::DMatrix::from_fn(m, n, |i, k| jac[i][k]);
    let inv = (j.transpose() * &j).try_inverse().unwrap();
    let mut fj = j.clone();
    let mut row = 0;
    for (e, (_, nu)) in r.experiments.iter().zip(&r.nuisance) {
        let f = nu.std_error_inflation * nu.std_error_inflation;
        for i in row..row + e.points {
            fj.row_mut(i).scale_mut(f);
        }
        row += e.points;
    }
    assert_eq!(row, m, "one nuisance block per curve");
    let cov = &inv * (j.transpose() * fj) * &inv;
    let s2 = r.residual_variance.unwrap();
    (0..x.len())
        .map(|i| x[i] * (s2 * cov[(i, i)]).sqrt())
        .collect()
}

const NORMAL: [Quantity; 4] = [Quantity::AF0, Quantity::FL, Quantity::KH, Quantity::EStar];

#[test]
fn three_noisy_curves_recover_the_parameters_within_three_standard_errors() {
    let sc = scenario();
    let p = sc.scene(Model::AD2).unwrap().params;
    let noise = 2e-9;
    let ex = [0.5e-6, 1e-6, 2e-6]
        .iter()
        .enumerate()
        .map(|(i, &l)| {
            let mut e = curve(&p, l, noise, 10 + i as u64);
            // Estimated noise, constant baseline: the plain user setting.
            if let Kind::ForceCurve(t) = &mut e.kind {
                t.sigma = None;
                t.baseline_slope = false;
                t.retract_offset = false;
            }
            e
        })
        .collect();
    let obj = Objective::from_scenario(&sc, Model::AD2, free(&NORMAL), ex).unwrap();
    let opts = FitOptions {
        initial: off(&p, &NORMAL, &obj),
        ..FitOptions::default()
    };
    let r = fit(&obj, &opts).unwrap();
    assert!(r.converged, "{}", r.reason);
    within_three_standard_errors(&r, &obj, &p, &NORMAL);
    // The reported standard errors against s·sqrt(diag (JᵀJ)⁻¹) with J from central finite
    // differences of the residuals at the fitted point (independent of the dual Jacobian and
    // of the covariance code): within 1e-5 (central differences at step 1e-6 are accurate to
    // about 1e-10 relative here, measured agreement 4e-9; any scaling error of the covariance
    // fails).
    let predicted = linearised_std_errors(&obj, &r);
    for (i, q) in NORMAL.iter().enumerate() {
        let (_, se) = value(&r, q.name());
        assert!(
            (se / predicted[i] - 1.0).abs() < 1e-5,
            "{q}: standard error {se:e}, linearised prediction {:e}",
            predicted[i]
        );
    }
    // Well posed but for one combination: the data fix W = k_H a_F0 F_L far better than F_L
    // and k_H apart (ρ ≈ −1), which issue 24 asks the report to say, with the
    // parametrisation that frees W; nothing else.
    assert_eq!(
        r.warnings.len(),
        1,
        "well-posed fit warned: {:?}",
        r.warnings
    );
    let w = &r.warnings[0];
    assert!(
        w.contains("F_L and k_H are correlated") && w.contains("--free a_F0,F_L,W,E_star"),
        "{w}"
    );
    for (k, e) in r.experiments.iter().enumerate() {
        // Residuals at the noise level, R² near 1.
        assert!(
            (e.rms / noise - 1.0).abs() < 0.15,
            "{}: rms {:e}",
            e.name,
            e.rms
        );
        // R² from the known noise: 1 − R² = Σr²/SS_tot with Σr² ≈ N σ², whose relative spread
        // is sqrt(2/N): allow 4 of those (was: R² > 0.999, which any fit of these passes).
        let y = obj.measured(k);
        let n = y.len() as f64;
        let mean = y.iter().sum::<f64>() / n;
        let ss_tot: f64 = y.iter().map(|v| (v - mean) * (v - mean)).sum();
        let expected = n * noise * noise / ss_tot;
        let got = 1.0 - e.r2.unwrap();
        assert!(
            (got / expected - 1.0).abs() < 4.0 * (2.0 / n).sqrt(),
            "{}: 1 − R² = {got:e}, expected {expected:e} from σ",
            e.name
        );
    }
}

#[test]
fn noise_free_curves_recover_the_parameters_to_1e_6() {
    let sc = scenario();
    let p = sc.scene(Model::AD2).unwrap().params;
    let ex = vec![curve(&p, 0.5e-6, 0.0, 1), curve(&p, 2e-6, 0.0, 2)];
    let obj = Objective::from_scenario(&sc, Model::AD2, free(&NORMAL), ex).unwrap();
    let opts = FitOptions {
        initial: off(&p, &NORMAL, &obj),
        ..FitOptions::default()
    };
    let r = fit(&obj, &opts).unwrap();
    assert!(r.converged, "{}", r.reason);
    for q in NORMAL {
        let truth = obj.set.value_of(&p, q);
        let (v, _) = value(&r, q.name());
        assert!(
            ((v - truth) / truth).abs() < 1e-6,
            "{q}: {v:e} vs {truth:e}"
        );
    }
    // The nuisance parameters too (synthesised with offset 0.7 nm, 2 nN, no slope/drag).
    for (_, n) in &r.nuisance {
        assert!((n.contact_offset - 0.7e-9).abs() < 1e-6 * 0.7e-9);
        assert!((n.force_offset - 2e-9).abs() < 1e-6 * 2e-9);
    }
}

#[test]
fn critical_velocity_plus_one_curve() {
    let sc = scenario();
    let p = sc.scene(Model::AD2).unwrap().params;
    let v_cr = p.critical_velocity();
    let mut ex = vec![curve(&p, 1e-6, 2e-9, 5)];
    ex.push(Experiment::critical_velocity(
        Measured::new("v_cr", v_cr, 1e-3 * v_cr).unwrap(),
    ));
    let qs = [Quantity::AF0, Quantity::FL, Quantity::W, Quantity::EStar];
    let obj = Objective::from_scenario(&sc, Model::AD2, free(&qs), ex).unwrap();
    let opts = FitOptions {
        initial: off(&p, &qs, &obj),
        ..FitOptions::default()
    };
    let r = fit(&obj, &opts).unwrap();
    assert!(r.converged, "{}", r.reason);
    within_three_standard_errors(&r, &obj, &p, &qs);
    // W carries the 0.1 % velocity error as 0.2 %: v_cr = sqrt(2W/m).
    let (_, se_w) = value(&r, "W");
    assert!(se_w < 2.5e-3 * p.w, "{se_w:e}");
}

/// Observables of oblique impacts at the scenario's truth.
fn impact_experiments(sc: &adhfit::io::Scenario, sigma: f64) -> Vec<Experiment> {
    let scene = sc.scene(Model::AD2).unwrap();
    let opts = sc.options(&scene).unwrap();
    [(1.0, 0.3), (1.0, 1.0), (0.8, 2.0)]
        .iter()
        .map(|&(v_n, v_t)| {
            let start = Start {
                v_n,
                v_t,
                ..sc.start()
            };
            let o = integrate(&scene, &lift_start::<f64>(&start), &opts, &mut ()).unwrap();
            let m = |v: f64, scale: f64| Measured::new("x", v, sigma * scale).unwrap();
            Experiment {
                name: format!("impact {v_n}/{v_t}"),
                weight: 1.0,
                kind: Kind::Impact {
                    start,
                    targets: vec![
                        (Observable::Restitution, m(-o.y[VN] / v_n, 1.0)),
                        (Observable::TangentialVelocity, m(o.y[VX], v_t)),
                        (Observable::Spin, m(o.y[OM], v_t / scene.params.lever)),
                    ],
                },
            }
        })
        .collect()
}

#[test]
fn oblique_impacts_recover_shear_modulus_and_friction() {
    let sc = scenario();
    let p = sc.scene(Model::AD2).unwrap().params;
    let qs = [Quantity::GEff, Quantity::Mu];
    let obj = Objective::from_scenario(&sc, Model::AD2, free(&qs), impact_experiments(&sc, 1e-4))
        .unwrap();
    // v_T and ω after the rebound oscillate with G_eff (the phase of the tangential spring
    // at separation), so the cost has several minima: a multi-start scan finds the right one.
    let opts = FitOptions {
        initial: vec![(Quantity::GEff, 2.0 * p.g_eff), (Quantity::Mu, 0.5 * p.mu)],
        starts: 4,
        ..FitOptions::default()
    };
    let r = fit(&obj, &opts).unwrap();
    assert!(r.converged, "{}", r.reason);
    let (g, _) = value(&r, "G_eff");
    let (mu, _) = value(&r, "mu");
    // Noise-free observables: exact recovery up to the integration tolerance.
    assert!(((g - p.g_eff) / p.g_eff).abs() < 1e-5, "G_eff {g:e}");
    assert!(((mu - p.mu) / p.mu).abs() < 1e-5, "mu {mu}");
    assert!(r.warnings.is_empty(), "{:?}", r.warnings);
}

#[test]
fn warnings_fire_where_the_data_cannot_identify() {
    let sc = scenario();
    let p = sc.scene(Model::AD2).unwrap().params;
    // A critical velocity alone fixes only W = k_H a_F0 F_L.
    let v = Experiment::critical_velocity(Measured::new("v", 0.7, 0.01).unwrap());
    let obj = Objective::from_scenario(
        &sc,
        Model::AD2,
        free(&[Quantity::AF0, Quantity::FL, Quantity::KH]),
        vec![v.clone()],
    )
    .unwrap();
    let r = fit(&obj, &FitOptions::default()).unwrap();
    assert!(
        r.warnings.iter().any(|w| w.contains("fixes only W")),
        "{:?}",
        r.warnings
    );
    // ... and is quiet with W alone free.
    let obj = Objective::from_scenario(&sc, Model::AD2, free(&[Quantity::W]), vec![v]).unwrap();
    let r = fit(&obj, &FitOptions::default()).unwrap();
    assert!(r.warnings.is_empty(), "{:?}", r.warnings);
    assert!((value(&r, "W").0 - 0.5 * p.m_eff * 0.49).abs() < 1e-9 * p.w);
    // Normal force curves carry no G_eff or µ.
    let obj = Objective::from_scenario(
        &sc,
        Model::AD2,
        free(&[Quantity::FL, Quantity::GEff, Quantity::Mu]),
        vec![curve(&p, 1e-6, 2e-9, 9)],
    )
    .unwrap();
    let r = fit(&obj, &FitOptions::default()).unwrap();
    for q in ["G_eff", "mu"] {
        assert!(
            r.warnings
                .iter()
                .any(|w| w.starts_with(q) && w.contains("no information")),
            "{q}: {:?}",
            r.warnings
        );
    }
    assert!(r
        .parameters
        .iter()
        .any(|(n, e)| n == "G_eff" && e.std_error.is_none()));
}

#[test]
fn shipped_real_curve_fit_converges_and_reports_its_misfit() {
    let path = std::path::Path::new("data/experiments/afm_real.toml");
    let f = ExperimentFile::load(path).unwrap();
    let sc = adhfit::io::Scenario::load("data/scenarios/afm_soft_sample.toml".as_ref()).unwrap();
    let ex = f.experiments(path, sc.start().gap).unwrap();
    let bounds = f.bounds(path).unwrap();
    let free = f
        .free
        .unwrap()
        .iter()
        .map(|n| {
            let quantity: Quantity = n.parse().unwrap();
            adhfit::fit::Free {
                quantity,
                bounds: bounds.iter().find(|b| b.0 == quantity).map(|b| b.1),
            }
        })
        .collect();
    let obj = Objective::from_scenario(&sc, Model::AD2, free, ex).unwrap();
    let r = fit(&obj, &FitOptions::default()).unwrap();
    assert!(r.converged, "{}", r.reason);
    let e = &r.experiments[0];
    assert_eq!(e.points, 8400);
    let r2 = e.r2.unwrap();
    // A soft sample is not a DMT-Hertz contact: the report must say so, and that the curve
    // (no jump-in) does not determine F_L.
    assert!(
        r.warnings.iter().any(|w| w.contains("systematic misfit")),
        "{:?}",
        r.warnings
    );
    assert!(
        r.warnings.iter().any(|w| w.starts_with("F_L")),
        "{:?}",
        r.warnings
    );
    let (e_star, se) = value(&r, "E_star");
    let c = match &obj.experiments[0].kind {
        Kind::ForceCurve(t) => &t.curve,
        _ => unreachable!(),
    };
    let nu = &r.nuisance[0].1;
    let (h, f) = (&c.h, &c.force);
    // The whole curve is in the fitting range: its points are the data below.
    assert_eq!(obj.selected(0).len(), h.len());
    let n = h.len() as f64;
    let param = |name: &str| {
        r.parameters
            .iter()
            .find(|(n, _)| n == name)
            .unwrap()
            .1
            .value
    };
    let f_l = param("F_L");

    // (1) Independent Hertz fits (docs/model.md §4, eqs. 3, 4, 7, 8, path rules of §9.1),
    // written here from the equations: with the contact point c, offsets f0 and r, baseline
    // slope s, F_L, W and a_F0 held at the fit's, every point in contact (d = h − c ≥ 0) obeys
    // F − f0 − s h [− r on the retract] + F_L + F_d(d) = K d^{3/2}, with F_d = 0 while loading
    // (d at its running maximum h_U) and F_d = 2W/(a_F0 + h_U) (h_U − d)/h_U while unloading:
    // linear in the one unknown K = (4/3) E* sqrt(R_eff), so K = Σ y x / Σ x² (x = d^{3/2}).
    // Points out of contact do not depend on E*.
    let (a_f0, w) = (param("a_F0"), param("W"));
    let slope = nu.baseline_slope.unwrap();
    let ret = nu.retract_offset.unwrap();
    let (mut hu, mut detached): (Option<f64>, bool) = (None, false);
    // Σ y x and Σ x² of the approach's and the retract's contact points.
    let mut sums = [[0.0; 2]; 2];
    for &i in obj.selected(0) {
        let d = h[i] - nu.contact_offset;
        if d <= -a_f0 {
            (hu, detached) = (None, false);
            continue;
        }
        if d < 0.0 {
            detached |= hu.is_some();
            continue;
        }
        let fd = match hu {
            Some(top) if !detached && d < top => 2.0 * w / (a_f0 + top) * (top - d) / top,
            _ => {
                (hu, detached) = (Some(d), false);
                0.0
            }
        };
        let seg = usize::from(i >= c.retract_start);
        let x = d.powf(1.5);
        let y = f[i] - nu.force_offset - slope * h[i] - ret * seg as f64 + f_l + fd;
        sums[seg][0] += y * x;
        sums[seg][1] += x * x;
    }
    // A plane target: R_eff is the probe radius of the scenario file.
    let r_eff: f64 = sc.particle.radius_m;
    let e_of = |k: f64| 3.0 * k / (4.0 * r_eff.sqrt());
    let e_app = e_of(sums[0][0] / sums[0][1]);
    let e_ret = e_of(sums[1][0] / sums[1][1]);
    let e_joint = e_of((sums[0][0] + sums[1][0]) / (sums[0][1] + sums[1][1]));
    // The fit's E* minimises the cost in E* with the rest held, so it is this joint K's to
    // within its convergence: 1 % of its standard error is far more than a converged fit
    // leaves (measured 8e-4 σ) and far less than a wrong Hertz prefactor, R_eff, F_d or
    // offset would move it. The joint estimate is the Σx²-weighted mean of the approach's
    // and the retract's (434 and 282 Pa): the soft sample's unloading is softer than
    // Hertz − F_d, so the approach alone is 15 % stiffer; the fit's E* lies between them.
    assert!(
        (e_star - e_joint).abs() < 0.01 * se,
        "E* {e_star:e} ± {se:e}, independent joint Hertz fit {e_joint:e}"
    );
    assert!(
        e_ret < e_star && e_star < e_app,
        "E* {e_star:e} outside approach {e_app:e} / retract {e_ret:e}"
    );

    // (2) R² against the noise floor (σ the report's noise estimate) and the best straight
    // line F = α + β h through the curve (closed-form least squares: R² = S_hF²/(S_hh SS_tot)).
    let mean = f.iter().sum::<f64>() / n;
    let ss_tot: f64 = f.iter().map(|x| (x - mean).powi(2)).sum();
    let r2_noise = 1.0 - n * nu.noise * nu.noise / ss_tot;
    let hm = h.iter().sum::<f64>() / n;
    let shh: f64 = h.iter().map(|x| (x - hm).powi(2)).sum();
    let shf: f64 = h.iter().zip(f).map(|(x, y)| (x - hm) * (y - mean)).sum();
    let r2_line = shf * shf / (shh * ss_tot);
    // The reported R² is 1 − SS_res/SS_tot of the model values at the solution.
    let model = &obj.model_values(&r.solution).unwrap()[0];
    let ss_res: f64 = model.iter().zip(f).map(|(m, y)| (m - y).powi(2)).sum();
    assert!(
        (r2 - (1.0 - ss_res / ss_tot)).abs() < 1e-9,
        "R² {r2}, from the model values {}",
        1.0 - ss_res / ss_tot
    );
    // The "systematic misfit" warning says the residuals exceed the noise: worse than a
    // model that matches the curve to its noise (R² = 1 − Nσ²/SS_tot), better than a line.
    assert!(
        r2 < r2_noise && r2 > r2_line,
        "R² {r2}: noise-limited {r2_noise}, straight line {r2_line}"
    );

    // (3) The standard error of E* against the linearised prediction s · sqrt((JᵀJ)⁻¹_EE), J by
    // central differences of the residuals (independent of the dual Jacobian and of the
    // covariance code), inverted over all coordinates (free and nuisance) but those at a bound,
    // which the report holds (its errors are conditional on them). Measured: 1e-12 relative.
    let u = &r.solution;
    let mut jf = obj.jacobian_fd(u, 1e-6).unwrap();
    // The model is piecewise (attraction range, detachment): a residual whose point crosses a
    // piece boundary within the step has a central difference of jump / step, not a
    // derivative. Such rows (the two steps 1e-6 and 1e-7 disagree on them by orders of
    // magnitude) take the dual Jacobian's one-sided derivative; they must stay a small
    // fraction, or the check would not be independent (measured: 1 row of 8400, at the
    // detachment; with its jump / step the predicted se(E*) came out 3× too small).
    let (_, jd) = obj.jacobian(u).unwrap();
    let jf7 = obj.jacobian_fd(u, 1e-7).unwrap();
    let mut kinked = 0;
    for (i, row) in jf.iter_mut().enumerate() {
        let scale = row
            .iter()
            .chain(&jf7[i])
            .fold(1e-300f64, |a, x| a.max(x.abs()));
        let off = (row.iter().zip(&jf7[i])).any(|(a, b)| (a - b).abs() > 1e-3 * scale);
        if off {
            row.clone_from(&jd[i]);
            kinked += 1;
        }
    }
    assert!(
        kinked * 200 < jf.len(),
        "{kinked} of {} rows kinked",
        jf.len()
    );
    let keep: Vec<usize> = (0..obj.cols())
        .filter(|&j| j >= obj.set.len() || obj.set.free[j].at_bound(u[j]).is_none())
        .collect();
    let m = keep.len();
    let jtj = nalgebra::DMatrix::from_fn(m, m, |a, b| {
        jf.iter()
            .map(|row| row[keep[a]] * row[keep[b]])
            .sum::<f64>()
    });
    let inv = jtj.try_inverse().unwrap();
    let ie = obj
        .set
        .free
        .iter()
        .position(|x| x.quantity == Quantity::EStar)
        .unwrap();
    let ke = keep.iter().position(|&j| j == ie).unwrap();
    // s² = Σr²/(n − p) from the residuals themselves, p counting the coordinates kept.
    let res = obj.residuals(u).unwrap();
    let s2 = res.iter().map(|x| x * x).sum::<f64>() / (res.len() - m) as f64;
    let s2_report = r.residual_variance.unwrap();
    assert!(
        (s2_report - s2).abs() < 1e-9 * s2,
        "s² {s2_report:e}, from the residuals {s2:e}"
    );
    // E* = exp(u_E): se(E*) = E* · sd(u_E). Central differences at step 1e-6 agree with the
    // dual Jacobian to far better than 1e-3 here (measured 4.5e-7 relative on se).
    let se_pred = e_star * (s2 * inv[(ke, ke)]).sqrt();
    assert!(
        (se - se_pred).abs() < 1e-3 * se_pred,
        "se(E*) {se:e}, linearised from finite differences {se_pred:e}"
    );
    eprintln!("SE {se:e} {se_pred:e} {}", (se - se_pred).abs() / se_pred);
}

/// Levenberg–Marquardt against argmin's L-BFGS (More–Thuente line search) on the same cost
/// ½‖r‖² with the same exact gradient Jᵀr, from the same start. To give L-BFGS a fair chance
/// it works in coordinates scaled by the Jacobian's column norms at the start (LM's own
/// scaling) on the cost divided by its start value: plain coordinates make its first line
/// search overflow. LM reaches a cost L-BFGS does not reach with 3× its derivative budget,
/// which is why the fit uses it.
#[test]
fn levenberg_marquardt_beats_lbfgs_on_the_curve_problem() {
    use argmin::core::{CostFunction, Executor, Gradient, State};
    use argmin::solver::linesearch::MoreThuenteLineSearch;
    use argmin::solver::quasinewton::LBFGS;
    struct Scaled<'a> {
        obj: &'a Objective,
        u0: Vec<f64>,
        d: Vec<f64>,
        c0: f64,
    }
    impl Scaled<'_> {
        fn u(&self, v: &[f64]) -> Vec<f64> {
            self.u0
                .iter()
                .zip(v)
                .zip(&self.d)
                .map(|((u, v), d)| u + v / d)
                .collect()
        }
    }
    impl CostFunction for Scaled<'_> {
        type Param = Vec<f64>;
        type Output = f64;
        fn cost(&self, v: &Vec<f64>) -> Result<f64, argmin::core::Error> {
            let r = self.obj.residuals(&self.u(v))?;
            Ok(0.5 * r.iter().map(|x| x * x).sum::<f64>() / self.c0)
        }
    }
    impl Gradient for Scaled<'_> {
        type Param = Vec<f64>;
        type Gradient = Vec<f64>;
        fn gradient(&self, v: &Vec<f64>) -> Result<Vec<f64>, argmin::core::Error> {
            let (r, j) = self.obj.jacobian(&self.u(v))?;
            Ok((0..v.len())
                .map(|c| {
                    r.iter().zip(&j).map(|(r, row)| r * row[c]).sum::<f64>() / self.d[c] / self.c0
                })
                .collect())
        }
    }
    let sc = scenario();
    let p = sc.scene(Model::AD2).unwrap().params;
    let ex = vec![curve(&p, 0.5e-6, 2e-9, 1), curve(&p, 2e-6, 2e-9, 2)];
    let obj = Objective::from_scenario(&sc, Model::AD2, free(&NORMAL), ex).unwrap();
    let opts = FitOptions {
        initial: off(&p, &NORMAL, &obj),
        ..FitOptions::default()
    };
    let lm = fit(&obj, &opts).unwrap();
    let u0 = adhfit::fit::initial_coordinates(&obj, &opts);
    let (r0, j0) = obj.jacobian(&u0).unwrap();
    let d: Vec<f64> = (0..u0.len())
        .map(|c| {
            j0.iter()
                .map(|row| row[c] * row[c])
                .sum::<f64>()
                .sqrt()
                .max(1e-300)
        })
        .collect();
    let c0 = 0.5 * r0.iter().map(|x| x * x).sum::<f64>();
    let problem = Scaled {
        obj: &obj,
        u0: u0.clone(),
        d,
        c0,
    };
    let budget = lm.effort.gradient_evaluations * 3;
    let res = Executor::new(problem, LBFGS::new(MoreThuenteLineSearch::new(), 7))
        .configure(|s| s.param(vec![0.0; u0.len()]).max_iters(budget))
        .run()
        .unwrap();
    let lbfgs_cost = res.state().get_best_cost() * c0;
    let grads = res
        .problem()
        .counts
        .get("gradient_count")
        .copied()
        .unwrap_or(0);
    eprintln!(
        "LM: cost {:.6e} with {} Jacobians; L-BFGS: cost {lbfgs_cost:.6e} after {} iterations, \
         {grads} gradients ({:?})",
        lm.cost,
        lm.effort.gradient_evaluations,
        res.state().get_iter(),
        res.state().get_termination_reason()
    );
    // L-BFGS must have made progress for the comparison to mean anything.
    assert!(
        lbfgs_cost < 0.5 * c0,
        "L-BFGS made no progress: {lbfgs_cost:e} from {c0:e}"
    );
    assert!(
        lm.cost < lbfgs_cost,
        "LM {} vs L-BFGS {lbfgs_cost}",
        lm.cost
    );
}

#[test]
fn force_history_recovers_hysteresis_shear_modulus_and_friction() {
    use adhfit::fit::History;
    let sc = scenario();
    let p = sc.scene(Model::AD2).unwrap().params;
    let qs = [Quantity::W, Quantity::GEff, Quantity::Mu];
    // F_N and F_T sampled every 0.1 ns over the contact (t_L ≈ 0.34 ns, t_A ≈ 4.33 ns).
    let t: Vec<f64> = (1..=48).map(|i| i as f64 * 0.1e-9).collect();
    let n = t.len();
    let history = |f_n: Vec<f64>, f_t: Vec<f64>| Experiment {
        name: "history".into(),
        weight: 1.0,
        kind: Kind::History(History {
            start: sc.start(),
            t: t.clone(),
            f_n: Some((f_n, 1e-9)),
            f_t: Some((f_t, 1e-9)),
        }),
    };
    // Synthesise the samples with the model at the truth, then fit them.
    let probe = Objective::from_scenario(
        &sc,
        Model::AD2,
        free(&qs),
        vec![history(vec![0.0; n], vec![0.0; n])],
    )
    .unwrap();
    let truth = probe.coordinates(&p);
    let pred = probe.predictions(&truth).unwrap().remove(0);
    let (f_n, f_t) = pred.split_at(n);
    assert!(f_n.iter().any(|&f| f > 1e-6) && f_t.iter().any(|&f| f.abs() > 1e-7));
    let obj = Objective::from_scenario(
        &sc,
        Model::AD2,
        free(&qs),
        vec![history(f_n.to_vec(), f_t.to_vec())],
    )
    .unwrap();
    let opts = FitOptions {
        initial: qs
            .iter()
            .map(|&q| (q, 1.5 * obj.set.value_of(&p, q)))
            .collect(),
        starts: 4,
        ..FitOptions::default()
    };
    let r = fit(&obj, &opts).unwrap();
    assert!(r.converged, "{}", r.reason);
    for q in qs {
        let t = obj.set.value_of(&p, q);
        let (v, _) = value(&r, q.name());
        assert!(((v - t) / t).abs() < 1e-6, "{q}: {v:e} vs {t:e}");
    }
}

/// A single shipped curve: the fit from the data-derived start and the fit from the true
/// parameters end at the same least-squares minimum (same cost, same values). The valley
/// along F_L·k_H = const with the range edge pinned between two retract points once stopped
/// the optimiser 2 cost units short (F_L 2σ off), on rejected steps across the cut-off.
#[test]
fn a_single_curve_fit_reaches_the_minimum_from_the_guess_and_from_the_truth() {
    let sc = scenario();
    let p = sc.scene(Model::AD2).unwrap().params;
    let c = adhfit::io::read_curve("data/curves/silica_1uN.csv".as_ref()).unwrap();
    let obj = Objective::from_scenario(
        &sc,
        Model::AD2,
        free(&NORMAL),
        vec![Experiment::force_curve(c)],
    )
    .unwrap();
    let from_guess = fit(&obj, &FitOptions::default()).unwrap();
    let truth: Vec<(Quantity, f64)> = NORMAL
        .iter()
        .map(|&q| (q, obj.set.value_of(&p, q)))
        .collect();
    let from_truth = fit(
        &obj,
        &FitOptions {
            initial: truth,
            ..FitOptions::default()
        },
    )
    .unwrap();
    assert!(from_guess.converged && from_truth.converged);
    let cost = |r: &FitReport| {
        let res = obj.residuals(&r.solution).unwrap();
        0.5 * res.iter().map(|x| x * x).sum::<f64>()
    };
    let (a, b) = (cost(&from_guess), cost(&from_truth));
    assert!((a - b).abs() < 1e-6 * b, "costs {a} and {b}");
    for q in NORMAL {
        let (va, se) = value(&from_guess, q.name());
        let (vb, _) = value(&from_truth, q.name());
        assert!(
            (va - vb).abs() < 0.01 * se,
            "{q}: {va:e} vs {vb:e} (σ {se:e})"
        );
    }
}
