//! Contact-point weighting of a force curve's residuals (`--weight-cp DIST_M`, issue 28):
//! nanite's `compute_contact_point_weights` (nanite 4.2.3, `nanite.model.residuals`), the
//! weight w = min(|x − c| / d, 1) of a point at tip position x around the contact point c,
//! with d the weighting distance. nanite multiplies each residual by w inside its residual
//! function, with c the contact point of the parameters being evaluated, so the weights
//! follow the fitted contact point; adhfit does the same (the residual w(c)·(F − F_model)/σ
//! and its exact derivative in c), so that both minimise the same sum of squares.
//!
//! That sum is continuous in c but not smooth everywhere: w² = (x − c)²/d² is smooth where a
//! point passes the contact point, but its slope jumps from 2/d to 0 where |x − c| = d. The
//! jumps are small (each one point's squared residual over d) and the least-squares steps
//! take the one-sided derivative; docs/limitations.md says what that costs.

use crate::experiment::CurveTarget;

/// The weight w [1] of a point at distance `x − c` [m] from the contact point and its
/// derivative ∂w/∂c [1/m], for the weighting distance `d` [m] > 0: w = |x − c|/d inside
/// |x − c| < d, 1 beyond (∂w/∂c = 0 there and at x = c, where w has no derivative and the
/// squared weight's is 0).
pub(crate) fn contact_point_weight(x_minus_c: f64, d: f64) -> (f64, f64) {
    let a = x_minus_c.abs();
    if a >= d {
        return (1.0, 0.0);
    }
    // ∂|x − c|/∂c = −sign(x − c).
    let slope = match x_minus_c.partial_cmp(&0.0) {
        Some(std::cmp::Ordering::Greater) => -1.0 / d,
        Some(std::cmp::Ordering::Less) => 1.0 / d,
        _ => 0.0,
    };
    (a / d, slope)
}

impl CurveTarget {
    /// The weight of point `i` and its derivative by the contact offset c [m, data
    /// coordinates] ([`contact_point_weight`] of h_i − c, |h − c| being the distance in tip
    /// position too); `None` without contact-point weighting.
    pub(crate) fn point_weight(&self, i: usize, c: f64) -> Option<(f64, f64)> {
        self.weight_cp
            .map(|d| contact_point_weight(self.curve.h[i] - c, d))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// nanite's weights, `np.abs(delta - cp) / weight_dist` clipped at 1, at points around
    /// the contact point; the derivative against central differences away from the kinks.
    #[test]
    fn the_weight_is_nanites_and_its_derivative_the_differences() {
        let d = 5e-7;
        for (x, w) in [
            (0.0, 0.0),
            (1e-7, 0.2),
            (-1e-7, 0.2),
            (2.5e-7, 0.5),
            (-4.9e-7, 0.98),
            (5e-7, 1.0),
            (-6e-7, 1.0),
            (3e-6, 1.0),
        ] {
            let (got, _) = contact_point_weight(x, d);
            assert_relative_eq!(got, w, max_relative = 1e-12);
        }
        for x in [1e-7, -2e-7, 4e-7, -7e-7, 2e-6] {
            let (_, slope) = contact_point_weight(x, d);
            let h = 1e-12;
            // w as a function of c at x − c: c + h lowers x − c.
            let fd =
                (contact_point_weight(x - h, d).0 - contact_point_weight(x + h, d).0) / (2.0 * h);
            assert_relative_eq!(slope, fd, epsilon = 1e-3 / d);
        }
    }
}
