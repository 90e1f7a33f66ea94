//! A force curve as an experiment: the curve with its noise and nuisance options
//! ([`CurveTarget`]), the part of it that enters the fit ([`FitRange`], [`Segments`]), its
//! nuisance parameters ([`NuisanceKind`]) and its [`Measurement`]: the quasi-static prediction
//! F_N(h − c) + f₀ + s h (+ r on the retract), docs/model.md §9, the cut-off walls of its range
//! edge, its guess clues and output columns. The contact point that starts c and places the
//! range comes from the curve's [`ContactSettings`] (`fit::experiment::contact`).

use crate::experiment::baseline::Baseline;
use crate::experiment::contact::{
    self, ContactEstimate, ContactPoint, ContactPointMethod, ContactSettings,
};
use crate::experiment::measurement::{
    Clues, Context, LinearColumn, Measurement, PointColumns, Values,
};
use crate::experiment::range::{FitRange, Segments};
use crate::experiment::Nuisance;
use adhfit_afm::afm::{
    baseline_noise, check_indentation, check_scales, check_unit_slip, features, min_max,
    ForceCurve, HeightSmoothing, NoiseEstimate, NoiseMethod,
};
use adhfit_core::contact::{jkr_work_of_adhesion, path_force_into, Params, Tip};
use adhfit_core::error::Result;
use adhfit_core::real::{c, Real};

/// A force curve to fit, with its noise and nuisance options.
#[derive(Clone, Debug)]
pub struct CurveTarget {
    /// The data (overlap in data coordinates, force).
    pub curve: ForceCurve,
    /// Force noise σ [N]; `None`: estimated from the data (the robust standard deviation of
    /// the baseline, [`baseline_noise`], whose autocorrelation then inflates the standard
    /// errors).
    pub sigma: Option<f64>,
    /// Fit a baseline slope [N/m] as well as the offset.
    pub baseline_slope: bool,
    /// Fit a separate force offset [N] of the retract segment (hydrodynamic drag on the
    /// cantilever shifts the baseline by opposite amounts when approaching and retracting).
    pub retract_offset: bool,
    /// Which points enter the fit (default: all).
    pub range: FitRange,
    /// How the contact point is estimated and started, and what the range is measured from
    /// (default: the deviation estimate, the range chosen once from it).
    pub contact: ContactSettings,
    /// The tip's law where it is not the paraboloid of the scene's R_eff (the contact model
    /// of docs/model.md §4, with its adhesion): a sphere, cone, pyramid or cylinder whose
    /// elastic force E* φ(h) ([`Tip::force_per_modulus`]) is the model; `None`: the
    /// paraboloid.
    pub tip: Option<Tip>,
    /// The JKR law of the paraboloid (`--model jkr`, [`CurveTarget::jkr_force_into`]) instead
    /// of the scene's contact model: its adhesion is the work of adhesion w_adh.
    pub jkr: bool,
    /// Whether the force offset f₀ is fitted or held at the baseline region's mean
    /// (`--baseline`, [`Baseline`]).
    pub baseline: Baseline,
    /// The contact-point weighting distance d [m] (`--weight-cp`): each residual times
    /// min(|h − c|/d, 1) around the fitted contact point c, as nanite weighs it
    /// (`experiment::cp_weight`); `None`: every point weighs alike.
    pub weight_cp: Option<f64>,
    /// The smoothing the curve's height was given before the fit (`--smooth-height`,
    /// nanite's `smooth_height`: [`smooth_height`](adhfit_afm::afm::smooth_height)), with its
    /// windows; `None`: the data as read.
    pub smoothing: Option<HeightSmoothing>,
}

/// A nuisance parameter of a force curve.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NuisanceKind {
    /// Contact point in data coordinates [m]: the model overlap is h_data − c.
    ContactOffset,
    /// Force baseline f₀ [N] added to the model.
    ForceOffset,
    /// Baseline slope s [N/m]: s · h_data added to the model.
    BaselineSlope,
    /// Extra offset [N] of the retract segment.
    RetractOffset,
}

impl NuisanceKind {
    /// The name in reports (the field of [`Nuisance`] that holds its value).
    pub fn name(self) -> &'static str {
        match self {
            NuisanceKind::ContactOffset => "contact_offset",
            NuisanceKind::ForceOffset => "force_offset",
            NuisanceKind::BaselineSlope => "baseline_slope",
            NuisanceKind::RetractOffset => "retract_offset",
        }
    }
}

impl CurveTarget {
    /// The force noise σ [N] of the curve: the given one, else the baseline's estimate.
    pub(crate) fn noise(&self) -> f64 {
        self.sigma
            .unwrap_or_else(|| baseline_noise(&self.curve).sigma)
    }

    /// The tip's law: [`CurveTarget::tip`], else the paraboloid of radius `r_eff` [m].
    pub fn law(&self, r_eff: f64) -> Tip {
        self.tip.unwrap_or(Tip::Paraboloid { radius_m: r_eff })
    }

    /// Settles the contact-point method against the probe radius R (of `base`): with the
    /// default method (none chosen, no start value), where its estimate leaves an impossible
    /// fitting range (the indentation past it reaches R, or the range keeps too few points),
    /// the other estimators are tried (gradient, then piecewise) and the first whose range is
    /// consistent is used, `contact.fallback_from` recording the one it replaced. Where none
    /// is consistent the default stays (and the judgement says why the range is impossible).
    pub(crate) fn settle_contact(&mut self, name: &str, base: &Params<f64>) {
        if self.contact.method_given || self.contact.start.is_some() {
            return;
        }
        let noise = self.noise();
        let consistent = |method: ContactPointMethod| {
            let settings = ContactSettings {
                method,
                ..self.contact
            };
            let r = contact::reference(&self.curve, &settings, noise);
            let at = Some((r.contact_m, r.baseline_at(r.contact_m)));
            check_indentation(&self.curve, self.law(base.r_eff).validity_depth(), at).is_ok()
                && (self.range.is_all()
                    || contact::select_from(&self.curve, &self.range, name, &r, "estimated")
                        .is_ok())
        };
        if consistent(self.contact.method) {
            return;
        }
        let others = [ContactPointMethod::Gradient, ContactPointMethod::Piecewise];
        if let Some(m) = others
            .into_iter()
            .find(|&m| m != self.contact.method && consistent(m))
        {
            self.contact.fallback_from = Some(self.contact.method);
            self.contact.method = m;
        }
    }

    /// The contact point and baseline the fit starts from and (with `range_from =
    /// estimate`) measures its range from, for force noise `noise` [N]
    /// ([`contact::reference`]).
    pub fn reference(&self, noise: f64) -> ContactEstimate {
        contact::reference(&self.curve, &self.contact, noise)
    }

    /// The indices of the points in the fitting range measured from `reference`, checked
    /// ([`contact::select_from`]; `what` names the reference in errors).
    pub fn select_from(
        &self,
        name: &str,
        reference: &ContactEstimate,
        what: &str,
    ) -> Result<Vec<usize>> {
        contact::select_from(&self.curve, &self.range, name, reference, what)
    }

    /// The report of the fitted contact point `c` [m, data coordinates]
    /// ([`contact::contact_point`]).
    pub(crate) fn contact_point(
        &self,
        c: f64,
        std_error: Option<f64>,
        noise: f64,
        start: Option<f64>,
    ) -> ContactPoint {
        contact::contact_point(&self.curve, &self.contact, c, std_error, noise, start)
    }
    /// The largest overlap [m] of a segment's points past the fitted contact point `c` [m,
    /// data coordinates]: of the approach (of the retract where the curve has no approach),
    /// or of the retract.
    fn deepest(&self, segment: Segments, c: f64) -> f64 {
        let (approach, retract) = (self.curve.approach().0, self.curve.retract().0);
        let h = match segment {
            Segments::Approach if !approach.is_empty() => approach,
            Segments::Approach | Segments::Both => &self.curve.h,
            Segments::Retract => retract,
        };
        min_max(h).1 - c
    }

    /// The nuisance parameters, in coordinate order.
    pub fn nuisance(&self) -> Vec<NuisanceKind> {
        let mut v = vec![NuisanceKind::ContactOffset];
        if self.baseline.is_fitted() {
            v.push(NuisanceKind::ForceOffset);
        }
        if self.baseline_slope && self.baseline.is_fitted() {
            v.push(NuisanceKind::BaselineSlope);
        }
        if self.retract_offset {
            v.push(NuisanceKind::RetractOffset);
        }
        v
    }
}

impl Measurement for CurveTarget {
    fn kind_name(&self) -> &'static str {
        "force_curve"
    }

    fn check(&self) -> std::result::Result<(), String> {
        if let Some(s) = self.sigma {
            if !(s.is_finite() && s > 0.0) {
                return Err(format!("force noise must be > 0 N (got {s})"));
            }
        }
        // An approach-only (retract-only) curve is fitted with its one segment alone.
        let (lacks, has) = match self.curve.missing_segment() {
            Some(Segments::Retract) => ("retract", Segments::Approach),
            Some(_) => ("approach", Segments::Retract),
            None => ("", self.range.segments),
        };
        if self.range.segments != has {
            let only = if has == Segments::Approach {
                "approach"
            } else {
                "retract"
            };
            return Err(format!(
                "the curve has no {lacks} (a {only}-only measurement): fit it with --segment \
                 {only} (segment = \"{only}\" in an experiment file)"
            ));
        }
        if self.curve.missing_segment().is_some() && self.retract_offset {
            return Err(format!(
                "the curve has no {lacks}: a separate retract offset needs both segments"
            ));
        }
        self.range.validate().map_err(|e| e.to_string())
    }

    /// The curve's units against the probe: its scales ([`check_scales`]), and its
    /// indentation against the probe radius. Where the curve names no column (arrays in
    /// memory) any indentation that reaches R is refused ([`check_indentation`]), since it may
    /// betray a unit. A curve read from a file states its units, so an indentation that
    /// reaches R is the data's and the judgement reports it (`deep_indentation`). Only an
    /// overshoot by a factor 1000ⁿ, a wrong unit in the header, is refused
    /// ([`check_unit_slip`]).
    fn plausible(&self, base: &Params<f64>) -> std::result::Result<(), String> {
        let r = self.reference(self.noise());
        let reference = Some((r.contact_m, r.baseline_at(r.contact_m)));
        // A cone's or pyramid's law has no radius: only the absolute bounds apply.
        let law = self.law(base.r_eff);
        let radius = match law {
            Tip::Cone { .. } | Tip::Pyramid3 { .. } | Tip::Pyramid4 { .. } => f64::INFINITY,
            Tip::Paraboloid { .. } | Tip::Sphere { .. } | Tip::Cylinder { .. } => base.r_eff,
        };
        match self.curve.columns {
            None => check_indentation(&self.curve, law.validity_depth(), reference)?,
            Some(_) => check_unit_slip(&self.curve, radius, reference)?,
        }
        check_scales(&self.curve, radius, base.e_star, reference)
    }

    fn values(&self, w: f64) -> Values {
        let f = &self.curve.force;
        let estimate = self.sigma.is_none().then(|| baseline_noise(&self.curve));
        let s = self
            .sigma
            .or(estimate.as_ref().map(|e| e.sigma))
            .unwrap_or(f64::NAN);
        let range = |v: &[f64]| {
            let (lo, hi) = v
                .iter()
                .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
            (hi - lo).max(f64::MIN_POSITIVE)
        };
        let (length, force) = (range(&self.curve.h), range(f));
        Values {
            data: f.clone(),
            scale: vec![w / s; f.len()],
            nuisance_scales: self
                .nuisance()
                .iter()
                .map(|n| match n {
                    NuisanceKind::ContactOffset => length,
                    NuisanceKind::ForceOffset | NuisanceKind::RetractOffset => force,
                    NuisanceKind::BaselineSlope => force / length,
                })
                .collect(),
            noise: Some(s),
            noise_estimate: estimate,
        }
    }

    fn selected(&self, name: &str, noise: Option<f64>, n: usize) -> Result<Vec<usize>> {
        if self.range.is_all() {
            return Ok((0..n).collect());
        }
        let what = match self.contact.start {
            Some(_) => "given",
            None => "estimated",
        };
        self.select_from(name, &self.reference(noise.unwrap_or(0.0)), what)
    }

    fn nuisance_count(&self) -> usize {
        self.nuisance().len()
    }

    /// The contact offset: the model depends on it nonlinearly; the force offset, slope and
    /// retract offset enter linearly and get their columns in closed form.
    fn dual_nuisance(&self) -> usize {
        1
    }

    fn linear_columns(&self, index: &[usize]) -> Vec<LinearColumn> {
        self.nuisance()
            .into_iter()
            .enumerate()
            .skip(self.dual_nuisance())
            .map(|(j, kind)| LinearColumn {
                nuisance: j,
                derivative: index
                    .iter()
                    .map(|&idx| self.linear_derivative(kind, idx))
                    .collect(),
            })
            .collect()
    }

    fn predict<T: Real>(
        &self,
        ctx: &Context<'_>,
        p: &Params<T>,
        nuis: &[T],
        out: &mut Vec<T>,
    ) -> Result<()> {
        self.predict_first(ctx, p, nuis, self.curve.h.len(), out)
    }

    /// The path's force at a point depends on the points before it only (the history of the
    /// overlap): the first `n` values are those of a path that stops there (an approach fit
    /// does not predict its retract).
    fn predict_first<T: Real>(
        &self,
        ctx: &Context<'_>,
        p: &Params<T>,
        nuis: &[T],
        n: usize,
        out: &mut Vec<T>,
    ) -> Result<()> {
        let (mut off, mut f0) = (T::zero(), c::<T>(self.held_offset().unwrap_or(0.0)));
        let (mut slope, mut ret) = (self.held_slope().map(c::<T>), None);
        for (kind, &v) in self.nuisance().iter().zip(nuis) {
            match kind {
                // The coordinate is the range edge e; c = e + a_F0.
                NuisanceKind::ContactOffset => off = v + p.a_f0,
                NuisanceKind::ForceOffset => f0 = v,
                NuisanceKind::BaselineSlope => slope = Some(v),
                NuisanceKind::RetractOffset => ret = Some(v),
            }
        }
        let start = out.len();
        let h = self.curve.h.iter().take(n).map(|&h| c::<T>(h) - off);
        match self.tip {
            None if self.jkr => self.jkr_force_into(p, h, out),
            None => path_force_into(p, ctx.scene.model.normal, h, out),
            Some(tip) => out.extend(h.map(|d| p.e_star * tip.force_per_modulus(d))),
        }
        let n_app = self.curve.retract_start;
        for (i, (v, &hd)) in out[start..].iter_mut().zip(&self.curve.h).enumerate() {
            *v += f0;
            if let Some(s) = slope {
                *v += s * hd;
            }
            if let (Some(r), true) = (ret, i >= n_app) {
                *v += r;
            }
        }
        Ok(())
    }

    /// The cut-off at h = −a_F0 of the paper's law; JKR's jumps (in at zero indentation, off
    /// at δ*) are left to the least-squares pass from its start (`solve::profile::jkr`).
    fn has_walls(&self) -> bool {
        !self.jkr
    }

    /// Keeps the range edge e between the same two retract points (no point changes side of
    /// the cut-off at h = −a_F0, where the model force jumps).
    fn walls(&self, u: f64, scale: f64) -> Option<(f64, f64)> {
        let e = u * scale;
        // In range: h_data > e.
        let retract = &self.curve.h[self.curve.retract_start..];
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
        let lo = below / scale;
        let hi = if above.is_finite() {
            // Short of the point itself, which would leave the range at e = h.
            (above - 1e-9 * (above - below.max(e - 1.0))) / scale
        } else {
            f64::INFINITY
        };
        Some((lo, hi.max(u)))
    }

    /// The point with the largest residual, when it exceeds 10 σ and sits at the edge (its
    /// neighbour on the far side is out of range in the model): the edge goes halfway between
    /// the point and that neighbour, so that the point changes side with a margin the next
    /// least-squares steps can use.
    fn edge_move(
        &self,
        residuals: &[f64],
        selected: &[usize],
        contact: f64,
        a_f0: f64,
    ) -> Option<f64> {
        if self.jkr {
            return None;
        }
        let t = self;
        let n = t.curve.h.len();
        let (i, ri) = residuals
            .iter()
            .zip(selected)
            .map(|(r, &i)| (i, r))
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))?;
        if ri.abs() < 10.0 {
            return None;
        }
        let c = contact;
        let h = t.curve.h[i] - c;
        let hs: Vec<f64> = [i.checked_sub(1), (i + 1 < n).then_some(i + 1)]
            .into_iter()
            .flatten()
            .map(|j| t.curve.h[j] - c)
            .collect();
        let other = if h <= -a_f0 {
            hs.iter().copied().fold(f64::INFINITY, f64::min)
        } else {
            hs.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        };
        other.is_finite().then(|| (h + other) / 2.0)
    }

    /// The start from the data features, with the contact point and baseline of
    /// [`CurveTarget::reference`] (the features' own with the default settings): the
    /// maximum indentation h_U and load past that contact point give E*, the force offset
    /// starts at the baseline (its value at h_data = 0 where a slope is fitted, else its
    /// level at the contact point), the slope at the method's tilt (0 where it has none). A
    /// user's start value also drops the retract's jump-off as the start of the range edge,
    /// so that the first start keeps the user's contact point.
    fn clues(&self, noise: f64, base: &Params<f64>) -> Clues {
        let ft = features(&self.curve, noise);
        // The estimate at the same noise reads the same features: they are passed on.
        let reference = contact::reference_with(&self.curve, &self.contact, || ft);
        let contact = reference.contact_m;
        let fl = ft.f_l.unwrap_or(0.0);
        let r = base.r_eff;
        // The deepest point and the largest force above the baseline there (the features'
        // h_U and F_U with the default settings).
        let (_, h_max) = min_max(&self.curve.h);
        let (i_max, f_max) = (self.curve.force.iter().enumerate())
            .fold((0, f64::MIN), |b, (i, &f)| if f > b.1 { (i, f) } else { b });
        let h_u = (h_max - contact).max(f64::MIN_POSITIVE);
        let f_u = match reference.slope_n_m {
            Some(_) => f_max - reference.baseline_at(self.curve.h[i_max]),
            None => f_max - reference.baseline_n,
        };
        // The attraction range: contact point minus the retract's jump-off position where
        // both show, else the approach's onset of attraction.
        let a_f0 = match (ft.edge.map(|e| contact - e).filter(|&v| v > 0.0), ft.a_f0) {
            (Some(v), _) | (None, Some(v)) => Some(v),
            (None, None) => None,
        };
        // Loading: F_U + F_L = (4/3) E* sqrt(R) h_U^{3/2} (eqs. 3–4), or E* φ(h_U) of the tip.
        let load = f_u + fl;
        let e_star = (load > 0.0).then(|| match self.tip {
            None => 0.75 * load / (r.sqrt() * h_u * h_u.sqrt()),
            Some(tip) => load / tip.force_per_modulus(h_u),
        });
        // Pull-off: F_A = F_L + 2W/(a_F0 + h_U) (eq. 7).
        let w = (ft.f_a > fl).then(|| {
            let a_now = ft.a_f0.unwrap_or(base.a_f0);
            0.5 * (ft.f_a - fl) * (a_now + h_u)
        });
        let f_l = ft.f_l;
        let f_l_hidden = (f_l.is_none() && noise > 0.0).then_some(5.0 * noise);
        let offset = match self.baseline_slope {
            true => reference.baseline_n,
            false => reference.baseline_at(contact),
        };
        // JKR's largest adhesive force is (3/2)π w R: the pull-off F_A starts w_adh.
        let w_adh = (ft.f_a > 0.0).then(|| jkr_work_of_adhesion(ft.f_a, r));
        Clues {
            f_l,
            f_l_hidden,
            w_adh,
            a_f0,
            e_star,
            w,
            w_exact: None,
            nuisance: self
                .nuisance()
                .iter()
                .map(|n| match n {
                    NuisanceKind::ContactOffset => contact,
                    NuisanceKind::ForceOffset => offset,
                    NuisanceKind::BaselineSlope => reference.slope_n_m.unwrap_or(0.0),
                    NuisanceKind::RetractOffset => ft.retract_baseline - ft.baseline,
                })
                .collect(),
            edge: ft.edge.filter(|_| self.contact.start.is_none()),
            lateral: Vec::new(),
        }
    }

    fn columns(&self, i: usize, nuisance: &[f64]) -> PointColumns {
        let c = nuisance[0];
        let h = self.curve.h[i];
        let seg = if i < self.curve.retract_start {
            "approach"
        } else {
            "retract"
        };
        PointColumns {
            segment: seg.to_string(),
            x: format!("{h:e}"),
            x_unit: "m",
            overlap: format!("{:e}", h - c),
            unit: "N",
        }
    }

    fn rms_unit(&self) -> &'static str {
        "N"
    }

    fn edge_first(&self) -> bool {
        true
    }

    fn noise_estimated(&self) -> bool {
        self.sigma.is_none()
    }

    fn nuisance_report(
        &self,
        values: &[f64],
        std_errors: Vec<Option<f64>>,
        noise: f64,
        estimate: Option<&NoiseEstimate>,
        start: Option<f64>,
    ) -> Option<Nuisance> {
        let kinds = self.nuisance();
        let value = |want: NuisanceKind| kinds.iter().position(|&x| x == want).map(|i| values[i]);
        let force_offset = self.force_offset(values);
        let std_errors_c = std_errors.first().copied().flatten();
        Some(Nuisance {
            contact_offset: values[0],
            force_offset,
            baseline: (!self.baseline.is_fitted()).then_some("fixed"),
            weight_cp_m: self.weight_cp,
            smooth_height: self.smoothing,
            baseline_slope: value(NuisanceKind::BaselineSlope).or(self.held_slope()),
            retract_offset: value(NuisanceKind::RetractOffset),
            std_errors: kinds
                .iter()
                .zip(std_errors)
                .map(|(k, s)| (k.name().to_string(), s))
                .collect(),
            noise,
            noise_method: estimate.map_or(NoiseMethod::Given, |e| e.method),
            noise_autocorrelation: estimate
                .map(|e| e.autocorrelation.clone())
                .filter(|a| !a.is_empty()),
            noise_points: estimate.map_or(0, |e| e.points),
            noise_bandwidth: estimate.map_or(0.0, |e| e.long_run.bandwidth),
            std_error_inflation: estimate.map_or(1.0, |e| e.variance_inflation().sqrt()),
            contact_point: self.contact_point(values[0], std_errors_c, noise, start),
            max_indentation_m: self.deepest(Segments::Approach, values[0]),
            max_indentation_retract_m: (self.range.segments != Segments::Approach
                && !self.curve.retract().0.is_empty())
            .then(|| self.deepest(Segments::Retract, values[0])),
            pull_off_n: {
                let retract = &self.curve.force[self.curve.retract_start..];
                (!retract.is_empty())
                    .then(|| force_offset - retract.iter().fold(f64::INFINITY, |a, &f| a.min(f)))
            },
        })
    }
}
