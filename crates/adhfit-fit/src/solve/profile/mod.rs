//! A Hertz fit of one curve as a search over the contact point alone (variable projection):
//! where it applies and what it hands on (`start`), the profiled cost and its minimum
//! (`points`), the closed-form Jacobian of the full problem at that minimum (`jacobian`) and
//! the small linear systems (`linear`); and the start of fits of force curves found with
//! their range edges held, where the model is linear in E*, F_L, W and the baselines and
//! the contact points are what is left to find (`adhesive`).

mod adhesive;
mod jacobian;
mod linear;
mod points;
mod start;

pub(crate) use adhesive::held_edge_start;
pub(crate) use start::hertz_start;
