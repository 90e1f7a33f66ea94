//! The exact Jacobian of a Hertz fit of one curve (the profile's case, `solve::profile`) in
//! closed form: the model F = E* g(h − c) + f₀ + s h with g(δ) = (4/3) √R δ^{3/2} for δ > 0
//! (docs/model.md §2, eq. 4) has the columns
//! - ∂F/∂u₀ = g(δ) ∂E*/∂u₀ (the free modulus's coordinate, E or E* through the material rule),
//! - ∂F/∂u_e = −L E* g′(δ), g′(δ) = (3/2) g(δ)/δ = 2 √R √δ (the range edge e = L u_e,
//!   c = e + a_F0),
//! - ∂F/∂u_f = L_f and ∂F/∂u_s = L_s h (the baseline's, as `Objective::jacobian_rows` writes
//!   them),
//!
//! each times the row's weight. One pass over the fitted points with one square root each,
//! where the objective's general path evaluates the path force and all of its parameter
//! derivatives; `objective::jacobian`'s rows are the reference it is tested against.

use num_dual::Dual64;

use crate::experiment::CurveTarget;
use crate::objective::{Objective, Rows};
use adhfit_core::contact::hertz;

/// The Jacobian rows of `obj` at `u`, where `t` is its one experiment, a Hertz curve whose
/// nuisances are the contact offset and the baseline (offset, and slope where fitted), and
/// the one free parameter is the modulus; `None` where ∂E*/∂u₀ is not finite.
pub(super) fn hertz_jacobian(obj: &Objective, t: &CurveTarget, u: &[f64]) -> Option<Rows> {
    let p = obj.params(u);
    // ∂E*/∂u₀ by one dual evaluation of the parameter map.
    let x = obj.set.free[0].value(Dual64::new(u[0], 1.0));
    let de = obj.set.params(&[x]).e_star.eps;
    if !de.is_finite() {
        return None;
    }
    let (col, n) = obj.nuisance_columns(0);
    let scales = obj.nuisance_scales(0);
    let c = obj.nuisance_values(0, u)[0];
    let kinds = t.nuisance();
    let (_, weight) = obj.data(0);
    let index = obj.selected(0);
    // ∂F/∂u_e = −L E* (3/2) κ √δ with κ = (4/3) √R, g(δ) = κ δ √δ; −L E* φ′(δ) for
    // another tip law.
    let edge = -scales[0] * p.e_star * 1.5 * hertz(1.0, p.r_eff, 1.0);
    let mut jac = Rows::zeros(index.len(), obj.cols());
    for (row, (&i, &w)) in index.iter().zip(weight).enumerate() {
        let out = jac.row_mut(row);
        let d = t.curve.h[i] - c;
        match t.tip {
            _ if d <= 0.0 => {}
            None => {
                out[0] = hertz(1.0, p.r_eff, d) * de * w;
                out[col] = edge * d.sqrt() * w;
            }
            Some(law) => {
                out[0] = law.force_per_modulus(d) * de * w;
                out[col] = -scales[0] * p.e_star * law.stiffness_per_modulus(d) * w;
            }
        }
        for j in 1..n {
            out[col + j] = t.linear_derivative(kinds[j], i) * scales[j] * w;
        }
    }
    Some(jac)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::FitRange;
    use crate::experiment::{Experiment, Kind};
    use crate::model::FitModel;
    use crate::objective::Setup;
    use crate::quantity::{Free, Quantity};
    use adhfit_afm::afm::{ForceCurve, Segments};
    use adhfit_afm::io::ProbeSettings;

    /// A Hertz approach of 1500 points (E* = 2 kPa, R = 5 µm, contact 1 µm into a 4 µm ramp,
    /// a tilted baseline and a 1 pN wiggle) with E or E* free, the baseline slope fitted or
    /// not, and a soft probe (E* is then not proportional to E).
    fn objective(q: Quantity, slope: bool) -> Objective {
        let kappa = 4.0 / 3.0 * 5e-6f64.sqrt();
        let n = 1500;
        let h: Vec<f64> = (0..n)
            .map(|i| -3e-6 + 4e-6 * i as f64 / (n - 1) as f64)
            .collect();
        let f: Vec<f64> = (h.iter().enumerate())
            .map(|(i, &x)| {
                let d = (x + 2e-6).max(0.0);
                2e3 * kappa * d * d.sqrt() + 5e-11 + 3e-6 * x + 1e-12 * (0.7 * i as f64).sin()
            })
            .collect();
        let curve = ForceCurve::new("hertz", h, f, n).unwrap();
        let probe = ProbeSettings {
            radius_m: Some(5e-6),
            sample_poisson: Some(0.3),
            probe_modulus_pa: Some(1e4),
            probe_poisson: Some(0.2),
            ..ProbeSettings::default()
        };
        let free = [Free {
            quantity: q,
            bounds: None,
        }];
        let parts = Setup::Probe(probe.resolve().unwrap())
            .parts(FitModel::Hertz, &free)
            .unwrap();
        let e = Experiment {
            name: "hertz".into(),
            weight: 1.0,
            kind: Kind::ForceCurve(CurveTarget {
                curve,
                sigma: Some(1e-12),
                baseline_slope: slope,
                retract_offset: false,
                range: FitRange {
                    segments: Segments::Approach,
                    ..Default::default()
                },
                contact: Default::default(),
                tip: None,
                jkr: false,
                baseline: Default::default(),
                weight_cp: None,
                smoothing: None,
            }),
        };
        Objective::new(parts.set, parts.scene, parts.options, vec![e]).unwrap()
    }

    /// The closed-form rows equal the objective's own (`Objective::jacobian_rows`) to 1e-10
    /// relative of each column's largest entry, with the contact offset between points and
    /// exactly at one (δ = 0 there: both give 0).
    #[test]
    fn the_closed_form_rows_are_the_objectives() {
        for (q, slope) in [
            (Quantity::E, true),
            (Quantity::E, false),
            (Quantity::EStar, true),
        ] {
            let obj = objective(q, slope);
            let Kind::ForceCurve(t) = &obj.experiments[0].kind else {
                unreachable!()
            };
            let scale = obj.nuisance_scales(0)[0];
            for c in [-2.1234e-6, t.curve.h[300]] {
                let mut u = vec![obj.set.free[0].coordinate(3e3), c / scale, 0.4, 0.1];
                u.truncate(obj.cols());
                let got = hertz_jacobian(&obj, t, &u).unwrap();
                let (_, want) = obj.jacobian_rows(&u).unwrap();
                assert_eq!((got.rows(), got.cols()), (want.rows(), want.cols()));
                for j in 0..want.cols() {
                    let big = want.iter().map(|r| r[j].abs()).fold(0.0, f64::max);
                    assert!(big > 0.0, "{q:?} column {j} vanishes");
                    for (i, (a, b)) in got.iter().zip(want.iter()).enumerate() {
                        let d = (a[j] - b[j]).abs() / big;
                        assert!(
                            d < 1e-10,
                            "{q:?} slope {slope} c {c:e} row {i} col {j}: {d:e}"
                        );
                    }
                }
            }
        }
    }
}
