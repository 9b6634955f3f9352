//! Admission of solves by their estimated memory.
//!
//! A solve's peak heap grows with the samples it computes and the numbers
//! its reply holds, both known from the parsed request before anything is
//! solved. Every operation whose size grows with the request computes that
//! estimate ([`solve_bytes`]) where it checks its output cap, and asks the
//! caller's [`SolveMemory`] for it through [`admit`] before solving. The
//! server backs [`SolveMemory`] with a byte budget shared by every solve in
//! flight (`--solve-memory-mb`): a solve waits there until its share is
//! free, so the memory of solves in flight stays within the budget whatever
//! the number of solve slots. The WASM bundle, tests and benches pass
//! [`Unlimited`] (through [`super::Ctx::detached`]).
//!
//! The estimate is
//!
//! `bytes = REPLY_BYTES_PER_VALUE · values + work_bytes_per_sample(work) · samples + FIXED_BYTES`
//!
//! with the constants measured as peak heap (dhat) of the operations on the
//! presets: see `core/tests/solve_memory.rs`, which checks that the
//! estimate bounds the measured peak of each operation, and is within a
//! factor of 3 of it, at a small and a large size.

use super::cancel::{Cancel, cancelled};
use super::problem::Problem;

/// Heap per number of the reply: the value in its series (8 bytes) and
/// its JSON text, at most 24 bytes with its separator (a full-precision
/// negative number with an exponent), which the reply string's growth by
/// doubling may hold twice over for a moment: 8 + 2 × 24.
pub const REPLY_BYTES_PER_VALUE: u64 = 56;

/// Heap every solve takes whatever its size: the model, the request, the
/// scratch of one sample.
pub const FIXED_BYTES: u64 = 1 << 20;

/// What a solve computes at each sample besides its reply's numbers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Work {
    /// Only the reply's numbers (a series given by the request).
    Series,
    /// A gait plan's samples: CoM, ZMP, capture point, feet, phases.
    Plan,
    /// A plan and its joint trajectory by CoM IK, on a model of `nq`
    /// joints.
    Joints {
        /// Joints of the model.
        nq: usize,
    },
    /// A joint trajectory (planned or given) and the multibody dynamics on
    /// it (inverse dynamics, contact wrenches, actuator loads), on a model
    /// of `nq` joints.
    Dynamics {
        /// Joints of the model.
        nq: usize,
    },
    /// A plan by the ZMP-constrained QP: Clarabel's KKT system and its
    /// factorisation grow with the samples.
    ZmpQp,
}

/// Heap per sample of `work` beyond the reply's numbers \[bytes\]: the
/// plan's intermediate series; q, q̇ and q̈ (3 × 8 bytes per joint) and the
/// per-joint scratch of the IK and the dynamics kept per sample; the QP's
/// constraint rows, KKT matrix and factor (about 10 kB per sample
/// measured at 880 to 2,290 samples).
pub fn work_bytes_per_sample(work: Work) -> u64 {
    match work {
        Work::Series => 0,
        Work::Plan => 100,
        Work::Joints { nq } => 400 + 48 * nq as u64,
        Work::Dynamics { nq } => 400 + 64 * nq as u64,
        Work::ZmpQp => 13_000,
    }
}

/// The estimated peak heap of a solve of `samples` samples of `work` whose
/// reply holds `values` numbers \[bytes\].
pub fn solve_bytes(values: usize, samples: usize, work: Work) -> u64 {
    (values as u64)
        .saturating_mul(REPLY_BYTES_PER_VALUE)
        .saturating_add((samples as u64).saturating_mul(work_bytes_per_sample(work)))
        .saturating_add(FIXED_BYTES)
}

/// Why a reservation was refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Refused {
    /// More than the whole budget: it can never be admitted. Carries the
    /// budget \[bytes\].
    OverBudget(u64),
    /// The budget did not free up before the request's token was set (its
    /// deadline, the server's shutdown).
    Cancelled,
}

/// Where a solve's memory comes from: the caller's budget.
pub trait SolveMemory {
    /// Holds `bytes` of the budget for the rest of the request, waiting
    /// until they are free or `cancel` is set. A second call adds to what
    /// the request holds.
    fn reserve(&self, bytes: u64, cancel: &Cancel) -> Result<(), Refused>;
}

/// No budget: every reservation succeeds at once.
#[derive(Debug, Clone, Copy, Default)]
pub struct Unlimited;

impl SolveMemory for Unlimited {
    fn reserve(&self, _: u64, _: &Cancel) -> Result<(), Refused> {
        Ok(())
    }
}

/// Reserves [`solve_bytes`]`(values, samples, work)` from `ctx`'s memory.
/// A solve that can never fit gets a 422 at `at`, the field that sets its
/// size, with `how` to shrink it; one whose share does not free up before
/// its deadline gets 503 `solve_timeout`.
pub fn admit(ctx: &super::Ctx, values: usize, samples: usize, work: Work, at: &str, how: &str) -> Result<(), Problem> {
    let bytes = solve_bytes(values, samples, work);
    match ctx.memory.reserve(bytes, ctx.cancel) {
        Ok(()) => Ok(()),
        Err(Refused::Cancelled) => Err(cancelled()),
        Err(Refused::OverBudget(budget)) => Err(Problem::invalid(
            at,
            format!(
                "the solve would need about {} MB of memory, over this server's budget of {} MB for solves; {how}",
                bytes.div_ceil(1 << 20),
                budget >> 20
            ),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Budget(u64);
    impl SolveMemory for Budget {
        fn reserve(&self, bytes: u64, cancel: &Cancel) -> Result<(), Refused> {
            if bytes > self.0 {
                Err(Refused::OverBudget(self.0))
            } else if cancel.is_cancelled() {
                Err(Refused::Cancelled)
            } else {
                Ok(())
            }
        }
    }

    #[test]
    fn a_solve_over_the_budget_is_a_422_at_its_size_field() {
        let budget = Budget(64 << 20);
        let cancel = Cancel::new();
        let ctx = super::super::Ctx { memory: &budget, ..super::super::Ctx::new(&super::super::NoClock, &cancel) };
        // 1.2 M numbers of a plan: 67.2 MB + 100 B × 40,000 + 1 MiB ≈ 69 MiB.
        let p = admit(&ctx, 1_200_000, 40_000, Work::Plan, "/dt_s", "plan fewer steps").unwrap_err();
        assert_eq!((p.status, p.errors[0].pointer.as_str()), (422, "/dt_s"));
        assert!(p.detail.contains("about 69 MB") && p.detail.contains("budget of 64 MB"), "{}", p.detail);
        admit(&ctx, 100_000, 40_000, Work::Plan, "/dt_s", "").unwrap();
        cancel.cancel();
        let p = admit(&ctx, 100_000, 40_000, Work::Plan, "/dt_s", "").unwrap_err();
        assert_eq!(p.status, 503);
    }
}
