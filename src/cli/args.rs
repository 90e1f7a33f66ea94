//! What several commands, or several runners of one command, parse alike: the closed sets of
//! command-line values as clap value enums (the models), and the flags that every mode of
//! `adhfit synth` reads ([`SynthCommon`]: a curve, a map, lateral records).

use std::path::PathBuf;

use adhfit::afm::SynthOptions;
use adhfit::contact::Model;
use adhfit::fit::FitModel;
use clap::{Args, ValueEnum};

/// One contact-model preset (`synth`).
#[allow(missing_docs)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ModelArg {
    // Variants without doc comments: clap would print them in `--help` as value descriptions.
    And,
    Ad1,
    Ad2,
}

/// The model of a fit (`fit --model`): the nested force-curve models and the presets.
#[allow(missing_docs)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum FitModelArg {
    // Variants without doc comments: clap would print them in `--help` as value descriptions.
    Hertz,
    Dmt,
    Ad,
    Auto,
    And,
    Ad1,
    Ad2,
}

impl From<FitModelArg> for FitModel {
    fn from(m: FitModelArg) -> FitModel {
        match m {
            FitModelArg::Hertz => FitModel::Hertz,
            FitModelArg::Dmt => FitModel::Dmt,
            FitModelArg::Ad => FitModel::Ad,
            FitModelArg::Auto => FitModel::Auto,
            FitModelArg::And => FitModel::Preset(Model::AND),
            FitModelArg::Ad1 => FitModel::Preset(Model::AD1),
            FitModelArg::Ad2 => FitModel::Preset(Model::AD2),
        }
    }
}

impl From<ModelArg> for Model {
    fn from(m: ModelArg) -> Model {
        match m {
            ModelArg::And => Model::AND,
            ModelArg::Ad1 => Model::AD1,
            ModelArg::Ad2 => Model::AD2,
        }
    }
}

/// One preset or all of them (`simulate`, `critical-velocity`).
#[allow(missing_docs)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub(crate) enum ModelsArg {
    // Variants without doc comments: clap would print them in `--help` as value descriptions.
    And,
    Ad1,
    Ad2,
    All,
}

impl ModelsArg {
    /// The models to run, in the paper's order.
    pub(crate) fn models(self) -> Vec<Model> {
        match self {
            ModelsArg::And => vec![Model::AND],
            ModelsArg::Ad1 => vec![Model::AD1],
            ModelsArg::Ad2 => vec![Model::AD2],
            ModelsArg::All => Model::PRESETS.to_vec(),
        }
    }
}

/// The flags of `adhfit synth` that every mode reads (a force curve, `--map`,
/// `--lateral-loads`); flattened first into its arguments, so they come first in `--help`.
#[derive(Args)]
pub(crate) struct SynthCommon {
    /// Scenario with the parameters that make the curve.
    #[arg(long)]
    pub scenario: PathBuf,
    /// Maximum force at the turning point [N] (a force curve; not with --lateral-loads).
    #[arg(
        long,
        allow_hyphen_values = true,
        required_unless_present = "lateral_loads"
    )]
    pub max_load: Option<f64>,
    /// Standard deviation of Gaussian force noise [N].
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub noise: f64,
    /// Points per segment.
    #[arg(long, default_value_t = 1000, allow_hyphen_values = true)]
    pub points: usize,
    /// Noise seed.
    #[arg(long, default_value_t = 1, allow_hyphen_values = true)]
    pub seed: u64,
    /// Contact model: and, ad1 or ad2.
    #[arg(
        long,
        value_enum,
        ignore_case = true,
        hide_possible_values = true,
        default_value = "ad2"
    )]
    pub model: ModelArg,
    /// Contact point in the data coordinates [m].
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub contact_offset: f64,
    /// Force baseline [N].
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub force_offset: f64,
    /// Output CSV (h_nm, force_nN, segment); with --map, the .jpk-force-map.
    #[arg(short, long)]
    pub output: PathBuf,
}

impl SynthCommon {
    /// The curve options the flags give.
    pub(crate) fn options(&self) -> SynthOptions {
        SynthOptions {
            max_load: self.max_load.unwrap_or(f64::NAN),
            points: self.points,
            noise: self.noise,
            seed: self.seed,
            contact_offset: self.contact_offset,
            force_offset: self.force_offset,
            start_gap: None,
        }
    }
}
