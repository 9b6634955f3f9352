//! Preview control's per-sample loop allocates nothing once the output
//! buffers are sized: a second `generate_to` over 5,000 samples makes no
//! heap block. (dhat's testing mode needs a process of its own, and it
//! runs without the test harness, whose own thread could allocate inside
//! the counted window.)

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use gaitlab_core::api::Cancel;
use gaitlab_core::gait::cart_table::{CartState, CartTable, CartTrajectory};
use gaitlab_core::gait::preview_control::{PreviewGains, PreviewParams};

#[global_allocator]
static ALLOC: dhat::Alloc = dhat::Alloc;

fn a_second_preview_run_allocates_nothing() {
    let _profiler = dhat::Profiler::builder().testing().build();
    let cart = CartTable::new(0.005, 0.8, gaitlab_core::STANDARD_GRAVITY).unwrap();
    let gains = PreviewGains::new(&cart, &PreviewParams::default()).unwrap();
    // Footsteps every 1 s, 0.2 m forward, alternating ±0.1 m sideways.
    let zmp: Vec<[f64; 2]> =
        (0..5000).map(|k| [0.2 * (k / 200) as f64, if (k / 200) % 2 == 0 { 0.1 } else { -0.1 }]).collect();
    let mut out = CartTrajectory::default();
    let cancel = Cancel::new();
    gains.generate_to(&zmp, &CartState::at_rest(zmp[0]), &mut out, &cancel).unwrap();
    let before = dhat::HeapStats::get();
    gains.generate_to(&zmp, &CartState::at_rest(zmp[0]), &mut out, &cancel).unwrap();
    let after = dhat::HeapStats::get();
    dhat::assert_eq!(after.total_blocks, before.total_blocks);
    assert_eq!(out.len(), 5000);
}

/// Runs the check (`harness = false`) and reports it in the harness's
/// format, so `./dev.sh test` counts it.
fn main() {
    a_second_preview_run_allocates_nothing();
    println!(
        "test a_second_preview_run_allocates_nothing ... ok\n\ntest result: ok. 1 passed; 0 failed; 0 ignored; 0 measured; 0 filtered out"
    );
}
