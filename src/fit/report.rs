//! What a fit found and how well the data determine it: values with standard errors (from JᵀJ
//! and the residual variance), correlations, the condition number, per-experiment residuals,
//! identifiability warnings and the effort. Serialises to the `--output` JSON layout.

use std::fmt::Write as _;

use nalgebra::{DMatrix, SymmetricEigen};
use serde::ser::{SerializeMap, Serializer};
use serde::Serialize;

use crate::fit::experiment::Kind;
use crate::fit::objective::Objective;
use crate::fit::quantity::Quantity;

/// One fitted parameter [SI].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Estimate {
    /// Fitted value.
    pub value: f64,
    /// Standard error; `None` where the data do not determine it.
    pub std_error: Option<f64>,
    /// Value at the start of the fit.
    pub initial: f64,
    /// SI unit.
    pub unit: &'static str,
}

/// Nuisance parameters of one force curve [SI].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Nuisance {
    /// Contact point in data coordinates [m]: the model overlap is h_data − contact_offset.
    pub contact_offset: f64,
    /// Force baseline offset [N] added to the model.
    pub force_offset: f64,
    /// Baseline slope [N/m] (model force + slope · h_data), where fitted.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub baseline_slope: Option<f64>,
    /// Extra force offset [N] of the retract segment, where fitted.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub retract_offset: Option<f64>,
    /// Standard errors of the above, in the same order.
    pub std_errors: Vec<Option<f64>>,
    /// Force noise σ [N] used to weigh the curve (given, or estimated from the data).
    pub noise: f64,
}

/// How well one experiment is matched.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ExperimentFit {
    /// Name (file for curves).
    pub name: String,
    /// `force_curve`, `critical_velocity`, `impact` or `history`.
    pub kind: &'static str,
    /// Number of residuals.
    pub points: usize,
    /// Root mean square of model − data, in `rms_unit`.
    pub rms: f64,
    /// Unit of `rms`: N for curves and histories, m/s for a critical velocity, `sigma` for
    /// impact observables (which mix units, so their residuals are in units of their σ).
    pub rms_unit: &'static str,
    /// Coefficient of determination 1 − SS_res/SS_tot (`None` with fewer than 2 points).
    pub r2: Option<f64>,
}

/// The work a fit took.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Effort {
    /// Optimiser iterations, summed over starts.
    pub iterations: u64,
    /// Residual (cost) evaluations, f64.
    pub cost_evaluations: u64,
    /// Jacobian evaluations (dual numbers).
    pub gradient_evaluations: u64,
    /// Wall time [s].
    pub wall_time_s: f64,
    /// Number of starting points tried.
    pub starts: usize,
}

/// The result of a fit (the `--output` JSON).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FitReport {
    /// Whether the optimiser met a convergence test.
    pub converged: bool,
    /// Why it stopped.
    pub reason: String,
    /// Free parameters, in order.
    pub free: Vec<String>,
    /// Fitted free parameters by name.
    #[serde(serialize_with = "ordered")]
    pub parameters: Vec<(String, Estimate)>,
    /// Dependent quantities (k_H when W is free and vice versa), with propagated errors.
    #[serde(serialize_with = "ordered")]
    pub derived: Vec<(String, Estimate)>,
    /// Nuisance parameters per force curve, by name.
    #[serde(serialize_with = "ordered")]
    pub nuisance: Vec<(String, Nuisance)>,
    /// Correlation matrix of the free parameters (order of `free`).
    pub correlation: Vec<Vec<f64>>,
    /// Condition number of the Jacobian with unit-norm columns (free and nuisance); its square
    /// is that of JᵀJ. Above about 1e6 some combination of the coordinates is poorly
    /// determined; above 1e8 the report warns that the standard errors are unreliable.
    pub condition_number: f64,
    /// Identifiability and quality warnings; empty on a well-posed, good fit.
    pub warnings: Vec<String>,
    /// Per experiment.
    pub experiments: Vec<ExperimentFit>,
    /// Effort.
    pub effort: Effort,
    /// Normal and friction model.
    pub model: String,
    /// Final cost ½ Σ r² (weighted, σ-normalised residuals).
    pub cost: f64,
    /// Residual variance s² = Σ r² / (n − p) that scales the covariance.
    pub residual_variance: Option<f64>,
    /// Degrees of freedom n − p.
    pub dof: i64,
    /// Optimiser coordinates of the solution (see [`Objective`]); not serialised.
    #[serde(skip)]
    pub solution: Vec<f64>,
}

fn ordered<S: Serializer, V: Serialize>(v: &[(String, V)], s: S) -> Result<S::Ok, S::Error> {
    let mut m = s.serialize_map(Some(v.len()))?;
    for (k, x) in v {
        m.serialize_entry(k, x)?;
    }
    m.end()
}

/// Covariance and identifiability of the coordinates at the solution.
pub(crate) struct Analysis {
    /// Covariance of the coordinates u (scaled by s²); rows of undetermined ones are NaN.
    pub cov: DMatrix<f64>,
    /// Condition number of the unit-column Jacobian.
    pub condition: f64,
    /// Null directions (in the coordinates u, unit length) of a rank-deficient Jacobian.
    pub null: Vec<Vec<f64>>,
    /// Column norms of J.
    pub norms: Vec<f64>,
    /// s², when n > p.
    pub s2: Option<f64>,
}

/// Covariance s² (JᵀJ)⁻¹ through the eigen decomposition of the unit-column normal matrix
/// (pseudo-inverse: directions with eigenvalue below 1e-12 of the largest are undetermined).
/// With no degrees of freedom left, `sigma_known` (every uncertainty given by the user) lets
/// s² = 1 stand in for the residual variance.
pub(crate) fn analyse(r: &[f64], jac: &[Vec<f64>], sigma_known: bool) -> Analysis {
    let (m, n) = (jac.len(), jac.first().map_or(0, |j| j.len()));
    let norms: Vec<f64> = (0..n)
        .map(|j| jac.iter().map(|row| row[j] * row[j]).sum::<f64>().sqrt())
        .collect();
    let a = DMatrix::from_fn(n, n, |i, k| {
        if norms[i] == 0.0 || norms[k] == 0.0 {
            return 0.0;
        }
        jac.iter().map(|row| row[i] * row[k]).sum::<f64>() / (norms[i] * norms[k])
    });
    let eig = SymmetricEigen::new(a);
    let lmax = eig.eigenvalues.iter().fold(0.0f64, |x, &l| x.max(l));
    let lmin = eig.eigenvalues.iter().fold(f64::MAX, |x, &l| x.min(l));
    let cut = 1e-12 * lmax;
    let condition = if lmin > cut {
        (lmax / lmin).sqrt()
    } else {
        f64::INFINITY
    };
    let ss: f64 = r.iter().map(|x| x * x).sum();
    let s2 = if m > n {
        Some(ss / (m - n) as f64)
    } else {
        sigma_known.then_some(1.0)
    };
    let mut inv = DMatrix::zeros(n, n);
    let mut null: Vec<Vec<f64>> = Vec::new();
    for (l, v) in eig.eigenvalues.iter().zip(eig.eigenvectors.column_iter()) {
        if *l > cut {
            inv += v * v.transpose() / *l;
        } else {
            // Back to the coordinates u (relative changes of the physical parameters): a
            // direction that moves one parameter a lot and another barely leaves the latter
            // determined.
            let mut vu: Vec<f64> = v
                .iter()
                .zip(&norms)
                .map(|(c, n)| c / n.max(1e-300))
                .collect();
            let len = vu.iter().map(|x| x * x).sum::<f64>().sqrt();
            vu.iter_mut().for_each(|x| *x /= len);
            null.push(vu);
        }
    }
    let s2v = s2.unwrap_or(f64::NAN);
    let mut cov = DMatrix::from_fn(n, n, |i, k| {
        if norms[i] == 0.0 || norms[k] == 0.0 {
            f64::NAN
        } else {
            s2v * inv[(i, k)] / (norms[i] * norms[k])
        }
    });
    for v in &null {
        for (i, &c) in v.iter().enumerate() {
            if c.abs() > 0.1 {
                cov.row_mut(i).fill(f64::NAN);
                cov.column_mut(i).fill(f64::NAN);
            }
        }
    }
    Analysis {
        cov,
        condition,
        null,
        norms,
        s2,
    }
}

/// Per-experiment RMS and R² of model − data.
pub(crate) fn experiment_fits(obj: &Objective, pred: &[Vec<f64>]) -> Vec<ExperimentFit> {
    obj.experiments
        .iter()
        .enumerate()
        .map(|(k, e)| {
            let (data, scale) = obj.data(k);
            let impact = matches!(e.kind, Kind::Impact { .. });
            let w = e.weight.sqrt();
            let res: Vec<f64> = pred[k]
                .iter()
                .zip(data)
                .zip(scale)
                .map(|((m, d), s)| {
                    if impact && w > 0.0 {
                        (m - d) * s / w
                    } else {
                        m - d
                    }
                })
                .collect();
            let n = res.len().max(1) as f64;
            let ss_res: f64 = res.iter().map(|x| x * x).sum();
            let r2 = (data.len() >= 2 && !impact).then(|| {
                let mean = data.iter().sum::<f64>() / data.len() as f64;
                let ss_tot: f64 = data.iter().map(|d| (d - mean) * (d - mean)).sum();
                1.0 - ss_res / ss_tot
            });
            ExperimentFit {
                name: e.name.clone(),
                kind: e.kind_name(),
                points: data.len(),
                rms: (ss_res / n).sqrt(),
                rms_unit: match e.kind {
                    Kind::ForceCurve(_) | Kind::History(_) => "N",
                    Kind::CriticalVelocity(_) => "m/s",
                    Kind::Impact { .. } => "sigma",
                },
                r2: r2.filter(|x| x.is_finite()),
            }
        })
        .collect()
}

/// Identifiability warnings: structural (what the kinds of data can carry, MODEL.md §5, §7)
/// and numerical (undetermined directions, strong correlations, large errors, misfit).
pub(crate) fn warnings(obj: &Objective, a: &Analysis, report: &FitReport) -> Vec<String> {
    let mut w = Vec::new();
    let tangential = obj
        .experiments
        .iter()
        .any(|e| matches!(e.kind, Kind::Impact { .. } | Kind::History(_)));
    let shaped = obj
        .experiments
        .iter()
        .any(|e| !matches!(e.kind, Kind::CriticalVelocity(_)));
    let names: Vec<&str> = report.free.iter().map(String::as_str).collect();
    let mut structural = vec![false; names.len()];
    for (i, f) in obj.set.free.iter().enumerate() {
        if !f.quantity.is_normal() && !tangential {
            structural[i] = true;
            w.push(format!(
                "{q}: normal force curves and critical velocities carry no information on {q} \
                 (it needs tangential data: oblique rebounds or F_T histories); it stays at its \
                 start value",
                q = f.quantity
            ));
        }
    }
    if !shaped {
        let hyst: Vec<&str> = obj
            .set
            .free
            .iter()
            .filter(|f| {
                matches!(
                    f.quantity,
                    Quantity::AF0 | Quantity::FL | Quantity::KH | Quantity::W
                )
            })
            .map(|f| f.quantity.name())
            .collect();
        if hyst.len() > 1 {
            w.push(format!(
                "a critical velocity alone fixes only W = k_H a_F0 F_L (eq. 5): {} are not \
                 separately determined; add force curves or fix all but one",
                hyst.join(", ")
            ));
            for (i, f) in obj.set.free.iter().enumerate() {
                structural[i] |= hyst.contains(&f.quantity.name());
            }
        }
        for (i, f) in obj.set.free.iter().enumerate() {
            if matches!(f.quantity, Quantity::EStar | Quantity::E) {
                structural[i] = true;
                w.push(format!(
                    "{}: a critical velocity does not depend on the elastic modulus",
                    f.quantity
                ));
            }
        }
    }
    for (i, name) in names.iter().enumerate() {
        if a.norms[i] == 0.0 && !structural[i] {
            w.push(format!(
                "{name}: no experiment depends on it; it is not determined"
            ));
        }
    }
    for v in &a.null {
        let involved: Vec<&str> = v
            .iter()
            .enumerate()
            .filter(|(i, c)| c.abs() > 0.1 && *i < names.len() && !structural[*i])
            .map(|(i, _)| names[i])
            .collect();
        match involved.len() {
            0 => {}
            1 => w.push(format!(
                "{}: the data do not determine it (a null direction of the Jacobian)",
                involved[0]
            )),
            _ => w.push(format!(
                "the data determine only combinations of {}: the Jacobian is rank-deficient",
                involved.join(", ")
            )),
        }
    }
    for i in 0..names.len() {
        for j in 0..i {
            let r = report.correlation[i][j];
            // A strong correlation only matters when it leaves one of the pair loose (k_H and
            // F_L are always anticorrelated when W = k_H a_F0 F_L is what the data pin down).
            let loose = |k: usize| {
                let e = &report.parameters[k].1;
                e.std_error.is_none_or(|s| s > 0.05 * e.value.abs())
            };
            if r.abs() > 0.995 && (loose(i) || loose(j)) && !structural[i] && !structural[j] {
                w.push(format!(
                    "{} and {} are strongly correlated (ρ = {r:.4}): the data determine mainly \
                     a combination of them",
                    names[j], names[i]
                ));
            }
        }
    }
    for (i, (name, e)) in report.parameters.iter().enumerate() {
        if let Some(se) = e.std_error {
            if se > 0.5 * e.value.abs() && !structural[i] {
                w.push(format!(
                    "{name} is poorly determined: its standard error is {:.0} % of its value",
                    100.0 * se / e.value.abs()
                ));
            }
        }
    }
    for (f, (name, e)) in obj.set.free.iter().zip(&report.parameters) {
        match f.bounds {
            Some(b) if e.value <= b.lo * (1.0 + 1e-4) || e.value >= b.hi * (1.0 - 1e-4) => {
                w.push(format!(
                    "{name} = {:.4e} {} is at its bound ({:e} .. {:e}): the data push it \
                     further, so the fit is conditional on the bound",
                    e.value, e.unit, b.lo, b.hi
                ))
            }
            None if !e.value.is_normal() || !(1e-8..=1e8).contains(&(e.value / e.initial)) => w
                .push(format!(
                    "{name} ran away from its start ({:.4e} → {:.4e} {}): the data do not bound \
                     it; fix it, give --bounds, or add data that constrain it",
                    e.initial, e.value, e.unit
                )),
            _ => {}
        }
    }
    if a.condition > 1e8 && a.condition.is_finite() {
        w.push(format!(
            "the problem is ill-conditioned (condition number {:.2e}): standard errors are \
             unreliable",
            a.condition
        ));
    }
    for (k, e) in report.experiments.iter().enumerate() {
        if let Some(sigma) = obj.curve_sigma[k] {
            if e.rms > 3.0 * sigma {
                w.push(format!(
                    "{}: residual RMS {:.3e} N is {:.1}× the noise estimate {:.3e} N: the model \
                     does not describe this curve within its noise (systematic misfit)",
                    e.name,
                    e.rms,
                    e.rms / sigma,
                    sigma
                ));
            }
        }
    }
    if report.residual_variance.is_none() {
        w.push(format!(
            "{} residuals for {} unknowns: no standard errors",
            obj.rows(),
            obj.cols()
        ));
    }
    if !report.converged {
        w.push(format!("the optimiser did not converge: {}", report.reason));
    }
    let mut seen = std::collections::HashSet::new();
    w.retain(|x| seen.insert(x.clone()));
    w
}

fn fmt_se(e: &Estimate) -> String {
    match e.std_error {
        Some(s) => format!("{s:.4e}"),
        None => "undetermined".into(),
    }
}

impl FitReport {
    /// A readable table for the terminal.
    pub fn table(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "fit ({}): {} — {}",
            self.model,
            if self.converged {
                "converged"
            } else {
                "NOT converged"
            },
            self.reason
        );
        let _ = writeln!(
            s,
            "{:<8} {:>13} {:>13} {:>8} {:>13}  unit",
            "param", "value", "std error", "rel", "initial"
        );
        for (name, e) in self.parameters.iter().chain(&self.derived) {
            let rel = e.std_error.map_or("-".to_string(), |x| {
                format!("{:.2}%", 100.0 * x / e.value.abs())
            });
            let _ = writeln!(
                s,
                "{name:<8} {:>13.6e} {:>13} {rel:>8} {:>13.6e}  {}",
                e.value,
                fmt_se(e),
                e.initial,
                e.unit
            );
        }
        for (name, n) in &self.nuisance {
            let _ = writeln!(
                s,
                "curve {name}: contact offset {:.4e} m, force offset {:.4e} N{}, noise {:.3e} N",
                n.contact_offset,
                n.force_offset,
                n.baseline_slope
                    .map_or(String::new(), |b| format!(", slope {b:.4e} N/m"))
                    + &n.retract_offset
                        .map_or(String::new(), |r| format!(", retract offset {r:.4e} N")),
                n.noise
            );
        }
        let _ = writeln!(
            s,
            "{:<40} {:>6} {:>12} {:>10}",
            "experiment", "points", "rms", "R²"
        );
        for e in &self.experiments {
            let _ = writeln!(
                s,
                "{:<40} {:>6} {:>12.4e} {:>10}  {}",
                e.name,
                e.points,
                e.rms,
                e.r2.map_or("-".into(), |r| format!("{r:.6}")),
                e.rms_unit
            );
        }
        if self.correlation.len() > 1 {
            let _ = writeln!(s, "correlation:");
            for (name, row) in self.free.iter().zip(&self.correlation) {
                let cells: Vec<String> = row.iter().map(|r| format!("{r:>7.3}")).collect();
                let _ = writeln!(s, "  {name:<8} {}", cells.join(" "));
            }
        }
        let _ = writeln!(
            s,
            "condition number {:.3e}; cost {:.6e}; {} iterations, {} cost and {} Jacobian \
             evaluations, {} start(s), {:.3} s",
            self.condition_number,
            self.cost,
            self.effort.iterations,
            self.effort.cost_evaluations,
            self.effort.gradient_evaluations,
            self.effort.starts,
            self.effort.wall_time_s
        );
        for w in &self.warnings {
            let _ = writeln!(s, "warning: {w}");
        }
        s
    }
}
