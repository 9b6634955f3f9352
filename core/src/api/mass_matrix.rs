//! `POST /v1/dynamics/mass-matrix`: the joint-space mass matrix `M(q)` by
//! the composite-rigid-body algorithm ([`crate::dynamics::crba`];
//! Featherstone, *Rigid Body Dynamics Algorithms*, 2008, §6.2) and the
//! nonlinear effects `h(q, ν) = RNEA(q, ν, 0)` (Coriolis, centrifugal and
//! gravity terms), so that `M ν̇ + h = τ` — a batch of states per request.
//!
//! Coordinates: fixed base, the joints (`nq`); floating base, the base's
//! six first — `base_vx, base_vy, base_vz` (world-frame linear velocity of
//! the base origin) and `base_wx, base_wy, base_wz` (world-frame angular
//! velocity), the columns of the CoM Jacobian of `POST
//! /v1/kinematics/forward` — then the joints. The matching accelerations
//! are the classical ones of `POST /v1/dynamics/rnea`, and the base rows of
//! `h` (and of `M ν̇ + h`) are that operation's `base_wrench`: force, then
//! moment about the base origin, world axes. States as in
//! [`super::rnea`], without accelerations or external wrenches.
//!
//! Units: `M` in kg (linear–linear), kg·m (linear–angular, and revolute–
//! prismatic), kg·m² (angular and revolute); `h` in N (base force,
//! prismatic joints) and N·m (base moment, revolute joints).

use super::Ctx;
use super::kinematics::{joint_values, joint_vector};
use super::model::RobotRef;
use super::problem::Problem;
use super::rnea::{BaseKind, BaseMotionIn, admit_states};
use super::{Warning, dynamics::gravity};
use crate::dynamics::crba::{CrbaData, mass_matrix_to};
use crate::dynamics::{BaseMotion, RneaData, forward_motion, rnea_backward};
use crate::model::{Data, Model};
use nalgebra::{DMatrix, Isometry3, Vector3};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// One state: positions and velocities.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct MassMatrixState {
    /// Joint positions by joint name (rad | m); joints not named are at 0.
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(default = json!({})))]
    pub joint_positions: BTreeMap<String, f64>,
    /// Joint velocities by joint name (rad/s | m/s), for `h`; joints not
    /// named are 0.
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(default = json!({})))]
    pub joint_velocities: BTreeMap<String, f64>,
    /// The floating base's pose and velocity (world frame; its
    /// accelerations must be 0 or absent: `h` is taken at zero
    /// acceleration). Only with `"base": "floating"`; omitted, the base is
    /// at the world origin, at rest.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base_motion: Option<BaseMotionIn>,
}

/// States whose mass matrix and nonlinear effects to compute.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[cfg_attr(feature = "openapi", schema(example = json!({
    "robot": {"preset": "itu-biped"},
    "base": "floating",
    "states": [{
        "joint_positions": {"l_knee": 0.5, "r_knee": 0.5},
        "joint_velocities": {"l_knee": 1.0},
        "base_motion": {"xyz_m": [0.0, 0.0, 0.5], "quat_xyzw": [0.0, 0.0, 0.0, 1.0]}
    }]
})))]
#[serde(deny_unknown_fields)]
pub struct MassMatrixRequest {
    /// The robot: `{"preset": "forrest"}` or `{"model": {…}}`.
    pub robot: RobotRef,
    /// Fixed (default) or floating base.
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(default = json!("fixed")))]
    pub base: BaseKind,
    /// Gravity (m/s², along world −z), in [0, 100], default 9.80665 (it
    /// enters `h` only).
    #[serde(default = "crate::standard_gravity")]
    #[cfg_attr(feature = "openapi", schema(default = crate::standard_gravity, minimum = 0.0, maximum = 100.0))]
    pub gravity_mps2: f64,
    /// The states, 1 to 10,000 (and within the reply's cap of numbers:
    /// each state answers (6 + nq)² + 6 + nq of them floating); one reply
    /// entry each, in order.
    #[cfg_attr(feature = "openapi", schema(min_items = 1, max_items = 10000))]
    pub states: Vec<MassMatrixState>,
}

/// The mass matrix and nonlinear effects of one state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct MassMatrixStateOut {
    /// `M(q)`, row by row, rows and columns in the order of `coordinates`
    /// (symmetric positive definite).
    pub mass_matrix: Vec<Vec<f64>>,
    /// `h(q, ν) = RNEA(q, ν, 0)`, in the order of `coordinates`.
    pub nonlinear_effects: Vec<f64>,
}

/// Mass matrices and nonlinear effects per state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct MassMatrixResponse {
    /// The model's name.
    pub robot: String,
    /// The coordinates: `base_vx … base_wz` first with a floating base,
    /// then the joints (independent coordinates).
    pub coordinates: Vec<String>,
    /// One entry per request state, in order.
    pub states: Vec<MassMatrixStateOut>,
    /// Joint positions outside their limits.
    pub warnings: Vec<Warning>,
}

/// The base coordinates of a floating base, in order.
pub(crate) const BASE_COORDINATES: [&str; 6] = ["base_vx", "base_vy", "base_vz", "base_wx", "base_wy", "base_wz"];

/// The mass matrix and nonlinear effects of every state, polling
/// `ctx.cancel` per state.
pub fn mass_matrix(req: MassMatrixRequest, ctx: &Ctx) -> Result<MassMatrixResponse, Problem> {
    let model = req.robot.resolve("/robot")?;
    let model: &Model = &model;
    let g = gravity(req.gravity_mps2)?;
    let floating = req.base == BaseKind::Floating;
    let n = model.nq() + if floating { 6 } else { 0 };
    admit_states(ctx, req.states.len(), n * n + n, n)?;
    let (mut data, mut rnea, mut crba) = (Data::new(model), RneaData::new(model), CrbaData::new(model));
    let mut m = DMatrix::zeros(n, n);
    let mut tau = vec![0.0; model.nq()];
    let zero = vec![0.0; model.nq()];
    let mut warnings = Vec::new();
    let mut out = Vec::with_capacity(req.states.len());
    for (i, state) in req.states.iter().enumerate() {
        ctx.cancel.check()?;
        let at = format!("/states/{i}");
        let q = joint_vector(model, &state.joint_positions, &format!("{at}/joint_positions"), &mut warnings)?;
        let qd = joint_values(model, &state.joint_velocities, &format!("{at}/joint_velocities"))?;
        let base = match (floating, &state.base_motion) {
            (false, Some(_)) => {
                return Err(Problem::invalid(
                    format!("{at}/base_motion"),
                    "a fixed base is the world frame and does not move: omit base_motion, or set \"base\": \"floating\"",
                ));
            }
            (false, None) => BaseMotion::at_rest(Isometry3::identity()),
            (true, given) => {
                let motion = given.unwrap_or_default();
                let here = format!("{at}/base_motion");
                let base = motion.resolve(&here)?;
                for (field, v) in [
                    ("linear_acceleration_mps2", base.linear_acceleration),
                    ("angular_acceleration_radps2", base.angular_acceleration),
                ] {
                    if v != Vector3::zeros() {
                        return Err(Problem::invalid(
                            format!("{here}/{field}"),
                            "the nonlinear effects are taken at zero acceleration: omit the base's accelerations",
                        ));
                    }
                }
                base
            }
        };
        forward_motion(model, &mut data, &mut rnea.motion, &base, &q, &qd, &zero);
        let wrench = rnea_backward(model, &data, &mut rnea, g, &[], &mut tau);
        mass_matrix_to(model, &data, &mut crba, floating, &mut m);
        let mut h = Vec::with_capacity(n);
        if floating {
            h.extend(wrench.force.iter().chain(wrench.moment.iter()));
        }
        h.extend(&tau);
        out.push(MassMatrixStateOut {
            mass_matrix: (0..n).map(|r| m.row(r).iter().copied().collect()).collect(),
            nonlinear_effects: h,
        });
    }
    let base_names = if floating { &BASE_COORDINATES[..] } else { &[] };
    Ok(MassMatrixResponse {
        robot: model.name().to_string(),
        coordinates: base_names
            .iter()
            .map(|s| s.to_string())
            .chain(model.joints().iter().map(|j| j.name.clone()))
            .collect(),
        states: out,
        warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::{Value, json};

    fn run(body: Value) -> Result<MassMatrixResponse, Problem> {
        mass_matrix(serde_json::from_value(body).unwrap(), &Ctx::detached())
    }

    /// The operation's `M ν̇ + h` equals `POST /v1/dynamics/rnea`'s answer
    /// (base wrench force and moment, then the efforts) for the same state
    /// with an acceleration, floating base, so the two operations' wire
    /// conventions (coordinates, frames, signs) agree. Entries up to a few
    /// hundred N·m; 1e-9 is round-off with margin.
    #[test]
    fn m_times_the_acceleration_plus_h_is_the_rnea_operation() {
        let joints = json!({"l_hip_pitch": -0.3, "l_knee": 0.7, "r_ankle_roll": 0.1});
        let rates = json!({"l_knee": 1.2, "r_hip_yaw": -0.4});
        let base = json!({"xyz_m": [0.1, 0.0, 0.9], "rpy_rad": [0.05, -0.1, 0.4],
                          "linear_velocity_mps": [0.3, 0.1, 0.0], "angular_velocity_radps": [0.1, -0.2, 0.3]});
        let accel = json!({"l_knee": -3.0, "r_hip_roll": 2.0});
        let (a0, w0) = ([0.4, -0.1, 0.6], [0.2, 0.5, -0.3]);
        let mm = run(json!({"robot": {"preset": "forrest"}, "base": "floating", "states": [
            {"joint_positions": joints, "joint_velocities": rates, "base_motion": base}]}))
        .unwrap();
        let mut with_accel = base.clone();
        with_accel["linear_acceleration_mps2"] = json!(a0);
        with_accel["angular_acceleration_radps2"] = json!(w0);
        let req = json!({"robot": {"preset": "forrest"}, "base": "floating", "states": [
            {"joint_positions": joints, "joint_velocities": rates, "joint_accelerations": accel,
             "base_motion": with_accel}]});
        let r = super::super::rnea::rnea(serde_json::from_value(req).unwrap(), &Ctx::detached()).unwrap();
        let s = &mm.states[0];
        let mut nu_dot: Vec<f64> = a0.iter().chain(&w0).copied().collect();
        nu_dot.extend(mm.coordinates[6..].iter().map(|j| accel[j].as_f64().unwrap_or(0.0)));
        let w = &r.states[0].base_wrench;
        let want: Vec<f64> = w.force_n.iter().chain(&w.moment_nm).chain(&r.states[0].effort).copied().collect();
        for (k, want) in want.iter().enumerate() {
            let got: f64 =
                s.mass_matrix[k].iter().zip(&nu_dot).map(|(m, a)| m * a).sum::<f64>() + s.nonlinear_effects[k];
            assert!((got - want).abs() < 1e-9, "{}: {got} vs RNEA {want}", mm.coordinates[k]);
        }
        assert_eq!(mm.coordinates.len(), 18);
    }

    #[test]
    fn a_fixed_base_has_only_the_joints_and_bad_states_are_422s() {
        let fixed = run(json!({"robot": {"preset": "forrest"}, "states": [{}]})).unwrap();
        assert_eq!(fixed.coordinates.len(), 12);
        assert_eq!(fixed.states[0].mass_matrix.len(), 12);
        let pointer = |body: Value| {
            let p = run(body).unwrap_err();
            serde_json::to_value(&p).unwrap()["errors"][0]["pointer"].as_str().unwrap().to_string()
        };
        let moving = json!({"robot": {"preset": "forrest"}, "base": "floating",
                            "states": [{"base_motion": {"linear_acceleration_mps2": [0.0, 0.0, 1.0]}}]});
        assert_eq!(pointer(moving), "/states/0/base_motion/linear_acceleration_mps2");
        assert_eq!(
            pointer(json!({"robot": {"preset": "forrest"}, "states": [{"base_motion": {}}]})),
            "/states/0/base_motion"
        );
        assert_eq!(pointer(json!({"robot": {"preset": "forrest"}, "states": []})), "/states");
    }
}
