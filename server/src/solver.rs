//! Running CPU-bound core calls off the async reactor, behind a limit on
//! concurrent solves and a time limit.
//!
//! Every request gets a [`Cancel`] token, registered here while the request
//! waits for a slot and while it solves. When its deadline passes the token
//! is set; core's long loops poll it and return within about 50 ms, and only
//! then does the request answer 503 `solve_timeout`: the slot is free when
//! the answer goes out, so `Retry-After: 1` is honest. [`Solver::cancel_all`]
//! sets every registered token (the server's shutdown, after its grace
//! period), and a request whose client goes away cancels its own.

use crate::budget::{ReplyBudget, SolveBudget};
use crate::{problem_response, reply_response};
use axum::http::{HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
pub use gaitlab_core::api::Lane;
use gaitlab_core::api::{Cancel, Clock, Ctx, Problem, ProblemKind, Reply};
use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, PoisonError};
use std::time::Duration;
use tokio::sync::{OwnedSemaphorePermit, Semaphore};
use tokio::time::{Instant, timeout, timeout_at};

/// How long a cancelled solve may take to return before the request stops
/// waiting for it: far beyond the ~50 ms every solve the caps allow needs
/// (`core::api::limits`), so only a bug in core can exhaust it.
const CANCEL_GRACE: Duration = Duration::from_secs(2);

/// Two bounded pools of solve slots: one for heavy solves and a light
/// lane for the operations whose work is small by their caps (URDF import,
/// forward kinematics, static checks, F/T ZMP, drive curves, the
/// parallelogram's configuration and forward kinematics), so that heavy
/// solves cannot starve them; and the memory budgets of solves and of
/// replies in flight.
#[derive(Clone)]
pub struct Solver {
    permits: Arc<Semaphore>,
    light: Arc<Semaphore>,
    budget: ReplyBudget,
    memory: SolveBudget,
    timeout: Duration,
    live: Arc<Live>,
}

/// The tokens of every request waiting for a slot or solving.
#[derive(Default)]
struct Live {
    next: AtomicU64,
    tokens: Mutex<HashMap<u64, Cancel>>,
    shutting_down: AtomicBool,
}

impl Live {
    fn register(self: &Arc<Live>) -> Registration {
        let id = self.next.fetch_add(1, Ordering::Relaxed);
        let cancel = Cancel::new();
        if self.shutting_down.load(Ordering::Relaxed) {
            cancel.cancel();
        }
        self.tokens.lock().unwrap_or_else(PoisonError::into_inner).insert(id, cancel.clone());
        Registration { live: self.clone(), id, cancel }
    }
}

/// A registered token; unregistered when dropped (when the request is done
/// with it: its solve has returned, or it never got a slot).
struct Registration {
    live: Arc<Live>,
    id: u64,
    cancel: Cancel,
}

impl Drop for Registration {
    fn drop(&mut self) {
        self.live.tokens.lock().unwrap_or_else(PoisonError::into_inner).remove(&self.id);
    }
}

/// Cancels its token if dropped armed: the request future was dropped (the
/// client went away) while its solve still ran.
struct CancelOnDrop(Option<Cancel>);

impl Drop for CancelOnDrop {
    fn drop(&mut self) {
        if let Some(c) = self.0.take() {
            c.cancel();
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

impl Solver {
    /// `slots` concurrent solves in each lane, each allowed `timeout` from
    /// arrival (queueing included); `solve_memory` bytes for the solves in
    /// flight and `reply_budget` bytes for replies in flight.
    pub fn new(slots: usize, timeout: Duration, solve_memory: usize, reply_budget: usize) -> Solver {
        Solver {
            permits: Arc::new(Semaphore::new(slots.max(1))),
            light: Arc::new(Semaphore::new(slots.max(1))),
            budget: ReplyBudget::new(reply_budget),
            memory: SolveBudget::new(solve_memory),
            timeout,
            live: Arc::default(),
        }
    }

    /// Runs `solve` on a blocking thread once a slot is free, with a
    /// [`Ctx`] of a wall clock, the request's token and its share of the
    /// solve memory budget (waited for in the slot). A request that
    /// cannot get a slot in time gets 503 `overloaded`; one whose solve runs
    /// past the deadline has its token set, and gets 503 `solve_timeout`
    /// once the solve has returned (within about 50 ms) and freed its slot.
    ///
    /// A reply then waits, in its slot, for its share of the reply budget
    /// (503 `overloaded` if it does not free up by the deadline).
    pub async fn run(&self, lane: Lane, solve: impl FnOnce(&Ctx) -> Reply + Send + 'static) -> Response {
        let deadline = Instant::now() + self.timeout;
        let secs = self.timeout.as_secs_f64();
        let registration = self.live.register();
        let pool = match lane {
            Lane::Heavy => &self.permits,
            Lane::Light | Lane::Inline => &self.light,
        };
        let Ok(Ok(permit)) = timeout_at(deadline, pool.clone().acquire_owned()).await else {
            return retry_later(Problem::new(
                ProblemKind::Overloaded,
                format!("every solver slot stayed busy for {secs} s"),
            ));
        };
        let cancel = registration.cancel.clone();
        if cancel.is_cancelled() {
            return retry_later(self.stopped(secs));
        }
        let mut guard = CancelOnDrop(Some(cancel.clone()));
        let share = self.memory.share();
        let mut task = tokio::task::spawn_blocking(move || {
            let registration = registration;
            let clock = WallClock(std::time::Instant::now());
            let reply = solve(&Ctx::new(&clock, &registration.cancel).with_memory(&share));
            drop(share);
            (reply, permit)
        });
        let response = match timeout_at(deadline, &mut task).await {
            Ok(Ok((reply, _))) if is_cancelled(&reply) => retry_later(self.stopped(secs)),
            Ok(Ok((reply, slot))) => self.respond(reply, slot, deadline).await,
            Ok(Err(_)) => bug(),
            Err(_) => {
                let late = Instant::now();
                cancel.cancel();
                // Even a solve that finished before it saw the token is past
                // the limit: the answer is the 503 either way.
                match timeout(CANCEL_GRACE, &mut task).await {
                    Ok(Ok(_)) => {
                        tracing::debug!(
                            "solve stopped {:.1} ms after its deadline",
                            late.elapsed().as_secs_f64() * 1e3
                        );
                        retry_later(self.timed_out(secs))
                    }
                    Ok(Err(_)) => bug(),
                    Err(_) => {
                        tracing::warn!(
                            "a cancelled solve did not return within {} s; it keeps its slot until it does",
                            CANCEL_GRACE.as_secs_f64()
                        );
                        retry_later(self.timed_out(secs))
                    }
                }
            }
        };
        guard.0 = None;
        response
    }

    /// `reply` once the reply budget has room for it (the solve slot
    /// `_slot` is held until then), or 503 `overloaded` at `deadline`.
    async fn respond(&self, reply: Reply, _slot: OwnedSemaphorePermit, deadline: Instant) -> Response {
        if reply.is_problem() {
            return reply_response(reply);
        }
        let (status, content_type) = (reply.status, reply.content_type);
        match self.budget.admit(reply.body, deadline).await {
            Some(body) => {
                let status = StatusCode::from_u16(status).unwrap_or(StatusCode::OK);
                (status, [(header::CONTENT_TYPE, content_type)], body).into_response()
            }
            None => retry_later(Problem::new(
                ProblemKind::Overloaded,
                "the server's memory for replies is taken by replies still being sent; retry shortly",
            )),
        }
    }

    /// Sets the token of every request waiting for a slot or solving (and
    /// of every later one): each stops at its next poll and answers 503.
    /// For the server's shutdown, after its grace period.
    pub fn cancel_all(&self) {
        self.live.shutting_down.store(true, Ordering::Relaxed);
        for cancel in self.live.tokens.lock().unwrap_or_else(PoisonError::into_inner).values() {
            cancel.cancel();
        }
    }

    /// Tokens registered now (requests queued or solving).
    #[cfg(test)]
    fn live(&self) -> usize {
        self.live.tokens.lock().unwrap_or_else(PoisonError::into_inner).len()
    }

    fn timed_out(&self, secs: f64) -> Problem {
        Problem::new(
            ProblemKind::SolveTimeout,
            format!("the solve did not finish within the server's limit of {secs} s; make the request smaller"),
        )
    }

    /// The problem for a solve stopped before its deadline: the shutdown.
    fn stopped(&self, secs: f64) -> Problem {
        if self.live.shutting_down.load(Ordering::Relaxed) {
            Problem::new(ProblemKind::SolveTimeout, "the server is shutting down; the solve was stopped")
        } else {
            self.timed_out(secs)
        }
    }
}

/// Whether core stopped the solve on its token (503 `solve_timeout`).
fn is_cancelled(reply: &Reply) -> bool {
    reply.status == 503 && reply.body.contains("\"code\":\"solve_timeout\"")
}

fn bug() -> Response {
    problem_response(Problem::new(ProblemKind::Internal, "the solver hit a bug; please report it"))
}

fn retry_later(problem: Problem) -> Response {
    let mut r = problem_response(problem);
    r.headers_mut().insert(header::RETRY_AFTER, HeaderValue::from_static("1"));
    r
}

#[cfg(test)]
mod tests {
    use super::*;
    use gaitlab_core::api::memory::{self, REPLY_BYTES_PER_VALUE, Work};
    use gaitlab_core::api::reply;

    /// A solve that spins until its token is set, as core's loops do.
    fn spin(ctx: &Ctx) -> Reply {
        while !ctx.cancel.is_cancelled() {
            std::thread::sleep(Duration::from_millis(1));
        }
        reply::<()>(Err(gaitlab_core::api::cancel::cancelled()))
    }

    #[tokio::test(flavor = "multi_thread", worker_threads = 2)]
    async fn the_deadline_cancels_the_solve_and_frees_its_slot_before_answering() {
        let solver = Solver::new(1, Duration::from_millis(100), 1 << 20, 1 << 20);
        let started = Instant::now();
        let r = solver.run(Lane::Heavy, spin).await;
        let took = started.elapsed();
        assert_eq!(r.status(), 503);
        assert_eq!(r.headers().get(header::RETRY_AFTER).map(|v| v.as_bytes()), Some(&b"1"[..]));
        assert!(took >= Duration::from_millis(100) && took < Duration::from_secs(1), "{took:?}");
        // The slot and the registration are free as the 503 leaves.
        assert_eq!(solver.permits.available_permits(), 1);
        assert_eq!(solver.live(), 0);
        let ok = solver.run(Lane::Heavy, |_| reply(Ok(1))).await;
        assert_eq!(ok.status(), 200);
    }

    /// Reply numbers whose estimate is `mb` MiB.
    fn values(mb: u64) -> usize {
        (((mb << 20) - memory::FIXED_BYTES) / REPLY_BYTES_PER_VALUE) as usize
    }

    /// A solve that reserves `mb` MiB through core's admission, then holds
    /// it for 100 ms, counting how many such solves hold memory at once.
    fn hold(mb: u64, inside: Arc<AtomicU64>, most: Arc<AtomicU64>) -> impl FnOnce(&Ctx) -> Reply + Send + 'static {
        move |ctx| {
            let admitted = memory::admit(ctx, values(mb), 0, Work::Series, "/x", "give fewer");
            if admitted.is_ok() {
                most.fetch_max(inside.fetch_add(1, Ordering::SeqCst) + 1, Ordering::SeqCst);
                std::thread::sleep(Duration::from_millis(100));
                inside.fetch_sub(1, Ordering::SeqCst);
            }
            reply(admitted.map(|()| 1))
        }
    }

    #[tokio::test(flavor = "multi_thread", worker_threads = 2)]
    async fn solves_wait_for_their_memory_and_one_over_the_budget_is_a_422() {
        // Two slots, 10 MiB: two 6 MiB solves cannot hold memory together.
        let solver = Solver::new(2, Duration::from_secs(5), 10 << 20, 1 << 20);
        let (inside, most) = (Arc::new(AtomicU64::new(0)), Arc::new(AtomicU64::new(0)));
        let runs: Vec<_> = (0..2)
            .map(|_| {
                let (s, i, m) = (solver.clone(), inside.clone(), most.clone());
                tokio::spawn(async move { s.run(Lane::Heavy, hold(6, i, m)).await })
            })
            .collect();
        for r in runs {
            assert_eq!(r.await.expect("joins").status(), 200);
        }
        assert_eq!(most.load(Ordering::SeqCst), 1);
        // Two 4 MiB solves fit together.
        most.store(0, Ordering::SeqCst);
        let (a, b) = (solver.clone(), solver.clone());
        let (i, m) = (inside.clone(), most.clone());
        let first = tokio::spawn(async move { a.run(Lane::Heavy, hold(4, i, m)).await });
        let second = b.run(Lane::Heavy, hold(4, inside.clone(), most.clone())).await;
        assert_eq!((first.await.expect("joins").status().as_u16(), second.status().as_u16()), (200, 200));
        assert_eq!(most.load(Ordering::SeqCst), 2);
        // 11 MiB never fits: 422 at the field, nothing held after.
        let over = solver.run(Lane::Heavy, hold(11, inside.clone(), most.clone())).await;
        assert_eq!(over.status(), 422);
        assert_eq!(solver.memory.free_kib(), 10 * 1024);
    }

    #[tokio::test(flavor = "multi_thread", worker_threads = 2)]
    async fn a_solve_waiting_for_memory_past_its_deadline_gets_503_and_holds_nothing() {
        let solver = Solver::new(2, Duration::from_millis(300), 10 << 20, 1 << 20);
        // The first holds 8 MiB until released; the second needs 8 MiB and
        // waits for them past its deadline.
        let release = Arc::new(AtomicBool::new(false));
        let (s, r) = (solver.clone(), release.clone());
        let hog = tokio::spawn(async move {
            s.run(Lane::Heavy, move |ctx| {
                let admitted = memory::admit(ctx, values(8), 0, Work::Series, "/x", "");
                while !r.load(Ordering::SeqCst) {
                    std::thread::sleep(Duration::from_millis(1));
                }
                reply(admitted.map(|()| 1))
            })
            .await
        });
        while solver.memory.free_kib() > 2 * 1024 {
            tokio::time::sleep(Duration::from_millis(1)).await;
        }
        let started = Instant::now();
        let (inside, most) = (Arc::new(AtomicU64::new(0)), Arc::new(AtomicU64::new(0)));
        let late = solver.run(Lane::Heavy, hold(8, inside, most.clone())).await;
        let took = started.elapsed();
        assert_eq!(late.status(), 503);
        assert!(took >= Duration::from_millis(300) && took < Duration::from_millis(400), "{took:?}");
        assert_eq!(most.load(Ordering::SeqCst), 0, "it never held its memory");
        release.store(true, Ordering::SeqCst);
        assert_eq!(hog.await.expect("joins").status(), 503);
        assert_eq!(solver.memory.free_kib(), 10 * 1024);
    }

    #[tokio::test(flavor = "multi_thread", worker_threads = 2)]
    async fn cancel_all_stops_running_and_queued_solves() {
        let solver = Solver::new(1, Duration::from_secs(60), 1 << 20, 1 << 20);
        let (a, b) = (solver.clone(), solver.clone());
        let running = tokio::spawn(async move { a.run(Lane::Heavy, spin).await });
        let queued = tokio::spawn(async move { b.run(Lane::Heavy, spin).await });
        while solver.live() < 2 {
            tokio::time::sleep(Duration::from_millis(1)).await;
        }
        let started = Instant::now();
        solver.cancel_all();
        for r in [running.await.expect("joins"), queued.await.expect("joins")] {
            assert_eq!(r.status(), 503);
        }
        assert!(started.elapsed() < Duration::from_secs(1), "{:?}", started.elapsed());
        assert_eq!((solver.live(), solver.permits.available_permits()), (0, 1));
        // Later requests are stopped too.
        assert_eq!(solver.run(Lane::Heavy, spin).await.status(), 503);
    }
}
