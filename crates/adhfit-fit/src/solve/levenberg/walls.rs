//! Where a problem restricts the steps ([`Walls`]: hard bounds, soft walls) and the step
//! retried inside the walls after a rejection.

use argmin::core::{Error, Operator, Problem};

use crate::solve::levenberg::solver::{trial, LevenbergMarquardt, RHO_ACCEPT};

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

/// A step retried inside the walls that the solver accepts.
pub(super) struct WallStep {
    /// The new point.
    pub(super) x: Vec<f64>,
    /// Its residuals.
    pub(super) r: Vec<f64>,
    /// Its cost.
    pub(super) cost: f64,
    /// The predicted reduction of the clipped step.
    pub(super) pred: f64,
    /// Actual over predicted reduction.
    pub(super) rho: f64,
}

impl LevenbergMarquardt {
    /// Where the rejected trial point `x_new` lies beyond the walls of the problem at `x`
    /// (gradient `g`, cost `cost`, `m` residuals): the step solved again with the coordinates
    /// at a wall face held, clipped to the walls (within the bounds), if the solver accepts it.
    pub(super) fn inside_walls<O>(
        &self,
        problem: &mut Problem<O>,
        x: &Vec<f64>,
        g: &[f64],
        x_new: &[f64],
        cost: f64,
        m: usize,
    ) -> Result<Option<WallStep>, Error>
    where
        O: Operator<Param = Vec<f64>, Output = Vec<f64>> + Walls,
    {
        let n = x.len();
        let walls = problem.problem("walls", |o| Ok(o.walls(x)))?;
        let Some((mut lo, mut hi)) = walls.filter(|(lo, hi)| {
            x_new
                .iter()
                .zip(lo.iter().zip(hi))
                .any(|(v, (l, h))| v < l || v > h)
        }) else {
            return Ok(None);
        };
        // The walls within the bounds.
        if let Some((bl, bh)) = &self.bounds {
            for i in 0..n {
                (lo[i], hi[i]) = (lo[i].max(bl[i]), hi[i].min(bh[i]));
            }
        }
        let held = held_at_faces(x, g, &lo, &hi);
        let Some(mut d) = self.solve(g, &held) else {
            return Ok(None);
        };
        for i in 0..n {
            d[i] = (x[i] + d[i]).max(lo[i]).min(hi[i]) - x[i];
        }
        let pc = self.linear_reduction(g, &d);
        let xc: Vec<f64> = x.iter().zip(&d).map(|(x, s)| x + s).collect();
        if let (Ok((rc, cc)), true) = (trial(problem, &xc, m), pc > 0.0) {
            let rc_rho = (cost - cc) / pc;
            if rc_rho > RHO_ACCEPT {
                return Ok(Some(WallStep {
                    x: xc,
                    r: rc,
                    cost: cc,
                    pred: pc,
                    rho: rc_rho,
                }));
            }
        }
        Ok(None)
    }
}
