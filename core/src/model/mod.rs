//! The robot model: a kinematic tree on a floating base.
//!
//! A [`Model`] is a tree of rigid bodies ("links"). Body 0 is the floating
//! base; every other body `b` hangs from its parent through exactly one
//! one-degree-of-freedom joint, `moving_joints()[b - 1]`.
//!
//! Mimic joints (URDF's `<mimic>`, as Pinocchio 3 models them): a moving
//! joint may follow another, `q_mimic = multiplier · q_source + offset`,
//! and then has no coordinate of its own. The configuration is the base
//! pose plus one coordinate per **independent** joint, [`Model::joints`]
//! (`nq = joints().len()`); [`Model::moving_joints`] lists every joint that
//! moves a body, mimic or not, and [`Model::coordinate`] says which
//! coordinate drives each and how. The algorithms run over the moving
//! joints with the expanded positions `multiplier · q[index] + offset`
//! (velocities and accelerations `multiplier · q̇[index]`, `multiplier ·
//! q̈[index]`); a Jacobian adds each moving joint's column, times its
//! multiplier, to its coordinate's column (`J_source += multiplier ·
//! J_mimic`), and RNEA adds each joint's projected torque, times its
//! multiplier, to its coordinate (`τ_source += multiplier · τ_mimic`, the
//! transpose of the same map). A mimic of a mimic is resolved to the
//! independent joint at the end of the chain (multipliers multiplied,
//! offsets carried); a cycle is refused. Without mimic joints,
//! `moving_joints() == joints()` and `coordinate(j) = (j, 1, 0)`.
//! Bodies are stored in topological order (a parent always comes before its
//! children), which lets forward passes run from 0 up and subtree
//! accumulations run from the last body down.
//!
//! Placement convention (URDF's): joint `j` is placed in its parent body's
//! frame by `joint.placement`; its child body's frame is
//! `placement · motion(q_j)`, where the motion is a rotation by `q_j` \[rad\]
//! about `axis` (revolute) or a translation by `q_j` \[m\] along it
//! (prismatic). Each body's mass \[kg\], centre of mass \[m\] and inertia
//! about its centre of mass \[kg·m²\] are expressed in its own frame.
//!
//! A model is immutable once built by [`ModelBuilder`]; algorithms take
//! `&Model` and write into a [`Data`] made once per model.

mod builder;
mod data;
pub mod inertia;
pub mod presets;
pub mod urdf;

pub use builder::{FootSpec, FrameSpec, JointSpec, LinkSpec, MimicSpec, ModelBuilder, ModelItem, ModelProblem};
pub use data::Data;

use nalgebra::{Isometry3, Matrix3, Point2, Unit, Vector3};

/// Left or right; never derived from an index's parity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Side {
    /// The robot's left (+y in its base frame).
    Left,
    /// The robot's right (−y in its base frame).
    Right,
}

impl Side {
    /// Both sides, left first.
    pub const BOTH: [Side; 2] = [Side::Left, Side::Right];

    /// The other side.
    pub fn other(self) -> Side {
        match self {
            Side::Left => Side::Right,
            Side::Right => Side::Left,
        }
    }

    /// `"left"` or `"right"`.
    pub fn name(self) -> &'static str {
        match self {
            Side::Left => "left",
            Side::Right => "right",
        }
    }
}

/// How a joint moves its child body.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the joint axis; the coordinate is an angle \[rad\].
    Revolute,
    /// Translation along the joint axis; the coordinate is a length \[m\].
    Prismatic,
}

/// A joint's limits, in the joint's own units (rad, rad/s, N·m for a
/// revolute joint; m, m/s, N for a prismatic one). `None` means unlimited
/// or not rated.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct JointLimits {
    /// Lowest position \[rad | m\].
    pub lower: Option<f64>,
    /// Highest position \[rad | m\].
    pub upper: Option<f64>,
    /// Largest speed magnitude \[rad/s | m/s\].
    pub velocity: Option<f64>,
    /// Largest torque or force magnitude \[N·m | N\].
    pub effort: Option<f64>,
}

/// A rigid body of the tree.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// Unique name (shared namespace with frames).
    pub name: String,
    /// Index of the parent body; `None` only for the base (body 0).
    pub parent: Option<usize>,
    /// Mass \[kg\], ≥ 0 (a massless body is a pure kinematic link).
    pub mass: f64,
    /// Centre of mass in the body frame \[m\].
    pub com: Vector3<f64>,
    /// Inertia about the centre of mass, in the body frame \[kg·m²\].
    pub inertia: Matrix3<f64>,
}

/// How a moving joint's position follows the model's coordinates:
/// `q_joint = multiplier · q[index] + offset` (`1 · q[index] + 0` for an
/// independent joint).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coordinate {
    /// Index into [`Model::joints`] (and into every joint vector).
    pub index: usize,
    /// Multiplier (1 for an independent joint).
    pub multiplier: f64,
    /// Offset \[rad | m\] (0 for an independent joint).
    pub offset: f64,
}

impl Coordinate {
    /// This joint's position from the coordinates `q`.
    pub fn position(&self, q: &[f64]) -> f64 {
        self.multiplier * q[self.index] + self.offset
    }
}

/// A one-degree-of-freedom joint.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Unique name.
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Body the joint is mounted on.
    pub parent: usize,
    /// Body the joint moves (`b` for `moving_joints()[b - 1]`).
    pub child: usize,
    /// Joint frame in the parent body's frame, at q = 0.
    pub placement: Isometry3<f64>,
    /// Unit axis in the joint frame.
    pub axis: Unit<Vector3<f64>>,
    /// Position, velocity and effort limits.
    pub limits: JointLimits,
}

/// A named frame fixed to a body (a sole, a sensor, a merged URDF link).
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Unique name (shared namespace with bodies).
    pub name: String,
    /// Body it is fixed to.
    pub body: usize,
    /// Placement in the body frame.
    pub placement: Isometry3<f64>,
}

/// A foot: the body it belongs to, its sole frame and its sole polygon.
///
/// The sole frame has its origin on the sole surface, z along the sole's
/// outward normal reversed (up, into the foot), x towards the toe. The sole
/// polygon is convex, counter-clockwise seen from +z, in the sole frame's
/// x–y plane \[m\].
#[derive(Debug, Clone, PartialEq)]
pub struct Foot {
    /// Which foot.
    pub side: Side,
    /// Index into [`Model::frames`] of the sole frame.
    pub sole_frame: usize,
    /// Convex sole polygon in the sole frame, counter-clockwise \[m\].
    pub polygon: Vec<Point2<f64>>,
}

/// A leg: the joints from the base to a foot, hip first.
#[derive(Debug, Clone, PartialEq)]
pub struct Leg {
    /// Which leg.
    pub side: Side,
    /// Joint indices along the path from the base to the foot's body.
    pub joints: Vec<usize>,
}

/// A validated, immutable robot model. Build one with [`ModelBuilder`].
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    name: String,
    bodies: Vec<Body>,
    joints: Vec<Joint>,
    moving: Vec<Joint>,
    coordinates: Vec<Coordinate>,
    frames: Vec<Frame>,
    feet: Vec<Foot>,
    legs: Vec<Leg>,
    total_mass: f64,
}

impl Model {
    /// The model's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Bodies in topological order; body 0 is the floating base.
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }

    /// The independent joints, one per coordinate: `q[j]` is the position
    /// of `joints()[j]`. Without mimic joints `joints()[j]` moves body
    /// `j + 1`.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// Every joint that moves a body, mimic joints included:
    /// `moving_joints()[b - 1]` moves body `b`.
    pub fn moving_joints(&self) -> &[Joint] {
        &self.moving
    }

    /// The coordinate that drives `moving_joints()[m]`, and how.
    pub fn coordinate(&self, m: usize) -> Coordinate {
        self.coordinates[m]
    }

    /// Whether any joint mimics another.
    pub fn has_mimic_joints(&self) -> bool {
        self.moving.len() != self.joints.len()
    }

    /// Whether `moving_joints()[m]` mimics another joint (then
    /// [`Model::coordinate`] names the independent joint it follows).
    pub fn is_mimic(&self, m: usize) -> bool {
        self.moving[m].name != self.joints[self.coordinates[m].index].name
    }

    /// Named frames fixed to bodies.
    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }

    /// Feet, left first.
    pub fn feet(&self) -> &[Foot] {
        &self.feet
    }

    /// Legs, left first: the joints from the base to each foot.
    pub fn legs(&self) -> &[Leg] {
        &self.legs
    }

    /// Number of joint coordinates, one per independent joint (the base
    /// pose is separate).
    pub fn nq(&self) -> usize {
        self.joints.len()
    }

    /// Sum of all body masses \[kg\].
    pub fn total_mass(&self) -> f64 {
        self.total_mass
    }

    /// The foot on `side`, if the model has one.
    pub fn foot(&self, side: Side) -> Option<&Foot> {
        self.feet.iter().find(|f| f.side == side)
    }

    /// The leg on `side`, if the model has one.
    pub fn leg(&self, side: Side) -> Option<&Leg> {
        self.legs.iter().find(|l| l.side == side)
    }

    /// Index of the joint called `name`.
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// Index of the body called `name`.
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name == name)
    }

    /// The moving joint (an index into [`Model::moving_joints`]) that moves
    /// body `body` (`None` for the base).
    pub fn parent_joint(&self, body: usize) -> Option<usize> {
        body.checked_sub(1)
    }
}
