//! The quasi-static lateral path (docs/model.md §10) against its closed forms: the steady friction
//! loop is a parallelogram, the friction work per cycle is 4 F_c (A − F_c/k_eff), the limits on the
//! loading and AD unloading branches, the lever in series, and dual derivatives equal to central
//! differences through stick/slip transitions and load changes.

use adhfit::contact::{
    lateral_path, Branch, LateralContact, LateralRecord, Model, Params, RecordResponse,
};
use adhfit::io::Scenario;
use approx::{assert_abs_diff_eq, assert_relative_eq};
use num_dual::{Dual64, DualStruct};

/// The reference silica pair from its scenario file (docs/model.md §8).
fn silica() -> Params<f64> {
    let path = format!(
        "{}/data/scenarios/paper_silica.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let sc = Scenario::load(path.as_ref()).unwrap();
    sc.scene(Model::AD1).unwrap().params
}

/// K = (4/3) E* sqrt(R_eff) [N/m^1.5].
fn hertz_k(p: &Params<f64>) -> f64 {
    4.0 / 3.0 * p.e_star * p.r_eff.sqrt()
}

/// Loading-branch overlap ((F + F_L)/K)^{2/3} [m], written with powf as a reference.
fn h_loading(p: &Params<f64>, load: f64) -> f64 {
    ((load + p.f_l) / hertz_k(p)).powf(2.0 / 3.0)
}

/// k_T = 8 G_eff sqrt(R_eff h) [N/m] (eq. 13).
fn k_t(p: &Params<f64>, h: f64) -> f64 {
    8.0 * p.g_eff * (p.r_eff * h).sqrt()
}

/// A triangle ramp from 0 up to +a, then `cycles` full cycles +a → −a → +a, `n` samples per
/// leg (the turning points are samples).
fn triangle(a: f64, cycles: usize, n: usize) -> Vec<f64> {
    let mut x: Vec<f64> = (0..=n / 2).map(|i| a * i as f64 / (n / 2) as f64).collect();
    for _ in 0..cycles {
        x.extend((1..=n).map(|i| a - 2.0 * a * i as f64 / n as f64));
        x.extend((1..=n).map(|i| -a + 2.0 * a * i as f64 / n as f64));
    }
    x
}

/// One record at `load` on a fresh contact with f_init = 0.
fn single(
    p: &Params<f64>,
    model: Model,
    k_lat: Option<f64>,
    load: f64,
    x: &[f64],
) -> RecordResponse<f64> {
    let rec = [LateralRecord { load, x }];
    let contact = LateralContact {
        f_init: 0.0,
        records: &rec,
    };
    lateral_path(p, model, k_lat, &contact).unwrap().remove(0)
}

/// The closed-form loop of a triangle from x = 0 with no initial force (docs/model.md §10): first
/// leg max(−F_c, −k x); after a reversal at +A, min(F_c, −F_c + k (A − x)); after one at −A,
/// max(−F_c, F_c − k (x + A)). Valid for A > F_c/k.
fn closed_loop(x: &[f64], a: f64, f_c: f64, k: f64) -> Vec<f64> {
    let mut out = Vec::with_capacity(x.len());
    let (mut leg, mut prev) = (0, 0.0);
    for &xj in x {
        if xj < prev && leg != 1 {
            leg = 1;
        } else if xj > prev && leg == 1 {
            leg = 2;
        }
        out.push(match leg {
            0 => (-k * xj).max(-f_c),
            1 => (-f_c + k * (a - xj)).min(f_c),
            _ => (f_c - k * (xj + a)).max(-f_c),
        });
        prev = xj;
    }
    out
}

#[test]
fn steady_loop_is_the_parallelogram() {
    let p = silica();
    let (a, n) = (0.5e-9, 400);
    let x = triangle(a, 3, n);
    for k_lat in [None, Some(100.0)] {
        let r = single(&p, Model::AD1, k_lat, 30e-9, &x);
        let kt = k_t(&p, h_loading(&p, 30e-9));
        let k = k_lat.map_or(kt, |kl| kt * kl / (kt + kl));
        let f_c = p.mu * (30e-9 + p.f_l);
        assert_relative_eq!(r.k_eff, k, max_relative = 1e-12, epsilon = 0.0);
        assert_relative_eq!(r.f_c, f_c, max_relative = 1e-12, epsilon = 0.0);
        assert!(
            a > 2.0 * f_c / k,
            "the test needs a full stick range per leg"
        );
        let expect = closed_loop(&x, a, f_c, k);
        for (j, (&f, &e)) in r.force.iter().zip(&expect).enumerate() {
            // Rounding accumulated along the stick segments only.
            assert_abs_diff_eq!(f, e, epsilon = 1e-10 * f_c);
            assert!(f.abs() <= f_c * (1.0 + 1e-15), "sample {j}");
        }
        // After each reversal the contact sticks over 2F_c/k_eff (to one sample spacing),
        // then slides on the plateau ∓F_c.
        let dx = 2.0 * a / n as f64;
        let first = n / 2;
        for leg in 0..6 {
            let start = first + leg * n;
            let stick = (1..=n)
                .take_while(|&i| !r.slipped[start + i])
                .last()
                .unwrap();
            let range = (x[start + stick] - x[start]).abs();
            assert!(
                (range - 2.0 * f_c / k).abs() <= dx,
                "leg {leg}: stick over {range:e} m, 2F_c/k_eff = {:e} m",
                2.0 * f_c / k
            );
            let plateau = if leg % 2 == 0 { f_c } else { -f_c };
            assert_relative_eq!(r.force[start + n], plateau, max_relative = 1e-12);
        }
    }
}

#[test]
fn friction_work_per_steady_cycle() {
    // −∮ F dx over one steady cycle = 4 F_c (A − F_c/k_eff). The trapezoid rule is exact on the
    // linear pieces; each of the 4 kinks per cycle costs at most k Δx²/8, so the error is below
    // k Δx² / 2.
    let p = silica();
    for (load, k_lat, a) in [(10e-9, None, 0.3e-9), (100e-9, Some(50.0), 2e-9)] {
        let n = 20_000;
        let x = triangle(a, 2, n);
        let r = single(&p, Model::AD2, k_lat, load, &x);
        let (start, end) = (n / 2 + 2 * n, n / 2 + 4 * n);
        let mut work = 0.0;
        for j in start + 1..=end {
            work -= 0.5 * (r.force[j] + r.force[j - 1]) * (x[j] - x[j - 1]);
        }
        let kt = k_t(&p, h_loading(&p, load));
        let k = k_lat.map_or(kt, |kl| kt * kl / (kt + kl));
        let f_c = p.mu * (load + p.f_l);
        let dx = 2.0 * a / n as f64;
        let expect = 4.0 * f_c * (a - f_c / k);
        assert!(
            (work - expect).abs() <= 0.5 * k * dx * dx,
            "{load:e} N: {work:e} J vs {expect:e} J"
        );
    }
}

/// A load sequence within one contact, every record sampled at `x`.
fn sequence<'a>(loads: &[f64], x: &'a [f64]) -> Vec<LateralRecord<'a>> {
    loads
        .iter()
        .map(|&load| LateralRecord { load, x })
        .collect()
}

/// The AD unloading overlap by plain bisection on eq. 8 (a reference solver).
fn h_unloading(p: &Params<f64>, max_load: f64, load: f64) -> f64 {
    let h_u = h_loading(p, max_load);
    let f_d0 = 2.0 * p.w / (p.a_f0 + h_u);
    let g = |h: f64| hertz_k(p) * h.powf(1.5) - p.f_l - f_d0 * (h_u - h) / h_u - load;
    let (mut lo, mut hi) = (0.0, h_u);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if g(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn friction_limits_on_both_branches() {
    let p = silica();
    let loads = [20e-9, 50e-9, 100e-9, 50e-9, 20e-9];
    let x = triangle(0.2e-9, 2, 40);
    let recs = sequence(&loads, &x);
    let run = |model| {
        let contact = LateralContact {
            f_init: 0.0,
            records: &recs,
        };
        lateral_path(&p, model, None, &contact).unwrap()
    };
    let (and, ad1, ad2) = (run(Model::AND), run(Model::AD1), run(Model::AD2));
    let h_u = h_loading(&p, 100e-9);
    let f_d0 = 2.0 * p.w / (p.a_f0 + h_u);
    for (i, &load) in loads.iter().enumerate() {
        let lowered = i > 2;
        // AnD: the loading curve both ways, F_c = µ (F_N + F_L).
        assert_relative_eq!(and[i].held.h, h_loading(&p, load), max_relative = 1e-12);
        assert_relative_eq!(and[i].f_c, p.mu * (load + p.f_l), max_relative = 1e-12);
        // AD2: µ max(0, F_N + F_L) on both branches.
        assert_relative_eq!(ad2[i].f_c, p.mu * (load + p.f_l), max_relative = 1e-12);
        if !lowered {
            // Loading branch: AD1 and AD2 give identical records (to rounding: µ F_H(h) and
            // µ (F_N + F_L) are the same number computed two ways).
            assert_eq!(ad1[i].held.branch, Branch::Loading);
            assert_relative_eq!(ad1[i].held.h, h_loading(&p, load), max_relative = 1e-12);
            for (f1, f2) in ad1[i].force.iter().zip(&ad2[i].force) {
                assert_abs_diff_eq!(*f1, *f2, epsilon = 1e-12 * ad2[i].f_c);
            }
            continue;
        }
        // AD1 on the unloading branch: µ F_H(h) = µ (F_N + F_L + F_d(h)), remembering 100 nN.
        let h = h_unloading(&p, 100e-9, load);
        assert_relative_eq!(ad1[i].held.h, h, max_relative = 1e-10);
        let f_d = f_d0 * (h_u - h) / h_u;
        assert_relative_eq!(
            ad1[i].f_c,
            p.mu * (load + p.f_l + f_d),
            max_relative = 1e-10
        );
        assert_relative_eq!(
            ad1[i].f_c,
            p.mu * hertz_k(&p) * h.powf(1.5),
            max_relative = 1e-10
        );
        assert!(
            ad1[i].f_c > ad1[4 - i].f_c,
            "record {i} remembers the maximum load"
        );
    }
}

#[test]
fn ad2_slides_freely_below_minus_f_l_on_unloading() {
    // AD's unloading branch holds loads down to −F_L − F_d0; below −F_L the AD2 limit is 0
    // (point G) and F_T ≡ 0, while AD1 keeps µ F_H(h) > 0.
    let p = silica();
    let h_u = h_loading(&p, 100e-9);
    let f_d0 = 2.0 * p.w / (p.a_f0 + h_u);
    let low = -p.f_l - 0.5 * f_d0;
    let x = triangle(0.2e-9, 2, 40);
    let recs = sequence(&[100e-9, low], &x);
    let contact = LateralContact {
        f_init: 0.0,
        records: &recs,
    };
    let ad2 = lateral_path(&p, Model::AD2, None, &contact).unwrap();
    assert!(ad2[1].held.h > 0.0 && ad2[1].held.h < h_u);
    assert_abs_diff_eq!(ad2[1].f_c, 0.0);
    assert!(ad2[1].force.iter().all(|f| f.abs() == 0.0));
    let ad1 = lateral_path(&p, Model::AD1, None, &contact).unwrap();
    let h = h_unloading(&p, 100e-9, low);
    assert_relative_eq!(
        ad1[1].f_c,
        p.mu * hertz_k(&p) * h.powf(1.5),
        max_relative = 1e-9
    );
    assert!(ad1[1].force.iter().any(|f| f.abs() > 0.5 * ad1[1].f_c));
    // AnD cannot hold it (its unloading is the loading curve).
    assert!(lateral_path(&p, Model::AND, None, &contact).is_err());
}

#[test]
fn lever_in_series_sets_the_stick_slope() {
    let p = silica();
    let x: Vec<f64> = (0..20).map(|i| 1e-13 * i as f64).collect();
    let kt = k_t(&p, h_loading(&p, 50e-9));
    for k_lat in [20.0, 300.0, 5000.0] {
        let r = single(&p, Model::AD1, Some(k_lat), 50e-9, &x);
        assert!(r.slipped.iter().all(|s| !s), "the ramp stays in stick");
        let slope = (r.force[19] - r.force[1]) / (x[19] - x[1]);
        assert_relative_eq!(
            slope,
            -kt * k_lat / (kt + k_lat),
            max_relative = 1e-9,
            epsilon = 0.0
        );
    }
}

#[test]
fn reference_overlaps_at_held_loads() {
    // docs/model.md §10 "Scale": h is 0.01–0.4 nm at 3–300 nN for the silica pair.
    let p = silica();
    for load in [3e-9, 30e-9, 300e-9] {
        let r = single(&p, Model::AD1, None, load, &[0.0]);
        assert_relative_eq!(r.held.h, h_loading(&p, load), max_relative = 1e-12);
        assert!(
            (0.01e-9..=0.4e-9).contains(&r.held.h),
            "{load:e} N: h = {:e} m",
            r.held.h
        );
    }
}

/// Which parameter the dual part is seeded on.
#[derive(Clone, Copy, Debug)]
enum Seed {
    GEff,
    Mu,
    FL,
    EStar,
    W,
    AF0,
    KLat,
    FInit,
}

/// Forces and slip flags of all records, parameter `seed` set to `v`.
fn seeded<T: adhfit::Real>(
    p: &Params<f64>,
    model: Model,
    recs: &[LateralRecord<'_>],
    seed: Seed,
    v: T,
    base: (f64, f64),
) -> (Vec<T>, Vec<bool>) {
    let mut q: Params<T> = p.map(T::from);
    let (mut k_lat, mut f_init) = (T::from(base.0), T::from(base.1));
    match seed {
        Seed::GEff => q.g_eff = v,
        Seed::Mu => q.mu = v,
        Seed::FL => q.f_l = v,
        Seed::EStar => q.e_star = v,
        Seed::W => q.w = v,
        Seed::AF0 => q.a_f0 = v,
        Seed::KLat => k_lat = v,
        Seed::FInit => f_init = v,
    }
    let contact = LateralContact {
        f_init,
        records: recs,
    };
    let out = lateral_path(&q, model, Some(k_lat), &contact).unwrap();
    let force = out.iter().flat_map(|r| r.force.clone()).collect();
    let slipped = out.iter().flat_map(|r| r.slipped.clone()).collect();
    (force, slipped)
}

#[test]
fn dual_derivatives_equal_central_differences() {
    let p = silica();
    // Samples off the reversal grid, so that no sample sits on a stick/slip kink; each record
    // shifted a little, so that no record returns in stick to the position where the previous
    // one was clipped (there the trial force equals the limit identically: a tie that rounding
    // breaks either way, with the same derivative on both sides).
    let xs: Vec<Vec<f64>> = (0..5)
        .map(|i| {
            let shift = 3.7e-13 + 1.3e-12 * i as f64;
            triangle(0.3e-9, 2, 36).iter().map(|x| x + shift).collect()
        })
        .collect();
    let (k_lat, f_init) = (200.0, 2.3e-9);
    let fresh = [LateralRecord {
        load: 40e-9,
        x: &xs[0],
    }];
    let loads = [20e-9, 50e-9, 100e-9, 50e-9, 20e-9];
    let within: Vec<LateralRecord<'_>> = loads
        .iter()
        .zip(&xs)
        .map(|(&load, x)| LateralRecord { load, x })
        .collect();
    let seeds = [
        (Seed::GEff, p.g_eff),
        (Seed::Mu, p.mu),
        (Seed::FL, p.f_l),
        (Seed::EStar, p.e_star),
        (Seed::W, p.w),
        (Seed::AF0, p.a_f0),
        (Seed::KLat, k_lat),
        (Seed::FInit, f_init),
    ];
    for model in [Model::AND, Model::AD1, Model::AD2] {
        for recs in [&fresh[..], &within[..]] {
            for &(seed, v0) in &seeds {
                let (d, flags) =
                    seeded(&p, model, recs, seed, Dual64::new(v0, 1.0), (k_lat, f_init));
                let step = 1e-6 * v0;
                let (plus, fp) = seeded(&p, model, recs, seed, v0 + step, (k_lat, f_init));
                let (minus, fm) = seeded(&p, model, recs, seed, v0 - step, (k_lat, f_init));
                let moved: Vec<usize> = (0..flags.len())
                    .filter(|&j| fp[j] != flags[j] || fm[j] != flags[j])
                    .collect();
                assert!(
                    moved.is_empty(),
                    "{model} {seed:?}: kinks moved at {moved:?} of {}",
                    flags.len()
                );
                // Elasticities v0 ∂F/∂v [N], compared against the column's largest.
                let fd: Vec<f64> = plus
                    .iter()
                    .zip(&minus)
                    .map(|(a, b)| (a - b) / (2.0 * step) * v0)
                    .collect();
                let scale = fd.iter().fold(0.0f64, |m, f| m.max(f.abs()));
                for (j, (dj, fj)) in d.iter().zip(&fd).enumerate() {
                    let dual = dj.eps * v0;
                    assert!(
                        (dual - fj).abs() <= 1e-6 * (fj.abs() + 1e-3 * scale),
                        "{model} {seed:?} sample {j}: dual {dual:e} fd {fj:e} (scale {scale:e})"
                    );
                    assert_relative_eq!(
                        dj.re(),
                        (plus[j] + minus[j]) / 2.0,
                        max_relative = 1e-6,
                        epsilon = 1e-6 * scale.max(1e-30)
                    );
                }
            }
        }
    }
}

#[test]
fn bad_input_is_refused_not_panicked() {
    let p = silica();
    let x = [0.0, 1e-10];
    let run = |loads: &[f64], model: Model, k_lat: Option<f64>| {
        let recs = sequence(loads, &x);
        let contact = LateralContact {
            f_init: 0.0,
            records: &recs,
        };
        lateral_path(&p, model, k_lat, &contact).map(|_| ())
    };
    assert!(run(&[-p.f_l], Model::AD1, None).is_err());
    assert!(run(&[-2.0 * p.f_l], Model::AD2, None).is_err());
    assert!(run(&[f64::NAN], Model::AD1, None).is_err());
    assert!(run(&[50e-9, -1e-3], Model::AD1, None).is_err());
    assert!(run(&[50e-9, -p.f_l - 1e-12], Model::AND, None).is_err());
    assert!(run(&[50e-9], Model::AD1, Some(-1.0)).is_err());
    assert!(run(&[50e-9], Model::AD1, Some(f64::NAN)).is_err());
    let mut bad = p;
    bad.e_star = 0.0;
    let recs = sequence(&[50e-9], &x);
    let contact = LateralContact {
        f_init: 0.0,
        records: &recs,
    };
    let e = lateral_path(&bad, Model::AD1, None, &contact).unwrap_err();
    assert!(e.to_string().contains("e_star"), "{e}");
    // An empty contact has no records and no forces.
    let none = LateralContact {
        f_init: 0.0,
        records: &[],
    };
    assert!(lateral_path(&p, Model::AD1, None, &none)
        .unwrap()
        .is_empty());
}
