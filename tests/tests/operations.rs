//! Every operation everywhere. `core::api::OPERATIONS` is the one place an
//! operation is declared; this test fails, naming the operation, when the
//! spec (`openapi/openapi.json`), the WASM bundle's `call` export, the page
//! Worker's protocol (`web/src/protocol.ts`), the rejection suites or the
//! spec's request examples lack it — or still have one the table does not.
//! (The parity suite checks its own coverage against the table when it
//! runs: `tests/tests/parity.rs`.)
//!
//! The rejection suites are found by reading their source: an operation
//! counts as covered where its name is a string literal between a `(` or
//! `,` and a `,` — the operation of a rejection tuple `("what", "op",
//! request, "/pointer")` — not where it is a JSON field name
//! (`r["com_ik"]`, `"com_ik": …`).

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use gaitlab_core::api::{Media, Method, OPERATIONS, operation};
use gaitlab_tests::{Call, call_wasm, repo_root};
use serde_json::{Value, json};

fn read(path: &str) -> String {
    std::fs::read_to_string(repo_root().join(path)).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// `v` with a `$ref` followed (one level: the spec's refs point at schemas).
fn resolve<'a>(spec: &'a Value, v: &'a Value) -> &'a Value {
    match v["$ref"].as_str().and_then(|r| r.strip_prefix("#/")) {
        Some(path) => path.split('/').fold(spec, |node, key| &node[key]),
        None => v,
    }
}

/// The operation names used as call arguments in `source` (see the module
/// doc).
fn called(source: &str) -> Vec<String> {
    let mut names = Vec::new();
    let mut rest = source;
    while let Some(start) = rest.find('"') {
        let before = rest[..start].trim_end().chars().last();
        let after_open = &rest[start + 1..];
        let Some(end) = after_open.find('"') else { break };
        let literal = &after_open[..end];
        let after = after_open[end + 1..].trim_start().chars().next();
        if matches!(before, Some('(' | ',')) && after == Some(',') && operation(literal).is_some() {
            names.push(literal.to_string());
        }
        rest = &after_open[end + 1..];
    }
    names
}

#[test]
fn every_operation_has_its_route_export_protocol_entry_rejection_case_and_example() {
    let spec: Value = serde_json::from_str(&read("openapi/openapi.json")).unwrap();
    let mut missing: Vec<String> = Vec::new();

    // The spec and the table name the same operations on the same routes.
    let mut in_spec = Vec::new();
    for (path, item) in spec["paths"].as_object().unwrap() {
        for (method, op) in item.as_object().unwrap() {
            let id = op["operationId"].as_str().unwrap_or_default();
            in_spec.push(id.to_string());
            match operation(id) {
                None => missing.push(format!("{id} ({method} {path}): in the spec, not in core::api::OPERATIONS")),
                Some(o) => {
                    let m = if o.method == Method::Get { "get" } else { "post" };
                    if (o.path, m) != (path.as_str(), method.as_str()) {
                        missing.push(format!("{id}: the spec has {method} {path}, the table {m} {}", o.path));
                    }
                }
            }
        }
    }
    for o in OPERATIONS {
        let spec_op = &spec["paths"][o.path][if o.method == Method::Get { "get" } else { "post" }];
        // Each operation is one media type in and one out, as the table says.
        let (request, reply) = match o.media {
            Media::Json => ("application/json", "application/json"),
            Media::CsvReply => ("application/json", "text/csv"),
            Media::CsvRequest => ("text/csv", "application/json"),
        };
        let media = |content: &Value| content.as_object().map(|c| c.keys().cloned().collect::<Vec<_>>());
        let request_ok =
            o.method == Method::Get || media(&spec_op["requestBody"]["content"]) == Some(vec![request.into()]);
        if !in_spec.iter().any(|id| id == o.name) {
            missing.push(format!("{}: not in the spec", o.name));
        } else if !request_ok || media(&spec_op["responses"]["200"]["content"]) != Some(vec![reply.into()]) {
            missing.push(format!("{}: the spec's media are not {request} in, {reply} out", o.name));
        }
    }

    // The WASM bundle runs each by name.
    let probes: Vec<Call> = OPERATIONS
        .iter()
        .map(|o| Call {
            op: o.name.into(),
            arg: match (o.method, o.media) {
                _ if o.path.contains('{') => json!("forrest"),
                (Method::Get, _) => Value::Null,
                (_, Media::CsvRequest) => json!({"csv": "", "query": {}}),
                _ => json!({}),
            },
        })
        .collect();
    for (o, answer) in OPERATIONS.iter().zip(call_wasm(&probes)) {
        if answer.body["detail"].as_str().is_some_and(|d| d.starts_with("no operation")) {
            missing.push(format!("{}: the WASM bundle does not know it", o.name));
        }
    }

    // The Worker protocol has an entry for each, and no other.
    let protocol = read("web/src/protocol.ts");
    let block = protocol.split("export interface Operations {").nth(1).unwrap().split("\n}").next().unwrap();
    let keys: Vec<&str> = block
        .lines()
        .filter_map(|l| l.strip_prefix("  ")?.split_once(": {").map(|(k, _)| k))
        .filter(|k| k.chars().all(|c| c.is_ascii_lowercase() || c == '_'))
        .collect();
    for o in OPERATIONS {
        if !keys.contains(&o.name) {
            missing.push(format!("{}: no entry in web/src/protocol.ts's Operations", o.name));
        }
    }
    for k in &keys {
        if operation(k).is_none() {
            missing.push(format!("{k}: in web/src/protocol.ts, not in core::api::OPERATIONS"));
        }
    }

    // A rejection case for each POST.
    let mut rejected = Vec::new();
    for entry in std::fs::read_dir(repo_root().join("tests/tests")).unwrap() {
        let path = entry.unwrap().path();
        if path.to_string_lossy().ends_with("_rejections.rs") {
            rejected.extend(called(&std::fs::read_to_string(&path).unwrap()));
        }
    }
    for o in OPERATIONS {
        if o.method == Method::Post && !rejected.iter().any(|n| n == o.name) {
            missing.push(format!("{}: no case in tests/tests/*_rejections.rs", o.name));
        }
    }

    // Every JSON request has an example in the spec.
    for o in OPERATIONS.iter().filter(|o| o.method == Method::Post && o.media == Media::Json) {
        let content = &spec["paths"][o.path]["post"]["requestBody"]["content"]["application/json"];
        if content["example"].is_null() && resolve(&spec, &content["schema"])["example"].is_null() {
            missing.push(format!("{}: its request has no example in the spec", o.name));
        }
    }

    assert!(missing.is_empty(), "{} missing:\n{}", missing.len(), missing.join("\n"));
}
