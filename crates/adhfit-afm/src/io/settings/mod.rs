//! The TOML inputs: scenario files ([`scenario`]), probe–sample files ([`probe`]) and
//! experiment files ([`experiment`], whose lateral entries name a lateral record's sign).

pub(super) mod experiment;
pub(super) mod probe;
pub(super) mod scenario;
pub(super) mod tip;
