//! The afmformats text export (`.tab`), which afmformats writes for the instrument formats it
//! reads (JPK, Asylum, …): a JSON metadata block between `# BEGIN METADATA` and `# END
//! METADATA` comment lines, a commented tab-separated column header, then rows of force [N],
//! heights [m] and the segment (0 approach, 1 retract). The tip position is height (measured,
//! else piezo) + force / spring constant (from the metadata unless given), and h = −tip.
//! Recognised by its metadata block, whatever the file's extension. The metadata also gives
//! what `adhfit info` shows: sensitivity, position (`position x`, `position y`), grid index
//! (`grid index x`, `grid index y`), segment durations (`duration approach`, `duration
//! retract`) and imaging mode, where present.

use crate::io::base::meta::ImagingMode;
use crate::io::base::options::{positive, ReadOptions};
use crate::io::text::columns::{missing, read_rows, Col, Distance, Layout};
use crate::io::text::format::{Format, Sniff, TextCurve, TextMeta};
use crate::io::text::lines::{comment, Failure, Head, Lines};

/// The comment line that opens the metadata.
const BEGIN: &str = "BEGIN METADATA";

/// The format's registry entry.
pub(crate) const FORMAT: Format = Format {
    name: "afm-tab",
    extensions: &["tab"],
    sniff,
    read,
};

/// Sure with a metadata block before the data, else not this format.
fn sniff(head: &Head) -> Sniff {
    match head.has_comment(BEGIN) {
        true => Sniff::Sure,
        false => Sniff::No,
    }
}

/// Reads the curve: the header is in the comments, the first data line is the first row.
fn read(head: Head, lines: &mut Lines<'_>, opts: &ReadOptions) -> Result<Vec<TextCurve>, Failure> {
    let pre: Vec<&str> = head.pre.iter().map(String::as_str).collect();
    let (lay, meta) = layout(&pre, opts)?;
    let rows = read_rows(&lay, head.first, lines, opts)?;
    let curves = rows.into_iter().map(|r| TextCurve {
        curve: r.curve,
        meta: meta.clone(),
    });
    Ok(curves.collect())
}

/// What the metadata says besides the spring constant (values of the wrong type are ignored:
/// they are shown, not used).
fn text_meta(meta: &serde_json::Value) -> TextMeta {
    let num = |k: &str| meta.get(k).and_then(serde_json::Value::as_f64);
    let index = |k: &str| meta.get(k)?.as_u64().and_then(|i| usize::try_from(i).ok());
    let mode = meta.get("imaging mode").and_then(serde_json::Value::as_str);
    TextMeta {
        sensitivity: num("sensitivity"),
        x: num("position x"),
        y: num("position y"),
        grid: (index("grid index x").zip(index("grid index y"))).map(|(x, y)| [x, y]),
        approach_s: num("duration approach"),
        retract_s: num("duration retract"),
        imaging_mode: mode.and_then(ImagingMode::from_name),
    }
}

/// The layout and the metadata; `pre` are the lines before the first data line.
fn layout(pre: &[&str], opts: &ReadOptions) -> Result<(Layout, TextMeta), String> {
    let is = |i: &usize, w| pre.get(*i).and_then(|l| comment(l)) == Some(w);
    let b = (0..pre.len()).find(|i| is(i, BEGIN)).unwrap_or(0);
    let e = (b..pre.len()).find(|i| is(i, "END METADATA"));
    let e = e.ok_or_else(|| format!("line {}: no \"# END METADATA\" after this line", b + 1))?;
    let strip = |l: &&str| {
        let c = l.trim_start().strip_prefix('#').unwrap_or(l);
        c.strip_prefix(' ').unwrap_or(c).to_string()
    };
    let json: Vec<String> = pre.iter().take(e).skip(b + 1).map(strip).collect();
    let meta: serde_json::Value = serde_json::from_str(&json.join("\n")).map_err(|err| {
        let full = err.to_string();
        let short = full.split(" at line ").next().unwrap_or_default();
        format!(
            "line {}: metadata is not valid JSON: {short}",
            b + 1 + err.line()
        )
    })?;
    let header = (pre.iter().enumerate().skip(e + 1).rev())
        .find_map(|(i, l)| Some((i, comment(l).filter(|c| !c.is_empty())?)));
    let (hi, header) = header.ok_or_else(|| format!("line {}: no column header follows", e + 1))?;
    let names: Vec<String> = header.split('\t').map(|n| n.trim().to_string()).collect();
    let line = hi + 1;
    let find = |want: &str| {
        let mut it = names.iter().enumerate();
        let found = it.find(|(_, n)| n.eq_ignore_ascii_case(want));
        found.map(|(idx, n)| Col::new(idx, n, 1.0))
    };
    let force = find("force").ok_or_else(|| missing(line, "\"force\" column", &names))?;
    let what = "\"height (measured)\" or \"height (piezo)\" column";
    let dist = (find("height (measured)").or_else(|| find("height (piezo)")))
        .ok_or_else(|| missing(line, what, &names))?;
    let meta_k = meta.get("spring constant").filter(|v| !v.is_null());
    if let (None, Some(v)) = (opts.spring_constant, meta_k) {
        if !v.as_f64().is_some_and(positive) {
            let l = pre.iter().position(|l| l.contains("\"spring constant\""));
            return Err(format!(
                "line {}: metadata \"spring constant\" = {v} is not a positive number [N/m] (give \
                 --spring-constant)",
                1 + l.unwrap_or(b)
            ));
        }
    }
    let k = opts.spring_constant.or(meta_k.and_then(|v| v.as_f64()));
    let k = k.ok_or_else(|| {
        format!(
            "no spring constant in the metadata (line {} to line {}) and none given; the tip \
             position = column \"{}\" + force / spring constant needs it (give --spring-constant)",
            b + 1,
            e + 1,
            dist.name
        )
    })?;
    let segment = find("segment");
    let lay = Layout {
        names,
        line,
        delim: '\t',
        dist,
        distance: Distance::Tip,
        force,
        segment,
        curve: None,
        deflection_k: Some(k),
        spring_constant: meta_k.and_then(|v| v.as_f64()),
    };
    Ok((lay, text_meta(&meta)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::curves::open::read_curve;
    use crate::io::curves::test_support::{fails, read_str};
    use adhfit_core::error::Error;
    use approx::assert_relative_eq;
    use std::path::Path;

    const EXAMPLE: &str = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/afm/force-save-example.tab"
    );

    #[test]
    fn afmformats_example() {
        let c = read_curve(Path::new(EXAMPLE)).unwrap();
        let k = 0.02230065831827453;
        assert_eq!((c.h.len(), c.lines[0]), (8400, 35));
        assert_relative_eq!(
            c.spring_constant.unwrap(),
            k,
            max_relative = 1e-16,
            epsilon = 0.0
        );
        let text = std::fs::read_to_string(EXAMPLE).unwrap();
        let rows: Vec<Vec<f64>> = (text.lines().filter(|l| !l.starts_with('#')))
            .map(|l| l.split('\t').map(|x| x.parse().unwrap()).collect())
            .collect();
        assert_eq!(c.retract_start, rows.iter().filter(|r| r[3] < 0.5).count());
        // The raw maximum is 5.31 nN: the 6 nN setpoint above the baseline of −0.66 nN.
        let fmax = c.force.iter().fold(f64::MIN, |a, &b| a.max(b));
        let above = fmax - c.force[..100].iter().sum::<f64>() / 100.0;
        assert!((5.5e-9..6.5e-9).contains(&above), "{fmax} {above}");
        let (a, _) = c.approach();
        assert!(a[a.len() - 1] > a[0]);
        assert_relative_eq!(
            c.h[0],
            -(rows[0][1] + rows[0][0] / k),
            max_relative = 1e-15,
            epsilon = 0.0
        );
    }

    #[test]
    fn afmformats_piezo_and_spring_constant() {
        let mut s = "# BEGIN METADATA\n# {\"n\": 12}\n# END METADATA\n#\n".to_string();
        s += "# force\theight (piezo)\tsegment\n";
        for i in 0..12 {
            s += &format!(
                "{}e-9\t{}e-6\t{}\n",
                i % 6,
                if i < 6 { 10 - i } else { i - 1 },
                i / 6
            );
        }
        fails! {
            s => "no spring constant|--spring-constant|column \"height (piezo)\"";
            s.replace("12}", "12") => "line 2: metadata is not valid JSON";
            s.replace("# END METADATA", "#") => "line 1: no \"# END METADATA\"";
            s.replace("\"n\": 12", "\"spring constant\": \"x\"") => "line 2: metadata \"spring";
            s.replace("force\t", "f\t") => "line 5: no \"force\" column|\"f\", \"height";
        }
        let opts = |k| ReadOptions {
            spring_constant: Some(k),
            ..ReadOptions::default()
        };
        let c = read_str(&s, &opts(0.02)).unwrap();
        assert_eq!((c.retract_start, c.spring_constant), (6, Some(0.02)));
        assert_relative_eq!(c.h[1], -(9e-6 + 1e-9 / 0.02));
        let e = read_str(&s, &opts(-1.0));
        assert!(matches!(e, Err(Error::InvalidParameter { .. })));
    }
}
