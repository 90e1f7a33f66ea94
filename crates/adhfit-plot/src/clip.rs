//! Cutting a polyline to a panel's rectangle (Liang–Barsky, segment by segment): plotters
//! draws whatever it is given, inside its plotting area or not, so a series reaching beyond
//! the zoom would be drawn across the margins and the panels around it.

/// A rectangle [x0, x1] × [y0, y1] in chart units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Rect {
    /// x range (x0 ≤ x1).
    pub x: (f64, f64),
    /// y range (y0 ≤ y1).
    pub y: (f64, f64),
}

impl Rect {
    /// True when `p` lies in the rectangle (edges included).
    pub(crate) fn contains(&self, p: (f64, f64)) -> bool {
        self.x.0 <= p.0 && p.0 <= self.x.1 && self.y.0 <= p.1 && p.1 <= self.y.1
    }

    /// The part of the segment a → b inside, as the parameters 0 ≤ t₀ ≤ t₁ ≤ 1 of its ends
    /// (point a + t (b − a)); `None` if it misses the rectangle.
    fn cut(&self, a: (f64, f64), b: (f64, f64)) -> Option<(f64, f64)> {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for (p, q) in [
            (-dx, a.0 - self.x.0),
            (dx, self.x.1 - a.0),
            (-dy, a.1 - self.y.0),
            (dy, self.y.1 - a.1),
        ] {
            if p == 0.0 {
                if q < 0.0 {
                    return None;
                }
            } else if p < 0.0 {
                t0 = t0.max(q / p);
            } else {
                t1 = t1.min(q / p);
            }
        }
        (t0 <= t1).then_some((t0, t1))
    }
}

/// The parts of the polyline `pts` inside `rect`, each a polyline of its own: a segment
/// that crosses the edge is cut there, so the line reaches the edge and stops. Points with
/// a non-finite coordinate break the line.
pub(crate) fn clip(pts: &[(f64, f64)], rect: Rect) -> Vec<Vec<(f64, f64)>> {
    let at = |a: (f64, f64), b: (f64, f64), t: f64| (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
    let finite = |p: &(f64, f64)| p.0.is_finite() && p.1.is_finite();
    let mut parts: Vec<Vec<(f64, f64)>> = Vec::new();
    // Whether the last part ends at the end of the previous segment, uncut.
    let mut open = false;
    for w in pts.windows(2) {
        let (a, b) = (w[0], w[1]);
        let cut = (finite(&a) && finite(&b)).then(|| rect.cut(a, b)).flatten();
        let Some((t0, t1)) = cut else {
            open = false;
            continue;
        };
        match parts.last_mut() {
            Some(part) if open && t0 <= 0.0 => part.push(at(a, b, t1)),
            _ => parts.push(vec![at(a, b, t0), at(a, b, t1)]),
        }
        open = t1 >= 1.0; // t₁ ≤ 1: the segment is uncut at its end
    }
    // A lone point inside is a part of its own (one marker's worth, drawn as nothing by a
    // line, but kept so that no point inside is lost).
    if let [p] = pts {
        if finite(p) && rect.contains(*p) {
            parts.push(vec![*p]);
        }
    }
    parts
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn same(got: &[Vec<(f64, f64)>], want: &[Vec<(f64, f64)>]) {
        assert_eq!(got.len(), want.len(), "{got:?}");
        for (g, w) in got.iter().zip(want) {
            assert_eq!(g.len(), w.len(), "{got:?}");
            for (a, b) in g.iter().zip(w) {
                assert_relative_eq!(a.0, b.0, epsilon = 1e-12);
                assert_relative_eq!(a.1, b.1, epsilon = 1e-12);
            }
        }
    }

    const WIDE: (f64, f64) = (-1e300, 1e300);

    #[test]
    fn lines_are_cut_at_the_window_edges() {
        let r = Rect {
            x: (-1.0, 1.0),
            y: WIDE,
        };
        let pts = [
            (-2.0, -2.0),
            (0.0, 0.0),
            (2.0, 2.0),
            (4.0, 4.0),
            (0.5, 0.5),
            (-4.0, 0.0),
        ];
        same(
            &clip(&pts, r),
            &[
                vec![(-1.0, -1.0), (0.0, 0.0), (1.0, 1.0)],
                vec![(1.0, 1.0), (0.5, 0.5), (-1.0, 1.0 / 3.0)],
            ],
        );
        // A segment across the whole window keeps its part in it.
        same(
            &clip(&[(-3.0, 0.0), (3.0, 6.0)], r),
            &[vec![(-1.0, 2.0), (1.0, 4.0)]],
        );
        assert!(clip(&[(5.0, 0.0), (6.0, 1.0)], r).is_empty());
    }

    #[test]
    fn lines_are_cut_at_the_top_and_bottom_too() {
        let r = Rect {
            x: (0.0, 10.0),
            y: (-1.0, 1.0),
        };
        // Up through the top, over it, back down through it, and out at the bottom.
        let pts = [(0.0, 0.0), (2.0, 4.0), (4.0, 4.0), (6.0, 0.0), (8.0, -3.0)];
        same(
            &clip(&pts, r),
            &[
                vec![(0.0, 0.0), (0.5, 1.0)],
                vec![(5.5, 1.0), (6.0, 0.0), (6.0 + 2.0 / 3.0, -1.0)],
            ],
        );
        // Wholly inside: unchanged.
        let inside = [(1.0, 0.5), (2.0, -0.5), (3.0, 0.0)];
        same(&clip(&inside, r), &[inside.to_vec()]);
    }

    #[test]
    fn non_finite_points_break_the_line_and_lone_points_stay() {
        let r = Rect {
            x: (0.0, 10.0),
            y: (0.0, 10.0),
        };
        let pts = [
            (1.0, 1.0),
            (2.0, 2.0),
            (f64::NAN, 3.0),
            (4.0, 4.0),
            (5.0, 5.0),
        ];
        same(
            &clip(&pts, r),
            &[vec![(1.0, 1.0), (2.0, 2.0)], vec![(4.0, 4.0), (5.0, 5.0)]],
        );
        same(&clip(&[(3.0, 3.0)], r), &[vec![(3.0, 3.0)]]);
        assert!(clip(&[(30.0, 3.0)], r).is_empty());
        assert!(clip(&[], r).is_empty());
    }
}
