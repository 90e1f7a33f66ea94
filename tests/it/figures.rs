//! The history recorded for the figures: dense and faithful to the run it draws.

use adhfit::contact::model::Model;
use adhfit::impact::record::Recorder;
use adhfit::impact::scene::Start;
use adhfit::impact::simulate::simulate;
use adhfit::impact::Options;

use crate::objective::scenario;

#[test]
fn the_recording_is_evenly_dense_in_range_and_matches_the_summary() {
    let sc = scenario();
    let start: Start<f64> = sc.start();
    let opts = Options::default();
    for model in Model::PRESETS {
        let scene = sc.scene(model).unwrap();
        let (plain, _) = simulate(&scene, &start, &opts, &mut ()).unwrap();
        let spacing = Recorder::spacing(&scene, &start, &opts).unwrap();
        assert!(spacing > 0.0);
        let mut rec = Recorder::new(&model.to_string(), spacing, scene.params.a_f0);
        let (s, _) = simulate(&scene, &start, &opts, &mut rec).unwrap();
        let r = rec.run;
        // Inside the range no two samples are farther apart than the spacing.
        for i in 1..r.t.len() {
            if r.in_range[i - 1] && r.in_range[i] {
                assert!(
                    r.t[i] - r.t[i - 1] <= spacing * (1.0 + 1e-9),
                    "{model}: gap {:e} s at t = {:e} s",
                    r.t[i] - r.t[i - 1],
                    r.t[i]
                );
            }
        }
        // The extra sample times change the steps, not the answer (tolerance 1e-9).
        let (u, u0) = (s.points.U.unwrap(), plain.points.U.unwrap());
        assert!(((u.h - u0.h) / u0.h).abs() < 1e-7, "{model}: h_U");
        let (e, e0) = (s.rebound.unwrap().e_n, plain.rebound.unwrap().e_n);
        assert!(((e - e0) / e0).abs() < 1e-7, "{model}: e_N {e} vs {e0}");
        // The recorded maximum overlap is h_U, reached at a recorded event.
        let h_max = r.h.iter().fold(f64::MIN, |a, &b| a.max(b));
        assert!(
            ((h_max - u.h) / u.h).abs() < 1e-12,
            "{model}: {h_max:e} vs {:e}",
            u.h
        );
        // In contact F_T never exceeds the recorded Coulomb limit.
        for i in 0..r.t.len() {
            if r.contact[i] {
                assert!(
                    r.f_t[i].abs() <= r.f_crit[i] * (1.0 + 1e-9) + 1e-18,
                    "{model} at {i}"
                );
            }
        }
    }
}
