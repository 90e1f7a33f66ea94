//! Files: scenario and experiment TOML, and staged (atomic) outputs.

pub mod experiment;
pub mod scenario;
pub mod staged;
