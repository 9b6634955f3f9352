//! The API routes: each extracts its input and runs its operation from
//! `core::api::OPERATIONS` (in the operation's solve lane), which answers.
//! The handlers exist for their OpenAPI annotations (request and response
//! types); `tests/tests/operations.rs` holds them and the table together.

use crate::extract::{CsvBody, JsonBody};
use crate::solver::Solver;
use crate::{problem_response, reply_response};
use axum::body::Bytes;
use axum::extract::rejection::PathRejection;
use axum::extract::{Path, RawQuery, State};
use axum::response::Response;
use gaitlab_core::api::{self, Health, RobotList, model::RobotModel};
use utoipa_axum::{router::OpenApiRouter, routes};

/// All API routes with their OpenAPI operations.
pub fn router(solver: Solver) -> OpenApiRouter {
    OpenApiRouter::new()
        .routes(routes!(health))
        .routes(routes!(list_robots))
        .routes(routes!(get_robot))
        .routes(routes!(import_urdf))
        .routes(routes!(forward_kinematics))
        .routes(routes!(com_ik))
        .routes(routes!(jacobian))
        .routes(routes!(gait_plan))
        .routes(routes!(gait_plan_csv))
        .routes(routes!(zmp_check))
        .routes(routes!(multibody_zmp))
        .routes(routes!(ft_zmp))
        .routes(routes!(ft_zmp_csv))
        .routes(routes!(static_check))
        .routes(routes!(push_test))
        .routes(routes!(inverse_dynamics))
        .routes(routes!(rnea))
        .routes(routes!(mass_matrix))
        .routes(routes!(list_actuators))
        .routes(routes!(size_actuators))
        .routes(routes!(evaluate_drive))
        .routes(routes!(parallelogram_preset))
        .routes(routes!(parallelogram_configuration))
        .routes(routes!(parallelogram_forward))
        .routes(routes!(parallelogram_gait))
        .routes(routes!(parallelogram_turn))
        .with_state(solver)
}

/// Health and version
///
/// Liveness and version: answers while the service runs.
#[utoipa::path(get, path = "/healthz", tag = "service", responses((status = 200, description = "The service answers", body = Health)))]
async fn health() -> Response {
    inline("health", "")
}

/// List the built-in robots
///
/// The built-in robots, with their joints, legs and masses.
#[utoipa::path(get, path = "/v1/robots", tag = "robots", responses((status = 200, description = "The presets", body = RobotList)))]
async fn list_robots() -> Response {
    inline("list_robots", "")
}

/// Get a preset's model
///
/// A preset's full model, in the schema every request accepts inline as
/// `{"robot": {"model": …}}`.
#[utoipa::path(
    get,
    path = "/v1/robots/{id}",
    tag = "robots",
    params(("id" = String, Path, description = "Preset id from `GET /v1/robots`", example = "forrest")),
    responses((status = 200, description = "The model", body = RobotModel))
)]
async fn get_robot(id: Result<Path<String>, PathRejection>) -> Response {
    match id {
        Ok(Path(id)) => inline("get_robot", &id),
        Err(e) => problem_response(api::Problem::new(
            api::ProblemKind::NotFound,
            format!("no such robot: the id in the path cannot be read ({e}); see GET /v1/robots"),
        )),
    }
}

/// Import a URDF
///
/// Converts a URDF into a gaitlab model: fixed joints merged, floating base
/// added, feet named by the request.
#[utoipa::path(
    post,
    path = "/v1/robots/import/urdf",
    tag = "robots",
    request_body(content = api::UrdfImportRequest, content_type = "application/json"),
    responses((status = 200, description = "The imported model and what was assumed", body = api::UrdfImportResponse))
)]
async fn import_urdf(State(solver): State<Solver>, JsonBody(body): JsonBody) -> Response {
    solve(&solver, "import_urdf", body, String::new()).await
}

/// Forward kinematics
///
/// Frames, centre of mass, CoM Jacobian, feet and support polygon of one
/// configuration.
#[utoipa::path(
    post,
    path = "/v1/kinematics/forward",
    tag = "kinematics",
    request_body(content = api::ForwardKinematicsRequest, content_type = "application/json"),
    responses((status = 200, description = "The configuration evaluated", body = api::ForwardKinematicsResponse))
)]
async fn forward_kinematics(State(solver): State<Solver>, JsonBody(body): JsonBody) -> Response {
    solve(&solver, "forward_kinematics", body, String::new()).await
}

/// CoM inverse kinematics
///
/// Joint angles that put the CoM on each target with both soles on their
/// poses (Şanlıtürk & Kocabaş 2024's CCGD, or Newton with the exact CoM Jacobian).
#[utoipa::path(
    post,
    path = "/v1/kinematics/com-ik",
    tag = "kinematics",
    request_body(content = api::ComIkRequest, content_type = "application/json"),
    responses((status = 200, description = "Joint angles per target", body = api::ComIkResponse))
)]
async fn com_ik(State(solver): State<Solver>, JsonBody(body): JsonBody) -> Response {
    solve(&solver, "com_ik", body, String::new()).await
}

/// 6D Jacobian of a link or frame
///
/// The Jacobian of a link's frame or a named frame on a batch of
/// configurations, its rows in Pinocchio's `world`, `local` or
/// `local_world_aligned` reference frame (linear rows first), its columns the
/// joints, after the floating base's six (world-frame linear velocity of the
/// base origin and angular velocity) when the base is floating.
#[utoipa::path(
    post,
    path = "/v1/kinematics/jacobian",
    tag = "kinematics",
    request_body(content = api::JacobianRequest, content_type = "application/json"),
    responses((status = 200, description = "The Jacobian per configuration", body = api::JacobianResponse))
)]
async fn jacobian(State(solver): State<Solver>, JsonBody(body): JsonBody) -> Response {
    solve(&solver, "jacobian", body, String::new()).await
}

/// Check a ZMP series against support polygons
///
/// Is a ZMP, CoP or capture-point series inside its support polygons, and
/// by how much — for given points, or for a gait plan's implied ZMP and
/// capture point.
#[utoipa::path(
    post,
    path = "/v1/stability/zmp-check",
    tag = "stability",
    request_body(content = api::ZmpCheckRequest, content_type = "application/json"),
    responses((status = 200, description = "Margins, the worst instant and edge, time outside, verdict", body = api::ZmpCheckResponse))
)]
async fn zmp_check(State(solver): State<Solver>, JsonBody(body): JsonBody) -> Response {
    solve(&solver, "zmp_check", body, String::new()).await
}

/// Multibody ZMP of a motion
///
/// The ZMP of the full multibody motion (from the rates of linear and
/// angular momentum, not the cart-table model) of a gait plan's joint
/// trajectory or a given one, and its distance to the planned ZMP.
#[utoipa::path(
    post,
    path = "/v1/stability/multibody-zmp",
    tag = "stability",
    request_body(content = api::MultibodyZmpRequest, content_type = "application/json"),
    responses((status = 200, description = "The multibody ZMP per sample and its distance to the plan", body = api::MultibodyZmpResponse))
)]
async fn multibody_zmp(State(solver): State<Solver>, JsonBody(body): JsonBody) -> Response {
    solve(&solver, "multibody_zmp", body, String::new()).await
}

/// ZMP from force/torque sensors
///
/// Each foot's centre of pressure and the combined ZMP from 6-axis
/// force/torque readings.
///
/// Şanlıtürk & Kocabaş 2024 eqs 15–16, generalised to any sensor frame,
/// with the friction-cone check when `mu` is given. The same computation
/// reads CSV files at `POST /v1/stability/ft-zmp/csv`.
#[utoipa::path(
    post,
    path = "/v1/stability/ft-zmp",
    tag = "stability",
    request_body(content = api::FtZmpRequest, content_type = "application/json"),
    responses((status = 200, description = "CoPs, the ZMP and friction per sample", body = api::FtZmpResponse))
)]
async fn ft_zmp(State(solver): State<Solver>, JsonBody(body): JsonBody) -> Response {
    solve(&solver, "ft_zmp", body, String::new()).await
}

/// Three samples of both feet's readings, the weight shifting to the left
/// foot: the CSV upload's example.
const FT_CSV_EXAMPLE: &str = "t_s,left_fx_n,left_fy_n,left_fz_n,left_mx_nm,left_my_nm,left_mz_nm,\
                              right_fx_n,right_fy_n,right_fz_n,right_mx_nm,right_my_nm,right_mz_nm\n\
                              0,0,0,100,1,-2,0,0,0,100,-1,-2,0\n\
                              0.005,0,0,150,1.5,-3,0,0,0,50,-0.5,-1,0\n\
                              0.01,0,0,200,2,-4,0,0,0,0,0,0,0\n";

/// ZMP from a CSV file of force/torque readings
///
/// The F/T ZMP of a CSV file of readings, its set-up in the query string.
/// RFC 4180 CSV (quoted fields, a byte-order mark and CRLF line ends
/// work): a header line of column names, then one row per sample. Columns,
/// in any order, each once: `t_s` (optional; its first step sets dt),
/// `left_fx_n … left_mz_nm` and `right_fx_n … right_mz_nm` (a foot without
/// its six columns is unloaded), and optionally `left_x_m, left_y_m,
/// left_yaw_rad` (and right) for sole poses that change per sample. Blank
/// lines and lines starting with `#` are skipped. Errors name the CSV line.
#[utoipa::path(
    post,
    path = "/v1/stability/ft-zmp/csv",
    tag = "stability",
    params(api::FtCsvQuery),
    request_body(content = String, content_type = "text/csv", example = json!(FT_CSV_EXAMPLE)),
    responses((status = 200, description = "CoPs, the ZMP and friction per sample", body = api::FtZmpResponse))
)]
async fn ft_zmp_csv(State(solver): State<Solver>, RawQuery(query): RawQuery, CsvBody(body): CsvBody) -> Response {
    solve(&solver, "ft_zmp_csv", body, query.unwrap_or_default()).await
}

/// Static stability on a slope
///
/// Static stability of a pose (or a CoG over a support polygon) on a slope:
/// the CoG's projection along gravity, the tip-over margin, Virgala et al. 2022 eq 55's
/// CoG shift, the steepest slopes it stands on, and the slip limit.
#[utoipa::path(
    post,
    path = "/v1/stability/static",
    tag = "stability",
    request_body(content = api::StaticRequest, content_type = "application/json"),
    responses((status = 200, description = "The static check on the slope", body = api::StaticResponse))
)]
async fn static_check(State(solver): State<Solver>, JsonBody(body): JsonBody) -> Response {
    solve(&solver, "static_check", body, String::new()).await
}

/// Push recovery during a walk
///
/// A push during a planned walk, with Zhu & Thomas 2023's capture-point control
/// (eqs 49–51) and the ZMP clipped to the support polygon: does it recover,
/// how long is the ZMP saturated, and (on request) the largest survivable
/// push at that instant by bisection.
#[utoipa::path(
    post,
    path = "/v1/stability/push",
    tag = "stability",
    request_body(content = api::PushRequest, content_type = "application/json"),
    responses((status = 200, description = "The push test", body = api::PushResponse))
)]
async fn push_test(State(solver): State<Solver>, JsonBody(body): JsonBody) -> Response {
    solve(&solver, "push_test", body, String::new()).await
}

/// Inverse dynamics of a motion
///
/// Joint torques along a gait plan's joint trajectory or a given one, by
/// floating-base recursive Newton–Euler, with the ground's wrench split
/// over the feet (the stance foot in single support; Zhu & Thomas 2023 eqs 54–56's
/// QP in double support) and each foot's centre of pressure.
#[utoipa::path(
    post,
    path = "/v1/dynamics/inverse",
    tag = "dynamics",
    request_body(content = api::InverseDynamicsRequest, content_type = "application/json"),
    responses((status = 200, description = "Joint efforts, foot wrenches and CoPs per sample", body = api::InverseDynamicsResponse))
)]
async fn inverse_dynamics(State(solver): State<Solver>, JsonBody(body): JsonBody) -> Response {
    solve(&solver, "inverse_dynamics", body, String::new()).await
}

/// Joint torques of given states (RNEA)
///
/// The recursive Newton–Euler algorithm (Featherstone 2008, §5.3) on a
/// batch of states: joint positions, velocities and accelerations by name,
/// a fixed base or a floating one (pose, world-frame velocity of the base
/// origin and angular velocity, their classical accelerations), external
/// wrenches on links or frames (world axes), settable gravity. Per state,
/// every joint's effort and the base wrench about the base origin, in world
/// and in base axes (Pinocchio's free-flyer convention).
#[utoipa::path(
    post,
    path = "/v1/dynamics/rnea",
    tag = "dynamics",
    request_body(content = api::RneaRequest, content_type = "application/json"),
    responses((status = 200, description = "Joint efforts and base wrench per state", body = api::RneaResponse))
)]
async fn rnea(State(solver): State<Solver>, JsonBody(body): JsonBody) -> Response {
    solve(&solver, "rnea", body, String::new()).await
}

/// Mass matrix and nonlinear effects (CRBA)
///
/// The joint-space mass matrix M(q) by the composite-rigid-body algorithm
/// (Featherstone 2008, §6.2) and the nonlinear effects h(q, v) = RNEA(q, v, 0)
/// on a batch of states, fixed base (nq × nq) or floating ((6 + nq)², the
/// base's world-frame linear velocity of its origin and angular velocity
/// first), so that M a + h is what `POST /v1/dynamics/rnea` answers.
#[utoipa::path(
    post,
    path = "/v1/dynamics/mass-matrix",
    tag = "dynamics",
    request_body(content = api::MassMatrixRequest, content_type = "application/json"),
    responses((status = 200, description = "Mass matrix and nonlinear effects per state", body = api::MassMatrixResponse))
)]
async fn mass_matrix(State(solver): State<Solver>, JsonBody(body): JsonBody) -> Response {
    solve(&solver, "mass_matrix", body, String::new()).await
}

/// List the actuator catalogue
///
/// The actuator catalogue: hobby servos, linear actuators and the FORREST
/// joint drives, every number with its source.
#[utoipa::path(get, path = "/v1/actuators", tag = "actuators", responses((status = 200, description = "The catalogue", body = api::ActuatorList)))]
async fn list_actuators() -> Response {
    inline("list_actuators", "")
}

/// Size actuators along a motion
///
/// Sizes actuators along a motion: every joint's torque, speed and power,
/// mapped through its drive and held against the actuator's ratings (peak,
/// RMS, torque–speed line, speed, duty cycle, holding), with a verdict, a
/// margin and a reason per check, energy and cost of transport, and the
/// lightest passing catalogue actuator per joint.
#[utoipa::path(
    post,
    path = "/v1/actuators/size",
    tag = "actuators",
    request_body(content = api::SizingRequest, content_type = "application/json"),
    responses((status = 200, description = "The sizing report", body = api::SizingResponse))
)]
async fn size_actuators(State(solver): State<Solver>, JsonBody(body): JsonBody) -> Response {
    solve(&solver, "size_actuators", body, String::new()).await
}

/// Evaluate a drive model
///
/// A drive model over a range of joint angles: its ratio, the joint torque
/// and speed an actuator's limits give through it, and for the ball-screw
/// knee its lever arm and stiffness (Zhu & Thomas 2023 Fig. 8); for the parallel
/// ankle a grid of poses with reach and capability (Figs. 10–11).
#[utoipa::path(
    post,
    path = "/v1/drives/evaluate",
    tag = "actuators",
    request_body(content = api::DriveEvaluateRequest, content_type = "application/json"),
    responses((status = 200, description = "The drive's curves or grid", body = api::DriveEvaluateResponse))
)]
async fn evaluate_drive(State(solver): State<Solver>, JsonBody(body): JsonBody) -> Response {
    solve(&solver, "evaluate_drive", body, String::new()).await
}

/// Get the parallelogram biped preset
///
/// Virgala et al. 2022's parallelogram biped as the preset: the paper's bought parts
/// in a robot of our dimensions, every number explained in the docs.
#[utoipa::path(
    get,
    path = "/v1/parallelogram/preset",
    tag = "parallelogram",
    responses((status = 200, description = "The preset model, its standing base height and the point names", body = api::parallelogram::ParallelogramPreset))
)]
async fn parallelogram_preset() -> Response {
    inline("parallelogram_preset", "")
}

/// Solve a parallelogram configuration
///
/// α, β, v_L, v_P that put the CoG's vertical projection on x_T with the
/// right sole at (x_P, y_P) and the base at v_Z, on a slope: Virgala et al. 2022's
/// two-pass method (eqs 55–78) or an exact solve, with the CoG's miss.
#[utoipa::path(
    post,
    path = "/v1/parallelogram/configuration",
    tag = "parallelogram",
    request_body(content = api::parallelogram::ConfigurationRequest, content_type = "application/json"),
    responses((status = 200, description = "The configuration, its points, the CoG deviation per pass and the static loads", body = api::parallelogram::ConfigurationResponse))
)]
async fn parallelogram_configuration(State(solver): State<Solver>, JsonBody(body): JsonBody) -> Response {
    solve(&solver, "parallelogram_configuration", body, String::new()).await
}

/// Parallelogram forward kinematics
///
/// Every joint point and part CoG of given α, β, v_L, v_P, in the ground
/// and the gravity frame (Virgala et al. 2022 eqs 1–38).
#[utoipa::path(
    post,
    path = "/v1/parallelogram/forward",
    tag = "parallelogram",
    request_body(content = api::parallelogram::ParallelogramForwardRequest, content_type = "application/json"),
    responses((status = 200, description = "The points, the right sole, the base height and the CoG", body = api::parallelogram::ParallelogramForwardResponse))
)]
async fn parallelogram_forward(State(solver): State<Solver>, JsonBody(body): JsonBody) -> Response {
    solve(&solver, "parallelogram_forward", body, String::new()).await
}

/// Plan a parallelogram static gait
///
/// The static gait of Virgala et al. 2022's Fig. 10 (six phases a step, flat or on a
/// slope): α, β, v_L, v_P over time, the points, the CoG and its
/// static-stability margin, the base height, the actuator loads, and the
/// ankle servos and linear actuators sized against their ratings. At most
/// 100 steps and 100,000 samples.
#[utoipa::path(
    post,
    path = "/v1/parallelogram/gait",
    tag = "parallelogram",
    request_body(content = api::parallelogram::ParallelogramGaitRequest, content_type = "application/json"),
    responses((status = 200, description = "The gait, its loads and the sizing", body = api::parallelogram::ParallelogramGaitResponse))
)]
async fn parallelogram_gait(State(solver): State<Solver>, JsonBody(body): JsonBody) -> Response {
    solve(&solver, "parallelogram_gait", body, String::new()).await
}

/// Turn the parallelogram biped on its pad
///
/// A turn on the rotating foot pad (Virgala et al. 2022 §7.1: 30° in 2 s): the pad
/// servo's angle, rate and torque over time, the yaw inertia, the pad's
/// grip, and the pad servo sized against its ratings.
#[utoipa::path(
    post,
    path = "/v1/parallelogram/turn",
    tag = "parallelogram",
    request_body(content = api::parallelogram::ParallelogramTurnRequest, content_type = "application/json"),
    responses((status = 200, description = "The turn, its torque and the sizing", body = api::parallelogram::ParallelogramTurnResponse))
)]
async fn parallelogram_turn(State(solver): State<Solver>, JsonBody(body): JsonBody) -> Response {
    solve(&solver, "parallelogram_turn", body, String::new()).await
}

/// Plan a gait
///
/// Plans a gait: footsteps or walk parameters in; CoM, ZMP, capture point
/// and feet per sample out, with diagnostics.
///
/// The same plan as a CSV file is `POST /v1/gait/plan/csv`.
#[utoipa::path(
    post,
    path = "/v1/gait/plan",
    tag = "gait",
    request_body(content = api::GaitPlanRequest, content_type = "application/json"),
    responses((status = 200, description = "The walking pattern", body = api::GaitPlanResponse))
)]
async fn gait_plan(State(solver): State<Solver>, JsonBody(body): JsonBody) -> Response {
    solve(&solver, "gait_plan", body, String::new()).await
}

/// Plan a gait, as CSV
///
/// A gait plan as CSV: one row per sample, unit-suffixed column names.
/// The request is `POST /v1/gait/plan`'s; the reply holds its per-sample
/// series (CoM, ZMP, capture point, feet, and joints when planned) as
/// `text/csv` with a header line.
#[utoipa::path(
    post,
    path = "/v1/gait/plan/csv",
    tag = "gait",
    request_body(content = api::GaitPlanRequest, content_type = "application/json"),
    responses((status = 200, description = "One CSV row per sample", content_type = "text/csv", body = String))
)]
async fn gait_plan_csv(State(solver): State<Solver>, JsonBody(body): JsonBody) -> Response {
    solve(&solver, "gait_plan_csv", body, String::new()).await
}

/// The table's operation `name` (a bug if it has none: the operation
/// table's drift test holds the handlers to it).
fn operation(name: &str) -> &'static api::Operation {
    api::operation(name).unwrap_or_else(|| unreachable!("no operation {name} in core::api::OPERATIONS"))
}

/// Runs the POST operation `name` on `body` (and the URL `query`) in its
/// lane.
async fn solve(solver: &Solver, name: &str, body: Bytes, query: String) -> Response {
    let op = operation(name);
    solver
        .run(op.lane, move |ctx| op.call(&api::Input { body: &body, query: &query, ..api::Input::default() }, ctx))
        .await
}

/// Answers the GET operation `name` (with its path parameter `param`).
fn inline(name: &str, param: &str) -> Response {
    reply_response(operation(name).call(&api::Input { param, ..api::Input::default() }, &api::Ctx::detached()))
}
