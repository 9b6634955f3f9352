//! Clients generated from the committed spec work, unedited, against a
//! live server: a Python one by `openapi-python-client` (pinned in
//! `tests/generated-clients/python/requirements.txt`, in the venv
//! `target/openapi-python-client` that `./dev.sh test` makes) and a
//! TypeScript one by `openapi-typescript` + `openapi-fetch` (pinned in
//! `tests/generated-clients/typescript/package.json`, type-checked by
//! `tsc`). Each generates once per run, lists the robots, runs forward
//! kinematics and plans a gait through its client, and prints the numbers
//! it got, which must equal core's own answers to the same requests.

use gaitlab_server::Config;
use gaitlab_tests::{Call, TestServer, call_core, repo_root};
use serde_json::{Value, json};
use std::path::Path;
use std::process::Command;

/// The requests both smoke scripts make (`smoke.py`, `smoke.ts`).
fn expected() -> Value {
    let robots = call_core(&Call { op: "list_robots".into(), arg: Value::Null });
    let fk = call_core(&Call {
        op: "forward_kinematics".into(),
        arg: json!({"robot": {"preset": "forrest"}, "joint_positions": {"l_knee": 0.4}}),
    });
    let plan = call_core(&Call {
        op: "gait_plan".into(),
        arg: json!({
            "robot": {"preset": "itu-biped"},
            "walk": {"steps": 2, "step_length_m": 0.2, "step_width_m": 0.065, "single_support_s": 0.8, "double_support_s": 0.2},
            "com_height_m": 0.45,
            "generator": {"type": "extended_capture_point"}
        }),
    });
    for answer in [&robots, &fk, &plan] {
        assert_eq!(answer.status, 200, "{}", answer.body);
    }
    let forrest = robots.body["robots"]
        .as_array()
        .and_then(|r| r.iter().find(|r| r["id"] == "forrest"))
        .expect("a forrest preset")
        .clone();
    json!({
        "robots": robots.body["robots"].as_array().map(Vec::len),
        "forrest_total_mass_kg": forrest["total_mass_kg"],
        "fk_com_m": fk.body["com_m"],
        "plan_samples": plan.body["samples"],
        "plan_max_zmp_error_m": plan.body["diagnostics"]["max_zmp_error_m"],
    })
}

/// Runs a command, printing its output; panics with it unless it succeeds.
/// Returns its standard output.
fn run(what: &str, command: &mut Command) -> String {
    let out = command.output().unwrap_or_else(|e| panic!("{what}: cannot start ({e})"));
    let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    println!("{what}:\n{stdout}{stderr}");
    assert!(out.status.success(), "{what} failed ({}):\n{stdout}\n{stderr}", out.status);
    stdout.into_owned()
}

/// The last line of a smoke script's output, as JSON, against core's answers.
fn check(client: &str, stdout: &str) {
    let got: Value = serde_json::from_str(stdout.lines().last().unwrap_or_default())
        .unwrap_or_else(|e| panic!("{client}: the smoke script prints no JSON line ({e}): {stdout}"));
    let want = expected();
    assert!(
        gaitlab_tests::json_diff(&got, &want, 1e-12, 1e-12).is_none(),
        "{client}: the generated client's numbers differ from core's:\n got {got}\nwant {want}"
    );
}

#[test]
fn generated_python_client_lists_robots_runs_kinematics_and_plans_a_gait() {
    let root = repo_root();
    let venv = root.join("target/openapi-python-client/bin");
    assert!(
        venv.join("openapi-python-client").is_file(),
        "openapi-python-client is not installed in {}: run `./dev.sh test`",
        venv.display()
    );
    let dir = root.join("tests/generated-clients/python");
    let out = root.join("target/generated-clients/python");
    run(
        "openapi-python-client generate",
        Command::new(venv.join("openapi-python-client"))
            .args(["generate", "--overwrite", "--fail-on-warning"])
            .arg("--path")
            .arg(root.join("openapi/openapi.json"))
            .arg("--config")
            .arg(dir.join("config.yaml"))
            .arg("--output-path")
            .arg(&out),
    );
    let server = TestServer::start(Config::default());
    let stdout =
        run("smoke.py", Command::new(venv.join("python")).arg(dir.join("smoke.py")).arg(&server.base).arg(&out));
    check("Python", &stdout);
}

#[test]
fn generated_typescript_client_lists_robots_runs_kinematics_and_plans_a_gait() {
    let dir = repo_root().join("tests/generated-clients/typescript");
    let bin = dir.join("node_modules/.bin");
    assert!(
        Path::new(&bin.join("openapi-typescript")).is_file() && bin.join("tsc").is_file(),
        "the TypeScript client's packages are not installed in {}: run `./dev.sh test`",
        dir.display()
    );
    run("openapi-typescript", Command::new("npm").current_dir(&dir).args(["run", "--silent", "gen"]));
    run("tsc", Command::new("npm").current_dir(&dir).args(["run", "--silent", "build"]));
    let server = TestServer::start(Config::default());
    let stdout = run("smoke.js", Command::new("node").current_dir(&dir).arg("out/smoke.js").arg(&server.base));
    check("TypeScript", &stdout);
}
