//! Heat maps of a force map: the SVG's structure (one cell per curve, colour bar, labels,
//! failed cells), its geometry (equal scale, y upwards, pitch) and its pixels rendered by resvg
//! against the colour map's definition.

use adhfit::error::Error;
use adhfit::plot::{
    heat_map_svg, viridis, write_heat_map, ColourScale, GridIndex, HeatMap, MapPoint, Mark,
    FAILED_FILL, POOR_DOT,
};
use plotters::style::RGBColor;
use resvg::tiny_skia::{Pixmap, Transform};
use resvg::usvg;

/// An `nx` × `ny` grid of pitch `pitch` [m] from (10 µm, 5 µm) with `value(column, row)`.
fn grid(
    nx: usize,
    ny: usize,
    pitch: f64,
    value: impl Fn(usize, usize) -> Option<f64>,
) -> Vec<MapPoint> {
    let mut points = Vec::new();
    for row in 0..ny {
        for column in 0..nx {
            points.push(MapPoint {
                x_m: 10e-6 + column as f64 * pitch,
                y_m: 5e-6 + row as f64 * pitch,
                grid: Some(GridIndex { column, row }),
                value: value(column, row),
                mark: Mark::None,
            });
        }
    }
    points
}

/// 8 × 6 curves 2 µm apart, E* from 1 kPa (column 0, row 0) up to 100 kPa (column 7, row 5);
/// (3, 2) has no value and (5, 4) a NaN.
fn modulus_map() -> Vec<MapPoint> {
    grid(8, 6, 2e-6, |c, r| match (c, r) {
        (3, 2) => None,
        (5, 4) => Some(f64::NAN),
        _ => Some(1e3 + (c + 8 * r) as f64 / 47.0 * 99e3),
    })
}

fn heat_map<'a>(points: &'a [MapPoint]) -> HeatMap<'a> {
    HeatMap {
        title: "E_star",
        quantity: "E*",
        unit: "Pa",
        points,
        scale: ColourScale::Linear,
    }
}

/// A cell of the SVG: its class, rectangle [px] and fill.
#[derive(Debug)]
pub(crate) struct Cell {
    pub failed: bool,
    x: f64,
    y: f64,
    pub w: f64,
    h: f64,
    pub fill: String,
}

impl Cell {
    pub(crate) fn centre(&self) -> (f64, f64) {
        (self.x + self.w / 2.0, self.y + self.h / 2.0)
    }
}

pub(crate) fn cells_of(svg: &str) -> Vec<Cell> {
    let doc = roxmltree::Document::parse(svg).expect("the SVG is well-formed XML");
    let num = |n: &roxmltree::Node, a: &str| n.attribute(a).unwrap().parse::<f64>().unwrap();
    doc.descendants()
        .filter(|n| n.has_tag_name("rect"))
        .filter(|n| {
            n.attribute("class")
                .is_some_and(|c| c.split(' ').any(|c| c == "cell"))
        })
        .map(|n| Cell {
            failed: n.attribute("class") == Some("cell failed"),
            x: num(&n, "x"),
            y: num(&n, "y"),
            w: num(&n, "width"),
            h: num(&n, "height"),
            fill: n.attribute("fill").unwrap().to_string(),
        })
        .collect()
}

/// All text of the SVG, one string per `<text>`.
pub(crate) fn texts(svg: &str) -> Vec<String> {
    let doc = roxmltree::Document::parse(svg).unwrap();
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or("").to_string())
        .collect()
}

fn hex(c: RGBColor) -> String {
    format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2)
}

/// The SVG rendered by resvg at its own size (shapes only: no fonts are loaded).
pub(crate) fn render(svg: &str) -> Pixmap {
    let tree = usvg::Tree::from_str(svg, &usvg::Options::default()).expect("usvg parses it");
    let size = tree.size().to_int_size();
    let mut pixmap = Pixmap::new(size.width(), size.height()).unwrap();
    resvg::render(&tree, Transform::default(), &mut pixmap.as_mut());
    pixmap
}

/// The colour at pixel (x, y), within `tol` per channel of `want`.
pub(crate) fn assert_pixel(p: &Pixmap, (x, y): (f64, f64), want: RGBColor, tol: u8, what: &str) {
    let c = p.pixel(x as u32, y as u32).expect("inside the image");
    let got = [c.red(), c.green(), c.blue()];
    let close = got
        .iter()
        .zip([want.0, want.1, want.2])
        .all(|(&g, w)| g.abs_diff(w) <= tol);
    assert!(close, "{what} at ({x}, {y}): {got:?}, want {want:?}");
    assert_eq!(c.alpha(), 255, "{what}: opaque");
}

#[test]
fn one_cell_per_curve_coloured_by_the_map_and_failed_ones_grey() {
    let points = modulus_map();
    let svg = heat_map_svg(&heat_map(&points)).unwrap();
    let cells = cells_of(&svg);
    assert_eq!(cells.len(), points.len());
    let values: Vec<f64> = points
        .iter()
        .filter_map(|p| p.value.filter(|v| v.is_finite()))
        .collect();
    let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    for (k, (cell, p)) in cells.iter().zip(&points).enumerate() {
        match p.value.filter(|v| v.is_finite()) {
            Some(v) => {
                assert!(!cell.failed, "cell {k}");
                assert_eq!(cell.fill, hex(viridis((v - lo) / (hi - lo))), "cell {k}");
            }
            None => {
                assert!(cell.failed, "cell {k}");
                assert_eq!(cell.fill, hex(FAILED_FILL), "cell {k}");
            }
        }
    }
    assert_eq!(cells.iter().filter(|c| c.failed).count(), 2);
    // The lowest value takes the map's first colour, the highest its last.
    assert_eq!(cells[0].fill, hex(viridis(0.0)));
    assert_eq!(cells[47].fill, hex(viridis(1.0)));

    let texts = texts(&svg);
    for want in ["E_star", "E* (kPa)", "x (µm)", "y (µm)", "failed: 2 of 48"] {
        assert!(texts.iter().any(|t| t == want), "{want:?} in {texts:?}");
    }
    // Colour bar ticks in kPa: round numbers from 1 kPa to 100 kPa.
    assert!(texts.iter().any(|t| t == "100"), "{texts:?}");

    // The colour bar: a rectangle filled by the gradient of the map's stops, low to high.
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let bar = doc
        .descendants()
        .find(|n| n.attribute("class") == Some("bar"))
        .expect("a colour bar");
    assert_eq!(bar.attribute("fill"), Some("url(#viridis)"));
    let gradient = doc
        .descendants()
        .find(|n| n.has_tag_name("linearGradient") && n.attribute("id") == Some("viridis"))
        .expect("the colour bar's gradient");
    let stops: Vec<(f64, String)> = gradient
        .children()
        .filter(|n| n.has_tag_name("stop"))
        .map(|n| {
            let offset = n.attribute("offset").unwrap().parse().unwrap();
            (offset, n.attribute("stop-color").unwrap().to_string())
        })
        .collect();
    assert!(stops.len() >= 2);
    for (offset, colour) in &stops {
        assert_eq!(*colour, hex(viridis(*offset)), "stop at {offset}");
    }
    assert_eq!(stops[0].1, hex(viridis(0.0)));
    assert_eq!(stops[stops.len() - 1].1, hex(viridis(1.0)));
}

#[test]
fn cells_are_square_adjacent_and_y_points_up() {
    let points = modulus_map();
    let cells = cells_of(&heat_map_svg(&heat_map(&points)).unwrap());
    let (a, right, up) = (&cells[0], &cells[1], &cells[8]);
    assert!((a.w - a.h).abs() < 1e-2, "square: {a:?}");
    assert!(a.w > 10.0, "cells are visible: {a:?}");
    // One pitch to the right is one cell width; one pitch up is one cell height higher.
    assert!((right.x - a.x - a.w).abs() < 1e-2, "{a:?} {right:?}");
    assert!((right.y - a.y).abs() < 1e-9);
    assert!((a.y - up.y - a.h).abs() < 1e-2, "{a:?} {up:?}");

    // A pitch of 2 µm along x and 1 µm along y: cells twice as wide as high.
    let mut points = grid(4, 8, 1e-6, |c, _| Some(c as f64));
    for p in &mut points {
        p.x_m = 2.0 * (p.x_m - 10e-6);
    }
    let cells = cells_of(&heat_map_svg(&heat_map(&points)).unwrap());
    assert!(
        (cells[0].w / cells[0].h - 2.0).abs() < 1e-3,
        "{:?}",
        cells[0]
    );
}

#[test]
fn the_pitch_comes_from_the_grid_indices_where_positions_leave_gaps() {
    // Columns 0, 2 and 5 of a 1 µm grid: the cells are 1 µm wide, not 2 µm.
    let points: Vec<MapPoint> = [0usize, 2, 5]
        .into_iter()
        .flat_map(|column| {
            (0..3).map(move |row| MapPoint {
                x_m: column as f64 * 1e-6,
                y_m: row as f64 * 1e-6,
                grid: Some(GridIndex { column, row }),
                value: Some(row as f64),
                mark: Mark::None,
            })
        })
        .collect();
    let cells = cells_of(&heat_map_svg(&heat_map(&points)).unwrap());
    let (a, b) = (&cells[0], &cells[3]);
    assert!((b.x - a.x - 2.0 * a.w).abs() < 1e-2, "{a:?} {b:?}");
    assert!((a.w - a.h).abs() < 1e-2);

    // Without indices the smallest gap between distinct positions sets it: 2 µm along x, and
    // 1 µm along y.
    let bare: Vec<MapPoint> = points
        .iter()
        .map(|p| MapPoint { grid: None, ..*p })
        .collect();
    let cells = cells_of(&heat_map_svg(&heat_map(&bare)).unwrap());
    assert!(
        (cells[0].w / cells[0].h - 2.0).abs() < 1e-3,
        "{:?}",
        cells[0]
    );
}

#[test]
fn rendered_pixels_show_the_map_colours_and_grey_for_failed_curves() {
    let points = modulus_map();
    let svg = heat_map_svg(&heat_map(&points)).unwrap();
    let cells = cells_of(&svg);
    let pixmap = render(&svg);
    // Lowest value (0, 0), highest (7, 5), one between, read from the colour map.
    assert_pixel(&pixmap, cells[0].centre(), viridis(0.0), 1, "lowest");
    assert_pixel(&pixmap, cells[47].centre(), viridis(1.0), 1, "highest");
    let (lo, hi) = (points[0].value.unwrap(), points[47].value.unwrap());
    let v = points[20].value.unwrap();
    assert_pixel(
        &pixmap,
        cells[20].centre(),
        viridis((v - lo) / (hi - lo)),
        1,
        "middle",
    );
    // Failed cells: grey beside the cross through their centre.
    for k in [3 + 8 * 2, 5 + 8 * 4] {
        let c = &cells[k];
        let (x, y) = c.centre();
        assert_pixel(&pixmap, (x + c.w / 4.0, y), FAILED_FILL, 1, "failed");
    }
    // The colour bar runs from the first colour at the bottom to the last at the top: each
    // pixel row shows the map at its centre's height.
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let bar = doc
        .descendants()
        .find(|n| n.attribute("class") == Some("bar"))
        .unwrap();
    let num = |a: &str| bar.attribute(a).unwrap().parse::<f64>().unwrap();
    let (bx, by, bw, bh) = (num("x"), num("y"), num("width"), num("height"));
    let rows = [by.ceil() + 1.0, by + bh / 2.0, (by + bh).floor() - 2.0];
    for row in rows.map(f64::floor) {
        let t = 1.0 - (row + 0.5 - by) / bh;
        assert_pixel(&pixmap, (bx + bw / 2.0, row), viridis(t), 2, "colour bar");
    }
    let (top, bottom) = (rows[0].floor(), rows[2].floor());
    assert!(1.0 - (top + 0.5 - by) / bh > 0.99 && 1.0 - (bottom + 0.5 - by) / bh < 0.01);
}

#[test]
fn a_map_without_values_is_all_failed_and_still_valid() {
    let points = grid(3, 2, 1e-6, |_, _| None);
    let svg = heat_map_svg(&heat_map(&points)).unwrap();
    let cells = cells_of(&svg);
    assert_eq!(cells.len(), 6);
    assert!(cells.iter().all(|c| c.failed && c.fill == hex(FAILED_FILL)));
    let texts = texts(&svg);
    assert!(texts.iter().any(|t| t == "failed: 6 of 6"), "{texts:?}");
    assert!(texts.iter().any(|t| t == "no values"), "{texts:?}");
    let pixmap = render(&svg);
    let (x, y) = cells[0].centre();
    assert_pixel(&pixmap, (x + cells[0].w / 4.0, y), FAILED_FILL, 1, "failed");
}

#[test]
fn prefixes_follow_the_values_and_the_span() {
    let one = |points: &[MapPoint], quantity: &str, unit: &str| {
        let map = HeatMap {
            title: quantity,
            quantity,
            unit,
            points,
            scale: ColourScale::Linear,
        };
        texts(&heat_map_svg(&map).unwrap())
    };
    // Pull-off forces of 2–8 nN on a 500 nm map (50 nm pitch).
    let forces = grid(10, 10, 50e-9, |c, r| {
        Some(2e-9 + (c * r) as f64 * 6e-9 / 81.0)
    });
    let t = one(&forces, "F_ad", "N");
    assert!(t.iter().any(|s| s == "F_ad (nN)"), "{t:?}");
    assert!(t.iter().any(|s| s == "x (nm)"), "{t:?}");
    // Contact points of −40…+60 nm on a 2 mm map.
    let points = grid(4, 4, 0.5e-3, |c, _| Some(-40e-9 + c as f64 * 100e-9 / 3.0));
    let t = one(&points, "contact point", "m");
    assert!(t.iter().any(|s| s == "contact point (nm)"), "{t:?}");
    assert!(t.iter().any(|s| s == "y (mm)"), "{t:?}");
    // A dimensionless quantity keeps its name alone.
    let t = one(&points, "e_N", "");
    assert!(t.iter().any(|s| s == "e_N"), "{t:?}");
}

#[test]
fn odd_inputs_give_a_valid_figure_and_bad_positions_named_errors() {
    let p = |x_m: f64, y_m: f64, value: Option<f64>| MapPoint {
        x_m,
        y_m,
        grid: None,
        value,
        mark: Mark::None,
    };
    let odd: Vec<(&str, Vec<MapPoint>)> = vec![
        ("one point", vec![p(3e-6, 4e-6, Some(1.0))]),
        ("one failed point", vec![p(0.0, 0.0, None)]),
        (
            "one row",
            (0..16)
                .map(|i| p(i as f64 * 1e-6, 0.0, Some(i as f64)))
                .collect(),
        ),
        (
            "one column",
            (0..5).map(|i| p(0.0, i as f64 * 1e-7, Some(1.0))).collect(),
        ),
        ("equal values", grid(3, 3, 1e-6, |_, _| Some(7.0))),
        ("all zero", grid(3, 3, 1e-6, |_, _| Some(0.0))),
        (
            "the same place twice",
            vec![p(1e-6, 1e-6, Some(1.0)), p(1e-6, 1e-6, Some(2.0))],
        ),
        (
            "infinite values",
            grid(2, 2, 1e-6, |c, _| {
                Some(if c == 0 { f64::INFINITY } else { 1.0 })
            }),
        ),
        (
            "huge values",
            grid(2, 2, 1e-6, |c, _| {
                Some(if c == 0 { -f64::MAX } else { f64::MAX })
            }),
        ),
        ("tiny map", grid(3, 3, 1e-15, |c, _| Some(c as f64))),
        ("huge map", grid(3, 3, 1e3, |c, _| Some(c as f64))),
        ("grid indices that disagree", {
            let mut g = grid(3, 3, 1e-6, |c, _| Some(c as f64));
            g[4].grid = Some(GridIndex {
                column: usize::MAX,
                row: 0,
            });
            g
        }),
    ];
    for (what, points) in &odd {
        let map = HeatMap {
            title: "<E&\"*\">",
            quantity: "E*",
            unit: "Pa",
            points,
            scale: ColourScale::Linear,
        };
        let svg = heat_map_svg(&map).unwrap_or_else(|e| panic!("{what}: {e}"));
        assert_eq!(cells_of(&svg).len(), points.len(), "{what}");
        assert!(
            texts(&svg).iter().any(|t| t == "<E&\"*\">"),
            "{what}: the title escaped"
        );
        let pixmap = render(&svg);
        assert!(pixmap.width() > 100 && pixmap.height() > 100, "{what}");
    }
    // A single curve is a square of SINGLE_CELL_M.
    let c = &cells_of(&heat_map_svg(&heat_map(&odd[0].1)).unwrap())[0];
    assert!((c.w - c.h).abs() < 1e-2 && c.w > 10.0, "{c:?}");

    let empty = heat_map_svg(&heat_map(&[]));
    assert!(matches!(empty, Err(Error::Setting { .. })), "{empty:?}");
    let mut points = grid(2, 2, 1e-6, |_, _| Some(1.0));
    points[2].x_m = f64::NAN;
    match heat_map_svg(&heat_map(&points)) {
        Err(Error::InvalidParameter { field, reason }) => {
            assert_eq!(field, "points[2].x_m");
            assert!(reason.contains("NaN"), "{reason}");
        }
        other => panic!("{other:?}"),
    }
    points[2].x_m = 0.0;
    points[1].y_m = f64::NEG_INFINITY;
    match heat_map_svg(&heat_map(&points)) {
        Err(Error::InvalidParameter { field, .. }) => assert_eq!(field, "points[1].y_m"),
        other => panic!("{other:?}"),
    }
    points[1].y_m = f64::MAX;
    points[0].y_m = -f64::MAX;
    match heat_map_svg(&heat_map(&points)) {
        Err(Error::InvalidParameter { field, .. }) => assert_eq!(field, "points"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn the_file_is_written_whole_or_not_at_all() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("E_star.svg");
    let points = modulus_map();
    write_heat_map(&path, &heat_map(&points)).unwrap();
    let svg = std::fs::read_to_string(&path).unwrap();
    assert_eq!(svg, heat_map_svg(&heat_map(&points)).unwrap());
    // A map that cannot be drawn leaves the earlier file and no temporary one.
    let err = write_heat_map(&path, &heat_map(&[]));
    assert!(err.is_err());
    assert_eq!(std::fs::read_to_string(&path).unwrap(), svg);
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    // SVG only.
    let png = dir.path().join("E_star.png");
    assert!(matches!(
        write_heat_map(&png, &heat_map(&points)),
        Err(Error::Parse { .. })
    ));
    assert!(!png.exists());
}

/// `modulus_map` with the fits of column 1 poor and of column 6 failed (their values kept).
fn marked_map() -> Vec<MapPoint> {
    let mut points = modulus_map();
    for p in &mut points {
        p.mark = match p.grid.map(|g| g.column) {
            Some(1) => Mark::Poor,
            Some(6) => Mark::Failed,
            _ => Mark::None,
        };
    }
    points
}

#[test]
fn poor_fits_are_dotted_and_failed_fits_grey_with_a_legend_entry_each() {
    let points = marked_map();
    let svg = heat_map_svg(&heat_map(&points)).unwrap();
    let cells = cells_of(&svg);
    assert_eq!(cells.len(), points.len());
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let class = |n: &roxmltree::Node| n.attribute("class").unwrap_or("").to_string();
    let rects: Vec<String> = doc
        .descendants()
        .filter(|n| n.has_tag_name("rect") && class(n).starts_with("cell"))
        .map(|n| class(&n))
        .collect();
    let dots: Vec<(f64, f64, f64)> = doc
        .descendants()
        .filter(|n| n.has_tag_name("circle") && class(n) == "mark poor")
        .map(|n| {
            let a = |k: &str| n.attribute(k).unwrap().parse::<f64>().unwrap();
            (a("cx"), a("cy"), a("r"))
        })
        .collect();
    // Column 1: poor, coloured by its value, a dot on its centre; column 6: failed, grey,
    // whatever its value; (3, 2) and (5, 4) have none: failed.
    let mut poor = 0;
    for (k, (p, (cell, class))) in points.iter().zip(cells.iter().zip(&rects)).enumerate() {
        let v = p.value.filter(|v| v.is_finite());
        match p.mark {
            Mark::Poor if v.is_some() => {
                assert_eq!(class, "cell poor", "cell {k}");
                assert!(!cell.failed && cell.fill != hex(FAILED_FILL), "cell {k}");
                let (x, y) = cell.centre();
                assert!(
                    dots.iter()
                        .any(|d| (d.0 - x).abs() < 1e-2 && (d.1 - y).abs() < 1e-2 && d.2 > 2.0),
                    "cell {k}: a dot at its centre"
                );
                poor += 1;
            }
            Mark::Failed => {
                assert!(cell.failed && cell.fill == hex(FAILED_FILL), "cell {k}")
            }
            _ if v.is_none() => assert!(cell.failed, "cell {k}"),
            _ => assert_eq!(class, "cell", "cell {k}"),
        }
    }
    assert_eq!((poor, dots.len()), (6, 6));
    let texts = texts(&svg);
    for want in ["failed: 8 of 48", "poor: 6 of 48"] {
        assert!(texts.iter().any(|t| t == want), "{want:?} in {texts:?}");
    }
    // The legend shows both marks: a crossed grey swatch and a dotted one.
    let legend = doc
        .descendants()
        .find(|n| class(n) == "legend")
        .expect("a legend");
    assert!(legend
        .descendants()
        .any(|n| n.has_tag_name("circle") && class(&n) == "mark poor-legend"));

    // Rendered: the dot is white at a poor cell's centre, its colour a quarter cell aside; a
    // failed cell is grey beside its cross.
    let pixmap = render(&svg);
    let (lo, hi) = (points[0].value.unwrap(), points[47].value.unwrap());
    for k in [1, 9, 17] {
        let (c, v) = (&cells[k], points[k].value.unwrap());
        let (x, y) = c.centre();
        assert_pixel(&pixmap, (x, y), POOR_DOT, 1, "the poor dot");
        let colour = viridis((v - lo) / (hi - lo));
        assert_pixel(
            &pixmap,
            (x + 0.4 * c.w, y),
            colour,
            1,
            "a poor cell's colour",
        );
    }
    let c = &cells[6];
    let (x, y) = c.centre();
    assert_pixel(&pixmap, (x + c.w / 4.0, y), FAILED_FILL, 1, "a failed fit");
}

#[test]
fn a_log_scale_spreads_decades_evenly_and_falls_back_to_linear_below_zero() {
    // E* of 1 kPa, 10 kPa and 100 kPa in three columns.
    let points = grid(3, 2, 1e-6, |c, _| Some(1e3 * 10f64.powi(c as i32)));
    let log = HeatMap {
        scale: ColourScale::Log,
        ..heat_map(&points)
    };
    let svg = heat_map_svg(&log).unwrap();
    let cells = cells_of(&svg);
    for (k, want) in [(0, 0.0), (1, 0.5), (2, 1.0)] {
        assert_eq!(cells[k].fill, hex(viridis(want)), "cell {k}");
    }
    let t = texts(&svg);
    assert!(t.iter().any(|s| s == "E* (kPa, log scale)"), "{t:?}");
    for tick in ["1", "10", "100"] {
        assert!(t.iter().any(|s| s == tick), "tick {tick} in {t:?}");
    }
    let pixmap = render(&svg);
    assert_pixel(&pixmap, cells[1].centre(), viridis(0.5), 1, "10 kPa");
    // The same map linear: 10 kPa is a tenth of the way up.
    let linear = cells_of(&heat_map_svg(&heat_map(&points)).unwrap());
    assert_eq!(linear[1].fill, hex(viridis(9e3 / 99e3)));

    // A value ≤ 0 cannot be drawn on a log scale: linear, and the legend says why.
    let signed = grid(3, 1, 1e-6, |c, _| Some(c as f64 - 1.0));
    let svg = heat_map_svg(&HeatMap {
        scale: ColourScale::Log,
        ..heat_map(&signed)
    })
    .unwrap();
    let cells = cells_of(&svg);
    assert_eq!(cells[1].fill, hex(viridis(0.5)));
    let t = texts(&svg);
    assert!(t.iter().any(|s| s.contains("linear scale")), "{t:?}");
    assert!(t.iter().any(|s| s == "E* (Pa)"), "{t:?}");
}
