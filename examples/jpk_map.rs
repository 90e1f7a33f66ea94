//! Writes a small JPK force map with known values, and a JSON file of what was written, for
//! `scripts/check_jpk_writer.py` (which reads the map with afmformats and compares).
//!
//! `cargo run --release --example jpk_map -- OUT.jpk-force-map` writes `OUT.jpk-force-map`
//! and `OUT.jpk-force-map.json`.

use std::fs::File;
use std::io::BufWriter;

use adhfit::io::{Calibration, ForceMapWriter, MapLayout, Style, WriteCurve, WriteSegment};
use serde_json::json;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args()
        .nth(1)
        .ok_or("usage: jpk_map OUT.jpk-force-map")?;
    let layout = MapLayout {
        ilength: 3,
        jlength: 2,
        ulength_m: 3e-6,
        vlength_m: 2e-6,
        xcenter_m: 1e-5,
        ycenter_m: -2e-5,
    };
    let cal = Calibration {
        spring_constant: 0.05,
        sensitivity: 6e-8,
        force_range_n: 2e-8,
        height_range_m: 5e-6,
    };
    let mut map = ForceMapWriter::new(BufWriter::new(File::create(&out)?), &cal, &layout)?;
    let mut curves = Vec::new();
    for n in 0..layout.len() {
        let (i, j) = (n % layout.ilength, n / layout.ilength);
        let (x_m, y_m) = layout.cell_centre(i, j);
        // Approach 300 points, retract 200: the height falls 2 µm toward the sample and back;
        // the force is a smooth bump that differs from curve to curve.
        let seg = |len: usize, down: bool| {
            let t = |k: usize| k as f64 / (len - 1) as f64;
            let height: Vec<f64> = (0..len)
                .map(|k| {
                    let u = if down { t(k) } else { 1.0 - t(k) };
                    1e-6 - 2e-6 * u + 1e-9 * n as f64
                })
                .collect();
            let force: Vec<f64> = (0..len)
                .map(|k| {
                    let u = if down { t(k) } else { 1.0 - t(k) };
                    1e-8 * (u * u * u) * (1.0 + 0.1 * n as f64) - 3e-10 * (7.0 * u).sin()
                })
                .collect();
            (force, height)
        };
        let (fa, ha) = seg(300, true);
        let (fr, hr) = seg(200, false);
        let segments = [
            WriteSegment {
                style: Style::Extend,
                duration_s: 1.5,
                force_n: &fa,
                height_m: &ha,
            },
            WriteSegment {
                style: Style::Retract,
                duration_s: 1.0,
                force_n: &fr,
                height_m: &hr,
            },
        ];
        map.push(&WriteCurve {
            segments: &segments,
            x_m,
            y_m,
        })?;
        let (force, height) = ([fa.as_slice(), &fr].concat(), [ha.as_slice(), &hr].concat());
        curves.push(json!({
            "enum": n, "grid_index_x": i, "grid_index_y": j, "x_m": x_m, "y_m": y_m,
            "force": force, "height": height,
            "points": [300, 200], "durations": [1.5, 1.0],
        }));
    }
    map.finish()?;
    let expected = json!({
        "spring_constant": cal.spring_constant,
        "sensitivity": cal.sensitivity,
        "force_step": cal.force_step_n(),
        "height_step": cal.height_step_m(),
        "grid": {"ilength": layout.ilength, "jlength": layout.jlength,
                 "ulength": layout.ulength_m, "vlength": layout.vlength_m,
                 "xcenter": layout.xcenter_m, "ycenter": layout.ycenter_m},
        "curves": curves,
    });
    std::fs::write(format!("{out}.json"), serde_json::to_string(&expected)?)?;
    println!("wrote {out} and {out}.json ({} curves)", layout.len());
    Ok(())
}
