//! Cooperative cancellation of long solves.
//!
//! Core reads no clock (ARCHITECTURE.md), so it cannot time itself out: the
//! caller owns the deadline. The server gives every request a [`Cancel`]
//! and sets it when the request's deadline passes or the server shuts down;
//! core's long loops poll it — once per sample, per solver iteration, per
//! bisection step — and stop with [`Cancelled`], which the API layer
//! answers with 503 `solve_timeout`. A poll is one relaxed atomic load, so
//! a token that is never set changes nothing: the results are
//! bit-identical to a run without one.
//!
//! Every solve stops within about 50 ms of the flag being set for any
//! request the API's caps (`api/limits.rs`) allow; that module lists the
//! measured worst cases.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// Cooperative stop signal for long solves: the caller (the server's
/// deadline timer, its shutdown) sets it; core's long loops poll it.
///
/// Clones share the flag: cancel one and every clone reads cancelled.
#[derive(Debug, Clone, Default)]
pub struct Cancel(Arc<AtomicBool>);

impl Cancel {
    /// A token that is not set.
    pub fn new() -> Cancel {
        Cancel::default()
    }

    /// Sets the flag: solves polling this token (or a clone) stop at their
    /// next poll. Cancelling [`Cancel::never`] does nothing.
    pub fn cancel(&self) {
        if !Arc::ptr_eq(&self.0, &Cancel::never().0) {
            self.0.store(true, Ordering::Relaxed);
        }
    }

    /// Whether the flag is set (a relaxed load: the flag carries no data, so
    /// no ordering with other memory is needed, and a poll costs next to
    /// nothing).
    pub fn is_cancelled(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }

    /// `Err(Cancelled)` once the flag is set: `cancel.check()?` in a loop.
    pub fn check(&self) -> Result<(), Cancelled> {
        if self.is_cancelled() { Err(Cancelled) } else { Ok(()) }
    }

    /// The one process-wide token that is never set (its [`Cancel::cancel`]
    /// is a no-op), for callers without a deadline: tests, benches, golden
    /// cases (the API's `Ctx::detached`).
    pub fn never() -> &'static Cancel {
        static NEVER: std::sync::OnceLock<Cancel> = std::sync::OnceLock::new();
        NEVER.get_or_init(Cancel::new)
    }
}

/// A solve stopped because its [`Cancel`] was set.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Cancelled;

impl std::fmt::Display for Cancelled {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("the solve was cancelled")
    }
}

impl std::error::Error for Cancelled {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clones_share_the_flag_and_never_stays_unset() {
        let a = Cancel::new();
        let b = a.clone();
        assert!(!b.is_cancelled() && b.check().is_ok());
        a.cancel();
        assert!(b.is_cancelled() && b.check() == Err(Cancelled));
        assert!(!Cancel::new().is_cancelled(), "a new token is a new flag");
        Cancel::never().cancel();
        Cancel::never().clone().cancel();
        assert!(!Cancel::never().is_cancelled());
    }
}
