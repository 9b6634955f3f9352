//! The operation table: every API operation, declared once.
//!
//! [`OPERATIONS`] says, for each operation, its name (the OpenAPI
//! `operationId`, the WASM bundle's and the page Worker's operation name,
//! the test harness's), its HTTP method and path, which solve lane the
//! server runs it in, the media it speaks, and how it is called. The
//! server's handlers, the WASM bundle's one `call` export, the test
//! harness's route table and core calls all read it; `tests/tests/operations.rs`
//! fails, naming the operation, when the spec, the Worker protocol, the
//! parity suite, the rejection suites or the spec's examples lack one.
//!
//! Two operations speak CSV, each on a path of its own: `gait_plan_csv`
//! (`/v1/gait/plan/csv`) is `gait_plan` answered as CSV, and `ft_zmp_csv`
//! (`/v1/stability/ft-zmp/csv`) is `ft_zmp` sent as CSV, its set-up in the
//! query string, parsed here for every caller.

use super::json::{Reply, call, call_csv, reply, reply_until};
use super::problem::{Problem, ProblemKind};
use super::{Ctx, parallelogram};

/// How a caller hands an operation its input.
#[derive(Debug, Clone, Copy, Default)]
pub struct Input<'a> {
    /// The request body (JSON, or CSV for [`Media::CsvRequest`]).
    pub body: &'a [u8],
    /// The path parameter of a path with one (`/v1/robots/{id}`).
    pub param: &'a str,
    /// The URL query string, without the `?` (CSV uploads' set-up).
    pub query: &'a str,
}

/// HTTP method.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// A read without a body.
    Get,
    /// A computation on a body.
    Post,
}

/// Which pool of solve slots the server runs an operation in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Lane {
    /// Answered on the reactor at once: fixed data (health, the presets,
    /// the catalogue).
    Inline,
    /// Operations whose work is small by their caps (URDF import, forward
    /// kinematics, Jacobians, RNEA and the mass matrix of a batch of
    /// states, static checks, F/T ZMP, drive curves, the parallelogram's
    /// configuration and forward kinematics): slots of their own, so that
    /// heavy solves cannot starve them.
    Light,
    /// Solves whose work grows with the request: gait plans, CoM IK,
    /// dynamics, sizing, push tests, ZMP checks of plans.
    Heavy,
}

/// What an operation reads and answers besides JSON.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Media {
    /// JSON in (or nothing, for a GET), JSON out.
    Json,
    /// A JSON request answered as CSV (`text/csv`).
    CsvReply,
    /// A CSV request body (`text/csv`) with its set-up in the query string.
    CsvRequest,
}

/// One API operation.
#[derive(Debug, Clone, Copy)]
pub struct Operation {
    /// The operation's name: `operationId` in the spec, and the name the
    /// WASM bundle, the Worker protocol and the tests call it by.
    pub name: &'static str,
    /// HTTP method.
    pub method: Method,
    /// HTTP path, as in the spec (`{id}` for a path parameter).
    pub path: &'static str,
    /// Where the server runs it.
    pub lane: Lane,
    /// Its media ([`Media::Json`] for the spec's own operations; the other
    /// two are a second media type of the JSON operation on `path`).
    pub media: Media,
    /// The call, exactly as every caller makes it.
    pub invoke: fn(&Input, &Ctx) -> Reply,
}

impl Operation {
    /// Runs the operation on `input`.
    pub fn call(&self, input: &Input, ctx: &Ctx) -> Reply {
        (self.invoke)(input, ctx)
    }
}

macro_rules! json_op {
    ($name:literal, $path:literal, $lane:ident, $f:expr) => {
        Operation {
            name: $name,
            method: Method::Post,
            path: $path,
            lane: Lane::$lane,
            media: Media::Json,
            invoke: |i, ctx| call(i.body, ctx, $f),
        }
    };
}

macro_rules! get_op {
    ($name:literal, $path:literal, $value:expr) => {
        Operation {
            name: $name,
            method: Method::Get,
            path: $path,
            lane: Lane::Inline,
            media: Media::Json,
            invoke: |_, _| reply(Ok($value)),
        }
    };
}

/// Every operation, in the order of the spec's tags.
pub const OPERATIONS: &[Operation] = &[
    get_op!("health", "/healthz", super::health()),
    get_op!("list_robots", "/v1/robots", super::list_robots()),
    Operation {
        name: "get_robot",
        method: Method::Get,
        path: "/v1/robots/{id}",
        lane: Lane::Inline,
        media: Media::Json,
        invoke: |i, _| reply(super::get_robot(i.param)),
    },
    json_op!("import_urdf", "/v1/robots/import/urdf", Light, super::import_urdf),
    json_op!("forward_kinematics", "/v1/kinematics/forward", Light, super::forward_kinematics),
    json_op!("com_ik", "/v1/kinematics/com-ik", Heavy, super::com_ik),
    json_op!("jacobian", "/v1/kinematics/jacobian", Light, super::jacobian),
    json_op!("gait_plan", "/v1/gait/plan", Heavy, super::gait_plan),
    Operation {
        name: "gait_plan_csv",
        method: Method::Post,
        path: "/v1/gait/plan/csv",
        lane: Lane::Heavy,
        media: Media::CsvReply,
        invoke: |i, ctx| call_csv(i.body, ctx, super::gait_plan_csv),
    },
    json_op!("zmp_check", "/v1/stability/zmp-check", Heavy, super::zmp_check),
    json_op!("multibody_zmp", "/v1/stability/multibody-zmp", Heavy, super::multibody_zmp),
    json_op!("ft_zmp", "/v1/stability/ft-zmp", Light, super::ft_zmp),
    Operation {
        name: "ft_zmp_csv",
        method: Method::Post,
        path: "/v1/stability/ft-zmp/csv",
        lane: Lane::Light,
        media: Media::CsvRequest,
        invoke: ft_zmp_csv,
    },
    json_op!("static_check", "/v1/stability/static", Light, super::static_check),
    json_op!("push_test", "/v1/stability/push", Heavy, super::push_test),
    json_op!("inverse_dynamics", "/v1/dynamics/inverse", Heavy, super::inverse_dynamics),
    json_op!("rnea", "/v1/dynamics/rnea", Light, super::rnea),
    json_op!("mass_matrix", "/v1/dynamics/mass-matrix", Light, super::mass_matrix),
    get_op!("list_actuators", "/v1/actuators", super::list_actuators()),
    json_op!("size_actuators", "/v1/actuators/size", Heavy, super::size_actuators),
    json_op!("evaluate_drive", "/v1/drives/evaluate", Light, super::evaluate_drive),
    get_op!("parallelogram_preset", "/v1/parallelogram/preset", parallelogram::parallelogram_preset()),
    json_op!(
        "parallelogram_configuration",
        "/v1/parallelogram/configuration",
        Light,
        parallelogram::parallelogram_configuration
    ),
    json_op!("parallelogram_forward", "/v1/parallelogram/forward", Light, parallelogram::parallelogram_forward),
    json_op!("parallelogram_gait", "/v1/parallelogram/gait", Heavy, parallelogram::parallelogram_gait),
    json_op!("parallelogram_turn", "/v1/parallelogram/turn", Heavy, parallelogram::parallelogram_turn),
];

/// The operation called `name`.
pub fn operation(name: &str) -> Option<&'static Operation> {
    OPERATIONS.iter().find(|o| o.name == name)
}

/// The F/T ZMP from a CSV body, its set-up read from the URL query string
/// (`sensor_height_m=0.03&mu=0.8`, the fields of [`super::FtCsvQuery`]).
fn ft_zmp_csv(input: &Input, ctx: &Ctx) -> Reply {
    let query: super::FtCsvQuery = match serde_urlencoded::from_str(input.query) {
        Ok(q) => q,
        Err(e) => return reply::<()>(Err(Problem::invalid("", format!("query string: {e}")))),
    };
    match std::str::from_utf8(input.body) {
        Ok(text) => reply_until(super::ft_zmp_csv(text, &query, ctx), ctx.cancel),
        Err(_) => reply::<()>(Err(Problem::new(ProblemKind::MalformedJson, "the CSV body is not UTF-8 text"))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_routes_are_unique_and_csv_variants_sit_under_their_json_operation() {
        for (i, a) in OPERATIONS.iter().enumerate() {
            assert!(OPERATIONS[i + 1..].iter().all(|b| b.name != a.name), "{} twice", a.name);
            assert!(OPERATIONS[i + 1..].iter().all(|b| b.path != a.path), "{} twice", a.path);
            if a.media != Media::Json {
                let json = a.path.strip_suffix("/csv").and_then(|p| OPERATIONS.iter().find(|b| b.path == p));
                assert!(json.is_some_and(|b| b.media == Media::Json), "{} has no JSON operation beside it", a.name);
            }
            assert_eq!(a.method == Method::Get, a.lane == Lane::Inline, "{}", a.name);
        }
    }

    #[test]
    fn the_csv_upload_reads_its_set_up_from_the_query_string() {
        let csv = "left_fx_n,left_fy_n,left_fz_n,left_mx_nm,left_my_nm,left_mz_nm\n0,0,100,0,-2,0\n";
        let op = operation("ft_zmp_csv").unwrap();
        let ok = op.call(
            &Input { body: csv.as_bytes(), query: "dt_s=0.01&threshold_n=5", ..Input::default() },
            &Ctx::detached(),
        );
        assert_eq!(ok.status, 200, "{}", ok.body);
        let bad = op.call(&Input { body: csv.as_bytes(), query: "dt_s=fast", ..Input::default() }, &Ctx::detached());
        assert_eq!(bad.status, 422, "{}", bad.body);
        assert!(bad.body.contains("query string"), "{}", bad.body);
    }
}
