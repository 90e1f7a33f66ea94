//! # adhfit-core
//!
//! The adhesive–dissipative contact model of microparticles and the impact integrator
//! (Jasevičius et al. 2014; `docs/model.md`): [`contact`] holds the parameters and the laws
//! (Hertz, DMT-type adhesion, adhesion hysteresis, Mindlin-type stick/slip) and the
//! quasi-static AFM path, [`impact`] the event-located integrator of an impact with its
//! observers, [`dem`] the same law for an external fixed-step integrator (a DEM engine).
//! Every law and the integrator are generic over [`Real`]: `f64`, or with the
//! feature `dual` a num-dual dual number, so the same code gives values and exact derivatives.
//!
//! The crate is the bottom floor of adhfit: it depends on no I/O, optimisation or figure crate,
//! and without `dual` only on MIT/BSD-style crates (num-traits, serde, thiserror), so a GPL-2
//! DEM plugin may link it. [`si`] formats numbers for the tables and figures above it.
#![deny(clippy::float_cmp)]
// Units are written in brackets ([N], [m]); they are not links.
#![allow(rustdoc::broken_intra_doc_links)]

pub mod contact;
pub mod dem;
pub mod error;
pub mod impact;
pub mod real;
pub mod si;

pub use error::{Error, Result};
pub use real::Real;
