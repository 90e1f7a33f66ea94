//! The quasi-static path force of docs/model.md §9 with its partial derivatives in closed form:
//! f64 only (no dual numbers, no feature), for the Jacobian of a force-curve fit. The branch
//! of every point is the generic path's (`path::next_branch`, which
//! [`path_force_into`](super::path::path_force_into) walks) and its force the generic law's
//! ([`normal_force`]); only the derivatives are written here, by hand for each branch law
//! (eqs. 1, 3, 4, 7, 8, 9), including the dependence of the unloading and detachment branches
//! on the turning point h_U and on F_d0 = 2W/(a_F0 + h_U).

use crate::contact::model::NormalModel;
use crate::contact::normal::{dissipation_amplitude, normal_force, Branch};
use crate::contact::params::Params;
use crate::contact::path::next_branch;

/// The force at one point of a path and its partial derivatives by the parameter fields the
/// normal law reads (R_eff is held: no fit frees it).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PointGradient {
    /// Force F_N [N] (bit for bit that of [`path_force`](super::path::path_force)).
    pub force: f64,
    /// ∂F_N/∂a_F0 [N/m] at fixed overlaps.
    pub d_a_f0: f64,
    /// ∂F_N/∂F_L [N/N].
    pub d_f_l: f64,
    /// ∂F_N/∂W [N/J = 1/m].
    pub d_w: f64,
    /// ∂F_N/∂E* [N/Pa = m²].
    pub d_e_star: f64,
    /// ∂F_N/∂s [N/m] for a common shift s of every overlap of the path (h_i → h_i + s): the
    /// local slope plus, on unloading and detachment, the shift of the turning point h_U. A
    /// contact offset c (h_i = x_i − c) has ∂F_N/∂c = −∂F_N/∂s.
    pub d_shift: f64,
    /// ∂F_N/∂a_F0 [N/m] with the overlaps moving with it, h_i = x_i − e − a_F0 (a fixed range
    /// edge e, the fit's coordinate): `d_a_f0 − d_shift`, in closed form without the
    /// cancellation of that difference near the edge (on attraction branches
    /// 2 F a_F0 (a_F0 + h)/(a_F0 − h)³; F_d0 = 2W/(a_F0 + h_U) is then constant).
    pub d_a_f0_edge: f64,
}

/// The force along a path and its partial derivatives ([`PointGradient`]), one entry per point
/// in path order (an array of points: the fit reads every quantity of a point together, and
/// the walk writes one entry per point).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PathGradient {
    /// Point i of the path.
    pub points: Vec<PointGradient>,
}

impl PathGradient {
    /// Number of points.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Whether it holds no point.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }
}

/// The hysteresis amplitude F_d0 = 2W/(a_F0 + h_U) [N] of a cycle (eq. 7) with its partial
/// derivatives by W [1/m], a_F0 [N/m] and the shift s of h_U [N/m]; all 0 for AnD.
#[derive(Clone, Copy, Debug, Default)]
struct Amplitude {
    f_d0: f64,
    d_w: f64,
    d_a: f64,
    d_s: f64,
}

impl Amplitude {
    /// F_d0 at the turning point `h_u` [m] (eq. 7) and its derivatives.
    fn at(model: NormalModel, p: &Params<f64>, h_u: f64) -> Self {
        match model {
            NormalModel::AnD => Amplitude::default(),
            NormalModel::AD => {
                let f_d0 = dissipation_amplitude(p.w, p.a_f0, h_u);
                let inv = 1.0 / (p.a_f0 + h_u);
                Amplitude {
                    f_d0,
                    d_w: 2.0 * inv,
                    d_a: -f_d0 * inv,
                    d_s: -f_d0 * inv,
                }
            }
        }
    }
}

/// The derivatives `[∂a_F0, ∂F_L, ∂W, ∂E*, ∂s, ∂a_F0 at a fixed edge]` of F_N at overlap `h`
/// [m] in range on branch `b`, whose cycle's hysteresis amplitude and its derivatives are `amp`;
/// `sr` = sqrt(R_eff).
#[inline]
fn gradient_at(p: &Params<f64>, sr: f64, b: &Branch<f64>, amp: &Amplitude, h: f64) -> [f64; 6] {
    match *b {
        Branch::Approach => attraction_gradient(p.f_l, p.a_f0, h, &Amplitude::default()),
        Branch::Detachment { .. } => attraction_gradient(p.f_l, p.a_f0, h, amp),
        Branch::Loading => {
            let (d_e, d_h) = hertz_gradient(p.e_star, sr, h);
            [0.0, -1.0, 0.0, d_e, d_h, -d_h]
        }
        Branch::Unloading { h_u, .. } => {
            let (d_e, d_h) = hertz_gradient(p.e_star, sr, h);
            // Eq. 8: F_d = F_d0 q, q = (h_U − h)/h_U; under a shift both h and h_U move,
            // ∂q/∂s = (h − h_U)/h_U² (h_U ≤ 0 cannot unload; there F_d = F_d0, as eq. 8's code).
            let (q, dq) = if h_u <= 0.0 {
                (1.0, 0.0)
            } else {
                ((h_u - h) / h_u, (h - h_u) / (h_u * h_u))
            };
            [
                -amp.d_a * q,
                -1.0,
                -amp.d_w * q,
                d_e,
                d_h - amp.d_s * q - amp.f_d0 * dq,
                // F_d0's a_F0 and h_U parts cancel exactly (a_F0 + h_U is held).
                amp.f_d0 * dq - d_h,
            ]
        }
    }
}

/// The derivatives of Hertz F_H = (4/3) E* sqrt(R) h^{3/2} (eq. 4,
/// [`hertz`](super::normal::hertz)): ∂F_H/∂E* = F_H/E* and dF_H/dh = 2 E* sqrt(R h); both 0
/// for h ≤ 0.
#[inline]
fn hertz_gradient(e_star: f64, sr: f64, h: f64) -> (f64, f64) {
    if h <= 0.0 {
        return (0.0, 0.0);
    }
    let sh = h.sqrt();
    (sr * h * sh * (4.0 / 3.0), 2.0 * e_star * sr * sh)
}

/// The derivatives of the attraction −F a_F0²/(a_F0 − h)² with F = F_L + F_d0 (eq. 1 with
/// F_d0 = 0, eq. 9): ∂/∂F = −a²/d², ∂/∂a_F0 = 2 F a h/d³ (d = a_F0 − h), ∂/∂h = −2 F a²/d³, plus
/// those of F_d0 through ∂/∂F.
#[inline]
fn attraction_gradient(f_l: f64, a: f64, h: f64, amp: &Amplitude) -> [f64; 6] {
    let f = f_l + amp.f_d0;
    let d = a - h;
    let g = a * a / (d * d);
    let d_f = -g;
    let g3 = 2.0 * f / d;
    [
        g3 * g * h / a + d_f * amp.d_a,
        d_f,
        d_f * amp.d_w,
        0.0,
        -g3 * g + d_f * amp.d_s,
        g3 * g * (a + h) / a,
    ]
}

/// [`path_force_into`](super::path::path_force_into) of the overlaps `h` [m] with its partial
/// derivatives ([`PathGradient`]), written into `out` (cleared first; no allocation once its
/// arrays hold the path's length). The branch of each point follows docs/model.md §9.1 as the
/// generic path takes it (decisions on the same f64 values, so a point exactly at a switch
/// takes the same branch); out of range (h ≤ −a_F0) the force and its derivatives are 0 (the
/// cut-off is a jump, not differentiated).
pub fn path_force_gradient_into(
    p: &Params<f64>,
    model: NormalModel,
    h: impl IntoIterator<Item = f64>,
    out: &mut PathGradient,
) {
    out.points.clear();
    let sr = p.r_eff.sqrt();
    let (mut branch, mut amp) = (Branch::Approach, Amplitude::default());
    let mut prev = 0.0;
    // One entry per overlap, in order: `extend` of a mapped slice reserves once and writes
    // each entry without a push's capacity check (a fifth faster than pushing, in a Jacobian).
    out.points.extend(h.into_iter().map(|x| {
        let next = next_branch(p, model, branch, x, prev);
        if matches!(branch, Branch::Loading) && !matches!(next, Branch::Loading) {
            // The previous point was the maximum overlap of this cycle (eq. 7).
            amp = Amplitude::at(model, p, prev);
        }
        branch = next;
        prev = x;
        if x > -p.a_f0 {
            let [d_a_f0, d_f_l, d_w, d_e_star, d_shift, d_a_f0_edge] =
                gradient_at(p, sr, &branch, &amp, x);
            PointGradient {
                force: normal_force(p, &branch, x),
                d_a_f0,
                d_f_l,
                d_w,
                d_e_star,
                d_shift,
                d_a_f0_edge,
            }
        } else {
            PointGradient::default()
        }
    }));
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::path::path_force;

    /// Several cycles: approach from beyond the range, load, partial unload and reload past
    /// h_U, unload into detachment and back in (re-touch), out of range and a second loop;
    /// with points exactly at 0, at h_U and at −a_F0.
    fn cycles(a: f64) -> Vec<f64> {
        let mut h = Vec::new();
        let mut ramp = |from: f64, to: f64, n: usize| {
            h.extend((0..n).map(|i| from + (to - from) * i as f64 / n as f64));
        };
        ramp(-1.5 * a, 0.0, 40);
        ramp(0.0, 1.2e-9, 50);
        ramp(1.2e-9, 0.5e-9, 35);
        ramp(0.5e-9, 1.2e-9, 35);
        ramp(1.2e-9, 1.6e-9, 20);
        ramp(1.6e-9, -0.5 * a, 60);
        ramp(-0.5 * a, 0.3e-9, 20);
        ramp(0.3e-9, -a, 30);
        ramp(-a, -1.2 * a, 5);
        ramp(-1.2 * a, 2e-9, 50);
        ramp(2e-9, 0.0, 25);
        ramp(0.0, -2.0 * a, 25);
        h
    }

    fn params() -> Params<f64> {
        let mut p = Params::reference_case();
        p.f_l = 50e-9;
        p.w = 0.8e-15;
        p
    }

    fn gradient(p: &Params<f64>, model: NormalModel, h: &[f64]) -> PathGradient {
        let mut g = PathGradient::default();
        path_force_gradient_into(p, model, h.iter().copied(), &mut g);
        g
    }

    /// Quantity `f` of every point of `g`.
    fn column(g: &PathGradient, f: impl Fn(&PointGradient) -> f64) -> Vec<f64> {
        g.points.iter().map(f).collect()
    }

    /// The columns of `g` in the order a_F0, F_L, W, E*, shift.
    fn columns(g: &PathGradient) -> [Vec<f64>; 5] {
        [
            column(g, |q| q.d_a_f0),
            column(g, |q| q.d_f_l),
            column(g, |q| q.d_w),
            column(g, |q| q.d_e_star),
            column(g, |q| q.d_shift),
        ]
    }

    /// `p` moved by `d` in direction `k` (a_F0, F_L, W, E*; 4: the shift, returned apart).
    fn moved(p: &Params<f64>, k: usize, d: f64) -> (Params<f64>, f64) {
        let mut q = *p;
        match k {
            0 => q.a_f0 += d,
            1 => q.f_l += d,
            2 => q.w += d,
            3 => q.e_star += d,
            _ => return (q, d),
        }
        (q, 0.0)
    }

    #[test]
    fn edge_derivative_is_the_difference() {
        for model in [NormalModel::AD, NormalModel::AnD] {
            let p = params();
            let g = gradient(&p, model, &cycles(p.a_f0));
            let scale = g.points.iter().map(|q| q.d_shift.abs()).fold(0.0, f64::max);
            for (i, q) in g.points.iter().enumerate() {
                let d = q.d_a_f0 - q.d_shift;
                assert!(
                    (q.d_a_f0_edge - d).abs() <= 1e-12 * scale,
                    "{model:?} point {i}"
                );
            }
        }
    }

    #[test]
    fn force_is_that_of_the_path() {
        for model in [NormalModel::AD, NormalModel::AnD] {
            let p = params();
            let h = cycles(p.a_f0);
            assert_eq!(
                column(&gradient(&p, model, &h), |q| q.force),
                path_force(&p, model, &h)
            );
        }
    }

    #[cfg(feature = "dual")]
    #[test]
    fn gradient_matches_dual_numbers() {
        use num_dual::Dual64;
        for model in [NormalModel::AD, NormalModel::AnD] {
            let p = params();
            let h = cycles(p.a_f0);
            let g = gradient(&p, model, &h);
            for (k, col) in columns(&g).into_iter().enumerate() {
                let mut q = p.map(Dual64::from_re);
                let field = match k {
                    0 => Some(&mut q.a_f0),
                    1 => Some(&mut q.f_l),
                    2 => Some(&mut q.w),
                    3 => Some(&mut q.e_star),
                    _ => None,
                };
                let s = match field {
                    Some(x) => {
                        x.eps = 1.0;
                        0.0
                    }
                    None => 1.0,
                };
                let hd: Vec<Dual64> = h.iter().map(|&x| Dual64::new(x, s)).collect();
                let d = path_force(&q, model, &hd);
                let scale = d.iter().map(|x| x.eps.abs()).fold(0.0, f64::max);
                for (i, di) in d.iter().enumerate() {
                    let tol = 1e-10 * col[i].abs().max(di.eps.abs()) + 1e-15 * scale;
                    assert!(
                        (col[i] - di.eps).abs() <= tol,
                        "{model:?} direction {k}, point {i} (h = {:e}): {:e} vs dual {:e}",
                        h[i],
                        col[i],
                        di.eps
                    );
                }
            }
        }
    }

    #[test]
    fn gradient_matches_central_differences() {
        // Away from the switches (no point within the step of 0, h_U or −a_F0), a central
        // difference of relative step 1e-6 agrees to ~1e-6.
        for model in [NormalModel::AD, NormalModel::AnD] {
            let p = params();
            let h: Vec<f64> = cycles(p.a_f0).iter().map(|x| x + 0.0123e-9).collect();
            let g = gradient(&p, model, &h);
            let steps = [p.a_f0, p.f_l, p.w, p.e_star, 1e-9].map(|x| 1e-7 * x);
            for (k, col) in columns(&g).into_iter().enumerate() {
                let at = |d: f64| {
                    let (q, s) = moved(&p, k, d);
                    let hs: Vec<f64> = h.iter().map(|x| x + s).collect();
                    path_force(&q, model, &hs)
                };
                let (fa, fb) = (at(steps[k]), at(-steps[k]));
                let scale = col.iter().map(|x| x.abs()).fold(0.0, f64::max);
                for i in 0..h.len() {
                    let fd = (fa[i] - fb[i]) / (2.0 * steps[k]);
                    assert!(
                        (col[i] - fd).abs() <= 1e-5 * col[i].abs() + 1e-7 * scale,
                        "{model:?} direction {k}, point {i}: {:e} vs {fd:e}",
                        col[i]
                    );
                }
            }
        }
    }
}
