//! gaitlab-wasm: the calculator's core for the browser and Node.
//!
//! One export per API operation, taking and returning the same JSON as the
//! HTTP API (`core::api` does the parsing and serialising for both, so the
//! bytes are the same). A failed call throws the problem JSON string —
//! the RFC 9457 object the server would send, `status` included.

use gaitlab_core::api::{self, Cancel, Ctx, Reply};
use wasm_bindgen::prelude::wasm_bindgen;

#[wasm_bindgen]
extern "C" {
    /// JavaScript's `Date.now()` \[ms\].
    #[wasm_bindgen(js_namespace = Date, js_name = now)]
    fn date_now() -> f64;
}

/// Wall-clock time for the solve-time diagnostics.
struct DateClock;

impl api::Clock for DateClock {
    fn now_s(&self) -> f64 {
        date_now() / 1000.0
    }
}

/// The context of every POST operation: the browser's clock, and a token
/// that is never set (the bundle has no deadline of its own: a call runs to
/// its end in the page's Web Worker, within the work caps of
/// `core::api::limits`).
fn ctx() -> Ctx<'static> {
    Ctx::new(&DateClock, Cancel::never())
}

fn into_result(reply: Reply) -> Result<String, String> {
    if reply.is_problem() { Err(reply.body) } else { Ok(reply.body) }
}

/// `GET /healthz`.
#[wasm_bindgen]
pub fn health() -> Result<String, String> {
    into_result(api::reply(Ok(api::health())))
}

/// `GET /v1/robots`.
#[wasm_bindgen]
pub fn list_robots() -> Result<String, String> {
    into_result(api::reply(Ok(api::list_robots())))
}

/// `GET /v1/robots/{id}`.
#[wasm_bindgen]
pub fn get_robot(id: &str) -> Result<String, String> {
    into_result(api::reply(api::get_robot(id)))
}

/// `POST /v1/robots/import/urdf`.
#[wasm_bindgen]
pub fn import_urdf(request: &str) -> Result<String, String> {
    into_result(api::call(request.as_bytes(), &ctx(), api::import_urdf))
}

/// `POST /v1/kinematics/forward`.
#[wasm_bindgen]
pub fn forward_kinematics(request: &str) -> Result<String, String> {
    into_result(api::call(request.as_bytes(), &ctx(), api::forward_kinematics))
}

/// `POST /v1/kinematics/com-ik`.
#[wasm_bindgen]
pub fn com_ik(request: &str) -> Result<String, String> {
    into_result(api::call(request.as_bytes(), &ctx(), api::com_ik))
}

/// `POST /v1/gait/plan` (JSON).
#[wasm_bindgen]
pub fn gait_plan(request: &str) -> Result<String, String> {
    into_result(api::call(request.as_bytes(), &ctx(), api::gait_plan))
}

/// `POST /v1/gait/plan` with `Accept: text/csv`.
#[wasm_bindgen]
pub fn gait_plan_csv(request: &str) -> Result<String, String> {
    into_result(api::call_csv(request.as_bytes(), &ctx(), api::gait_plan_csv))
}

/// `POST /v1/stability/zmp-check`.
#[wasm_bindgen]
pub fn zmp_check(request: &str) -> Result<String, String> {
    into_result(api::call(request.as_bytes(), &ctx(), api::zmp_check))
}

/// `POST /v1/stability/multibody-zmp`.
#[wasm_bindgen]
pub fn multibody_zmp(request: &str) -> Result<String, String> {
    into_result(api::call(request.as_bytes(), &ctx(), api::multibody_zmp))
}

/// `POST /v1/stability/ft-zmp` (JSON).
#[wasm_bindgen]
pub fn ft_zmp(request: &str) -> Result<String, String> {
    into_result(api::call(request.as_bytes(), &ctx(), api::ft_zmp))
}

/// `POST /v1/stability/ft-zmp` with a CSV body; `query` is the query
/// string's parameters as a JSON object.
#[wasm_bindgen]
pub fn ft_zmp_csv(csv: &str, query: &str) -> Result<String, String> {
    let reply = match api::parse::<api::FtCsvQuery>(query.as_bytes()) {
        Ok(q) => api::reply(api::ft_zmp_csv(csv, &q, &ctx())),
        Err(p) => api::reply::<()>(Err(p)),
    };
    into_result(reply)
}

/// `POST /v1/stability/static`.
#[wasm_bindgen]
pub fn static_check(request: &str) -> Result<String, String> {
    into_result(api::call(request.as_bytes(), &ctx(), api::static_check))
}

/// `POST /v1/stability/push`.
#[wasm_bindgen]
pub fn push_test(request: &str) -> Result<String, String> {
    into_result(api::call(request.as_bytes(), &ctx(), api::push_test))
}

/// `POST /v1/dynamics/inverse`.
#[wasm_bindgen]
pub fn inverse_dynamics(request: &str) -> Result<String, String> {
    into_result(api::call(request.as_bytes(), &ctx(), api::inverse_dynamics))
}

/// `GET /v1/actuators`.
#[wasm_bindgen]
pub fn list_actuators() -> Result<String, String> {
    into_result(api::reply(Ok(api::list_actuators())))
}

/// `POST /v1/actuators/size`.
#[wasm_bindgen]
pub fn size_actuators(request: &str) -> Result<String, String> {
    into_result(api::call(request.as_bytes(), &ctx(), api::size_actuators))
}

/// `POST /v1/drives/evaluate`.
#[wasm_bindgen]
pub fn evaluate_drive(request: &str) -> Result<String, String> {
    into_result(api::call(request.as_bytes(), &ctx(), api::evaluate_drive))
}

/// `GET /v1/parallelogram/preset`.
#[wasm_bindgen]
pub fn parallelogram_preset() -> Result<String, String> {
    into_result(api::reply(Ok(api::parallelogram::parallelogram_preset())))
}

/// `POST /v1/parallelogram/configuration`.
#[wasm_bindgen]
pub fn parallelogram_configuration(request: &str) -> Result<String, String> {
    into_result(api::call(request.as_bytes(), &ctx(), api::parallelogram::parallelogram_configuration))
}

/// `POST /v1/parallelogram/forward`.
#[wasm_bindgen]
pub fn parallelogram_forward(request: &str) -> Result<String, String> {
    into_result(api::call(request.as_bytes(), &ctx(), api::parallelogram::parallelogram_forward))
}

/// `POST /v1/parallelogram/gait`.
#[wasm_bindgen]
pub fn parallelogram_gait(request: &str) -> Result<String, String> {
    into_result(api::call(request.as_bytes(), &ctx(), api::parallelogram::parallelogram_gait))
}

/// `POST /v1/parallelogram/turn`.
#[wasm_bindgen]
pub fn parallelogram_turn(request: &str) -> Result<String, String> {
    into_result(api::call(request.as_bytes(), &ctx(), api::parallelogram::parallelogram_turn))
}
