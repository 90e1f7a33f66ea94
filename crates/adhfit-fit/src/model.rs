//! The model of a fit: the nested normal models of a force curve (`hertz` ⊂ `dmt` ⊂ `ad`,
//! docs/model.md §4 and §9) and the paper's presets (`and`, `ad1`, `ad2`) as before.
//!
//! Each nested model adds to the one before: `hertz` is the elastic law alone (eq. 4,
//! F = (4/3) E* sqrt(R) h^{3/2}: F_L = W = 0), `dmt` adds the paper's attraction without
//! hysteresis (eqs. 1, 3: the AnD law), `ad` adds the hysteresis (eqs. 7–9: the AD law).
//! AD1 and AD2 share the normal law of `ad` and differ only in the friction limit (docs/model.md
//! §5), which a normal force curve does not see: `ad` is AD2 (so a joint fit with tangential
//! data keeps the paper's AD2 limit), and `ad1` stays available as the preset.
//!
//! `auto` fits the nested sequence [`FitModel::nested`] and keeps the model the data support
//! best by the Bayesian information criterion (`fit::select`): the simplest one unless the
//! richer one lowers the criterion.

use std::fmt;

use crate::quantity::Quantity;
use adhfit_afm::afm::Segments;
use adhfit_core::contact::Model;
use adhfit_core::error::{Error, Result};

/// The model of a fit (`--model`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FitModel {
    /// Elastic only (eq. 4): no attraction, no hysteresis.
    Hertz,
    /// The paper's attraction without hysteresis (eqs. 1, 3): the AnD normal law.
    Dmt,
    /// Attraction and hysteresis (eqs. 1, 3, 7–9): the AD normal law, AD2's friction limit.
    Ad,
    /// The JKR law of an adhesive elastic paraboloid (Johnson, Kendall & Roberts 1971;
    /// `adhfit_core::contact::jkr`) with the work of adhesion w_adh: for soft, adhesive
    /// contacts, where the Tabor parameter is large (`judge::tabor`).
    Jkr,
    /// One of the paper's presets AnD, AD1, AD2 (docs/model.md §5).
    Preset(Model),
    /// Fit `hertz`, `dmt` and `ad` and keep the one the data support (`fit::select`). Where
    /// one model is needed before the choice (checks of the setup, the segments), it stands
    /// for the richest, `ad`.
    Auto,
}

impl FitModel {
    /// The friction limits `auto` compares on lateral records with a scenario: AD1 and AD2
    /// (docs/model.md §5, §10), which share the normal law.
    pub fn limits() -> [FitModel; 2] {
        [FitModel::Preset(Model::AD1), FitModel::Preset(Model::AD2)]
    }

    /// The nested sequence, simplest first.
    pub fn nested() -> [FitModel; 3] {
        [FitModel::Hertz, FitModel::Dmt, FitModel::Ad]
    }

    /// The contact model the laws run with (`hertz` runs AnD with F_L = W = 0; `jkr` has its
    /// own law of the curve and holds the paper's F_L = W = 0 as well).
    pub fn contact(self) -> Model {
        match self {
            FitModel::Hertz | FitModel::Dmt | FitModel::Jkr => Model::AND,
            FitModel::Ad | FitModel::Auto => Model::AD2,
            FitModel::Preset(m) => m,
        }
    }

    /// Whether the model has none of the paper's attraction (F_L and W are held at 0):
    /// `hertz`, and `jkr`, whose adhesion is its own (w_adh).
    pub fn elastic(self) -> bool {
        matches!(self, FitModel::Hertz | FitModel::Jkr)
    }

    /// Whether the curve's law is JKR's (`--model jkr`).
    pub fn is_jkr(self) -> bool {
        self == FitModel::Jkr
    }

    /// The name in reports: `hertz`, `dmt`, `ad`, or the preset's (`AnD`, `AD1`, `AD2`).
    pub fn name(self) -> String {
        match self {
            FitModel::Hertz => "hertz".into(),
            FitModel::Dmt => "dmt".into(),
            FitModel::Ad => "ad".into(),
            FitModel::Jkr => "jkr".into(),
            FitModel::Auto => "auto".into(),
            FitModel::Preset(m) => m.to_string(),
        }
    }

    /// The segments a curve is fitted on unless told otherwise: the approach for `hertz`
    /// (the retract of a real curve carries the adhesion and hysteresis it does not model),
    /// both otherwise (`auto` compares its candidates on the same points: both).
    pub fn default_segments(self) -> Segments {
        match self {
            FitModel::Hertz => Segments::Approach,
            _ => Segments::Both,
        }
    }

    /// Refuses free quantities the model does not have: a_F0, F_L, k_H, W, w_adh for
    /// `hertz`, k_H, W and w_adh for `dmt` (no hysteresis), w_adh for `ad` and the presets,
    /// a_F0, F_L, k_H and W for `jkr` (whose adhesion is w_adh alone).
    pub fn check_free(self, free: &[Quantity]) -> Result<()> {
        let paper = [Quantity::AF0, Quantity::FL, Quantity::KH, Quantity::W];
        let refused: &[Quantity] = match self {
            FitModel::Hertz => &[
                Quantity::AF0,
                Quantity::FL,
                Quantity::KH,
                Quantity::W,
                Quantity::WAdh,
            ],
            FitModel::Dmt => &[Quantity::KH, Quantity::W, Quantity::WAdh],
            FitModel::Jkr => &paper,
            FitModel::Ad | FitModel::Preset(_) => &[Quantity::WAdh],
            FitModel::Auto => &[],
        };
        let bad: Vec<&str> = free
            .iter()
            .filter(|q| refused.contains(q))
            .map(|q| q.name())
            .collect();
        if bad.is_empty() {
            return Ok(());
        }
        let why = match self {
            FitModel::Hertz => {
                "is elastic only (F = (4/3) E* sqrt(R) h^{3/2}, no attraction or hysteresis): \
                 free E or E_star, or choose --model dmt (attraction), ad (and hysteresis) or \
                 jkr (the work of adhesion w_adh)"
            }
            FitModel::Jkr => {
                "has the work of adhesion w_adh as its adhesion (JKR): free E or E_star and \
                 w_adh, or choose --model dmt or ad for the paper's a_F0, F_L, k_H, W"
            }
            _ if bad == ["w_adh"] => "has no work of adhesion w_adh: that is --model jkr's",
            _ => "has no hysteresis: choose --model ad to fit k_H or W",
        };
        Err(Error::setting(
            "--model",
            format!(
                "model {} {why}; {} cannot be free",
                self.name(),
                bad.join(", ")
            ),
        ))
    }
}

impl std::str::FromStr for FitModel {
    type Err = String;

    /// `hertz`, `dmt`, `ad`, `jkr`, `auto` or a preset `and`, `ad1`, `ad2`, any case.
    fn from_str(name: &str) -> std::result::Result<Self, String> {
        match name.to_ascii_lowercase().as_str() {
            "hertz" => Ok(FitModel::Hertz),
            "dmt" => Ok(FitModel::Dmt),
            "ad" => Ok(FitModel::Ad),
            "jkr" => Ok(FitModel::Jkr),
            "auto" => Ok(FitModel::Auto),
            _ => Model::preset(name).map(FitModel::Preset).ok_or_else(|| {
                format!("unknown model \"{name}\" (use hertz, dmt, ad, auto, jkr, and, ad1 or ad2)")
            }),
        }
    }
}

impl From<Model> for FitModel {
    fn from(m: Model) -> Self {
        FitModel::Preset(m)
    }
}

impl fmt::Display for FitModel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nested_models_refuse_what_they_lack() {
        assert!(FitModel::Hertz.check_free(&[Quantity::E]).is_ok());
        assert!(FitModel::Hertz.check_free(&[Quantity::EStar]).is_ok());
        let e = FitModel::Hertz
            .check_free(&[Quantity::E, Quantity::AF0])
            .unwrap_err()
            .to_string();
        assert!(e.contains("hertz") && e.contains("a_F0"), "{e}");
        assert!(FitModel::Dmt
            .check_free(&[Quantity::FL, Quantity::AF0])
            .is_ok());
        assert!(FitModel::Dmt.check_free(&[Quantity::KH]).is_err());
        assert!(FitModel::Ad.check_free(&[Quantity::KH]).is_ok());
        assert!(FitModel::Preset(Model::AND)
            .check_free(&[Quantity::KH])
            .is_ok());
        assert_eq!(FitModel::Dmt.contact(), Model::AND);
        assert_eq!(FitModel::Ad.contact(), Model::AD2);
        assert_eq!(FitModel::Hertz.default_segments(), Segments::Approach);
        assert_eq!(FitModel::from(Model::AD1).name(), "AD1");
        assert_eq!("Hertz".parse::<FitModel>(), Ok(FitModel::Hertz));
        assert_eq!("AUTO".parse::<FitModel>(), Ok(FitModel::Auto));
        assert_eq!("ad2".parse::<FitModel>(), Ok(FitModel::Preset(Model::AD2)));
        assert!("sticky"
            .parse::<FitModel>()
            .unwrap_err()
            .contains("hertz, dmt"));
    }
}
