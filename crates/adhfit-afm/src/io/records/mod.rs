//! Measured records other than force curves: lateral force records (friction loops: the
//! reader [`lateral`], the file as read [`lateral_file`]) and force histories of impacts
//! ([`history`]), read with the text formats' lines, units and columns.

pub(super) mod history;
pub(super) mod lateral;
pub(super) mod lateral_file;
