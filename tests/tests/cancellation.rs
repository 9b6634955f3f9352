//! A solve past the server's deadline is stopped, not abandoned: its 503
//! `solve_timeout` (with `Retry-After`) comes once the solve has returned,
//! so the slot is free for the next request at once. Before cancellation,
//! the solve below held the only slot for minutes after its 503.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use gaitlab_server::Config;
use gaitlab_tests::TestServer;
use serde_json::json;
use std::time::{Duration, Instant};

#[test]
fn a_timed_out_solve_frees_its_slot_before_the_503_goes_out() {
    let timeout = Duration::from_millis(300);
    let server = TestServer::start(Config { solve_timeout: timeout, max_concurrent_solves: 1, ..Config::default() });
    // CCGD at a 1 µm step, targets 7.4 cm apart: ~97,000 iterations each,
    // within the work cap (155 × 100,001 × 29 ≤ 450 M); 18 s in a release
    // build, minutes in this debug one.
    let com: Vec<[f64; 3]> = (0..155).map(|k| [0.03, if k % 2 == 0 { 0.037 } else { -0.037 }, 0.7]).collect();
    let long = json!({"robot": {"preset": "forrest"}, "ik": {"method": "ccgd", "step_m": 1e-6, "max_iterations": 100_000},
                      "left_sole": {"xyz_m": [0.0, 0.12, 0.0]}, "right_sole": {"xyz_m": [0.0, -0.12, 0.0]}, "com_m": com});
    let post = |path: &str, body: &serde_json::Value| {
        server.send_with_headers("POST", path, Some("application/json"), serde_json::to_vec(body).unwrap())
    };
    let sent = Instant::now();
    let (status, headers, body) = post("/v1/kinematics/com-ik", &long);
    let late = sent.elapsed().saturating_sub(timeout);
    println!("the 503 arrived {:.1} ms after the {} ms deadline", late.as_secs_f64() * 1e3, timeout.as_millis());
    assert_eq!(status, 503, "{body}");
    let problem: serde_json::Value = serde_json::from_str(&body).unwrap();
    assert_eq!(problem["code"], "solve_timeout", "{body}");
    let header = |name: &str| headers.iter().find(|(k, _)| k == name).map(|(_, v)| v.as_str());
    assert_eq!(header("retry-after"), Some("1"));
    assert!(late < Duration::from_secs(1), "the 503 came {late:?} after the deadline");

    // The only slot is free: a cheap request is served at once (it would
    // have queued behind the abandoned solve until its own 503 overloaded).
    let cheap = json!({"robot": {"preset": "forrest"}, "joint_positions": {"l_knee": 0.3}});
    let started = Instant::now();
    let (status, _, body) = post("/v1/kinematics/forward", &cheap);
    let took = started.elapsed();
    println!("the next request was answered in {:.1} ms", took.as_secs_f64() * 1e3);
    assert_eq!(status, 200, "{body}");
    assert!(took < Duration::from_secs(2), "{took:?}");
}
