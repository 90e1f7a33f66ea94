//! The impact simulator: what is simulated (scene, start), where it is (state, mode), how it
//! moves (dynamics, step methods), what happens on the way (events), the one integrator shared
//! by simulation and calibration, its observers (summary, trace, record, event times), and the
//! two studies built on it (a plain simulation, the critical sticking velocity).

pub mod critical;
pub mod dynamics;
pub mod event;
pub mod integrator;
pub mod method;
pub mod record;
pub mod scene;
pub mod simulate;
pub mod state;
pub mod summary;
pub mod times;
pub mod trace;
