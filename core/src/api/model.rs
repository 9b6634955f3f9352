//! The robot model on the wire, and its conversion to and from
//! [`crate::model::Model`].
//!
//! A `RobotModel` is what `GET /v1/robots/{id}` and the URDF import return
//! and what any request accepts inline as `{"model": …}`. Link frames and
//! joint placements follow URDF: a joint's `origin` places its frame in the
//! parent link's frame; the child link's frame is that frame moved by the
//! joint. `rpy_rad` is URDF's fixed-axis roll–pitch–yaw,
//! `R = Rz(yaw) · Ry(pitch) · Rx(roll)`.

use super::limits::{MAX_FRAMES, MAX_JOINTS, MAX_LINKS, MAX_POLYGON_VERTICES};
use super::problem::{FieldError, Problem, ProblemKind};
use crate::model::{
    FootSpec, FrameSpec, JointKind, JointLimits, JointSpec, LinkSpec, MimicSpec, Model, ModelBuilder, ModelItem,
    ModelProblem, Side,
};
use nalgebra::{Isometry3, Matrix3, Point2, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};
use std::borrow::Cow;

/// Left or right.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum SideName {
    /// The robot's left foot or leg.
    Left,
    /// The robot's right foot or leg.
    Right,
}

impl From<SideName> for Side {
    fn from(s: SideName) -> Side {
        match s {
            SideName::Left => Side::Left,
            SideName::Right => Side::Right,
        }
    }
}

impl From<Side> for SideName {
    fn from(s: Side) -> SideName {
        match s {
            Side::Left => SideName::Left,
            Side::Right => SideName::Right,
        }
    }
}

/// A rigid transform: translation, then URDF roll–pitch–yaw.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct Origin {
    /// Translation (m).
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(min_items = 3, max_items = 3))]
    pub xyz_m: [f64; 3],
    /// Fixed-axis roll, pitch, yaw (rad): `R = Rz(yaw) Ry(pitch) Rx(roll)`.
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(min_items = 3, max_items = 3))]
    pub rpy_rad: [f64; 3],
}

impl Origin {
    /// The transform this origin describes.
    pub fn to_isometry(&self) -> Isometry3<f64> {
        let [r, p, y] = self.rpy_rad;
        Isometry3::from_parts(Translation3::from(Vector3::from(self.xyz_m)), UnitQuaternion::from_euler_angles(r, p, y))
    }

    /// The origin of a transform: its rotation as URDF's rpy,
    /// `R = Rz(yaw)·Ry(pitch)·Rx(roll)`, extracted so that
    /// [`Origin::to_isometry`] gives the rotation back to round-off even
    /// next to pitch = ±π/2, where roll and yaw are ill-conditioned: yaw is
    /// `atan2(R₁₀, R₀₀)`, pitch `atan2(−R₂₀, √(R₀₀² + R₁₀²))`, and roll is
    /// taken from `Rz(yaw)ᵀ R` (its second row is `(0, cos roll, −sin roll)`),
    /// so that whatever digits yaw loses there, roll makes up for. (Reading
    /// each angle on its own, as `euler_angles()` does, lost 1e-11 on
    /// iCub's joint origins.)
    pub fn from_isometry(iso: &Isometry3<f64>) -> Origin {
        let r = iso.rotation.to_rotation_matrix();
        let m = r.matrix();
        let yaw = m[(1, 0)].atan2(m[(0, 0)]);
        let pitch = (-m[(2, 0)]).atan2(m[(0, 0)].hypot(m[(1, 0)]));
        let (sy, cy) = yaw.sin_cos();
        // Second row of Rz(yaw)ᵀ R.
        let (m11, m12) = (-sy * m[(0, 1)] + cy * m[(1, 1)], -sy * m[(0, 2)] + cy * m[(1, 2)]);
        let roll = (-m12).atan2(m11);
        Origin { xyz_m: iso.translation.vector.into(), rpy_rad: [roll, pitch, yaw] }
    }
}

/// Rotational inertia about the centre of mass, in the link frame (kg·m²).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct Inertia {
    /// Ixx (kg·m²).
    pub ixx: f64,
    /// Iyy (kg·m²).
    pub iyy: f64,
    /// Izz (kg·m²).
    pub izz: f64,
    /// Ixy (kg·m²) (tensor entry, not the negated product).
    #[serde(default)]
    pub ixy: f64,
    /// Ixz (kg·m²).
    #[serde(default)]
    pub ixz: f64,
    /// Iyz (kg·m²).
    #[serde(default)]
    pub iyz: f64,
}

impl Inertia {
    /// The symmetric 3×3 tensor.
    pub fn to_matrix(&self) -> Matrix3<f64> {
        Matrix3::new(self.ixx, self.ixy, self.ixz, self.ixy, self.iyy, self.iyz, self.ixz, self.iyz, self.izz)
    }

    /// The six independent entries of a symmetric tensor.
    pub fn from_matrix(m: &Matrix3<f64>) -> Inertia {
        Inertia { ixx: m[(0, 0)], iyy: m[(1, 1)], izz: m[(2, 2)], ixy: m[(0, 1)], ixz: m[(0, 2)], iyz: m[(1, 2)] }
    }
}

/// A link: a rigid body with its mass properties.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct Link {
    /// Unique name among links and frames.
    pub name: String,
    /// Mass (kg), ≥ 0; a massless link must have zero inertia.
    pub mass_kg: f64,
    /// Centre of mass in the link frame (m).
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(min_items = 3, max_items = 3))]
    pub com_m: [f64; 3],
    /// Inertia about the centre of mass, in the link frame.
    #[serde(default)]
    pub inertia_kgm2: Inertia,
}

/// Revolute or prismatic.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum JointType {
    /// Rotation about the axis; position in rad.
    Revolute,
    /// Translation along the axis; position in m.
    Prismatic,
}

impl From<JointType> for JointKind {
    fn from(t: JointType) -> JointKind {
        match t {
            JointType::Revolute => JointKind::Revolute,
            JointType::Prismatic => JointKind::Prismatic,
        }
    }
}

impl From<JointKind> for JointType {
    fn from(k: JointKind) -> JointType {
        match k {
            JointKind::Revolute => JointType::Revolute,
            JointKind::Prismatic => JointType::Prismatic,
        }
    }
}

/// Joint limits; omit a field for "unlimited" or "not rated".
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct Limits {
    /// Lowest position (rad for revolute, m for prismatic).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lower: Option<f64>,
    /// Highest position (rad | m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub upper: Option<f64>,
    /// Largest speed (rad/s | m/s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity: Option<f64>,
    /// Largest torque (N·m) or force (N).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub effort: Option<f64>,
}

/// A one-degree-of-freedom joint between two links.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct Joint {
    /// Unique name among joints.
    pub name: String,
    /// Revolute or prismatic.
    #[serde(rename = "type")]
    pub joint_type: JointType,
    /// The link the joint is mounted on.
    pub parent_link: String,
    /// The link the joint moves.
    pub child_link: String,
    /// Joint frame in the parent link frame at zero position.
    #[serde(default)]
    pub origin: Origin,
    /// Axis in the joint frame (any non-zero length; normalised).
    #[cfg_attr(feature = "openapi", schema(min_items = 3, max_items = 3))]
    pub axis: [f64; 3],
    /// Position, velocity and effort limits.
    #[serde(default)]
    pub limits: Limits,
    /// This joint follows another (URDF's `<mimic>`): it has no position
    /// of its own, and operations take and report only the joints it does
    /// not mimic. Absent: an independent joint.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mimic: Option<Mimic>,
}

/// A mimic joint's law: `q = multiplier · q_joint + offset` (a chain of
/// mimics is resolved to the independent joint at its end).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct Mimic {
    /// The joint followed.
    pub joint: String,
    /// Multiplier.
    #[serde(default = "one")]
    #[cfg_attr(feature = "openapi", schema(default = one))]
    pub multiplier: f64,
    /// Offset (rad | m).
    #[serde(default = "zero")]
    #[cfg_attr(feature = "openapi", schema(default = zero))]
    pub offset: f64,
}

fn one() -> f64 {
    1.0
}

fn zero() -> f64 {
    0.0
}

/// A named frame fixed to a link.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct Frame {
    /// Unique name among links and frames.
    pub name: String,
    /// The link it is fixed to.
    pub link: String,
    /// Placement in the link frame.
    #[serde(default)]
    pub origin: Origin,
}

/// A foot: its link, sole frame and sole outline.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct Foot {
    /// Which foot.
    pub side: SideName,
    /// The link the sole is fixed to.
    pub link: String,
    /// Name of the sole frame (unique among links and frames).
    pub frame: String,
    /// Sole frame in the link frame: origin on the sole, z up into the
    /// foot, x towards the toe.
    #[serde(default)]
    pub sole_origin: Origin,
    /// Convex sole outline in the sole frame's x–y plane (m), either
    /// orientation (returned counter-clockwise).
    pub sole_polygon_m: Vec<[f64; 2]>,
}

/// What to do with a link inertia that is finite and symmetric but not
/// physical: a negative principal moment, or principal moments outside the
/// triangle inequality I₁ + I₂ ≥ I₃.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum InertiaHandling {
    /// Refuse the model.
    #[default]
    Strict,
    /// Use the inertia as given (kinematics and the CoM do not use it; the
    /// dynamics do, as given).
    Keep,
    /// Replace it by the nearest valid inertia with the same principal
    /// axes: negative moments raised to 0, then the excess e = I₃ − I₁ − I₂
    /// shared out (e/3 added to I₁ and I₂, taken from I₃).
    Repair,
}

impl InertiaHandling {
    fn is_strict(&self) -> bool {
        *self == InertiaHandling::Strict
    }
}

impl From<InertiaHandling> for crate::model::inertia::InertiaPolicy {
    fn from(h: InertiaHandling) -> Self {
        use crate::model::inertia::InertiaPolicy;
        match h {
            InertiaHandling::Strict => InertiaPolicy::Strict,
            InertiaHandling::Keep => InertiaPolicy::Keep,
            InertiaHandling::Repair => InertiaPolicy::Repair,
        }
    }
}

fn strict() -> InertiaHandling {
    InertiaHandling::Strict
}

/// A complete robot model: a tree of links on a floating base, and its feet.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct RobotModel {
    /// The model's name.
    pub name: String,
    /// The link attached to the floating base.
    pub base_link: String,
    /// Links, at most 256.
    pub links: Vec<Link>,
    /// Joints, at most 255; every link but the base has exactly one parent joint.
    pub joints: Vec<Joint>,
    /// Extra named frames (sensors, merged URDF links), at most 512.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub frames: Vec<Frame>,
    /// The left and the right foot.
    pub feet: Vec<Foot>,
    /// What to do with a link inertia that is not physical (see
    /// `InertiaHandling`). A URDF import that kept one says `keep` here, so
    /// that the model it returns is accepted as it is.
    #[serde(default = "strict", skip_serializing_if = "InertiaHandling::is_strict")]
    #[cfg_attr(feature = "openapi", schema(default = strict))]
    pub inertia: InertiaHandling,
}

/// The robot a request is about: a built-in preset or an inline model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum RobotRef {
    /// A preset id from `GET /v1/robots` (`"forrest"`, `"itu-biped"`).
    Preset(String),
    /// A complete model, as `GET /v1/robots/{id}` returns it.
    Model(Box<RobotModel>),
}

impl RobotRef {
    /// The model this reference names; `pointer` is where the reference
    /// sits in the request (`/robot`), for error pointers.
    pub fn resolve(&self, pointer: &str) -> Result<Cow<'static, Model>, Problem> {
        match self {
            RobotRef::Preset(id) => crate::model::presets::preset(id).map(Cow::Borrowed).ok_or_else(|| {
                let known: Vec<_> = crate::model::presets::PRESETS.iter().map(|p| p.id).collect();
                Problem::invalid(
                    format!("{pointer}/preset"),
                    format!("unknown preset '{id}'; known presets: {}", known.join(", ")),
                )
            }),
            RobotRef::Model(m) => m.to_model(&format!("{pointer}/model")).map(Cow::Owned),
        }
    }
}

impl RobotModel {
    /// Validates and builds the model; `pointer` is where this model sits
    /// in the request, for error pointers.
    pub fn to_model(&self, pointer: &str) -> Result<Model, Problem> {
        let counts = [
            ("links", self.links.len(), MAX_LINKS),
            ("joints", self.joints.len(), MAX_JOINTS),
            ("frames", self.frames.len(), MAX_FRAMES),
        ];
        for (field, n, max) in counts {
            if n > max {
                return Err(Problem::invalid(
                    format!("{pointer}/{field}"),
                    format!("{n} {field}; at most {max} are allowed"),
                ));
            }
        }
        for (i, f) in self.feet.iter().enumerate() {
            if f.sole_polygon_m.len() > MAX_POLYGON_VERTICES {
                return Err(Problem::invalid(
                    format!("{pointer}/feet/{i}/sole_polygon_m"),
                    format!("{} vertices; at most {MAX_POLYGON_VERTICES} are allowed", f.sole_polygon_m.len()),
                ));
            }
        }
        self.builder().build().map_err(|problems| model_problem(pointer, &problems))
    }

    fn builder(&self) -> ModelBuilder {
        let mut b = ModelBuilder::new(self.name.clone(), self.base_link.clone());
        b.inertia_policy(self.inertia.into());
        for l in &self.links {
            b.link(LinkSpec {
                name: l.name.clone(),
                mass: l.mass_kg,
                com: Vector3::from(l.com_m),
                inertia: l.inertia_kgm2.to_matrix(),
            });
        }
        for j in &self.joints {
            b.joint(JointSpec {
                name: j.name.clone(),
                kind: j.joint_type.into(),
                parent: j.parent_link.clone(),
                child: j.child_link.clone(),
                placement: j.origin.to_isometry(),
                axis: Vector3::from(j.axis),
                limits: JointLimits {
                    lower: j.limits.lower,
                    upper: j.limits.upper,
                    velocity: j.limits.velocity,
                    effort: j.limits.effort,
                },
            });
            if let Some(m) = &j.mimic {
                b.mimic(MimicSpec {
                    joint: j.name.clone(),
                    source: m.joint.clone(),
                    multiplier: m.multiplier,
                    offset: m.offset,
                });
            }
        }
        for f in &self.frames {
            b.frame(FrameSpec { name: f.name.clone(), link: f.link.clone(), placement: f.origin.to_isometry() });
        }
        for f in &self.feet {
            b.foot(FootSpec {
                side: f.side.into(),
                link: f.link.clone(),
                frame: f.frame.clone(),
                placement: f.sole_origin.to_isometry(),
                polygon: f.sole_polygon_m.iter().map(|&[x, y]| Point2::new(x, y)).collect(),
            });
        }
        b
    }

    /// The wire form of a built model (bodies in the model's order; the
    /// feet's sole frames appear under `feet`, not `frames`).
    pub fn from_model(model: &Model) -> RobotModel {
        let bodies = model.bodies();
        let sole_frames: Vec<usize> = model.feet().iter().map(|f| f.sole_frame).collect();
        RobotModel {
            name: model.name().to_string(),
            base_link: bodies[0].name.clone(),
            links: bodies
                .iter()
                .map(|b| Link {
                    name: b.name.clone(),
                    mass_kg: b.mass,
                    com_m: b.com.into(),
                    inertia_kgm2: Inertia::from_matrix(&b.inertia),
                })
                .collect(),
            joints: model
                .moving_joints()
                .iter()
                .enumerate()
                .map(|(m, j)| Joint {
                    name: j.name.clone(),
                    joint_type: j.kind.into(),
                    parent_link: bodies[j.parent].name.clone(),
                    child_link: bodies[j.child].name.clone(),
                    origin: Origin::from_isometry(&j.placement),
                    axis: j.axis.into_inner().into(),
                    limits: Limits {
                        lower: j.limits.lower,
                        upper: j.limits.upper,
                        velocity: j.limits.velocity,
                        effort: j.limits.effort,
                    },
                    mimic: model.is_mimic(m).then(|| {
                        let c = model.coordinate(m);
                        Mimic {
                            joint: model.joints()[c.index].name.clone(),
                            multiplier: c.multiplier,
                            offset: c.offset,
                        }
                    }),
                })
                .collect(),
            frames: model
                .frames()
                .iter()
                .enumerate()
                .filter(|(i, _)| !sole_frames.contains(i))
                .map(|(_, f)| Frame {
                    name: f.name.clone(),
                    link: bodies[f.body].name.clone(),
                    origin: Origin::from_isometry(&f.placement),
                })
                .collect(),
            feet: model
                .feet()
                .iter()
                .map(|f| {
                    let frame = &model.frames()[f.sole_frame];
                    Foot {
                        side: f.side.into(),
                        link: bodies[frame.body].name.clone(),
                        frame: frame.name.clone(),
                        sole_origin: Origin::from_isometry(&frame.placement),
                        sole_polygon_m: f.polygon.iter().map(|p| [p.x, p.y]).collect(),
                    }
                })
                .collect(),
            // A model holds an unphysical inertia only if it was built to
            // keep it: say so, so that the wire model builds again.
            inertia: if bodies.iter().any(|b| crate::model::inertia::inertia_problem(&b.inertia).is_some()) {
                InertiaHandling::Keep
            } else {
                InertiaHandling::Strict
            },
        }
    }
}

/// The builder's problems as one 422, each with a pointer under `base`.
pub(crate) fn model_problem(base: &str, problems: &[ModelProblem]) -> Problem {
    let errors: Vec<FieldError> = problems
        .iter()
        .map(|p| {
            let item = match p.item {
                ModelItem::Model => String::new(),
                ModelItem::Link(i) => format!("/links/{i}"),
                ModelItem::Joint(i) => format!("/joints/{i}"),
                ModelItem::Frame(i) => format!("/frames/{i}"),
                ModelItem::Foot(i) => format!("/feet/{i}"),
            };
            let field = if p.field.is_empty() { String::new() } else { format!("/{}", p.field) };
            FieldError { pointer: format!("{base}{item}{field}"), message: p.message.clone() }
        })
        .collect();
    let n = errors.len();
    let mut problem = Problem::new(
        ProblemKind::InvalidModel,
        format!("{n} problem{} in the robot model: {}", if n == 1 { "" } else { "s" }, errors[0].message),
    );
    problem.errors = errors;
    problem
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::forward_kinematics;
    use crate::model::Data;
    use crate::model::presets::{PRESETS, preset};

    /// Domain → wire → domain must give the same kinematics: rpy from a
    /// rotation (including the gimbal-locked Ry(±π/2) placements of
    /// FORREST) must rebuild the same rotation.
    #[test]
    fn presets_round_trip_through_the_wire_model() {
        for p in PRESETS {
            let original = preset(p.id).unwrap();
            let wire = RobotModel::from_model(original);
            let json = serde_json::to_string(&wire).unwrap();
            let back: RobotModel = serde_json::from_str(&json).unwrap();
            let rebuilt = back.to_model("").unwrap();
            let (mut d1, mut d2) = (Data::new(original), Data::new(&rebuilt));
            let q: Vec<f64> = (0..original.nq()).map(|i| (i as f64 * 0.37).cos() * 0.4).collect();
            forward_kinematics(original, &mut d1, &Isometry3::identity(), &q);
            forward_kinematics(&rebuilt, &mut d2, &Isometry3::identity(), &q);
            for (a, b) in d1.body_placements.iter().zip(&d2.body_placements) {
                assert!((a.to_homogeneous() - b.to_homogeneous()).abs().max() < 1e-12, "{}", p.id);
            }
            assert_eq!(original.feet(), rebuilt.feet());
        }
    }

    /// rpy → rotation → rpy → rotation gives the rotation back to 1e-15
    /// (round-off of a few products of sines), also within 1e-12 of
    /// pitch = ±π/2 and on it, where the angles themselves are not unique.
    #[test]
    fn origins_round_trip_to_round_off_even_near_gimbal_lock() {
        let h = std::f64::consts::FRAC_PI_2;
        let mut worst: f64 = 0.0;
        for k in 0..2000 {
            let t = k as f64;
            let near = [0.0, 1e-3, 1e-6, 1e-9, 1e-12, 0.0][k % 6];
            let pitch = match k % 3 {
                0 => 1.5 * (0.37 * t).sin(),
                1 => h - near * (t * 0.7).cos(),
                _ => -h + near * (t * 1.3).sin(),
            };
            let o =
                Origin { xyz_m: [0.1, -0.2, 0.3], rpy_rad: [3.0 * (0.11 * t).sin(), pitch, 3.1 * (0.23 * t).cos()] };
            let iso = o.to_isometry();
            let back = Origin::from_isometry(&iso).to_isometry();
            let e =
                (back.rotation.to_rotation_matrix().matrix() - iso.rotation.to_rotation_matrix().matrix()).abs().max();
            worst = worst.max(e);
            assert_eq!(back.translation, iso.translation);
        }
        assert!(worst < 1e-15, "worst {worst:e}");
    }

    #[test]
    fn every_problem_is_reported_with_a_pointer() {
        let mut wire = RobotModel::from_model(preset("forrest").unwrap());
        wire.links[0].mass_kg = -1.0;
        wire.links[3].inertia_kgm2.ixx = 5.0;
        wire.joints[2].axis = [0.0; 3];
        wire.joints[4].child_link = "nowhere".into();
        let p = wire.to_model("/robot/model").unwrap_err();
        let pointers: Vec<_> = p.errors.iter().map(|e| e.pointer.as_str()).collect();
        for expected in [
            "/robot/model/links/0/mass_kg",
            "/robot/model/links/3/inertia_kgm2",
            "/robot/model/joints/2/axis",
            "/robot/model/joints/4/child_link",
        ] {
            assert!(pointers.contains(&expected), "{expected} missing from {pointers:?}");
        }
        assert_eq!(p.status, 422);
    }
}
