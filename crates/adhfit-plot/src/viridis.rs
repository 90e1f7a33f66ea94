//! The viridis colour map (van der Walt & Smith 2015, CC0; matplotlib's default): perceptually
//! uniform, readable in grey and by colour-blind readers.

use plotters::style::RGBColor;

/// One colour of the table, at position `at` / 255.
pub(crate) struct Stop {
    /// Position in the 256-colour table.
    pub at: u8,
    /// 8-bit sRGB.
    pub rgb: RGBColor,
}

const fn stop(at: u8, r: u8, g: u8, b: u8) -> Stop {
    Stop {
        at,
        rgb: RGBColor(r, g, b),
    }
}

/// Entries 0, 16, …, 240 and 255 of viridis's 256-colour table (matplotlib's `_viridis_data`
/// × 255, rounded); [`viridis`] interpolates linearly between them.
pub(crate) const VIRIDIS: [Stop; 17] = [
    stop(0, 68, 1, 84),
    stop(16, 72, 24, 106),
    stop(32, 71, 45, 123),
    stop(48, 66, 64, 134),
    stop(64, 59, 82, 139),
    stop(80, 51, 99, 141),
    stop(96, 44, 114, 142),
    stop(112, 38, 130, 142),
    stop(128, 33, 145, 140),
    stop(144, 31, 160, 136),
    stop(160, 40, 174, 128),
    stop(176, 63, 188, 115),
    stop(192, 94, 201, 98),
    stop(208, 132, 212, 75),
    stop(224, 173, 220, 48),
    stop(240, 216, 226, 25),
    stop(255, 253, 231, 37),
];

/// The viridis colour at `t` ∈ [0, 1] (0: dark violet for the lowest value, 1: yellow for the
/// highest; outside clamped, NaN as 0): linear in sRGB between the table's stops, as an SVG
/// gradient over the same stops is.
pub fn viridis(t: f64) -> RGBColor {
    let pos = if t.is_nan() {
        0.0
    } else {
        t.clamp(0.0, 1.0) * 255.0
    };
    let k = VIRIDIS[1..]
        .iter()
        .position(|s| pos <= f64::from(s.at))
        .unwrap_or(VIRIDIS.len() - 2);
    let (a, b) = (&VIRIDIS[k], &VIRIDIS[k + 1]);
    let f = (pos - f64::from(a.at)) / f64::from(b.at - a.at);
    let mix = |ca: u8, cb: u8| {
        let (ca, cb) = (f64::from(ca), f64::from(cb));
        (ca + f * (cb - ca)).round().clamp(0.0, 255.0) as u8
    };
    RGBColor(
        mix(a.rgb.0, b.rgb.0),
        mix(a.rgb.1, b.rgb.1),
        mix(a.rgb.2, b.rgb.2),
    )
}

/// `#rrggbb`.
pub(crate) fn hex(c: RGBColor) -> String {
    format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_map_passes_through_matplotlibs_published_colours() {
        // matplotlib's viridis at 0, 1/4, 1/2, 3/4 and 1 (entries 0, 64, 128, 192, 255).
        for (t, want) in [
            (0.0, "#440154"),
            (64.0 / 255.0, "#3b528b"),
            (128.0 / 255.0, "#21918c"),
            (192.0 / 255.0, "#5ec962"),
            (1.0, "#fde725"),
        ] {
            assert_eq!(hex(viridis(t)), want, "t = {t}");
        }
    }

    #[test]
    fn between_stops_it_is_linear_and_outside_it_is_clamped() {
        // Halfway between entries 0 and 16: the mean of the two, rounded.
        assert_eq!(hex(viridis(8.0 / 255.0)), hex(RGBColor(70, 13, 95)));
        assert_eq!(hex(viridis(-3.0)), "#440154");
        assert_eq!(hex(viridis(f64::NAN)), "#440154");
        assert_eq!(hex(viridis(7.0)), "#fde725");
        // Strictly ordered stops, from 0 to 255.
        assert_eq!(VIRIDIS[0].at, 0);
        assert_eq!(VIRIDIS[VIRIDIS.len() - 1].at, 255);
        assert!(VIRIDIS.windows(2).all(|w| w[0].at < w[1].at));
    }
}
