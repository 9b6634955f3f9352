//! The wire contract: the only serializable types of gaitlab, and one pure
//! function per API operation. The server and the WASM bundle are thin
//! shells around these functions (ARCHITECTURE.md, "server"), and both use
//! [`json::call`] so that the same request gives the same bytes back.
//!
//! Every POST operation is `fn(request, &Ctx) -> Result<Response, Problem>`:
//! the [`Ctx`] carries the caller's [`Clock`] (for the reported solve
//! times) and its [`Cancel`] token (polled by every long loop; a cancelled
//! solve returns 503 `solve_timeout`). Callers without either use
//! [`Ctx::detached`]. GET operations take no context.
//!
//! Operations:
//! - [`list_robots`] — `GET /v1/robots`
//! - [`get_robot`] — `GET /v1/robots/{id}`
//! - [`import_urdf`] — `POST /v1/robots/import/urdf`
//! - [`forward_kinematics`] — `POST /v1/kinematics/forward`
//! - [`com_ik::com_ik`] — `POST /v1/kinematics/com-ik`
//! - [`jacobian::jacobian`] — `POST /v1/kinematics/jacobian`
//! - [`stability::zmp_check`] — `POST /v1/stability/zmp-check`
//! - [`stability::multibody_zmp`] — `POST /v1/stability/multibody-zmp`
//! - [`ft_zmp::ft_zmp`] / [`ft_zmp::ft_zmp_csv`] — `POST /v1/stability/ft-zmp`
//! - [`balance::static_check`] — `POST /v1/stability/static`
//! - [`balance::push_test`] — `POST /v1/stability/push`
//! - [`gait::gait_plan`] / [`gait::gait_plan_csv`] — `POST /v1/gait/plan`
//! - [`dynamics::inverse_dynamics`] — `POST /v1/dynamics/inverse`
//! - [`rnea::rnea`] — `POST /v1/dynamics/rnea`
//! - [`mass_matrix::mass_matrix`] — `POST /v1/dynamics/mass-matrix`
//! - [`actuators::list_actuators`] — `GET /v1/actuators`
//! - [`sizing::size_actuators`] — `POST /v1/actuators/size`
//! - [`drives::evaluate_drive`] — `POST /v1/drives/evaluate`
//! - [`parallelogram::parallelogram_preset`] — `GET /v1/parallelogram/preset`
//! - [`parallelogram::parallelogram_configuration`] — `POST /v1/parallelogram/configuration`
//! - [`parallelogram::parallelogram_forward`] — `POST /v1/parallelogram/forward`
//! - [`parallelogram::parallelogram_gait`] — `POST /v1/parallelogram/gait`
//! - [`parallelogram::parallelogram_turn`] — `POST /v1/parallelogram/turn`

pub mod actuators;
pub mod balance;
pub mod cancel;
pub mod catalog;
pub mod com_ik;
pub mod drives;
pub mod dynamics;
pub mod ft_zmp;
pub mod gait;
pub mod jacobian;
pub mod json;
pub mod kinematics;
pub mod limits;
pub mod mass_matrix;
pub mod memory;
pub mod model;
pub mod motion;
pub mod operations;
pub mod parallelogram;
pub mod problem;
pub mod rnea;
pub mod robots;
pub mod sizing;
pub mod stability;
pub mod units;
pub mod urdf;
mod validate;

pub use actuators::{ActuatorList, list_actuators};
pub use balance::{PushRequest, PushResponse, StaticRequest, StaticResponse, push_test, static_check};
pub use cancel::{Cancel, Cancelled};
pub use com_ik::{ComIkRequest, ComIkResponse, com_ik};
pub use drives::{DriveEvaluateRequest, DriveEvaluateResponse, evaluate_drive};
pub use dynamics::{InverseDynamicsRequest, InverseDynamicsResponse, inverse_dynamics};
pub use ft_zmp::{FtCsvQuery, FtZmpRequest, FtZmpResponse, ft_zmp, ft_zmp_csv};
pub use gait::{GaitPlanRequest, GaitPlanResponse, gait_plan, gait_plan_csv};
pub use jacobian::{JacobianRequest, JacobianResponse, jacobian};
pub use json::{Reply, call, call_csv, parse, reply};
pub use kinematics::{ForwardKinematicsRequest, ForwardKinematicsResponse, forward_kinematics};
pub use mass_matrix::{MassMatrixRequest, MassMatrixResponse, mass_matrix};
pub use memory::{Refused, SolveMemory, Unlimited};
pub use operations::{Input, Lane, Media, Method, OPERATIONS, Operation, operation};
pub use problem::{FieldError, Problem, ProblemKind};
pub use rnea::{RneaRequest, RneaResponse, rnea};
pub use robots::{RobotList, RobotSummary, get_robot, list_robots};
pub use sizing::{SizingRequest, SizingResponse, size_actuators};
pub use stability::{
    MultibodyZmpRequest, MultibodyZmpResponse, ZmpCheckRequest, ZmpCheckResponse, multibody_zmp, zmp_check,
};
pub use urdf::{UrdfImportRequest, UrdfImportResponse, import_urdf};

use serde::{Deserialize, Serialize};

/// A result that is valid but deserves attention (a joint outside its
/// limits, a URDF link without mass).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Warning {
    /// Stable snake_case identifier.
    pub code: WarningCode,
    /// What was noticed, in a sentence.
    pub message: String,
    /// JSON pointer to the request field concerned, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pointer: Option<String>,
}

impl Warning {
    /// A warning about the field at `pointer`.
    pub fn at(code: WarningCode, pointer: impl Into<String>, message: impl Into<String>) -> Warning {
        Warning { code, message: message.into(), pointer: Some(pointer.into()) }
    }

    /// A warning about no particular field.
    pub fn general(code: WarningCode, message: impl Into<String>) -> Warning {
        Warning { code, message: message.into(), pointer: None }
    }
}

/// What a warning is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum WarningCode {
    /// A joint position outside the joint's limits.
    JointOutsideLimits,
    /// The ZMP outside the support polygon.
    ZmpOutsideSupport,
    /// Something in the URDF was read with an assumption or left out.
    UrdfImport,
    /// Samples whose contact wrenches cannot be realised (friction, pull).
    UnrealisableSamples,
    /// The feet need more friction than given.
    FeetSlip,
    /// No rating of an actuator at the requested supply voltage.
    NoRatingAtSupplyVoltage,
    /// The parallelogram's sole is off the slope plane.
    SoleOffSlope,
    /// The parallelogram's pad slips while it turns.
    PadSlips,
    /// The turn's yaw inertia is the computed lower bound.
    YawInertiaLowerBound,
    /// A link's inertia, kept as given, is not physical: the dynamics use it
    /// as it is.
    UnphysicalInertia,
}

/// One warning per link of `model` whose inertia is not physical (kept as
/// given at import, `inertia: keep`): what the dynamics computed with it
/// may mean nothing for that link.
pub(crate) fn inertia_warnings(model: &crate::model::Model) -> Vec<Warning> {
    model
        .bodies()
        .iter()
        .filter_map(|b| crate::model::inertia::inertia_problem(&b.inertia).map(|p| (b, p)))
        .map(|(b, p)| {
            Warning::general(
                WarningCode::UnphysicalInertia,
                format!("link '{}': {p}; the dynamics use it as given (import with inertia: repair to fix it)", b.name),
            )
        })
        .collect()
}

/// Where wall-clock time comes from: core reads no clock itself
/// (ARCHITECTURE.md, "core"), so the server and the WASM bundle pass theirs
/// to the operations that report a solve time.
pub trait Clock {
    /// Seconds since an arbitrary fixed instant.
    fn now_s(&self) -> f64;
}

/// A clock that always reads 0 (for tests and golden cases: solve times
/// are then 0).
#[derive(Debug, Clone, Copy, Default)]
pub struct NoClock;

impl Clock for NoClock {
    fn now_s(&self) -> f64 {
        0.0
    }
}

/// What every POST operation gets besides its request: where time comes
/// from and the token that stops it.
#[derive(Clone, Copy)]
pub struct Ctx<'a> {
    /// The clock the reported solve times are read from.
    pub clock: &'a dyn Clock,
    /// Polled by the operation's long loops; once set, the operation
    /// returns 503 `solve_timeout` at its next poll.
    pub cancel: &'a Cancel,
    /// The budget a solve reserves its estimated memory from before it
    /// starts ([`memory::admit`]).
    pub memory: &'a dyn SolveMemory,
}

impl Ctx<'static> {
    /// No clock ([`NoClock`]: solve times read 0) and a token that is
    /// never set ([`Cancel::never`]): for tests, benches and golden cases.
    pub fn detached() -> Ctx<'static> {
        Ctx { clock: &NoClock, cancel: Cancel::never(), memory: &Unlimited }
    }
}

impl<'a> Ctx<'a> {
    /// A context of `clock` and `cancel`, with no memory budget
    /// ([`Unlimited`]).
    pub fn new(clock: &'a dyn Clock, cancel: &'a Cancel) -> Ctx<'a> {
        Ctx { clock, cancel, memory: &Unlimited }
    }

    /// This context with solves reserving their memory from `memory`.
    pub fn with_memory(self, memory: &'a dyn SolveMemory) -> Ctx<'a> {
        Ctx { memory, ..self }
    }
}

impl std::fmt::Debug for Ctx<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Ctx").field("cancel", self.cancel).finish_non_exhaustive()
    }
}

/// The service's state: it answers, so it is up.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum HealthStatus {
    /// The service answers.
    Ok,
}

/// `GET /healthz`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Health {
    /// Always `ok` when the service answers.
    pub status: HealthStatus,
    /// gaitlab version.
    pub version: String,
}

/// The service's health and version.
pub fn health() -> Health {
    Health { status: HealthStatus::Ok, version: env!("CARGO_PKG_VERSION").into() }
}
