//! Building and validating a [`Model`].
//!
//! The builder takes links, joints, frames and feet by name, in any order,
//! and either returns a model or **every** problem it found, each naming
//! the offending item and the field (wire field names, so the API can point
//! at them). Checks: finite numbers everywhere; link mass ≥ 0 with zero
//! allowed only for a massless link (zero inertia too) and a positive
//! total mass; physical inertia ([`super::inertia::check_inertia`]; by the
//! builder's [`InertiaPolicy`], an unphysical one can instead be kept or
//! repaired); non-zero joint
//! axes; ordered, non-negative limits; unique names; one parent joint per
//! link, none for the base; every link connected to the base (which also
//! excludes cycles); a left and a right foot on existing links with convex
//! sole polygons of non-zero area.
//!
//! The built model stores bodies in depth-first order from the base,
//! siblings in the order their joints were given, and derives each leg as
//! the joints on the path from the base to the foot's body.

use super::inertia::{InertiaPolicy, inertia_problem, repair_inertia};
use super::{Body, Coordinate, Foot, Frame, Joint, JointKind, JointLimits, Leg, Model, Side};
use crate::stability::polygon::{is_strictly_convex_ccw, signed_area};
use nalgebra::{Isometry3, Matrix3, Point2, Unit, Vector3};
use std::collections::{HashMap, HashSet};

/// Smallest accepted joint-axis length before normalisation (the axis is a
/// direction; a near-zero vector has none).
const MIN_AXIS_NORM: f64 = 1e-9;

/// Largest inertia entry \[kg·m²\] a massless link may carry (round-off of
/// an exporter, not a real body).
const MASSLESS_INERTIA_TOLERANCE: f64 = 1e-12;

/// A link to add: name and mass properties in its own frame.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkSpec {
    /// Unique name.
    pub name: String,
    /// Mass \[kg\].
    pub mass: f64,
    /// Centre of mass in the link frame \[m\].
    pub com: Vector3<f64>,
    /// Inertia about the centre of mass in the link frame \[kg·m²\].
    pub inertia: Matrix3<f64>,
}

/// A mimic joint: `joint` follows `source`, `q = multiplier · q_source +
/// offset` (URDF's `<mimic>`).
#[derive(Debug, Clone, PartialEq)]
pub struct MimicSpec {
    /// The joint that follows (a joint of the specification).
    pub joint: String,
    /// The joint it follows (itself possibly a mimic: chains are resolved).
    pub source: String,
    /// Multiplier.
    pub multiplier: f64,
    /// Offset \[rad | m\].
    pub offset: f64,
}

/// A joint to add, connecting two links by name.
#[derive(Debug, Clone, PartialEq)]
pub struct JointSpec {
    /// Unique name.
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Name of the parent link.
    pub parent: String,
    /// Name of the child link.
    pub child: String,
    /// Joint frame in the parent link frame at q = 0.
    pub placement: Isometry3<f64>,
    /// Axis in the joint frame (normalised by the builder).
    pub axis: Vector3<f64>,
    /// Limits.
    pub limits: JointLimits,
}

/// A named frame to fix to a link.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameSpec {
    /// Unique name among links and frames.
    pub name: String,
    /// Link it is fixed to.
    pub link: String,
    /// Placement in the link frame.
    pub placement: Isometry3<f64>,
}

/// A foot to declare: its link, its sole frame and its sole outline.
#[derive(Debug, Clone, PartialEq)]
pub struct FootSpec {
    /// Which foot.
    pub side: Side,
    /// Link the sole is fixed to.
    pub link: String,
    /// Name of the sole frame (unique among links and frames).
    pub frame: String,
    /// Sole frame in the link frame: origin on the sole, z up into the
    /// foot, x towards the toe.
    pub placement: Isometry3<f64>,
    /// Convex sole outline in the sole frame's x–y plane \[m\]; either
    /// orientation is accepted and stored counter-clockwise.
    pub polygon: Vec<Point2<f64>>,
}

/// Which part of a model specification a problem concerns (indices into
/// the builder's lists, in the order items were added).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelItem {
    /// The model as a whole (name, base link, total mass).
    Model,
    /// `links[i]`.
    Link(usize),
    /// `joints[i]`.
    Joint(usize),
    /// `frames[i]`.
    Frame(usize),
    /// `feet[i]`.
    Foot(usize),
}

/// One validation problem: where, which field, and what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelProblem {
    /// The item concerned.
    pub item: ModelItem,
    /// The field concerned, as a wire path relative to the item
    /// (`"mass_kg"`, `"inertia_kgm2"`, `"limits/lower"`), or `""`.
    pub field: &'static str,
    /// What is wrong and what is allowed, naming the item.
    pub message: String,
}

/// Collects a model specification and validates it into a [`Model`].
#[derive(Debug, Clone, Default)]
pub struct ModelBuilder {
    name: String,
    base: String,
    links: Vec<LinkSpec>,
    joints: Vec<JointSpec>,
    frames: Vec<FrameSpec>,
    feet: Vec<FootSpec>,
    mimics: Vec<MimicSpec>,
    inertia: InertiaPolicy,
}

impl ModelBuilder {
    /// A builder for a model called `name` whose floating base is the link
    /// called `base_link`.
    pub fn new(name: impl Into<String>, base_link: impl Into<String>) -> Self {
        ModelBuilder { name: name.into(), base: base_link.into(), ..Default::default() }
    }

    /// What to do with a link inertia that is well formed but not physical
    /// (a negative principal moment, the triangle inequality violated):
    /// refuse it ([`InertiaPolicy::Strict`], the default), keep it, or
    /// repair it ([`repair_inertia`]).
    pub fn inertia_policy(&mut self, policy: InertiaPolicy) -> &mut Self {
        self.inertia = policy;
        self
    }

    /// Adds a link.
    pub fn link(&mut self, link: LinkSpec) -> &mut Self {
        self.links.push(link);
        self
    }

    /// Adds a joint.
    pub fn joint(&mut self, joint: JointSpec) -> &mut Self {
        self.joints.push(joint);
        self
    }

    /// Makes a joint follow another (see [`MimicSpec`]).
    pub fn mimic(&mut self, mimic: MimicSpec) -> &mut Self {
        self.mimics.push(mimic);
        self
    }

    /// Adds a named frame.
    pub fn frame(&mut self, frame: FrameSpec) -> &mut Self {
        self.frames.push(frame);
        self
    }

    /// Declares a foot.
    pub fn foot(&mut self, foot: FootSpec) -> &mut Self {
        self.feet.push(foot);
        self
    }

    /// Validates the specification; on success the model, otherwise every
    /// problem found.
    pub fn build(&self) -> Result<Model, Vec<ModelProblem>> {
        let mut problems = Vec::new();
        let mut report = |item, field, message: String| problems.push(ModelProblem { item, field, message });

        if self.name.trim().is_empty() {
            report(ModelItem::Model, "name", "the model name is empty".into());
        }
        if self.links.is_empty() {
            report(ModelItem::Model, "links", "the model has no links; it needs at least a base".into());
        }

        // Names: links and frames share one namespace (both are frames a
        // user can ask for); joints have their own.
        let mut link_index = HashMap::new();
        for (i, l) in self.links.iter().enumerate() {
            if l.name.trim().is_empty() {
                report(ModelItem::Link(i), "name", format!("link {i} has an empty name"));
            } else if link_index.insert(l.name.as_str(), i).is_some() {
                report(ModelItem::Link(i), "name", format!("link name '{}' is used twice", l.name));
            }
            check_link(l, i, self.inertia, &mut report);
        }
        let base = match link_index.get(self.base.as_str()) {
            Some(&b) => Some(b),
            None => {
                report(ModelItem::Model, "base_link", format!("base link '{}' is not one of the links", self.base));
                None
            }
        };
        let mut frame_names: HashSet<&str> = HashSet::new();
        let frame_names_of = self
            .frames
            .iter()
            .enumerate()
            .map(|(i, f)| (ModelItem::Frame(i), f.name.as_str()))
            .chain(self.feet.iter().enumerate().map(|(i, f)| (ModelItem::Foot(i), f.frame.as_str())));
        for (item, name) in frame_names_of {
            let field = if matches!(item, ModelItem::Foot(_)) { "frame" } else { "name" };
            if name.trim().is_empty() {
                report(item, field, "frame name is empty".into());
            } else if link_index.contains_key(name) || !frame_names.insert(name) {
                report(item, field, format!("frame name '{name}' is already used by a link or frame"));
            }
        }

        // Joints and the parent relation.
        let mut joint_names = HashSet::new();
        let mut parent_joint: Vec<Option<usize>> = vec![None; self.links.len()];
        for (j, spec) in self.joints.iter().enumerate() {
            let item = ModelItem::Joint(j);
            if spec.name.trim().is_empty() {
                report(item, "name", format!("joint {j} has an empty name"));
            } else if !joint_names.insert(spec.name.as_str()) {
                report(item, "name", format!("joint name '{}' is used twice", spec.name));
            }
            check_joint(spec, &mut report, item);
            let parent = link_index.get(spec.parent.as_str()).copied();
            if parent.is_none() {
                report(
                    item,
                    "parent_link",
                    format!("joint '{}': parent link '{}' does not exist", spec.name, spec.parent),
                );
            }
            match link_index.get(spec.child.as_str()).copied() {
                None => report(
                    item,
                    "child_link",
                    format!("joint '{}': child link '{}' does not exist", spec.name, spec.child),
                ),
                Some(c) if Some(c) == base => report(
                    item,
                    "child_link",
                    format!(
                        "joint '{}': the base link '{}' cannot be a child; it hangs from the floating base",
                        spec.name, spec.child
                    ),
                ),
                Some(c) if Some(c) == parent => report(
                    item,
                    "child_link",
                    format!("joint '{}' connects link '{}' to itself", spec.name, spec.child),
                ),
                Some(c) => match parent_joint[c] {
                    Some(other) => report(
                        item,
                        "child_link",
                        format!(
                            "link '{}' already has parent joint '{}'; a tree gives every link one parent",
                            spec.child, self.joints[other].name
                        ),
                    ),
                    None => parent_joint[c] = Some(j),
                },
            }
        }

        // Connectivity: depth-first from the base; children in joint order.
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); self.links.len()];
        for (j, spec) in self.joints.iter().enumerate() {
            if let (Some(&p), Some(&c)) = (link_index.get(spec.parent.as_str()), link_index.get(spec.child.as_str()))
                && parent_joint[c] == Some(j)
            {
                children[p].push(c);
            }
        }
        let mut order = Vec::with_capacity(self.links.len());
        if let Some(b) = base {
            let mut stack = vec![b];
            let mut seen = vec![false; self.links.len()];
            while let Some(l) = stack.pop() {
                if std::mem::replace(&mut seen[l], true) {
                    continue;
                }
                order.push(l);
                stack.extend(children[l].iter().rev());
            }
            for (i, l) in self.links.iter().enumerate() {
                if !seen[i] {
                    report(
                        ModelItem::Link(i),
                        "",
                        format!(
                            "link '{}' is not connected to the base link '{}' (no chain of joints leads to it, or it is part of a cycle)",
                            l.name, self.base
                        ),
                    );
                }
            }
        }

        let mimic_of = self.resolve_mimics(&mut report);

        // Frames and feet.
        for (i, f) in self.frames.iter().enumerate() {
            if !link_index.contains_key(f.link.as_str()) {
                report(ModelItem::Frame(i), "link", format!("frame '{}': link '{}' does not exist", f.name, f.link));
            }
            if !is_finite_isometry(&f.placement) {
                report(ModelItem::Frame(i), "origin", format!("frame '{}': origin is not finite", f.name));
            }
        }
        let mut polygons = Vec::with_capacity(self.feet.len());
        for (i, f) in self.feet.iter().enumerate() {
            let item = ModelItem::Foot(i);
            if self.feet[..i].iter().any(|g| g.side == f.side) {
                report(item, "side", format!("there are two {} feet", f.side.name()));
            }
            if !link_index.contains_key(f.link.as_str()) {
                report(item, "link", format!("{} foot: link '{}' does not exist", f.side.name(), f.link));
            }
            if !is_finite_isometry(&f.placement) {
                report(item, "sole_origin", format!("{} foot: sole origin is not finite", f.side.name()));
            }
            // A leg is driven joint by joint (leg IK): no mimic on it.
            let mut link = link_index.get(f.link.as_str()).copied();
            let mut steps = 0;
            while let Some(j) = link.and_then(|l| parent_joint[l]) {
                if let Some(m) = &mimic_of[j] {
                    report(
                        item,
                        "link",
                        format!(
                            "{} foot: joint '{}' on the leg mimics joint '{}'; a leg's joints must be independent",
                            f.side.name(),
                            self.joints[j].name,
                            self.joints[m.index].name
                        ),
                    );
                    break;
                }
                link = link_index.get(self.joints[j].parent.as_str()).copied();
                steps += 1;
                if steps > self.joints.len() {
                    break; // a cycle, reported above
                }
            }
            match sole_polygon(&f.polygon) {
                Ok(p) => polygons.push(p),
                Err(message) => {
                    report(item, "sole_polygon_m", format!("{} foot: {message}", f.side.name()));
                    polygons.push(Vec::new());
                }
            }
        }
        for side in Side::BOTH {
            if !self.feet.iter().any(|f| f.side == side) {
                report(
                    ModelItem::Model,
                    "feet",
                    format!("the model has no {} foot; gaitlab models bipeds and needs both", side.name()),
                );
            }
        }

        let total_mass: f64 = self.links.iter().map(|l| l.mass).sum();
        if total_mass <= 0.0 && self.links.iter().all(|l| l.mass.is_finite() && l.mass >= 0.0) {
            report(ModelItem::Model, "links", "the total mass is zero; at least one link needs mass".into());
        }

        if !problems.is_empty() {
            return Err(problems);
        }
        Ok(self.assemble(&order, &parent_joint, &link_index, &mimic_of, polygons, total_mass))
    }

    /// Each joint's mimic, resolved to the independent joint at the end of
    /// its chain: `(index of that joint spec, multiplier, offset)` in a
    /// [`Coordinate`] whose `index` is a joint-spec index.
    fn resolve_mimics(&self, report: &mut impl FnMut(ModelItem, &'static str, String)) -> Vec<Option<Coordinate>> {
        let index: HashMap<&str, usize> = self.joints.iter().enumerate().map(|(j, s)| (s.name.as_str(), j)).collect();
        let mut direct: Vec<Option<(usize, f64, f64)>> = vec![None; self.joints.len()];
        for m in &self.mimics {
            let Some(&j) = index.get(m.joint.as_str()) else {
                report(ModelItem::Model, "joints", format!("mimic: joint '{}' does not exist", m.joint));
                continue;
            };
            let item = ModelItem::Joint(j);
            let Some(&s) = index.get(m.source.as_str()) else {
                report(item, "mimic", format!("joint '{}' mimics joint '{}', which does not exist", m.joint, m.source));
                continue;
            };
            if !m.multiplier.is_finite() || !m.offset.is_finite() {
                report(item, "mimic", format!("joint '{}': mimic multiplier and offset must be finite", m.joint));
            } else if direct[j].is_some() {
                report(item, "mimic", format!("joint '{}' mimics more than one joint", m.joint));
            } else {
                direct[j] = Some((s, m.multiplier, m.offset));
            }
        }
        let mut resolved = vec![None; self.joints.len()];
        for j in 0..self.joints.len() {
            let Some(first) = direct[j] else { continue };
            // q_j = a · q_s + b, q_s = a' · q_t + b'  ⇒  q_j = (a a') q_t + (a b' + b).
            let (mut source, mut multiplier, mut offset) = first;
            let mut steps = 0;
            while let Some((next, a, b)) = direct[source] {
                offset += multiplier * b;
                multiplier *= a;
                source = next;
                steps += 1;
                if steps > self.joints.len() {
                    break;
                }
            }
            if steps > self.joints.len() || source == j {
                report(
                    ModelItem::Joint(j),
                    "mimic",
                    format!(
                        "joint '{}' is in a cycle of mimic joints; a chain must end at an independent joint",
                        self.joints[j].name
                    ),
                );
            } else if self.joints[source].kind != self.joints[j].kind {
                report(
                    ModelItem::Joint(j),
                    "mimic",
                    format!(
                        "joint '{}' mimics joint '{}' of another kind (revolute and prismatic)",
                        self.joints[j].name, self.joints[source].name
                    ),
                );
            } else {
                resolved[j] = Some(Coordinate { index: source, multiplier, offset });
            }
        }
        resolved
    }

    /// Puts a validated specification together in depth-first order.
    fn assemble(
        &self,
        order: &[usize],
        parent_joint: &[Option<usize>],
        link_index: &HashMap<&str, usize>,
        mimic_of: &[Option<Coordinate>],
        polygons: Vec<Vec<Point2<f64>>>,
        total_mass: f64,
    ) -> Model {
        let mut body_of_link = vec![0; self.links.len()];
        for (b, &l) in order.iter().enumerate() {
            body_of_link[l] = b;
        }
        let mut bodies = Vec::with_capacity(order.len());
        let mut joints = Vec::with_capacity(order.len().saturating_sub(1));
        let mut spec_of_moving = Vec::with_capacity(order.len().saturating_sub(1));
        for (b, &l) in order.iter().enumerate() {
            let spec = &self.links[l];
            let parent = parent_joint[l].map(|j| {
                let js = &self.joints[j];
                let p = body_of_link[link_index[js.parent.as_str()]];
                spec_of_moving.push(j);
                joints.push(Joint {
                    name: js.name.clone(),
                    kind: js.kind,
                    parent: p,
                    child: b,
                    placement: js.placement,
                    axis: Unit::new_normalize(js.axis),
                    limits: js.limits,
                });
                p
            });
            bodies.push(Body {
                name: spec.name.clone(),
                parent,
                mass: spec.mass,
                com: spec.com,
                inertia: match (self.inertia, inertia_problem(&spec.inertia)) {
                    (InertiaPolicy::Repair, Some(_)) => repair_inertia(&spec.inertia),
                    _ => spec.inertia,
                },
            });
        }
        let mut frames: Vec<Frame> = self
            .frames
            .iter()
            .map(|f| Frame {
                name: f.name.clone(),
                body: body_of_link[link_index[f.link.as_str()]],
                placement: f.placement,
            })
            .collect();
        let mut feet = Vec::with_capacity(2);
        for (f, polygon) in self.feet.iter().zip(polygons) {
            frames.push(Frame {
                name: f.frame.clone(),
                body: body_of_link[link_index[f.link.as_str()]],
                placement: f.placement,
            });
            feet.push(Foot { side: f.side, sole_frame: frames.len() - 1, polygon });
        }
        feet.sort_by_key(|f| f.side);
        let legs = feet
            .iter()
            .map(|foot| {
                let mut path = Vec::new();
                let mut b = frames[foot.sole_frame].body;
                while let Some(p) = bodies[b].parent {
                    path.push(b - 1);
                    b = p;
                }
                path.reverse();
                Leg { side: foot.side, joints: path }
            })
            .collect::<Vec<Leg>>();
        // The independent joints in body order, and each moving joint's coordinate.
        let moving = joints;
        let mut coordinate_of_spec = vec![usize::MAX; self.joints.len()];
        let mut joints = Vec::with_capacity(moving.len());
        for (m, joint) in moving.iter().enumerate() {
            if mimic_of[spec_of_moving[m]].is_none() {
                coordinate_of_spec[spec_of_moving[m]] = joints.len();
                joints.push(joint.clone());
            }
        }
        let coordinates: Vec<Coordinate> = spec_of_moving
            .iter()
            .map(|&j| match mimic_of[j] {
                None => Coordinate { index: coordinate_of_spec[j], multiplier: 1.0, offset: 0.0 },
                Some(c) => Coordinate { index: coordinate_of_spec[c.index], ..c },
            })
            .collect();
        // Leg joints are independent (checked): their coordinates.
        let legs = legs
            .into_iter()
            .map(|leg: Leg| Leg { side: leg.side, joints: leg.joints.iter().map(|&m| coordinates[m].index).collect() })
            .collect();
        Model { name: self.name.clone(), bodies, joints, moving, coordinates, frames, feet, legs, total_mass }
    }
}

fn check_link(l: &LinkSpec, i: usize, policy: InertiaPolicy, report: &mut impl FnMut(ModelItem, &'static str, String)) {
    let item = ModelItem::Link(i);
    let name = &l.name;
    if !l.mass.is_finite() || l.mass < 0.0 {
        report(item, "mass_kg", format!("link '{name}': mass {} kg must be finite and ≥ 0", l.mass));
    }
    if l.com.iter().any(|v| !v.is_finite()) {
        report(item, "com_m", format!("link '{name}': centre of mass is not finite"));
    }
    let problem = inertia_problem(&l.inertia).filter(|p| !p.is_physical() || policy == InertiaPolicy::Strict);
    if let Some(e) = problem {
        report(item, "inertia_kgm2", format!("link '{name}': {e}"));
    } else if l.mass == 0.0 && l.inertia.abs().max() > MASSLESS_INERTIA_TOLERANCE {
        report(
            item,
            "inertia_kgm2",
            format!("link '{name}' has no mass but a non-zero inertia; give it a mass or a zero inertia"),
        );
    }
}

fn check_joint(spec: &JointSpec, report: &mut impl FnMut(ModelItem, &'static str, String), item: ModelItem) {
    let name = &spec.name;
    if !is_finite_isometry(&spec.placement) {
        report(item, "origin", format!("joint '{name}': origin is not finite"));
    }
    if spec.axis.iter().any(|v| !v.is_finite()) || spec.axis.norm() < MIN_AXIS_NORM {
        report(item, "axis", format!("joint '{name}': axis must be a finite, non-zero vector"));
    }
    let l = &spec.limits;
    let fields = [
        (l.lower, "limits/lower"),
        (l.upper, "limits/upper"),
        (l.velocity, "limits/velocity"),
        (l.effort, "limits/effort"),
    ];
    for (value, field) in fields {
        if value.is_some_and(|v| !v.is_finite()) {
            report(item, field, format!("joint '{name}': {field} must be finite (omit it for no limit)"));
        }
    }
    if let (Some(lo), Some(hi)) = (l.lower, l.upper)
        && lo > hi
    {
        report(item, "limits/upper", format!("joint '{name}': upper limit {hi} is below lower limit {lo}"));
    }
    for (value, field) in [(l.velocity, "limits/velocity"), (l.effort, "limits/effort")] {
        if value.is_some_and(|v| v < 0.0) {
            report(item, field, format!("joint '{name}': {field} must be ≥ 0"));
        }
    }
}

fn is_finite_isometry(iso: &Isometry3<f64>) -> bool {
    iso.translation.vector.iter().chain(iso.rotation.coords.iter()).all(|v| v.is_finite())
}

/// Validates a sole outline and returns it counter-clockwise.
fn sole_polygon(polygon: &[Point2<f64>]) -> Result<Vec<Point2<f64>>, String> {
    if polygon.len() < 3 {
        return Err(format!("sole polygon has {} vertices; it needs at least 3", polygon.len()));
    }
    if polygon.iter().any(|p| !p.x.is_finite() || !p.y.is_finite()) {
        return Err("sole polygon has a non-finite vertex".into());
    }
    let mut ccw = polygon.to_vec();
    if signed_area(&ccw) < 0.0 {
        ccw.reverse();
    }
    if signed_area(&ccw).abs() <= crate::stability::polygon::GEOMETRY_TOLERANCE {
        return Err("sole polygon has zero area".into());
    }
    if !is_strictly_convex_ccw(&ccw) {
        return Err(
            "sole polygon is not strictly convex (a reflex, repeated or collinear vertex, or edges that cross)".into(),
        );
    }
    Ok(ccw)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn link(name: &str, mass: f64) -> LinkSpec {
        LinkSpec { name: name.into(), mass, com: Vector3::zeros(), inertia: Matrix3::identity() * 0.01 * mass }
    }

    fn joint(name: &str, parent: &str, child: &str) -> JointSpec {
        JointSpec {
            name: name.into(),
            kind: JointKind::Revolute,
            parent: parent.into(),
            child: child.into(),
            placement: Isometry3::translation(0.0, 0.0, -0.1),
            axis: Vector3::y(),
            limits: JointLimits::default(),
        }
    }

    fn foot(side: Side, link: &str) -> FootSpec {
        FootSpec {
            side,
            link: link.into(),
            frame: format!("{link}_sole"),
            placement: Isometry3::identity(),
            polygon: vec![
                Point2::new(0.1, 0.05),
                Point2::new(-0.1, 0.05),
                Point2::new(-0.1, -0.05),
                Point2::new(0.1, -0.05),
            ],
        }
    }

    /// A base with two one-joint legs.
    fn biped() -> ModelBuilder {
        let mut b = ModelBuilder::new("mini", "base");
        b.link(link("base", 2.0)).link(link("l_leg", 1.0)).link(link("r_leg", 1.0));
        b.joint(joint("l_hip", "base", "l_leg")).joint(joint("r_hip", "base", "r_leg"));
        b.foot(foot(Side::Left, "l_leg")).foot(foot(Side::Right, "r_leg"));
        b
    }

    fn problems(b: &ModelBuilder) -> Vec<(ModelItem, &'static str, String)> {
        b.build().unwrap_err().into_iter().map(|p| (p.item, p.field, p.message)).collect()
    }

    #[test]
    fn a_valid_biped_builds_with_derived_legs() {
        let m = biped().build().unwrap();
        assert_eq!(m.nq(), 2);
        assert_eq!(m.leg(Side::Left).unwrap().joints, vec![0]);
        assert_eq!(m.leg(Side::Right).unwrap().joints, vec![1]);
        assert_eq!(m.total_mass(), 4.0);
    }

    fn mimic(joint: &str, source: &str) -> MimicSpec {
        MimicSpec { joint: joint.into(), source: source.into(), multiplier: 0.5, offset: 0.1 }
    }

    /// Arms on the base: `a2` mimics `a1` (a chain: `a3` mimics `a2`). The
    /// coordinates are the independent joints only; legs keep theirs, in
    /// body order after the mimics are taken out.
    #[test]
    fn mimic_joints_have_no_coordinate_and_chains_resolve() {
        let mut b = biped();
        for a in ["a1", "a2", "a3"] {
            b.link(link(a, 0.5));
        }
        b.joint(joint("arm1", "base", "a1")).joint(joint("arm2", "base", "a2")).joint(joint("arm3", "a2", "a3"));
        b.mimic(mimic("arm2", "arm1")).mimic(mimic("arm3", "arm2"));
        let m = b.build().unwrap();
        assert_eq!(m.nq(), 3);
        assert_eq!(m.joints().iter().map(|j| j.name.as_str()).collect::<Vec<_>>(), ["l_hip", "r_hip", "arm1"]);
        assert_eq!(m.moving_joints().len(), 5);
        let arm3 = m.moving_joints().iter().position(|j| j.name == "arm3").unwrap();
        // q3 = 0.5 (0.5 q1 + 0.1) + 0.1 = 0.25 q1 + 0.15.
        let c = m.coordinate(arm3);
        assert_eq!((c.index, c.multiplier), (2, 0.25));
        assert!((c.offset - 0.15).abs() < 1e-15, "{c:?}");
        assert_eq!(m.leg(Side::Right).unwrap().joints, vec![1]);
    }

    #[test]
    fn mimic_cycles_legs_unknown_joints_and_kinds_are_reported() {
        let mut b = biped();
        b.link(link("a1", 0.5)).link(link("a2", 0.5)).link(link("s", 0.5));
        b.joint(joint("arm1", "base", "a1")).joint(joint("arm2", "base", "a2"));
        let mut slide = joint("slide", "base", "s");
        slide.kind = JointKind::Prismatic;
        b.joint(slide);
        b.mimic(mimic("arm1", "arm2")).mimic(mimic("arm2", "arm1")); // a cycle
        b.mimic(mimic("r_hip", "slide")); // a leg joint, and of another kind
        b.mimic(mimic("slide", "nothing")).mimic(mimic("ghost", "arm1"));
        let p = problems(&b);
        let has =
            |item, field: &str, text: &str| p.iter().any(|(i, f, m)| *i == item && *f == field && m.contains(text));
        assert!(has(ModelItem::Joint(2), "mimic", "cycle"), "{p:?}");
        assert!(has(ModelItem::Joint(3), "mimic", "cycle"), "{p:?}");
        assert!(has(ModelItem::Joint(1), "mimic", "another kind"), "{p:?}");
        assert!(has(ModelItem::Joint(4), "mimic", "'nothing', which does not exist"), "{p:?}");
        assert!(has(ModelItem::Model, "joints", "'ghost' does not exist"), "{p:?}");
        let mut leg = biped();
        leg.mimic(mimic("r_hip", "l_hip"));
        let p = problems(&leg);
        assert!(
            p.iter().any(|(i, f, m)| *i == ModelItem::Foot(1) && *f == "link" && m.contains("independent")),
            "{p:?}"
        );
    }

    #[test]
    fn duplicate_names_two_parents_and_self_loops_are_reported() {
        let mut b = biped();
        b.link(link("l_leg", 1.0));
        b.joint(joint("l_hip", "r_leg", "l_leg"));
        b.joint(joint("loop", "r_leg", "r_leg"));
        let p = problems(&b);
        assert!(
            p.iter().any(|(i, f, m)| *i == ModelItem::Link(3) && *f == "name" && m.contains("used twice")),
            "{p:?}"
        );
        assert!(
            p.iter().any(|(i, f, m)| *i == ModelItem::Joint(2) && *f == "name" && m.contains("used twice")),
            "{p:?}"
        );
        assert!(
            p.iter().any(|(i, _, m)| *i == ModelItem::Joint(2) && m.contains("already has parent joint 'l_hip'")),
            "{p:?}"
        );
        assert!(p.iter().any(|(i, _, m)| *i == ModelItem::Joint(3) && m.contains("to itself")), "{p:?}");
    }

    #[test]
    fn disconnected_links_and_cycles_are_reported_by_name() {
        let mut b = biped();
        b.link(link("orphan", 1.0)).link(link("a", 1.0)).link(link("b", 1.0));
        b.joint(joint("ab", "a", "b")).joint(joint("ba", "b", "a"));
        let p = problems(&b);
        for (index, name) in [(3, "orphan"), (4, "a"), (5, "b")] {
            assert!(
                p.iter()
                    .any(|(i, _, m)| *i == ModelItem::Link(index) && m.contains(&format!("'{name}' is not connected"))),
                "{name}: {p:?}"
            );
        }
    }

    #[test]
    fn every_bad_number_is_reported_at_its_field() {
        let mut b = biped();
        b.links[1].mass = f64::NAN;
        b.links[2].com.x = f64::INFINITY;
        b.links[0].inertia[(0, 0)] = -1.0;
        b.joints[0].limits = JointLimits { lower: Some(1.0), upper: Some(-1.0), velocity: Some(-2.0), effort: None };
        b.joints[1].axis = Vector3::zeros();
        let fields: Vec<_> = problems(&b).into_iter().map(|(i, f, _)| (i, f)).collect();
        for expected in [
            (ModelItem::Link(1), "mass_kg"),
            (ModelItem::Link(2), "com_m"),
            (ModelItem::Link(0), "inertia_kgm2"),
            (ModelItem::Joint(0), "limits/upper"),
            (ModelItem::Joint(0), "limits/velocity"),
            (ModelItem::Joint(1), "axis"),
        ] {
            assert!(fields.contains(&expected), "{expected:?} missing from {fields:?}");
        }
    }

    #[test]
    fn feet_need_both_sides_and_convex_soles_of_nonzero_area() {
        let mut b = biped();
        b.feet[0].polygon = vec![Point2::new(0.0, 0.0), Point2::new(1.0, 0.0), Point2::new(2.0, 0.0)];
        b.feet[1].side = Side::Left;
        let p = problems(&b);
        assert!(
            p.iter().any(|(i, f, m)| *i == ModelItem::Foot(0) && *f == "sole_polygon_m" && m.contains("zero area")),
            "{p:?}"
        );
        assert!(p.iter().any(|(i, f, _)| *i == ModelItem::Foot(1) && *f == "side"), "{p:?}");
        assert!(p.iter().any(|(i, _, m)| *i == ModelItem::Model && m.contains("no right foot")), "{p:?}");
        // A clockwise sole is accepted and stored counter-clockwise; a reflex one is not.
        let mut b = biped();
        b.feet[0].polygon.reverse();
        let m = b.build().unwrap();
        assert!(signed_area(&m.foot(Side::Left).unwrap().polygon) > 0.0);
        b.feet[0].polygon.insert(1, Point2::new(0.0, 0.0));
        assert!(problems(&b).iter().any(|(_, _, m)| m.contains("not strictly convex")));
    }

    #[test]
    fn a_massless_link_is_allowed_only_with_zero_inertia() {
        let mut b = biped();
        b.links[1].mass = 0.0;
        assert!(problems(&b).iter().any(|(i, f, _)| *i == ModelItem::Link(1) && *f == "inertia_kgm2"));
        b.links[1].inertia = Matrix3::zeros();
        assert!(b.build().is_ok());
    }
}
