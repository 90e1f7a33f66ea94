//! Closed sets of command-line values shared by several commands, as clap value enums.

use adhfit::contact::Model;
use adhfit::fit::FitModel;
use clap::ValueEnum;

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
