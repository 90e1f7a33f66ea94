//! Data features of one force curve, read off the data alone (no model, no fit): the force
//! baseline, the contact point (jump-in minimum or onset of repulsion), the jump-in depth F_L,
//! the maximum overlap and force, the pull-off depth, the attraction range, the retract's
//! jump-off (the range edge), and a robust noise estimate. docs/model.md §4, §9. The fit's initial
//! guess (`fit::guess`) and its fitting ranges (`fit::experiment`) are built on these.

use crate::afm::curve::ForceCurve;
pub(super) use crate::afm::robust::median;
use crate::afm::robust::{resolution_floor, robust_scale};

/// SI prefixes by power of ten (multiples of 3), for suggesting a unit.
const PREFIXES: [(i32, &str); 8] = [
    (-18, "a"),
    (-15, "f"),
    (-12, "p"),
    (-9, "n"),
    (-6, "u"),
    (-3, "m"),
    (0, ""),
    (3, "k"),
];

/// The power of ten of the prefix of `unit` (e.g. `nm` → −9, `N` → 0, `µN` → −6) for the base
/// unit `base` (`m` or `N`), if it is one of [`PREFIXES`].
fn prefix_power(unit: &str, base: &str) -> Option<i32> {
    let p = unit.strip_suffix(base)?;
    let p = if p == "µ" || p == "μ" { "u" } else { p };
    PREFIXES.iter().find(|(_, s)| *s == p).map(|(e, _)| *e)
}

/// The unit a column `name` (`h_m`, `force_uN`) would have if its values were 10^`power`
/// times smaller in SI, e.g. `h_m` with −9 → `nm`; `None` where the name shows no unit.
fn shifted_unit(name: &str, base: &str, power: i32) -> Option<String> {
    let unit = name.rsplit_once('_').map_or(name, |(_, u)| u);
    let e = prefix_power(unit, base)? + power;
    PREFIXES
        .iter()
        .find(|(x, _)| *x == e)
        .map(|(_, p)| format!("{p}{base}"))
}

/// The smallest number of factors 1000 that bring `value` below `limit`, if at most 6 do and
/// `value` is at least 30 × `limit` (a unit slip is a factor 1000; a value a few times too
/// large is a measurement beyond the model's range, not a wrong unit).
fn thousands(value: f64, limit: f64) -> Option<i32> {
    if value < 30.0 * limit {
        return None;
    }
    (1..=6).find(|&k| value * 10f64.powi(-3 * k) < limit)
}

/// Checks that a curve's distances and forces are plausible in SI for a probe of effective
/// radius `r_eff` [m] and effective modulus `e_star` [Pa] (a wrong unit in a header is the
/// usual cause otherwise): [`check_indentation`] and [`check_scales`], in that order.
///
/// `reference` is the contact point [m] and baseline [N] to measure the indentation and force
/// from (the fit's chosen contact-point method or the user's start: a tilted baseline puts
/// the default estimate microns early); `None`: the features' own estimate.
pub fn check_units(
    curve: &ForceCurve,
    r_eff: f64,
    e_star: f64,
    reference: Option<(f64, f64)>,
) -> Result<(), String> {
    check_indentation(curve, r_eff, reference)?;
    check_scales(curve, r_eff, e_star, reference)
}

/// The indentation [m] and the force above the baseline [N] past `reference` (contact point
/// [m], baseline [N]; `None`: the features' own estimate): the largest distance past the
/// contact point and the largest force above the baseline.
pub fn indentation_and_force(curve: &ForceCurve, reference: Option<(f64, f64)>) -> (f64, f64) {
    let (_, h_hi) = crate::afm::curve::min_max(&curve.h);
    match reference {
        Some((contact, baseline)) => {
            let f_max = curve.force.iter().fold(f64::MIN, |a, &f| a.max(f));
            (h_hi - contact, f_max - baseline)
        }
        None => {
            let ft = features(curve, noise_estimate(&curve.force));
            (ft.h_u, ft.f_u)
        }
    }
}

/// The indentation past the contact point below the probe radius R (the model assumes
/// h ≪ R); the reason otherwise, naming the column and, where the values look a factor 1000ⁿ
/// too large, the unit that would bring them below R/10.
pub fn check_indentation(
    curve: &ForceCurve,
    r_eff: f64,
    reference: Option<(f64, f64)>,
) -> Result<(), String> {
    let (h_u, _) = indentation_and_force(curve, reference);
    match h_u >= r_eff {
        true => Err(too_deep(curve, r_eff, h_u)),
        false => Ok(()),
    }
}

/// The reason of an indentation `h_u` [m] that reaches R, naming the column and the unit that
/// would bring it below R/10 where there is one.
fn too_deep(curve: &ForceCurve, r_eff: f64, h_u: f64) -> String {
    let cols = curve.columns.as_ref();
    let k = thousands(h_u, 0.1 * r_eff);
    format!(
        "{}: the indentation past the estimated contact point reaches {:.3e} m, not \
         below the probe radius R = {r_eff:.3e} m (the model needs h ≪ R){}",
        column_named(cols.map(|c| c.distance.as_str()), "the distances"),
        h_u,
        suggest(cols.map(|c| &c.distance), "m", k)
    )
}

/// [`check_indentation`] for a curve whose file states its units: the indentation may reach
/// R and go well past it (a sharp tip described by a small radius, beyond the paraboloid's
/// validity, which the fit's judgement reports), but not to [`UNIT_SLIP_RADII`] radii or
/// [`AFM_TRAVEL_M`], where a factor 1000ⁿ, a wrong unit in the header, is the likelier cause
/// (the reason names the measured indentation and the unit that would bring it below R/10, or
/// below a tenth of the travel where R is larger or unbounded: `r_eff` = ∞ for a tip law
/// without a radius).
pub fn check_unit_slip(
    curve: &ForceCurve,
    r_eff: f64,
    reference: Option<(f64, f64)>,
) -> Result<(), String> {
    let (h_u, _) = indentation_and_force(curve, reference);
    let limit = 0.1 * r_eff.min(AFM_TRAVEL_M);
    let slipped = h_u >= UNIT_SLIP_RADII * r_eff || h_u >= AFM_TRAVEL_M;
    match slipped && thousands(h_u, limit).is_some() {
        true => Err(unit_slip(curve, r_eff, h_u, limit)),
        false => Ok(()),
    }
}

/// An indentation of this many probe radii is taken for a unit slip (a real one rarely reaches
/// a few R even with a sharp tip described by its apex radius; a factor 1000 more is a unit).
const UNIT_SLIP_RADII: f64 = 100.0;

/// An indentation beyond this [m] is taken for a unit slip whatever the tip: no AFM's z travel
/// reaches it.
const AFM_TRAVEL_M: f64 = 1e-4;

/// The reason of an indentation `h_u` [m] that looks like a unit slip, with the limit [m]
/// the suggested unit brings it below.
fn unit_slip(curve: &ForceCurve, r_eff: f64, h_u: f64, limit: f64) -> String {
    let cols = curve.columns.as_ref();
    let against = match r_eff.is_finite() && h_u >= UNIT_SLIP_RADII * r_eff {
        true => format!("{UNIT_SLIP_RADII} times the probe radius R = {r_eff:.3e} m"),
        false => format!("{AFM_TRAVEL_M:.0e} m, beyond any AFM's z travel"),
    };
    format!(
        "{}: the indentation past the estimated contact point reaches {h_u:.3e} m, at least \
         {against}: a wrong unit in the header is likelier than such a measurement{}",
        column_named(cols.map(|c| c.distance.as_str()), "the distances"),
        suggest(cols.map(|c| &c.distance), "m", thousands(h_u, limit))
    )
}

/// The distance span at least 1 pm, the force span at least 1 fN, and the largest force above
/// the baseline below (4/3) E* R², the Hertz force at h = R (eq. 4); the reason otherwise,
/// naming the column and, where the force looks a factor 1000ⁿ too large, the unit that
/// would bring it below 0.1^{3/2} (4/3) E* R².
pub fn check_scales(
    curve: &ForceCurve,
    r_eff: f64,
    e_star: f64,
    reference: Option<(f64, f64)>,
) -> Result<(), String> {
    let cols = curve.columns.as_ref();
    let dist = column_named(cols.map(|c| c.distance.as_str()), "the distances");
    let frc = column_named(cols.map(|c| c.force.as_str()), "the forces");
    let (h_lo, h_hi) = crate::afm::curve::min_max(&curve.h);
    if h_hi - h_lo < 1e-12 {
        return Err(format!(
            "{dist}: the distances span {:.3e} m, less than 1 pm: check the column's unit",
            h_hi - h_lo
        ));
    }
    let (_, f_u) = indentation_and_force(curve, reference);
    // The Hertz force at an indentation of the probe radius, (4/3) E* R² (eq. 4 at h = R).
    let elastic = adhfit_core::contact::hertz(e_star, r_eff, r_eff);
    if f_u >= elastic {
        let k = thousands(f_u, 0.1f64.powf(1.5) * elastic);
        return Err(format!(
            "{frc}: the force reaches {:.3e} N above the baseline, beyond (4/3) E* R² = \
             {elastic:.3e} N, the Hertz force at an indentation of the probe radius{}",
            f_u,
            suggest(cols.map(|c| &c.force), "N", k)
        ));
    }
    let (f_lo, f_hi) = crate::afm::curve::min_max(&curve.force);
    if f_hi - f_lo < 1e-15 {
        return Err(format!(
            "{frc}: the forces span {:.3e} N, less than 1 fN: check the column's unit",
            f_hi - f_lo
        ));
    }
    Ok(())
}

/// `column "NAME"`, or `what` where the curve names no column.
fn column_named(name: Option<&str>, what: &str) -> String {
    name.map_or(what.to_string(), |n| format!("column \"{n}\""))
}

/// The unit suggestion of a value 1000^`k` times too large in column `name` of base unit
/// `base`: `: the values look like nm, not m`, or without a named unit `: the values look
/// 1e9 times too large`; empty where `k` is `None`.
fn suggest(name: Option<&String>, base: &str, k: Option<i32>) -> String {
    match (
        k,
        name.and_then(|n| k.and_then(|k| shifted_unit(n, base, -3 * k))),
    ) {
        (Some(_), Some(u)) => format!(": the values look like {u}, not {}", unit_of(name)),
        (Some(k), None) => format!(": the values look 1e{} times too large", 3 * k),
        (None, _) => String::new(),
    }
}

/// The unit part of a column name (`h_m` → `m`), or the name itself.
fn unit_of(name: Option<&String>) -> String {
    name.map_or(String::new(), |n| {
        n.rsplit_once('_')
            .map_or(n.as_str(), |(_, u)| u)
            .to_string()
    })
}

/// Features read off one force curve, in SI units and data coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurveFeatures {
    /// Force baseline [N] (median of the far part of the approach).
    pub baseline: f64,
    /// Contact point in data coordinates [m] (the jump-in minimum, or the onset of repulsion).
    pub contact: f64,
    /// Onset of repulsion [m] in data coordinates: the last approach point below the baseline
    /// + 5 σ, σ the larger of the given noise and the baseline's robust standard deviation.
    pub onset: f64,
    /// Jump-in force F_L [N] (depth of the approach minimum below the baseline).
    pub f_l: Option<f64>,
    /// Maximum overlap h_U [m] past the contact point.
    pub h_u: f64,
    /// Maximum force above the baseline [N].
    pub f_u: f64,
    /// Pull-off force F_A [N] (depth of the retract minimum below the baseline).
    pub f_a: f64,
    /// Attraction range a_F0 [m], where the approach shows points inside the range.
    pub a_f0: Option<f64>,
    /// Data position [m] of the retract's cut-off at h = −a_F0 (midway across the largest
    /// upward force step after the pull-off), where that step stands out of the noise.
    pub edge: Option<f64>,
    /// Force baseline [N] of the retract (median of its far part, the last fifth).
    pub retract_baseline: f64,
}

/// Reads the features of `curve` with force noise `sigma` [N]. A retract-only curve is read as
/// if its retract were the approach run backwards (baseline at its far end, contact where the
/// force leaves it); an approach-only curve has no pull-off (F_A = 0) and no range edge.
pub fn features(curve: &ForceCurve, sigma: f64) -> CurveFeatures {
    if curve.retract_start == 0 && !curve.h.is_empty() {
        let rev = |v: &[f64]| v.iter().rev().copied().collect::<Vec<f64>>();
        let n = curve.h.len();
        let mirrored = ForceCurve {
            h: rev(&curve.h),
            force: rev(&curve.force),
            retract_start: n,
            lines: Vec::new(),
            ..curve.clone()
        };
        return features(&mirrored, sigma);
    }
    let rs = curve.retract_start.min(curve.h.len());
    let (ha, fa) = (&curve.h[..rs], &curve.force[..rs]);
    let fr = &curve.force[rs..];
    let far = (ha.len() / 5).max(1);
    let baseline = median(&mut fa[..far].to_vec());
    // The baseline's own scatter (its robust standard deviation): drift and low-frequency
    // noise that the second-difference σ does not see must not pass for a jump-in or a
    // contact.
    let sig = sigma.max(robust_scale(&fa[..far]));
    let (i_min, f_min) =
        fa.iter()
            .enumerate()
            .fold((0, f64::MAX), |b, (i, &f)| if f < b.1 { (i, f) } else { b });
    let depth = baseline - f_min;
    // Where the force leaves the baseline for good.
    let onset = ha[fa
        .iter()
        .rposition(|&f| f < baseline + 5.0 * sig)
        .unwrap_or(0)];
    let (contact, f_l) = match depth > 5.0 * sig {
        true => (ha[i_min], Some(depth)),
        // No visible jump-in: the contact is the onset of repulsion.
        false => (onset, None),
    };
    let h_max = curve.h.iter().fold(f64::MIN, |a, &h| a.max(h));
    let f_max = curve.force.iter().fold(f64::MIN, |a, &f| a.max(f));
    // Without a retract the pull-off is not measured: F_A = 0.
    let f_ret_min = match fr.is_empty() {
        true => baseline,
        false => fr.iter().fold(f64::MAX, |a, &f| a.min(f)),
    };
    // The range edge: the farthest approach point before contact already below F_L/8.
    let a_f0 = f_l.and_then(|fl| {
        let thr = baseline - (fl / 8.0).max(3.0 * sigma);
        ha[..i_min]
            .iter()
            .zip(&fa[..i_min])
            .find(|(_, &f)| f < thr)
            .map(|(&h, _)| contact - h)
            .filter(|&a| a > 0.0)
    });
    // The jump-off: on the retract after its minimum the force returns to the baseline with
    // a jump of (F_L + F_d0)/4 where the points leave the range (docs/model.md §4, eq. 9).
    let i_pull = fr
        .iter()
        .enumerate()
        .fold((0, f64::MAX), |b, (i, &f)| if f < b.1 { (i, f) } else { b })
        .0;
    let edge = fr[i_pull..]
        .windows(2)
        .enumerate()
        .map(|(i, w)| (i_pull + i, w[1] - w[0]))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .filter(|&(_, step)| step > 10.0 * sigma && step > 0.05 * (baseline - f_ret_min))
        .map(|(i, _)| 0.5 * (curve.h[rs + i] + curve.h[rs + i + 1]));
    let retract_baseline = match fr.is_empty() {
        true => baseline,
        false => median(&mut fr[fr.len() - (fr.len() / 5).max(1)..].to_vec()),
    };
    CurveFeatures {
        edge,
        retract_baseline,
        baseline,
        contact,
        onset,
        f_l,
        h_u: (h_max - contact).max(f64::MIN_POSITIVE),
        f_u: f_max - baseline,
        f_a: baseline - f_ret_min,
        a_f0,
    }
}

/// Robust force-noise estimate σ [N] from second differences: for white noise of variance σ²,
/// `F[i+1] − 2F[i] + F[i−1]` has variance 6σ²; the median absolute deviation ignores the few
/// kinks and the smooth trend. Floored at the instrument resolution
/// ([`resolution_floor`]: noise-free data).
pub fn noise_estimate(f: &[f64]) -> f64 {
    let mut d2: Vec<f64> = f
        .windows(3)
        .map(|w| (w[2] - 2.0 * w[1] + w[0]).abs())
        .collect();
    let floor = resolution_floor(f);
    if d2.is_empty() {
        return floor;
    }
    let mid = d2.len() / 2;
    let (_, med, _) = d2.select_nth_unstable_by(mid, f64::total_cmp);
    (1.4826 * *med / 6f64.sqrt()).max(floor)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use rand_distr::{Distribution, Normal};

    /// Seeded white noise of known σ on a smooth trend with a few kinks: the estimate is σ
    /// within 3 % for 10⁵ samples (the MAD of 10⁵ second differences scatters by ~0.5 %), so a
    /// constant factor in the estimator (√6, 1.4826) cannot pass.
    #[test]
    fn noise_estimate_recovers_the_sigma_of_white_noise() {
        let mut rng = ChaCha8Rng::seed_from_u64(42);
        for sigma in [1e-10, 2e-9, 5e-7] {
            let d = Normal::new(0.0, sigma).unwrap();
            let f: Vec<f64> = (0..100_000)
                .map(|i| {
                    let x = i as f64 / 100_000.0;
                    // Trend: a parabola of 1000 σ and a kink at x = 0.5 (contact-like).
                    let trend = 1000.0 * sigma * (x * x + (x - 0.5).max(0.0) * 3.0);
                    trend + d.sample(&mut rng)
                })
                .collect();
            let est = noise_estimate(&f);
            assert!(
                (est / sigma - 1.0).abs() < 0.03,
                "σ = {sigma:e}: estimate {est:e}"
            );
        }
    }

    /// Noise-free data: the floor, the quantisation noise of a 24-bit converter over the
    /// 99 nN span, 99e-9 / (2²⁴ √12).
    #[test]
    fn noise_estimate_of_a_straight_line_is_the_floor() {
        let f: Vec<f64> = (0..100).map(|i| 1e-9 * i as f64).collect();
        let est = noise_estimate(&f);
        let floor = 99e-9 / (16_777_216.0 * 12f64.sqrt());
        assert!((est - floor).abs() < 1e-3 * est, "{est:e}");
    }

    #[test]
    fn units_shift_by_thousands() {
        assert_eq!(shifted_unit("h_m", "m", -9).as_deref(), Some("nm"));
        assert_eq!(shifted_unit("force_uN", "N", -3).as_deref(), Some("nN"));
        assert_eq!(shifted_unit("separation_µm", "m", 3).as_deref(), Some("mm"));
        assert_eq!(shifted_unit("h", "m", -9), None);
        assert_eq!(thousands(0.8, 6e-8), Some(3));
        assert_eq!(thousands(1e3, 6e-4), Some(3));
        assert_eq!(thousands(1e30, 1e-10), None);
    }
}
