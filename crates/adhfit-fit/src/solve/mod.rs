//! Finding a minimum (knows nothing of reports): the Levenberg–Marquardt solver on argmin
//! (`levenberg`), the argmin problem over an objective with its edge coordinates (`problem`),
//! start values from data clues (`guess`, `starts`), and the search from the starts to the best
//! candidate with the work it took (`search`, `candidate`).

mod candidate;
mod guess;
mod levenberg;
mod problem;
mod profile;
mod search;
mod starts;

// The face: what users outside this module need.
pub(crate) use candidate::Candidate;
pub use candidate::FitWork;
pub(crate) use candidate::Search;

// What the crate's face exports.
pub(crate) use search::{search, search_from};
pub use starts::initial_coordinates;
pub(crate) use starts::stand_ins;
