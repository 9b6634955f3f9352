//! URDF import: URDF text → [`Model`], read with `roxmltree`.
//!
//! - The URDF root link becomes the floating base. A massless root whose
//!   only joint is `floating` (a `world` link) is dropped and its child
//!   becomes the base.
//! - `revolute`, `continuous` (a revolute joint without position limits)
//!   and `prismatic` joints are kept with their `<limit effort velocity
//!   lower upper>`; a limit of 0 or one that is absent is "not rated".
//! - `fixed` joints are merged: the child's mass, centre of mass and
//!   inertia are lumped into the moving link it hangs from
//!   ([`MassProperties::lumped_with`]), and the child's name stays as a
//!   named frame, so feet and sensors on merged links keep working. A
//!   `<mimic>` on a fixed joint moves nothing and is ignored with a warning.
//! - `<mimic joint multiplier offset>` on a revolute, continuous or
//!   prismatic joint makes it a mimic joint of the model, `q = multiplier ·
//!   q_joint + offset` (URDF's defaults 1 and 0), with no coordinate of its
//!   own (Pinocchio 3 mimic joints; see [`crate::model`]); a mimic of a
//!   mimic is resolved to the end of the chain, a cycle is refused, and so
//!   is a mimic of a fixed joint. A `<mimic>` naming no joint of the robot
//!   is dropped with a warning (the joint is imported as an independent
//!   one).
//! - `floating` (below the root) and `planar` joints are rejected, naming
//!   the joint and its line.
//! - `<origin xyz rpy>`: the rpy is used as written, composed as the URDF
//!   specification defines it, `R = Rz(yaw)·Ry(pitch)·Rx(roll)`.
//! - The URDF `<inertial><origin rpy>` rotates the inertia tensor into the
//!   link frame: `I_link = R I Rᵀ`.
//! - Only what the model uses is read: `<link>` names and `<inertial>`,
//!   and `<joint>`s. Visuals, collisions, materials, transmissions and
//!   simulator tags are never read (so an odd `<texture/>` or a mesh
//!   cannot fail an import), except a foot link's first
//!   `<collision><box>`, which gives the sole when the request gives none;
//!   mesh files are never opened.
//!
//! Feet are named by the caller (no frame names are guessed).
//!
//! Size caps first: before the recursive parser (roxmltree) sees the
//! text, a streaming `quick-xml` pass ([`scan`], one loop, no recursion)
//! checks that the root element is `<robot>`, that there is no DTD, and
//! the nesting depth, element count and `<link>`/`<joint>` counts against
//! the caller's [`UrdfCaps`] (the API's values live in `api/limits.rs`) —
//! a few thousand nested elements used to overflow the stack. After the
//! conversion the model's bodies, joints and frames are checked against the
//! same caps' model sizes, the ones every other operation applies. Merged
//! links count as frames: 10,000 links on fixed joints would make few
//! bodies but 10,000 frames, and are refused by the `<link>` count (and
//! the element count) before parsing.
//!
//! Errors name the line, the column and the element (`line 12 column 3:
//! <joint name="l_knee">: …`): XML syntax errors come from roxmltree with
//! their position, and every attribute is read by this module, which knows
//! the element it reads.

use super::inertia::{InertiaPolicy, MassProperties, inertia_problem, repair_inertia};
use super::{
    FootSpec, FrameSpec, JointKind, JointLimits, JointSpec, LinkSpec, MimicSpec, Model, ModelBuilder, ModelProblem,
    Side,
};
use nalgebra::{Isometry3, Point2, Translation3, UnitQuaternion, Vector3};
use std::collections::HashMap;

/// The size caps of an import: the XML's shape, checked by [`scan`] before
/// any recursive parser runs, and the converted model's sizes. The caller
/// owns the values (the API's are in `api/limits.rs`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct UrdfCaps {
    /// Deepest element nesting, the `<robot>` root being level 1.
    pub depth: usize,
    /// Most XML elements.
    pub elements: usize,
    /// Most `<link>` children of the root.
    pub urdf_links: usize,
    /// Most `<joint>` children of the root.
    pub urdf_joints: usize,
    /// Most bodies (moving links) of the converted model.
    pub links: usize,
    /// Most moving joints of the converted model.
    pub joints: usize,
    /// Most links merged through fixed joints, kept as frames.
    pub frames: usize,
}

/// How to import: what the caller decides about the URDF's content.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct UrdfOptions {
    /// A link inertia with a negative principal moment or outside the
    /// triangle inequality: kept as given with a warning (the default),
    /// repaired ([`repair_inertia`]) with a warning, or refused.
    pub inertia: InertiaPolicy,
}

impl Default for UrdfOptions {
    fn default() -> Self {
        UrdfOptions { inertia: InertiaPolicy::Keep }
    }
}

/// A foot to identify in the URDF.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfFoot {
    /// Which foot.
    pub side: Side,
    /// The URDF link the sole belongs to (a moving or a merged link).
    pub link: String,
    /// Sole frame in that link's frame and the sole outline in it; `None`
    /// takes both from the link's collision box.
    pub sole: Option<(Isometry3<f64>, Vec<Point2<f64>>)>,
}

/// Why a URDF cannot be imported.
#[derive(Debug, Clone, PartialEq)]
pub enum UrdfError {
    /// The XML or URDF structure does not parse.
    Parse(String),
    /// The URDF parses but uses something gaitlab does not model.
    Unsupported(String),
    /// The URDF is larger than one of its [`UrdfCaps`] (nesting,
    /// elements, links, joints, frames).
    TooLarge(String),
    /// Foot `index` of the request cannot be set up.
    Foot {
        /// Index into the request's feet.
        index: usize,
        /// The field of that foot concerned (`"link"`, `"sole_polygon_m"`).
        field: &'static str,
        /// What is wrong.
        message: String,
    },
    /// The converted model fails validation.
    Model(Vec<ModelProblem>),
}

/// Imports `urdf` within `caps` as `options` say, naming the model
/// `name` (the URDF's robot name if `None`). Returns the model and
/// warnings about what was assumed, kept, repaired or dropped.
pub fn import(
    urdf: &str,
    feet: &[UrdfFoot],
    name: Option<&str>,
    caps: &UrdfCaps,
    options: &UrdfOptions,
) -> Result<(Model, Vec<String>), UrdfError> {
    let doc = parse(urdf, caps)?;
    let robot = read(&doc)?;
    let mut warnings = Vec::new();

    let mut links: HashMap<&str, &ULink> = HashMap::new();
    for l in &robot.links {
        if links.insert(l.name.as_str(), l).is_some() {
            return Err(parse_error(l.node, "a second <link> of this name"));
        }
    }
    // Each link's own inertia, checked (and kept, repaired or refused)
    // before any is lumped, so that the warning names the URDF link.
    let mut inertial: HashMap<&str, MassProperties> = HashMap::new();
    for l in &robot.links {
        let mut m = l.inertial;
        if let Some(problem) = inertia_problem(&m.inertia) {
            match options.inertia {
                InertiaPolicy::Strict => {
                    return Err(UrdfError::Unsupported(format!(
                        "{}: link '{}': {problem}; import with inertia \"keep\" or \"repair\" to go on",
                        at(l.node),
                        l.name
                    )));
                }
                InertiaPolicy::Keep => {
                    warnings.push(format!("link '{}': {problem}; kept as given (inertia \"keep\")", l.name));
                }
                InertiaPolicy::Repair => {
                    let repaired = repair_inertia(&m.inertia);
                    warnings.push(format!(
                        "link '{}': {problem}; repaired to the nearest valid inertia with the same principal axes (largest entry change {:e} kg·m²)",
                        l.name,
                        (repaired - m.inertia).abs().max()
                    ));
                    m.inertia = repaired;
                }
            }
        }
        inertial.insert(l.name.as_str(), m);
    }
    let mut children: HashMap<&str, Vec<&UJoint>> = HashMap::new();
    let joints_by_name: HashMap<&str, &UJoint> = robot.joints.iter().map(|j| (j.name.as_str(), j)).collect();
    let mut mimics: Vec<MimicSpec> = Vec::new();
    let mut has_parent: HashMap<&str, &str> = HashMap::new();
    for j in &robot.joints {
        for (role, link) in [("parent", &j.parent), ("child", &j.child)] {
            if !links.contains_key(link.as_str()) {
                return Err(parse_error(j.node, format!("{role} link '{link}' is not a <link> of the robot")));
            }
        }
        if let Some(other) = has_parent.insert(j.child.as_str(), j.name.as_str()) {
            return Err(parse_error(
                j.node,
                format!("link '{}' is already the child of joint '{other}'; URDF is a tree", j.child),
            ));
        }
        children.entry(j.parent.as_str()).or_default().push(j);
    }
    let roots: Vec<&str> =
        robot.links.iter().map(|l| l.name.as_str()).filter(|n| !has_parent.contains_key(n)).collect();
    let root = match roots.as_slice() {
        [r] => *r,
        [] => {
            let what = "no root link: every link is a joint's child, so the joints form a cycle";
            return Err(match robot.links.first() {
                Some(l) => parse_error(l.node, what),
                None => UrdfError::Parse(what.into()),
            });
        }
        [first, second, ..] => {
            return Err(parse_error(
                links[second].node,
                format!(
                    "a second root link beside '{first}' (no joint has it as its child); a URDF robot is one tree, \
                     and its {} root links are {}",
                    roots.len(),
                    roots.join(", ")
                ),
            ));
        }
    };
    let base = match children.get(root).map(Vec::as_slice) {
        Some([j]) if j.joint_type == UJointType::Floating && links[root].inertial.mass == 0.0 => {
            warnings.push(format!(
                "root link '{root}' and its floating joint '{}' are dropped: gaitlab adds the floating base itself",
                j.name
            ));
            j.child.as_str()
        }
        _ => root,
    };

    // Depth-first from the base. `merged[link] = (body link, body → link)`.
    let mut builder = ModelBuilder::new(name.unwrap_or(&robot.name).to_string(), base.to_string());
    // Lumps of kept inertias are kept too; lumps of valid (or repaired)
    // ones are valid.
    builder.inertia_policy(options.inertia);
    let mut merged: HashMap<&str, (&str, Isometry3<f64>)> = HashMap::new();
    let mut mass: HashMap<&str, MassProperties> = HashMap::new();
    let mut body_order: Vec<&str> = vec![base];
    let mut fixed_names = Vec::new();
    merged.insert(base, (base, Isometry3::identity()));
    mass.insert(base, inertial[base]);
    let mut stack = vec![base];
    while let Some(link) = stack.pop() {
        let (body, body_to_link) = merged[link];
        let first_child = stack.len();
        for joint in children.get(link).into_iter().flatten() {
            let child = joint.child.as_str();
            let placement = body_to_link * joint.origin;
            if let (Some(m), UJointType::Fixed) = (&joint.mimic, joint.joint_type) {
                warnings
                    .push(format!("joint '{}' is fixed: its <mimic> of joint '{}' is ignored", joint.name, m.joint));
            } else if let Some(m) = &joint.mimic {
                match joints_by_name.get(m.joint.as_str()).map(|s| s.joint_type) {
                    // The joint is complete without its <mimic> (Alex's
                    // Psyonic hands name "index_q1" for "Left_index_q1"):
                    // imported as an independent joint, loudly.
                    None => warnings.push(format!(
                        "{}: <mimic joint=\"{}\">: no joint of that name; joint '{}' is imported as an independent joint",
                        at(joint.node),
                        m.joint,
                        joint.name
                    )),
                    Some(UJointType::Fixed) => {
                        return Err(UrdfError::Unsupported(format!(
                            "{}: joint '{}' mimics the fixed joint '{}', which has no position to follow",
                            at(joint.node),
                            joint.name,
                            m.joint
                        )));
                    }
                    Some(_) => mimics.push(MimicSpec {
                        joint: joint.name.clone(),
                        source: m.joint.clone(),
                        multiplier: m.multiplier,
                        offset: m.offset,
                    }),
                }
            }
            let kind = match joint.joint_type {
                UJointType::Fixed => {
                    let props = inertial[child]
                        .transformed(&placement.rotation.to_rotation_matrix(), &placement.translation.vector);
                    let entry = mass.get_mut(body).expect("every body has mass properties");
                    *entry = entry.lumped_with(&props);
                    merged.insert(child, (body, placement));
                    builder.frame(FrameSpec { name: child.to_string(), link: body.to_string(), placement });
                    fixed_names.push(joint.name.as_str());
                    stack.push(child);
                    continue;
                }
                UJointType::Revolute | UJointType::Continuous => JointKind::Revolute,
                UJointType::Prismatic => JointKind::Prismatic,
                UJointType::Floating | UJointType::Planar => {
                    let t = required(joint.node, "type")?;
                    return Err(UrdfError::Unsupported(format!(
                        "{}: joint '{}' is of type \"{t}\"; gaitlab supports revolute, continuous, prismatic and fixed joints (and one floating joint from a massless root)",
                        at(joint.node),
                        joint.name
                    )));
                }
            };
            let limits = limits(joint, &mut warnings);
            builder.joint(JointSpec {
                name: joint.name.clone(),
                kind,
                parent: body.to_string(),
                child: child.to_string(),
                placement,
                axis: joint.axis,
                limits,
            });
            merged.insert(child, (child, Isometry3::identity()));
            mass.insert(child, inertial[child]);
            body_order.push(child);
            stack.push(child);
        }
        // Visit children in document order (the stack pops the last first).
        stack[first_child..].reverse();
    }
    if !mimics.is_empty() {
        warnings.push(format!(
            "{} mimic joint(s), each following another and with no coordinate of its own: {}",
            mimics.len(),
            mimics
                .iter()
                .map(|m| format!("{} = {} · {} + {}", m.joint, m.multiplier, m.source, m.offset))
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    for m in mimics {
        builder.mimic(m);
    }
    if !fixed_names.is_empty() {
        warnings.push(format!(
            "{} fixed joint(s) merged into their parent links, the child links kept as frames: {}",
            fixed_names.len(),
            fixed_names.join(", ")
        ));
    }
    let counts = [
        ("moving links", body_order.len(), caps.links),
        ("moving joints", body_order.len() - 1, caps.joints),
        ("links merged through fixed joints (kept as frames)", fixed_names.len(), caps.frames),
    ];
    for (what, n, max) in counts {
        if n > max {
            return Err(UrdfError::TooLarge(format!(
                "{n} {what}; a model has at most {max} (the caps of every operation that takes a model)"
            )));
        }
    }
    let unreached: Vec<&str> =
        robot.links.iter().map(|l| l.name.as_str()).filter(|n| !merged.contains_key(n) && *n != root).collect();
    if let Some(first) = unreached.first() {
        return Err(parse_error(
            links[first].node,
            format!(
                "link '{first}' is not connected to the base '{base}' (its joints form a cycle); unconnected: {}",
                unreached.join(", ")
            ),
        ));
    }
    for body in &body_order {
        let m = mass[body];
        if m.mass == 0.0 {
            warnings.push(format!("link '{body}' has no mass (no <inertial>, or only massless fixed children)"));
        }
        builder.link(LinkSpec { name: body.to_string(), mass: m.mass, com: m.com, inertia: m.inertia });
    }

    for (index, foot) in feet.iter().enumerate() {
        let Some(&(body, body_to_link)) = merged.get(foot.link.as_str()) else {
            return Err(UrdfError::Foot {
                index,
                field: "link",
                message: format!("{} foot: '{}' is not a link of the URDF", foot.side.name(), foot.link),
            });
        };
        let (placement, polygon) = match &foot.sole {
            Some((origin, polygon)) => (body_to_link * origin, polygon.clone()),
            None => {
                let (origin, polygon) =
                    sole_from_collision_box(links[foot.link.as_str()].node)?.ok_or_else(|| UrdfError::Foot {
                        index,
                        field: "sole_polygon_m",
                        message: format!(
                            "{} foot: link '{}' has no <collision><box>; give sole_polygon_m (and sole_origin)",
                            foot.side.name(),
                            foot.link
                        ),
                    })?;
                warnings.push(format!(
                    "{} sole taken from the bottom face of link '{}''s collision box",
                    foot.side.name(),
                    foot.link
                ));
                (body_to_link * origin, polygon)
            }
        };
        builder.foot(FootSpec {
            side: foot.side,
            link: body.to_string(),
            frame: format!("{}_sole", foot.link),
            placement,
            polygon,
        });
    }
    let model = builder.build().map_err(UrdfError::Model)?;
    Ok((model, warnings))
}

/// Checks the XML's shape and size in one streaming pass, before any
/// recursive parser runs: the root is `<robot>`, no DTD, nesting at most
/// `caps.depth` deep, at most `caps.elements` elements and at most
/// `caps.urdf_links` `<link>` and `caps.urdf_joints` `<joint>` children of
/// the root. Comments, CDATA, processing instructions and
/// attribute values (`>` included) are skipped by the reader, so only real
/// elements count. An XML error stops the scan (no parser runs after it).
pub fn scan(urdf: &str, caps: &UrdfCaps) -> Result<(), UrdfError> {
    use quick_xml::events::Event;
    let UrdfCaps {
        depth: max_depth,
        elements: max_elements,
        urdf_links: max_urdf_links,
        urdf_joints: max_urdf_joints,
        links: max_links,
        joints: max_joints,
        frames: max_frames,
    } = *caps;
    let mut reader = quick_xml::Reader::from_str(urdf);
    let (mut depth, mut elements, mut links, mut joints) = (0_usize, 0_usize, 0_usize, 0_usize);
    let mut root_seen = false;
    loop {
        let at = offset(reader.buffer_position());
        let event = reader.read_event().map_err(|e| {
            UrdfError::Parse(format!("XML error at {}: {e}", position(urdf, offset(reader.error_position()))))
        })?;
        let (element, empty) = match &event {
            Event::Start(e) => (e, false),
            Event::Empty(e) => (e, true),
            Event::End(_) => {
                depth = depth.saturating_sub(1);
                continue;
            }
            Event::DocType(_) => {
                return Err(UrdfError::Parse(format!(
                    "{}: a DOCTYPE declaration; a URDF has none (DTDs and entities are not accepted)",
                    position(urdf, at)
                )));
            }
            Event::Eof => break,
            _ => continue,
        };
        let name = element.name();
        let name = String::from_utf8_lossy(name.as_ref());
        let too_large = |what: String| UrdfError::TooLarge(format!("{}: <{name}>: {what}", position(urdf, at)));
        elements += 1;
        if depth + 1 > max_depth {
            return Err(too_large(format!(
                "elements nested more than {max_depth} deep (a URDF nests about 6 deep: robot, link, visual, geometry, mesh)"
            )));
        }
        if elements > max_elements {
            return Err(too_large(format!("more than {max_elements} XML elements")));
        }
        match depth {
            0 if root_seen => {
                return Err(UrdfError::Parse(format!(
                    "{}: <{name}> after the <robot> element; a URDF has one root element",
                    position(urdf, at)
                )));
            }
            0 if name != "robot" => {
                return Err(UrdfError::Parse(format!(
                    "{}: the root element is <{name}>; a URDF's root element is <robot>",
                    position(urdf, at)
                )));
            }
            0 => root_seen = true,
            1 if name == "link" => {
                links += 1;
                if links > max_urdf_links {
                    return Err(too_large(format!(
                        "more than {max_urdf_links} links (at most {max_links} bodies and {max_frames} links merged through fixed joints, plus a world link)"
                    )));
                }
            }
            1 if name == "joint" => {
                joints += 1;
                if joints > max_urdf_joints {
                    return Err(too_large(format!(
                        "more than {max_urdf_joints} joints (at most {max_joints} moving and {max_frames} fixed, plus a floating one)"
                    )));
                }
            }
            _ => {}
        }
        if !empty {
            depth += 1;
        }
    }
    if !root_seen {
        return Err(UrdfError::Parse("no <robot> element: the text holds no XML element".into()));
    }
    Ok(())
}

/// A reader offset as an index into the text (the text is far shorter
/// than `usize::MAX` on every target).
fn offset(at: u64) -> usize {
    usize::try_from(at).unwrap_or(usize::MAX)
}

/// "line L column C" of byte offset `at` (clamped to the text).
fn position(text: &str, at: usize) -> String {
    let mut at = at.min(text.len());
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    let before = &text[..at];
    let line = before.matches('\n').count() + 1;
    let column = before.rfind('\n').map_or(before.chars().count(), |i| before[i + 1..].chars().count()) + 1;
    format!("line {line} column {column}")
}

fn limits(joint: &UJoint, warnings: &mut Vec<String>) -> JointLimits {
    let l = &joint.limit;
    let rated = |v: f64| (v.is_finite() && v > 0.0).then_some(v);
    let (lower, upper) = if joint.joint_type == UJointType::Continuous {
        (None, None)
    } else if l.lower == 0.0 && l.upper == 0.0 {
        warnings.push(format!("joint '{}' has no position limits in its <limit>", joint.name));
        (None, None)
    } else {
        (l.lower.is_finite().then_some(l.lower), l.upper.is_finite().then_some(l.upper))
    };
    let (effort, velocity) = (rated(l.effort), rated(l.velocity));
    if effort.is_none() || velocity.is_none() {
        warnings.push(format!("joint '{}' has no effort or velocity rating (0 or absent)", joint.name));
    }
    JointLimits { lower, upper, velocity, effort }
}

/// A sole frame in its link's frame and the sole outline in it.
type Sole = (Isometry3<f64>, Vec<Point2<f64>>);

/// The bottom face of a link's first collision box: sole frame at the
/// face centre with the box's axes, and the face's rectangle. Read only
/// for a foot link whose sole the request does not give.
fn sole_from_collision_box(link: roxmltree::Node) -> Result<Option<Sole>, UrdfError> {
    for c in children(link, "collision") {
        let Some(b) = child(c, "geometry").and_then(|g| child(g, "box")) else { continue };
        let [sx, sy, sz] = numbers::<3>(b, "size", None, false)?;
        let origin = origin(c)? * Isometry3::translation(0.0, 0.0, -sz / 2.0);
        let (hx, hy) = (sx / 2.0, sy / 2.0);
        return Ok(Some((
            origin,
            vec![Point2::new(hx, hy), Point2::new(-hx, hy), Point2::new(-hx, -hy), Point2::new(hx, -hy)],
        )));
    }
    Ok(None)
}

// ---------------------------------------------------------------------------
// The reader: roxmltree's tree → the URDF elements the import uses.
// ---------------------------------------------------------------------------

/// A URDF joint type (`<joint type>`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum UJointType {
    Revolute,
    Continuous,
    Prismatic,
    Fixed,
    Floating,
    Planar,
}

/// `<mimic joint multiplier offset>`: `q = multiplier · q_joint + offset`.
#[derive(Debug, Clone, PartialEq)]
struct UMimic {
    joint: String,
    multiplier: f64,
    offset: f64,
}

/// `<limit lower upper effort velocity>`; an absent attribute is 0
/// (URDF's default for position limits; "not rated" for the others).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct ULimit {
    lower: f64,
    upper: f64,
    effort: f64,
    velocity: f64,
}

/// A `<link>` as the import uses it.
struct ULink<'a, 'input> {
    name: String,
    /// The element, for its position in errors and its collision box.
    node: roxmltree::Node<'a, 'input>,
    /// Its `<inertial>` in the link frame (zero when absent).
    inertial: MassProperties,
}

/// A `<joint>` as the import uses it.
struct UJoint<'a, 'input> {
    name: String,
    node: roxmltree::Node<'a, 'input>,
    joint_type: UJointType,
    parent: String,
    child: String,
    /// `<origin>`: the joint frame in the parent link's frame.
    origin: Isometry3<f64>,
    /// `<axis xyz>`, (1, 0, 0) when absent (URDF's default).
    axis: Vector3<f64>,
    limit: ULimit,
    mimic: Option<UMimic>,
}

/// The `<robot>` element.
struct URobot<'a, 'input> {
    name: String,
    links: Vec<ULink<'a, 'input>>,
    joints: Vec<UJoint<'a, 'input>>,
}

/// `line L column C: <tag name="…">`: where an element starts, for errors.
fn at(node: roxmltree::Node) -> String {
    let pos = node.document().text_pos_at(node.range().start);
    let tag = node.tag_name().name();
    match node.attribute("name") {
        Some(name) => format!("line {} column {}: <{tag} name=\"{name}\">", pos.row, pos.col),
        None => format!("line {} column {}: <{tag}>", pos.row, pos.col),
    }
}

fn parse_error(node: roxmltree::Node, what: impl std::fmt::Display) -> UrdfError {
    UrdfError::Parse(format!("{}: {what}", at(node)))
}

/// The element children of `node` called `tag`.
fn children<'a, 'input: 'a>(
    node: roxmltree::Node<'a, 'input>,
    tag: &'static str,
) -> impl Iterator<Item = roxmltree::Node<'a, 'input>> {
    node.children().filter(move |c| c.is_element() && c.tag_name().name() == tag)
}

/// The first element child of `node` called `tag`.
fn child<'a, 'input: 'a>(node: roxmltree::Node<'a, 'input>, tag: &'static str) -> Option<roxmltree::Node<'a, 'input>> {
    children(node, tag).next()
}

/// A required attribute.
fn required<'a>(node: roxmltree::Node<'a, '_>, attr: &str) -> Result<&'a str, UrdfError> {
    node.attribute(attr).ok_or_else(|| parse_error(node, format!("the attribute '{attr}' is missing")))
}

/// `N` whitespace-separated numbers of attribute `attr`, or `default` when
/// it is absent. `allow_infinite` accepts ±inf (limits); NaN never passes.
fn numbers<const N: usize>(
    node: roxmltree::Node,
    attr: &str,
    default: Option<[f64; N]>,
    allow_infinite: bool,
) -> Result<[f64; N], UrdfError> {
    let Some(text) = node.attribute(attr) else {
        return default.ok_or_else(|| parse_error(node, format!("the attribute '{attr}' is missing")));
    };
    let bad = |why: &str| parse_error(node, format!("{attr}=\"{text}\": {why}"));
    let mut out = [0.0; N];
    let mut count = 0;
    for word in text.split_whitespace() {
        let v: f64 = word.parse().map_err(|_| bad(&format!("'{word}' is not a number")))?;
        if v.is_nan() || (v.is_infinite() && !allow_infinite) {
            return Err(bad("not a finite number"));
        }
        if count < N {
            out[count] = v;
        }
        count += 1;
    }
    if count != N {
        return Err(bad(&if N == 1 { "not one number".to_string() } else { format!("{count} numbers, not {N}") }));
    }
    Ok(out)
}

/// One number, or `default` when absent.
fn number(node: roxmltree::Node, attr: &str, default: Option<f64>, allow_infinite: bool) -> Result<f64, UrdfError> {
    numbers::<1>(node, attr, default.map(|d| [d]), allow_infinite).map(|[v]| v)
}

/// The rotation of URDF's `rpy = (roll, pitch, yaw)`: fixed-axis roll
/// about x, then pitch about y, then yaw about z, `R = Rz(yaw)·Ry(pitch)·Rx(roll)`
/// (the URDF specification's `<origin rpy>`). nalgebra's
/// `from_euler_angles(roll, pitch, yaw)` is that product (tested).
fn rpy_rotation([roll, pitch, yaw]: [f64; 3]) -> UnitQuaternion<f64> {
    UnitQuaternion::from_euler_angles(roll, pitch, yaw)
}

/// An `<origin xyz rpy>` child of `node` (identity when absent; each
/// attribute 0 when absent), the rpy composed as given.
fn origin(node: roxmltree::Node) -> Result<Isometry3<f64>, UrdfError> {
    let Some(o) = child(node, "origin") else { return Ok(Isometry3::identity()) };
    let xyz = numbers::<3>(o, "xyz", Some([0.0; 3]), false)?;
    let rpy = numbers::<3>(o, "rpy", Some([0.0; 3]), false)?;
    Ok(Isometry3::from_parts(Translation3::from(Vector3::from(xyz)), rpy_rotation(rpy)))
}

/// A link's own `<inertial>` in its link frame: `<origin>` places the
/// inertial frame (its rpy rotates the tensor, `I_link = R I Rᵀ`),
/// `<mass value>` and the six `<inertia>` entries are required.
fn read_inertial(link: roxmltree::Node) -> Result<MassProperties, UrdfError> {
    let Some(i) = child(link, "inertial") else { return Ok(MassProperties::ZERO) };
    let mass_node = child(i, "mass").ok_or_else(|| parse_error(i, "no <mass> element"))?;
    let mass = number(mass_node, "value", None, false)?;
    let t = child(i, "inertia").ok_or_else(|| parse_error(i, "no <inertia> element"))?;
    let e = |name: &str| number(t, name, None, false);
    let (ixx, ixy, ixz, iyy, iyz, izz) = (e("ixx")?, e("ixy")?, e("ixz")?, e("iyy")?, e("iyz")?, e("izz")?);
    let tensor = nalgebra::Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz);
    let frame = origin(i)?;
    Ok(MassProperties { mass, com: Vector3::zeros(), inertia: tensor }
        .transformed(&frame.rotation.to_rotation_matrix(), &frame.translation.vector))
}

fn read_joint<'a, 'input>(j: roxmltree::Node<'a, 'input>) -> Result<UJoint<'a, 'input>, UrdfError> {
    let name = required(j, "name")?.to_string();
    let joint_type = match required(j, "type")? {
        "revolute" => UJointType::Revolute,
        "continuous" => UJointType::Continuous,
        "prismatic" => UJointType::Prismatic,
        "fixed" => UJointType::Fixed,
        "floating" => UJointType::Floating,
        "planar" => UJointType::Planar,
        other => {
            return Err(parse_error(
                j,
                format!(
                    "type=\"{other}\" is not a URDF joint type (revolute, continuous, prismatic, fixed, floating, planar)"
                ),
            ));
        }
    };
    let link_of = |tag: &'static str| -> Result<String, UrdfError> {
        let n = child(j, tag).ok_or_else(|| parse_error(j, format!("no <{tag}> element")))?;
        Ok(required(n, "link")?.to_string())
    };
    let (parent, child_link) = (link_of("parent")?, link_of("child")?);
    let axis = match child(j, "axis") {
        Some(a) => Vector3::from(numbers::<3>(a, "xyz", Some([1.0, 0.0, 0.0]), false)?),
        None => Vector3::x(),
    };
    let limit = match child(j, "limit") {
        Some(l) => ULimit {
            lower: number(l, "lower", Some(0.0), true)?,
            upper: number(l, "upper", Some(0.0), true)?,
            effort: number(l, "effort", Some(0.0), true)?,
            velocity: number(l, "velocity", Some(0.0), true)?,
        },
        None => ULimit::default(),
    };
    let mimic = match child(j, "mimic") {
        Some(m) => Some(UMimic {
            joint: required(m, "joint")?.to_string(),
            multiplier: number(m, "multiplier", Some(1.0), false)?,
            offset: number(m, "offset", Some(0.0), false)?,
        }),
        None => None,
    };
    Ok(UJoint { name, node: j, joint_type, parent, child: child_link, origin: origin(j)?, axis, limit, mimic })
}

/// Reads the `<robot>` element's `<link>` and `<joint>` children; every
/// other element (materials, transmissions, gazebo tags, visuals,
/// collisions) is left unread, so nothing the model does not use can fail
/// the import.
fn read<'a, 'input>(doc: &'a roxmltree::Document<'input>) -> Result<URobot<'a, 'input>, UrdfError> {
    let root = doc.root_element();
    let name = root.attribute("name").unwrap_or_default().to_string();
    let mut links = Vec::new();
    for l in children(root, "link") {
        links.push(ULink { name: required(l, "name")?.to_string(), node: l, inertial: read_inertial(l)? });
    }
    let joints = children(root, "joint").map(read_joint).collect::<Result<Vec<_>, _>>()?;
    Ok(URobot { name, links, joints })
}

/// Parses URDF text. The text is [`scan`]ned first: nothing recursive
/// runs on unchecked text.
fn parse<'input>(urdf: &'input str, caps: &UrdfCaps) -> Result<roxmltree::Document<'input>, UrdfError> {
    scan(urdf, caps)?;
    roxmltree::Document::parse(urdf).map_err(|e| UrdfError::Parse(format!("XML error: {e}")))
}

/// The API's caps (`api/limits.rs`), restated for the domain's tests; the
/// API's own tests check that they are the same.
#[cfg(test)]
pub(crate) const TEST_CAPS: UrdfCaps =
    UrdfCaps { depth: 32, elements: 20_000, urdf_links: 769, urdf_joints: 768, links: 256, joints: 255, frames: 512 };

#[cfg(test)]
mod tests {
    use super::*;

    const MAX_URDF_DEPTH: usize = TEST_CAPS.depth;
    const MAX_URDF_ELEMENTS: usize = TEST_CAPS.elements;
    const MAX_URDF_LINKS: usize = TEST_CAPS.urdf_links;
    const MAX_URDF_JOINTS: usize = TEST_CAPS.urdf_joints;
    use crate::kinematics::{center_of_mass, forward_kinematics};
    use crate::model::{Data, JointSpec};
    use nalgebra::Matrix3;

    const BIPED12: &str = include_str!("../../../tests/data/biped12.urdf");

    fn feet() -> Vec<UrdfFoot> {
        vec![
            UrdfFoot { side: Side::Left, link: "l_sole".into(), sole: None },
            UrdfFoot { side: Side::Right, link: "r_sole".into(), sole: None },
        ]
    }

    fn t(x: f64, y: f64, z: f64) -> Isometry3<f64> {
        Isometry3::translation(x, y, z)
    }

    /// The model `biped12.urdf` describes, written by hand: `world` and
    /// its floating joint dropped, `imu` lumped into `pelvis`, `*_sole`
    /// (massless) merged into `*_foot`, the thigh inertia rotated from its
    /// inertial frame, the soles from the collision boxes.
    fn hand_built() -> Model {
        let mut b = ModelBuilder::new("biped12", "pelvis");
        // pelvis 3 kg at (0, 0, 0.05) + imu 0.2 kg at (0.05, 0, 0.1):
        // m = 3.2, c = (0.01/3.2, 0, 0.17/3.2); parallel axis with the
        // reduced mass μ = 3·0.2/3.2 = 0.1875 and separation r = (0.05, 0, 0.05):
        // ΔI = μ (|r|² 1 − r rᵀ) = diag(4.6875e-4, 9.375e-4, 4.6875e-4), ΔIxz = −4.6875e-4.
        let pelvis = Matrix3::new(
            0.03 + 0.0001 + 4.6875e-4,
            0.0,
            -4.6875e-4, //
            0.0,
            0.02 + 0.0001 + 9.375e-4,
            0.0, //
            -4.6875e-4,
            0.0,
            0.025 + 0.0001 + 4.6875e-4,
        );
        b.link(LinkSpec {
            name: "pelvis".into(),
            mass: 3.2,
            com: Vector3::new(0.003125, 0.0, 0.053125),
            inertia: pelvis,
        });
        b.frame(FrameSpec { name: "imu".into(), link: "pelvis".into(), placement: t(0.05, 0.0, 0.1) });
        for (s, y) in [("l", 0.09), ("r", -0.09)] {
            let links = [
                ("hip_yaw_link", 0.4, [0.0, 0.0, -0.02], [0.0004, 0.0004, 0.0003]),
                ("hip_roll_link", 0.5, [0.0; 3], [0.0005; 3]),
                // diag(0.002, 0.016, 0.016) in a frame rotated Ry(π/2): the
                // small moment ends up about the link's z.
                ("thigh", 2.0, [0.0, 0.0, -0.15], [0.016, 0.016, 0.002]),
                ("shank", 1.5, [0.0, 0.0, -0.14], [0.012, 0.012, 0.0015]),
                ("ankle_link", 0.2, [0.0; 3], [0.0001; 3]),
                ("foot", 0.6, [0.02, 0.0, -0.03], [0.0006, 0.0015, 0.0018]),
            ];
            let joints = [
                ("hip_yaw", t(0.0, y, -0.05), Vector3::z()),
                ("hip_roll", t(0.0, 0.0, -0.04), Vector3::x()),
                ("hip_pitch", t(0.0, 0.0, 0.0), Vector3::y()),
                ("knee", t(0.0, 0.0, -0.32), Vector3::y()),
                ("ankle_pitch", t(0.0, 0.0, -0.3), Vector3::y()),
                ("ankle_roll", t(0.0, 0.0, 0.0), Vector3::x()),
            ];
            let mut parent = "pelvis".to_string();
            for ((name, mass, com, inertia), (joint, placement, axis)) in links.into_iter().zip(joints) {
                let link = format!("{s}_{name}");
                b.link(LinkSpec {
                    name: link.clone(),
                    mass,
                    com: Vector3::from(com),
                    inertia: Matrix3::from_diagonal(&Vector3::from(inertia)),
                });
                b.joint(JointSpec {
                    name: format!("{s}_{joint}"),
                    kind: JointKind::Revolute,
                    parent: std::mem::replace(&mut parent, link.clone()),
                    child: link,
                    placement,
                    axis,
                    limits: JointLimits::default(),
                });
            }
            b.frame(FrameSpec { name: format!("{s}_sole"), link: format!("{s}_foot"), placement: t(0.0, 0.0, -0.06) });
            b.foot(FootSpec {
                side: if s == "l" { Side::Left } else { Side::Right },
                link: format!("{s}_foot"),
                frame: format!("{s}_sole_sole"),
                // Collision box centre (0.03, 0, 0.005) in the sole link,
                // bottom face 0.005 lower; the sole link is 0.06 below the foot.
                placement: t(0.03, 0.0, -0.06),
                polygon: vec![
                    Point2::new(0.11, 0.05),
                    Point2::new(-0.11, 0.05),
                    Point2::new(-0.11, -0.05),
                    Point2::new(0.11, -0.05),
                ],
            });
        }
        b.build().unwrap()
    }

    #[test]
    fn biped12_imports_to_the_hand_built_model() {
        let (imported, warnings) = import(BIPED12, &feet(), None, &TEST_CAPS, &UrdfOptions::default()).unwrap();
        let hand = hand_built();
        assert_eq!(imported.nq(), 12);
        assert!(warnings.iter().any(|w| w.contains("floating joint 'floating_base'")), "{warnings:?}");
        assert!(warnings.iter().any(|w| w.contains("3 fixed joint(s) merged")), "{warnings:?}");
        // Same tree in the same order, same mass properties (round-off only).
        for (a, b) in imported.bodies().iter().zip(hand.bodies()) {
            assert_eq!(a.name, b.name);
            assert!((a.mass - b.mass).abs() < 1e-12, "{}", a.name);
            assert!((a.com - b.com).norm() < 1e-12, "{}: {} vs {}", a.name, a.com, b.com);
            assert!((a.inertia - b.inertia).abs().max() < 1e-12, "{}: {} vs {}", a.name, a.inertia, b.inertia);
        }
        // FK of every body and frame, and the CoM, at assorted configurations.
        let (mut da, mut db) = (Data::new(&imported), Data::new(&hand));
        let base =
            Isometry3::from_parts(Translation3::new(0.2, 0.1, 0.8), UnitQuaternion::from_euler_angles(0.05, -0.1, 0.3));
        for k in 0..20 {
            let q: Vec<f64> = (0..12).map(|i| 0.5 * ((i * 7 + k * 3) as f64).sin()).collect();
            forward_kinematics(&imported, &mut da, &base, &q);
            forward_kinematics(&hand, &mut db, &base, &q);
            for (a, b) in da.body_placements.iter().zip(&db.body_placements) {
                assert!((a.to_homogeneous() - b.to_homogeneous()).abs().max() < 1e-12);
            }
            for name in ["imu", "l_sole", "r_sole", "l_sole_sole", "r_sole_sole"] {
                let fa = imported.frames().iter().position(|f| f.name == name).unwrap();
                let fb = hand.frames().iter().position(|f| f.name == name).unwrap();
                let diff =
                    da.frame_placement(&imported, fa).to_homogeneous() - db.frame_placement(&hand, fb).to_homogeneous();
                assert!(diff.abs().max() < 1e-12, "{name}");
            }
            let (ca, cb) = (center_of_mass(&imported, &mut da), center_of_mass(&hand, &mut db));
            assert!((ca - cb).norm() < 1e-12);
        }
        assert_eq!(imported.feet(), hand.feet());
        let knee = &imported.joints()[imported.joint_index("l_knee").unwrap()];
        assert_eq!(
            knee.limits,
            JointLimits { lower: Some(0.0), upper: Some(2.2), velocity: Some(6.0), effort: Some(80.0) }
        );
    }

    #[test]
    fn mimic_planar_and_malformed_urdfs_are_rejected_with_a_reason() {
        let mimic = BIPED12.replace(
            "<child link=\"r_shank\"/>",
            "<child link=\"r_shank\"/>\n    <mimic joint=\"l_knee\" multiplier=\"1\"/>",
        );
        // A mimic on a leg: legs are driven joint by joint.
        match import(&mimic, &feet(), None, &TEST_CAPS, &UrdfOptions::default()) {
            Err(UrdfError::Model(p)) => {
                assert!(p.iter().any(|p| p.message.contains("'r_knee' on the leg mimics joint 'l_knee'")), "{p:?}")
            }
            other => panic!("{other:?}"),
        }
        // A mimic of a fixed joint, at its line; one of no joint, a warning.
        let of_fixed =
            BIPED12.replace("<child link=\"r_shank\"/>", "<child link=\"r_shank\"/>\n    <mimic joint=\"imu_mount\"/>");
        match import(&of_fixed, &feet(), None, &TEST_CAPS, &UrdfOptions::default()) {
            Err(UrdfError::Unsupported(m)) => {
                assert!(m.starts_with("line ") && m.contains("<joint name=\"r_knee\">") && m.contains("fixed"), "{m}")
            }
            other => panic!("{other:?}"),
        }
        let of_nothing =
            BIPED12.replace("<child link=\"r_shank\"/>", "<child link=\"r_shank\"/>\n    <mimic joint=\"knee\"/>");
        let (model, warnings) = import(&of_nothing, &feet(), None, &TEST_CAPS, &UrdfOptions::default()).unwrap();
        assert_eq!(model.nq(), 12);
        assert!(
            warnings.iter().any(|w| w.contains("<mimic joint=\"knee\">") && w.contains("independent")),
            "{warnings:?}"
        );
        let planar = BIPED12.replacen("type=\"revolute\"", "type=\"planar\"", 1);
        match import(&planar, &feet(), None, &TEST_CAPS, &UrdfOptions::default()) {
            Err(UrdfError::Unsupported(m)) => {
                assert!(m.contains("l_hip_yaw") && m.contains("\"planar\"") && m.starts_with("line "), "{m}")
            }
            other => panic!("{other:?}"),
        }
        match import("<robot name=\"x\"><link name=\"a\"></robot>", &feet(), None, &TEST_CAPS, &UrdfOptions::default())
        {
            Err(UrdfError::Parse(m)) => assert!(!m.is_empty()),
            other => panic!("{other:?}"),
        }
        let mut bad_feet = feet();
        bad_feet[1].link = "r_toe".into();
        match import(BIPED12, &bad_feet, None, &TEST_CAPS, &UrdfOptions::default()) {
            Err(UrdfError::Foot { index: 1, field: "link", message }) => assert!(message.contains("r_toe")),
            other => panic!("{other:?}"),
        }
        let mut no_box = feet();
        no_box[0].link = "l_foot".into();
        assert!(matches!(
            import(BIPED12, &no_box, None, &TEST_CAPS, &UrdfOptions::default()),
            Err(UrdfError::Foot { index: 0, field: "sole_polygon_m", .. })
        ));
    }

    /// Every reading error names the line, the element and the attribute.
    #[test]
    fn reading_errors_name_the_line_the_element_and_the_attribute() {
        let line_of = |text: &str, needle: &str| text[..text.find(needle).unwrap()].matches('\n').count() + 1;
        let cases = [
            // (replace, with, lines from the change to the element, expected pieces of the message)
            ("<mass value=\"3.0\"/>", "<mass value=\"three\"/>", 0, vec!["<mass>", "value=\"three\"", "not a number"]),
            ("<mass value=\"3.0\"/>", "<mass/>", 0, vec!["<mass>", "'value' is missing"]),
            ("<axis xyz=\"0 0 1\"/>", "<axis xyz=\"0 1\"/>", 0, vec!["<axis>", "2 numbers, not 3"]),
            ("<axis xyz=\"0 0 1\"/>", "<axis xyz=\"0 NaN 1\"/>", 0, vec!["<axis>", "not a finite number"]),
            ("<parent link=\"pelvis\"/>", "<parent/>", 0, vec!["<parent>", "'link' is missing"]),
            ("type=\"revolute\"", "type=\"hinge\"", 0, vec!["<joint name=\"l_hip_yaw\">", "not a URDF joint type"]),
            ("<parent link=\"pelvis\"/>", "<parent link=\"pelvs\"/>", 1, vec!["<joint name=\"imu_mount\">", "'pelvs'"]),
        ];
        for (from, to, up, expected) in cases {
            let text = BIPED12.replacen(from, to, 1);
            assert_ne!(text, BIPED12);
            let line = line_of(&text, to) - up;
            match import(&text, &feet(), None, &TEST_CAPS, &UrdfOptions::default()) {
                Err(UrdfError::Parse(m)) => {
                    assert!(m.starts_with(&format!("line {line} column ")), "{to}: {m}");
                    for e in &expected {
                        assert!(m.contains(e), "{to}: {m}");
                    }
                }
                other => panic!("{to}: {other:?}"),
            }
        }
    }

    /// What the model does not use is never read: an empty `<texture/>`
    /// (iCub's), a mesh without a file name, unknown elements and a
    /// visual with a broken box all leave the import as it was.
    #[test]
    fn visuals_and_collisions_the_model_does_not_use_never_fail_an_import() {
        let junk = "<visual><geometry><mesh/></geometry><material name=\"m\"><texture/></material></visual>\
                    <collision><geometry><box size=\"not a box\"/></geometry></collision><gazebo><x/></gazebo>";
        let text = BIPED12.replace("<link name=\"l_thigh\">", &format!("<link name=\"l_thigh\">{junk}"));
        assert_ne!(text, BIPED12);
        let (a, _) = import(&text, &feet(), None, &TEST_CAPS, &UrdfOptions::default()).unwrap();
        let (b, _) = import(BIPED12, &feet(), None, &TEST_CAPS, &UrdfOptions::default()).unwrap();
        assert_eq!(a, b);
        // A foot link's collision box is read, and a broken one is an error at its line.
        let broken = BIPED12.replacen("<box size=\"0.22 0.1 0.01\"/>", "<box size=\"0.22 0.1\"/>", 1);
        assert_ne!(broken, BIPED12);
        match import(&broken, &feet(), None, &TEST_CAPS, &UrdfOptions::default()) {
            Err(UrdfError::Parse(m)) => assert!(m.contains("<box>") && m.contains("size=\"0.22 0.1\""), "{m}"),
            other => panic!("{other:?}"),
        }
    }

    /// A `<mimic>` on a fixed joint moves nothing: ignored, with a warning
    /// naming the joint (Talos's grippers have them).
    #[test]
    fn a_mimic_on_a_fixed_joint_is_ignored_with_a_warning() {
        let text = BIPED12.replacen(
            "<child link=\"imu\"/>",
            "<child link=\"imu\"/><mimic joint=\"l_knee\" multiplier=\"2\"/>",
            1,
        );
        assert_ne!(text, BIPED12);
        let (model, warnings) = import(&text, &feet(), None, &TEST_CAPS, &UrdfOptions::default()).unwrap();
        assert_eq!(model, import(BIPED12, &feet(), None, &TEST_CAPS, &UrdfOptions::default()).unwrap().0);
        assert!(warnings.iter().any(|w| w.contains("'imu_mount' is fixed") && w.contains("ignored")), "{warnings:?}");
    }

    /// URDF's rpy is the fixed-axis product `Rz(yaw)·Ry(pitch)·Rx(roll)`,
    /// written out here from elementary rotations, also next to the
    /// pitch = ±π/2 singularity, where a round trip through Euler angles
    /// loses digits; the composed rotation agrees to round-off (1e-15).
    #[test]
    fn rpy_is_composed_as_urdf_defines_it() {
        use nalgebra::Rotation3;
        let h = std::f64::consts::FRAC_PI_2;
        for rpy in [[0.3, -0.2, 1.1], [1.2, h, -0.4], [-0.7, -h + 1e-9, 2.5], [3.0, h - 1e-6, 3.1]] {
            let [r, p, y] = rpy;
            let product = Rotation3::from_axis_angle(&Vector3::z_axis(), y)
                * Rotation3::from_axis_angle(&Vector3::y_axis(), p)
                * Rotation3::from_axis_angle(&Vector3::x_axis(), r);
            let ours = rpy_rotation(rpy).to_rotation_matrix();
            assert!((ours.matrix() - product.matrix()).abs().max() < 1e-15, "{rpy:?}");
        }
    }

    /// An inertia outside the triangle inequality (l_shank: 0.0015 + 0.012
    /// < 0.03 by 0.0165) is kept with a warning by default, repaired on
    /// request (the nearest valid moments, 0.007, 0.0175 and 0.0245: the
    /// excess shared out by thirds, 1e-15 for the eigendecomposition's
    /// round-off) and refused by `strict`, at its line.
    #[test]
    fn an_unphysical_inertia_is_kept_repaired_or_refused() {
        let bad = "<inertia ixx=\"0.03\" iyy=\"0.012\" izz=\"0.0015\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/>";
        let text = BIPED12.replacen(
            "<inertia ixx=\"0.012\" iyy=\"0.012\" izz=\"0.0015\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/>",
            bad,
            1,
        );
        assert_ne!(text, BIPED12);
        let shank = |m: &Model| m.bodies()[m.body_index("l_shank").unwrap()].inertia;
        let with = |inertia| UrdfOptions { inertia };

        let (kept, warnings) = import(&text, &feet(), None, &TEST_CAPS, &with(InertiaPolicy::Keep)).unwrap();
        assert_eq!(shank(&kept), Matrix3::from_diagonal(&Vector3::new(0.03, 0.012, 0.0015)));
        let w: Vec<_> = warnings.iter().filter(|w| w.contains("'l_shank'")).collect();
        assert!(
            w.len() == 1
                && w[0].contains("triangle")
                && w[0].contains("by 1.650e-2 kg·m² (55.00 % of I₃)")
                && w[0].contains("kept"),
            "{w:?}"
        );
        assert_eq!(import(&text, &feet(), None, &TEST_CAPS, &UrdfOptions::default()).unwrap(), (kept, warnings));

        let (repaired, warnings) = import(&text, &feet(), None, &TEST_CAPS, &with(InertiaPolicy::Repair)).unwrap();
        let expected = Matrix3::from_diagonal(&Vector3::new(0.0245, 0.0175, 0.007));
        assert!((shank(&repaired) - expected).abs().max() < 1e-15, "{}", shank(&repaired));
        assert!(warnings.iter().any(|w| w.contains("'l_shank'") && w.contains("repaired")), "{warnings:?}");

        let line = text[..text.find(bad).unwrap()].matches('\n').count() + 1 - 4;
        match import(&text, &feet(), None, &TEST_CAPS, &with(InertiaPolicy::Strict)) {
            Err(UrdfError::Unsupported(m)) => {
                assert!(m.starts_with(&format!("line {line} column 3: <link name=\"l_shank\">")), "{m}");
                assert!(m.contains("triangle"), "{m}");
            }
            other => panic!("{other:?}"),
        }
        // A valid URDF imports the same under every policy, with no warning about inertia.
        let (plain, _) = import(BIPED12, &feet(), None, &TEST_CAPS, &UrdfOptions::default()).unwrap();
        for p in [InertiaPolicy::Keep, InertiaPolicy::Repair, InertiaPolicy::Strict] {
            let (m, w) = import(BIPED12, &feet(), None, &TEST_CAPS, &with(p)).unwrap();
            assert_eq!(m, plain, "{p:?}");
            assert!(!w.iter().any(|w| w.contains("inertia")), "{w:?}");
        }
    }

    /// `<robot>` with `inner` between a first link and the end.
    fn robot(inner: &str) -> String {
        format!("<robot name=\"t\"><link name=\"a\"/>{inner}</robot>")
    }

    fn too_large(text: &str) -> String {
        match scan(text, &TEST_CAPS) {
            Err(UrdfError::TooLarge(m)) => m,
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn the_scan_caps_nesting_before_any_parser_recurses() {
        // The root is level 1: 31 more levels are accepted, 32 are not.
        let ok = robot(&format!("{}{}", "<x>".repeat(MAX_URDF_DEPTH - 1), "</x>".repeat(MAX_URDF_DEPTH - 1)));
        assert_eq!(scan(&ok, &TEST_CAPS), Ok(()));
        let deep = robot(&format!("{}{}", "<x>".repeat(MAX_URDF_DEPTH), "</x>".repeat(MAX_URDF_DEPTH)));
        let m = too_large(&deep);
        assert!(m.contains("line 1") && m.contains("nested more than 32"), "{m}");
        // The finding's crasher (4,000 levels, which overflowed the stack in
        // the URDF parser of the time) is refused by the import itself, with no parser run.
        let crasher = robot(&format!("{}{}", "<x>".repeat(4000), "</x>".repeat(4000)));
        assert!(matches!(
            import(&crasher, &feet(), None, &TEST_CAPS, &UrdfOptions::default()),
            Err(UrdfError::TooLarge(_))
        ));
        // Self-closing elements do not nest.
        assert_eq!(scan(&robot(&"<x/>".repeat(100)), &TEST_CAPS), Ok(()));
    }

    #[test]
    fn the_scan_caps_elements_links_and_joints_and_names_the_line() {
        let many = robot(&"<x/>\n".repeat(MAX_URDF_ELEMENTS));
        let m = too_large(&many);
        assert!(m.contains(&format!("more than {MAX_URDF_ELEMENTS} XML elements")), "{m}");
        // <robot> and <link> are on line 1: the element past the cap is on line cap − 1.
        assert!(m.starts_with(&format!("line {} column 1: <x>", MAX_URDF_ELEMENTS - 1)), "{m}");
        let links: String = (0..MAX_URDF_LINKS).map(|i| format!("<link name=\"l{i}\"/>")).collect();
        assert!(too_large(&robot(&links)).contains("links"));
        let joints = "<joint name=\"j\" type=\"fixed\"/>".repeat(MAX_URDF_JOINTS + 1);
        assert!(too_large(&robot(&joints)).contains("joints"));
        // Only the root's children count: a transmission's <joint> is not a joint.
        let nested = format!("<transmission>{}</transmission>", "<joint name=\"j\"/>".repeat(MAX_URDF_JOINTS + 1));
        assert_eq!(scan(&robot(&nested), &TEST_CAPS), Ok(()));
    }

    #[test]
    fn the_scan_skips_comments_cdata_instructions_and_quoted_brackets() {
        let tags = format!("{}{}", "<x>".repeat(100), "</x>".repeat(100));
        for inner in [
            format!("<!-- {tags} -->"),
            format!("<x><![CDATA[{tags}]]></x>"),
            format!("<?gaitlab {tags} ?>"),
            "<x note=\"a > b\" other='>>'/>".to_string(),
        ] {
            assert_eq!(scan(&robot(&inner), &TEST_CAPS), Ok(()), "{inner}");
        }
        assert_eq!(scan(BIPED12, &TEST_CAPS), Ok(()));
    }

    #[test]
    fn the_scan_wants_one_robot_root_and_no_dtd() {
        for (text, expected) in [
            ("<model name=\"x\"><link name=\"a\"/></model>", "root element is <model>"),
            ("<robot name=\"x\"/><robot name=\"y\"/>", "one root element"),
            ("<!DOCTYPE robot [<!ENTITY e \"<x/>\">]><robot name=\"x\">&e;</robot>", "DOCTYPE"),
            ("just text", "no <robot> element"),
            ("<robot name=\"x\"><link></robot>", "XML error at line 1"),
        ] {
            match scan(text, &TEST_CAPS) {
                Err(UrdfError::Parse(m)) => assert!(m.contains(expected), "{text}: {m}"),
                other => panic!("{text}: {other:?}"),
            }
        }
    }

    #[test]
    fn models_over_the_api_caps_are_refused_after_conversion() {
        // A star of 300 moving links passes the XML caps but makes more
        // bodies than any operation accepts.
        let mut star = String::from("<robot name=\"star\"><link name=\"hub\"/>");
        for i in 0..299 {
            star += &format!(
                "<link name=\"s{i}\"/><joint name=\"j{i}\" type=\"continuous\"><parent link=\"hub\"/><child link=\"s{i}\"/><axis xyz=\"0 0 1\"/></joint>"
            );
        }
        star += "</robot>";
        match import(&star, &[], None, &TEST_CAPS, &UrdfOptions::default()) {
            Err(UrdfError::TooLarge(m)) => assert!(m.starts_with("300 moving links"), "{m}"),
            other => panic!("{other:?}"),
        }
    }
}

#[cfg(test)]
mod structure_tests {
    use super::*;

    const CAPS: UrdfCaps = TEST_CAPS;

    /// A tree that is not one (a cycle, two roots, a missing parent), an
    /// unknown joint type, a NaN and a DTD with an external entity: each is
    /// refused at the line and element a user has to fix.
    #[test]
    fn broken_trees_and_values_are_refused_at_their_element() {
        let robot = |joints: &str| {
            format!("<robot name=\"r\">\n<link name=\"a\"/>\n<link name=\"b\"/>\n<link name=\"c\"/>\n{joints}</robot>")
        };
        let joint = |name: &str, kind: &str, parent: &str, child: &str, extra: &str| {
            format!(
                "<joint name=\"{name}\" type=\"{kind}\">{extra}<parent link=\"{parent}\"/><child link=\"{child}\"/></joint>\n"
            )
        };
        let fixed_c = joint("jc", "fixed", "a", "c", "");
        for (what, text, expected) in [
            (
                "a cycle",
                robot(&(joint("j1", "revolute", "b", "c", "") + &joint("j2", "revolute", "c", "b", ""))),
                "line 3 column 1: <link name=\"b\">: link 'b' is not connected to the base 'a' (its joints form a cycle)",
            ),
            (
                "two roots",
                robot(&joint("j1", "revolute", "a", "b", "")),
                "line 4 column 1: <link name=\"c\">: a second root link beside 'a'",
            ),
            (
                "a missing parent",
                robot(&(joint("j1", "revolute", "zz", "b", "") + &fixed_c)),
                "line 5 column 1: <joint name=\"j1\">: parent link 'zz' is not a <link> of the robot",
            ),
            (
                "an unknown joint type",
                robot(&(joint("j1", "wobbly", "a", "b", "") + &fixed_c)),
                "line 5 column 1: <joint name=\"j1\">: type=\"wobbly\" is not a URDF joint type",
            ),
            (
                "a NaN",
                robot(&(joint("j1", "revolute", "a", "b", "<origin xyz=\"0 NaN 0\"/>") + &fixed_c)),
                "line 5 column 34: <origin>: xyz=\"0 NaN 0\": not a finite number",
            ),
            (
                "an external entity",
                "<!DOCTYPE robot SYSTEM \"file:///etc/passwd\">\n<robot name=\"r\"/>".to_string(),
                "line 1 column 1: a DOCTYPE declaration",
            ),
        ] {
            match import(&text, &[], None, &CAPS, &UrdfOptions::default()) {
                Err(UrdfError::Parse(m)) => assert!(m.starts_with(expected), "{what}: {m}"),
                other => panic!("{what}: {other:?}"),
            }
        }
    }
}
