//! gaitlab-wasm: the calculator's core for the browser and Node.
//!
//! One export, [`call`], runs any API operation of `core::api::OPERATIONS`
//! by name, taking and returning the same JSON as the HTTP API (`core::api`
//! does the parsing and serialising for both, so the bytes are the same). A
//! failed call throws the problem JSON string — the RFC 9457 object the
//! server would send, `status` included.

use gaitlab_core::api::{self, Cancel, Ctx};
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

/// Runs the operation `op` of `core::api::OPERATIONS` on its input: `body`
/// the request body (JSON, or the CSV of `ft_zmp_csv`; empty for a GET),
/// `param` the path parameter (`get_robot`'s id), `query` the URL query
/// string (`ft_zmp_csv`'s set-up, `sensor_height_m=0.03&mu=0.8`). Returns
/// the reply body; throws the problem JSON (404 for an unknown `op`).
#[wasm_bindgen]
pub fn call(op: &str, body: &str, param: &str, query: &str) -> Result<String, String> {
    let reply = match api::operation(op) {
        Some(operation) => operation.call(&api::Input { body: body.as_bytes(), param, query }, &ctx()),
        None => api::reply::<()>(Err(api::Problem::new(
            api::ProblemKind::NotFound,
            format!("no operation {op:?}; the operations are core::api::OPERATIONS (the spec's operationIds)"),
        ))),
    };
    if reply.is_problem() { Err(reply.body) } else { Ok(reply.body) }
}
