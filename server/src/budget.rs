//! The server-wide memory budgets: for solves in flight ([`SolveBudget`]),
//! and for replies in flight ([`ReplyBudget`]).
//!
//! A solve reserves its estimated peak memory (`core::api::memory`, from
//! the parsed request, before anything is solved) from the solve budget,
//! waiting in its slot, first come first served, until its share is free;
//! it holds the share until it returns. So the memory of solves in flight
//! is bounded by the budget, not by the number of slots (one 58,400-sample
//! ZMP QP peaked at 620 MB before its cap). A solve whose estimate exceeds
//! the whole budget gets 422 at the field that sets its size; one whose
//! share does not free up by its deadline gets 503.
//!
//! Replies (32 clients that never read a 69 MB answer held 2.4 GB before
//! the reply budget):
//! A solve's reply is admitted only when its body fits in what remains of
//! the budget; it holds that share until the body is dropped — written to
//! the socket, or abandoned with its connection when the write stalls past
//! the write timeout. The body is handed to hyper in 64 KiB slices, so the
//! remaining bytes stay accounted for while the client reads. A reply that
//! cannot be admitted before its request's deadline gets 503 `overloaded`
//! (the solve slot is held while waiting, so waiting replies are bounded
//! by the slots). Each reply is at most the core's output cap, far below
//! the budget, so one reply always fits in an empty budget.

use axum::body::{Body, Bytes};
use gaitlab_core::api::{Cancel, Refused, SolveMemory};
use http_body::{Frame, SizeHint};
use std::convert::Infallible;
use std::pin::Pin;
use std::sync::{Arc, Mutex, PoisonError};
use std::task::{Context, Poll};
use std::time::Duration;
use tokio::sync::{OwnedSemaphorePermit, Semaphore};
use tokio::time::Instant;

/// Slice of a reply handed to hyper at a time \[bytes\].
const SLICE_BYTES: usize = 64 * 1024;

/// How often a solve waiting for its memory looks at its cancel token.
const CANCEL_POLL: Duration = Duration::from_millis(5);

/// The budget for solves in flight, in KiB permits.
#[derive(Clone)]
pub struct SolveBudget {
    kib: Arc<Semaphore>,
    total_kib: u32,
}

impl SolveBudget {
    /// A budget of `bytes` for the solves in flight.
    pub fn new(bytes: usize) -> SolveBudget {
        let total_kib = kib_of(bytes);
        SolveBudget { kib: Arc::new(Semaphore::new(total_kib as usize)), total_kib }
    }

    /// A request's account: what its solve reserves, held until dropped.
    pub fn share(&self) -> SolveShare {
        SolveShare { budget: self.clone(), held: Mutex::default() }
    }

    /// KiB free now.
    #[cfg(test)]
    pub fn free_kib(&self) -> usize {
        self.kib.available_permits()
    }
}

/// One request's reservations from the [`SolveBudget`]; released when
/// dropped (when its solve has returned).
pub struct SolveShare {
    budget: SolveBudget,
    held: Mutex<Vec<OwnedSemaphorePermit>>,
}

impl SolveMemory for SolveShare {
    /// Waits for `bytes` of the budget, in arrival order, looking at
    /// `cancel` every 5 ms. Called on the solve's blocking thread (within
    /// the server's Tokio runtime).
    fn reserve(&self, bytes: u64, cancel: &Cancel) -> Result<(), Refused> {
        let kib = u32::try_from(bytes.div_ceil(1024)).unwrap_or(u32::MAX);
        if kib > self.budget.total_kib {
            return Err(Refused::OverBudget(u64::from(self.budget.total_kib) * 1024));
        }
        let acquire = self.budget.kib.clone().acquire_many_owned(kib.max(1));
        let permit = tokio::runtime::Handle::current().block_on(async {
            tokio::pin!(acquire);
            loop {
                tokio::select! {
                    permit = &mut acquire => return permit.map_err(|_| Refused::Cancelled),
                    () = tokio::time::sleep(CANCEL_POLL) => if cancel.is_cancelled() { return Err(Refused::Cancelled) },
                }
            }
        })?;
        self.held.lock().unwrap_or_else(PoisonError::into_inner).push(permit);
        Ok(())
    }
}

fn kib_of(bytes: usize) -> u32 {
    u32::try_from((bytes / 1024).max(1)).unwrap_or(u32::MAX >> 4)
}

/// The budget for replies in flight, in KiB permits.
#[derive(Clone)]
pub struct ReplyBudget {
    kib: Arc<Semaphore>,
    total_kib: u32,
}

impl ReplyBudget {
    /// A budget of `bytes` for reply bodies in flight.
    pub fn new(bytes: usize) -> ReplyBudget {
        let total_kib = kib_of(bytes);
        ReplyBudget { kib: Arc::new(Semaphore::new(total_kib as usize)), total_kib }
    }

    /// `body` as a response body that holds its share of the budget until
    /// dropped, once that share is free; `None` when it is not free by
    /// `deadline`.
    pub async fn admit(&self, body: String, deadline: Instant) -> Option<Body> {
        let kib = u32::try_from(body.len().div_ceil(1024)).unwrap_or(u32::MAX).clamp(1, self.total_kib);
        let permit = tokio::time::timeout_at(deadline, self.kib.clone().acquire_many_owned(kib)).await.ok()?.ok()?;
        Some(Body::new(Budgeted { rest: Bytes::from(body), _permit: permit }))
    }
}

/// A reply body that keeps its budget share until it is dropped.
struct Budgeted {
    rest: Bytes,
    _permit: OwnedSemaphorePermit,
}

impl http_body::Body for Budgeted {
    type Data = Bytes;
    type Error = Infallible;

    fn poll_frame(mut self: Pin<&mut Self>, _: &mut Context<'_>) -> Poll<Option<Result<Frame<Bytes>, Infallible>>> {
        if self.rest.is_empty() {
            return Poll::Ready(None);
        }
        let n = self.rest.len().min(SLICE_BYTES);
        Poll::Ready(Some(Ok(Frame::data(self.rest.split_to(n)))))
    }

    fn is_end_stream(&self) -> bool {
        self.rest.is_empty()
    }

    fn size_hint(&self) -> SizeHint {
        SizeHint::with_exact(self.rest.len() as u64)
    }
}

#[cfg(test)]
mod tests {
    use super::ReplyBudget;
    use http_body_util::BodyExt;
    use std::time::Duration;
    use tokio::time::Instant;

    #[tokio::test]
    async fn a_reply_holds_its_share_until_dropped() {
        let budget = ReplyBudget::new(100 * 1024);
        let soon = || Instant::now() + Duration::from_millis(50);
        let a = budget.admit("x".repeat(60 * 1024), soon()).await.expect("fits");
        // 60 KiB held: another 60 KiB does not fit, 40 KiB does.
        assert!(budget.admit("y".repeat(60 * 1024), soon()).await.is_none());
        let b = budget.admit("z".repeat(40 * 1024), soon()).await.expect("fits");
        drop(b);
        // Read whole, the body is the same bytes, and its share is free again.
        let bytes = a.collect().await.expect("infallible").to_bytes();
        assert_eq!(bytes.len(), 60 * 1024);
        assert!(bytes.iter().all(|&c| c == b'x'));
        assert!(budget.admit("w".repeat(100 * 1024), soon()).await.is_some());
    }
}
