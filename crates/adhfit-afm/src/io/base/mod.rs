//! What every curve reader takes and tells, as plain data: the read options
//! ([`options`]) and what a file says about a curve besides its points ([`meta`]: the imaging
//! mode, a curve's metadata). The lowest stage of `io`: it imports nothing of `io`.

pub(super) mod meta;
pub(super) mod options;
