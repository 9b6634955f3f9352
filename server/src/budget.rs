//! The server-wide memory budget for replies in flight (issue 10's unread
//! replies: 32 clients that never read a 69 MB answer held 2.4 GB).
//!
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
use http_body::{Frame, SizeHint};
use std::convert::Infallible;
use std::pin::Pin;
use std::sync::Arc;
use std::task::{Context, Poll};
use tokio::sync::{OwnedSemaphorePermit, Semaphore};
use tokio::time::Instant;

/// Slice of a reply handed to hyper at a time \[bytes\].
const SLICE_BYTES: usize = 64 * 1024;

/// The budget, in KiB permits.
#[derive(Clone)]
pub struct ReplyBudget {
    kib: Arc<Semaphore>,
    total_kib: u32,
}

impl ReplyBudget {
    /// A budget of `bytes` for reply bodies in flight.
    pub fn new(bytes: usize) -> ReplyBudget {
        let total_kib = u32::try_from((bytes / 1024).max(1)).unwrap_or(u32::MAX >> 4);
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
