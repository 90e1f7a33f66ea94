//! The joint weighted least-squares objective: residuals of every experiment, and their exact
//! Jacobian from the same generic code run with dual numbers.
//!
//! Coordinates `u`: first the free physical parameters (see [`Free::value`]: logarithms, kept in
//! the box of their bounds, [`Objective::limits`]), then per force curve its nuisance
//! parameters, scaled by the curve's length and force ranges: the data position of the range edge e = L u [m], from which the contact offset
//! is c = e + a_F0 (model overlap h − c), force offset f₀ = F u [N] and optionally a baseline
//! slope s = (F/L) u [N/m] (model force F(h − c) + f₀ + s h).
//!
//! The edge, not the contact point, is the coordinate because the retract's cut-off at
//! h = −a_F0 pins it between two data points (moving it past one costs that point dozens of
//! σ): with c as the coordinate, a step along a smooth valley that also changes a_F0 moves the
//! edge, hits that wall and is rejected, and the optimiser stalls short of the minimum.
//! Residual i of an experiment of weight w: `sqrt(w) (model_i − data_i) / σ_i`, times a force
//! curve's contact-point weight where it has one (`objective::cp_weights`).

use crate::experiment::{dispatch, Context, Experiment, Kind, Values};
use crate::model::FitModel;
use crate::quantity::{Free, ParameterSet};
use adhfit_afm::afm::NoiseEstimate;
use adhfit_afm::io::Scenario;
use adhfit_core::contact::{Model, Params};
use adhfit_core::error::{Error, Result};
use adhfit_core::impact::{Options, Scene};
use adhfit_core::real::Real;

/// Layout of one experiment in the residual vector and the coordinates.
#[derive(Clone, Debug)]
pub(super) struct Block {
    /// First residual row.
    pub(super) row: usize,
    /// First nuisance coordinate.
    pub(super) col: usize,
    /// Which of the experiment's predicted values enter the fit (a curve's fitting range).
    pub(super) index: Vec<usize>,
    /// How many of the experiment's values a fit needs predicted: up to the last one in
    /// `index` (a curve's fitting range ends there).
    pub(super) needed: usize,
    /// Measured values of those, in model order.
    pub(super) data: Vec<f64>,
    /// sqrt(w)/σ per value.
    pub(super) scale: Vec<f64>,
    /// Every measured value, in model order (inside the fitting range or not).
    pub(super) measured: Vec<f64>,
    /// sqrt(w)/σ of every value (inside the fitting range or not).
    pub(super) weights: Vec<f64>,
    /// Scale [SI per coordinate unit] of each nuisance coordinate (a curve's L [m], F [N],
    /// F/L [N/m]).
    pub(super) nuisance_scales: Vec<f64>,
}

/// How many values a fit that uses the values `index` needs predicted.
fn needed(index: &[usize]) -> usize {
    index.iter().max().map_or(0, |&i| i + 1)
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
    /// The model as chosen (`hertz`, `dmt`, `ad` or a preset), for the report; the scene's
    /// preset unless [`Objective::with_model`] says otherwise.
    pub fit_model: FitModel,
    /// How each force curve's σ was estimated, with its autocorrelation; `None` where σ is
    /// given and for the other kinds.
    pub curve_noise: Vec<Option<NoiseEstimate>>,
    pub(super) blocks: Vec<Block>,
    rows: usize,
    cols: usize,
}

impl Objective {
    /// Builds the objective; estimates the noise of curves that do not give it.
    pub fn new(
        set: ParameterSet,
        scene: Scene<f64>,
        options: Options,
        mut experiments: Vec<Experiment>,
    ) -> Result<Self> {
        if experiments.is_empty() {
            return Err(Error::setting(
                "",
                "nothing to fit: give force curves, --vcrit or an --experiment file",
            ));
        }
        let mut blocks = Vec::with_capacity(experiments.len());
        let mut curve_sigma = Vec::with_capacity(experiments.len());
        let mut curve_noise = Vec::with_capacity(experiments.len());
        let (mut row, mut col) = (0, set.len());
        for e in &mut experiments {
            if let Kind::ForceCurve(t) = &mut e.kind {
                t.settle_contact(&e.name, &set.base);
                t.settle_baseline();
            }
        }
        for e in &experiments {
            e.validate()?;
            dispatch!(&e.kind, m => m.plausible(&set.base))
                .map_err(|m| Error::experiment(&e.name, m))?;
            let w = e.weight.sqrt();
            let Values {
                data: measured,
                scale,
                nuisance_scales,
                noise: sigma,
                noise_estimate,
            } = dispatch!(&e.kind, m => m.values(w));
            let index = dispatch!(&e.kind, m => m.selected(&e.name, sigma, measured.len()))?;
            let weights = scale;
            let (data, scale) = index.iter().map(|&i| (measured[i], weights[i])).unzip();
            let n = index.len();
            blocks.push(Block {
                row,
                col,
                needed: needed(&index),
                index,
                data,
                scale,
                measured,
                weights,
                nuisance_scales,
            });
            curve_sigma.push(sigma);
            curve_noise.push(noise_estimate);
            row += n;
            col += e.nuisance();
        }
        Ok(Objective {
            fit_model: FitModel::Preset(scene.model),
            set,
            scene,
            options,
            experiments,
            curve_sigma,
            curve_noise,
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

    /// The objective with its model named `model` in reports (its laws are the scene's).
    pub fn with_model(mut self, model: FitModel) -> Self {
        self.fit_model = model;
        self
    }

    /// Number of residuals.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// The variance inflation [1] of every residual row for correlated noise: that of its
    /// curve's estimated noise ([`NoiseEstimate::variance_inflation`]), 1 for rows of
    /// experiments whose uncertainty is given or that are not curves.
    pub fn row_inflation(&self) -> Vec<f64> {
        let mut v = vec![1.0; self.rows];
        for (b, n) in self.blocks.iter().zip(&self.curve_noise) {
            if let Some(n) = n {
                v[b.row..b.row + b.index.len()].fill(n.variance_inflation());
            }
        }
        v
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
    /// [`CurveTarget::nuisance`](crate::experiment::CurveTarget::nuisance): the contact
    /// offset c = e + a_F0 first (see the module documentation).
    pub fn nuisance_values(&self, k: usize, u: &[f64]) -> Vec<f64> {
        let mut v = self.scaled_nuisance(k, u);
        if self.edge_first(k) {
            if let Some(c) = v.first_mut() {
                *c += self.params(u).a_f0;
            }
        }
        v
    }

    /// The nuisance coordinates of experiment `k` times their scales: the range edge e [m]
    /// first, then as [`Objective::nuisance_values`].
    pub(super) fn scaled_nuisance(&self, k: usize, u: &[f64]) -> Vec<f64> {
        let b = &self.blocks[k];
        b.nuisance_scales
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
            let b = &self.blocks[k];
            let Some(&scale) = b.nuisance_scales.first() else {
                continue;
            };
            if let Some((l, h)) = dispatch!(&ex.kind, m => m.walls(u[b.col], scale)) {
                (lo[b.col], hi[b.col]) = (l, h);
            }
        }
        (lo, hi)
    }

    /// The box of the coordinates that the bounds of the free parameters set (`ln lo ≤ u ≤
    /// ln hi`, [`Free::limits`]); nuisance coordinates and unbounded parameters unbounded.
    /// The optimiser keeps every point inside it.
    pub fn limits(&self) -> (Vec<f64>, Vec<f64>) {
        let (mut lo, mut hi) = (
            vec![f64::NEG_INFINITY; self.cols],
            vec![f64::INFINITY; self.cols],
        );
        for (i, f) in self.set.free.iter().enumerate() {
            (lo[i], hi[i]) = f.limits();
        }
        (lo, hi)
    }

    /// The nuisance coordinates of experiment `k` for the values `v` [SI] (contact offset
    /// first) at physical parameters with adhesion distance `a_f0` [m]: the inverse of
    /// [`Objective::nuisance_values`].
    pub fn nuisance_coordinates(&self, k: usize, v: &[f64], a_f0: f64) -> Vec<f64> {
        let edge = self.edge_first(k);
        self.nuisance_scales(k)
            .iter()
            .zip(v)
            .enumerate()
            .map(|(i, (s, x))| match i == 0 && edge {
                true => (x - a_f0) / s,
                false => x / s,
            })
            .collect()
    }

    /// Whether experiment `k`'s first nuisance coordinate is a range edge (a curve's).
    fn edge_first(&self, k: usize) -> bool {
        dispatch!(&self.experiments[k].kind, m => m.edge_first())
    }

    /// Scale [SI per coordinate unit] of each nuisance coordinate of experiment `k`.
    pub fn nuisance_scales(&self, k: usize) -> Vec<f64> {
        self.blocks[k].nuisance_scales.clone()
    }

    /// The measured values of experiment `k` that enter the fit (model order) and their
    /// weights sqrt(w)/σ.
    pub fn data(&self, k: usize) -> (&[f64], &[f64]) {
        (&self.blocks[k].data, &self.blocks[k].scale)
    }

    /// Every measured value of experiment `k` in model order, inside its fitting range or not
    /// (the values of [`Objective::model_values`]).
    pub fn measured(&self, k: usize) -> &[f64] {
        &self.blocks[k].measured
    }

    /// Which of experiment `k`'s predicted values enter the fit: indices into
    /// [`Objective::model_values`] (for a curve, its points inside the fitting range).
    pub fn selected(&self, k: usize) -> &[usize] {
        &self.blocks[k].index
    }

    /// The objective with experiment `k`'s values `index` (indices into
    /// [`Objective::model_values`], increasing) entering the fit instead of its current
    /// selection (a curve's fitting range chosen again); the coordinates keep their layout.
    ///
    /// # Errors
    /// [`Error::Setting`] where an index is past the experiment's values.
    pub fn with_selected(mut self, k: usize, index: Vec<usize>) -> Result<Objective> {
        let b = &mut self.blocks[k];
        if let Some(&i) = index.iter().find(|&&i| i >= b.measured.len()) {
            return Err(Error::setting(
                "",
                format!("value {i} of {} selected, past its end", b.measured.len()),
            ));
        }
        b.data = index.iter().map(|&i| b.measured[i]).collect();
        b.scale = index.iter().map(|&i| b.weights[i]).collect();
        b.needed = needed(&index);
        b.index = index;
        let mut row = 0;
        for b in &mut self.blocks {
            b.row = row;
            row += b.index.len();
        }
        self.rows = row;
        Ok(self)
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
            let mut v = Vec::with_capacity(self.blocks[k].measured.len());
            self.predict(k, &p, &nuis, &mut v)?;
            out.push(v);
        }
        Ok(out)
    }

    /// The residual vector at `u` (f64 model). Each experiment is predicted up to its last
    /// value in the fitting range only.
    pub fn residuals(&self, u: &[f64]) -> Result<Vec<f64>> {
        let p = self.params(u);
        let mut r = Vec::with_capacity(self.rows);
        let mut v = Vec::new();
        for k in 0..self.blocks.len() {
            self.block_residuals(k, &p, u, &mut v, &mut r)?;
        }
        Ok(r)
    }

    /// The residuals at `u` of experiment `k` alone: the rows [`Objective::rows_of`] gives
    /// within [`Objective::residuals`], without evaluating the other experiments.
    pub fn experiment_residuals(&self, k: usize, u: &[f64]) -> Result<Vec<f64>> {
        let mut r = Vec::with_capacity(self.blocks[k].index.len());
        self.block_residuals(k, &self.params(u), u, &mut Vec::new(), &mut r)?;
        Ok(r)
    }

    /// Appends experiment `k`'s residuals at parameters `p` (coordinates `u`) to `r`, with `v`
    /// as the buffer of its model values.
    fn block_residuals(
        &self,
        k: usize,
        p: &Params<f64>,
        u: &[f64],
        v: &mut Vec<f64>,
        r: &mut Vec<f64>,
    ) -> Result<()> {
        let b = &self.blocks[k];
        let nuis = self.scaled_nuisance(k, u);
        v.clear();
        self.predict_first(k, p, &nuis, b.needed, v)?;
        let start = r.len();
        r.extend(
            (b.index.iter().map(|&i| v[i]))
                .zip(&b.data)
                .zip(&b.scale)
                .map(|((m, d), s)| (m - d) * s),
        );
        self.weigh_residuals(k, u, &mut r[start..]);
        Ok(())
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
        self.predict_first(k, p, nuis, self.blocks[k].measured.len(), out)
    }

    /// The first `n` model values of experiment `k` ([`Measurement::predict_first`](crate::experiment::Measurement::predict_first)).
    pub(super) fn predict_first<T: Real>(
        &self,
        k: usize,
        p: &Params<T>,
        nuis: &[T],
        n: usize,
        out: &mut Vec<T>,
    ) -> Result<()> {
        let e = &self.experiments[k];
        let ctx = Context {
            scene: &self.scene,
            options: &self.options,
            name: &e.name,
        };
        dispatch!(&e.kind, m => m.predict_first(&ctx, p, nuis, n, out))
    }

    /// The model (normal law and friction limit) of the fit.
    pub fn model(&self) -> Model {
        self.scene.model
    }
}
