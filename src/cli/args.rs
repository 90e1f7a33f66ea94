//! What several commands, or several runners of one command, parse alike: the closed sets of
//! command-line values as clap value enums (the models), and the flags that every mode of
//! `adhfit synth` reads ([`SynthCommon`]: a curve, a map, lateral records).

use std::path::{Path, PathBuf};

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
    Jkr,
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
            FitModelArg::Jkr => FitModel::Jkr,
            FitModelArg::Auto => FitModel::Auto,
            FitModelArg::And => FitModel::Preset(Model::AND),
            FitModelArg::Ad1 => FitModel::Preset(Model::AD1),
            FitModelArg::Ad2 => FitModel::Preset(Model::AD2),
        }
    }
}

/// The colour scale of the heat maps (`fit --map-scale`).
#[allow(missing_docs)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum MapScaleArg {
    // Variants without doc comments: clap would print them in `--help` as value descriptions.
    Linear,
    Log,
}

impl From<MapScaleArg> for adhfit::plot::ColourScale {
    fn from(s: MapScaleArg) -> Self {
        match s {
            MapScaleArg::Linear => adhfit::plot::ColourScale::Linear,
            MapScaleArg::Log => adhfit::plot::ColourScale::Log,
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
    /// Scenario with the parameters that make the curve (given as `simulate` takes it;
    /// `--scenario SCENARIO` works too).
    #[arg(value_name = "SCENARIO", required_unless_present = "scenario_flag")]
    pub scenario_arg: Option<PathBuf>,
    /// The scenario, as a flag (the same as the argument SCENARIO; not both).
    #[arg(
        long = "scenario",
        value_name = "SCENARIO",
        conflicts_with = "scenario_arg"
    )]
    pub scenario_flag: Option<PathBuf>,
    /// Maximum force at the turning point [N] (a force curve; not with --lateral-loads).
    #[arg(
        long,
        allow_hyphen_values = true,
        required_unless_present = "lateral_loads",
        value_parser = newtons
    )]
    pub max_load: Option<f64>,
    /// Standard deviation of Gaussian force noise [N].
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true, value_parser = newtons)]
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
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true, value_parser = metres)]
    pub contact_offset: f64,
    /// Force baseline [N].
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true, value_parser = newtons)]
    pub force_offset: f64,
    /// Output CSV (h_nm, force_nN, segment); with --map, the .jpk-force-map.
    #[arg(short, long)]
    pub output: PathBuf,
}

impl SynthCommon {
    /// The scenario, given as the argument or as `--scenario` (clap requires one of them).
    pub(crate) fn scenario(&self) -> &Path {
        (self.scenario_arg.as_deref())
            .or(self.scenario_flag.as_deref())
            .unwrap_or(Path::new(""))
    }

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

/// A number in SI units: the flag's value if it is one, else a message saying that adhfit
/// takes plain SI numbers, in `name` here, with `example`; when the value is a number with a
/// prefixed unit of this kind (`10um`, `5 nN`, `3kPa`), the number it stands for.
fn si(s: &str, unit: &str, name: &str, example: &str) -> std::result::Result<f64, String> {
    if let Ok(v) = s.trim().parse::<f64>() {
        return Ok(v);
    }
    let mut msg = format!(
        "\"{s}\" is not a number: values are plain SI numbers without a unit, in {name} here \
         (e.g. {example})"
    );
    if let Some(v) = with_unit(s, unit) {
        msg.push_str(&format!("; \"{s}\" is {v:e}"));
    }
    Err(msg)
}

/// The SI value of `s` if it is a number followed by `unit` with an SI prefix (`u` for µ).
fn with_unit(s: &str, unit: &str) -> Option<f64> {
    let s = s.trim();
    let split = s
        .char_indices()
        .find(|&(_, c)| !(c.is_ascii_digit() || matches!(c, '.' | '-' | '+' | 'e' | 'E')))
        .map_or(s.len(), |(i, _)| i);
    // An exponent letter right before the unit belongs to the unit (`5e` of `5em`: no).
    let (num, suffix) = s.split_at(split);
    let value = num.parse::<f64>().ok()?;
    let prefix = suffix.trim().strip_suffix(unit)?;
    let factor = match prefix {
        "u" => 1e-6,
        "" => 1.0,
        p => {
            adhfit::si::VALUE_PREFIXES
                .iter()
                .find(|x| x.symbol == p)?
                .factor
        }
    };
    // By the exact power of ten (10 um is 1e-5, not 1.0000000000000001e-5).
    let power = 10f64.powi(factor.log10().round().abs() as i32);
    Some(match factor < 1.0 {
        true => value / power,
        false => value * power,
    })
}

/// A length [m] (`--radius 10e-6` for 10 µm).
pub(crate) fn metres(s: &str) -> std::result::Result<f64, String> {
    si(s, "m", "metres", "10e-6 for 10 µm")
}

/// A force [N] (`2e-9` for 2 nN).
pub(crate) fn newtons(s: &str) -> std::result::Result<f64, String> {
    si(s, "N", "newtons", "2e-9 for 2 nN")
}

/// A modulus [Pa] (`5e3` for 5 kPa).
pub(crate) fn pascals(s: &str) -> std::result::Result<f64, String> {
    si(s, "Pa", "pascals", "5e3 for 5 kPa")
}

/// A stiffness [N/m] (`0.05` for 50 mN/m).
pub(crate) fn newtons_per_metre(s: &str) -> std::result::Result<f64, String> {
    si(s, "N/m", "newtons per metre", "0.05 for 50 mN/m")
}

/// A deflection sensitivity [m/V] (`5e-8` for 50 nm/V).
pub(crate) fn metres_per_volt(s: &str) -> std::result::Result<f64, String> {
    si(s, "m/V", "metres per volt", "5e-8 for 50 nm/V")
}

/// A duration [s] (`1e-3` for 1 ms).
pub(crate) fn seconds(s: &str) -> std::result::Result<f64, String> {
    si(s, "s", "seconds", "1e-3 for 1 ms")
}

/// A velocity [m/s] (`1e-3` for 1 mm/s).
pub(crate) fn metres_per_second(s: &str) -> std::result::Result<f64, String> {
    si(s, "m/s", "metres per second", "1e-3 for 1 mm/s")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn si_values_are_plain_numbers_and_units_are_explained() {
        assert_eq!(metres("1e-5"), Ok(1e-5));
        assert_eq!(metres(" -2.5e-7 "), Ok(-2.5e-7));
        let e = metres("10um").unwrap_err();
        assert!(
            e.contains("SI numbers") && e.contains("10e-6 for 10 µm"),
            "{e}"
        );
        assert!(e.contains("\"10um\" is 1e-5"), "{e}");
        assert!(newtons("5 nN").unwrap_err().contains("is 5e-9"));
        assert!(pascals("3kPa").unwrap_err().contains("is 3e3"));
        assert!(newtons_per_metre("50mN/m").unwrap_err().contains("is 5e-2"));
        assert!(metres_per_volt("50nm/V").unwrap_err().contains("is 5e-8"));
        // A unit of another kind, or no number: the rule without a value.
        let e = metres("10nN").unwrap_err();
        assert!(e.contains("in metres") && !e.contains("; \""), "{e}");
        assert!(!newtons("big").unwrap_err().contains("; \""));
    }
}
