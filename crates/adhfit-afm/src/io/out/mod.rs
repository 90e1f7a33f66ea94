//! What adhfit writes besides JPK files: the curve CSV ([`csv_out`]), `adhfit convert`
//! ([`convert`]), `adhfit info` ([`info`]), staged (atomic) outputs ([`staged`]) and impact
//! traces ([`trace`]). The highest stage: it opens curve files through `curves`.

pub(super) mod convert;
pub(super) mod csv_out;
pub(super) mod info;
pub(super) mod staged;
pub(super) mod trace;
