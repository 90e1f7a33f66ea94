//! Rebound observables of one impact as an experiment (docs/model.md §6): restitution, rebound
//! tangential and angular velocity, contact duration, from one integration per evaluation.

use serde::Serialize;

use crate::experiment::measured::Measured;
use crate::experiment::measurement::{Context, Measurement, PointColumns, Values};
use adhfit_core::contact::Params;
use adhfit_core::error::{Error, Result, SimulationFailure};
use adhfit_core::impact::{integrate, EventTimes, Start, Status, OM, VN, VX};
use adhfit_core::real::Real;

/// An observable of one impact at its end (rebound), docs/model.md §6.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Observable {
    /// Normal coefficient of restitution e_N = v_N,out / v_N0 [-] (0 when the particle sticks).
    Restitution,
    /// Tangential velocity of the centre after the rebound [m/s].
    TangentialVelocity,
    /// Angular velocity after the rebound [rad/s].
    Spin,
    /// Contact duration t_A − t_L between first touch (h = 0) and last separation [s].
    ContactDuration,
}

impl Observable {
    /// Name in reports and experiment files.
    pub fn name(self) -> &'static str {
        match self {
            Observable::Restitution => "restitution",
            Observable::TangentialVelocity => "rebound_tangential_velocity_m_s",
            Observable::Spin => "rebound_angular_velocity_rad_s",
            Observable::ContactDuration => "contact_duration_s",
        }
    }
}

/// The [`Measurement`] view of an impact experiment
/// ([`Kind::Impact`](crate::experiment::Kind::Impact)).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Impact<'a> {
    /// Initial condition.
    pub start: &'a Start<f64>,
    /// Observables with their measured values.
    pub targets: &'a [(Observable, Measured)],
}

impl Measurement for Impact<'_> {
    fn kind_name(&self) -> &'static str {
        "impact"
    }

    fn check(&self) -> std::result::Result<(), String> {
        match self.targets.is_empty() {
            true => Err("no observables given".into()),
            false => Ok(()),
        }
    }

    fn values(&self, w: f64) -> Values {
        Values {
            data: self.targets.iter().map(|(_, m)| m.value).collect(),
            scale: self.targets.iter().map(|(_, m)| w / m.sigma).collect(),
            nuisance_scales: Vec::new(),
            noise: None,
            noise_estimate: None,
        }
    }

    fn predict<T: Real>(
        &self,
        ctx: &Context<'_>,
        p: &Params<T>,
        _nuis: &[T],
        out: &mut Vec<T>,
    ) -> Result<()> {
        let scene = ctx.scene_with(p);
        let mut obs = EventTimes::default();
        let st = ctx.lifted_start(self.start, p);
        let o = integrate(&scene, &st, ctx.options, &mut obs)?;
        for (obs_kind, _) in self.targets {
            out.push(match obs_kind {
                Observable::Restitution => match o.status {
                    Status::Stuck => T::zero(),
                    Status::Rebound => -o.y[VN] / st.v_n,
                },
                Observable::TangentialVelocity => o.y[VX],
                Observable::Spin => o.y[OM],
                Observable::ContactDuration => {
                    match (obs.contact_start, obs.contact_end, o.status) {
                        (Some(a), Some(b), Status::Rebound) => b - a,
                        _ => {
                            return Err(Error::Simulation(SimulationFailure::Experiment {
                                name: ctx.name.to_string(),
                                reason: "the model particle does not rebound, so it has no \
                                         contact duration"
                                    .into(),
                            }))
                        }
                    }
                }
            });
        }
        Ok(())
    }

    fn columns(&self, i: usize, _nuisance: &[f64]) -> PointColumns {
        PointColumns {
            segment: self.targets[i].0.name().into(),
            x: String::new(),
            x_unit: "",
            overlap: String::new(),
            unit: "",
        }
    }

    /// Observables mix units, so their residuals are reported in units of their σ.
    fn rms_unit(&self) -> &'static str {
        "sigma"
    }

    fn residuals_in_sigma(&self) -> bool {
        true
    }

    fn tangential(&self) -> bool {
        true
    }
}
