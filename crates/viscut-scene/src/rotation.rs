//! An object's rotation as the scene file writes it (issue 15; docs/DESIGN.md,
//! "Rotation").
//!
//! Y is up. Three forms, all in degrees:
//!
//! - `rotation = 30`: about +Y, right-handed — counter-clockwise seen from above, +X
//!   towards −Z at 90° (the sense of `environment.rotation`, Mitsuba 3's
//!   `rotate([0, 1, 0], angle)` and Blender's Z-up turn about its vertical axis);
//! - `rotation = { axis = [1, 0, 0], degrees = 90 }`: about an axis through the object
//!   frame's origin, right-handed;
//! - `rotation = { euler = [x, y, z] }`: about the world's X, then Y, then Z axes
//!   (R = R_z · R_y · R_x).
//!
//! The rotation turns the object about its frame's origin and is applied before the
//! translation: world = R p + t.

use glam::{Quat, Vec3};
use serde::{Deserialize, Serialize};

/// An object's rotation in the scene file.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged, deny_unknown_fields)]
pub enum RotationSpec {
    /// Degrees about +Y.
    Yaw(f32),
    /// Degrees about an axis.
    Axis {
        /// The axis (not necessarily unit length, not zero).
        axis: [f32; 3],
        /// The angle, degrees.
        degrees: f32,
    },
    /// Degrees about the world's X, then Y, then Z.
    Euler {
        /// The three angles.
        euler: [f32; 3],
    },
}

impl RotationSpec {
    /// The rotation about +Y by `degrees`.
    pub fn yaw(degrees: f32) -> Self {
        Self::Yaw(degrees)
    }

    /// Checks the numbers: finite angles, a nonzero finite axis.
    pub fn validate(&self) -> Result<(), String> {
        let finite = |v: f32| v.is_finite() && v.abs() <= 1e6;
        match self {
            Self::Yaw(d) if !finite(*d) => Err(format!("angle must be finite, got {d}")),
            Self::Axis { axis, degrees } => {
                let a = Vec3::from(*axis);
                if !finite(*degrees) {
                    Err(format!("angle must be finite, got {degrees}"))
                } else if !(a.is_finite() && a.length() >= 1e-6 && a.length().is_finite()) {
                    Err(format!("the axis must be finite and nonzero, got {axis:?}"))
                } else {
                    Ok(())
                }
            }
            Self::Euler { euler } if euler.iter().any(|d| !finite(*d)) => {
                Err(format!("angles must be finite, got {euler:?}"))
            }
            _ => Ok(()),
        }
    }

    /// The rotation as a unit quaternion.
    pub fn to_quat(&self) -> Quat {
        match *self {
            Self::Yaw(d) => Quat::from_rotation_y(d.to_radians()),
            Self::Axis { axis, degrees } => {
                Quat::from_axis_angle(Vec3::from(axis).normalize(), degrees.to_radians())
            }
            Self::Euler { euler: [x, y, z] } => {
                Quat::from_rotation_z(z.to_radians())
                    * Quat::from_rotation_y(y.to_radians())
                    * Quat::from_rotation_x(x.to_radians())
            }
        }
        .normalize()
    }

    /// Whether the rotation is about +Y only.
    pub fn is_upright(&self) -> bool {
        viscut_core::rotate::yaw_of(self.to_quat()).is_some()
    }

    /// The scene-file form of a rotation: a yaw in degrees where it is one, else an axis
    /// and angle.
    pub fn from_quat(q: Quat) -> Option<Self> {
        // Within float rounding of no turn (glam's `is_near_identity` allows 0.16°).
        if q.w.abs() >= 1.0 - 1e-12 || q.xyz().length() <= 1e-9 {
            return None;
        }
        if let Some(a) = viscut_core::rotate::yaw_of(q) {
            return Some(Self::Yaw(round(a.to_degrees())));
        }
        let (axis, angle) = q.to_axis_angle();
        Some(Self::Axis {
            axis: axis.to_array(),
            degrees: angle.to_degrees(),
        })
    }
}

/// Degrees rounded to 1e-4, so that a saved yaw reads as typed.
fn round(d: f32) -> f32 {
    (d * 1e4).round() / 1e4
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Deserialize)]
    struct Doc {
        rotation: RotationSpec,
    }

    fn parse(s: &str) -> RotationSpec {
        toml::from_str::<Doc>(s).expect("parses").rotation
    }

    #[test]
    fn the_three_forms_parse_and_agree() {
        let yaw = parse("rotation = 90");
        let axis = parse("rotation = { axis = [0, 2, 0], degrees = 90 }");
        let euler = parse("rotation = { euler = [0, 90, 0] }");
        for r in [yaw, axis, euler] {
            // +X to −Z at 90° about +Y.
            let x = r.to_quat() * Vec3::X;
            assert!((x - Vec3::NEG_Z).length() < 1e-6, "{r:?}: {x}");
            assert!(r.is_upright());
        }
        let tipped = parse("rotation = { euler = [90, 0, 30] }");
        assert!(!tipped.is_upright());
        // X first, then Z.
        let q = tipped.to_quat();
        let want =
            Quat::from_rotation_z(30f32.to_radians()) * Quat::from_rotation_x(90f32.to_radians());
        assert!(q.abs_diff_eq(want, 1e-6));
    }

    #[test]
    fn bad_numbers_are_refused() {
        assert!(
            parse("rotation = { axis = [0, 0, 0], degrees = 3 }")
                .validate()
                .is_err()
        );
        assert!(RotationSpec::Yaw(f32::NAN).validate().is_err());
        assert!(
            parse("rotation = { euler = [1e9, 0, 0] }")
                .validate()
                .is_err()
        );
        assert!(
            parse("rotation = { axis = [1e30, 1e30, 0], degrees = 3 }")
                .validate()
                .is_err()
        );
        assert!(toml::from_str::<Doc>("rotation = { axes = [0, 1, 0] }").is_err());
    }

    #[test]
    fn a_saved_rotation_reads_back() {
        for r in [
            RotationSpec::Yaw(37.5),
            RotationSpec::Axis {
                axis: [1.0, 0.0, 0.0],
                degrees: 30.0,
            },
        ] {
            let back = RotationSpec::from_quat(r.to_quat()).expect("not the identity");
            assert!(
                back.to_quat().abs_diff_eq(r.to_quat(), 1e-5),
                "{r:?} → {back:?}"
            );
        }
        assert_eq!(RotationSpec::from_quat(Quat::IDENTITY), None);
    }
}
