//! Golden cases: `tests/golden/*.json` files of `{description, source,
//! tolerance, call, expected}`, each run through the three paths — core,
//! HTTP and WASM — and compared with the expected subset of the answer.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use gaitlab_server::Config;
use gaitlab_tests::{Answer, Call, TestServer, call_core, call_wasm, json_diff, repo_root};
use serde::Deserialize;
use serde_json::Value;

#[derive(Deserialize)]
struct Tolerance {
    relative: f64,
    absolute: f64,
}

#[derive(Deserialize)]
#[allow(dead_code)]
struct Golden {
    description: String,
    source: String,
    tolerance: Tolerance,
    call: Call,
    expected: Answer,
}

fn load() -> Vec<(String, Golden)> {
    let dir = repo_root().join("tests/golden");
    let mut cases: Vec<_> = std::fs::read_dir(&dir)
        .expect("tests/golden exists")
        .map(|e| e.expect("dir entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .map(|p| {
            let text = std::fs::read_to_string(&p).expect("readable");
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            let golden = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{name}: {e}"));
            (name, golden)
        })
        .collect();
    cases.sort_by(|a, b| a.0.cmp(&b.0));
    assert!(!cases.is_empty(), "no golden cases in {}", dir.display());
    cases
}

/// Keeps only the keys of `actual` that `expected` names (recursively for
/// objects and arrays of equal length), so a golden file states just what
/// it checks.
fn subset(actual: &Value, expected: &Value) -> Value {
    match (actual, expected) {
        (Value::Object(a), Value::Object(e)) => {
            Value::Object(e.keys().map(|k| (k.clone(), subset(a.get(k).unwrap_or(&Value::Null), &e[k]))).collect())
        }
        (Value::Array(a), Value::Array(e)) if a.len() == e.len() => {
            Value::Array(a.iter().zip(e).map(|(x, y)| subset(x, y)).collect())
        }
        _ => actual.clone(),
    }
}

/// What is wrong with `answer` to golden case `name` via `path`, if anything.
fn check(name: &str, path: &str, g: &Golden, answer: &Answer) -> Option<String> {
    if answer.status != g.expected.status {
        return Some(format!(
            "{name} via {path}: status {} (expected {}): {}",
            answer.status, g.expected.status, answer.body
        ));
    }
    let got = subset(&answer.body, &g.expected.body);
    json_diff(&got, &g.expected.body, g.tolerance.relative, g.tolerance.absolute)
        .map(|d| format!("{name} via {path}: {d} ({})", g.description))
}

#[test]
fn golden_cases_hold_through_core_http_and_wasm() {
    let cases = load();
    let server = TestServer::start(Config::default());
    let calls: Vec<Call> = cases.iter().map(|(_, g)| g.call.clone()).collect();
    let wasm = call_wasm(&calls);
    // Every case on every path, and every failure reported, each by its name.
    let mut failures = Vec::new();
    for ((name, g), wasm_answer) in cases.iter().zip(&wasm) {
        failures.extend(check(name, "core", g, &call_core(&g.call)));
        failures.extend(check(name, "HTTP", g, &server.call(&g.call)));
        failures.extend(check(name, "WASM", g, wasm_answer));
    }
    assert!(
        failures.is_empty(),
        "{} of {} golden checks failed:\n{}",
        failures.len(),
        3 * cases.len(),
        failures.join("\n")
    );
}
