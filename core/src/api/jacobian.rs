//! `POST /v1/kinematics/jacobian`: the 6D Jacobian of a link or a named
//! frame, in one of Pinocchio's three reference frames, a batch of
//! configurations per request.
//!
//! For a frame F (a link's own frame, or a named frame) with world origin
//! `p` and orientation `R`, and the generalised velocity `ν` (fixed base:
//! `q̇`; floating base: `(v₀, ω₀, q̇)`, the world-frame linear velocity of the
//! base origin and angular velocity, the columns of the CoM Jacobian), the
//! Jacobian maps `ν` to a 6-vector `[linear; angular]`:
//! - `local_world_aligned`: `[ṗ; ω]`, world axes (the velocity of F's
//!   origin and F's angular velocity; [`crate::kinematics::frame_jacobian`]);
//! - `world`: `[ṗ − ω × p; ω]`, world axes: the spatial velocity at the
//!   world origin (Pinocchio's `WORLD`);
//! - `local`: `[Rᵀ ṗ; Rᵀ ω]`, F's own axes (Pinocchio's `LOCAL`).
//!
//! The row names are the same three conventions' definitions; as in
//! Pinocchio the linear rows come first. (Pinocchio's free-flyer columns are
//! the base's local-frame velocity; here they are world-frame, as stated.)
//! Units: m per rad (revolute columns, linear rows), 1 (angular rows of
//! revolute columns, and the base's columns), 1 m/m (prismatic columns).

use super::Ctx;
use super::Warning;
use super::kinematics::joint_vector;
use super::model::RobotRef;
use super::problem::Problem;
use super::rnea::{BaseKind, admit_states, orientation};
use super::validate::finite;
use crate::kinematics::{forward_kinematics, point_jacobian_to};
use crate::model::{Data, Model};
use nalgebra::{Isometry3, Matrix6xX, Translation3, Vector3};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Which frame the Jacobian's rows are expressed in (Pinocchio's
/// `ReferenceFrame`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum ReferenceFrame {
    /// `[ṗ − ω × p; ω]`, world axes: the spatial velocity at the world origin.
    World,
    /// `[Rᵀ ṗ; Rᵀ ω]`, the frame's own axes.
    Local,
    /// `[ṗ; ω]`, world axes: the frame origin's velocity and the angular velocity.
    #[default]
    LocalWorldAligned,
}

/// A floating base's pose in the world.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct BasePoseIn {
    /// Position of the base origin (m, world); default the world origin.
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(min_items = 3, max_items = 3))]
    pub xyz_m: [f64; 3],
    /// Orientation as roll, pitch, yaw (rad), `R = Rz(yaw) Ry(pitch) Rx(roll)`;
    /// give this or `quat_xyzw`, not both; neither is the identity.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[cfg_attr(feature = "openapi", schema(min_items = 3, max_items = 3))]
    pub rpy_rad: Option<[f64; 3]>,
    /// Orientation as a unit quaternion `[x, y, z, w]` (norm within 1e-6 of 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[cfg_attr(feature = "openapi", schema(min_items = 4, max_items = 4))]
    pub quat_xyzw: Option<[f64; 4]>,
}

/// One configuration.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct JacobianState {
    /// Joint positions by joint name (rad | m); joints not named are at 0.
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(default = json!({})))]
    pub joint_positions: BTreeMap<String, f64>,
    /// The floating base's pose; only with `"base": "floating"` (omitted:
    /// the identity).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base_pose: Option<BasePoseIn>,
}

/// Configurations whose Jacobian to compute.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[cfg_attr(feature = "openapi", schema(example = json!({
    "robot": {"preset": "forrest"},
    "link": "l_sole",
    "reference": "local",
    "states": [{"joint_positions": {"l_hip_pitch": -0.3, "l_knee": 0.6, "l_ankle_pitch": -0.3}}]
})))]
#[serde(deny_unknown_fields)]
pub struct JacobianRequest {
    /// The robot: `{"preset": "forrest"}` or `{"model": {…}}`.
    pub robot: RobotRef,
    /// A link (its own frame) or a named frame such as a sole.
    pub link: String,
    /// The reference frame of the rows (default `local_world_aligned`).
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(default = json!("local_world_aligned")))]
    pub reference: ReferenceFrame,
    /// Fixed (default; columns: the joints) or floating base (columns: the
    /// base's six, then the joints).
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(default = json!("fixed")))]
    pub base: BaseKind,
    /// The configurations, 1 to 10,000; one reply entry each, in order.
    #[cfg_attr(feature = "openapi", schema(min_items = 1, max_items = 10000))]
    pub states: Vec<JacobianState>,
}

/// The Jacobians per configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct JacobianResponse {
    /// The model's name.
    pub robot: String,
    /// Row names: `vx, vy, vz, wx, wy, wz` in the reference frame asked for.
    pub rows: Vec<String>,
    /// Column names: `base_vx … base_wz` (floating base: world-frame linear
    /// velocity of the base origin and angular velocity) then the joints.
    pub columns: Vec<String>,
    /// Per configuration, the 6 rows of the Jacobian, each one entry per column.
    pub jacobians: Vec<Vec<Vec<f64>>>,
    /// Joint positions outside their limits.
    pub warnings: Vec<Warning>,
}

/// The Jacobian of every configuration.
pub fn jacobian(req: JacobianRequest, ctx: &Ctx) -> Result<JacobianResponse, Problem> {
    let model = req.robot.resolve("/robot")?;
    let model: &Model = &model;
    let floating = req.base == BaseKind::Floating;
    let off = if floating { 0 } else { 6 };
    let n = 6 + model.nq() - off;
    let (body, placement) = match model.body_index(&req.link) {
        Some(b) => (b, Isometry3::identity()),
        None => match model.frames().iter().find(|f| f.name == req.link) {
            Some(f) => (f.body, f.placement),
            None => {
                return Err(Problem::invalid(
                    "/link",
                    format!("no link or frame '{}' in robot '{}'", req.link, model.name()),
                ));
            }
        },
    };
    admit_states(ctx, req.states.len(), 6 * n, n + 6)?;
    let mut data = Data::new(model);
    let mut full = Matrix6xX::zeros(6 + model.nq());
    let mut warnings = Vec::new();
    let mut out = Vec::with_capacity(req.states.len());
    for (i, state) in req.states.iter().enumerate() {
        ctx.cancel.check()?;
        let at = format!("/states/{i}");
        let q = joint_vector(model, &state.joint_positions, &format!("{at}/joint_positions"), &mut warnings)?;
        let base = match (floating, &state.base_pose) {
            (false, Some(_)) => {
                return Err(Problem::invalid(
                    format!("{at}/base_pose"),
                    "a fixed base is the world frame: omit base_pose, or set \"base\": \"floating\"",
                ));
            }
            (false, None) => Isometry3::identity(),
            (true, pose) => {
                let pose = pose.unwrap_or_default();
                let here = format!("{at}/base_pose");
                finite(&format!("{here}/xyz_m"), &pose.xyz_m)?;
                let rotation = orientation(pose.rpy_rad, pose.quat_xyzw, &here)?;
                Isometry3::from_parts(Translation3::from(Vector3::from(pose.xyz_m)), rotation)
            }
        };
        forward_kinematics(model, &mut data, &base, &q);
        let frame = data.body_placements[body] * placement;
        let p = frame.translation.vector;
        point_jacobian_to(model, &data, body, &p, &mut full);
        let mut rows: Vec<Vec<f64>> = (0..6).map(|_| Vec::with_capacity(n)).collect();
        for c in off..6 + model.nq() {
            let linear = Vector3::new(full[(0, c)], full[(1, c)], full[(2, c)]);
            let angular = Vector3::new(full[(3, c)], full[(4, c)], full[(5, c)]);
            let (linear, angular) = match req.reference {
                ReferenceFrame::LocalWorldAligned => (linear, angular),
                ReferenceFrame::World => (linear - angular.cross(&p), angular),
                ReferenceFrame::Local => (
                    frame.rotation.inverse_transform_vector(&linear),
                    frame.rotation.inverse_transform_vector(&angular),
                ),
            };
            for (r, v) in linear.iter().chain(angular.iter()).enumerate() {
                rows[r].push(*v);
            }
        }
        out.push(rows);
    }
    Ok(JacobianResponse {
        robot: model.name().to_string(),
        rows: ["vx", "vy", "vz", "wx", "wy", "wz"].map(String::from).to_vec(),
        columns: super::mass_matrix::BASE_COORDINATES[if floating { 0 } else { 6 }..]
            .iter()
            .map(|s| s.to_string())
            .chain(model.joints().iter().map(|j| j.name.clone()))
            .collect(),
        jacobians: out,
        warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;
    use serde_json::{Value, json};

    fn run(body: Value) -> Result<JacobianResponse, Problem> {
        jacobian(serde_json::from_value(body).unwrap(), &Ctx::detached())
    }

    /// Each reference frame's definition checked by central differences of
    /// the frame's placement along every column (h = 1e-6: truncation
    /// ≈ h² ≈ 1e-12, round-off ≈ 1e-16 / h = 1e-10, so 1e-7 catches any
    /// wrong sign, lever arm or axis, which are O(0.1)), floating base at a
    /// tilted pose, on a link (its own frame) and on a named frame (a sole).
    #[test]
    fn every_reference_frame_is_its_definition_by_finite_differences() {
        let model = crate::model::presets::preset("forrest").unwrap();
        let joints = json!({"l_hip_pitch": -0.3, "l_knee": 0.7, "l_ankle_roll": 0.1, "l_hip_yaw": 0.2});
        let (xyz, rpy) = ([0.1, -0.2, 0.9], [0.1, -0.2, 0.5]);
        let placement = |k: Option<usize>, s: f64, target: &str| {
            let mut q = vec![0.0; model.nq()];
            for (name, v) in joints.as_object().unwrap() {
                q[model.joint_index(name).unwrap()] = v.as_f64().unwrap();
            }
            let base0 = Isometry3::from_parts(
                Translation3::from(Vector3::from(xyz)),
                UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
            );
            let mut base = base0;
            match k {
                None => {}
                Some(k @ 0..3) => base.translation.vector[k] += s,
                Some(k @ 3..6) => {
                    base.rotation = UnitQuaternion::from_scaled_axis(Vector3::ith(k - 3, s)) * base0.rotation
                }
                Some(k) => q[k - 6] += s,
            }
            let mut data = Data::new(model);
            forward_kinematics(model, &mut data, &base, &q);
            match model.body_index(target) {
                Some(b) => data.body_placements[b],
                None => data.frame_placement(model, model.frames().iter().position(|f| f.name == target).unwrap()),
            }
        };
        let h = 1e-6;
        for target in ["l_calf", "l_sole"] {
            for reference in ["world", "local", "local_world_aligned"] {
                let r = run(json!({"robot": {"preset": "forrest"}, "link": target, "reference": reference,
                                   "base": "floating",
                                   "states": [{"joint_positions": joints, "base_pose": {"xyz_m": xyz, "rpy_rad": rpy}}]}))
                .unwrap();
                let jac = &r.jacobians[0];
                let here = placement(None, 0.0, target);
                assert_eq!(r.columns.len(), 6 + model.nq());
                for (k, column) in r.columns.iter().enumerate() {
                    let (plus, minus) = (placement(Some(k), h, target), placement(Some(k), -h, target));
                    let p_dot = (plus.translation.vector - minus.translation.vector) / (2.0 * h);
                    let omega = (plus.rotation * minus.rotation.inverse()).scaled_axis() / (2.0 * h);
                    let p = here.translation.vector;
                    let (linear, angular) = match reference {
                        "world" => (p_dot - omega.cross(&p), omega),
                        "local" => (
                            here.rotation.inverse_transform_vector(&p_dot),
                            here.rotation.inverse_transform_vector(&omega),
                        ),
                        _ => (p_dot, omega),
                    };
                    for (row, (want, got)) in linear.iter().chain(angular.iter()).zip(jac).enumerate() {
                        let got = got[k];
                        assert!((got - want).abs() < 1e-7, "{target} {reference} [{row}, {column}]: {got} vs {want}");
                    }
                }
            }
        }
    }

    #[test]
    fn bad_requests_are_422s_at_their_field() {
        let pointer = |body: Value| {
            let p = run(body).unwrap_err();
            serde_json::to_value(&p).unwrap()["errors"][0]["pointer"].as_str().unwrap().to_string()
        };
        assert_eq!(pointer(json!({"robot": {"preset": "forrest"}, "link": "moon", "states": [{}]})), "/link");
        assert_eq!(pointer(json!({"robot": {"preset": "forrest"}, "link": "l_sole", "states": []})), "/states");
        let fixed_pose = json!({"robot": {"preset": "forrest"}, "link": "l_sole", "states": [{"base_pose": {}}]});
        assert_eq!(pointer(fixed_pose), "/states/0/base_pose");
        let fixed = run(json!({"robot": {"preset": "forrest"}, "link": "l_sole", "states": [{}]})).unwrap();
        assert_eq!(fixed.columns.len(), 12);
    }
}
