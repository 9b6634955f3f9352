//! Running CPU-bound core calls off the async reactor, behind a limit on
//! concurrent solves and a time limit.

use crate::{problem_response, reply_response};
use axum::http::{HeaderValue, header};
use axum::response::Response;
use gaitlab_core::api::{Cancel, Clock, Ctx, Problem, ProblemKind, Reply};
use std::sync::Arc;
use std::time::Duration;
use tokio::sync::Semaphore;
use tokio::time::{Instant, timeout_at};

/// A bounded pool of solve slots.
#[derive(Clone)]
pub struct Solver {
    permits: Arc<Semaphore>,
    timeout: Duration,
}

impl Solver {
    /// A pool of `slots` concurrent solves, each allowed `timeout` from
    /// arrival (queueing included).
    pub fn new(slots: usize, timeout: Duration) -> Solver {
        Solver { permits: Arc::new(Semaphore::new(slots.max(1))), timeout }
    }

    /// Runs `solve` on a blocking thread once a slot is free. A request
    /// that cannot get a slot in time gets 503 `overloaded`; one whose solve
    /// runs past the deadline gets 503 `solve_timeout` (the solve finishes
    /// in the background, still holding its slot, so a flood of slow
    /// requests cannot pile up threads).
    pub async fn run(&self, solve: impl FnOnce(&Ctx) -> Reply + Send + 'static) -> Response {
        let deadline = Instant::now() + self.timeout;
        let secs = self.timeout.as_secs_f64();
        let Ok(Ok(permit)) = timeout_at(deadline, self.permits.clone().acquire_owned()).await else {
            return retry_later(Problem::new(
                ProblemKind::Overloaded,
                format!("every solver slot stayed busy for {secs} s"),
            ));
        };
        let task = tokio::task::spawn_blocking(move || {
            let _slot = permit;
            let clock = WallClock(std::time::Instant::now());
            solve(&Ctx::new(&clock, Cancel::never()))
        });
        match timeout_at(deadline, task).await {
            Ok(Ok(reply)) => reply_response(reply),
            Ok(Err(_)) => {
                problem_response(Problem::new(ProblemKind::Internal, "the solver hit a bug; please report it"))
            }
            Err(_) => retry_later(Problem::new(
                ProblemKind::SolveTimeout,
                format!("the solve did not finish within the server's limit of {secs} s; make the request smaller"),
            )),
        }
    }
}

/// Wall-clock time for the solve-time diagnostics.
struct WallClock(std::time::Instant);

impl Clock for WallClock {
    fn now_s(&self) -> f64 {
        self.0.elapsed().as_secs_f64()
    }
}

fn retry_later(problem: Problem) -> Response {
    let mut r = problem_response(problem);
    r.headers_mut().insert(header::RETRY_AFTER, HeaderValue::from_static("1"));
    r
}
