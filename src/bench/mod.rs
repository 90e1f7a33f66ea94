//! Work–precision measurements behind `adhfit bench`.

pub mod workprecision;
