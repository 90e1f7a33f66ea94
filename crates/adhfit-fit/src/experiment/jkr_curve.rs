//! A force curve's JKR model (`--model jkr`): the force of an adhesive elastic paraboloid
//! under displacement control ([`jkr_force_at`], Johnson, Kendall & Roberts 1971), with the
//! history an AFM curve gives it. On the approach the contact forms at zero indentation
//! (the tip jumps in: F = −(4/3)π w R there) and follows the stable branch; on the retract
//! it follows that branch below zero indentation down to its least indentation δ*, where
//! the tip jumps off at F = −(5/6)π w R, having passed the largest adhesive force
//! −(3/2)π w R. Out of contact the force is 0 (the baselines are the curve's nuisances).

use crate::experiment::CurveTarget;
use adhfit_core::contact::{jkr_force_at, Params};
use adhfit_core::real::Real;

impl CurveTarget {
    /// Whether the curve's model force is affine in E* at fixed other parameters (Hertz's and
    /// the tip laws' terms are proportional to it, docs/model.md §4): not for JKR, whose
    /// contact radius depends on w/E*.
    pub(crate) fn affine_in_e_star(&self) -> bool {
        !self.jkr
    }

    /// The JKR force [N] at the overlaps `h` [m] (h_data − c, in the curve's point order),
    /// appended to `out`: points before `retract_start` are the approach.
    pub(crate) fn jkr_force_into<T: Real>(
        &self,
        p: &Params<T>,
        h: impl Iterator<Item = T>,
        out: &mut Vec<T>,
    ) {
        let n_app = self.curve.retract_start;
        out.extend(h.enumerate().map(|(i, d)| {
            let in_contact = i >= n_app || d.re() >= 0.0;
            let f = in_contact.then(|| jkr_force_at(d, p.r_eff, p.e_star, p.w_adh));
            f.flatten().unwrap_or(T::zero())
        }));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::{ContactSettings, FitRange};
    use adhfit_afm::afm::ForceCurve;
    use std::f64::consts::PI;

    fn target(h: Vec<f64>, retract_start: usize) -> CurveTarget {
        let n = h.len();
        CurveTarget {
            curve: ForceCurve::new("jkr", h, vec![0.0; n], retract_start).unwrap(),
            sigma: Some(1e-12),
            baseline_slope: false,
            retract_offset: false,
            range: FitRange::default(),
            contact: ContactSettings::default(),
            tip: None,
            jkr: true,
            weight_cp: None,
            smoothing: None,
            baseline: Default::default(),
        }
    }

    #[test]
    fn the_approach_jumps_in_at_zero_indentation_and_the_retract_holds_on_below_it() {
        let (r, e, w) = (5e-6, 20e3, 1e-3);
        let p = Params {
            r_eff: r,
            e_star: e,
            w_adh: w,
            ..Params::reference_case()
        };
        // δ* = −(3/4)(π² w² R / E*²)^{1/3} (a*³ = π w R²/(8E*) in δ(a)): about −93 nm here.
        let d_star = -0.75 * (PI * PI * w * w * r / (e * e)).cbrt();
        // 0, 10, …, 200 nm minus 100 nm, out and back.
        let app: Vec<f64> = (0..=20).map(|i| f64::from(i) * 10e-9 - 100e-9).collect();
        let h: Vec<f64> = app.iter().chain(app.iter().rev()).copied().collect();
        let t = target(h.clone(), app.len());
        let mut out = Vec::new();
        t.jkr_force_into(&p, h.iter().copied(), &mut out);
        for (i, (&d, &f)) in h.iter().zip(&out).enumerate() {
            let retract = i >= app.len();
            let branch = jkr_force_at(d, r, e, w);
            match (retract, d >= 0.0, d > d_star) {
                (false, true, _) | (true, _, true) => assert_eq!(Some(f), branch, "{i}"),
                _ => assert!(f.abs() < f64::MIN_POSITIVE, "{i}: {d:e}"),
            }
        }
        // The retract at −50 nm is in contact and adhesive; the approach there is not.
        let at = |x: f64, retract: bool| {
            let k = h
                .iter()
                .enumerate()
                .position(|(i, &d)| (d - x).abs() < 1e-12 && (i >= app.len()) == retract);
            out[k.unwrap()]
        };
        assert!(at(-50e-9, false).abs() < f64::MIN_POSITIVE);
        assert!(at(-50e-9, true) < -0.5 * PI * w * r);
        // At zero indentation: a³ = 2π w R²/E*, F = −(4/3)π w R.
        let f0 = jkr_force_at(0.0, r, e, w).unwrap();
        assert!((f0 / (-4.0 / 3.0 * PI * w * r) - 1.0).abs() < 1e-9, "{f0}");
    }
}
