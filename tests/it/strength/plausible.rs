//! Tests aimed at small plausible bugs that no other test caught (issue 11): each was shown to
//! fail with the bug put in by hand (see the commit messages).

use crate::common::{oblique, reference, run, start};
use adhfit::contact::Model;
use adhfit::impact::{Method, Options};

/// AnD with µ = 0 is conservative (docs/model.md §8): the energy balance error of velocity Verlet
/// is the method's global error, second order, so halving dt must divide it by at least about 4.
/// Measured at the rebound it falls faster (×6.7, then ×30 at these steps): Verlet is
/// time-symmetric and so is this trajectory, and the in- and outbound errors cancel beyond
/// second order; the test therefore asks for "at least second order", which an O(dt) defect
/// (e.g. an unsymmetric half step, or an event handled without restarting the step) fails.
#[test]
fn verlet_energy_error_is_second_order_in_the_step() {
    let mut p = reference();
    p.mu = 0.0;
    let scene = oblique(p, Model::AND);
    let s0 = start(&p, 1.0, 1.0);
    let errs: Vec<f64> = [4e-11, 2e-11, 1e-11]
        .iter()
        .map(|&dt| {
            let s = run(&scene, &s0, &Options::new(Method::Verlet { dt }));
            (s.energy.balance_error / s.energy.initial).abs()
        })
        .collect();
    eprintln!("relative energy errors {errs:?}");
    for w in errs.windows(2) {
        let ratio = w[0] / w[1];
        assert!(ratio > 3.0, "ratio {ratio} ({errs:?})");
    }
    // And it is small: (dt / T_contact)² ~ 1e-4 at the coarsest step.
    assert!(errs[0] < 1e-3, "{errs:?}");
}
