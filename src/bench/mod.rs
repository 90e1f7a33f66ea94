//! Work–precision measurements behind `adhfit bench`: the measuring ([`measure`]), the impact
//! ladder and timing tools (`workprecision`), the Hertz fits of the real curves (`hertz`), the
//! QI map (`map`), the side-by-side comparison with nanite (`peers`), the targets and their verdicts (`target`), the report with its CSV and
//! markdown renderings (`report`), its figure (`plot`) and the scratch directory the inputs
//! are read from (`scratch`).

mod hertz;
mod map;
mod peers;
mod plot;
mod report;
mod run;
mod scratch;
mod target;
mod workprecision;

pub(crate) use peers::PeerOptions;
pub(crate) use plot::work_precision_figure;
pub(crate) use report::Scope;
pub(crate) use run::{measure, BenchOptions};
