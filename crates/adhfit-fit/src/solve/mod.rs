//! Finding a minimum (knows nothing of reports): the Levenberg–Marquardt solver on argmin
//! (`levenberg`), the argmin problem over an objective with its edge coordinates (`problem`),
//! start values from data clues (`guess`, `starts`), and the search from the starts to the best
//! candidate with the work it took (`search`, `candidate`).

pub(crate) mod candidate;
pub(crate) mod guess;
pub(crate) mod levenberg;
pub(crate) mod problem;
pub(crate) mod search;
pub(crate) mod starts;
