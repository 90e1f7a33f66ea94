//! Drawing large series without changing their look. Both schemes work on the pixel
//! coordinates of the panel the series is drawn in (plotters' `backend_coord`), so what they
//! drop is what the figure could not show anyway:
//! - a polyline keeps, of every run of consecutive points in one pixel column, its first,
//!   lowest, highest and last point (the M4 scheme, Jugel et al. 2014): the line through them
//!   enters and leaves the column where the full line does and spans the same pixels in it;
//!   of those, the points on the straight line between their neighbours go too (a flat
//!   baseline is then a handful of points);
//! - scattered markers keep the first point of every pixel cell: a second marker in the same
//!   cell would be drawn on top of the first.

use std::collections::HashSet;

/// A point in backend pixels: x to the right, y downwards.
pub(crate) type Pixel = (i32, i32);

/// Indices (ascending) of the points of the polyline `px` that draw it at pixel resolution:
/// for every run of consecutive points in one pixel column its first, lowest, highest and
/// last point, hence every column's extremes and both ends of the line. A line whose x grows
/// (or falls) steadily keeps at most 4 points per pixel column it crosses.
pub(crate) fn polyline(px: &[Pixel]) -> Vec<usize> {
    let mut keep = Vec::new();
    let mut start = 0;
    while start < px.len() {
        let column = px[start].0;
        let end = px[start..]
            .iter()
            .position(|p| p.0 != column)
            .map_or(px.len(), |n| start + n);
        let (mut lo, mut hi) = (start, start);
        for i in start..end {
            if px[i].1 < px[lo].1 {
                lo = i;
            }
            if px[i].1 > px[hi].1 {
                hi = i;
            }
        }
        let mut run = [start, lo, hi, end - 1];
        run.sort_unstable();
        for i in run {
            if keep.last() != Some(&i) {
                keep.push(i);
            }
        }
        start = end;
    }
    keep
}

/// The points of `keep` (ascending indices into `px`) less those on the straight segment
/// between the points kept before and after them, in the same direction (repeats included):
/// the line through what is left is the same line.
pub(crate) fn straight(px: &[Pixel], keep: &[usize]) -> Vec<usize> {
    let mut out: Vec<usize> = Vec::with_capacity(keep.len());
    for (j, &i) in keep.iter().enumerate() {
        if let (Some(&a), Some(&c)) = (out.last(), keep.get(j + 1)) {
            let (a, b, c) = (px[a], px[i], px[c]);
            let (u, v) = ((b.0 - a.0, b.1 - a.1), (c.0 - b.0, c.1 - b.1));
            let cross = i64::from(u.0) * i64::from(v.1) - i64::from(u.1) * i64::from(v.0);
            let dot = i64::from(u.0) * i64::from(v.0) + i64::from(u.1) * i64::from(v.1);
            if cross == 0 && dot >= 0 {
                continue;
            }
        }
        out.push(i);
    }
    out
}

/// Indices (ascending) of the markers `px` to draw: the first of every `cell` × `cell` pixel
/// square (`cell` ≥ 1; 1 keeps one marker per pixel).
pub(crate) fn scatter(px: &[Pixel], cell: i32) -> Vec<usize> {
    let cell = cell.max(1);
    let mut seen = HashSet::new();
    (0..px.len())
        .filter(|&i| seen.insert((px[i].0.div_euclid(cell), px[i].1.div_euclid(cell))))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    /// A noisy line of `n` points across `width` pixel columns (x steadily growing), with
    /// a spike: a pseudo-random walk in y (a fixed linear congruential sequence).
    fn walk(n: usize, width: i32) -> Vec<Pixel> {
        let mut state: u64 = 12345;
        let mut y = 200i64;
        (0..n)
            .map(|i| {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                y += ((state >> 33) % 7) as i64 - 3;
                let spike = if i == n / 3 { -150 } else { 0 };
                (
                    (i as i64 * width as i64 / n as i64) as i32,
                    (y + spike) as i32,
                )
            })
            .collect()
    }

    #[test]
    fn the_polyline_keeps_every_columns_extremes_and_its_ends() {
        let width = 300;
        let px = walk(20_000, width);
        let keep = polyline(&px);
        // Every column's min and max y, computed from the raw points.
        let mut raw: BTreeMap<i32, (i32, i32)> = BTreeMap::new();
        for &(x, y) in &px {
            let e = raw.entry(x).or_insert((y, y));
            *e = (e.0.min(y), e.1.max(y));
        }
        let mut kept: BTreeMap<i32, (i32, i32)> = BTreeMap::new();
        for &i in &keep {
            let (x, y) = px[i];
            let e = kept.entry(x).or_insert((y, y));
            *e = (e.0.min(y), e.1.max(y));
        }
        assert_eq!(raw, kept);
        assert_eq!(keep.first(), Some(&0));
        assert_eq!(keep.last(), Some(&(px.len() - 1)));
        assert!(
            keep.windows(2).all(|w| w[0] < w[1]),
            "ascending, no repeats"
        );
        assert!(keep.len() <= 4 * width as usize, "{} points", keep.len());
        // The spike is kept.
        assert!(keep.contains(&(px.len() / 3)));
    }

    #[test]
    fn the_line_enters_and_leaves_each_column_where_the_full_line_does() {
        let px = walk(5_000, 120);
        let keep = polyline(&px);
        // The first and last point of every column are kept: the segments between columns
        // are those of the full line.
        for i in 1..px.len() {
            if px[i].0 != px[i - 1].0 {
                assert!(keep.contains(&(i - 1)) && keep.contains(&i), "at {i}");
            }
        }
    }

    #[test]
    fn short_and_empty_polylines_are_kept_whole() {
        assert!(polyline(&[]).is_empty());
        assert_eq!(polyline(&[(3, 4)]), vec![0]);
        assert_eq!(polyline(&[(0, 0), (1, 5), (2, 1)]), vec![0, 1, 2]);
        // Going back and forth between two columns keeps every point.
        assert_eq!(
            polyline(&[(0, 0), (1, 0), (0, 0), (1, 0)]),
            vec![0, 1, 2, 3]
        );
    }

    #[test]
    fn straight_runs_keep_their_ends_and_corners() {
        // A flat stretch, a corner, a diagonal, a repeat and a turn back.
        let px = [
            (0, 5),
            (1, 5),
            (2, 5),
            (3, 5),
            (4, 6),
            (5, 7),
            (5, 7),
            (6, 8),
            (5, 8),
            (4, 8),
        ];
        let all: Vec<usize> = (0..px.len()).collect();
        assert_eq!(straight(&px, &all), vec![0, 3, 7, 9]);
        // On the decimated walk: every dropped point lies on the segment between the points
        // kept around it.
        let walk = walk(20_000, 300);
        let m4 = polyline(&walk);
        let kept = straight(&walk, &m4);
        assert_eq!(kept.first(), m4.first());
        assert_eq!(kept.last(), m4.last());
        for w in kept.windows(2) {
            let (a, c) = (walk[w[0]], walk[w[1]]);
            for &i in m4.iter().filter(|&&i| w[0] < i && i < w[1]) {
                let b = walk[i];
                let cross = (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0);
                let inside = (a.0.min(c.0)..=a.0.max(c.0)).contains(&b.0)
                    && (a.1.min(c.1)..=a.1.max(c.1)).contains(&b.1);
                assert!(cross == 0 && inside, "{b:?} off {a:?}–{c:?}");
            }
        }
    }

    #[test]
    fn scattered_points_keep_one_per_pixel_cell() {
        // Distinct pixels are all kept.
        let distinct: Vec<Pixel> = (0..50).map(|i| (i % 10, i / 10)).collect();
        assert_eq!(scatter(&distinct, 1), (0..50).collect::<Vec<_>>());
        // Repeats of a pixel go; the first of each stays.
        let px = [(5, 5), (5, 5), (6, 5), (5, 5), (-1, -1), (6, 5)];
        assert_eq!(scatter(&px, 1), vec![0, 2, 4]);
        // 2 × 2 cells: (4, 4) and (5, 5) share one, (-1, -1) and (-2, -2) share one.
        let px = [(4, 4), (5, 5), (6, 5), (-1, -1), (-2, -2), (-3, -3)];
        assert_eq!(scatter(&px, 2), vec![0, 2, 3, 5]);
        // Every occupied cell of a dense cloud keeps a point, and only one.
        let cloud = walk(10_000, 50);
        let keep = scatter(&cloud, 1);
        let cells: HashSet<Pixel> = cloud.iter().copied().collect();
        let kept: HashSet<Pixel> = keep.iter().map(|&i| cloud[i]).collect();
        assert_eq!(keep.len(), cells.len());
        assert_eq!(kept, cells);
    }
}
