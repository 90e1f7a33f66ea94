//! The AFM turning point: the retract starts right after the row of the largest overlap, and
//! the unloading law uses that row's overlap as h_U. A coarse curve from the independent
//! generator (turning point at a known row) makes a turning point taken one sample late visible.

use super::independent::{curve, experiment, Law};
use adhfit::contact::{Model, NormalModel};
use adhfit::fit::{Objective, Quantity};

/// 40 points per segment: the approach ends at row 39 with h = h_U exactly, the retract starts
/// at row 40 one step (≈ 0.11 nm) lower. Written without a segment column, the reader must split
/// after row 39; the objective's model values at the truth must equal the generator's point by
/// point (1e-12 of the largest |F|), so the pull-off is F_L + 2W/(a_F0 + h_U) with h_U from row
/// 39. Taking the next row as h_U changes F_d0 by ~10 % and the unloading forces by far more
/// than the tolerance; splitting a row late moves the maximum into the retract.
#[test]
fn turning_point_is_the_row_of_the_largest_overlap() {
    let sc = crate::objective::scenario();
    let p = sc.scene(Model::AD2).unwrap().params;
    let law = Law::of(&p, NormalModel::AD);
    let n = 40;
    let c = curve(&law, 1e-6, n, 0.0, 0, 0.0, 0.0);
    let h_u = law.overlap_at(1e-6);
    assert_eq!(c.retract_start, n);
    assert!((c.h[n - 1] - h_u).abs() <= 1e-15 * h_u && c.h[n] < c.h[n - 1]);
    // Through the CSV reader, no segment column: the split comes from the maximum.
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("c.csv");
    let mut text = String::from("h_nm,force_nN\n");
    for (h, f) in c.h.iter().zip(&c.force) {
        text += &format!("{:e},{:e}\n", h * 1e9, f * 1e9);
    }
    std::fs::write(&file, text).unwrap();
    let read = adhfit::io::read_curve(&file).unwrap();
    assert_eq!(read.retract_start, n, "retract split of the read curve");
    // The objective at the truth (contact offset 0: range edge e = −a_F0; force offset 0).
    let obj = Objective::from_scenario(
        &sc,
        Model::AD2,
        crate::objective::free(&[Quantity::AF0, Quantity::FL, Quantity::W, Quantity::EStar]),
        vec![experiment(read, Some(1e-9), false)],
    )
    .unwrap();
    let scales = obj.nuisance_scales(0);
    assert_eq!(scales.len(), 2, "contact and force offsets only");
    let mut u = obj.coordinates(&p);
    u.extend([-p.a_f0 / scales[0], 0.0]);
    let v = obj.model_values(&u).unwrap().remove(0);
    let scale = c.force.iter().fold(0.0f64, |m, f| m.max(f.abs()));
    for (i, (a, b)) in v.iter().zip(&c.force).enumerate() {
        assert!(
            (a - b).abs() <= 1e-12 * scale,
            "row {i}, h = {:e}: library {a:e}, generator {b:e}",
            c.h[i]
        );
    }
    // The pull-off (the retract minimum) equals the generator's, bounded by F_A at h_U of row 39.
    let f_pull = v[n..].iter().fold(f64::MAX, |m, &f| m.min(f));
    let gen_pull = c.force[n..].iter().fold(f64::MAX, |m, &f| m.min(f));
    // Equal up to the CSV round trip of h (a few ulps): 1e-12 relative.
    assert!(
        (f_pull - gen_pull).abs() <= 1e-12 * gen_pull.abs(),
        "{f_pull:e} vs {gen_pull:e}"
    );
    let f_a = p.f_l + 2.0 * p.w / (p.a_f0 + c.h[n - 1]);
    assert!(
        gen_pull >= -f_a * (1.0 + 1e-12),
        "pull-off {gen_pull:e} past −F_A {f_a:e}"
    );
}
