//! The unit-suffix table of every text format: a column named `<quantity>_<unit>` holds
//! values in `<unit>`, an SI base unit with an optional prefix (none, m, u/µ, n, p). Readers
//! divide by [`Dimension::per_si`] to get SI values.

/// What a column measures, and so which base unit its suffix must end in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Dimension {
    /// Lengths: m, mm, um, nm, pm.
    Length,
    /// Forces: N, mN, uN, nN, pN.
    Force,
    /// Times: s, ms, us, ns, ps.
    Time,
}

impl Dimension {
    /// The base unit, lower case.
    fn base(self) -> &'static str {
        match self {
            Dimension::Length => "m",
            Dimension::Force => "n",
            Dimension::Time => "s",
        }
    }

    /// The number of `unit`s in one SI unit (1e9 for `nm`), for a lower-case unit; `None`
    /// if `unit` is not this dimension's base unit with a known prefix.
    pub(crate) fn per_si(self, unit: &str) -> Option<f64> {
        match unit.strip_suffix(self.base())? {
            "" => Some(1.0),
            "m" => Some(1e3),
            "n" => Some(1e9),
            "u" | "µ" | "μ" => Some(1e6),
            "p" => Some(1e12),
            _ => None,
        }
    }

    /// The accepted units as written in messages, e.g. `m, mm, um, nm, pm`.
    pub(crate) fn units(self) -> &'static str {
        match self {
            Dimension::Length => "m, mm, um, nm, pm",
            Dimension::Force => "N, mN, uN, nN, pN",
            Dimension::Time => "s, ms, us, ns, ps",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn prefixes_of_each_base_unit() {
        let cases = [
            (Dimension::Length, "m", 1.0),
            (Dimension::Length, "mm", 1e3),
            (Dimension::Length, "µm", 1e6),
            (Dimension::Length, "nm", 1e9),
            (Dimension::Force, "un", 1e6),
            (Dimension::Force, "pn", 1e12),
            (Dimension::Time, "ms", 1e3),
            (Dimension::Time, "s", 1.0),
        ];
        for (d, u, want) in cases {
            assert_relative_eq!(d.per_si(u).unwrap(), want);
        }
        for (d, u) in [
            (Dimension::Length, "km"),
            (Dimension::Force, "nm"),
            (Dimension::Time, ""),
        ] {
            assert!(d.per_si(u).is_none(), "{u}");
        }
        // Every unit listed in messages is accepted (lower-cased, as the readers look them up).
        for d in [Dimension::Length, Dimension::Force, Dimension::Time] {
            for u in d.units().split(", ") {
                assert!(d.per_si(&u.to_lowercase()).is_some(), "{u}");
            }
        }
    }
}
