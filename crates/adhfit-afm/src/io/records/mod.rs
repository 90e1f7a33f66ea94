//! Measured records other than force curves: lateral force records (friction loops,
//! [`lateral`]) and force histories of impacts ([`history`]), read with the text formats'
//! lines, units and columns.

pub(super) mod history;
pub(super) mod lateral;
