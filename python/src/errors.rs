//! The exceptions: `adhfit.Error` and its subclasses `InputError` (a file that cannot be read
//! or parsed, a value outside its physical range), `SettingError` (a refused setting or
//! combination, a refused experiment) and `FitError` (a simulation or the optimiser failed),
//! as the command line's exit codes sort the library's errors (2 for the first two, 1 for the
//! last). The message is the command line's, causes included, with the command line's flags
//! named as the Python arguments that give them ([`pythonise`]: `--radius` is `radius=`,
//! `--batch` is `adhfit.fit_map`), from one table ([`ARGUMENTS`]); the library's own
//! messages (and so the command line's) are unchanged.

use adhfit::io::TIP_SHAPES;
use pyo3::exceptions::PyException;
use pyo3::{create_exception, PyErr};

create_exception!(
    adhfit,
    Error,
    PyException,
    "Base class of adhfit's errors; the message is the command line's."
);
create_exception!(
    adhfit,
    InputError,
    Error,
    "A file cannot be read or parsed, or a value is outside its physical range (the command line exits 2)."
);
create_exception!(
    adhfit,
    SettingError,
    Error,
    "A setting, a combination of settings or an experiment is refused (the command line exits 2)."
);
create_exception!(
    adhfit,
    FitError,
    Error,
    "A simulation or the optimiser failed (the command line exits 1)."
);

/// The command line's flags and the Python arguments that give them: `(flag, argument)`. An
/// argument ending in `=` is a keyword (a placeholder after the flag joins it: `--radius R`
/// is `radius=R`); a flag not listed is left as it is.
pub const ARGUMENTS: [(&str, &str); 39] = [
    ("--scenario", "scenario="),
    ("--probe", "probe="),
    ("--tip", "tip="),
    ("--radius", "radius="),
    ("--half-angle", "half_angle="),
    ("--poisson", "poisson="),
    ("--probe-modulus", "probe_modulus="),
    ("--probe-poisson", "probe_poisson="),
    ("--free", "free="),
    ("--experiment", "experiment="),
    ("--vcrit", "vcrit="),
    ("--model", "model="),
    ("--lateral", "lateral="),
    ("--k-lat", "k_lat="),
    ("--lateral-sign", "lateral_sign="),
    ("--noise", "noise="),
    ("--baseline-slope", "baseline_slope="),
    ("--baseline", "baseline="),
    ("--weight-cp", "weight_cp="),
    ("--smooth-height", "smooth_height="),
    ("--retract-offset", "retract_offset="),
    ("--max-indentation", "max_indentation="),
    ("--force-window", "force_window="),
    ("--range", "range_m="),
    ("--segment", "segment="),
    ("--contact-point", "contact_point="),
    ("--range-from", "range_from="),
    ("--stride", "stride="),
    ("--spring-constant", "spring_constant="),
    ("--sensitivity", "sensitivity="),
    ("--initial", "initial="),
    ("--bounds", "bounds="),
    ("--starts", "starts="),
    ("--seed", "seed="),
    ("--max-iterations", "max_iterations="),
    ("--depth-profile", "depth_profile="),
    ("--jobs", "jobs="),
    ("--shard", "shard="),
    ("--batch", "adhfit.fit_map"),
];

/// Whole phrases said otherwise in Python, replaced before the flags.
const PHRASES: [(&str, &str); 4] = [
    (
        "fit each with --batch (adhfit info lists them, adhfit convert --curve N writes one)",
        "fit each with adhfit.fit_map (or one of adhfit.read(path))",
    ),
    ("--initial contact_offset", "initial[\"contact_offset\"]"),
    ("--probe FILE", "probe=adhfit.Probe.load(FILE)"),
    ("--radius R", "probe=adhfit.Probe(radius=R)"),
];

/// The values of the flags that take a name, quoted in Python (`--model auto` is
/// `model="auto"`).
const NAMED_VALUES: [(&str, &[&str]); 7] = [
    ("--baseline", &["fit", "fixed"]),
    ("--tip", &TIP_SHAPES),
    (
        "--model",
        &["hertz", "dmt", "ad", "jkr", "auto", "and", "ad1", "ad2"],
    ),
    ("--segment", &["approach", "retract", "both"]),
    ("--contact-point", &["deviation", "gradient", "piecewise"]),
    ("--range-from", &["estimate", "fitted"]),
    ("--lateral-sign", &["tip", "lever"]),
];

/// `msg` with the command line's flags named as Python arguments ([`ARGUMENTS`],
/// [`PHRASES`]): `--noise: must be > 0` is `noise: must be > 0`, `give --scenario` is
/// `give scenario=`, `--model auto` is `model="auto"`.
pub fn pythonise(msg: &str) -> String {
    let mut msg = msg.to_string();
    for (cli, py) in PHRASES {
        msg = msg.replace(cli, py);
    }
    let mut out = String::with_capacity(msg.len());
    let mut rest = msg.as_str();
    while let Some(at) = rest.find("--") {
        let (before, from) = rest.split_at(at);
        out.push_str(before);
        let starts_word = !before
            .chars()
            .next_back()
            .is_some_and(|c| c.is_alphanumeric() || c == '-' || c == '_');
        let len = 2 + from[2..]
            .find(|c: char| !(c.is_ascii_lowercase() || c == '-'))
            .unwrap_or(from.len() - 2);
        let flag = from[..len].trim_end_matches('-');
        match ARGUMENTS.iter().find(|(f, _)| *f == flag) {
            Some((_, arg)) if starts_word => {
                rest = &from[flag.len()..];
                out.push_str(&argument(flag, arg, &mut rest));
            }
            _ => {
                out.push_str(&from[..2]);
                rest = &from[2..];
            }
        }
    }
    out.push_str(rest);
    out
}

/// The Python form of `flag` (whose argument is `arg`) with what follows it in `rest`: a
/// quoted name value, a placeholder joined to the keyword, or the keyword alone (without its
/// `=` before a `:`, as a label). Consumes the value from `rest`.
fn argument(flag: &str, arg: &str, rest: &mut &str) -> String {
    let Some(name) = arg.strip_suffix('=') else {
        return arg.to_string();
    };
    if rest.starts_with(':') {
        return name.to_string();
    }
    let Some(after) = rest.strip_prefix(' ') else {
        return arg.to_string();
    };
    let word_len = after
        .find(|c: char| !(c.is_alphanumeric() || c == '_' || c == '.'))
        .unwrap_or(after.len());
    let word = after[..word_len].trim_end_matches('.');
    let named = NAMED_VALUES
        .iter()
        .any(|(f, values)| *f == flag && values.contains(&word));
    let placeholder = !word.is_empty()
        && word.starts_with(|c: char| c.is_ascii_uppercase())
        && word
            .split('.')
            .next()
            .is_some_and(|w| w.chars().all(|c| c.is_ascii_uppercase() || c == '_'));
    if named || placeholder {
        *rest = &after[word.len()..];
        return match named {
            true => format!("{name}=\"{word}\""),
            false => format!("{name}={word}"),
        };
    }
    arg.to_string()
}

/// The Python exception of a library error, with the command line's message in Python's
/// words ([`pythonise`]).
pub fn to_py(e: adhfit::Error) -> PyErr {
    let msg = pythonise(&e.with_causes());
    match e {
        adhfit::Error::Simulation(_) | adhfit::Error::Fit(_) => FitError::new_err(msg),
        adhfit::Error::Setting { .. } | adhfit::Error::Experiment { .. } => {
            SettingError::new_err(msg)
        }
        _ => InputError::new_err(msg),
    }
}

/// A refused argument `name` of a binding function (what the command line refuses as a usage
/// error): a [`SettingError`] `name: reason`.
pub fn setting(name: &str, reason: impl std::fmt::Display) -> PyErr {
    SettingError::new_err(pythonise(&format!("{name}: {reason}")))
}

/// `Result<T, adhfit::Error>` to `PyResult<T>`.
pub trait OrPy<T> {
    /// The value, or the error as its Python exception.
    fn or_py(self) -> pyo3::PyResult<T>;
}

impl<T> OrPy<T> for adhfit::Result<T> {
    fn or_py(self) -> pyo3::PyResult<T> {
        self.map_err(to_py)
    }
}

#[cfg(test)]
mod tests {
    use super::pythonise;

    #[test]
    fn flags_become_python_arguments() {
        let cases = [
            ("--noise: must be > 0", "noise: must be > 0"),
            (
                "missing: give the probe radius [m] (--radius or probe.radius_m)",
                "missing: give the probe radius [m] (radius= or probe.radius_m)",
            ),
            (
                "give --scenario SCENARIO.toml, or for force curves a probe description \
                 (--probe FILE or --radius R)",
                "give scenario=SCENARIO.toml, or for force curves a probe description \
                 (probe=adhfit.Probe.load(FILE) or probe=adhfit.Probe(radius=R))",
            ),
            (
                "x.jpk-force-map: holds 4 curves (a map): fit each with --batch (adhfit info \
                 lists them, adhfit convert --curve N writes one)",
                "x.jpk-force-map: holds 4 curves (a map): fit each with adhfit.fit_map (or one \
                 of adhfit.read(path))",
            ),
            (
                "--model auto: no candidate model",
                "model=\"auto\": no candidate model",
            ),
            (
                "fit it with --segment approach (segment = \"approach\" in an experiment file)",
                "fit it with segment=\"approach\" (segment = \"approach\" in an experiment file)",
            ),
            ("(give --spring-constant)", "(give spring_constant=)"),
            ("--spring-constant K [N/m]", "spring_constant=K [N/m]"),
            (
                "--initial contact_offset: \"x\" is not a number",
                "initial[\"contact_offset\"]: \"x\" is not a number",
            ),
            (
                "a --vcrit or an --experiment file",
                "a vcrit= or an experiment= file",
            ),
            // Not flags of a fit: left alone.
            (
                "--array=1-N, x--y, -- and --",
                "--array=1-N, x--y, -- and --",
            ),
            ("--probe-modulus: must be > 0", "probe_modulus: must be > 0"),
        ];
        for (cli, py) in cases {
            assert_eq!(pythonise(cli), py);
        }
    }
}
