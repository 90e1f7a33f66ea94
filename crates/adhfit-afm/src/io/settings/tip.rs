//! The tip's shape in a probe description (issue 28): `[probe] shape`, `radius_m` and
//! `half_angle_deg` (the flags `--tip`, `--radius`, `--half-angle`), validated into a
//! [`Tip`] whose force law is that of `adhfit_core::contact::tip`. The paraboloid is the
//! default; a sphere, paraboloid or cylinder needs its radius, a cone its half-opening angle
//! and a pyramid its face angle (the angle between a face and the axis, as Bilodeau 1992 and
//! nanite's `hertz_pyr3s` define it), and a size the shape does not have is refused.

use adhfit_core::contact::{positive, Tip};
use adhfit_core::error::{Error, Result};

/// The shapes as `shape` and `--tip` spell them.
pub const SHAPES: [&str; 6] = [
    "paraboloid",
    "sphere",
    "cone",
    "pyramid3",
    "pyramid4",
    "cylinder",
];

/// How the three fields are named in errors: the file's keys, or the flags that gave them.
pub(super) struct TipNames {
    pub shape: &'static str,
    pub radius: &'static str,
    pub angle: &'static str,
}

/// The tip of shape `shape` (default paraboloid), radius `radius_m` [m] and angle
/// `angle_deg` [degrees], each given or not.
pub(super) fn tip_of(
    shape: Option<&str>,
    radius_m: Option<f64>,
    angle_deg: Option<f64>,
    n: &TipNames,
) -> Result<Tip> {
    let shape = shape.unwrap_or("paraboloid");
    let radius = || -> Result<f64> {
        if angle_deg.is_some() {
            return Err(Error::param(
                n.angle,
                format!("a {shape} tip has no angle: drop it (its size is the radius)"),
            ));
        }
        let r = radius_m.ok_or_else(|| {
            Error::param(
                n.radius,
                "missing: give the probe radius [m] (--radius or probe.radius_m)",
            )
        })?;
        positive(n.radius, r)?;
        Ok(r)
    };
    let angle = |what: &str| -> Result<f64> {
        if radius_m.is_some() {
            return Err(Error::param(
                n.radius,
                format!(
                    "a {shape} tip has no radius in its force law: drop it (its size is the \
                     {what}, --half-angle or probe.half_angle_deg)"
                ),
            ));
        }
        let a = angle_deg.ok_or_else(|| {
            Error::param(
                n.angle,
                format!(
                    "missing: a {shape} tip needs its {what} [degrees] (--half-angle or \
                     probe.half_angle_deg)"
                ),
            )
        })?;
        if !(a > 0.0 && a < 90.0) {
            return Err(Error::param(
                n.angle,
                format!("the {what} must lie between 0 and 90 degrees, got {a}"),
            ));
        }
        Ok(a)
    };
    const FACE: &str = "face angle (between a face and the axis)";
    Ok(match shape {
        "paraboloid" => Tip::Paraboloid {
            radius_m: radius()?,
        },
        "sphere" => Tip::Sphere {
            radius_m: radius()?,
        },
        "cylinder" => Tip::Cylinder {
            radius_m: radius()?,
        },
        "cone" => Tip::Cone {
            half_angle_deg: angle("half-opening angle")?,
        },
        "pyramid3" => Tip::Pyramid3 {
            face_angle_deg: angle(FACE)?,
        },
        "pyramid4" => Tip::Pyramid4 {
            face_angle_deg: angle(FACE)?,
        },
        other => {
            return Err(Error::param(
                n.shape,
                format!(
                    "unknown tip shape \"{other}\": one of {}",
                    SHAPES.join(", ")
                ),
            ))
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const N: TipNames = TipNames {
        shape: "probe.shape",
        radius: "probe.radius_m",
        angle: "probe.half_angle_deg",
    };

    #[test]
    fn each_shape_takes_its_own_size() {
        assert_eq!(
            tip_of(None, Some(1e-6), None, &N).unwrap(),
            Tip::Paraboloid { radius_m: 1e-6 }
        );
        assert_eq!(
            tip_of(Some("cone"), None, Some(17.5), &N).unwrap(),
            Tip::Cone {
                half_angle_deg: 17.5
            }
        );
        assert_eq!(
            tip_of(Some("pyramid4"), None, Some(35.0), &N).unwrap(),
            Tip::Pyramid4 {
                face_angle_deg: 35.0
            }
        );
        for s in SHAPES {
            let (r, a) = match s {
                "paraboloid" | "sphere" | "cylinder" => (Some(2e-8), None),
                _ => (None, Some(20.0)),
            };
            assert_eq!(tip_of(Some(s), r, a, &N).unwrap().name(), s);
        }
    }

    #[test]
    fn a_missing_foreign_or_bad_size_is_named() {
        for (shape, r, a, field, says) in [
            ("cone", None, None, "probe.half_angle_deg", "missing"),
            (
                "cone",
                Some(1e-6),
                Some(20.0),
                "probe.radius_m",
                "no radius",
            ),
            (
                "pyramid3",
                None,
                Some(90.0),
                "probe.half_angle_deg",
                "between 0 and 90",
            ),
            ("sphere", None, None, "probe.radius_m", "missing"),
            (
                "sphere",
                Some(1e-6),
                Some(20.0),
                "probe.half_angle_deg",
                "no angle",
            ),
            ("cylinder", Some(-1.0), None, "probe.radius_m", ""),
            ("wedge", None, None, "probe.shape", "pyramid4"),
        ] {
            let e = tip_of(Some(shape), r, a, &N).unwrap_err().to_string();
            assert!(e.contains(field) && e.contains(says), "{shape}: {e}");
        }
    }
}
