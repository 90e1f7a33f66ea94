//! Work–precision measurements behind `adhfit bench`: the measuring ([`measure`]), the impact
//! ladder and timing tools (`workprecision`), the report with its CSV and markdown renderings
//! (`report`) and its figure (`plot`).

pub mod plot;
pub mod report;
pub mod run;
pub mod workprecision;

pub use plot::work_precision_figure;
pub use report::{Report, Targets};
pub use run::{measure, BenchOptions};
