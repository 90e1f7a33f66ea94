//! Where a problem restricts the steps ([`Walls`]: hard bounds, soft walls), and which
//! coordinates a step holds at a face.

/// Where a problem restricts the steps: hard bounds and soft walls.
///
/// [`Walls::bounds`] is a fixed box no point may leave (the bounds of a fit's parameters):
/// the start is projected into it, and every step is a projected one (coordinates at a face
/// whose descent direction points out are held, the others solve the damped system, and the
/// step is clipped to the box); the gradient test counts only the coordinates not held, so a
/// minimum on a face converges there.
///
/// [`Walls::walls`] is a box around the current point whose faces are walls the cost jumps
/// across (e.g. where a data point crosses a model's cut-off). When a step is rejected and it
/// left that box, the solver retries at the same damping with the step kept inside it, in the
/// same way. Steps across a wall that lower the cost stay possible.
pub(crate) trait Walls {
    /// A box `(lo, hi)` around `x` (entries may be infinite) whose faces are walls, or `None`.
    fn walls(&self, _x: &[f64]) -> Option<(Vec<f64>, Vec<f64>)> {
        None
    }

    /// A fixed box `(lo, hi)` (entries may be infinite) that every point must stay in, or
    /// `None`.
    fn bounds(&self) -> Option<(Vec<f64>, Vec<f64>)> {
        None
    }
}

/// The coordinates of `x` at a face of the box `(lo, hi)` whose descent direction `−g` points
/// out of it.
pub(super) fn held_at_faces(x: &[f64], g: &[f64], lo: &[f64], hi: &[f64]) -> Vec<bool> {
    (0..x.len())
        .map(|i| (x[i] <= lo[i] && g[i] > 0.0) || (x[i] >= hi[i] && g[i] < 0.0))
        .collect()
}
