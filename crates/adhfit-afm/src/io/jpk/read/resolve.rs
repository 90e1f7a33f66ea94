//! The properties of one (curve, segment), merged in JPK.md §4's exact order: curve header,
//! segment header, the shared-data substitution of every `….*` key, the top header; then typed
//! (NaN values dropped) and the calibration overrides applied (§8).

use std::borrow::Cow;
use std::collections::BTreeMap;

use crate::io::jpk::read::properties::{typed_from, Props, Raw, Value};

/// Key of the vDeflection conversion set, which holds the sensitivity and spring constant.
pub(crate) const VDEFLECTION: &str = "channel.vDeflection.conversion-set.conversion";

/// The files a segment's properties come from.
pub(crate) struct Sources<'a> {
    /// The curve-level header (for a single file, the top header).
    pub curve: &'a Raw,
    /// The segment header.
    pub segment: &'a Raw,
    /// `shared-data/header.properties`, empty if absent (format 0.12).
    pub shared: &'a Raw,
    /// The top-level `header.properties`.
    pub top: &'a Raw,
}

/// Calibration values that replace the file's (JPK.md §8).
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Overrides {
    /// Spring constant [N/m].
    pub spring_constant: Option<f64>,
    /// Sensitivity [m/V].
    pub sensitivity: Option<f64>,
}

/// The resolved, typed properties of one segment. The merge runs on borrowed keys and
/// values (only the substituted keys are made anew); each entry is copied once, when typed.
pub(crate) fn resolve(src: &Sources<'_>, over: Overrides) -> Props {
    let mut p: BTreeMap<Cow<'_, str>, &str> = BTreeMap::new();
    let borrowed = |raw| {
        Iterator::map(Raw::iter(raw), |(k, v)| {
            (Cow::Borrowed(k.as_str()), v.as_str())
        })
    };
    p.extend(borrowed(src.curve));
    p.extend(borrowed(src.segment));
    let pointers: Vec<(Cow<'_, str>, &str)> = (p.iter())
        .filter(|(k, _)| k.contains(".*"))
        .map(|(k, v)| (k.clone(), *v))
        .collect();
    for (key, idx) in pointers {
        let parts: Vec<&str> = key.split('.').collect();
        let [head @ .., mediator, _] = parts.as_slice() else {
            continue;
        };
        let head = head.join(".");
        // The trailing dot keeps `lcd-info.1` from matching `lcd-info.10.` (pitfall 2).
        let prefix = format!("{mediator}.{idx}.");
        let shared = src.shared.range(prefix.clone()..);
        for (k2, v) in shared.take_while(|(k2, _)| k2.starts_with(&prefix)) {
            // What follows the key's second dot (its first two parts dropped).
            let rest = k2.splitn(3, '.').nth(2).unwrap_or("");
            p.insert(Cow::Owned(format!("{head}.{rest}")), v.as_str());
        }
    }
    p.extend(borrowed(src.top));
    let mut p = typed_from(p);
    let mut set = |slot: &str, m: f64, unit: &str, base: &str| {
        let c = format!("{VDEFLECTION}.{slot}");
        p.insert(format!("{c}.scaling.multiplier"), Value::Num(m));
        p.insert(format!("{c}.scaling.offset"), Value::Num(0.0));
        p.insert(format!("{c}.scaling.unit"), Value::Text(unit.into()));
        p.insert(
            format!("{c}.base-calibration-slot"),
            Value::Text(base.into()),
        );
    };
    if let Some(k) = over.spring_constant {
        set("force", k, "N", "distance");
    }
    if let Some(s) = over.sensitivity {
        set("distance", s, "m", "volts");
    }
    p
}

/// The number under `key`, if it is one.
pub(crate) fn num(p: &Props, key: &str) -> Option<f64> {
    match p.get(key) {
        Some(Value::Num(x)) => Some(*x),
        _ => None,
    }
}

/// The value under `key` as text (a number as Python would print its value is not needed:
/// slots and styles are names).
pub(crate) fn text<'a>(p: &'a Props, key: &str) -> Option<&'a str> {
    match p.get(key) {
        Some(Value::Text(s)) => Some(s),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::jpk::read::properties::parse;

    fn raw(s: &str) -> Raw {
        parse(s.as_bytes()).unwrap()
    }

    #[test]
    fn merge_order_substitution_and_overrides() {
        let curve = raw("type=force-scan-series\na=curve\nb=curve\n");
        let segment = raw(concat!(
            "b=segment\nchannel.vDeflection.lcd-info.*=1\n",
            "force-segment-header.force-segment-header-info.*=0\n",
            "force-segment-header.settings.segment-settings.setpoint=NaN\n"
        ));
        let shared = raw(concat!(
            "lcd-info.1.encoder.scaling.multiplier=5.5E-9\n",
            "lcd-info.1.conversion-set.conversion.force.scaling.multiplier=0.02\n",
            "lcd-info.1.conversion-set.conversion.force.scaling.offset=0.5\n",
            "lcd-info.10.encoder.scaling.multiplier=99\n",
            "lcd-info.11.unit.unit=V\n",
            "force-segment-header-info.0.settings.style=extend\n"
        ));
        let top = raw("type=force-scan-map\n");
        let src = Sources {
            curve: &curve,
            segment: &segment,
            shared: &shared,
            top: &top,
        };
        let p = resolve(&src, Overrides::default());
        assert_eq!(text(&p, "type"), Some("force-scan-map"));
        assert_eq!(
            (text(&p, "a"), text(&p, "b")),
            (Some("curve"), Some("segment"))
        );
        assert_eq!(
            num(&p, "channel.vDeflection.encoder.scaling.multiplier"),
            Some(5.5e-9)
        );
        assert!(!p.contains_key("channel.vDeflection.unit.unit"));
        assert_eq!(
            text(&p, "force-segment-header.settings.style"),
            Some("extend")
        );
        assert!(!p.contains_key("force-segment-header.settings.segment-settings.setpoint"));
        let force = format!("{VDEFLECTION}.force.scaling");
        assert_eq!(num(&p, &format!("{force}.offset")), Some(0.5));
        let over = Overrides {
            spring_constant: Some(12.0),
            sensitivity: Some(5e-8),
        };
        let p = resolve(&src, over);
        assert_eq!(num(&p, &format!("{force}.multiplier")), Some(12.0));
        assert_eq!(num(&p, &format!("{force}.offset")), Some(0.0));
        assert_eq!(text(&p, &format!("{force}.unit")), Some("N"));
        let dist = format!("{VDEFLECTION}.distance");
        assert_eq!(num(&p, &format!("{dist}.scaling.multiplier")), Some(5e-8));
        assert_eq!(
            text(&p, &format!("{dist}.base-calibration-slot")),
            Some("volts")
        );
    }
}
