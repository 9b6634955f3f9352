//! gaitlab-server: the HTTP API, a thin axum shell around `gaitlab_core::api`.
//!
//! Every route extracts its input, runs one `core::api` function (solves
//! off the async reactor, behind a concurrency limit and a time limit) and
//! returns its [`Reply`]. There is no numerics and no validation here
//! (ARCHITECTURE.md, "server"); errors of the HTTP layer itself — a wrong
//! content type, a body over the limit, an unknown route — are turned into
//! the same RFC 9457 problems the core returns, so no plain-text error of
//! axum ever reaches a client.

mod budget;
mod extract;
mod guard;
mod routes;
mod serve;
mod solver;
mod spec;

pub use guard::{MAX_HEADER_BYTES, MAX_HEADERS, MAX_URI_BYTES};
pub use serve::serve;
pub use spec::openapi;

use axum::Router;
use axum::http::StatusCode;
use axum::middleware::from_fn;
use axum::response::{IntoResponse, Response};
use gaitlab_core::api::{Problem, ProblemKind, Reply};
use std::path::PathBuf;
use std::time::Duration;
use tower_http::catch_panic::CatchPanicLayer;
use tower_http::services::ServeDir;
use tower_http::trace::TraceLayer;
use utoipa_swagger_ui::SwaggerUi;

pub use solver::Solver;

/// Server settings; see `gaitlab-server --help` for the flags and
/// environment variables that set them.
#[derive(Debug, Clone)]
pub struct Config {
    /// Largest request body \[bytes\]; larger ones get 413.
    pub max_body_bytes: usize,
    /// Solves that may run at once; more wait up to `solve_timeout`, then get 503.
    pub max_concurrent_solves: usize,
    /// Longest a solve may take, queueing included; longer ones get 503.
    pub solve_timeout: Duration,
    /// Directory of the built calculator page, served at `/` (none: API only).
    pub web_dir: Option<PathBuf>,
    /// Longest wait for a request's headers, an idle keep-alive connection
    /// waiting for its next request included; the connection is then closed.
    pub idle_timeout: Duration,
    /// Longest wait for a request's body once its headers arrived; 408 then.
    pub body_timeout: Duration,
    /// Longest a write of the reply may make no progress (a client that
    /// does not read); the connection is then closed.
    pub write_timeout: Duration,
    /// Most open connections; more are answered 503 and closed.
    pub max_connections: usize,
    /// Memory for solves in flight \[bytes\]: each reserves its estimated
    /// peak before it starts, waiting in its slot for room (503 at its
    /// deadline; 422 when over the whole budget).
    pub solve_memory_bytes: usize,
    /// Memory for reply bodies in flight \[bytes\]: a finished solve's
    /// reply waits in its slot for room (503 at its deadline).
    pub reply_budget_bytes: usize,
    /// How long in-flight requests may go on after SIGTERM or Ctrl-C
    /// before their solves are cancelled and the server exits.
    pub shutdown_grace: Duration,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            max_body_bytes: gaitlab_core::api::limits::DEFAULT_MAX_BODY_BYTES,
            max_concurrent_solves: std::thread::available_parallelism().map_or(2, |n| n.get()),
            solve_timeout: Duration::from_secs(10),
            web_dir: None,
            idle_timeout: Duration::from_secs(10),
            body_timeout: Duration::from_secs(10),
            write_timeout: Duration::from_secs(10),
            max_connections: 512,
            solve_memory_bytes: 1024 * 1024 * 1024,
            reply_budget_bytes: 512 * 1024 * 1024,
            shutdown_grace: Duration::from_secs(10),
        }
    }
}

/// The whole application: API routes, `/openapi.json`, `/docs`, and the
/// page at `/` when `config.web_dir` is set.
pub fn app(config: &Config) -> Router {
    app_with_solver(config).0
}

/// [`app`] and the solver pool its routes share (for cancelling at shutdown).
pub(crate) fn app_with_solver(config: &Config) -> (Router, Solver) {
    let solver = Solver::new(
        config.max_concurrent_solves,
        config.solve_timeout,
        config.solve_memory_bytes,
        config.reply_budget_bytes,
    );
    let (api, spec) = routes::router(solver.clone()).split_for_parts();
    let spec = spec::finish(spec, config);
    // The Swagger UI must not send the spec to an online validator.
    let docs = SwaggerUi::new("/docs")
        .url("/openapi.json", spec)
        .config(utoipa_swagger_ui::Config::new(["/openapi.json"]).validator_url("none"));
    let not_found =
        || async { problem_response(Problem::new(ProblemKind::NotFound, "no such route; see /docs for the API")) };
    let router = api
        .merge(docs)
        // An unknown API path is no route whatever the method, even with the page served.
        .route("/v1/{*rest}", axum::routing::any(not_found))
        .method_not_allowed_fallback(|| async {
            problem_response(Problem::new(ProblemKind::MethodNotAllowed, "this route does not accept that method"))
        });
    let router = match &config.web_dir {
        Some(dir) => router.fallback_service(ServeDir::new(dir).not_found_service(axum::routing::any(not_found))),
        None => router.fallback(not_found),
    };
    let router = router
        .layer(axum::extract::DefaultBodyLimit::max(config.max_body_bytes))
        .layer(axum::Extension(extract::BodyTimeout(config.body_timeout)))
        .layer(from_fn(guard::problem_bodies))
        .layer(axum::middleware::from_fn_with_state(config.max_body_bytes, guard::limit_request))
        .layer(CatchPanicLayer::custom(|_| {
            problem_response(Problem::new(ProblemKind::Internal, "the server hit a bug; please report it"))
        }))
        .layer(from_fn(guard::security_headers))
        .layer(TraceLayer::new_for_http());
    (router, solver)
}

/// A core reply as an HTTP response.
pub(crate) fn reply_response(reply: Reply) -> Response {
    let status = StatusCode::from_u16(reply.status).unwrap_or(StatusCode::INTERNAL_SERVER_ERROR);
    (status, [(axum::http::header::CONTENT_TYPE, reply.content_type)], reply.body).into_response()
}

/// A problem as an HTTP response.
pub(crate) fn problem_response(problem: Problem) -> Response {
    reply_response(gaitlab_core::api::reply::<()>(Err(problem)))
}
