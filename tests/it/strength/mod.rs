//! Tests added for issue 11 ("test strength"): independent generators and integrators written
//! from the equations alone, Monte Carlo checks of the standard errors, and tests that catch
//! small plausible bugs no other test caught.

mod history;
mod independent;
mod monte_carlo;
mod plausible;
mod spring;
mod tangential;
mod turning;
