use adhfit::integrator::Options;
use adhfit::method::Method;
use adhfit::model::Model;
use adhfit::params::{effective_modulus, Params};
use adhfit::scene::{Geometry, Scene, Start};
fn main() {
    let r: f64 = 0.6e-6;
    let m = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3) * 2201.0;
    let p = Params { r_eff: r, m_eff: m, inertia: 0.4*m*r*r, lever: r, e_star: effective_modulus(75e9,0.17,75e9,0.17), g_eff: 5.838e9, mu: 0.3, a_f0: 0.336e-9, f_l: 5e-9, w: 0.5e-15 };
    for model in Model::PRESETS {
        let scene = Scene { params: p, model, geometry: Geometry::ObliquePlane, z0: r };
        let start = Start { gap: p.a_f0, v_n: 1.0, v_t: 1.0, omega: 0.0 };
        for method in [Method::Dopri5 { tol: 1e-9 }, Method::Dopri5 { tol: 1e-12 }, Method::Verlet { dt: 1e-12 }] {
            let (s, _) = adhfit::simulate::simulate(&scene, &start, &Options::new(method), &mut ()).unwrap();
            println!("{}", serde_json::to_string(&s).unwrap());
        }
    }
}
