//! Serialising a list of `(name, value)` pairs as a JSON map in their order (the reports'
//! parameters, nuisances and standard errors are keyed by name, in coordinate order).

use serde::ser::{SerializeMap, Serializer};
use serde::Serialize;

/// Serialises `v` as a map in its order (for `#[serde(serialize_with = "ordered")]`).
pub(crate) fn ordered<S: Serializer, V: Serialize>(
    v: &[(String, V)],
    s: S,
) -> Result<S::Ok, S::Error> {
    let mut m = s.serialize_map(Some(v.len()))?;
    for (k, x) in v {
        m.serialize_entry(k, x)?;
    }
    m.end()
}
