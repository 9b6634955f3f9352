//! `POST /v1/dynamics/rnea`: inverse dynamics of given states, the
//! primitive `τ = RNEA(q, q̇, q̈)` (Featherstone, *Rigid Body Dynamics
//! Algorithms*, 2008, §5.3; [`crate::dynamics::rnea`]), fixed or floating
//! base, a batch of states per request.
//!
//! # Conventions on the wire
//!
//! - Joint positions, velocities and accelerations by joint name (rad,
//!   rad/s, rad/s² for a revolute joint; m, m/s, m/s² for a prismatic one);
//!   joints not named are 0. The joints are the model's independent
//!   coordinates (`model.joints()`): a mimic joint follows its source and is
//!   not named.
//! - Fixed base (`"base": "fixed"`): the base frame is the world frame and
//!   does not move; gravity acts along its −z.
//! - Floating base (`"base": "floating"`): each state's `base_motion` gives
//!   the base pose in the world (position of the base origin, orientation as
//!   roll–pitch–yaw `R = Rz(yaw) Ry(pitch) Rx(roll)` or a unit quaternion
//!   `[x, y, z, w]`), the **world-frame** linear velocity `v₀` of the base
//!   origin and angular velocity `ω₀`, and their **classical** time
//!   derivatives `a₀ = v̇₀` (the second derivative of the origin's world
//!   position) and `ω̇₀` ([`crate::dynamics::BaseMotion`]). Pinocchio's
//!   free-flyer `v`, `a` are these in the local base frame with the spatial
//!   acceleration: `v = (Rᵀ v₀, Rᵀ ω₀)`, `a = (Rᵀ (a₀ − ω₀ × v₀), Rᵀ ω̇₀)`.
//! - External wrenches: on a link, the force and the moment about the
//!   link's frame origin; on a named frame (a sole), about the frame's
//!   origin; both in **world** axes, acting on the robot.
//! - Gravity `g⃗ = −g ẑ` (world), `g` in [0, 100] m/s².
//!
//! The reply, per state: each joint's effort (N·m about a revolute axis, N
//! along a prismatic one, the effort the drive applies along +q), and the
//! base wrench — the wrench that must act on the base from outside for the
//! motion to happen (the mount's wrench for a fixed base; for a floating
//! base the residual, zero when the external wrenches are the ones the
//! motion needs) — about the base origin, in world axes and in the base's
//! own axes (the latter is Pinocchio's first six entries of `rnea`'s `tau`
//! for a free-flyer: force, then moment).

use super::Ctx;
use super::kinematics::{joint_values, joint_vector};
use super::limits::{MAX_BATCH_STATES, MAX_OUTPUT_VALUES, admit_output, output_values};
use super::memory::Work;
use super::model::RobotRef;
use super::problem::Problem;
use super::units::Unit;
use super::validate::finite;
use super::{Warning, dynamics::gravity};
use crate::dynamics::{
    BaseMotion, BodyWrench, ExternalWrench, RneaData, SpatialWrench, forward_motion, rnea_backward_with_body_wrenches,
};
use crate::model::{Data, Model};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// How the base is held.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum BaseKind {
    /// The base frame is the world frame and does not move.
    #[default]
    Fixed,
    /// The base moves as each state's `base_motion` says.
    Floating,
}

/// A floating base's pose, velocity and classical acceleration, all in the
/// world frame.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct BaseMotionIn {
    /// Position of the base origin (m, world); default the world origin.
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(min_items = 3, max_items = 3))]
    pub xyz_m: [f64; 3],
    /// Orientation as fixed-axis roll, pitch, yaw (rad):
    /// `R = Rz(yaw) Ry(pitch) Rx(roll)`. Give this or `quat_xyzw`, not both;
    /// neither is the identity.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[cfg_attr(feature = "openapi", schema(min_items = 3, max_items = 3))]
    pub rpy_rad: Option<[f64; 3]>,
    /// Orientation as a unit quaternion `[x, y, z, w]` (norm within 1e-6
    /// of 1; normalised before use).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[cfg_attr(feature = "openapi", schema(min_items = 4, max_items = 4))]
    pub quat_xyzw: Option<[f64; 4]>,
    /// Linear velocity of the base origin `v₀` (m/s, world); default 0.
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(min_items = 3, max_items = 3))]
    pub linear_velocity_mps: [f64; 3],
    /// Angular velocity of the base `ω₀` (rad/s, world); default 0.
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(min_items = 3, max_items = 3))]
    pub angular_velocity_radps: [f64; 3],
    /// Classical linear acceleration of the base origin `a₀ = v̇₀`, the
    /// second time derivative of its world position (m/s², world; not the
    /// spatial acceleration); default 0.
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(min_items = 3, max_items = 3))]
    pub linear_acceleration_mps2: [f64; 3],
    /// Angular acceleration of the base `ω̇₀` (rad/s², world); default 0.
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(min_items = 3, max_items = 3))]
    pub angular_acceleration_radps2: [f64; 3],
}

/// A wrench the environment applies to the robot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct ExternalWrenchIn {
    /// A link (the moment is about its frame origin) or a named frame such
    /// as a sole (about the frame's origin); links and frames share one
    /// namespace.
    pub link: String,
    /// Force on the robot (N, world axes).
    #[cfg_attr(feature = "openapi", schema(min_items = 3, max_items = 3))]
    pub force_n: [f64; 3],
    /// Moment on the robot about the link's or frame's origin (N·m, world
    /// axes); default 0.
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(min_items = 3, max_items = 3))]
    pub moment_nm: [f64; 3],
}

/// One state of the robot.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct RneaState {
    /// Joint positions by joint name (rad | m); joints not named are at 0.
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(default = json!({})))]
    pub joint_positions: BTreeMap<String, f64>,
    /// Joint velocities by joint name (rad/s | m/s); joints not named are 0.
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(default = json!({})))]
    pub joint_velocities: BTreeMap<String, f64>,
    /// Joint accelerations by joint name (rad/s² | m/s²); joints not named
    /// are 0.
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(default = json!({})))]
    pub joint_accelerations: BTreeMap<String, f64>,
    /// The floating base's motion (world frame); only with
    /// `"base": "floating"`, where omitting it puts the base at the world
    /// origin, at rest.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base_motion: Option<BaseMotionIn>,
    /// Wrenches the environment applies (contacts, pushes, loads).
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(default = json!([])))]
    pub external_wrenches: Vec<ExternalWrenchIn>,
}

/// States whose joint efforts to compute.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[cfg_attr(feature = "openapi", schema(example = json!({
    "robot": {"preset": "forrest"},
    "base": "floating",
    "states": [{
        "joint_positions": {"l_hip_pitch": -0.3, "l_knee": 0.6, "l_ankle_pitch": -0.3},
        "joint_velocities": {"l_knee": 1.0},
        "joint_accelerations": {"l_knee": -2.0},
        "base_motion": {"xyz_m": [0.0, 0.0, 0.9], "rpy_rad": [0.0, 0.0, 0.0],
                        "linear_velocity_mps": [0.3, 0.0, 0.0]},
        "external_wrenches": [{"link": "l_sole", "force_n": [0.0, 0.0, 300.0]}]
    }]
})))]
#[serde(deny_unknown_fields)]
pub struct RneaRequest {
    /// The robot: `{"preset": "forrest"}` or `{"model": {…}}`.
    pub robot: RobotRef,
    /// Fixed (default) or floating base.
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(default = json!("fixed")))]
    pub base: BaseKind,
    /// Gravity (m/s², along world −z), in [0, 100], default 9.80665.
    #[serde(default = "crate::standard_gravity")]
    #[cfg_attr(feature = "openapi", schema(default = crate::standard_gravity, minimum = 0.0, maximum = 100.0))]
    pub gravity_mps2: f64,
    /// The states, 1 to 10,000; one reply entry each, in order.
    #[cfg_attr(feature = "openapi", schema(min_items = 1, max_items = 10000))]
    pub states: Vec<RneaState>,
}

/// A force and a moment.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct WrenchOut {
    /// Force (N).
    #[cfg_attr(feature = "openapi", schema(min_items = 3, max_items = 3))]
    pub force_n: [f64; 3],
    /// Moment (N·m).
    #[cfg_attr(feature = "openapi", schema(min_items = 3, max_items = 3))]
    pub moment_nm: [f64; 3],
}

impl From<SpatialWrench> for WrenchOut {
    fn from(w: SpatialWrench) -> WrenchOut {
        WrenchOut { force_n: w.force.into(), moment_nm: w.moment.into() }
    }
}

/// The efforts of one state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct RneaStateOut {
    /// Joint efforts, in the order of `joints`: the torque (N·m) or force
    /// (N) the drive applies along +q.
    pub effort: Vec<f64>,
    /// The wrench that must act on the base from outside for this motion,
    /// about the base origin, world axes: the mount's for a fixed base, the
    /// residual for a floating one (zero when the external wrenches are the
    /// ones the motion needs).
    pub base_wrench: WrenchOut,
    /// The same wrench in the base's own axes (Pinocchio's first six
    /// entries of a free-flyer's `tau`).
    pub base_wrench_local: WrenchOut,
}

/// Joint efforts per state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct RneaResponse {
    /// The model's name.
    pub robot: String,
    /// The joints (independent coordinates): the entries of each `effort`.
    pub joints: Vec<String>,
    /// Unit per joint: `N·m` (revolute) or `N` (prismatic).
    pub effort_units: Vec<Unit>,
    /// One entry per request state, in order.
    pub states: Vec<RneaStateOut>,
    /// Joint positions outside their limits.
    pub warnings: Vec<Warning>,
}

/// Largest departure of a quaternion's norm from 1 that is accepted.
const UNIT_QUATERNION_TOLERANCE: f64 = 1e-6;

impl BaseMotionIn {
    /// The base motion, every number checked.
    pub(crate) fn resolve(&self, at: &str) -> Result<BaseMotion, Problem> {
        let vectors = [
            ("xyz_m", self.xyz_m),
            ("linear_velocity_mps", self.linear_velocity_mps),
            ("angular_velocity_radps", self.angular_velocity_radps),
            ("linear_acceleration_mps2", self.linear_acceleration_mps2),
            ("angular_acceleration_radps2", self.angular_acceleration_radps2),
        ];
        for (field, v) in vectors {
            finite(&format!("{at}/{field}"), &v)?;
        }
        let rotation = orientation(self.rpy_rad, self.quat_xyzw, at)?;
        Ok(BaseMotion {
            placement: Isometry3::from_parts(Translation3::from(Vector3::from(self.xyz_m)), rotation),
            linear_velocity: self.linear_velocity_mps.into(),
            angular_velocity: self.angular_velocity_radps.into(),
            linear_acceleration: self.linear_acceleration_mps2.into(),
            angular_acceleration: self.angular_acceleration_radps2.into(),
        })
    }
}

/// A base orientation given as rpy angles or a unit quaternion `[x, y, z,
/// w]` (one of them, or neither for the identity), checked at `{at}/…`.
pub(crate) fn orientation(
    rpy_rad: Option<[f64; 3]>,
    quat_xyzw: Option<[f64; 4]>,
    at: &str,
) -> Result<UnitQuaternion<f64>, Problem> {
    match (rpy_rad, quat_xyzw) {
        (Some(_), Some(_)) => Err(Problem::invalid(format!("{at}/quat_xyzw"), "give rpy_rad or quat_xyzw, not both")),
        (Some(rpy), None) => {
            finite(&format!("{at}/rpy_rad"), &rpy)?;
            Ok(UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]))
        }
        (None, Some(q)) => {
            finite(&format!("{at}/quat_xyzw"), &q)?;
            let quaternion = Quaternion::new(q[3], q[0], q[1], q[2]);
            let norm = quaternion.norm();
            if (norm - 1.0).abs() > UNIT_QUATERNION_TOLERANCE {
                return Err(Problem::invalid(
                    format!("{at}/quat_xyzw"),
                    format!("not a unit quaternion: its norm is {norm}; give one within 1e-6 of 1"),
                ));
            }
            Ok(UnitQuaternion::from_quaternion(quaternion))
        }
        (None, None) => Ok(UnitQuaternion::identity()),
    }
}

/// The external wrenches of a state, split into those at frames and those
/// at link origins.
fn external(
    model: &Model,
    wrenches: &[ExternalWrenchIn],
    at: &str,
    frames: &mut Vec<ExternalWrench>,
    bodies: &mut Vec<BodyWrench>,
) -> Result<(), Problem> {
    frames.clear();
    bodies.clear();
    for (k, w) in wrenches.iter().enumerate() {
        let here = format!("{at}/{k}");
        finite(&format!("{here}/force_n"), &w.force_n)?;
        finite(&format!("{here}/moment_nm"), &w.moment_nm)?;
        let (force, moment) = (Vector3::from(w.force_n), Vector3::from(w.moment_nm));
        if let Some(body) = model.body_index(&w.link) {
            bodies.push(BodyWrench { body, force, moment });
        } else if let Some(e) = ExternalWrench::at(model, &w.link, force, moment) {
            frames.push(e);
        } else {
            return Err(Problem::invalid(
                format!("{here}/link"),
                format!("no link or frame '{}' in robot '{}'", w.link, model.name()),
            ));
        }
    }
    Ok(())
}

/// Numbers per state besides the efforts: two wrenches.
const WRENCH_FIELDS_PER_STATE: usize = 12;

/// Checks the batch's size and reserves its reply: `per_state` numbers per
/// state on `model`.
pub(crate) fn admit_states(ctx: &Ctx, states: usize, per_state: usize, fixed: usize) -> Result<(), Problem> {
    if states == 0 || states > MAX_BATCH_STATES {
        return Err(Problem::invalid("/states", format!("{states} states; give 1 to {MAX_BATCH_STATES}")));
    }
    admit_output(
        ctx,
        output_values(states, per_state, fixed),
        states,
        Work::Series,
        "/states",
        &format!("{states} states × {per_state} numbers: give at most {} states", MAX_OUTPUT_VALUES / per_state.max(1)),
    )
}

/// The joint efforts and base wrench of every state, polling `ctx.cancel`
/// per state.
pub fn rnea(req: RneaRequest, ctx: &Ctx) -> Result<RneaResponse, Problem> {
    let model = req.robot.resolve("/robot")?;
    let model: &Model = &model;
    let g = gravity(req.gravity_mps2)?;
    let nq = model.nq();
    admit_states(ctx, req.states.len(), nq + WRENCH_FIELDS_PER_STATE, 2 * nq)?;
    let (mut data, mut rnea) = (Data::new(model), RneaData::new(model));
    let (mut frames, mut bodies) = (Vec::new(), Vec::new());
    let mut warnings = Vec::new();
    let mut out = Vec::with_capacity(req.states.len());
    for (i, state) in req.states.iter().enumerate() {
        ctx.cancel.check()?;
        let at = format!("/states/{i}");
        let q = joint_vector(model, &state.joint_positions, &format!("{at}/joint_positions"), &mut warnings)?;
        let qd = joint_values(model, &state.joint_velocities, &format!("{at}/joint_velocities"))?;
        let qdd = joint_values(model, &state.joint_accelerations, &format!("{at}/joint_accelerations"))?;
        let base = match (req.base, &state.base_motion) {
            (BaseKind::Fixed, Some(_)) => {
                return Err(Problem::invalid(
                    format!("{at}/base_motion"),
                    "a fixed base is the world frame and does not move: omit base_motion, or set \"base\": \"floating\"",
                ));
            }
            (BaseKind::Fixed, None) => BaseMotion::at_rest(Isometry3::identity()),
            (BaseKind::Floating, m) => m.unwrap_or_default().resolve(&format!("{at}/base_motion"))?,
        };
        external(model, &state.external_wrenches, &format!("{at}/external_wrenches"), &mut frames, &mut bodies)?;
        let mut tau = vec![0.0; nq];
        forward_motion(model, &mut data, &mut rnea.motion, &base, &q, &qd, &qdd);
        let wrench = rnea_backward_with_body_wrenches(model, &data, &mut rnea, g, &frames, &bodies, &mut tau);
        out.push(RneaStateOut {
            effort: tau,
            base_wrench: wrench.into(),
            base_wrench_local: wrench.in_frame(&base.placement.rotation).into(),
        });
    }
    Ok(RneaResponse {
        robot: model.name().to_string(),
        joints: model.joints().iter().map(|j| j.name.clone()).collect(),
        effort_units: model.joints().iter().map(|j| Unit::effort(j.kind)).collect(),
        states: out,
        warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::presets::preset;
    use serde_json::{Value, json};

    fn run(body: Value) -> Result<RneaResponse, Problem> {
        rnea(serde_json::from_value(body).unwrap(), &Ctx::detached())
    }

    fn pointer(p: Problem) -> String {
        serde_json::to_value(&p).unwrap()["errors"][0]["pointer"].as_str().unwrap().to_string()
    }

    /// The operation's τ and base wrench equal Pinocchio 4.1.0's on every
    /// case of `tests/reference/pinocchio_forrest.json` and
    /// `pinocchio_biped12.json`, fixed base and free-flyer with the soles'
    /// external wrenches, the request written in the wire conventions of the
    /// module doc (the JSON's base motion is our world-frame classical one;
    /// its free-flyer `tau[0..6]` is the base wrench in the base's axes, our
    /// `base_wrench_local`). This pins the wire's frames and signs.
    ///
    /// Tolerance: 1e-12 relative to the largest magnitude of the reference
    /// vector (torques up to ~400 N·m): the core's RNEA agrees with these
    /// references to 1.7e-13 N·m absolute (`dynamics::rnea` tests), i.e.
    /// ~4e-16 relative; a wrong frame or sign is an O(1) relative error.
    #[test]
    fn the_wire_conventions_reproduce_pinocchio() {
        use crate::model::urdf::{UrdfFoot, import};
        let feet = [
            UrdfFoot { side: crate::model::Side::Left, link: "l_sole".into(), sole: None },
            UrdfFoot { side: crate::model::Side::Right, link: "r_sole".into(), sole: None },
        ];
        let urdf = include_str!("../../../tests/data/biped12.urdf");
        let (biped12, _) = import(urdf, &feet, None, &crate::model::urdf::TEST_CAPS, &Default::default()).unwrap();
        let biped12_wire = serde_json::to_value(super::super::model::RobotModel::from_model(&biped12)).unwrap();
        let cases = [
            (json!({"preset": "forrest"}), include_str!("../../../tests/reference/pinocchio_forrest.json")),
            (json!({"model": biped12_wire}), include_str!("../../../tests/reference/pinocchio_biped12.json")),
        ];
        for (robot, reference) in cases {
            let reference: Value = serde_json::from_str(reference).unwrap();
            let names: Vec<String> =
                reference["joint_names"].as_array().unwrap().iter().map(|n| n.as_str().unwrap().into()).collect();
            let by_name = |v: &Value| -> Value {
                names.iter().zip(v.as_array().unwrap()).map(|(n, x)| (n.clone(), x.clone())).collect()
            };
            let floats =
                |v: &Value| -> Vec<f64> { v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect() };
            let mut fixed_states = Vec::new();
            let mut floating_states = Vec::new();
            let mut want_fixed = Vec::new();
            let mut want_floating = Vec::new();
            for case in reference["cases"].as_array().unwrap() {
                let joints = json!({"joint_positions": by_name(&case["q"]), "joint_velocities": by_name(&case["v"]),
                                    "joint_accelerations": by_name(&case["a"])});
                fixed_states.push(joints.clone());
                want_fixed.push(floats(&case["fixed"]["tau"]));
                let fl = &case["floating"];
                let b = &fl["base"];
                let mut state = joints.clone();
                state["base_motion"] = json!({
                    "xyz_m": b["position"], "quat_xyzw": b["quaternion_xyzw"],
                    "linear_velocity_mps": b["linear_velocity"], "angular_velocity_radps": b["angular_velocity"],
                    "linear_acceleration_mps2": b["linear_acceleration"],
                    "angular_acceleration_radps2": b["angular_acceleration"]});
                state["external_wrenches"] = fl["external"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|w| json!({"link": w["frame"], "force_n": w["force"], "moment_nm": w["moment"]}))
                    .collect();
                floating_states.push(state);
                want_floating.push(floats(&fl["tau_with_external"]));
            }
            let g = reference["gravity"].as_f64().unwrap();
            let fixed = run(json!({"robot": robot, "gravity_mps2": g, "states": fixed_states})).unwrap();
            let floating =
                run(json!({"robot": robot, "base": "floating", "gravity_mps2": g, "states": floating_states})).unwrap();
            let column: Vec<usize> = names.iter().map(|n| fixed.joints.iter().position(|j| j == n).unwrap()).collect();
            let close = |what: &str, got: &[f64], want: &[f64]| {
                let scale = want.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
                assert!(scale > 1.0, "{what}: the reference loads the joints");
                for (k, (a, b)) in got.iter().zip(want).enumerate() {
                    assert!((a - b).abs() <= 1e-12 * scale, "{what}[{k}]: {a} vs Pinocchio {b}");
                }
            };
            for (k, (s, want)) in fixed.states.iter().zip(&want_fixed).enumerate() {
                let ours: Vec<f64> = column.iter().map(|&c| s.effort[c]).collect();
                close(&format!("{} fixed {k}", fixed.robot), &ours, want);
            }
            for (k, (s, want)) in floating.states.iter().zip(&want_floating).enumerate() {
                let w = &s.base_wrench_local;
                let ours: Vec<f64> =
                    w.force_n.iter().chain(&w.moment_nm).copied().chain(column.iter().map(|&c| s.effort[c])).collect();
                close(&format!("{} floating {k}", floating.robot), &ours, want);
            }
        }
    }

    /// The batch answers each state as a one-state request would (no state
    /// leaks into the next through the scratch), and with no external
    /// wrench the floating base's residual at rest is the weight: force
    /// `(0, 0, M g)` (world) to 1e-9 N (a sum of ~20 masses × g).
    #[test]
    fn a_batch_is_its_states_one_by_one() {
        let a = json!({"joint_positions": {"l_knee": 0.4}, "joint_velocities": {"l_knee": 2.0},
                       "external_wrenches": [{"link": "r_sole", "force_n": [0.0, 0.0, 100.0], "moment_nm": [1.0, 0.0, 0.0]}]});
        let b = json!({"joint_positions": {"r_hip_roll": -0.2}, "joint_accelerations": {"r_hip_roll": 3.0},
                       "base_motion": {"xyz_m": [0.1, 0.0, 0.8], "rpy_rad": [0.1, 0.0, 0.2]}});
        let both = run(json!({"robot": {"preset": "forrest"}, "base": "floating", "states": [a, b]})).unwrap();
        for (k, s) in [a, b].into_iter().enumerate() {
            let one = run(json!({"robot": {"preset": "forrest"}, "base": "floating", "states": [s]})).unwrap();
            assert_eq!(one.states[0], both.states[k]);
        }
        let still = run(json!({"robot": {"preset": "forrest"}, "base": "floating", "states": [{}]})).unwrap();
        let weight = preset("forrest").unwrap().total_mass() * crate::STANDARD_GRAVITY;
        let f = still.states[0].base_wrench.force_n;
        assert!(f[0].abs() < 1e-9 && f[1].abs() < 1e-9 && (f[2] - weight).abs() < 1e-9, "{f:?} vs {weight}");
    }

    /// A quaternion and the rpy angles of the same rotation give the same
    /// answer (to round-off of the two conversions: 1e-9 N·m on ~100 N·m).
    #[test]
    fn a_quaternion_and_rpy_are_the_same_orientation() {
        let (r, p, y) = (0.2, -0.1, 0.7);
        let q = UnitQuaternion::from_euler_angles(r, p, y);
        let state = |o: Value| {
            let mut m = json!({"linear_acceleration_mps2": [0.5, 0.0, 1.0], "angular_velocity_radps": [0.0, 0.3, 0.0]});
            m.as_object_mut().unwrap().extend(o.as_object().unwrap().clone());
            json!({"robot": {"preset": "itu-biped"}, "base": "floating",
                   "states": [{"joint_positions": {"l_knee": 0.5}, "base_motion": m}]})
        };
        let a = run(state(json!({"rpy_rad": [r, p, y]}))).unwrap();
        let b = run(state(json!({"quat_xyzw": [q.i, q.j, q.k, q.w]}))).unwrap();
        for (x, y) in a.states[0].effort.iter().zip(&b.states[0].effort) {
            assert!((x - y).abs() < 1e-9, "{x} vs {y}");
        }
        assert!(a.states[0].effort.iter().any(|t| t.abs() > 0.1));
    }

    #[test]
    fn bad_states_are_422s_at_their_field() {
        let f = |states: Value, base: &str| {
            pointer(run(json!({"robot": {"preset": "forrest"}, "base": base, "states": states})).unwrap_err())
        };
        assert_eq!(f(json!([]), "fixed"), "/states");
        assert_eq!(f(json!([{}, {"joint_velocities": {"elbow": 1.0}}]), "fixed"), "/states/1/joint_velocities/elbow");
        assert_eq!(f(json!([{"base_motion": {}}]), "fixed"), "/states/0/base_motion");
        let both = json!([{"base_motion": {"rpy_rad": [0.0, 0.0, 0.0], "quat_xyzw": [0.0, 0.0, 0.0, 1.0]}}]);
        assert_eq!(f(both, "floating"), "/states/0/base_motion/quat_xyzw");
        assert_eq!(
            f(json!([{"base_motion": {"quat_xyzw": [0.0, 0.0, 0.0, 2.0]}}]), "floating"),
            "/states/0/base_motion/quat_xyzw"
        );
        let nowhere = json!([{"external_wrenches": [{"link": "moon", "force_n": [0.0, 0.0, 1.0]}]}]);
        assert_eq!(f(nowhere, "fixed"), "/states/0/external_wrenches/0/link");
        let heavy = run(json!({"robot": {"preset": "forrest"}, "gravity_mps2": 101.0, "states": [{}]}));
        assert_eq!(pointer(heavy.unwrap_err()), "/gravity_mps2");
    }
}
