//! The performance targets of `adhfit bench` (issue 15) and how a measured figure is judged
//! against one: [`Target`] holds what is wanted (the bound, its unit, what would close a
//! miss), [`TargetEntry`] the verdict on one measurement (the report's `target_status`).
//!
//! The factor says how far a figure is from its target in the direction that matters: for a
//! bound from above (`≤`, times and cost ratios) it is measured / target, for a bound from
//! below (`≥`, speed-ups) target / measured. Either way a factor ≤ 1 meets the target and a
//! factor of 2.5 misses it 2.5-fold.

use serde::Serialize;

/// Whether a figure meets its target.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum Status {
    /// Measured and within the target (factor ≤ 1).
    Met,
    /// Measured and outside the target (factor > 1).
    Missed,
    /// Not measured in this run (e.g. the 16 384-curve map with `--quick`).
    NotMeasured,
}

impl Status {
    /// The name in bench.json and bench.md: `met`, `missed`, `not_measured`.
    pub(crate) fn name(self) -> &'static str {
        match self {
            Status::Met => "met",
            Status::Missed => "missed",
            Status::NotMeasured => "not_measured",
        }
    }
}

/// Which way a target bounds its figure.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum Bound {
    /// The figure must be at most the target (times, cost ratios, simulation counts).
    AtMost,
    /// The figure must be at least the target (speed-ups: `peer_speedup_min`).
    AtLeast,
}

impl Bound {
    /// The relation as bench.md writes it: `≤` or `≥`.
    pub(crate) fn symbol(self) -> &'static str {
        match self {
            Bound::AtMost => "≤",
            Bound::AtLeast => "≥",
        }
    }
}

/// The unit of a figure and of its target.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum Unit {
    /// Wall time [s].
    Seconds,
    /// A ratio of two costs or times [-].
    Ratio,
    /// A number of impact simulations [-].
    Simulations,
}

impl Unit {
    /// `x` in this unit as bench.md writes it: times in µs, ms or s (three significant
    /// figures), ratios with `×`, counts as integers.
    pub(crate) fn format(self, x: f64) -> String {
        match self {
            Unit::Seconds if x < 1e-3 => format!("{:.1} µs", x * 1e6),
            Unit::Seconds if x < 1.0 => format!("{:.2} ms", x * 1e3),
            Unit::Seconds => format!("{x:.2} s"),
            Unit::Ratio => format!("{x:.2}×"),
            Unit::Simulations => format!("{x:.0}"),
        }
    }
}

/// A performance target: the figure it bounds, the bound and what would close a miss.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Target {
    /// The figure's key in bench.json's `targets` and `target_status`.
    pub key: &'static str,
    /// What is measured, for bench.md.
    pub quantity: &'static str,
    /// The target value, in `unit` [s, -, or simulations].
    pub value: f64,
    /// Which way it bounds the figure.
    pub bound: Bound,
    /// The unit of the figure and the target.
    pub unit: Unit,
    /// What would close a miss: the direction the measurements point to (issue 15).
    pub to_close: &'static str,
}

/// The verdict on one figure against its target (an entry of bench.json's `target_status`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub(crate) struct TargetEntry {
    /// The figure's key (the map's key in bench.json, not repeated inside the entry).
    #[serde(skip)]
    pub key: &'static str,
    /// What is measured.
    pub quantity: &'static str,
    /// The measured value in `unit`; `null` when not measured.
    pub measured: Option<f64>,
    /// The target value in `unit`.
    pub target: f64,
    /// `at_most` or `at_least`.
    pub bound: Bound,
    /// `seconds`, `ratio` or `simulations`.
    pub unit: Unit,
    /// `met`, `missed` or `not_measured`.
    pub status: Status,
    /// How far from the target in the direction that matters (measured / target for
    /// `at_most`, target / measured for `at_least`): ≤ 1 met, > 1 missed by that factor;
    /// `null` when not measured.
    pub factor: Option<f64>,
    /// What would close the miss; `null` unless missed.
    pub to_close: Option<&'static str>,
}

impl Target {
    /// Judges `measured` (`None`, or a value that is not finite: not measured) against the
    /// target.
    pub(crate) fn judge(&self, measured: Option<f64>) -> TargetEntry {
        let measured = measured.filter(|m| m.is_finite());
        let factor = measured.map(|m| match self.bound {
            Bound::AtMost => m / self.value,
            Bound::AtLeast => self.value / m,
        });
        let status = match factor {
            None => Status::NotMeasured,
            Some(f) if f <= 1.0 => Status::Met,
            // A NaN factor (0 / 0) cannot be said to meet the target.
            Some(_) => Status::Missed,
        };
        TargetEntry {
            key: self.key,
            quantity: self.quantity,
            measured,
            target: self.value,
            bound: self.bound,
            unit: self.unit,
            status,
            factor,
            to_close: (status == Status::Missed).then_some(self.to_close),
        }
    }
}

/// What would close a miss of the Hertz fits of real curves (bench.md's Hertz table shows
/// where their time goes).
const HERTZ_CLOSE: &str = "the search is the profile (variable projection: a scan and a root \
                           search over the contact point, the modulus and baseline in closed \
                           form), then one exact Jacobian in closed form (one pass over the \
                           points) for its check and the covariance, the curve's features \
                           read once for its start and deviation estimate, which the report's \
                           contact point reuses, and the Gram matrices through the fixed-width \
                           kernel of the normal equations (callgrind, 6000 points: 6.31 M → \
                           5.05 M instructions per fit), and depth stability without a \
                           residual evaluation where the residuals are affine in the modulus \
                           (4.62 M); what is left: the report (the predictions, the \
                           covariance, the quality terms), the profile (43 passes over the \
                           points in contact, 33 scan offsets and about 10 root steps, and the \
                           sort of its points by overlap), the data-derived start and the \
                           objective's residuals that check the profile's cost";

/// What would close a miss of the AD2 impact times.
const IMPACT_CLOSE: &str = "events are located on the dense output (Dormand–Prince's free \
                            interpolant), landed on the step map with one step aimed past that \
                            root and moved back along the flow to 1e-3 tol dt past the root \
                            (about 13 force evaluations per event besides its trial step); the \
                            marks (the tangential force's peak and zero) are reported on the \
                            interpolant without cutting the step, and the interpolant is built \
                            only for a step that crossed an event (evaluations per impact \
                            233 → 213 at 1e-4, 454 → 426 at 1e-7, the cheapest 1e-6 setting; \
                            callgrind 115 k → 96 k instructions per f64 impact at 1e-4, \
                            225 k → 178 k at 1e-7, errors 9.7e-5 and 8.6e-7); left: the trial \
                            step that finds a structural event is thrown away (landing on the \
                            interpolant instead of the map saves it but costs accuracy: 2.6e-4 \
                            at 1e-4, so that setting no longer meets 1e-4; predicting the event \
                            on the last step's interpolant, cutting the trial to end just past \
                            it and taking it as the landing when it ends within 0.3 sqrt(tol) \
                            of the step past the root cut the evaluations 213 → 199 at 1e-4 and \
                            426 → 383 at 1e-7 but raised the instructions, 18.8 M → 21.6 M per \
                            200 impacts at 1e-4, and a landing that far past F_eff = 0 let AD2's \
                            slip condition cross at the same instant, a wrong event and a wrong \
                            gradient, so it was not kept), rejected trials \
                            across the kinks of the laws at contact start, contact end and \
                            F_eff = 0 (7 at 1e-6, 8 at 1e-7; taking the event of a rejected \
                            trial whose step to the event passes the error control cut them to \
                            1–3 but raised the error at 1e-6 to 4–10 tol and saved nothing at \
                            1e-7, so it was not kept), the range h ∈ (−a_F0, 0) is stepped \
                            through (its force is the inverse-square attraction, not constant: \
                            its flight has a closed form, the radial Kepler problem, but would \
                            leave traces without samples there), and at tolerances ≥ 1e-4 the \
                            step cap of a tenth of the contact time, not the tolerance, sets the \
                            steps and the error; per evaluation about 80 instructions go to the \
                            laws and 250 to the stage sums, the error norm and the step \
                            controller's two powf per accepted step";

/// The targets of issue 15 at issue 26's values (and issue 15's batch target), in the order
/// bench.md lists them: fit_hertz_6000 ≤ 0.5 ms (and 2000 ≤ 0.5 ms, 10 000 ≤ 1 ms),
/// fit_2000 ≤ 1 ms, the QI map ≤ 5 s, the curve Jacobian ≤ 3 evaluations, the impacts
/// ≤ 10 µs (1e-6) and ≤ 6 µs (1e-4), the 6-parameter impact Jacobian ≤ 2.5 f64 impacts. The
/// peer target (each real curve ≥ 5× faster than nanite) is `bench::peers::PEER_TARGET`,
/// judged after these.
pub(crate) const TARGETS: [Target; 11] = [
    Target {
        key: "fit_hertz_6000_s",
        quantity: "Hertz fit (E, contact point, baseline), 6000-point real JPK approach",
        value: 0.5e-3,
        bound: Bound::AtMost,
        unit: Unit::Seconds,
        to_close: HERTZ_CLOSE,
    },
    Target {
        key: "fit_hertz_2000_s",
        quantity: "Hertz fit, 2000-point real JPK approach",
        value: 0.5e-3,
        bound: Bound::AtMost,
        unit: Unit::Seconds,
        to_close: HERTZ_CLOSE,
    },
    Target {
        key: "fit_hertz_10000_s",
        quantity: "Hertz fit, 10 000-point real JPK approach",
        value: 1e-3,
        bound: Bound::AtMost,
        unit: Unit::Seconds,
        to_close: HERTZ_CLOSE,
    },
    Target {
        key: "fit_2000_s",
        quantity: "adhesive fit 4 + 2 parameters, 2000-point synthetic curve",
        value: 1e-3,
        bound: Bound::AtMost,
        unit: Unit::Seconds,
        to_close: "fewer Jacobians (callgrind 22.0 M → 9.4 M instructions per fit; timed \
                   alternately at a load average of 5–6, the median of 300 fits 0.96 ms \
                   against 2.6–4.0 ms before, and adhfit bench's figure 0.76–1.28 ms against \
                   10–16 ms of the previous build in the same runs): where the retract shows the range edge, \
                   Gauss–Newton steps with the edge held (solve::profile::adhesive) take the \
                   guess (E* and k_H 10–20 % off, the contact point 60 pm) to the contact \
                   point in 6 steps (6 exact Jacobians and 7 residual evaluations, 5.1 M) in \
                   place of the robust (Cauchy) pass's 15–18 iterations, then least squares \
                   takes 3 (4 Jacobians, 3.2 M) and the report 0.9 M. What is left: the held \
                   steps also solve for E*, F_L, W and f₀, which enter linearly at fixed a_F0 \
                   and edge; variable projection (Golub–Pereyra, Kaufman's Jacobian, kept \
                   positive) would leave a 1-D search over a_F0 with one pass of the linear \
                   basis per step in place of a six-column Jacobian (a linear solve at the \
                   guessed a_F0 alone is no start: with the contact point 60 pm off it gives \
                   F_L < 0, and with F_L held a cost of 3e5 against the minimum's 918)",
    },
    Target {
        key: "batch_1024_2threads_s",
        quantity: "1024 such fits on 2 threads",
        value: 2.0,
        bound: Bound::AtMost,
        unit: Unit::Seconds,
        to_close: "cheaper single fits (the 4 + 2-parameter target above: the batch is \
                   1024 of them on two threads; 1.50–2.86 s in two runs of adhfit bench at a \
                   load average of 5, against 6.31–9.42 s before in the same runs)",
    },
    Target {
        key: "qi_map_16384_2threads_s",
        quantity: "128 × 128 QI map (1000-point curves) from its file, Hertz fits on 2 threads",
        value: 5.0,
        bound: Bound::AtMost,
        unit: Unit::Seconds,
        to_close: "cheaper Hertz fits (the real-curve targets above: the map is 16 384 of \
                   them) and less per-curve overhead in reading the map",
    },
    Target {
        key: "curve_jacobian_2000_over_eval",
        quantity: "curve Jacobian (4 + 2 coordinates), 2000 points / one f64 residual evaluation",
        value: 3.0,
        bound: Bound::AtMost,
        unit: Unit::Ratio,
        to_close: "2.20 in two runs of adhfit bench on a loaded machine (3.07–3.29 in three runs \
                   of the build before, alternated with them) since the chain rule broadcasts \
                   each point's four partial derivatives over the free columns (the slopes stored \
                   field by field, two columns a vector) instead of a dot product of 4 × 4 \
                   slopes, mostly zeros, per column, and the path walk writes its entries by \
                   extend instead of a push per point; callgrind 478 k → 400 k instructions per \
                   Jacobian against 122 k per evaluation. Left, for a margin: the path walk with \
                   its derivatives (a branch, square roots and divisions per point) and the \
                   zeroing of the 2000 × 6 buffer (4 % of the time); writing the rows as the path \
                   is walked (12 % more instructions), appending them without zeroing (a copy per \
                   row) and a list of the nonzero slopes (a read-modify-write per term: 563 k \
                   instructions) were tried and were slower",
    },
    Target {
        key: "impact_1e-6_time_s",
        quantity: "AD2 reference impact, every quantity within 1e-6",
        value: 10e-6,
        bound: Bound::AtMost,
        unit: Unit::Seconds,
        to_close: IMPACT_CLOSE,
    },
    Target {
        key: "impact_1e-4_time_s",
        quantity: "AD2 reference impact within 1e-4",
        value: 6e-6,
        bound: Bound::AtMost,
        unit: Unit::Seconds,
        to_close: IMPACT_CLOSE,
    },
    Target {
        key: "jacobian6_over_f64",
        quantity: "impact Jacobian, 6 parameters / f64 impact",
        value: 2.5,
        bound: Bound::AtMost,
        unit: Unit::Ratio,
        to_close: "dual numbers only where the parameters enter (the contact force), the step \
                   control and event location in f64 on the same steps (location is f64 already; \
                   at an event the lifted state moves along the exact step tangent of one Dual64 \
                   step instead of a second dual step): the f64 run got cheaper with the \
                   dense-output location, so the ratio is now mostly that of a dual step to an \
                   f64 step (the marks on the interpolant and the interpolant built only where an \
                   event is crossed cut the f64 impact more than the dual one: callgrind at 1e-7, \
                   1.22 M → 1.13 M instructions per 6-parameter dual impact against 225 k → 178 k \
                   per f64 impact, a ratio of 5.4 → 6.3 in instructions). At the bench's 1e-6 \
                   setting: 889 k instructions per dual impact against 143 k per f64 impact \
                   (6.2), of which the dual force and rate arithmetic about 360 k, the \
                   Dormand–Prince stage sums about 300 k and copies of dual states 74 k; a \
                   tangent linear model (f64 forces, their Jacobian applied to the sensitivities) \
                   removes the first and the copies but carries the six directions through the \
                   same stage sums: about 3.3 by that count (an estimate), so 2.5 also needs \
                   those sums cheaper (vectorised over the directions, or only over the \
                   components the parameters reach)",
    },
    Target {
        key: "critical_velocity_simulations",
        quantity: "AD2 critical velocity to 1e-9 relative: impact simulations",
        value: 8.0,
        bound: Bound::AtMost,
        unit: Unit::Simulations,
        to_close: "Newton on the stuck/rebound energy margin with its exact derivative from \
                   dual numbers, started from the closed form sqrt(2W/m_eff), instead of \
                   bisection",
    },
];

/// The target named `key`, if it is one of [`TARGETS`].
#[cfg(test)]
pub(super) fn target(key: &str) -> Option<&'static Target> {
    TARGETS.iter().find(|t| t.key == key)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t(bound: Bound) -> Target {
        Target {
            key: "x",
            quantity: "x",
            value: 2.0,
            bound,
            unit: Unit::Seconds,
            to_close: "do less",
        }
    }

    #[test]
    fn a_bound_from_above_is_met_up_to_the_target_and_missed_beyond_it() {
        let at_most = t(Bound::AtMost);
        let met = at_most.judge(Some(1.0));
        assert_eq!(met.status, Status::Met);
        approx::assert_relative_eq!(met.factor.unwrap(), 0.5);
        assert_eq!(met.to_close, None);
        assert_eq!(at_most.judge(Some(2.0)).status, Status::Met);
        let missed = at_most.judge(Some(5.0));
        assert_eq!(missed.status, Status::Missed);
        approx::assert_relative_eq!(missed.factor.unwrap(), 2.5);
        assert_eq!(missed.to_close, Some("do less"));
    }

    #[test]
    fn a_bound_from_below_takes_the_factor_the_other_way() {
        let at_least = t(Bound::AtLeast);
        let missed = at_least.judge(Some(0.5));
        assert_eq!(missed.status, Status::Missed);
        approx::assert_relative_eq!(missed.factor.unwrap(), 4.0);
        let met = at_least.judge(Some(8.0));
        assert_eq!(met.status, Status::Met);
        approx::assert_relative_eq!(met.factor.unwrap(), 0.25);
        // No speed-up at all misses by an infinite factor.
        assert_eq!(at_least.judge(Some(0.0)).status, Status::Missed);
    }

    #[test]
    fn no_figure_or_a_non_finite_one_is_not_measured() {
        for m in [None, Some(f64::NAN), Some(f64::INFINITY)] {
            let e = t(Bound::AtMost).judge(m);
            assert_eq!(e.status, Status::NotMeasured, "{m:?}");
            assert_eq!((e.measured, e.factor, e.to_close), (None, None, None));
        }
    }

    #[test]
    fn the_catalogue_holds_every_issue_15_key_once_with_a_note() {
        for key in [
            "fit_hertz_6000_s",
            "fit_2000_s",
            "qi_map_16384_2threads_s",
            "curve_jacobian_2000_over_eval",
            "impact_1e-6_time_s",
            "impact_1e-4_time_s",
            "jacobian6_over_f64",
            "critical_velocity_simulations",
        ] {
            assert_eq!(TARGETS.iter().filter(|t| t.key == key).count(), 1, "{key}");
        }
        assert!(TARGETS
            .iter()
            .all(|t| t.value > 0.0 && !t.to_close.is_empty()));
        approx::assert_relative_eq!(target("fit_hertz_6000_s").unwrap().value, 0.5e-3);
        assert!(target("nothing").is_none());
    }

    #[test]
    fn units_format_as_the_report_writes_them() {
        assert_eq!(Unit::Seconds.format(2.5e-6), "2.5 µs");
        assert_eq!(Unit::Seconds.format(3.25e-3), "3.25 ms");
        assert_eq!(Unit::Seconds.format(12.0), "12.00 s");
        assert_eq!(Unit::Ratio.format(3.456), "3.46×");
        assert_eq!(Unit::Simulations.format(32.0), "32");
    }
}
