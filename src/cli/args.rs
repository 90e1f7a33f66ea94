//! Closed sets of command-line values shared by several commands, as clap value enums.

use adhfit::contact::Model;
use clap::ValueEnum;

/// One contact-model preset (`fit`, `synth`).
#[allow(missing_docs)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ModelArg {
    // Variants without doc comments: clap would print them in `--help` as value descriptions.
    And,
    Ad1,
    Ad2,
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
pub enum ModelsArg {
    // Variants without doc comments: clap would print them in `--help` as value descriptions.
    And,
    Ad1,
    Ad2,
    All,
}

impl ModelsArg {
    /// The models to run, in the paper's order.
    pub fn models(self) -> Vec<Model> {
        match self {
            ModelsArg::And => vec![Model::AND],
            ModelsArg::Ad1 => vec![Model::AD1],
            ModelsArg::Ad2 => vec![Model::AD2],
            ModelsArg::All => Model::PRESETS.to_vec(),
        }
    }
}
