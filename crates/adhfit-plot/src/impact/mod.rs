//! The paper-style figures of simulated impacts (Jasevičius et al. 2014, figs. 3–9):
//! F_N(t), h(t), the F_N(h) loop, F_T(t), δ(t), F_T(δ), and F_T against F_N with the Coulomb
//! cone ±F_T,crit = ±µ F_eff (docs/model.md §5), every recorded model overlaid, each run's
//! characteristic points (L, U, B, F, C, G, A, D where they exist) marked by a dot and their
//! letter in the run's colour.
//!
//! `figure.rs` holds what each figure plots, `draw.rs` draws one into an area and `svg.rs`
//! writes the files.

mod draw;
mod figure;
mod svg;

pub use figure::{Figure, FIGURES};
pub use svg::{impact_figure_files, impact_figures};
