//! A lateral force record file as read ([`LateralFile`]): the names of its columns, its
//! contacts in file order, each with its records (one held load each, with its samples); which
//! body the file's lateral force acts on ([`LateralSign`]) and how to read it
//! ([`LateralReadOptions`]). The reader and the file's columns are in `lateral.rs`.

use std::path::PathBuf;

use serde::Deserialize;

use adhfit_core::contact::LateralRecord;

/// Which body the file's lateral force acts on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LateralSign {
    /// The force on the tip, with the sign of docs/model.md §2 (the base moving forward under stick
    /// gives a negative force): read as it is.
    #[default]
    Tip,
    /// The force on the lever (the reaction, opposite sign): negated on reading.
    Lever,
}

impl LateralSign {
    /// The factor (+1 or −1) that turns the file's lateral force into the force on the tip.
    pub fn factor(self) -> f64 {
        match self {
            LateralSign::Tip => 1.0,
            LateralSign::Lever => -1.0,
        }
    }
}

impl std::str::FromStr for LateralSign {
    type Err = String;

    /// `tip` or `lever`, any case.
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        match s.to_ascii_lowercase().as_str() {
            "tip" => Ok(LateralSign::Tip),
            "lever" => Ok(LateralSign::Lever),
            _ => Err(format!(
                "unknown lateral sign \"{s}\" (use tip: the file's force_lat is the force on the \
                 tip, or lever: the force on the lever, negated on reading)"
            )),
        }
    }
}

/// How to read a lateral file.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LateralReadOptions {
    /// Which body the file's `force_lat` acts on (default: the tip).
    pub sign: LateralSign,
}

/// A lateral file as read: its contacts in file order.
#[derive(Clone, Debug, PartialEq)]
pub struct LateralFile {
    /// The file, as given.
    pub path: PathBuf,
    /// The columns read, as the header names them (for messages and plots).
    pub columns: LateralColumns,
    /// The contacts in file order (at least one).
    pub contacts: Vec<LateralFileContact>,
}

/// The names of the columns a lateral file was read from, as written in its header.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LateralColumns {
    /// The base position column (`x_<unit>`).
    pub x: String,
    /// The lateral force column (`force_lat_<unit>`).
    pub force_lat: String,
    /// The load set point column (`force_normal_<unit>`).
    pub force_normal: String,
}

/// One contact of a lateral file: its records, the first on a fresh contact, the others
/// successive loads within it.
#[derive(Clone, Debug, PartialEq)]
pub struct LateralFileContact {
    /// The `contact` value, as written.
    pub id: String,
    /// The records in file order (at least one).
    pub records: Vec<LateralFileRecord>,
}

/// One record: the samples at one held load.
#[derive(Clone, Debug, PartialEq)]
pub struct LateralFileRecord {
    /// The `record` value, as written.
    pub id: String,
    /// Normal load set point F_N* [N] (positive = compressive), the record's first value (the
    /// others agree with it to rounding, see [`read_lateral`]).
    pub load: f64,
    /// Base positions x [m], one per sample (at least 2).
    pub x: Vec<f64>,
    /// Measured lateral force [N] on the tip at each sample (docs/model.md §2 sign; a lever-sign
    /// file's values negated).
    pub force: Vec<f64>,
    /// Each sample's 1-based file line, for messages.
    pub lines: Vec<usize>,
    /// Each sample's `segment` label, if the file has the column.
    pub segment: Option<Vec<String>>,
    /// Each sample's `cycle` number, if the file has the column.
    pub cycle: Option<Vec<u32>>,
}

impl LateralFileContact {
    /// The physics input of [`adhfit_core::contact::lateral_path`] for this contact: each
    /// record's load set point [N] and base positions [m], in file order. Borrow them into a
    /// [`LateralContact`](adhfit_core::contact::LateralContact) with the contact's initial
    /// tangential force.
    pub fn records(&self) -> Vec<LateralRecord<'_>> {
        (self.records.iter())
            .map(|r| LateralRecord {
                load: r.load,
                x: &r.x,
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn sign_parses_and_refuses() {
        assert_eq!("tip".parse::<LateralSign>(), Ok(LateralSign::Tip));
        assert_eq!("LEVER".parse::<LateralSign>(), Ok(LateralSign::Lever));
        let e = "sample".parse::<LateralSign>().unwrap_err();
        assert!(
            e.contains("unknown lateral sign \"sample\" (use tip"),
            "{e}"
        );
        assert_eq!(LateralSign::default(), LateralSign::Tip);
        assert_relative_eq!(LateralSign::Lever.factor(), -1.0);
    }
}
