//! The committed spec passes two OpenAPI linters with no error and no
//! warning: Redocly CLI's `recommended` ruleset and Spectral's
//! `spectral:oas` (pinned in `tests/openapi-lint/package.json`, installed
//! by `./dev.sh test`; their configs sit beside it). Each linter's findings
//! are printed, and a failure lists them.

use gaitlab_tests::repo_root;
use serde_json::Value;
use std::path::PathBuf;
use std::process::{Command, Output};

/// `tests/openapi-lint`, with its npm packages installed.
fn lint_dir() -> PathBuf {
    let dir = repo_root().join("tests/openapi-lint");
    assert!(
        dir.join("node_modules/.bin/redocly").is_file() && dir.join("node_modules/.bin/spectral").is_file(),
        "the OpenAPI linters are not installed in {}: run `./dev.sh test` (or `npm ci` there)",
        dir.display()
    );
    dir
}

/// Runs `node_modules/.bin/<bin>` in `tests/openapi-lint` on the committed spec.
fn run(bin: &str, args: &[&str]) -> Output {
    let dir = lint_dir();
    let spec = repo_root().join("openapi/openapi.json");
    Command::new(dir.join("node_modules/.bin").join(bin))
        .current_dir(&dir)
        .args(args)
        .arg(&spec)
        // No telemetry and no update check: the tests reach no network.
        .env("REDOCLY_TELEMETRY", "off")
        .env("REDOCLY_SUPPRESS_UPDATE_NOTICE", "true")
        .env("NO_UPDATE_NOTIFIER", "1")
        .output()
        .unwrap_or_else(|e| panic!("{bin} runs: {e}"))
}

#[test]
fn redocly_recommended_finds_no_error_and_no_warning() {
    let out = run("redocly", &["lint", "--config", "redocly.yaml", "--format", "json", "--max-problems", "1000"]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    let report: Value = serde_json::from_str(&stdout).unwrap_or_else(|e| {
        panic!("redocly printed no JSON report ({e}):\n{stdout}\n{}", String::from_utf8_lossy(&out.stderr))
    });
    let findings: Vec<String> = report["problems"]
        .as_array()
        .into_iter()
        .flatten()
        .map(|p| {
            let at = p["location"][0]["pointer"].as_str().unwrap_or_default();
            format!(
                "{} {} {at}: {}",
                p["severity"].as_str().unwrap_or("?"),
                p["ruleId"].as_str().unwrap_or("?"),
                p["message"].as_str().unwrap_or("?")
            )
        })
        .collect();
    println!("redocly {} lint (recommended): {}", report["version"], report["totals"]);
    for f in &findings {
        println!("  {f}");
    }
    assert!(
        out.status.success() && report["totals"]["errors"] == 0 && report["totals"]["warnings"] == 0,
        "redocly lint found {} (exit {}):\n{}",
        report["totals"],
        out.status,
        findings.join("\n")
    );
}

#[test]
fn spectral_oas_finds_no_error_and_no_warning() {
    let out =
        run("spectral", &["lint", "--ruleset", ".spectral.yaml", "--format", "stylish", "--fail-severity", "warn"]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    println!("spectral lint (spectral:oas):\n{stdout}{stderr}");
    assert!(out.status.success(), "spectral lint found errors or warnings (exit {}):\n{stdout}{stderr}", out.status);
}
