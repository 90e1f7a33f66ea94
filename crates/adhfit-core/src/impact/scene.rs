//! What is simulated: the contact parameters, the model and which degrees of freedom exist.

use crate::contact::{Model, Params};
use crate::error::{Error, Result};
use crate::impact::state::{Vector, H, N, N_NORMAL, OM, VN, VX};
use crate::real::{c, Real};

/// The geometry of a scene (docs/model.md §2).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Geometry {
    /// Sphere on a plane, oblique impact: normal, tangential and rotational motion.
    ObliquePlane,
    /// Sphere on a plane, normal motion only.
    NormalPlane,
    /// Two spheres, relative normal motion with R_eff and m_eff.
    NormalSpheres,
}

/// A scene: parameters (already reduced to effective quantities), contact model, geometry.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scene<T> {
    /// Effective parameters.
    pub params: Params<T>,
    /// The contact model.
    pub model: Model,
    /// Which motion is integrated.
    pub geometry: Geometry,
    /// Centre distance at h = 0 [m] (R for a plane, R1 + R2 for two spheres), for z = z0 − h.
    pub z0: f64,
}

/// The initial condition of an impact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Start<T> {
    /// Initial gap [m] (h0 = −gap); the usual start is the range edge, gap = a_F0.
    pub gap: T,
    /// Normal velocity v_N0 [m/s], > 0 toward the plane.
    pub v_n: T,
    /// Tangential velocity v_T0 [m/s].
    pub v_t: T,
    /// Angular velocity ω0 [rad/s] about y.
    pub omega: T,
}

impl<T: Real> Scene<T> {
    /// Whether tangential and rotational motion is integrated.
    pub fn tangential(&self) -> bool {
        self.geometry == Geometry::ObliquePlane
    }

    /// Number of integrated state components.
    pub fn dim(&self) -> usize {
        if self.tangential() {
            N
        } else {
            N_NORMAL
        }
    }

    /// The real-part scene.
    pub fn re(&self) -> Scene<f64> {
        Scene {
            params: self.params.re(),
            model: self.model,
            geometry: self.geometry,
            z0: self.z0,
        }
    }

    /// Initial state vector at h0 = −gap (or the range edge if the gap is wider: the free
    /// flight before it is handled by the integrator).
    pub fn initial_state(&self, s: &Start<T>) -> Vector<T> {
        let mut y = [T::zero(); N];
        y[H] = -s.gap;
        y[VN] = s.v_n;
        if self.tangential() {
            y[VX] = s.v_t;
            y[OM] = s.omega;
        }
        y
    }

    /// Kinetic energy ½ m (ḣ² + ẋ²) + ½ I ω² [J] of a state.
    pub fn kinetic_energy(&self, y: &Vector<T>) -> T {
        let p = &self.params;
        let mut e = p.m_eff * y[VN] * y[VN] * 0.5;
        if self.tangential() {
            e += p.m_eff * y[VX] * y[VX] * 0.5 + p.inertia * y[OM] * y[OM] * 0.5;
        }
        e
    }
}

impl Scene<f64> {
    /// The reference oblique impact of docs/model.md §8 under `model` (with
    /// [`Start::reference_case`]).
    pub fn reference_case(model: Model) -> Self {
        let p = Params::reference_case();
        Scene {
            params: p,
            model,
            geometry: Geometry::ObliquePlane,
            z0: p.lever,
        }
    }

    /// Speed at which the particle reaches h = 0 from the start: sqrt(v_N0² + 2ΔU/m), with ΔU
    /// the work of the approach attraction from the start to h = 0 (F_L a_F0/2 from the edge).
    pub fn arrival_speed(&self, s: &Start<f64>) -> f64 {
        let p = &self.params;
        let h0 = (-s.gap).max(-p.a_f0);
        let gain = crate::contact::approach_potential(p.f_l, p.a_f0, h0)
            - crate::contact::approach_potential(p.f_l, p.a_f0, 0.0);
        (s.v_n * s.v_n + 2.0 * gain.max(0.0) / p.m_eff).sqrt()
    }

    /// Hertz contact time [s] at the arrival speed (docs/model.md §8), the time scale against which
    /// steps are judged.
    pub fn contact_time_scale(&self, s: &Start<f64>) -> Result<f64> {
        let v = self.arrival_speed(s);
        if !(v > 0.0 && v.is_finite()) {
            return Err(Error::setting("", 
                "the particle never reaches the plane (no normal velocity toward it and no attraction)"
                    ,
            ));
        }
        Ok(self.params.hertz_contact_time(v))
    }

    /// Checks the start values: finite velocities, gap ≥ 0.
    pub fn validate_start(&self, s: &Start<f64>) -> Result<()> {
        for (name, v) in [
            ("impact.normal_velocity_m_s", s.v_n),
            ("impact.tangential_velocity_m_s", s.v_t),
            ("impact.angular_velocity_rad_s", s.omega),
        ] {
            if !v.is_finite() {
                return Err(Error::param(name, format!("must be finite (got {v})")));
            }
        }
        if !(s.gap.is_finite() && s.gap >= 0.0) {
            return Err(Error::param(
                "impact.start_gap_m",
                format!("must be finite and ≥ 0 (got {})", s.gap),
            ));
        }
        if s.gap > self.params.a_f0 && s.v_n <= 0.0 {
            return Err(Error::param(
                "impact.normal_velocity_m_s",
                "must be > 0 when the particle starts outside the attraction range",
            ));
        }
        // At the range edge the attraction is cut off: a particle moving away never interacts.
        if s.gap >= self.params.a_f0 && s.v_n < 0.0 {
            return Err(Error::param(
                "impact.normal_velocity_m_s",
                format!(
                    "must be ≥ 0 when the particle starts at the edge of the attraction range \
                     (got {}: it moves away and never interacts)",
                    s.v_n
                ),
            ));
        }
        Ok(())
    }
}

/// Lifts an `f64` start into `T`.
pub fn lift_start<T: Real>(s: &Start<f64>) -> Start<T> {
    Start {
        gap: c(s.gap),
        v_n: c(s.v_n),
        v_t: c(s.v_t),
        omega: c(s.omega),
    }
}

/// [`lift_start`], except that a start at the range edge (gap = `base_a_f0`, the default of a
/// scenario) stays at the edge when a_F0 carries derivative parts: its gap becomes `a_f0`.
pub fn lift_start_at_edge<T: Real>(s: &Start<f64>, base_a_f0: f64, a_f0: T) -> Start<T> {
    let mut st = lift_start::<T>(s);
    if (s.gap - base_a_f0).abs() <= 1e-12 * s.gap {
        st.gap = a_f0;
    }
    st
}

impl Start<f64> {
    /// The reference start of docs/model.md §8: at the range edge h = −a_F0, v_N0 = v_T0 = 1 m/s,
    /// no spin.
    pub fn reference_case() -> Self {
        Start {
            gap: Params::reference_case().a_f0,
            v_n: 1.0,
            v_t: 1.0,
            omega: 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_start_moving_away_from_the_range_edge_is_refused() {
        let scene = Scene::reference_case(Model::AD2);
        let edge = Start {
            v_n: -1.0,
            ..Start::reference_case()
        };
        assert!(edge.gap >= scene.params.a_f0);
        let e = scene.validate_start(&edge).unwrap_err().to_string();
        assert!(e.contains("impact.normal_velocity_m_s"), "{e}");
        // Inside the range a particle moving away is still attracted back: allowed.
        let inside = Start {
            gap: 0.5 * scene.params.a_f0,
            ..edge
        };
        assert!(scene.validate_start(&inside).is_ok());
    }
}
