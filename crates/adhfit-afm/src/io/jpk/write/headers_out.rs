//! The `.properties` files of a JPK archive written by [`super::archive_out`] (JPK.md §§4–6,
//! 9): the map's and the curve's headers, the shared data (three lcd-infos and a
//! `force-segment-header-info` per style) and the segment headers that point into them.

use crate::io::jpk::read::segment::Style;
use crate::io::jpk::write::layout::{
    Calibration, MapLayout, WriteCurve, WriteSegment, APPROACH_ID, PIEZO_M_PER_V, TIME_STAMP,
};
use crate::io::jpk::write::props_out::PropsOut;

/// lcd-info numbers of the three channels.
pub(crate) const LCD_PIEZO: usize = 0;
pub(crate) const LCD_DEFLECTION: usize = 1;
pub(crate) const LCD_MEASURED: usize = 2;

/// The channels of every segment: (name, lcd-info number), in `channels.list` order.
pub(crate) const CHANNELS: [(&str, usize); 3] = [
    ("height", LCD_PIEZO),
    ("vDeflection", LCD_DEFLECTION),
    ("capacitiveSensorHeight", LCD_MEASURED),
];

/// The comment line of every `.properties` file.
pub(crate) const COMMENT: &str = concat!("written by adhfit ", env!("CARGO_PKG_VERSION"));

/// The map's top `header.properties`: the file kind, the index range and the grid (JPK.md §9).
pub(crate) fn map_header(layout: &MapLayout) -> PropsOut {
    let mut top = PropsOut::new();
    top.put("jpk-data-file", "spm-force-scan-map-file")
        .put("file-format-version", "2.0")
        .put("type", "force-scan-map");
    let m = "force-scan-map";
    top.put(format!("{m}.indexes.type"), "range")
        .put(format!("{m}.indexes.min"), 0)
        .put(format!("{m}.indexes.max"), layout.len() - 1);
    description(&mut top, m);
    let g = format!("{m}.position-pattern");
    top.put(format!("{g}.type"), "grid-position-pattern")
        .put(format!("{g}.back-and-forth"), "false")
        .num(format!("{g}.grid.xcenter"), layout.xcenter_m)
        .num(format!("{g}.grid.ycenter"), layout.ycenter_m)
        .num(format!("{g}.grid.ulength"), layout.ulength_m)
        .num(format!("{g}.grid.vlength"), layout.vlength_m)
        .put(format!("{g}.grid.theta"), "0.0")
        .put(format!("{g}.grid.reflect"), "false")
        .put(format!("{g}.grid.unit.unit"), "m")
        .put(format!("{g}.grid.ilength"), layout.ilength)
        .put(format!("{g}.grid.jlength"), layout.jlength);
    top.put(format!("{m}.feedback-mode.name"), "contact");
    top
}

/// `<pre>.description.*`: afmformats' instrument and software version.
fn description(p: &mut PropsOut, pre: &str) {
    p.put(format!("{pre}.description.instrument"), "adhfit")
        .put(
            format!("{pre}.description.source-software"),
            env!("CARGO_PKG_VERSION"),
        );
}

/// The curve header (`index/N/header.properties`; a single file's top header).
pub(crate) fn curve_header(curve: &WriteCurve<'_>, n: usize) -> PropsOut {
    let s = "force-scan-series";
    let mut p = PropsOut::new();
    p.put("type", s)
        .put(format!("{s}.force-segments.count"), curve.segments.len())
        .put(
            format!("{s}.header.type"),
            "xy-position-force-scan-series-header",
        )
        .num(format!("{s}.header.position.x"), curve.x_m)
        .num(format!("{s}.header.position.y"), curve.y_m)
        .put(format!("{s}.header.position-index"), n);
    description(&mut p, s);
    p
}

/// `shared-data/header.properties`: the three channels' lcd-infos and the segment settings.
pub(crate) fn shared(cal: &Calibration) -> PropsOut {
    let mut p = PropsOut::new();
    p.put("lcd-infos.count", CHANNELS.len());
    p.nest(&format!("lcd-info.{LCD_PIEZO}."), &piezo_info(cal));
    p.nest(
        &format!("lcd-info.{LCD_DEFLECTION}."),
        &deflection_info(cal),
    );
    p.nest(&format!("lcd-info.{LCD_MEASURED}."), &measured_info(cal));
    p.put("force-segment-header-infos.count", STYLES.len());
    for (i, style) in STYLES.iter().enumerate() {
        p.nest(
            &format!("force-segment-header-info.{i}."),
            &segment_info(*style),
        );
    }
    p
}

/// The styles in `force-segment-header-info` order.
const STYLES: [Style; 3] = [Style::Extend, Style::Retract, Style::Pause];

/// The `force-segment-header-info` number of a style.
fn info_of(style: Style) -> usize {
    match style {
        Style::Extend => 0,
        Style::Retract => 1,
        Style::Pause => 2,
    }
}

/// A style's settings block: `settings.style`, `segment-settings.type`, feedback mode.
fn segment_info(style: Style) -> PropsOut {
    let (name, kind) = match style {
        Style::Extend => ("extend", "z-extend-force"),
        Style::Retract => ("retract", "z-retract-height"),
        Style::Pause => ("pause", "constant-height-pause"),
    };
    let mut p = PropsOut::new();
    p.put("type", "spm-force-segment-header")
        .put("approach-id", APPROACH_ID)
        .put("name.type", "standard")
        .put("name.name", format!("{name}-adhfit"))
        .put("settings.type", "combined")
        .put("settings.style", name)
        .put("settings.feedback-mode.name", "contact")
        .put("settings.segment-settings.type", kind)
        .put("settings.segment-settings.style", name);
    p
}

/// An lcd-info's channel, unit and `signedinteger` encoder (offset 0).
fn lcd_head(channel: &str, unit: &str, multiplier: f64) -> PropsOut {
    let mut p = PropsOut::new();
    p.put("type", "integer-data")
        .put("channel.type", "channel")
        .put("channel.name", channel)
        .put("unit.type", "metric-unit")
        .put("unit.unit", unit)
        .put("encoder.type", "signedinteger")
        .put("encoder.scaling.type", "linear")
        .put("encoder.scaling.style", "offsetmultiplier")
        .put("encoder.scaling.offset", "0.0")
        .num("encoder.scaling.multiplier", multiplier)
        .put("encoder.scaling.unit.type", "metric-unit")
        .put("encoder.scaling.unit.unit", unit);
    p
}

/// One conversion `conversion-set.conversion.<slot>.*`: `x = multiplier · <base> + 0`.
fn conversion(p: &mut PropsOut, slot: &str, name: &str, base: &str, m: f64, unit: &str) {
    let c = format!("conversion-set.conversion.{slot}");
    p.put(format!("{c}.name"), name)
        .put(format!("{c}.defined"), "true")
        .put(format!("{c}.type"), "simple")
        .put(format!("{c}.base-calibration-slot"), base)
        .put(format!("{c}.calibration-slot"), slot)
        .put(format!("{c}.scaling.type"), "linear")
        .put(format!("{c}.scaling.style"), "offsetmultiplier")
        .put(format!("{c}.scaling.offset"), "0.0")
        .num(format!("{c}.scaling.multiplier"), m)
        .put(format!("{c}.scaling.unit.type"), "metric-unit")
        .put(format!("{c}.scaling.unit.unit"), unit);
}

/// The conversion set's list, default and base.
fn conversions(p: &mut PropsOut, list: &str, default: &str, base: &str, base_name: &str) {
    p.put("conversion-set.conversions.list", list)
        .put("conversion-set.conversions.default", default)
        .put("conversion-set.conversions.base", base)
        .put(format!("conversion-set.conversion.{base}.name"), base_name)
        .put(format!("conversion-set.conversion.{base}.defined"), "false");
}

/// vDeflection: volts → distance (× s) → force (× k).
fn deflection_info(cal: &Calibration) -> PropsOut {
    let mut p = lcd_head("vDeflection", "V", cal.volts_per_raw());
    conversions(&mut p, "distance force", "force", "volts", "Volts");
    conversion(
        &mut p,
        "distance",
        "Distance",
        "volts",
        cal.sensitivity,
        "m",
    );
    conversion(
        &mut p,
        "force",
        "Force",
        "distance",
        cal.spring_constant,
        "N",
    );
    p
}

/// capacitiveSensorHeight: encoder in metres (`absolute`) → nominal (× 1).
fn measured_info(cal: &Calibration) -> PropsOut {
    let mut p = lcd_head("capacitiveSensorHeight", "m", cal.height_step_m());
    conversions(&mut p, "nominal", "nominal", "absolute", "Absolute height");
    conversion(&mut p, "nominal", "Nominal height", "absolute", 1.0, "m");
    p
}

/// height (piezo): volts → nominal (× [`PIEZO_M_PER_V`]) → calibrated (× 1).
fn piezo_info(cal: &Calibration) -> PropsOut {
    let mut p = lcd_head("height", "V", cal.piezo_volts_per_raw());
    conversions(&mut p, "nominal calibrated", "calibrated", "volts", "Volts");
    conversion(
        &mut p,
        "nominal",
        "Nominal height",
        "volts",
        PIEZO_M_PER_V,
        "m",
    );
    conversion(
        &mut p,
        "calibrated",
        "Calibrated height",
        "nominal",
        1.0,
        "m",
    );
    p
}

/// A segment header: its settings block, actual and settings counts and durations, first and
/// last height, time stamp, channels.
pub(crate) fn segment_header(seg: &WriteSegment<'_>, n: usize) -> PropsOut {
    let points = seg.force_n.len();
    let f = "force-segment-header";
    let (first, last) = (seg.height_m[0], seg.height_m[points - 1]);
    let mut p = PropsOut::new();
    p.put(
        format!("{f}.force-segment-header-info.*"),
        info_of(seg.style),
    )
    .put(format!("{f}.num-points"), points)
    .num(format!("{f}.duration"), seg.duration_s)
    .put(format!("{f}.time-stamp"), TIME_STAMP)
    .num(
        format!("{f}.settings.segment-settings.duration"),
        seg.duration_s,
    )
    .put(format!("{f}.settings.segment-settings.num-points"), points)
    .num(format!("{f}.settings.segment-settings.z-start"), first)
    .num(format!("{f}.settings.segment-settings.z-end"), last)
    .put(
        format!("{f}.environment.xy-scanner-position-map.xy-scanners.position-index"),
        n,
    );
    let names: Vec<&str> = CHANNELS.iter().map(|(c, _)| *c).collect();
    p.put("channels.list", names.join(" "));
    for (c, lcd) in CHANNELS {
        p.put(format!("channel.{c}.lcd-info.*"), lcd)
            .put(
                format!("channel.{c}.data.file.name"),
                format!("channels/{c}.dat"),
            )
            .put(format!("channel.{c}.data.file.format"), "raw")
            .put(format!("channel.{c}.data.num-points"), points);
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::jpk::read::properties::{parse, Raw};
    use crate::io::jpk::read::resolve::{num, resolve, text, Overrides, Sources, VDEFLECTION};

    fn b(x: f64) -> u64 {
        x.to_bits()
    }

    fn back(p: &PropsOut) -> Raw {
        parse(&p.to_bytes(COMMENT)).unwrap()
    }

    /// Every header parses back with the reader's parser, and a segment's properties resolve
    /// (JPK.md §4) to the calibration, encoders and settings written.
    #[test]
    fn headers_parse_back_and_resolve_to_what_was_written() {
        let cal = Calibration {
            spring_constant: 0.05,
            sensitivity: 6e-8,
            force_range_n: 2e-8,
            height_range_m: 5e-6,
        };
        let layout = MapLayout::centred(3, 2, 1e-6);
        let (force, height) = ([1e-9, 2e-9], [1e-7, -1e-7]);
        let seg = WriteSegment {
            style: Style::Retract,
            duration_s: 0.75,
            force_n: &force,
            height_m: &height,
        };
        let curve = WriteCurve {
            segments: &[seg],
            x_m: -1e-6,
            y_m: 5e-7,
        };
        let top = back(&map_header(&layout));
        assert_eq!(top["force-scan-map.position-pattern.grid.ilength"], "3");
        assert_eq!(top["force-scan-map.position-pattern.grid.ulength"], "3e-6");
        let (curve_h, segment, shared) = (
            back(&curve_header(&curve, 4)),
            back(&segment_header(&seg, 4)),
            back(&shared(&cal)),
        );
        assert_eq!(shared["lcd-infos.count"], "3");
        let src = Sources {
            curve: &curve_h,
            segment: &segment,
            shared: &shared,
            top: &top,
        };
        let p = resolve(&src, Overrides::default());
        let n = |k: &str| num(&p, k).unwrap_or_else(|| panic!("{k}")).to_bits();
        assert_eq!(
            n(&format!("{VDEFLECTION}.force.scaling.multiplier")),
            b(0.05)
        );
        assert_eq!(
            n(&format!("{VDEFLECTION}.distance.scaling.multiplier")),
            b(6e-8)
        );
        assert_eq!(
            n("channel.vDeflection.encoder.scaling.multiplier"),
            b(cal.volts_per_raw())
        );
        assert_eq!(
            n("channel.capacitiveSensorHeight.encoder.scaling.multiplier"),
            b(cal.height_step_m())
        );
        assert_eq!(
            text(
                &p,
                "channel.height.conversion-set.conversion.calibrated.base-calibration-slot"
            ),
            Some("nominal")
        );
        assert_eq!(
            text(&p, "force-segment-header.settings.style"),
            Some("retract")
        );
        assert_eq!(
            text(&p, "force-segment-header.settings.feedback-mode.name"),
            Some("contact")
        );
        assert_eq!(
            text(&p, "force-segment-header.time-stamp"),
            Some(TIME_STAMP)
        );
        assert_eq!(text(&p, "type"), Some("force-scan-map"));
        assert_eq!(n("force-segment-header.num-points"), b(2.0));
        assert_eq!(n("force-segment-header.duration"), b(0.75));
        assert_eq!(
            n("force-segment-header.settings.segment-settings.z-end"),
            b(-1e-7)
        );
        assert_eq!(n("force-scan-series.header.position.x"), b(-1e-6));
        assert_eq!(n("force-scan-series.header.position-index"), b(4.0));
    }
}
