//! Quasi-static force along a measured overlap path (docs/model.md §9): an AFM approach/retract
//! curve needs no time integration, only the branch law of §4 evaluated with the history of the
//! path (the maximum overlap h_U reached so far, whether contact has happened).

use crate::contact::model::NormalModel;
use crate::contact::normal::{dissipation_amplitude, normal_force, Branch};
use crate::contact::params::Params;
use crate::real::Real;

/// Force F_N [N] at each overlap of the path `h` [m], in path order. Outside the range
/// (h ≤ −a_F0) the force is 0; the branch follows docs/model.md §4: approach until the first
/// contact, loading at the running maximum, unloading below it (reloading follows the unloading
/// curve back up), detachment after contact ends; leaving the range ends the cycle.
pub fn path_force<T: Real>(p: &Params<T>, model: NormalModel, h: &[T]) -> Vec<T> {
    let mut out = Vec::with_capacity(h.len());
    path_force_into(p, model, h.iter().copied(), &mut out);
    out
}

/// [`path_force`] of the overlaps `h` [m] appended to `out`, without an overlap or force
/// vector of its own (a fit's Jacobian of a long curve allocates once instead of three
/// times).
pub fn path_force_into<T: Real>(
    p: &Params<T>,
    model: NormalModel,
    h: impl IntoIterator<Item = T>,
    out: &mut Vec<T>,
) {
    let mut branch = Branch::Approach;
    let mut prev = T::zero();
    for hi in h {
        let in_range = hi.re() > -p.a_f0.re();
        branch = next_branch(p, model, branch, hi, prev);
        out.push(if in_range {
            normal_force(p, &branch, hi)
        } else {
            T::zero()
        });
        prev = hi;
    }
}

/// The branch at overlap `h` [m] of a path that was on `branch` at the previous overlap `prev`
/// (docs/model.md §9.1: approach until the first contact, loading at the running maximum,
/// unloading below it, detachment after contact ends; leaving the range h ≤ −a_F0 ends the
/// cycle). The decisions are taken on the real parts, so every scalar type takes the same
/// branch at the same point.
pub(crate) fn next_branch<T: Real>(
    p: &Params<T>,
    model: NormalModel,
    branch: Branch<T>,
    h: T,
    prev: T,
) -> Branch<T> {
    let (x, in_range) = (h.re(), h.re() > -p.a_f0.re());
    match branch {
        Branch::Approach | Branch::Detachment { .. } if !in_range => Branch::Approach,
        Branch::Approach | Branch::Detachment { .. } if x >= 0.0 => Branch::Loading,
        Branch::Loading if x < prev.re() => {
            // The previous point was the maximum overlap of this cycle.
            let f_d0 = match model {
                NormalModel::AD => dissipation_amplitude(p.w, p.a_f0, prev),
                NormalModel::AnD => T::zero(),
            };
            if x < 0.0 {
                Branch::Detachment { f_d0 }
            } else {
                Branch::Unloading { h_u: prev, f_d0 }
            }
        }
        Branch::Unloading { f_d0, .. } if x < 0.0 => Branch::Detachment { f_d0 },
        Branch::Unloading { h_u, .. } if x >= h_u.re() => Branch::Loading,
        b => b,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::params::Params;
    use approx::assert_relative_eq;

    /// Approach from beyond the range to h_max and back out, `n` points each way.
    fn path(a: f64, h_max: f64, n: usize) -> Vec<f64> {
        let lo = -1.5 * a;
        let up = (0..=n).map(|i| lo + (h_max - lo) * i as f64 / n as f64);
        let down = (1..=n).map(|i| h_max - (h_max - lo) * i as f64 / n as f64);
        up.chain(down).collect()
    }

    #[test]
    fn loop_work_is_w_for_ad_and_zero_for_and() {
        let p = Params::reference_case();
        for h_max in [0.2e-9, 1.3e-9, 5e-9] {
            let h = path(p.a_f0, h_max, 200_000);
            for (model, expect) in [(NormalModel::AD, p.w), (NormalModel::AnD, 0.0)] {
                let f = path_force(&p, model, &h);
                // Energy dissipated around the loop: ∮ F dh (trapezoid; F = dU/dh).
                let mut w = 0.0;
                for i in 1..h.len() {
                    w += 0.5 * (f[i] + f[i - 1]) * (h[i] - h[i - 1]);
                }
                // The cut-off at ±a_F0 is crossed at the same grid point both ways.
                assert!(
                    (w - expect).abs() <= 1e-4 * p.w,
                    "{model:?} {h_max:e}: {w:e}"
                );
            }
        }
    }

    #[test]
    fn pull_off_falls_with_maximum_load() {
        // docs/model.md §9: F_A = F_L + 2W/(a_F0 + h_U).
        let p = Params::reference_case();
        for h_max in [0.5e-9, 1.3165e-9, 4e-9] {
            let h = path(p.a_f0, h_max, 20_000);
            let f = path_force(&p, NormalModel::AD, &h);
            let min = f.iter().cloned().fold(f64::INFINITY, f64::min);
            assert_relative_eq!(
                -min,
                p.f_l + 2.0 * p.w / (p.a_f0 + h_max),
                max_relative = 1e-3,
                epsilon = 0.0
            );
        }
    }
}
