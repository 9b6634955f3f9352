//! `POST /v1/kinematics/forward`: frames, centre of mass, CoM Jacobian,
//! feet and support polygon for one configuration.

use super::model::{Origin, RobotRef, SideName};
use super::problem::{Problem, pointer_token};
use super::validate::{FINITE, finite};
use super::{Ctx, Warning, WarningCode};
use crate::kinematics::{center_of_mass, com_jacobian, forward_kinematics as fk};
use crate::model::{Data, Model, Side};
use crate::stability::support_polygon::SupportPolygon;
use nalgebra::{Isometry3, Point3};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

fn both_feet() -> Vec<SideName> {
    vec![SideName::Left, SideName::Right]
}

/// A configuration to evaluate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[cfg_attr(feature = "openapi", schema(example = json!({
    "robot": {"preset": "forrest"},
    "joint_positions": {"l_hip_pitch": 0.3, "l_knee": -0.6, "l_ankle_pitch": 0.3},
    "base": {"xyz_m": [0.0, 0.0, 0.915], "rpy_rad": [0.0, 0.0, 0.0]},
    "contact": ["left", "right"],
    "com_jacobian": true
})))]
#[serde(deny_unknown_fields)]
pub struct ForwardKinematicsRequest {
    /// The robot: `{"preset": "forrest"}` or `{"model": {…}}`.
    pub robot: RobotRef,
    /// Joint positions by joint name (rad | m); joints not named are at 0.
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(default = json!({})))]
    pub joint_positions: BTreeMap<String, f64>,
    /// Base link pose in the world; the identity if omitted.
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(default = Origin::default))]
    pub base: Origin,
    /// Feet in contact with the ground, for the support polygon
    /// (default both).
    #[serde(default = "both_feet")]
    #[cfg_attr(feature = "openapi", schema(default = both_feet))]
    pub contact: Vec<SideName>,
    /// Also return the CoM Jacobian (default false).
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(default = false))]
    pub com_jacobian: bool,
}

/// A frame's pose in the world.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Pose {
    /// Origin (m, world).
    #[cfg_attr(feature = "openapi", schema(min_items = 3, max_items = 3))]
    pub position_m: [f64; 3],
    /// Rotation matrix, row by row: column k is the frame's k-th axis in
    /// world coordinates.
    pub rotation: [[f64; 3]; 3],
    /// The same rotation as a unit quaternion `[x, y, z, w]` (w ≥ 0), as
    /// FK composed it (no conversion through angles).
    #[cfg_attr(feature = "openapi", schema(min_items = 4, max_items = 4))]
    pub quat_xyzw: [f64; 4],
}

impl Pose {
    fn from_isometry(iso: &Isometry3<f64>) -> Pose {
        let r = iso.rotation.to_rotation_matrix();
        let m = r.matrix();
        let q = iso.rotation.coords;
        let sign = if q.w < 0.0 { -1.0 } else { 1.0 };
        Pose {
            position_m: iso.translation.vector.into(),
            rotation: [0, 1, 2].map(|i| [m[(i, 0)], m[(i, 1)], m[(i, 2)]]),
            quat_xyzw: [q.x, q.y, q.z, q.w].map(|v| sign * v),
        }
    }
}

/// A link's frame and centre of mass in the world.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct LinkPose {
    /// Link name.
    pub name: String,
    /// Parent link name (`null` for the base).
    pub parent: Option<String>,
    /// Link frame in the world.
    pub pose: Pose,
    /// The link's centre of mass (m, world).
    #[cfg_attr(feature = "openapi", schema(min_items = 3, max_items = 3))]
    pub com_m: [f64; 3],
    /// The link's mass (kg).
    pub mass_kg: f64,
}

/// A named frame in the world.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct FramePose {
    /// Frame name.
    pub name: String,
    /// The link it is fixed to.
    pub link: String,
    /// Frame pose in the world.
    pub pose: Pose,
}

/// A foot in the world.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct FootPose {
    /// Which foot.
    pub side: SideName,
    /// Its sole frame's name.
    pub frame: String,
    /// Sole frame pose in the world.
    pub sole: Pose,
    /// Sole outline vertices (m, world), counter-clockwise seen from the
    /// sole's +z.
    pub sole_polygon_m: Vec<[f64; 3]>,
    /// Whether the request put this foot in contact.
    pub in_contact: bool,
}

/// The support polygon of the feet in contact.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct SupportPolygonOut {
    /// Vertices in the world x–y plane (m), counter-clockwise; empty with
    /// no foot in contact, two for a sole seen edge-on.
    pub vertices_m: Vec<[f64; 2]>,
    /// Area (m²).
    pub area_m2: f64,
}

/// ∂c/∂(base velocity, joint velocities).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ComJacobian {
    /// Column names: `base_vx`, `base_vy`, `base_vz` (base linear velocity,
    /// world (m/s)), `base_wx`, `base_wy`, `base_wz` (base angular
    /// velocity, world (rad/s)), then the joint names.
    pub columns: Vec<String>,
    /// Three rows (ċx, ċy, ċz), one entry per column (m per unit).
    pub rows: Vec<Vec<f64>>,
}

/// Forward kinematics of one configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ForwardKinematicsResponse {
    /// The model's name.
    pub robot: String,
    /// Total mass (kg).
    pub total_mass_kg: f64,
    /// Whole-body centre of mass (m, world).
    #[cfg_attr(feature = "openapi", schema(min_items = 3, max_items = 3))]
    pub com_m: [f64; 3],
    /// Every link, in model order (parents first).
    pub links: Vec<LinkPose>,
    /// Every named frame (soles included).
    pub frames: Vec<FramePose>,
    /// Both feet.
    pub feet: Vec<FootPose>,
    /// The support polygon of the feet in contact.
    pub support_polygon: SupportPolygonOut,
    /// The CoM Jacobian, when requested.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub com_jacobian: Option<ComJacobian>,
    /// Joint positions outside their limits, and the like.
    pub warnings: Vec<Warning>,
}

/// Joint values (positions, velocities, accelerations) from a name → value
/// map, joints not named at 0: unknown names and non-finite values are
/// 422s at their entry.
pub(crate) fn joint_values(model: &Model, values: &BTreeMap<String, f64>, pointer: &str) -> Result<Vec<f64>, Problem> {
    let mut v = vec![0.0; model.nq()];
    for (name, &value) in values {
        let at = format!("{pointer}/{}", pointer_token(name));
        let j = model
            .joint_index(name)
            .ok_or_else(|| Problem::invalid(&at, format!("no joint '{name}' in robot '{}'", model.name())))?;
        v[j] = FINITE.check(&at, value)?;
    }
    Ok(v)
}

/// Joint coordinates from a name → value map ([`joint_values`]); joints
/// outside their limits are warnings.
pub(crate) fn joint_vector(
    model: &Model,
    positions: &BTreeMap<String, f64>,
    pointer: &str,
    warnings: &mut Vec<Warning>,
) -> Result<Vec<f64>, Problem> {
    let q = joint_values(model, positions, pointer)?;
    for (name, &value) in positions {
        let Some(limits) = model.joint_index(name).map(|j| &model.joints()[j].limits) else { continue };
        let below = limits.lower.is_some_and(|lo| value < lo);
        let above = limits.upper.is_some_and(|hi| value > hi);
        if below || above {
            warnings.push(Warning::at(
                WarningCode::JointOutsideLimits,
                format!("{pointer}/{}", pointer_token(name)),
                format!(
                    "{name} = {value} is outside its limits [{}, {}]",
                    limits.lower.map_or("-∞".into(), |v| v.to_string()),
                    limits.upper.map_or("∞".into(), |v| v.to_string())
                ),
            ));
        }
    }
    Ok(q)
}

/// Checks that every number of an origin is finite.
pub(crate) fn finite_origin(origin: &Origin, pointer: &str) -> Result<Isometry3<f64>, Problem> {
    for (field, v) in [("xyz_m", origin.xyz_m), ("rpy_rad", origin.rpy_rad)] {
        finite(&format!("{pointer}/{field}"), &v)?;
    }
    Ok(origin.to_isometry())
}

/// Evaluates forward kinematics, the centre of mass and, on request, its
/// Jacobian and the support polygon. One configuration: `ctx` is taken for
/// uniformity, not polled.
pub fn forward_kinematics(req: ForwardKinematicsRequest, _ctx: &Ctx) -> Result<ForwardKinematicsResponse, Problem> {
    let model = req.robot.resolve("/robot")?;
    let model: &Model = &model;
    let mut warnings = Vec::new();
    let q = joint_vector(model, &req.joint_positions, "/joint_positions", &mut warnings)?;
    let base = finite_origin(&req.base, "/base")?;
    let contact: Vec<Side> = req.contact.iter().map(|&s| s.into()).collect();

    let mut data = Data::new(model);
    fk(model, &mut data, &base, &q);
    let com = center_of_mass(model, &mut data);
    let jacobian = req.com_jacobian.then(|| {
        com_jacobian(model, &mut data);
        let columns = ["base_vx", "base_vy", "base_vz", "base_wx", "base_wy", "base_wz"]
            .into_iter()
            .map(String::from)
            .chain(model.joints().iter().map(|j| j.name.clone()))
            .collect();
        let rows = (0..3).map(|r| data.com_jacobian.row(r).iter().copied().collect()).collect();
        ComJacobian { columns, rows }
    });
    let mut support = SupportPolygon::default();
    support.update(model, &data, &contact);

    let bodies = model.bodies();
    Ok(ForwardKinematicsResponse {
        robot: model.name().to_string(),
        total_mass_kg: model.total_mass(),
        com_m: com.coords.into(),
        links: bodies
            .iter()
            .enumerate()
            .map(|(b, body)| LinkPose {
                name: body.name.clone(),
                parent: body.parent.map(|p| bodies[p].name.clone()),
                pose: Pose::from_isometry(&data.body_placements[b]),
                com_m: data.body_coms[b].coords.into(),
                mass_kg: body.mass,
            })
            .collect(),
        frames: model
            .frames()
            .iter()
            .enumerate()
            .map(|(i, f)| FramePose {
                name: f.name.clone(),
                link: bodies[f.body].name.clone(),
                pose: Pose::from_isometry(&data.frame_placement(model, i)),
            })
            .collect(),
        feet: model
            .feet()
            .iter()
            .map(|foot| {
                let sole = data.frame_placement(model, foot.sole_frame);
                FootPose {
                    side: foot.side.into(),
                    frame: model.frames()[foot.sole_frame].name.clone(),
                    sole: Pose::from_isometry(&sole),
                    sole_polygon_m: foot
                        .polygon
                        .iter()
                        .map(|v| (sole * Point3::new(v.x, v.y, 0.0)).coords.into())
                        .collect(),
                    in_contact: contact.contains(&foot.side),
                }
            })
            .collect(),
        support_polygon: SupportPolygonOut {
            vertices_m: support.vertices().iter().map(|p| [p.x, p.y]).collect(),
            area_m2: support.area(),
        },
        com_jacobian: jacobian,
        warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3, Quaternion, UnitQuaternion};

    #[test]
    fn every_pose_gives_its_rotation_as_a_unit_quaternion_too() {
        let req: ForwardKinematicsRequest = serde_json::from_value(serde_json::json!({
            "robot": {"preset": "forrest"},
            "joint_positions": {"l_hip_pitch": -0.4, "l_knee": -0.8, "r_hip_roll": 0.2, "r_ankle_pitch": 1.2},
            "base": {"xyz_m": [0.1, 0.2, 0.9], "rpy_rad": [0.3, -1.4, 2.9]}
        }))
        .unwrap();
        let r = forward_kinematics(req, &Ctx::detached()).unwrap();
        let poses = r.links.iter().map(|l| &l.pose).chain(r.frames.iter().map(|f| &f.pose));
        let mut n = 0;
        for p in poses.chain(r.feet.iter().map(|f| &f.sole)) {
            let [x, y, z, w] = p.quat_xyzw;
            assert!(w >= 0.0, "{p:?}");
            // Unit to round-off (a few ulps of the products FK composed).
            assert!(((x * x + y * y + z * z + w * w).sqrt() - 1.0).abs() < 1e-15, "{p:?}");
            let q = UnitQuaternion::new_unchecked(Quaternion::new(w, x, y, z));
            let m = Matrix3::from_fn(|i, j| p.rotation[i][j]);
            // The matrix and the quaternion are one rotation, to round-off.
            assert!((q.to_rotation_matrix().matrix() - m).abs().max() < 1e-15, "{p:?}");
            n += 1;
        }
        assert!(n > 13, "{n} poses");
    }
}
