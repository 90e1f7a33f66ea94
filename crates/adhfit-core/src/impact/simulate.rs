//! Plain simulation: one impact with `f64`, summarised.

use crate::error::Result;
use crate::impact::scene::{Scene, Start};
use crate::impact::summary::{Summary, SummaryRecorder};
use crate::impact::{integrate, Observer, Options, Outcome};
use std::time::Instant;

/// Simulates one impact and summarises it; `obs` also sees the motion (e.g. a trace writer;
/// pass `&mut ()` for none).
pub fn simulate<O: Observer<f64>>(
    scene: &Scene<f64>,
    start: &Start<f64>,
    opts: &Options,
    obs: &mut O,
) -> Result<(Summary, Outcome<f64>)> {
    let clock = Instant::now();
    let mut both = (SummaryRecorder::default(), obs);
    let out = integrate(scene, start, opts, &mut both)?;
    let wall = clock.elapsed().as_secs_f64();
    let y0 = scene.initial_state(start);
    let summary = both.0.finish(scene, start, &y0, &out, wall);
    Ok((summary, out))
}
