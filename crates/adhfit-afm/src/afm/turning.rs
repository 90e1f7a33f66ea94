//! Where a curve recorded without segments turns from approach to retract (issue 28): at the
//! turning point of the actuator, the first point at which the height reaches its extreme
//! towards the sample. The instrument's own segments put the split there: JPK's retract
//! begins with the deepest piezo height (spot3-0192: the piezo height's extreme is point 2000,
//! the file's first retract point), and nanite's `correct_split_approach_retract` starts the
//! retract at its turning point likewise (on the measured height of that file, point 2006,
//! where its farthest-point search lands too).

use crate::afm::{min_max, MIN_POINTS};

/// The index of the first point at which `height` is largest, `height` oriented to grow into
/// the sample (an overlap): the first retract point of a curve split at its turning point;
/// 0 for an empty slice.
pub fn turning_point(height: &[f64]) -> usize {
    let mut at = 0;
    for (i, &x) in height.iter().enumerate() {
        if x > height[at] {
            at = i;
        }
    }
    at
}

/// The share of the approach's travel the points after a turning point must retreat by for
/// a record to count as turning back (a retract retreats most of the way; noise at the end of
/// an approach alone, or a dwell, by a few noise amplitudes).
const RETREAT: f64 = 0.25;

/// The turning point of a record without segments whose `height`, oriented to grow into the
/// sample ([`into_sample`]), goes in and comes back: the first retract point where at least
/// [`MIN_POINTS`] points lie on either side and those after it retreat by a quarter of the
/// approach's travel or more; `None` for a record that only approaches.
pub fn turns_back(height: &[f64]) -> Option<usize> {
    let turn = turning_point(height);
    let (approach, retract) = height.split_at(turn);
    let deepest = *height.get(turn)?;
    let travel = deepest - min_max(approach).0.min(deepest);
    let retreat = deepest - min_max(retract).0;
    (retract.len() >= MIN_POINTS && approach.len() >= MIN_POINTS && retreat >= RETREAT * travel)
        .then_some(turn)
}

/// A record's heights oriented to grow into the sample, as its overlaps do: `height` or its
/// negative, whichever starts nearer its low end (the approach starts away from the sample).
pub fn into_sample(height: &[f64]) -> Vec<f64> {
    let Some(&first) = height.first() else {
        return Vec::new();
    };
    let (lo, hi) = min_max(height);
    let sign = if hi - first < first - lo { -1.0 } else { 1.0 };
    height.iter().map(|&x| sign * x).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A triangle turns at its peak, the first of equal peaks; either sign of the height; an
    /// approach alone, or one whose end only jitters, does not turn back.
    #[test]
    fn a_triangle_turns_at_its_peak_and_an_approach_alone_not() {
        let tri: Vec<f64> = (0..21)
            .map(|i| f64::from(10 - (i - 10_i32).abs()))
            .collect();
        assert_eq!(turning_point(&tri), 10);
        assert_eq!(turns_back(&tri), Some(10));
        let down: Vec<f64> = tri.iter().map(|x| 5.0 - x).collect();
        assert_eq!(turns_back(&into_sample(&down)), Some(10));
        assert_eq!(
            into_sample(&down),
            tri.iter().map(|x| x - 5.0).collect::<Vec<_>>()
        );
        let mut flat = tri.clone();
        flat[11] = 10.0;
        assert_eq!(turning_point(&flat), 10);
        let ramp: Vec<f64> = (0..40).map(f64::from).collect();
        assert_eq!(turns_back(&ramp), None);
        // An approach whose last 8 points jitter by 1 % of its travel.
        let jitter: Vec<f64> = (0..40)
            .map(|i| match i {
                0..32 => f64::from(i),
                _ => 31.0 + 0.3 * f64::from(i % 2),
            })
            .collect();
        assert_eq!(turns_back(&jitter), None);
        assert_eq!(turns_back(&[]), None);
    }
}
