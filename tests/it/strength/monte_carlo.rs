//! Standard errors against the spread they claim: many seeded noisy short curves (made by the
//! independent generator), each fitted with two free parameters; the z-scores
//! (estimate − truth) / std_error must have mean 0 and standard deviation 1 within the sampling
//! bands for that many draws.

use super::independent::{curve, experiment, Law};
use adhfit::contact::Model;
use adhfit::fit::{fit, FitOptions, Objective, Quantity};

#[test]
fn z_scores_of_the_estimates_have_unit_spread() {
    let sc = crate::objective::scenario();
    let p = sc.scene(Model::AD2).unwrap().params;
    let law = Law::of(&p, Model::AD2.normal);
    let qs = [Quantity::FL, Quantity::EStar];
    let noise = 5e-9;
    let n = 200;
    let mut z: Vec<Vec<f64>> = vec![Vec::new(); qs.len()];
    for seed in 0..n {
        // 60 points per segment, σ = 5 nN, known to the fit; offsets 0.4 nm and 1 nN.
        let c = curve(&law, 1e-6, 60, noise, 1000 + seed, 0.4e-9, 1e-9);
        let obj = Objective::from_scenario(
            &sc,
            Model::AD2,
            crate::objective::free(&qs),
            vec![experiment(c, Some(noise), false)],
        )
        .unwrap();
        let r = fit(&obj, &FitOptions::default()).unwrap();
        assert!(r.converged, "seed {seed}: {}", r.reason);
        for (k, &q) in qs.iter().enumerate() {
            let e = &r.parameters.iter().find(|(n, _)| n == q.name()).unwrap().1;
            let truth = obj.set.value_of(&p, q);
            z[k].push((e.value - truth) / e.std_error.unwrap());
        }
    }
    let nf = n as f64;
    for (k, q) in qs.iter().enumerate() {
        let mean = z[k].iter().sum::<f64>() / nf;
        let sd = (z[k].iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (nf - 1.0)).sqrt();
        eprintln!("{q}: z mean {mean:.3}, sd {sd:.3}");
        // For n draws the sample mean has sd 1/sqrt(n) = 0.071 and the sample sd has sd about
        // 1/sqrt(2n) = 0.05: bands of 4 of those (the nonlinearity of a fit adds a little).
        assert!(mean.abs() < 4.0 / nf.sqrt(), "{q}: z mean {mean}");
        assert!((sd - 1.0).abs() < 4.0 / (2.0 * nf).sqrt(), "{q}: z sd {sd}");
    }
}
