//! `POST /v1/robots/import/urdf`: URDF text → robot model + warnings.

use super::limits::{
    MAX_FRAMES, MAX_JOINTS, MAX_LINKS, MAX_POLYGON_VERTICES, MAX_URDF_BYTES, MAX_URDF_DEPTH, MAX_URDF_ELEMENTS,
    MAX_URDF_JOINTS, MAX_URDF_LINKS,
};
use super::model::{InertiaHandling, Origin, RobotModel, SideName, model_problem};
use super::problem::{Problem, ProblemKind};
use super::{Ctx, Warning, WarningCode};
use crate::model::ModelItem;
use crate::model::urdf::{UrdfCaps, UrdfError, UrdfFoot, UrdfOptions, import};
use nalgebra::Point2;
use serde::{Deserialize, Serialize};

/// The caps of `limits.rs` as the import takes them.
pub const URDF_CAPS: UrdfCaps = UrdfCaps {
    depth: MAX_URDF_DEPTH,
    elements: MAX_URDF_ELEMENTS,
    urdf_links: MAX_URDF_LINKS,
    urdf_joints: MAX_URDF_JOINTS,
    links: MAX_LINKS,
    joints: MAX_JOINTS,
    frames: MAX_FRAMES,
};

/// A foot to identify in the URDF.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct UrdfFootRequest {
    /// Which foot.
    pub side: SideName,
    /// The URDF link the sole belongs to (a moving link, or one attached
    /// by fixed joints).
    pub link: String,
    /// Sole frame in that link's frame (default: the link frame). Used
    /// only with `sole_polygon_m`.
    #[serde(default)]
    pub sole_origin: Option<Origin>,
    /// Convex sole outline in the sole frame (m), at most 64 vertices. If
    /// omitted, the bottom face of the link's `<collision><box>` is used.
    #[serde(default)]
    pub sole_polygon_m: Option<Vec<[f64; 2]>>,
}

/// A URDF to import.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[cfg_attr(feature = "openapi", schema(example = json!({
    "urdf": "<robot name=\"mini\"><link name=\"pelvis\"><inertial><mass value=\"2\"/><inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link><link name=\"l_foot\"><inertial><origin xyz=\"0 0 -0.3\"/><mass value=\"0.5\"/><inertia ixx=\"0.001\" iyy=\"0.001\" izz=\"0.001\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial><collision><origin xyz=\"0.02 0 -0.38\"/><geometry><box size=\"0.16 0.08 0.02\"/></geometry></collision></link><link name=\"r_foot\"><inertial><origin xyz=\"0 0 -0.3\"/><mass value=\"0.5\"/><inertia ixx=\"0.001\" iyy=\"0.001\" izz=\"0.001\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial><collision><origin xyz=\"0.02 0 -0.38\"/><geometry><box size=\"0.16 0.08 0.02\"/></geometry></collision></link><joint name=\"l_hip\" type=\"revolute\"><parent link=\"pelvis\"/><child link=\"l_foot\"/><origin xyz=\"0 0.06 0\"/><axis xyz=\"0 1 0\"/><limit lower=\"-1\" upper=\"1\" effort=\"20\" velocity=\"5\"/></joint><joint name=\"r_hip\" type=\"revolute\"><parent link=\"pelvis\"/><child link=\"r_foot\"/><origin xyz=\"0 -0.06 0\"/><axis xyz=\"0 1 0\"/><limit lower=\"-1\" upper=\"1\" effort=\"20\" velocity=\"5\"/></joint></robot>",
    "feet": [{"side": "left", "link": "l_foot"}, {"side": "right", "link": "r_foot"}]
})))]
#[serde(deny_unknown_fields)]
pub struct UrdfImportRequest {
    /// The URDF document (at most 1.5 MB, elements nested at most 32
    /// deep, at most 20,000 elements); mesh files are never read.
    pub urdf: String,
    /// The two feet, one left and one right.
    pub feet: Vec<UrdfFootRequest>,
    /// Model name (default: the URDF robot name).
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(min_length = 1))]
    pub name: Option<String>,
    /// A link inertia with a negative principal moment or outside the
    /// triangle inequality I₁ + I₂ ≥ I₃ (common in exported URDFs): `keep`
    /// it as given (the default; the returned model then says `"inertia":
    /// "keep"`), `repair` it to the nearest valid inertia with the same
    /// principal axes, or refuse the URDF (`strict`). Each such link gets a
    /// warning naming the violation and its size.
    #[serde(default = "keep")]
    #[cfg_attr(feature = "openapi", schema(default = keep))]
    pub inertia: InertiaHandling,
}

fn keep() -> InertiaHandling {
    InertiaHandling::Keep
}

/// The imported model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct UrdfImportResponse {
    /// The model, ready to send back inline as `{"model": …}`.
    pub model: RobotModel,
    /// What was assumed or dropped on the way.
    pub warnings: Vec<Warning>,
}

/// Imports a URDF. Its size is capped ([`MAX_URDF_BYTES`] and the model
/// caps), so the import is quick: `ctx` is taken for uniformity, not polled.
pub fn import_urdf(req: UrdfImportRequest, _ctx: &Ctx) -> Result<UrdfImportResponse, Problem> {
    if req.urdf.len() > MAX_URDF_BYTES {
        return Err(Problem::invalid(
            "/urdf",
            format!("{} bytes of URDF; at most {MAX_URDF_BYTES} are accepted", req.urdf.len()),
        ));
    }
    // The text's caps first (import repeats this scan before parsing).
    crate::model::urdf::scan(&req.urdf, &URDF_CAPS).map_err(urdf_problem)?;
    check_feet(&req.feet)?;
    let mut feet = Vec::with_capacity(req.feet.len());
    for (i, f) in req.feet.iter().enumerate() {
        let sole = match (&f.sole_polygon_m, &f.sole_origin) {
            (Some(polygon), origin) => {
                let origin =
                    super::kinematics::finite_origin(&origin.unwrap_or_default(), &format!("/feet/{i}/sole_origin"))?;
                Some((origin, polygon.iter().map(|&[x, y]| Point2::new(x, y)).collect()))
            }
            (None, Some(_)) => {
                return Err(Problem::invalid(
                    format!("/feet/{i}/sole_origin"),
                    "sole_origin needs sole_polygon_m; without both the sole comes from the collision box",
                ));
            }
            (None, None) => None,
        };
        feet.push(UrdfFoot { side: f.side.into(), link: f.link.clone(), sole });
    }
    let options = UrdfOptions { inertia: req.inertia.into() };
    let (model, warnings) =
        import(&req.urdf, &feet, req.name.as_deref(), &URDF_CAPS, &options).map_err(urdf_problem)?;
    Ok(UrdfImportResponse {
        model: RobotModel::from_model(&model),
        warnings: warnings.into_iter().map(|m| Warning::general(WarningCode::UrdfImport, m)).collect(),
    })
}

/// An import error as a problem.
fn urdf_problem(e: UrdfError) -> Problem {
    match e {
        UrdfError::Parse(m) => Problem::field(ProblemKind::InvalidUrdf, "/urdf", format!("URDF does not parse: {m}")),
        UrdfError::Unsupported(m) | UrdfError::TooLarge(m) => Problem::field(ProblemKind::InvalidUrdf, "/urdf", m),
        UrdfError::Foot { index, field, message } => Problem::invalid(format!("/feet/{index}/{field}"), message),
        UrdfError::Model(problems) => {
            let mut p = model_problem("/urdf", &problems);
            // The feet are the request's (in its order); links, joints and
            // frames are named in each message, and the pointer can only
            // say "in the URDF".
            for (e, problem) in p.errors.iter_mut().zip(&problems) {
                e.pointer = match (problem.item, problem.field) {
                    (ModelItem::Foot(i), "") => format!("/feet/{i}"),
                    // The sole frame is named after the link.
                    (ModelItem::Foot(i), "frame") => format!("/feet/{i}/link"),
                    (ModelItem::Foot(i), field) => format!("/feet/{i}/{field}"),
                    (ModelItem::Model, "feet") => "/feet".into(),
                    _ => "/urdf".into(),
                };
            }
            p
        }
    }
}

/// Two feet, one per side, with soles within the vertex cap: checked on
/// the request before the URDF is read.
fn check_feet(feet: &[UrdfFootRequest]) -> Result<(), Problem> {
    if feet.len() > 2 {
        return Err(Problem::invalid(
            "/feet/2",
            format!("{} feet; a biped has two, one left and one right", feet.len()),
        ));
    }
    match feet {
        [a, b] if a.side == b.side => {
            let side = if a.side == SideName::Left { "left" } else { "right" };
            return Err(Problem::invalid("/feet/1/side", format!("both feet are {side}; give one left and one right")));
        }
        [_, _] => {}
        _ => return Err(Problem::invalid("/feet", format!("{} feet; give two, one left and one right", feet.len()))),
    }
    for (i, f) in feet.iter().enumerate() {
        if let Some(polygon) = &f.sole_polygon_m
            && polygon.len() > MAX_POLYGON_VERTICES
        {
            return Err(Problem::invalid(
                format!("/feet/{i}/sole_polygon_m"),
                format!("{} vertices; at most {MAX_POLYGON_VERTICES} are allowed", polygon.len()),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An unphysical inertia (l_shank: 0.0015 + 0.012 < 0.03) imports by
    /// default with a warning, and the model that comes back says
    /// `"inertia": "keep"` on the wire, so that it is accepted inline as it
    /// is; without that field it is refused at the link, as before. `strict`
    /// refuses the URDF, `repair` returns a model with no such field.
    #[test]
    fn a_kept_inertia_travels_with_the_model() {
        let urdf = include_str!("../../../tests/data/biped12.urdf").replacen(
            "<inertia ixx=\"0.012\" iyy=\"0.012\" izz=\"0.0015\"",
            "<inertia ixx=\"0.03\" iyy=\"0.012\" izz=\"0.0015\"",
            1,
        );
        let request = |inertia: Option<&str>| {
            let mut r = serde_json::json!({"urdf": urdf, "feet": [{"side": "left", "link": "l_sole"}, {"side": "right", "link": "r_sole"}]});
            if let Some(i) = inertia {
                r["inertia"] = i.into();
            }
            serde_json::from_value::<UrdfImportRequest>(r).unwrap()
        };
        let reply = import_urdf(request(None), &Ctx::detached()).unwrap();
        assert!(reply.warnings.iter().any(|w| w.message.contains("'l_shank'")), "{:?}", reply.warnings);
        let wire = serde_json::to_value(&reply.model).unwrap();
        assert_eq!(wire["inertia"], "keep");
        let back: RobotModel = serde_json::from_value(wire.clone()).unwrap();
        assert!(back.to_model("/robot/model").is_ok());
        let mut strict = wire;
        strict.as_object_mut().unwrap().remove("inertia");
        let strict: RobotModel = serde_json::from_value(strict).unwrap();
        let p = strict.to_model("/robot/model").unwrap_err();
        assert!(
            p.errors.iter().any(|e| e.pointer.ends_with("/inertia_kgm2") && e.message.contains("triangle")),
            "{p:?}"
        );

        let p = import_urdf(request(Some("strict")), &Ctx::detached()).unwrap_err();
        assert_eq!((p.status, p.errors[0].pointer.as_str()), (422, "/urdf"));
        assert!(p.errors[0].message.contains("l_shank"), "{p:?}");
        let repaired = import_urdf(request(Some("repair")), &Ctx::detached()).unwrap();
        assert_eq!(repaired.model.inertia, InertiaHandling::Strict);
        assert!(serde_json::to_value(&repaired.model).unwrap().get("inertia").is_none());
    }

    /// The domain's URDF tests run with the API's caps.
    #[test]
    fn the_domain_tests_use_these_caps() {
        assert_eq!(URDF_CAPS, crate::model::urdf::TEST_CAPS);
    }
}
