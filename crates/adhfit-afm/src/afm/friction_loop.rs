//! What a friction loop (a lateral force record, docs/model.md §10) shows without a model: its
//! centre and half height (the usual estimate of the friction force F_c, half the
//! plateau-to-plateau height) and its stick slope k_eff. The fit starts from them
//! (`fit::guess`) and the report and figures show the measured friction next to the fitted.

/// The `q`-quantile (0 ≤ q ≤ 1) of `v`, linear between order statistics; NaN for no values.
fn quantile(v: &[f64], q: f64) -> f64 {
    let mut s: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    if s.is_empty() {
        return f64::NAN;
    }
    s.sort_by(f64::total_cmp);
    let t = q.clamp(0.0, 1.0) * (s.len() - 1) as f64;
    let (i, f) = (t.floor() as usize, t.fract());
    match s.get(i + 1) {
        Some(&b) => s[i] + f * (b - s[i]),
        None => s[i],
    }
}

/// The quantiles that stand for the plateaus: the 5th and 95th percentile, so that a few
/// spikes do not set the height, while plateaus that fill more than 5 % of a loop each do.
const PLATEAU_QUANTILE: f64 = 0.05;

/// The centre [N] and half height [N] of a friction loop's lateral forces `force`: the mean
/// and half the difference of their 95th and 5th percentiles. On a steady loop the plateaus
/// are centre ± F_c, so the half height estimates F_c (slightly low under noise, where the
/// percentiles sit inside the plateaus' scatter). NaN for no finite forces.
pub fn loop_height(force: &[f64]) -> (f64, f64) {
    let (lo, hi) = (
        quantile(force, PLATEAU_QUANTILE),
        quantile(force, 1.0 - PLATEAU_QUANTILE),
    );
    (0.5 * (lo + hi), 0.5 * (hi - lo))
}

/// The stick slope k_eff [N/m] of a friction loop: the least-squares slope of the force
/// steps against the base steps, −Σ ΔF Δx / Σ Δx², over consecutive samples that both lie in
/// the middle of the loop (|F − centre| < 0.6 half-height, where the force is sticking and
/// not on a plateau). `None` where no such pair moves the base, or the slope is not > 0.
pub fn stick_slope(x: &[f64], force: &[f64], centre: f64, half: f64) -> Option<f64> {
    let inside = |f: f64| (f - centre).abs() < 0.6 * half;
    let (mut num, mut den) = (0.0, 0.0);
    for (xw, fw) in x.windows(2).zip(force.windows(2)) {
        let (dx, df) = (xw[1] - xw[0], fw[1] - fw[0]);
        if inside(fw[0]) && inside(fw[1]) && dx.is_finite() && df.is_finite() {
            num -= df * dx;
            den += dx * dx;
        }
    }
    let k = num / den;
    (den > 0.0 && k.is_finite() && k > 0.0).then_some(k)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// A steady parallelogram: stick slope −k from the plateau after each reversal, plateaus
    /// ±F_c, base ±A (docs/model.md §10), built step by step from the return mapping.
    fn parallelogram(k: f64, f_c: f64, a: f64, n: usize) -> (Vec<f64>, Vec<f64>) {
        let x = crate::afm::synth_lateral::triangle(a, 3, n);
        let mut f = vec![0.0];
        for w in x.windows(2) {
            let last = *f.last().unwrap();
            f.push((last - k * (w[1] - w[0])).clamp(-f_c, f_c));
        }
        (x, f)
    }

    #[test]
    fn a_steady_loop_gives_its_friction_and_stick_slope() {
        let (k, f_c, a) = (300.0, 6e-9, 1e-10);
        let (x, mut f) = parallelogram(k, f_c, a, 400);
        // One spike does not move the 95th percentile.
        f[500] += 100.0 * f_c;
        let (centre, half) = loop_height(&f);
        assert_relative_eq!(half, f_c, max_relative = 1e-9);
        assert!(centre.abs() < 1e-9 * f_c, "{centre}");
        let s = stick_slope(&x, &f, centre, half).unwrap();
        // The spike's two steps leave the band; the rest are exact stick steps.
        assert_relative_eq!(s, k, max_relative = 1e-9);
    }

    /// Spikes and non-finite samples do not move the plateaus' quantiles.
    #[test]
    fn spikes_and_gaps_leave_the_height() {
        let (k, f_c, a) = (300.0, 7.5e-9, 1e-9);
        let (_, mut f) = parallelogram(k, f_c, a, 400);
        let clean = loop_height(&f);
        f[123] += 10.0 * f_c;
        f[321] = f64::NAN;
        f[700] = f64::INFINITY;
        assert_eq!(loop_height(&f), clean);
        assert!(loop_height(&[f64::NAN]).1.is_nan());
        assert_eq!(loop_height(&[3.0]), (3.0, 0.0));
    }

    #[test]
    fn a_flat_record_has_no_stick_slope() {
        let x: Vec<f64> = (0..100).map(|i| i as f64 * 1e-12).collect();
        let f = vec![1e-9; 100];
        let (c, h) = loop_height(&f);
        assert_eq!((c, h), (1e-9, 0.0));
        assert_eq!(stick_slope(&x, &f, c, h), None);
        assert!(loop_height(&[]).0.is_nan());
    }
}
