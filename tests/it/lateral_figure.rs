//! The figure of a lateral fit (`adhfit::plot::lateral_figure`): friction loops of the
//! quasi-static lateral path (docs/model.md §10) with noise, their plateaus and stick slopes, and
//! the friction–load panel; written atomically, decimated, refused under a name other than *.svg.

use std::path::Path;

use adhfit::afm::{loop_height, triangle};
use adhfit::contact::{lateral_path, Branch, LateralContact, LateralRecord, Model, Params};
use adhfit::plot::{lateral_figure, FrictionLoad, FrictionPoint, LateralLoop};

/// Half the loop's height [N].
fn half_loop_height(force: &[f64]) -> f64 {
    loop_height(force).1
}
use approx::assert_relative_eq;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

/// Lateral force noise σ [N] and the instrument's offset [N] of the synthetic records.
const NOISE: f64 = 0.2e-9;
const OFFSET: f64 = 1.5e-9;

/// The records of one contact: base positions, the model's force, noisy data, F_c, k_eff and
/// the branch of each.
struct Records {
    x: Vec<f64>,
    loads: Vec<f64>,
    fitted: Vec<Vec<f64>>,
    measured: Vec<Vec<f64>>,
    f_c: Vec<f64>,
    k_eff: Vec<f64>,
    branch: Vec<&'static str>,
}

/// Loads 20, 100 then 50 nN in one contact of the reference pair (AD2), so the last record is
/// held on the unloading branch; 5 cycles of ±1 nm, 400 samples each (2001 per record).
fn records() -> Records {
    let p = Params::reference_case();
    let x = triangle(1e-9, 5, 400);
    let loads = vec![20e-9, 100e-9, 50e-9];
    let recs: Vec<LateralRecord<'_>> = (loads.iter())
        .map(|&load| LateralRecord { load, x: &x })
        .collect();
    let contact = LateralContact {
        f_init: 0.0,
        records: &recs,
    };
    let path = lateral_path(&p, Model::AD2, None, &contact).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let normal = Normal::new(0.0, NOISE).unwrap();
    let fitted: Vec<Vec<f64>> = (path.iter())
        .map(|r| r.force.iter().map(|f| f + OFFSET).collect())
        .collect();
    let measured = (fitted.iter())
        .map(|f| f.iter().map(|f| f + normal.sample(&mut rng)).collect())
        .collect();
    Records {
        loads,
        fitted,
        measured,
        f_c: path.iter().map(|r| r.f_c).collect(),
        k_eff: path.iter().map(|r| r.k_eff).collect(),
        branch: (path.iter())
            .map(|r| match r.held.branch {
                Branch::Unloading { .. } => "unloading",
                _ => "loading",
            })
            .collect(),
        x,
    }
}

impl Records {
    fn loops(&self) -> Vec<LateralLoop<'_>> {
        (0..self.loads.len())
            .map(|k| LateralLoop {
                title: format!("synthetic · contact 1 · record {}", k + 1),
                load: self.loads[k],
                x: &self.x,
                measured: &self.measured[k],
                fitted: &self.fitted[k],
                f_c: self.f_c[k],
                k_eff: self.k_eff[k],
                offset: OFFSET,
                branch: self.branch[k],
            })
            .collect()
    }

    fn points(&self) -> Vec<FrictionPoint> {
        (0..self.loads.len())
            .map(|k| FrictionPoint {
                load: self.loads[k],
                measured: half_loop_height(&self.measured[k]),
                fitted: self.f_c[k],
                branch: self.branch[k],
            })
            .collect()
    }
}

/// The AD2 line F_c = µ max(0, F_N + F_L) (docs/model.md §10) from −F_L to 110 nN.
fn friction_line(p: &Params<f64>) -> Vec<(f64, f64)> {
    (0..=40)
        .map(|i| {
            let load = -p.f_l + (110e-9 + p.f_l) * f64::from(i) / 40.0;
            (load, p.mu * (load + p.f_l).max(0.0))
        })
        .collect()
}

/// The names in `dir`.
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn loops_and_the_friction_line_are_drawn_decimated_into_one_svg() {
    let p = Params::reference_case();
    let r = records();
    assert_eq!(r.branch, ["loading", "loading", "unloading"]);
    assert_eq!(r.x.len(), 2001);
    for k in 0..3 {
        // AD2 on either branch: F_c = µ (F_N + F_L) (docs/model.md §10).
        assert_relative_eq!(r.f_c[k], p.mu * (r.loads[k] + p.f_l), max_relative = 1e-12);
        // The model's loop sits on its plateaus offset ± F_c: half its height is F_c (to
        // rounding), and the noisy data's reads high by about 1.2σ (quantiles of the plateau
        // noise), within 2σ.
        let model: Vec<f64> = r.fitted[k].iter().map(|f| f - OFFSET).collect();
        assert_relative_eq!(half_loop_height(&model), r.f_c[k], max_relative = 1e-9);
        let excess = half_loop_height(&r.measured[k]) - r.f_c[k];
        assert!(
            excess > 0.0 && excess < 2.0 * NOISE,
            "record {k}: {excess:e} N"
        );
    }
    let line = friction_line(&p);
    let points = r.points();
    let friction = FrictionLoad {
        points: &points,
        line: &line,
        label: "µ (F_N + F_L), µ = 0.30, F_L = 5 nN".into(),
    };
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("lateral.svg");
    lateral_figure(&r.loops(), &friction, &out).unwrap();
    // Only the figure: the temporary file was renamed.
    assert_eq!(names(dir.path()), ["lateral.svg"]);
    let svg = std::fs::read_to_string(&out).unwrap();
    let doc = roxmltree::Document::parse(&svg).expect("well-formed XML");
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    for s in [
        "F_c = ",
        "stick slope k_eff",
        "normal load",
        "base position x [nm]",
        "lateral force [nN]",
        "F_N = 50.0 nN (unloading)",
        "record 3",
        "µ (F_N + F_L)",
    ] {
        assert!(svg.contains(s), "no {s:?} in the figure");
    }
    // 3 × 2001 noisy points and their model: decimated in the panels' pixels.
    assert!(svg.len() < 400_000, "{} bytes", svg.len());
}

#[test]
fn bad_names_and_bad_loops_are_refused_and_leave_no_file() {
    let r = records();
    let points = r.points();
    let friction = FrictionLoad {
        points: &points,
        line: &[],
        label: String::new(),
    };
    let dir = tempfile::tempdir().unwrap();
    // Not *.svg.
    let png = dir.path().join("lateral.png");
    let e = lateral_figure(&r.loops(), &friction, &png).unwrap_err();
    assert!(e.to_string().contains("lateral.png"), "{e}");
    assert!(e.to_string().contains(".svg"), "{e}");
    assert!(names(dir.path()).is_empty());
    // A loop whose data are shorter than its positions: named by its title; the file that was
    // there is left as it was.
    let out = dir.path().join("lateral.svg");
    std::fs::write(&out, "old").unwrap();
    let mut loops = r.loops();
    loops[1].measured = &r.measured[1][..100];
    let e = lateral_figure(&loops, &friction, &out).unwrap_err();
    assert!(e.to_string().contains("record 2"), "{e}");
    // k_eff ≤ 0 is refused too.
    let mut loops = r.loops();
    loops[0].k_eff = 0.0;
    let e = lateral_figure(&loops, &friction, &out).unwrap_err();
    assert!(e.to_string().contains("k_eff"), "{e}");
    // No loops at all.
    assert!(lateral_figure(&[], &friction, &out).is_err());
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "old");
    assert_eq!(names(dir.path()), ["lateral.svg"]);
    // A failure after drawing (the destination is a directory, the rename fails): the
    // temporary file goes, the directory stays as it was.
    let busy = dir.path().join("busy.svg");
    std::fs::create_dir(&busy).unwrap();
    std::fs::write(busy.join("keep.txt"), "x").unwrap();
    assert!(lateral_figure(&r.loops(), &friction, &busy).is_err());
    assert_eq!(names(dir.path()), ["busy.svg", "lateral.svg"]);
    assert_eq!(names(&busy), ["keep.txt"]);
}
