//! The calculator pages in a real browser: Debian's chromium, driven by
//! playwright-core from `tests/browser/*.mjs`, loads each page from a
//! running server and uses it like a person would, with no console errors
//! and no request to any other host. Screenshots land in `target/browser/`.
//!
//! - Robot page: pick `forrest`, move the knee slider, see the CoM readout
//!   and the stick figure change.
//! - Gait page: run the Şanlıtürk & Kocabaş 2024 preset, compare a second generator, see
//!   the plots and diagnostics, restore the inputs from the permalink.
//! - Stability page: check a plan's ZMP, capture point and multibody ZMP,
//!   load F/T CSVs (and see a bad one rejected), tip a pose over on the
//!   slope slider, push the robot and find the largest push.
//! - Actuators page: size FORREST's Zhu & Thomas 2023 walk on its Table 2 drives (the
//!   knee fails its speed check), swap the knees' actuators until it
//!   passes, flip to kg·cm, mark the knee drive's lever-arm peak, export the
//!   CSV and restore the sizing from its permalink.
//! - Parallelogram page: tilt Virgala et al. 2022's biped to 8° (α follows, the
//!   two-pass CoG miss under 0.1 mm), see an infeasible x_P named, run and
//!   animate the static gait (plots, a positive margin, four actuators
//!   sized), turn on the pad (a peak torque), restore from the permalink.

use gaitlab_server::Config;
use gaitlab_tests::{TestServer, repo_root};
use serde_json::Value;
use std::process::Command;

/// Runs `tests/browser/<script>` against a fresh server; returns its report.
fn run_page_test(script: &str, screenshot: &str) -> Value {
    let root = repo_root();
    let dist = root.join("web/dist");
    assert!(dist.join("index.html").is_file(), "web/dist is not built: run `./dev.sh test`");
    assert!(
        root.join("tests/browser/node_modules/playwright-core").is_dir(),
        "playwright-core is not installed: run `./dev.sh test`"
    );
    assert!(std::path::Path::new("/usr/bin/chromium").is_file(), "Debian's chromium is missing: run `./dev.sh test`");
    let server = TestServer::start(Config { web_dir: Some(dist), ..Config::default() });
    let screenshot = root.join("target/browser").join(screenshot);
    let out = Command::new("node")
        .arg(root.join("tests/browser").join(script))
        .arg(&server.base)
        .arg(&screenshot)
        .output()
        .expect("node runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{script} failed:\n{stdout}\n{stderr}");
    let report: Value =
        serde_json::from_str(stdout.lines().last().unwrap_or_default()).expect("the script prints a JSON report");
    assert_eq!(report["ok"], true, "{report}");
    assert_eq!(report["foreignRequests"].as_array().map(Vec::len), Some(0), "{report}");
    assert_eq!(report["consoleErrors"].as_array().map(Vec::len), Some(0), "{report}");
    assert!(screenshot.is_file(), "no screenshot at {}", screenshot.display());
    report
}

#[test]
fn robot_page_moves_the_com_when_the_knee_bends() {
    let report = run_page_test("robot-page.mjs", "robot-page.png");
    assert_ne!(report["comBefore"], report["comAfter"], "{report}");
}

#[test]
fn gait_page_plans_compares_and_restores_from_its_permalink() {
    let report = run_page_test("gait-page.mjs", "gait-page.png");
    assert!(report["plans"].as_u64().is_some_and(|n| n > 0), "{report}");
}

#[test]
fn stability_page_checks_a_plan_reads_sensors_tilts_and_pushes() {
    let report = run_page_test("stability-page.mjs", "stability-page.png");
    assert!(report.to_string().contains("recovered") && report.to_string().contains("fell"), "{report}");
}

#[test]
fn actuators_page_sizes_the_forrest_walk_and_fixes_its_knees() {
    let report = run_page_test("actuators-page.mjs", "actuators-page.png");
    assert_eq!(report["joints"], 12, "{report}");
    assert_eq!(report["knee"]["verdict"], "fail", "{report}");
    assert_eq!(report["switched"]["overall"], "pass", "{report}");
    assert!(report["knee_drive"]["peakDeg"].as_f64().is_some_and(|d| (d + 60.45).abs() < 0.05), "{report}");
}

#[test]
fn parallelogram_page_solves_configurations_walks_and_turns() {
    let report = run_page_test("parallelogram-page.mjs", "parallelogram-page.png");
    assert!(report["configuration"]["pass2M"].as_f64().is_some_and(|m| m.abs() < 1e-4), "{report}");
    assert!(report["infeasible"].as_str().is_some_and(|s| s.contains("x_P")), "{report}");
    assert!(report["gait"]["minMarginM"].as_f64().is_some_and(|m| m > 0.0), "{report}");
    assert_eq!(report["gait"]["sizing"].as_array().map(Vec::len), Some(4), "{report}");
    assert!(report["turn"]["peakTorqueNm"].as_f64().is_some_and(|t| t > 0.0), "{report}");
}
