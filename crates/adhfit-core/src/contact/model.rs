//! Which contact law is active: the normal model and the friction limit (docs/model.md §4–5).

use serde::{Deserialize, Serialize};
use std::fmt;

/// The normal force model (docs/model.md §4).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum NormalModel {
    /// Adhesive, non-dissipative: unloading and detachment retrace loading and approach.
    AnD,
    /// Adhesive-dissipative: the hysteresis force F_d of eqs. 7–9 dissipates W per cycle.
    AD,
}

/// The effective normal force in the Coulomb limit F_T,crit = µ |F_eff| (docs/model.md §5).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FrictionLimit {
    /// F_eff = F_H(h) (eqs. 16, 17).
    Hertz,
    /// F_eff = F_H(h) − F_d(h), limit 0 where that is ≤ 0 (eq. 18, the paper's AD2).
    HertzMinusDissipation,
    /// F_eff = F_H(h) + F_L, the DMT-shifted load used by LAMMPS-style granular models.
    HertzPlusAdhesion,
}

/// A complete contact model: normal law plus friction limit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Model {
    /// The normal law.
    pub normal: NormalModel,
    /// The friction limit.
    pub limit: FrictionLimit,
}

impl Model {
    /// The paper's AnD case: normal AnD, limit `hertz`.
    pub const AND: Model = Model {
        normal: NormalModel::AnD,
        limit: FrictionLimit::Hertz,
    };
    /// The paper's AD1 case: normal AD, limit `hertz`.
    pub const AD1: Model = Model {
        normal: NormalModel::AD,
        limit: FrictionLimit::Hertz,
    };
    /// The paper's AD2 case: normal AD, limit `hertz_minus_dissipation`.
    pub const AD2: Model = Model {
        normal: NormalModel::AD,
        limit: FrictionLimit::HertzMinusDissipation,
    };
    /// The three presets in the paper's order.
    pub const PRESETS: [Model; 3] = [Model::AND, Model::AD1, Model::AD2];

    /// Looks up a preset by name (`and`, `ad1`, `ad2`, any case).
    pub fn preset(name: &str) -> Option<Model> {
        match name.to_ascii_lowercase().as_str() {
            "and" => Some(Model::AND),
            "ad1" => Some(Model::AD1),
            "ad2" => Some(Model::AD2),
            _ => None,
        }
    }

    /// Whether the normal law dissipates (AD).
    pub fn dissipative(&self) -> bool {
        self.normal == NormalModel::AD
    }
}

impl fmt::Display for Model {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Model::AND => write!(f, "AnD"),
            Model::AD1 => write!(f, "AD1"),
            Model::AD2 => write!(f, "AD2"),
            m => write!(f, "{:?}/{:?}", m.normal, m.limit),
        }
    }
}
