//! The SVG files of the impact figures: all seven in one file ([`impact_figures`]) or each in
//! its own ([`impact_figure_files`]), drawn under a temporary name and renamed on success.

use std::path::{Path, PathBuf};

use plotters::prelude::*;

use crate::err;
use adhfit_afm::io::Staged;
use adhfit_core::error::{Error, Result};
use adhfit_core::impact::Recording;

use super::draw::draw;
use super::figure::FIGURES;

/// Refuses runs that recorded fewer than two samples each (nothing to draw).
fn check(runs: &[Recording]) -> Result<()> {
    if runs.iter().all(|r| r.t.len() < 2) {
        return Err(Error::setting(
            "",
            "--plot: the simulation recorded fewer than two samples",
        ));
    }
    Ok(())
}

/// Draws all seven figures of `runs` into one SVG at `path` (a 4 × 2 grid, the last cell
/// naming the scenario `title`).
/// `path` must end in `.svg` ([`crate::check_svg_path`]).
pub fn impact_figures(runs: &[Recording], title: &str, path: &Path) -> Result<()> {
    crate::check_svg_path(path)?;
    check(runs)?;
    let staged = Staged::new(path);
    let e = err(path);
    {
        let root = SVGBackend::new(&staged.tmp, (1100, 1560)).into_drawing_area();
        root.fill(&WHITE).map_err(&e)?;
        let cells = root.split_evenly((4, 2));
        for (cell, fig) in cells.iter().zip(&FIGURES) {
            draw(cell, fig, runs, path)?;
        }
        if let Some(last) = cells.get(FIGURES.len()) {
            let names: Vec<&str> = runs.iter().map(|r| r.model.as_str()).collect();
            last.draw(&Text::new(
                format!("{title}: {}", names.join(", ")),
                (20, 40),
                ("sans-serif", 18),
            ))
            .map_err(&e)?;
        }
        root.present().map_err(&e)?;
    }
    staged.commit()
}

/// Draws each of the seven figures of `runs` into its own SVG in the existing directory
/// `dir` (file names of [`FIGURES`]); returns the paths written.
pub fn impact_figure_files(runs: &[Recording], dir: &Path) -> Result<Vec<PathBuf>> {
    check(runs)?;
    let mut out = Vec::with_capacity(FIGURES.len());
    for fig in &FIGURES {
        let path = dir.join(fig.file);
        let staged = Staged::new(&path);
        {
            let e = err(&path);
            let root = SVGBackend::new(&staged.tmp, (800, 560)).into_drawing_area();
            root.fill(&WHITE).map_err(&e)?;
            draw(&root, fig, runs, &path)?;
            root.present().map_err(&e)?;
        }
        staged.commit()?;
        out.push(path);
    }
    Ok(out)
}
