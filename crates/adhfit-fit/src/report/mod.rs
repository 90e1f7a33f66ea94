//! What is written: the report of a fit (`fit_report`, data only), how it is assembled
//! from a search and the judgement (`assemble`), its terminal table (`table`) and per-point
//! CSV (`points`).

pub(crate) mod assemble;
pub(crate) mod fit_report;
pub(crate) mod points;
