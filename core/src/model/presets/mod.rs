//! Built-in robot models, each documented with its source and every
//! assumption made where the source is silent.

mod forrest;
mod itu_biped;

use super::Model;
use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};
use std::sync::OnceLock;

/// A built-in robot: its id on the wire, a one-line description and its
/// source.
#[derive(Debug, Clone, Copy)]
pub struct Preset {
    /// Identifier used on the wire (`"forrest"`).
    pub id: &'static str,
    /// What the robot is.
    pub description: &'static str,
    /// Where its numbers come from.
    pub source: &'static str,
    build: fn() -> Model,
}

/// All presets, in the order the API lists them.
pub const PRESETS: [Preset; 2] = [
    Preset {
        id: "forrest",
        description: "FORREST, a 35 kg torque-controlled biped with a ball-screw knee and a cable-driven parallel ankle (12 joints)",
        source: "Zhu & Thomas, Robotics 2023, 12, 82, Tables 1, 2 and 4",
        build: forrest::model,
    },
    Preset {
        id: "itu-biped",
        description: "ITU Biped, a 6-DoF-per-leg biped whose centre of gravity lies below its hips (12 joints)",
        source: "Şanlıtürk & Kocabaş, preprint 2024, DH Table 1; dimensions and masses chosen to match its figures",
        build: itu_biped::model,
    },
];

/// The preset called `id`, built once and shared.
pub fn preset(id: &str) -> Option<&'static Model> {
    static MODELS: [OnceLock<Model>; PRESETS.len()] = [const { OnceLock::new() }; PRESETS.len()];
    let i = PRESETS.iter().position(|p| p.id == id)?;
    Some(MODELS[i].get_or_init(PRESETS[i].build))
}

/// Rotation about x by `a` \[rad\], as a transform.
pub(crate) fn rot_x(a: f64) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::identity(), UnitQuaternion::from_axis_angle(&Vector3::x_axis(), a))
}

/// Rotation about y by `a` \[rad\], as a transform.
pub(crate) fn rot_y(a: f64) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::identity(), UnitQuaternion::from_axis_angle(&Vector3::y_axis(), a))
}

/// Rotation about z by `a` \[rad\], as a transform.
pub(crate) fn rot_z(a: f64) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::identity(), UnitQuaternion::from_axis_angle(&Vector3::z_axis(), a))
}

/// Translation by `(x, y, z)` \[m\], as a transform.
pub(crate) fn trans(x: f64, y: f64, z: f64) -> Isometry3<f64> {
    Isometry3::translation(x, y, z)
}

/// A diagonal inertia \[kg·m²\].
pub(crate) fn diag(d: [f64; 3]) -> Matrix3<f64> {
    Matrix3::from_diagonal(&Vector3::from(d))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_preset_builds_and_has_two_six_joint_legs() {
        for p in PRESETS {
            let m = preset(p.id).unwrap_or_else(|| panic!("{} does not build", p.id));
            assert_eq!(m.nq(), 12, "{}", p.id);
            for leg in m.legs() {
                assert_eq!(leg.joints.len(), 6, "{} {:?}", p.id, leg.side);
            }
        }
        assert!(preset("nope").is_none());
    }
}
