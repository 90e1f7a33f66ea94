//! `--samples N --seed S`: parameter sets drawn from the fit's covariance in the fit's
//! coordinates (the logarithms of the free parameters, so a positive value stays positive):
//! u ~ N(û, Σ) with Σ_ij = ρ_ij (σ_i/x_i)(σ_j/x_j), x = exp(u), one include file per set.

use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use adhfit_core::{Error, Result};

use crate::export::calibration::Calibration;
use crate::export::lammps::{include_file, ExportMode, ExportedFile};

/// A standard normal draw (Box–Muller).
fn normal(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>();
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

/// `n` include files `samples/in.adhfit.NNN` drawn with seed `seed`.
///
/// Errors: no fit report (a scenario has no covariance), a parameter without a standard
/// error, a covariance that is not positive definite.
pub fn sample_files(
    cal: &Calibration,
    mode: ExportMode,
    n: usize,
    seed: u64,
) -> Result<Vec<ExportedFile>> {
    let sp = cal.spread.as_ref().ok_or_else(|| {
        Error::setting(
            "--samples",
            "needs a fit report (a scenario has no covariance)",
        )
    })?;
    let k = sp.names.len();
    let mut sigma = Vec::with_capacity(k);
    for (i, name) in sp.names.iter().enumerate() {
        match sp.std_errors[i] {
            Some(e) if e.is_finite() && e >= 0.0 && sp.values[i] > 0.0 => {
                sigma.push(e / sp.values[i]);
            }
            _ => {
                return Err(Error::setting(
                    "--samples",
                    format!("{name} has no standard error: the fit does not determine it"),
                ))
            }
        }
    }
    let cov = DMatrix::from_fn(k, k, |i, j| sp.correlation[i][j] * sigma[i] * sigma[j]);
    let chol = cov.cholesky().ok_or_else(|| {
        Error::setting("--samples", "the fit's covariance is not positive definite")
    })?;
    let l = chol.l();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let width = n.to_string().len().max(3);
    let mut files = Vec::with_capacity(n);
    for s in 0..n {
        let z = DVector::from_fn(k, |_, _| normal(&mut rng));
        let du = &l * z;
        let mut c = cal.clone();
        for (i, name) in sp.names.iter().enumerate() {
            let x = sp.values[i] * du[i].exp();
            let p = &mut c.scene.params;
            match name.as_str() {
                "a_F0" => p.a_f0 = x,
                "F_L" => p.f_l = x,
                "W" => p.w = x,
                "E_star" => p.e_star = x,
                "G_eff" => p.g_eff = x,
                "mu" => p.mu = x,
                _ => {}
            }
        }
        if let Some(i) = sp.names.iter().position(|n| n == "k_H") {
            let p = &mut c.scene.params;
            p.w = sp.values[i] * du[i].exp() * p.a_f0 * p.f_l;
        }
        let title = format!(
            "parameter set {} of {n} drawn from the fit's covariance (seed {seed})",
            s + 1
        );
        files.push(ExportedFile {
            name: format!("samples/in.adhfit.{:0width$}", s + 1),
            text: include_file(&c, mode, &title),
        });
    }
    Ok(files)
}
