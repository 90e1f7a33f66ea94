//! What each of the impact figures plots: the quantities on its axes ([`Figure`], the seven
//! [`FIGURES`]), their SI prefixes, the samples drawn (the interaction's window, in contact
//! only where δ is involved), the runs' colours and the characteristic points marked.

use plotters::style::RGBColor;

use adhfit_core::impact::Recording;

/// A quantity on an axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Axis {
    Time,
    Overlap,
    NormalForce,
    TangentialForce,
    Displacement,
}

impl Axis {
    /// The recorded values of the quantity [SI].
    pub(super) fn values(self, r: &Recording) -> &[f64] {
        match self {
            Axis::Time => &r.t,
            Axis::Overlap => &r.h,
            Axis::NormalForce => &r.f_n,
            Axis::TangentialForce => &r.f_t,
            Axis::Displacement => &r.delta,
        }
    }

    /// The axis label: the quantity and its SI unit.
    pub(super) fn label(self) -> (&'static str, &'static str) {
        match self {
            Axis::Time => ("time t", "s"),
            Axis::Overlap => ("overlap h", "m"),
            Axis::NormalForce => ("normal force F_N", "N"),
            Axis::TangentialForce => ("tangential force F_T", "N"),
            Axis::Displacement => ("tangential displacement δ", "m"),
        }
    }
}

/// One figure of the set: its file name (with `--plot-dir`) and what it plots.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Figure {
    /// File name in a figure directory.
    pub file: &'static str,
    /// Caption.
    pub title: &'static str,
    /// The quantity along x.
    pub(super) x: Axis,
    /// The quantity along y.
    pub(super) y: Axis,
}

impl Figure {
    /// Whether the figure shows the contact only (it involves δ, or F_T against F_N, whose
    /// meaning is the contact's stick/slip path).
    pub(super) fn contact_only(&self) -> bool {
        self.x == Axis::Displacement
            || self.y == Axis::Displacement
            || (self.x == Axis::NormalForce && self.y == Axis::TangentialForce)
    }

    /// Whether the figure draws the Coulomb cone (F_T against F_N).
    pub(super) fn cone(&self) -> bool {
        self.y == Axis::TangentialForce && self.x == Axis::NormalForce
    }
}

/// The seven figures, in the paper's order.
pub const FIGURES: [Figure; 7] = [
    Figure {
        file: "f_n_t.svg",
        title: "normal force F_N(t)",
        x: Axis::Time,
        y: Axis::NormalForce,
    },
    Figure {
        file: "h_t.svg",
        title: "overlap h(t)",
        x: Axis::Time,
        y: Axis::Overlap,
    },
    Figure {
        file: "f_n_h.svg",
        title: "force–overlap loop F_N(h)",
        x: Axis::Overlap,
        y: Axis::NormalForce,
    },
    Figure {
        file: "f_t_t.svg",
        title: "tangential force F_T(t)",
        x: Axis::Time,
        y: Axis::TangentialForce,
    },
    Figure {
        file: "delta_t.svg",
        title: "tangential displacement δ(t)",
        x: Axis::Time,
        y: Axis::Displacement,
    },
    Figure {
        file: "f_t_delta.svg",
        title: "F_T(δ)",
        x: Axis::Displacement,
        y: Axis::TangentialForce,
    },
    Figure {
        file: "f_t_f_n.svg",
        title: "F_T against F_N, Coulomb cone ±µF_eff dashed",
        x: Axis::NormalForce,
        y: Axis::TangentialForce,
    },
];

/// Scale factor and SI prefix that bring `max_abs` into [1, 1000).
pub(super) fn prefix(max_abs: f64) -> (f64, &'static str) {
    // (smallest value of the prefix's range, factor that converts SI to it, prefix)
    const P: [(f64, f64, &str); 9] = [
        (1e-18, 1e18, "a"),
        (1e-15, 1e15, "f"),
        (1e-12, 1e12, "p"),
        (1e-9, 1e9, "n"),
        (1e-6, 1e6, "µ"),
        (1e-3, 1e3, "m"),
        (1.0, 1.0, ""),
        (1e3, 1e-3, "k"),
        (1e6, 1e-6, "M"),
    ];
    if !(max_abs.is_finite() && max_abs > 0.0) {
        return (1.0, "");
    }
    let (_, f, p) = P
        .iter()
        .rev()
        .find(|(lo, _, _)| max_abs >= *lo)
        .copied()
        .unwrap_or(P[0]);
    (f, p)
}

/// Indices of the interaction: from the step before the particle enters the attraction
/// range to the step after it last leaves it (all samples if it never enters).
pub(super) fn window(r: &Recording) -> std::ops::Range<usize> {
    match (
        r.in_range.iter().position(|&x| x),
        r.in_range.iter().rposition(|&x| x),
    ) {
        (Some(a), Some(b)) => a.saturating_sub(1)..(b + 2).min(r.t.len()),
        _ => 0..r.t.len(),
    }
}

/// The index ranges to draw as connected lines: the whole window, or with `contact_only`
/// each stretch of consecutive samples in contact (δ exists only there).
pub(super) fn segments(r: &Recording, contact_only: bool) -> Vec<std::ops::Range<usize>> {
    let w = window(r);
    if !contact_only {
        return vec![w];
    }
    let mut out = Vec::new();
    let mut from = None;
    for i in w.clone() {
        match (r.contact[i], from) {
            (true, None) => from = Some(i),
            (false, Some(a)) => {
                out.push(a..i);
                from = None;
            }
            _ => {}
        }
    }
    if let Some(a) = from {
        out.push(a..w.end);
    }
    out
}

/// Line colour of the k-th run: AnD, AD1, AD2 as in the paper's figures, then a palette.
pub(super) fn colour(r: &Recording, k: usize) -> RGBColor {
    match r.model.as_str() {
        "AnD" => RGBColor(30, 30, 30),
        "AD1" => RGBColor(40, 90, 200),
        "AD2" => RGBColor(200, 50, 40),
        _ => [
            RGBColor(30, 140, 60),
            RGBColor(150, 60, 170),
            RGBColor(220, 130, 20),
        ][k % 3],
    }
}

/// Where time `t` falls in the samples of `r`: the index `i` and weight `w` of the linear
/// interpolation between samples `i` and `i + 1` (`None` outside the recorded times).
fn bracket(r: &Recording, t: f64) -> Option<(usize, f64)> {
    let n = r.t.len();
    if n == 0 || !(r.t[0]..=r.t[n - 1]).contains(&t) {
        return None;
    }
    // The last sample at or before t (events are samples, so a point's time is one).
    let i =
        r.t.partition_point(|&s| s <= t)
            .saturating_sub(1)
            .min(n - 1);
    if i + 1 >= n || r.t[i + 1] <= r.t[i] {
        return Some((i, 0.0));
    }
    Some((i, (t - r.t[i]) / (r.t[i + 1] - r.t[i])))
}

/// The characteristic points of `r` to mark in figure `fig`: letter and (x, y) in SI. In a
/// contact-only figure only the points in contact (δ and the cone exist only there).
pub(super) fn marked(r: &Recording, fig: &Figure) -> Vec<(&'static str, f64, f64)> {
    let value = |a: Axis, i: usize, w: f64| {
        let v = a.values(r);
        let (x, next) = (*v.get(i)?, v.get(i + 1));
        Some(x + w * (next.copied().unwrap_or(x) - x))
    };
    r.points
        .iter()
        .filter_map(|m| {
            let (i, w) = bracket(r, m.t)?;
            let touching = r.contact[i] || r.contact.get(i + 1).is_some_and(|&c| c);
            if fig.contact_only() && !touching {
                return None;
            }
            Some((m.label, value(fig.x, i, w)?, value(fig.y, i, w)?))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prefixes_bring_values_into_one_to_a_thousand() {
        assert_eq!(prefix(3.2e-9), (1e9, "n"));
        assert_eq!(prefix(1e-6), (1e6, "µ"));
        assert_eq!(prefix(999.0), (1.0, ""));
        assert_eq!(prefix(0.0), (1.0, ""));
        let (f, p) = prefix(4.5e-20);
        assert_eq!((f, p), (1e18, "a"));
    }

    #[test]
    fn contact_segments_split_where_the_contact_ends() {
        let r = Recording {
            t: (0..7).map(f64::from).collect(),
            in_range: vec![true; 7],
            contact: vec![false, true, true, false, true, true, false],
            ..Recording::default()
        };
        assert_eq!(segments(&r, true), vec![1..3, 4..6]);
        assert_eq!(segments(&r, false), vec![0..7]);
    }

    #[test]
    fn marks_sit_on_the_curve_at_their_times() {
        use adhfit_core::impact::Mark;
        let r = Recording {
            t: vec![0.0, 1.0, 2.0, 3.0],
            h: vec![-1.0, 1.0, 3.0, -1.0],
            f_n: vec![0.0, 10.0, 30.0, 0.0],
            f_t: vec![0.0, 1.0, -1.0, 0.0],
            contact: vec![false, true, true, false],
            in_range: vec![true; 4],
            points: vec![
                Mark { label: "L", t: 1.0 },
                Mark { label: "U", t: 1.5 },
                Mark { label: "D", t: 3.0 },
                Mark { label: "X", t: 9.0 },
            ],
            ..Recording::default()
        };
        let h_t = &FIGURES[1];
        assert_eq!(
            marked(&r, h_t),
            [("L", 1.0, 1.0), ("U", 1.5, 2.0), ("D", 3.0, -1.0)]
        );
        // F_T against F_N is drawn in contact only: D (after the contact) is not marked.
        let cone = &FIGURES[6];
        let labels: Vec<&str> = marked(&r, cone).iter().map(|m| m.0).collect();
        assert_eq!(labels, ["L", "U"]);
    }

    #[test]
    fn the_window_spans_the_interaction() {
        let r = Recording {
            t: (0..6).map(f64::from).collect(),
            in_range: vec![false, false, true, true, false, false],
            ..Recording::default()
        };
        assert_eq!(window(&r), 1..5);
        let never = Recording {
            t: vec![0.0, 1.0],
            in_range: vec![false, false],
            ..Recording::default()
        };
        assert_eq!(window(&never), 0..2);
    }
}
