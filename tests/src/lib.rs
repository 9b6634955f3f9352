//! Shared harness of gaitlab's cross-crate tests: a server on a real TCP
//! port, the WASM bundle run in Node, and the table that maps each API
//! operation to its HTTP route and its WASM export, so one list of calls
//! can go through all three paths (core, HTTP, WASM).

use gaitlab_core::api::{self, Reply};
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// The repository root.
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("tests/ has a parent").to_path_buf()
}

/// One API call: an operation and its argument (a request body, or the
/// path parameter of a GET).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Call {
    /// Operation name, as the WASM export (`forward_kinematics`).
    pub op: String,
    /// Request JSON for POSTs, the path parameter for `get_robot`, `null`
    /// otherwise.
    pub arg: Value,
}

/// What a path answered: status and body JSON.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Answer {
    /// HTTP status (from the problem's `status` for WASM errors).
    pub status: u16,
    /// The response or problem JSON.
    pub body: Value,
}

/// The operation of `call`, from `core::api::OPERATIONS`.
pub fn operation(call: &Call) -> &'static api::Operation {
    api::operation(&call.op).unwrap_or_else(|| panic!("no operation {} in core::api::OPERATIONS", call.op))
}

/// A call's input as every path takes it (`core::api::Input`, owned): the
/// argument is the request body for a JSON POST, the path parameter for a
/// GET with one, and `{"csv": text, "query": {…}}` for a CSV upload.
#[derive(Debug, Clone, Default, Serialize)]
pub struct CallInput {
    /// Request body.
    pub body: String,
    /// Path parameter.
    pub param: String,
    /// URL query string.
    pub query: String,
}

/// The input of `call` ([`CallInput`]).
pub fn input(call: &Call) -> CallInput {
    let op = operation(call);
    match (op.method, op.media) {
        (api::Method::Get, _) => {
            CallInput { param: call.arg.as_str().unwrap_or_default().into(), ..CallInput::default() }
        }
        (_, api::Media::CsvRequest) => CallInput {
            body: call.arg["csv"].as_str().unwrap_or_default().into(),
            query: query_string(&call.arg["query"]),
            ..CallInput::default()
        },
        _ => CallInput { body: call.arg.to_string(), ..CallInput::default() },
    }
}

/// HTTP method and path (with the query string) of a call.
pub fn route(call: &Call) -> (&'static str, String) {
    let (op, input) = (operation(call), input(call));
    let path = op.path.replace("{id}", &input.param);
    let method = if op.method == api::Method::Get { "GET" } else { "POST" };
    if input.query.is_empty() { (method, path) } else { (method, format!("{path}?{}", input.query)) }
}

/// A JSON object of scalars as a URL query string.
fn query_string(query: &Value) -> String {
    query
        .as_object()
        .map(|m| {
            m.iter().map(|(k, v)| format!("{k}={}", v.to_string().trim_matches('"'))).collect::<Vec<_>>().join("&")
        })
        .unwrap_or_default()
}

/// A reply body as an answer's JSON: the JSON it is, or the text (CSV) as
/// a JSON string.
fn body_value(text: &str) -> Value {
    serde_json::from_str(text).unwrap_or_else(|_| Value::String(text.into()))
}

/// Runs a call through `core::api` directly, as the server and WASM do
/// (with no clock, so solve times read 0, and a token never set).
pub fn call_core(call: &Call) -> Answer {
    let i = input(call);
    let reply: Reply = operation(call)
        .call(&api::Input { body: i.body.as_bytes(), param: &i.param, query: &i.query }, &api::Ctx::detached());
    Answer { status: reply.status, body: body_value(&reply.body) }
}

/// A request that must be rejected: a name for the message, the
/// operation, the request, and the JSON pointer the problem must name.
pub type Rejection<'a> = (&'a str, &'a str, Value, &'a str);

/// Runs every rejection through core, a server and the WASM bundle: each
/// must answer 422 with `pointer` among its problem's `errors`.
pub fn assert_rejections(cases: &[Rejection]) {
    let calls: Vec<Call> = cases.iter().map(|(_, op, arg, _)| Call { op: (*op).into(), arg: arg.clone() }).collect();
    let server = TestServer::start(gaitlab_server::Config::default());
    let wasm = call_wasm(&calls);
    // Every case on every path, and every failure reported, each by its name.
    let mut failures = Vec::new();
    for ((name, _, _, pointer), (call, w)) in cases.iter().zip(calls.iter().zip(&wasm)) {
        for (path, answer) in [("core", call_core(call)), ("HTTP", server.call(call)), ("WASM", w.clone())] {
            let pointers: Vec<&str> = answer.body["errors"]
                .as_array()
                .map(|e| e.iter().filter_map(|e| e["pointer"].as_str()).collect())
                .unwrap_or_default();
            if answer.status != 422 || !pointers.contains(pointer) {
                failures.push(format!(
                    "{name} via {path}: expected 422 at {pointer:?}, got {} at {pointers:?}: {}",
                    answer.status, answer.body
                ));
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} rejections failed:\n{}",
        failures.len(),
        3 * cases.len(),
        failures.join("\n")
    );
}

/// A gaitlab server on 127.0.0.1 at a free port, for the life of the value.
pub struct TestServer {
    /// `http://127.0.0.1:PORT`.
    pub base: String,
    runtime: tokio::runtime::Runtime,
    client: reqwest::Client,
}

impl TestServer {
    /// Starts the app with `config` on a real TCP port.
    pub fn start(config: gaitlab_server::Config) -> TestServer {
        let runtime =
            tokio::runtime::Builder::new_multi_thread().worker_threads(2).enable_all().build().expect("tokio runtime");
        let listener = runtime.block_on(tokio::net::TcpListener::bind("127.0.0.1:0")).expect("bind a loopback port");
        let base = format!("http://{}", listener.local_addr().expect("local addr"));
        runtime.spawn(gaitlab_server::serve(listener, config, std::future::pending()));
        TestServer { base, runtime, client: reqwest::Client::new() }
    }

    /// Sends a raw request; returns status, content type and body text.
    pub fn send(&self, method: &str, path: &str, content_type: Option<&str>, body: Vec<u8>) -> (u16, String, String) {
        let (status, headers, text) = self.send_with_headers(method, path, content_type, body);
        let ct = headers.iter().find(|(k, _)| k == "content-type").map(|(_, v)| v.clone()).unwrap_or_default();
        (status, ct, text)
    }

    /// Sends a raw request; returns status, every response header (names
    /// lower-case) and body text.
    pub fn send_with_headers(
        &self,
        method: &str,
        path: &str,
        content_type: Option<&str>,
        body: Vec<u8>,
    ) -> (u16, Vec<(String, String)>, String) {
        let headers: Vec<(&str, &str)> = content_type.map(|ct| ("content-type", ct)).into_iter().collect();
        self.send_with_headers_and(method, path, &headers, body)
    }

    /// [`TestServer::send_with_headers`] with any request headers.
    pub fn send_with_headers_and(
        &self,
        method: &str,
        path: &str,
        request_headers: &[(&str, &str)],
        body: Vec<u8>,
    ) -> (u16, Vec<(String, String)>, String) {
        let url = format!("{}{path}", self.base);
        self.runtime.block_on(async {
            let method = reqwest::Method::from_bytes(method.as_bytes()).expect("method");
            let mut req = self.client.request(method, url).body(body);
            for (name, value) in request_headers {
                req = req.header(*name, *value);
            }
            let resp = req.send().await.expect("the server answers");
            let status = resp.status().as_u16();
            let headers = resp
                .headers()
                .iter()
                .map(|(k, v)| (k.as_str().to_string(), v.to_str().unwrap_or_default().to_string()))
                .collect();
            (status, headers, resp.text().await.expect("a body"))
        })
    }

    /// Sends a POST over a plain socket, writing the body from a second
    /// thread while this one reads the answer: a server that rejects an
    /// oversized body answers before reading it all and then closes, which
    /// an HTTP client library reports as a broken pipe instead of the
    /// answer. Returns status, content type and body text.
    pub fn post_streaming(&self, path: &str, content_type: &str, body: Vec<u8>) -> (u16, String, String) {
        use std::io::{Read, Write};
        let addr = self.base.trim_start_matches("http://").to_string();
        let mut stream = std::net::TcpStream::connect(&addr).expect("connect");
        stream.set_read_timeout(Some(std::time::Duration::from_secs(30))).expect("timeout");
        let head = format!(
            "POST {path} HTTP/1.1\r\nHost: {addr}\r\nContent-Type: {content_type}\r\nContent-Length: {}\r\nConnection: close\r\n\r\n",
            body.len()
        );
        let mut writer = stream.try_clone().expect("clone socket");
        let sender = std::thread::spawn(move || {
            // Errors are expected once the server has answered and closed.
            let _ = writer.write_all(head.as_bytes()).and_then(|()| writer.write_all(&body));
        });
        let mut raw = Vec::new();
        let mut buf = [0u8; 8192];
        loop {
            match stream.read(&mut buf) {
                Ok(0) | Err(_) => break,
                Ok(n) => raw.extend_from_slice(&buf[..n]),
            }
            if let Some(end) = raw.windows(4).position(|w| w == b"\r\n\r\n") {
                let head = String::from_utf8_lossy(&raw[..end]).to_lowercase();
                let len = head
                    .lines()
                    .find_map(|l| l.strip_prefix("content-length:"))
                    .and_then(|v| v.trim().parse::<usize>().ok());
                if len.is_some_and(|len| raw.len() >= end + 4 + len) {
                    break;
                }
            }
        }
        let _ = stream.shutdown(std::net::Shutdown::Both);
        let _ = sender.join();
        let text = String::from_utf8_lossy(&raw).into_owned();
        let (head, body) = text.split_once("\r\n\r\n").unwrap_or_else(|| panic!("no HTTP answer: {text:?}"));
        let status = head.split(' ').nth(1).and_then(|s| s.parse().ok()).expect("status line");
        let ct = head
            .lines()
            .find_map(|l| l.to_lowercase().strip_prefix("content-type:").map(|v| v.trim().to_string()))
            .unwrap_or_default();
        (status, ct, body.to_string())
    }

    /// Runs a call over HTTP.
    pub fn call(&self, call: &Call) -> Answer {
        let (method, path) = route(call);
        let op = operation(call);
        let body = input(call).body.into_bytes();
        let (status, _, text) = match (op.method, op.media) {
            (api::Method::Get, _) => self.send("GET", &path, None, Vec::new()),
            (_, api::Media::CsvRequest) => self.send(method, &path, Some("text/csv"), body),
            _ => self.send(method, &path, Some("application/json"), body),
        };
        Answer { status, body: body_value(&text) }
    }
}

/// The WASM bundle built by `./dev.sh` (`web/src/pkg/gaitlab_wasm.js`).
pub fn wasm_bundle() -> PathBuf {
    let path = repo_root().join("web/src/pkg/gaitlab_wasm.js");
    assert!(
        path.is_file(),
        "{} is missing: build the WASM bundle with `./dev.sh test` (or `./dev.sh build`)",
        path.display()
    );
    path
}

/// Runs calls through the WASM bundle in Node, in one process.
pub fn call_wasm(calls: &[Call]) -> Vec<Answer> {
    let script = repo_root().join("tests/node/wasm-call.mjs");
    let mut child = Command::new("node")
        .arg(&script)
        .arg(wasm_bundle())
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("node runs (Node.js 20 is required)");
    {
        use std::io::Write;
        let mut stdin = child.stdin.take().expect("stdin");
        let inputs: Vec<Value> = calls.iter().map(|c| serde_json::json!({"op": c.op, "input": input(c)})).collect();
        stdin.write_all(&serde_json::to_vec(&inputs).expect("json")).expect("write calls");
    }
    let out = child.wait_with_output().expect("node finishes");
    assert!(out.status.success(), "wasm-call.mjs failed: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("wasm-call.mjs prints a JSON array of answers")
}

/// Fields that are measured, not computed: left out of comparisons.
pub const NONDETERMINISTIC: [&str; 1] = ["/diagnostics/solve_time_s"];

/// `value` without the [`NONDETERMINISTIC`] fields.
pub fn deterministic(mut value: Value) -> Value {
    for pointer in NONDETERMINISTIC {
        if let Some((parent, key)) = pointer.rsplit_once('/')
            && let Some(Value::Object(map)) = value.pointer_mut(parent)
        {
            map.remove(key);
        }
    }
    value
}

/// Compares two JSON values: same shape and strings, numbers within `rel`
/// of their field's scale — the largest magnitude in the outermost array
/// holding them (a normwise relative error: a 1e-3 entry of a joint-angle
/// series is compared at the series' scale, not its own) — or within `abs`.
/// Returns the first difference's JSON pointer and a description.
pub fn json_diff(a: &Value, b: &Value, rel: f64, abs: f64) -> Option<String> {
    json_diff_with(a, b, rel, abs, &[])
}

/// [`json_diff`] with looser tolerances for the fields under the given
/// pointer prefixes: `(prefix, relative, absolute)`, the first match wins.
pub fn json_diff_with(a: &Value, b: &Value, rel: f64, abs: f64, looser: &[(&str, f64, f64)]) -> Option<String> {
    fn magnitude(v: &Value) -> f64 {
        match v {
            Value::Number(n) => n.as_f64().map_or(0.0, f64::abs),
            Value::Array(items) => items.iter().map(magnitude).fold(0.0, f64::max),
            _ => 0.0,
        }
    }
    return walk(a, b, rel, abs, looser, None, "");
    #[allow(clippy::too_many_arguments)]
    fn walk(
        a: &Value,
        b: &Value,
        rel: f64,
        abs: f64,
        looser: &[(&str, f64, f64)],
        scale: Option<f64>,
        at: &str,
    ) -> Option<String> {
        match (a, b) {
            (Value::Number(x), Value::Number(y)) => {
                let (x, y) = (x.as_f64()?, y.as_f64()?);
                let scale = scale.unwrap_or_else(|| x.abs().max(y.abs()));
                let (rel, abs) =
                    looser.iter().find(|(prefix, ..)| at.starts_with(prefix)).map_or((rel, abs), |&(_, r, a)| (r, a));
                let tol = abs.max(rel * scale);
                ((x - y).abs() > tol).then(|| format!("{at}: {x} vs {y}"))
            }
            (Value::Array(x), Value::Array(y)) => {
                if x.len() != y.len() {
                    return Some(format!("{at}: {} vs {} elements", x.len(), y.len()));
                }
                let scale = scale.or_else(|| Some(magnitude(a).max(magnitude(b))));
                x.iter()
                    .zip(y)
                    .enumerate()
                    .find_map(|(i, (p, q))| walk(p, q, rel, abs, looser, scale, &format!("{at}/{i}")))
            }
            (Value::Object(x), Value::Object(y)) => {
                if x.len() != y.len() || x.keys().any(|k| !y.contains_key(k)) {
                    let (kx, ky): (Vec<_>, Vec<_>) = (x.keys().collect(), y.keys().collect());
                    return Some(format!("{at}: keys {kx:?} vs {ky:?}"));
                }
                x.iter().find_map(|(k, v)| walk(v, &y[k], rel, abs, looser, None, &format!("{at}/{k}")))
            }
            _ => (a != b).then(|| format!("{at}: {a} vs {b}")),
        }
    }
}
