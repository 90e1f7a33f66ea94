//! The joint weighted least-squares objective: residuals of every experiment, and their exact
//! Jacobian from the same generic code run with dual numbers.
//!
//! Coordinates `u`: first the free physical parameters (see [`Free::value`]: logarithms, squashed
//! into bounds), then per force curve its nuisance parameters, scaled by the curve's length and
//! force ranges: the data position of the range edge e = L u [m], from which the contact offset
//! is c = e + a_F0 (model overlap h − c), force offset f₀ = F u [N] and optionally a baseline
//! slope s = (F/L) u [N/m] (model force F(h − c) + f₀ + s h).
//!
//! The edge, not the contact point, is the coordinate because the retract's cut-off at
//! h = −a_F0 pins it between two data points (moving it past one costs that point dozens of
//! σ): with c as the coordinate, a step along a smooth valley that also changes a_F0 moves the
//! edge, hits that wall and is rejected, and the optimiser stalls short of the minimum.
//! Residual i of an experiment of weight w: `sqrt(w) (model_i − data_i) / σ_i`.

use nalgebra::{Const, U1};
use num_dual::{Derivative, DualSVec64};

use crate::afm::curve::MIN_POINTS;
use crate::afm::features::{features, noise_estimate};
use crate::contact::model::Model;
use crate::contact::params::Params;
use crate::contact::path::path_force;
use crate::error::{Error, Result, SimulationFailure};
use crate::fit::experiment::{Experiment, History, Kind, NuisanceKind, Observable};
use crate::fit::quantity::{Free, ParameterSet};
use crate::impact::event::EventKind;
use crate::impact::integrator::{integrate, Observer, Options, Sample, Status};
use crate::impact::scene::{lift_start_at_edge, Scene, Start};
use crate::impact::state::{Mode, Vector, OM, VN, VX};
use crate::impact::times::EventTimes;
use crate::io::scenario::Scenario;
use crate::real::{c, Real};

/// Layout of one experiment in the residual vector and the coordinates.
#[derive(Clone, Debug)]
struct Block {
    /// First residual row.
    row: usize,
    /// First nuisance coordinate.
    col: usize,
    /// Which of the experiment's predicted values enter the fit (a curve's fitting range).
    index: Vec<usize>,
    /// Measured values of those, in model order.
    data: Vec<f64>,
    /// sqrt(w)/σ per value.
    scale: Vec<f64>,
    /// Length scale L [m] and force scale F [N] of the nuisance coordinates.
    length: f64,
    force: f64,
}

/// The objective of a fit.
#[derive(Clone, Debug)]
pub struct Objective {
    /// Free and fixed parameters.
    pub set: ParameterSet,
    /// The scene the parameters are used in (model, geometry; its parameters are the fixed base).
    pub scene: Scene<f64>,
    /// Integration options for impact experiments.
    pub options: Options,
    /// The experiments.
    pub experiments: Vec<Experiment>,
    /// Force noise σ [N] used for each force curve (given or estimated); `None` for the others.
    pub curve_sigma: Vec<Option<f64>>,
    blocks: Vec<Block>,
    rows: usize,
    cols: usize,
}

impl Objective {
    /// Builds the objective; estimates the noise of curves that do not give it.
    pub fn new(
        set: ParameterSet,
        scene: Scene<f64>,
        options: Options,
        experiments: Vec<Experiment>,
    ) -> Result<Self> {
        if experiments.is_empty() {
            return Err(Error::setting(
                "",
                "nothing to fit: give force curves, --vcrit or an --experiment file",
            ));
        }
        let mut blocks = Vec::with_capacity(experiments.len());
        let mut curve_sigma = Vec::with_capacity(experiments.len());
        let (mut row, mut col) = (0, set.len());
        for e in &experiments {
            e.validate()?;
            let w = e.weight.sqrt();
            let (data, scale, length, force, sigma) = match &e.kind {
                Kind::ForceCurve(t) => {
                    let f = &t.curve.force;
                    let s = t.sigma.unwrap_or_else(|| noise_estimate(f));
                    let range = |v: &[f64]| {
                        let (lo, hi) = v
                            .iter()
                            .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
                        (hi - lo).max(f64::MIN_POSITIVE)
                    };
                    let (l, fr) = (range(&t.curve.h), range(f));
                    (f.clone(), vec![w / s; f.len()], l, fr, Some(s))
                }
                Kind::CriticalVelocity(m) => (vec![m.value], vec![w / m.sigma], 1.0, 1.0, None),
                Kind::Impact { targets, .. } => (
                    targets.iter().map(|(_, m)| m.value).collect(),
                    targets.iter().map(|(_, m)| w / m.sigma).collect(),
                    1.0,
                    1.0,
                    None,
                ),
                Kind::History(h) => {
                    let (mut d, mut s) = (Vec::new(), Vec::new());
                    for (v, sigma) in [&h.f_n, &h.f_t].into_iter().flatten() {
                        d.extend_from_slice(v);
                        s.extend(std::iter::repeat_n(w / sigma, v.len()));
                    }
                    (d, s, 1.0, 1.0, None)
                }
            };
            let index = match &e.kind {
                Kind::ForceCurve(t) if !t.range.is_all() => {
                    let ft = features(&t.curve, sigma.unwrap_or(0.0));
                    let index = t.range.select(&t.curve, ft.contact, ft.baseline);
                    if index.len() < MIN_POINTS {
                        return Err(Error::setting(
                            "",
                            format!(
                                "experiment \"{}\": the fitting range keeps {} of its {} points \
                             (at least {MIN_POINTS} needed; the estimated contact point is at \
                             {:e} m and the baseline at {:e} N): widen the maximum \
                             indentation, the force window or the segments",
                                e.name,
                                index.len(),
                                data.len(),
                                ft.contact,
                                ft.baseline
                            ),
                        ));
                    }
                    index
                }
                _ => (0..data.len()).collect(),
            };
            let (data, scale) = index.iter().map(|&i| (data[i], scale[i])).unzip();
            let n = index.len();
            blocks.push(Block {
                row,
                col,
                index,
                data,
                scale,
                length,
                force,
            });
            curve_sigma.push(sigma);
            row += n;
            col += e.nuisance();
        }
        Ok(Objective {
            set,
            scene,
            options,
            experiments,
            curve_sigma,
            blocks,
            rows: row,
            cols: col,
        })
    }

    /// The objective of freeing `free` on top of `scenario` (fixed values, geometry and
    /// integration settings) under `model`.
    pub fn from_scenario(
        scenario: &Scenario,
        model: Model,
        free: Vec<Free>,
        experiments: Vec<Experiment>,
    ) -> Result<Self> {
        let scene = scenario.scene(model)?;
        let options = scenario.options(&scene)?;
        let set = ParameterSet::new(scenario, scene.params, free)?;
        Objective::new(set, scene, options, experiments)
    }

    /// Number of residuals.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Number of coordinates (free physical parameters plus nuisance).
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// First nuisance coordinate of experiment `k` and how many it has.
    pub fn nuisance_columns(&self, k: usize) -> (usize, usize) {
        (self.blocks[k].col, self.experiments[k].nuisance())
    }

    /// Nuisance values [SI] of experiment `k` at coordinates `u`, in the order of
    /// [`CurveTarget::nuisance`](crate::fit::experiment::CurveTarget::nuisance): the contact
    /// offset c = e + a_F0 first (see the module documentation).
    pub fn nuisance_values(&self, k: usize, u: &[f64]) -> Vec<f64> {
        let mut v = self.scaled_nuisance(k, u);
        if let Some(c) = v.first_mut() {
            *c += self.params(u).a_f0;
        }
        v
    }

    /// The nuisance coordinates of experiment `k` times their scales: the range edge e [m]
    /// first, then as [`Objective::nuisance_values`].
    fn scaled_nuisance(&self, k: usize, u: &[f64]) -> Vec<f64> {
        let b = &self.blocks[k];
        let scales = self.nuisance_scales(k);
        scales
            .iter()
            .enumerate()
            .map(|(i, s)| u[b.col + i] * s)
            .collect()
    }

    /// A box around `u` that keeps every curve's range edge e between the same two retract
    /// points (no point changes side of the cut-off at h = −a_F0, where the model force jumps);
    /// all other coordinates unbounded. Used to keep least-squares steps on one smooth piece
    /// of the cost; moving an edge past a point is a separate, explicit move.
    pub fn edge_box(&self, u: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let (mut lo, mut hi) = (
            vec![f64::NEG_INFINITY; u.len()],
            vec![f64::INFINITY; u.len()],
        );
        for (k, ex) in self.experiments.iter().enumerate() {
            let Kind::ForceCurve(t) = &ex.kind else {
                continue;
            };
            let (col, _) = self.nuisance_columns(k);
            let scale = self.blocks[k].length;
            let e = u[col] * scale;
            // In range: h_data > e.
            let retract = &t.curve.h[t.curve.retract_start..];
            let below = retract
                .iter()
                .copied()
                .filter(|&h| h <= e)
                .fold(f64::NEG_INFINITY, f64::max);
            let above = retract
                .iter()
                .copied()
                .filter(|&h| h > e)
                .fold(f64::INFINITY, f64::min);
            lo[col] = below / scale;
            hi[col] = if above.is_finite() {
                // Short of the point itself, which would leave the range at e = h.
                (above - 1e-9 * (above - below.max(e - 1.0))) / scale
            } else {
                f64::INFINITY
            };
            hi[col] = hi[col].max(u[col]);
        }
        (lo, hi)
    }

    /// The nuisance coordinates of experiment `k` for the values `v` [SI] (contact offset
    /// first) at physical parameters with adhesion distance `a_f0` [m]: the inverse of
    /// [`Objective::nuisance_values`].
    pub fn nuisance_coordinates(&self, k: usize, v: &[f64], a_f0: f64) -> Vec<f64> {
        self.nuisance_scales(k)
            .iter()
            .zip(v)
            .enumerate()
            .map(|(i, (s, x))| if i == 0 { (x - a_f0) / s } else { x / s })
            .collect()
    }

    /// Scale [SI per coordinate unit] of each nuisance coordinate of experiment `k`.
    pub fn nuisance_scales(&self, k: usize) -> Vec<f64> {
        let b = &self.blocks[k];
        let Kind::ForceCurve(t) = &self.experiments[k].kind else {
            return vec![];
        };
        t.nuisance()
            .iter()
            .map(|n| match n {
                NuisanceKind::ContactOffset => b.length,
                NuisanceKind::ForceOffset | NuisanceKind::RetractOffset => b.force,
                NuisanceKind::BaselineSlope => b.force / b.length,
            })
            .collect()
    }

    /// The measured values of experiment `k` that enter the fit (model order) and their
    /// weights sqrt(w)/σ.
    pub fn data(&self, k: usize) -> (&[f64], &[f64]) {
        (&self.blocks[k].data, &self.blocks[k].scale)
    }

    /// Which of experiment `k`'s predicted values enter the fit: indices into
    /// [`Objective::model_values`] (for a curve, its points inside the fitting range).
    pub fn selected(&self, k: usize) -> &[usize] {
        &self.blocks[k].index
    }

    /// The rows of experiment `k` in the residual vector.
    pub fn rows_of(&self, k: usize) -> std::ops::Range<usize> {
        let b = &self.blocks[k];
        b.row..b.row + b.index.len()
    }

    /// The coordinates of the free parameters' values in `p` (the physical part of `u`).
    pub fn coordinates(&self, p: &Params<f64>) -> Vec<f64> {
        self.set
            .free
            .iter()
            .map(|f| f.coordinate(self.set.value_of(p, f.quantity)))
            .collect()
    }

    /// Physical parameters [SI] at coordinates `u`.
    pub fn params(&self, u: &[f64]) -> Params<f64> {
        let x: Vec<f64> = self
            .set
            .free
            .iter()
            .zip(u)
            .map(|(f, &v)| f.value(v))
            .collect();
        self.set.params(&x)
    }

    /// Model predictions at `u` of every experiment's values that enter the fit (those of
    /// [`Objective::data`]), in data units.
    pub fn predictions(&self, u: &[f64]) -> Result<Vec<Vec<f64>>> {
        let all = self.model_values(u)?;
        Ok(all
            .into_iter()
            .zip(&self.blocks)
            .map(|(v, b)| b.index.iter().map(|&i| v[i]).collect())
            .collect())
    }

    /// Model values at `u` of every experiment, in data units: for a curve one per data point,
    /// inside its fitting range or not.
    pub fn model_values(&self, u: &[f64]) -> Result<Vec<Vec<f64>>> {
        let p = self.params(u);
        let mut out = Vec::with_capacity(self.experiments.len());
        for k in 0..self.experiments.len() {
            let nuis = self.scaled_nuisance(k, u);
            let mut v = Vec::new();
            self.predict(k, &p, &nuis, &mut v)?;
            out.push(v);
        }
        Ok(out)
    }

    /// The residual vector at `u` (f64 model).
    pub fn residuals(&self, u: &[f64]) -> Result<Vec<f64>> {
        let pred = self.predictions(u)?;
        let mut r = Vec::with_capacity(self.rows);
        for (b, m) in self.blocks.iter().zip(&pred) {
            r.extend(
                m.iter()
                    .zip(&b.data)
                    .zip(&b.scale)
                    .map(|((m, d), s)| (m - d) * s),
            );
        }
        Ok(r)
    }

    /// Residuals and their exact Jacobian (rows = residuals) at `u`, by forward-mode dual
    /// numbers through the same laws and integrator (one pass per experiment, as many
    /// derivative directions as the experiment depends on).
    pub fn jacobian(&self, u: &[f64]) -> Result<(Vec<f64>, Vec<Vec<f64>>)> {
        let mut r = vec![0.0; self.rows];
        let mut jac = vec![vec![0.0; self.cols]; self.rows];
        for k in 0..self.experiments.len() {
            let n = self.set.len() + self.dual_nuisance(k);
            macro_rules! go {
                ($($n:literal)*) => {
                    match n {
                        $($n => self.block::<$n>(k, u, &mut r, &mut jac),)*
                        _ => Err(Error::setting("", format!("{n} derivative directions: at most 12"))),
                    }
                };
            }
            go!(1 2 3 4 5 6 7 8 9 10 11 12)?;
        }
        Ok((r, jac))
    }

    /// Central finite-difference Jacobian with step `step` in every coordinate (logarithms and
    /// scaled nuisance values, so the step is relative). For tests only; the fit uses
    /// [`Objective::jacobian`].
    pub fn jacobian_fd(&self, u: &[f64], step: f64) -> Result<Vec<Vec<f64>>> {
        let mut jac = vec![vec![0.0; self.cols]; self.rows];
        for j in 0..self.cols {
            let d = step;
            let (mut a, mut b) = (u.to_vec(), u.to_vec());
            a[j] += d;
            b[j] -= d;
            let (ra, rb) = (self.residuals(&a)?, self.residuals(&b)?);
            for i in 0..self.rows {
                jac[i][j] = (ra[i] - rb[i]) / (2.0 * d);
            }
        }
        Ok(jac)
    }

    fn block<const N: usize>(
        &self,
        k: usize,
        u: &[f64],
        r: &mut [f64],
        jac: &mut [Vec<f64>],
    ) -> Result<()> {
        type D<const N: usize> = DualSVec64<N>;
        let seed = |i: usize, v: f64| D::<N>::new(v, Derivative::derivative_generic(Const, U1, i));
        let np = self.set.len();
        let x: Vec<D<N>> = self
            .set
            .free
            .iter()
            .enumerate()
            .map(|(i, f): (usize, &Free)| f.value(seed(i, u[i])))
            .collect();
        let p = self.set.params(&x);
        let b = &self.blocks[k];
        let (col, nn) = self.nuisance_columns(k);
        let nd = self.dual_nuisance(k);
        let scales = self.nuisance_scales(k);
        let nuis: Vec<D<N>> = (0..nn)
            .map(|i| match i < nd {
                true => seed(np + i, u[col + i]) * scales[i],
                false => D::<N>::from(u[col + i] * scales[i]),
            })
            .collect();
        let mut pred = Vec::with_capacity(b.data.len());
        self.predict(k, &p, &nuis, &mut pred)?;
        // The linear nuisance terms of a curve, f₀ + s h + r [retract], have constant columns.
        let (linear, curve) = match &self.experiments[k].kind {
            Kind::ForceCurve(t) => (
                t.nuisance().into_iter().enumerate().skip(nd).collect(),
                Some(&t.curve),
            ),
            _ => (Vec::new(), None),
        };
        for (i, (&idx, m)) in b.index.iter().map(|j| (j, &pred[*j])).enumerate() {
            let row = b.row + i;
            r[row] = (m.re - b.data[i]) * b.scale[i];
            let eps = m.eps.unwrap_generic(Const::<N>, U1);
            for j in 0..np {
                jac[row][j] = eps[j] * b.scale[i];
            }
            for j in 0..nd {
                jac[row][col + j] = eps[np + j] * b.scale[i];
            }
            if let Some(c) = curve {
                for &(j, kind) in &linear {
                    let d = match kind {
                        NuisanceKind::ForceOffset => 1.0,
                        NuisanceKind::BaselineSlope => c.h[idx],
                        NuisanceKind::RetractOffset => f64::from(u8::from(idx >= c.retract_start)),
                        NuisanceKind::ContactOffset => 0.0,
                    };
                    jac[row][col + j] = d * scales[j] * b.scale[i];
                }
            }
        }
        Ok(())
    }

    /// How many of experiment `k`'s nuisance coordinates need dual directions: a curve's
    /// contact offset (the model depends on it nonlinearly); its force offset, slope and
    /// retract offset enter linearly and get their columns in closed form.
    fn dual_nuisance(&self, k: usize) -> usize {
        match &self.experiments[k].kind {
            Kind::ForceCurve(_) => 1,
            _ => 0,
        }
    }

    /// Predictions of experiment `k` in data units, generic over the scalar; `nuis` are the
    /// scaled nuisance coordinates (the range edge first).
    fn predict<T: Real>(
        &self,
        k: usize,
        p: &Params<T>,
        nuis: &[T],
        out: &mut Vec<T>,
    ) -> Result<()> {
        match &self.experiments[k].kind {
            Kind::ForceCurve(t) => {
                let (mut off, mut f0) = (T::zero(), T::zero());
                let (mut slope, mut ret) = (None, None);
                for (kind, &v) in t.nuisance().iter().zip(nuis) {
                    match kind {
                        // The coordinate is the range edge e; c = e + a_F0.
                        NuisanceKind::ContactOffset => off = v + p.a_f0,
                        NuisanceKind::ForceOffset => f0 = v,
                        NuisanceKind::BaselineSlope => slope = Some(v),
                        NuisanceKind::RetractOffset => ret = Some(v),
                    }
                }
                let h: Vec<T> = t.curve.h.iter().map(|&h| c::<T>(h) - off).collect();
                let f = path_force(p, self.scene.model.normal, &h);
                let n_app = t.curve.retract_start;
                out.extend(t.curve.h.iter().zip(f).enumerate().map(|(i, (&hd, f))| {
                    let mut v = f + f0;
                    if let Some(s) = slope {
                        v += s * hd;
                    }
                    match ret {
                        Some(r) if i >= n_app => v + r,
                        _ => v,
                    }
                }));
            }
            Kind::CriticalVelocity(_) => out.push(p.critical_velocity()),
            Kind::Impact { start, targets } => {
                let scene = self.scene_with(p);
                let mut obs = EventTimes::default();
                let st = self.lifted_start(start, p);
                let o = integrate(&scene, &st, &self.options, &mut obs)?;
                for (obs_kind, _) in targets {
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
                                        name: self.experiments[k].name.clone(),
                                        reason: "the model particle does not rebound, so it has \
                                                 no contact duration"
                                            .into(),
                                    }))
                                }
                            }
                        }
                    });
                }
            }
            Kind::History(h) => {
                let scene = self.scene_with(p);
                let mut obs = Samples::new(h);
                let st = self.lifted_start(&h.start, p);
                let o = integrate(&scene, &st, &self.options, &mut obs)?;
                if obs.next < h.t.len() && o.status == Status::Stuck {
                    return Err(Error::Simulation(SimulationFailure::Experiment {
                        name: self.experiments[k].name.clone(),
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
            }
        }
        Ok(())
    }

    fn scene_with<T: Real>(&self, p: &Params<T>) -> Scene<T> {
        Scene {
            params: *p,
            model: self.scene.model,
            geometry: self.scene.geometry,
            z0: self.scene.z0,
        }
    }

    /// The start, lifted; a start at the range edge follows a free a_F0.
    fn lifted_start<T: Real>(&self, s: &Start<f64>, p: &Params<T>) -> Start<T> {
        lift_start_at_edge(s, self.scene.params.a_f0, p.a_f0)
    }

    /// The model (normal law and friction limit) of the fit.
    pub fn model(&self) -> Model {
        self.scene.model
    }
}

/// Forces at fixed sample times. The integrator ends a step at each (real part of the) time;
/// because the time itself carries derivative parts after located events, the state is moved
/// back to the fixed time to first order, y(t_k) = y(t) − ẏ (t − t_k), exact for the
/// derivative parts since the real part of t − t_k is zero.
struct Samples<'a, T> {
    t: &'a [f64],
    next: usize,
    f_n: Vec<T>,
    f_t: Vec<T>,
}

impl<'a, T: Real> Samples<'a, T> {
    fn new(h: &'a History) -> Self {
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
