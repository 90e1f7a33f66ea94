//! A sampled force history of one impact as an experiment: F_N and/or F_T at fixed times,
//! recorded by the [`Samples`] observer during one integration per evaluation.

use crate::experiment::measurement::{Context, Measurement, PointColumns, Values};
use adhfit_core::contact::Params;
use adhfit_core::error::{Error, Result, SimulationFailure};
use adhfit_core::impact::{integrate, EventKind, Mode, Observer, Sample, Start, Status, Vector};
use adhfit_core::real::Real;

/// A sampled time history of one impact.
#[derive(Clone, Debug, PartialEq)]
pub struct History {
    /// Initial condition.
    pub start: Start<f64>,
    /// Sample times [s], increasing, from the start of the run (the particle at the start gap).
    pub t: Vec<f64>,
    /// Normal force F_N [N] at the sample times, with its σ [N].
    pub f_n: Option<(Vec<f64>, f64)>,
    /// Tangential force F_T [N] at the sample times, with its σ [N].
    pub f_t: Option<(Vec<f64>, f64)>,
}

impl Measurement for History {
    fn kind_name(&self) -> &'static str {
        "history"
    }

    fn check(&self) -> std::result::Result<(), String> {
        let h = self;
        if h.t.is_empty() || !h.t.windows(2).all(|w| w[1] > w[0]) || h.t[0] <= 0.0 {
            return Err("sample times must be > 0 and increasing".into());
        }
        if h.f_n.is_none() && h.f_t.is_none() {
            return Err("give f_n and/or f_t samples".into());
        }
        for (what, s) in [("f_n", &h.f_n), ("f_t", &h.f_t)] {
            if let Some((v, sigma)) = s {
                if v.len() != h.t.len() {
                    return Err(format!(
                        "{what} has {} samples for {} times",
                        v.len(),
                        h.t.len()
                    ));
                }
                if !(sigma.is_finite() && *sigma > 0.0) {
                    return Err(format!("{what}: σ must be > 0 (got {sigma})"));
                }
            }
        }
        Ok(())
    }

    fn values(&self, w: f64) -> Values {
        let (mut d, mut s) = (Vec::new(), Vec::new());
        for (v, sigma) in [&self.f_n, &self.f_t].into_iter().flatten() {
            d.extend_from_slice(v);
            s.extend(std::iter::repeat_n(w / sigma, v.len()));
        }
        Values {
            data: d,
            scale: s,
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
        let h = self;
        let scene = ctx.scene_with(p);
        let mut obs = Samples::new(h);
        let st = ctx.lifted_start(&h.start, p);
        let o = integrate(&scene, &st, ctx.options, &mut obs)?;
        if obs.next < h.t.len() && o.status == Status::Stuck {
            return Err(Error::Simulation(SimulationFailure::Experiment {
                name: ctx.name.to_string(),
                reason: format!(
                    "samples after t = {:e} s lie beyond the stuck verdict",
                    o.t.re()
                ),
            }));
        }
        // After the interaction ends the particle flies free: no force.
        obs.f_n.resize(h.t.len(), T::zero());
        obs.f_t.resize(h.t.len(), T::zero());
        if h.f_n.is_some() {
            out.extend_from_slice(&obs.f_n);
        }
        if h.f_t.is_some() {
            out.extend_from_slice(&obs.f_t);
        }
        Ok(())
    }

    fn columns(&self, i: usize, _nuisance: &[f64]) -> PointColumns {
        let n = self.t.len();
        let which = if self.f_n.is_some() && i < n {
            "f_n"
        } else {
            "f_t"
        };
        PointColumns {
            segment: which.into(),
            x: format!("{:e}", self.t[i % n]),
            x_unit: "s",
            overlap: String::new(),
            unit: "N",
        }
    }

    fn rms_unit(&self) -> &'static str {
        "N"
    }

    fn tangential(&self) -> bool {
        true
    }
}

/// Forces at fixed sample times. The integrator ends a step at each (real part of the) time;
/// because the time itself carries derivative parts after located events, the state is moved
/// back to the fixed time to first order, y(t_k) = y(t) − ẏ (t − t_k), exact for the
/// derivative parts since the real part of t − t_k is zero.
pub(crate) struct Samples<'a, T> {
    t: &'a [f64],
    next: usize,
    f_n: Vec<T>,
    f_t: Vec<T>,
}

impl<'a, T: Real> Samples<'a, T> {
    /// An observer of the sample times of `h`.
    pub(crate) fn new(h: &'a History) -> Self {
        Samples {
            t: &h.t,
            next: 0,
            f_n: Vec::with_capacity(h.t.len()),
            f_t: Vec::with_capacity(h.t.len()),
        }
    }
}

impl<T: Real> Observer<T> for Samples<'_, T> {
    fn sample(&mut self, s: &Sample<'_, T>) {
        while let Some(&tk) = self.t.get(self.next) {
            let tr = s.t.re();
            if tr < tk * (1.0 - 1e-12) {
                break;
            }
            let eps = s.t - tk;
            let rate = s.scene.eval(s.mode, s.y).rate;
            let y: Vector<T> = std::array::from_fn(|i| s.y[i] - rate[i] * eps);
            let f = s.scene.forces(s.mode, &y);
            self.f_n.push(f.f_n);
            self.f_t.push(f.f_t);
            self.next += 1;
        }
    }

    fn event(&mut self, kind: EventKind, s: &Sample<'_, T>, _next: &Mode<T>) {
        // Samples before the start of the contact run (free flight to the range edge).
        if kind == EventKind::Start {
            while self.t.get(self.next).is_some_and(|&tk| tk < s.t.re()) {
                self.f_n.push(T::zero());
                self.f_t.push(T::zero());
                self.next += 1;
            }
        }
    }

    fn next_output(&self) -> Option<f64> {
        self.t.get(self.next).copied()
    }
}
