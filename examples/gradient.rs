//! Exact derivatives of the rebound with respect to the contact parameters, by running the same
//! integrator with dual numbers, checked against a central finite difference.
//!
//! `cargo run --release --example gradient`

use adhfit::contact::Model;
use adhfit::impact::{integrate, lift_start, Options, Scene, VN};
use adhfit::io::Scenario;
use num_dual::{Dual64, DualStruct};

fn main() -> Result<(), adhfit::Error> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/data/scenarios/paper_silica.toml"
    );
    let sc = Scenario::load(path.as_ref())?;
    let scene = sc.scene(Model::AD2)?;
    let opts = Options::default();
    // Rebound normal velocity as a function of the hysteresis energy W.
    let v_out = |w: Dual64| -> Result<Dual64, adhfit::Error> {
        let mut params = scene.params.map(Dual64::from);
        params.w = w;
        let s = Scene {
            params,
            model: scene.model,
            geometry: scene.geometry,
            z0: scene.z0,
        };
        let out = integrate(&s, &lift_start(&sc.start()), &opts, &mut ())?;
        Ok(-out.y[VN])
    };
    let w = scene.params.w;
    let d = v_out(Dual64::new(w, 1.0))?;
    let step = 1e-4 * w;
    let fd =
        (v_out(Dual64::from(w + step))?.re() - v_out(Dual64::from(w - step))?.re()) / (2.0 * step);
    // Closed form: v = sqrt(v0² − 2W/m), dv/dW = −1/(m v).
    let exact = -1.0 / (scene.params.m_eff * d.re());
    println!("v_n out = {:.9} m/s", d.re());
    println!(
        "dv/dW   dual {:.9e}  finite difference {fd:.9e}  closed form {exact:.9e}",
        d.eps
    );
    Ok(())
}
