//! The OpenAPI document: generated from the routes, completed with the
//! service description, the limits, and the error responses every
//! operation shares.

use crate::{Config, routes};
use gaitlab_core::api::Problem;
use gaitlab_core::api::drives::{MAX_CURVE_SAMPLES, MAX_GRID_SAMPLES};
use gaitlab_core::api::limits::{
    COM_IK_LEG_LINKS, MAX_COM_IK_WORK, MAX_FRAMES, MAX_JOINTS, MAX_LINKS, MAX_OUTPUT_VALUES, MAX_POLYGON_VERTICES,
    MAX_URDF_BYTES, MAX_ZMP_QP_SAMPLES,
};
use gaitlab_core::api::motion::MAX_TRAJECTORY_SAMPLES;
use gaitlab_core::kinematics::com_ik::NewtonConfig;
use gaitlab_core::parallelogram::gait::{MAX_GAIT_SAMPLES, MAX_GAIT_STEPS};
use gaitlab_core::parallelogram::turn::MAX_TURN_SAMPLES;
use utoipa::OpenApi as _;
use utoipa::openapi::{HttpMethod, OpenApi, Ref, RefOr, ResponseBuilder, content::ContentBuilder};

#[derive(utoipa::OpenApi)]
#[openapi(
    info(title = "gaitlab", license(name = "MIT OR Apache-2.0")),
    components(schemas(Problem)),
    tags(
        (name = "robots", description = "Built-in robot models and URDF import"),
        (name = "kinematics", description = "Forward kinematics, centre of mass, support polygon"),
        (name = "gait", description = "Walking patterns: footsteps to CoM, ZMP, capture point and feet"),
        (name = "stability", description = "ZMP, CoP and capture-point checks against support polygons"),
        (name = "dynamics", description = "Inverse dynamics: joint torques and contact wrenches"),
        (name = "actuators", description = "Actuator catalogue, drive models and sizing"),
        (name = "parallelogram", description = "Seed 000's parallelogram biped: configuration, slopes, static gait, turning, actuator checks"),
        (name = "service", description = "Health")
    )
)]
struct ApiDoc;

/// The spec of the server with default settings (what `openapi/openapi.json` holds).
pub fn openapi() -> OpenApi {
    let config = Config::default();
    let (_, spec) = routes::router(&config).split_for_parts();
    finish(spec, &config)
}

/// Adds the description, limits and shared error responses to the spec
/// the routes generated.
pub(crate) fn finish(spec: OpenApi, config: &Config) -> OpenApi {
    let mut doc = ApiDoc::openapi().merge_from(spec);
    doc.info.version = env!("CARGO_PKG_VERSION").into();
    doc.info.description = Some(format!(
        "gaitlab is a calculator for people who design and program walking robots: gait solves, actuator \
         sizing and ZMP checks on one numerical core.\n\n\
         **Conventions.** SI units and radians; world frame x forward, y left, z up (ROS REP 103); field \
         names carry their unit (`mass_kg`, `xyz_m`). Every request carries its robot, as a preset id or an \
         inline model. No NaN or infinity is ever returned.\n\n\
         **Errors** are RFC 9457 `application/problem+json` with a stable `code` and, for validation \
         errors, `errors: [{{pointer, message}}]` naming each offending field by JSON pointer: malformed \
         JSON → 400, wrong content type → 415, body too large → 413, invalid or infeasible → 422, busy or \
         too slow → 503 with `Retry-After`.\n\n\
         **Limits.** Request body ≤ {body} bytes (413 beyond; server flag `--max-body-bytes`); each solve \
         ≤ {timeout} s including queueing (503 `solve_timeout`; `--solve-timeout-ms`): a solve past it is \
         stopped, and the 503 is sent once its slot is free again; concurrent solves bounded \
         (`--max-concurrent-solves`; 503 `overloaded` when none frees up in time). Models: ≤ \
         {MAX_LINKS} links, ≤ {MAX_JOINTS} joints, ≤ {MAX_FRAMES} frames, ≤ {MAX_POLYGON_VERTICES} sole \
         vertices; URDF text ≤ {MAX_URDF_BYTES} bytes. Explicit joint trajectories ≤ {MAX_TRAJECTORY_SAMPLES} \
         samples; drive curves ≤ {MAX_CURVE_SAMPLES} samples, ankle grids ≤ {MAX_GRID_SAMPLES}² poses; \
         parallelogram gaits ≤ {MAX_GAIT_STEPS} steps and ≤ {MAX_GAIT_SAMPLES} samples, turns ≤ {MAX_TURN_SAMPLES} samples. \
         Work and replies are capped too, before anything is solved (422 `invalid_request` naming the field \
         to shrink and what fits): CoM IK work — CoM targets (or plan samples) × evaluations at the \
         iteration cap (CCGD: 1 per iteration; Newton: {newton}) × (the robot's links + {COM_IK_LEG_LINKS}) — ≤ \
         {MAX_COM_IK_WORK}; plans with the `zmp_qp` generator ≤ {MAX_ZMP_QP_SAMPLES} samples; every reply ≤ \
         {MAX_OUTPUT_VALUES} numbers (samples × fields, about 40 MB of JSON).",
        body = config.max_body_bytes,
        timeout = config.solve_timeout.as_secs_f64(),
        newton = NewtonConfig::default().max_halvings + 2,
    ));
    for (path, item) in doc.paths.paths.iter_mut() {
        for (method, op) in [(HttpMethod::Get, &mut item.get), (HttpMethod::Post, &mut item.post)] {
            let Some(op) = op else { continue };
            let mut errors = vec![("500", "A bug in gaitlab")];
            if method == HttpMethod::Post {
                errors.extend([
                    ("400", "The body is not valid JSON"),
                    ("413", "The body is larger than the server accepts"),
                    ("415", "The body is not application/json"),
                    ("422", "Invalid values, an invalid model, or an infeasible request; `errors` points at the fields"),
                    ("503", "Every solver slot is busy, or the solve exceeded the time limit; retry after `Retry-After` seconds"),
                ]);
            }
            if path.contains('{') {
                errors.push(("404", "No such resource"));
            }
            for (status, description) in errors {
                op.responses.responses.entry(status.into()).or_insert_with(|| {
                    RefOr::T(
                        ResponseBuilder::new()
                            .description(description)
                            .content(
                                "application/problem+json",
                                ContentBuilder::new().schema(Some(Ref::from_schema_name("Problem"))).build(),
                            )
                            .build(),
                    )
                });
            }
        }
    }
    doc
}
