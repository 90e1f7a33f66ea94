//! The HTML report of a batch or a fit (`--report DIR`, Python's `MapResult.report`): one
//! self-contained file, `DIR/index.html`, with its scripts, styles and data inside, that opens
//! from disk in any current browser without a server or a network. What it shows is a
//! [`Page`] (`page.rs`, with the map's grid `grid.rs` and the colours `colours.rs`); the
//! curves are drawn from their [`CurveSketch`]es (`sketch.rs`), taken by the batch on the
//! thread that fitted each curve ([`Sketcher`]) and packed into one string (`encode.rs`);
//! the run's settings are listed by `settings.rs`; `html.rs` puts the page together from the assets (`assets/`: the HTML skeleton, the CSS and
//! the scripts, plain JavaScript) and writes it.

mod colours;
mod encode;
mod grid;
mod html;
mod page;
mod settings;
mod sketch;

pub use colours::Colours;
pub use grid::Grid;
pub use html::{report_html, write_report};
pub use page::{Column, Curves, JointFit, Page, PageKind, Parameter, Setting};
pub use settings::plan_settings;
pub use sketch::{sketches, CurveSketch, PullOff, Sketcher};
