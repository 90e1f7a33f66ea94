//! # adhfit
//!
//! Simulation and, built on the same code, calibration of the adhesive–dissipative contact
//! model of microparticles: DMT adhesion, Hertz elasticity, adhesion hysteresis and Mindlin-type
//! stick/slip friction, as implemented and documented in `docs/model.md` (Jasevičius et al.
//! 2014; equation numbers are the paper's, "docs/model.md §N" cites a section of it).
//!
//! ## Model and conventions
//! - Overlap `h = R − z` (> 0 in contact); the normal force `F_N` is positive when repulsive.
//! - Normal laws ([`contact::normal`]): Hertz (eq. 4), approach attraction (eq. 1), loading
//!   (eq. 3), AD unloading with the hysteresis force (eqs. 7–8), detachment (eq. 9).
//! - Tangential laws ([`contact::tangential`]): stiffness `k_T = 8 G_eff sqrt(R h)` (eq. 13),
//!   incremental stick, Coulomb limit `µ F_eff` with `F_eff` per [`contact::FrictionLimit`]
//!   (eqs. 16–18). `F_T` acts on the particle along +x; the contact point moves at
//!   `v_c = ẋ − ωR`; the torque is `−R F_T`.
//! - Units are SI everywhere in the API.
//!
//! Every law and the [integrator](impact::integrate) are generic over [`Real`]: `f64` or a
//! `num-dual` dual number. Branches are taken on real parts, and events are located on the
//! step map with their times lifted to the dual type, so dual parts are exact derivatives of the
//! computed solution.
//!
//! ## Layout
//! This crate is the facade: its modules are those of the crates below, which carry the
//! layering (each depends only on those listed before it, so an upward import does not
//! compile; `docs/dev/architecture.md`):
//! - [`contact`]: parameters, which laws are active, the laws and the quasi-static AFM path.
//! - [`impact`]: scene, state, dynamics, step methods, events, [`impact::locate`] and
//!   [`impact::control`], the [`impact::Stepper`] and [`impact::integrate`] loop, one observer
//!   per file, [`impact::simulate()`], [`impact::critical_velocity`].
//! - [`afm`]: the force-curve type, its data features, synthetic curves.
//! - [`io`]: the curve-format registry ([`io::read_curves`]) and one reader per format, units,
//!   scenario and experiment TOML, staged outputs.
//! - [`fit`]: quantities, [`fit::experiment`] (one file per kind behind a dispatcher), the
//!   objective, the solver and strategy, the report, and [`fit::FitPlan`] (files + settings →
//!   a fit) for every front end.
//! - [`plot`], [`table`]: figures and the simulate table.
//!
//! The command-line tool (with the work–precision bench) and the Python bindings are front
//! ends over this facade.
//!
//! ## Simulate
//! ```
//! # std::env::set_current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/../..")).unwrap(); // the shipped data
//! use adhfit::{contact::Model, impact::{simulate, Options}, io::scenario::Scenario};
//!
//! let sc = Scenario::load("data/scenarios/paper_silica.toml".as_ref())?;
//! let scene = sc.scene(Model::AD1)?;
//! let (summary, _) = simulate(&scene, &sc.start(), &Options::default(), &mut ())?;
//! let u = summary.points.U.unwrap();
//! assert!((u.h - 1.3165e-9).abs() < 1e-12); // maximum overlap [m]
//! # Ok::<(), adhfit::Error>(())
//! ```
//!
//! ## Gradient
//! ```
//! # std::env::set_current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/../..")).unwrap(); // the shipped data
//! use adhfit::{contact::Model, impact::{integrate, Options}, io::scenario::Scenario};
//! use adhfit::impact::scene::{lift_start, Scene};
//! use num_dual::Dual64;
//!
//! let sc = Scenario::load("data/scenarios/paper_silica.toml".as_ref())?;
//! let s = sc.scene(Model::AD2)?;
//! let mut params = s.params.map(Dual64::from);
//! params.w = Dual64::new(s.params.w, 1.0); // d/dW
//! let scene = Scene { params, model: s.model, geometry: s.geometry, z0: s.z0 };
//! let out = integrate(&scene, &lift_start(&sc.start()), &Options::default(), &mut ())?;
//! let v = -out.y[adhfit::impact::VN]; // rebound normal velocity
//! // v = sqrt(v0² − 2W/m), so dv/dW = −1/(m v):
//! let exact = -1.0 / (s.params.m_eff * v.re);
//! assert!(((v.eps - exact) / exact).abs() < 1e-6);
//! # Ok::<(), adhfit::Error>(())
//! ```
//!
//! ## Fit
//! ```
//! # std::env::set_current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/../..")).unwrap(); // the shipped data
//! use adhfit::fit::{fit, Experiment, FitOptions, Free, Objective, Quantity};
//! use adhfit::{contact::Model, io::read_curve, io::scenario::Scenario};
//!
//! let sc = Scenario::load("data/scenarios/paper_silica.toml".as_ref())?;
//! let curve = read_curve("data/curves/silica_2uN.csv".as_ref())?;
//! let free = vec![Free { quantity: Quantity::EStar, bounds: None }];
//! let obj = Objective::from_scenario(&sc, Model::AD2, free, vec![Experiment::force_curve(curve)])?;
//! let report = fit(&obj, &FitOptions::default())?;
//! let (name, e_star) = &report.parameters[0];
//! assert_eq!(name, "E_star");
//! // The curve was made with E* = 38.616 GPa (data/curves/README.md).
//! assert!((e_star.value - 38.616e9).abs() < 3.0 * e_star.std_error.unwrap());
//! # Ok::<(), adhfit::Error>(())
//! ```
#![deny(clippy::float_cmp)]
// Units are written in brackets ([N], [m]); they are not links.
#![allow(rustdoc::broken_intra_doc_links)]

pub use adhfit_afm::afm;
pub use adhfit_core::{contact, error, real, si};
pub use adhfit_fit as fit;
pub use adhfit_plot as plot;
pub use adhfit_plot::table;

pub use adhfit_core::{Error, Real, Result};

/// The impact simulator ([`adhfit_core::impact`]). `scene` and `state` keep the paths the
/// documentation used before the faces (`adhfit::impact::scene::Scene`).
pub mod impact {
    pub use adhfit_core::impact::*;

    /// Scene and start: the same items as [`super::impact`]'s.
    pub mod scene {
        pub use adhfit_core::impact::{lift_start, lift_start_at_edge, Geometry, Scene, Start};
    }

    /// The state vector's index constants and the mode: the same items as [`super::impact`]'s.
    pub mod state {
        pub use adhfit_core::impact::{Mode, Stick, Vector, H, OM, VN, VX, X};
    }
}

/// Files ([`adhfit_afm::io`]). `scenario` keeps the path the documentation used before the
/// faces (`adhfit::io::scenario::Scenario`).
pub mod io {
    pub use adhfit_afm::io::*;

    /// The scenario TOML: the same items as [`super::io`]'s.
    pub mod scenario {
        pub use adhfit_afm::io::{
            Body, Contact, Impact, ImpactScene, Integration, IntegrationMethod, Scenario, Target,
            TargetKind,
        };
    }
}
