//! API contract: the committed spec is current; every example in it works
//! against a server on a real TCP port and its response validates against
//! the spec; every client mistake gets the right 4xx problem+json with a
//! pointer to the field.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use gaitlab_server::Config;
use gaitlab_tests::{TestServer, repo_root};
use serde_json::{Value, json};

fn spec() -> Value {
    serde_json::to_value(gaitlab_server::openapi()).expect("the spec serialises")
}

/// A validator for `schema` (usually a `$ref` into the spec's components).
fn validator(spec: &Value, schema: &Value) -> jsonschema::Validator {
    let mut root = schema.clone();
    root["components"] = spec["components"].clone();
    root["$schema"] = json!("https://json-schema.org/draft/2020-12/schema");
    jsonschema::validator_for(&root).unwrap_or_else(|e| panic!("schema does not compile: {e}"))
}

fn assert_valid(spec: &Value, schema: &Value, instance: &Value, what: &str) {
    let v = validator(spec, schema);
    let errors: Vec<String> = v.iter_errors(instance).map(|e| format!("{} at {}", e, e.instance_path)).collect();
    assert!(errors.is_empty(), "{what}: response does not match its schema: {errors:#?}");
}

#[test]
fn committed_openapi_json_equals_the_generated_spec() {
    let generated = gaitlab_server::openapi().to_pretty_json().expect("the spec serialises");
    let path = repo_root().join("openapi/openapi.json");
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed.trim_end() == generated.trim_end(),
        "{} is stale: regenerate with `cargo run -p gaitlab-server -- openapi > openapi/openapi.json` and commit it",
        path.display()
    );
}

/// A CSV request's example body: the example of its `text/csv` body.
fn csv_example(op: &Value) -> Option<String> {
    op["requestBody"]["content"]["text/csv"]["example"].as_str().map(str::to_string)
}

/// The example request of a JSON operation: the request body schema's
/// example (POST) or the path parameters' examples (GET); no body for a
/// CSV upload ([`csv_example`]).
fn example_request(spec: &Value, path: &str, op: &Value) -> (String, Option<Value>) {
    let mut url = path.to_string();
    for p in op["parameters"].as_array().into_iter().flatten().filter(|p| p["in"] == "path") {
        let name = p["name"].as_str().expect("parameter name");
        let example = p["example"].as_str().unwrap_or_else(|| panic!("{path}: parameter {name} has no example"));
        url = url.replace(&format!("{{{name}}}"), example);
    }
    let body = op.get("requestBody").filter(|_| csv_example(op).is_none()).map(|rb| {
        let schema = &rb["content"]["application/json"]["schema"];
        let name = schema["$ref"].as_str().and_then(|r| r.rsplit('/').next()).expect("request bodies are $refs");
        let example = &spec["components"]["schemas"][name]["example"];
        assert!(!example.is_null(), "{path}: request schema {name} has no example");
        example.clone()
    });
    (url, body)
}

#[test]
fn every_example_in_the_spec_succeeds_and_matches_its_response_schema() {
    let spec = spec();
    // The validator must be able to fail: a problem missing its fields and
    // an FK response with a string for a number are rejected.
    let problem = json!({"$ref": "#/components/schemas/Problem"});
    assert!(!validator(&spec, &problem).is_valid(&json!({"code": 1})));
    let fk = json!({"$ref": "#/components/schemas/ForwardKinematicsResponse"});
    assert!(!validator(&spec, &fk).is_valid(&json!({"robot": "x", "total_mass_kg": "heavy"})));
    let server = TestServer::start(Config::default());
    let mut checked = 0;
    for (path, item) in spec["paths"].as_object().expect("paths") {
        for (method, op) in item.as_object().expect("path item") {
            let (url, body) = example_request(&spec, path, op);
            let (status, ct, text) = match (&body, csv_example(op)) {
                (_, Some(csv)) => server.send("POST", &url, Some("text/csv"), csv.into_bytes()),
                (Some(b), _) => {
                    server.send(&method.to_uppercase(), &url, Some("application/json"), serde_json::to_vec(b).unwrap())
                }
                (None, _) => server.send(&method.to_uppercase(), &url, None, Vec::new()),
            };
            assert_eq!(status, 200, "{method} {url}: {text}");
            checked += 1;
            if op["responses"]["200"]["content"]["text/csv"].is_object() {
                // A CSV reply: a header of names, then rows of as many
                // cells, each starting with its time.
                assert_eq!(ct, "text/csv; charset=utf-8", "{method} {url}");
                let mut rows = text.lines();
                let header: Vec<&str> = rows.next().unwrap_or_default().split(',').collect();
                assert!(header.len() > 5 && header[0] == "t_s", "{method} {url}: header {header:?}");
                let mut n = 0;
                for row in rows {
                    let cells: Vec<&str> = row.split(',').collect();
                    assert_eq!(cells.len(), header.len(), "{method} {url}: {row}");
                    assert!(cells[0].parse::<f64>().is_ok_and(f64::is_finite), "{method} {url}: {row}");
                    n += 1;
                }
                assert!(n > 100, "{method} {url}: {n} rows");
                continue;
            }
            assert_eq!(ct, "application/json", "{method} {url}");
            let response: Value = serde_json::from_str(&text).expect("JSON");
            let schema = &op["responses"]["200"]["content"]["application/json"]["schema"];
            assert_valid(&spec, schema, &response, &format!("{method} {url}"));
        }
    }
    let operations: usize = spec["paths"].as_object().unwrap().values().map(|i| i.as_object().unwrap().len()).sum();
    assert_eq!(checked, operations, "every operation was exercised");
    assert!(checked >= 6);
}

/// Sends a bad request and checks the problem: status, media type, the
/// Problem schema, the code, and (for validation errors) the pointer.
fn expect_problem(
    server: &TestServer,
    spec: &Value,
    req: (&str, &str, Option<&str>, Vec<u8>),
    status: u16,
    code: &str,
    pointer: Option<&str>,
) {
    let (method, path, ct, body) = req;
    let (got, content_type, text) = if body.len() > 1 << 20 {
        server.post_streaming(path, ct.unwrap_or_default(), body)
    } else {
        server.send(method, path, ct, body)
    };
    check_problem(spec, (method, path), (got, content_type, text), status, code, pointer);
}

fn check_problem(
    spec: &Value,
    req: (&str, &str),
    answer: (u16, String, String),
    status: u16,
    code: &str,
    pointer: Option<&str>,
) {
    let (method, path) = req;
    let (got, content_type, text) = answer;
    assert_eq!(got, status, "{method} {path}: {text}");
    assert_eq!(content_type, "application/problem+json", "{method} {path}");
    let problem: Value = serde_json::from_str(&text).unwrap_or_else(|_| panic!("{method} {path}: not JSON: {text}"));
    assert_valid(spec, &json!({"$ref": "#/components/schemas/Problem"}), &problem, path);
    assert_eq!(problem["code"], code, "{text}");
    assert_eq!(problem["status"], status, "{text}");
    if let Some(pointer) = pointer {
        let pointers: Vec<&str> =
            problem["errors"].as_array().unwrap().iter().filter_map(|e| e["pointer"].as_str()).collect();
        assert!(pointers.contains(&pointer), "{method} {path}: expected pointer {pointer}, got {pointers:?}: {text}");
    }
}

fn fk(body: &Value) -> (&'static str, &'static str, Option<&'static str>, Vec<u8>) {
    ("POST", "/v1/kinematics/forward", Some("application/json"), serde_json::to_vec(body).unwrap())
}

fn forrest_inline() -> Value {
    serde_json::to_value(gaitlab_core::api::get_robot("forrest").unwrap()).unwrap()
}

#[test]
fn client_mistakes_get_the_right_4xx_problem_with_a_pointer() {
    let spec = spec();
    let server = TestServer::start(Config::default());
    let json = Some("application/json");

    // Malformed JSON → 400.
    expect_problem(
        &server,
        &spec,
        ("POST", "/v1/kinematics/forward", json, b"{\"robot\": ".to_vec()),
        400,
        "malformed_json",
        Some(""),
    );
    // Wrong or missing content type → 415.
    let ok_body = serde_json::to_vec(&json!({"robot": {"preset": "forrest"}})).unwrap();
    expect_problem(
        &server,
        &spec,
        ("POST", "/v1/kinematics/forward", Some("text/plain"), ok_body.clone()),
        415,
        "unsupported_media_type",
        None,
    );
    expect_problem(
        &server,
        &spec,
        ("POST", "/v1/kinematics/forward", None, ok_body),
        415,
        "unsupported_media_type",
        None,
    );
    // Negative mass in an inline model → 422 at the field.
    let mut model = forrest_inline();
    model["links"][2]["mass_kg"] = json!(-1.0);
    expect_problem(
        &server,
        &spec,
        fk(&json!({"robot": {"model": model}})),
        422,
        "invalid_model",
        Some("/robot/model/links/2/mass_kg"),
    );
    // null where a number belongs.
    let mut model = forrest_inline();
    model["joints"][3]["origin"]["xyz_m"][0] = Value::Null;
    expect_problem(
        &server,
        &spec,
        fk(&json!({"robot": {"model": model}})),
        422,
        "invalid_request",
        Some("/robot/model/joints/3/origin/xyz_m/0"),
    );
    expect_problem(
        &server,
        &spec,
        fk(&json!({"robot": {"preset": "forrest"}, "joint_positions": {"l_knee": null}})),
        422,
        "invalid_request",
        Some("/joint_positions/l_knee"),
    );
    // Unknown joint name.
    expect_problem(
        &server,
        &spec,
        fk(&json!({"robot": {"preset": "forrest"}, "joint_positions": {"knee": 0.1}})),
        422,
        "invalid_request",
        Some("/joint_positions/knee"),
    );
    // Empty model.
    let empty = json!({"name": "empty", "base_link": "base", "links": [], "joints": [], "feet": []});
    expect_problem(
        &server,
        &spec,
        fk(&json!({"robot": {"model": empty}})),
        422,
        "invalid_model",
        Some("/robot/model/links"),
    );
    // Unknown preset, in a request and as a resource.
    expect_problem(
        &server,
        &spec,
        fk(&json!({"robot": {"preset": "atlas"}})),
        422,
        "invalid_request",
        Some("/robot/preset"),
    );
    expect_problem(&server, &spec, ("GET", "/v1/robots/atlas", None, Vec::new()), 404, "not_found", Some("/id"));
    // Unknown field (a typo) and a missing one.
    expect_problem(
        &server,
        &spec,
        fk(&json!({"robot": {"preset": "forrest"}, "com_jacobain": true})),
        422,
        "invalid_request",
        Some("/com_jacobain"),
    );
    expect_problem(&server, &spec, fk(&json!({"joint_positions": {}})), 422, "invalid_request", Some("/robot"));
    // A 10 MB body → 413.
    let mut big = b"{\"robot\": {\"preset\": \"forrest\"}, \"pad\": \"".to_vec();
    big.resize(10 * 1024 * 1024, b'x');
    big.extend_from_slice(b"\"}");
    expect_problem(&server, &spec, ("POST", "/v1/kinematics/forward", json, big), 413, "payload_too_large", Some(""));
    // Unknown route and wrong method.
    expect_problem(&server, &spec, ("GET", "/v1/nothing", None, Vec::new()), 404, "not_found", None);
    expect_problem(&server, &spec, ("DELETE", "/v1/robots", None, Vec::new()), 405, "method_not_allowed", None);
    // A broken URDF.
    let urdf = json!({"urdf": "<robot name=\"x\"><link name=\"a\"></robot>", "feet": []});
    expect_problem(
        &server,
        &spec,
        ("POST", "/v1/robots/import/urdf", json, serde_json::to_vec(&urdf).unwrap()),
        422,
        "invalid_urdf",
        Some("/urdf"),
    );
}

/// Every JSON pointer below `at` in `v` whose value satisfies `keep`.
fn pointers(v: &Value, at: &str, keep: &dyn Fn(&Value) -> bool, out: &mut Vec<String>) {
    if keep(v) && !at.is_empty() {
        out.push(at.to_string());
    }
    match v {
        Value::Object(m) => m.iter().for_each(|(k, x)| pointers(x, &format!("{at}/{k}"), keep, out)),
        Value::Array(a) => a.iter().enumerate().for_each(|(i, x)| pointers(x, &format!("{at}/{i}"), keep, out)),
        _ => {}
    }
}

/// Issue 10: valid JSON of the wrong shape was called malformed (a 400
/// "trailing characters" for a fixed-size array one too long, "expected
/// value" for an enum given `{}`), and an array was taken for an object.
/// Every spec example is mangled both ways, one place at a time: an array
/// where an object belongs is a 422 at that place; a number appended to a
/// short array of numbers is never a 400.
#[test]
fn wrong_shapes_in_every_spec_example_are_422s_at_the_field_never_400s() {
    let spec = spec();
    let server = TestServer::start(Config::default());
    let mut mangled = 0;
    for (path, item) in spec["paths"].as_object().unwrap() {
        let Some(op) = item.get("post") else { continue };
        let (url, Some(example)) = example_request(&spec, path, op) else { continue };
        let send =
            |body: &Value| server.send("POST", &url, Some("application/json"), serde_json::to_vec(body).unwrap());
        let expect_422_at = |body: &Value, pointer: &str| {
            check_problem(&spec, ("POST", &url), send(body), 422, "invalid_request", Some(pointer));
        };
        expect_422_at(&json!([example.clone()]), "");
        let mut objects = Vec::new();
        pointers(&example, "", &|v| v.is_object(), &mut objects);
        for at in objects {
            let mut body = example.clone();
            let object = body.pointer_mut(&at).unwrap();
            *object = Value::Array(object.as_object().unwrap().values().cloned().collect());
            expect_422_at(&body, &at);
            mangled += 1;
        }
        let mut short = Vec::new();
        pointers(
            &example,
            "",
            &|v| v.as_array().is_some_and(|a| (2..=3).contains(&a.len()) && a.iter().all(Value::is_number)),
            &mut short,
        );
        for at in short {
            let mut body = example.clone();
            body.pointer_mut(&at).unwrap().as_array_mut().unwrap().push(json!(0.0));
            let (status, _, text) = send(&body);
            assert!(status != 400 && status < 500, "POST {url} with {at} one longer: {status} {text}");
            mangled += 1;
        }
    }
    assert!(mangled > 50, "{mangled} mangled requests");
}

/// A solve that outlasts the server's budget is a 503 problem (never a
/// 500, never a hang), and cheap GETs still answer. The slow solve is the
/// import of a 250-link URDF (tens of milliseconds) against a 1 ms budget.
#[test]
fn a_solve_past_the_time_limit_is_a_503_problem() {
    let spec = spec();
    let mut urdf = String::from(
        "<robot name=\"chain\"><link name=\"l0\"><inertial><mass value=\"1\"/><inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>",
    );
    for i in 1..250 {
        urdf += &format!(
            "<link name=\"l{i}\"><inertial><origin xyz=\"0 0 -0.05\"/><mass value=\"0.1\"/><inertia ixx=\"0.001\" iyy=\"0.001\" izz=\"0.001\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial><collision><geometry><box size=\"0.1 0.1 0.01\"/></geometry></collision></link>\
             <joint name=\"j{i}\" type=\"revolute\"><parent link=\"l{}\"/><child link=\"l{i}\"/><origin xyz=\"0 0 -0.1\"/><axis xyz=\"0 1 0\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>",
            i - 1
        );
    }
    urdf += "</robot>";
    let body = json!({"urdf": urdf, "feet": [{"side": "left", "link": "l248"}, {"side": "right", "link": "l249"}]});
    let body = serde_json::to_vec(&body).unwrap();
    // With the default budget the import succeeds (the request is valid)…
    let relaxed = TestServer::start(Config::default());
    let (status, _, text) = relaxed.send("POST", "/v1/robots/import/urdf", Some("application/json"), body.clone());
    assert_eq!(status, 200, "{text}");
    // …with 1 ms it is refused with a problem, and the server stays up.
    let config =
        Config { solve_timeout: std::time::Duration::from_millis(1), max_concurrent_solves: 1, ..Config::default() };
    let server = TestServer::start(config);
    let (status, ct, text) = server.send("POST", "/v1/robots/import/urdf", Some("application/json"), body);
    assert_eq!((status, ct.as_str()), (503, "application/problem+json"), "{text}");
    let problem: Value = serde_json::from_str(&text).unwrap();
    assert!(problem["code"] == "solve_timeout" || problem["code"] == "overloaded", "{text}");
    assert_valid(&spec, &json!({"$ref": "#/components/schemas/Problem"}), &problem, "503");
    assert_eq!(server.send("GET", "/v1/robots", None, Vec::new()).0, 200);
}

/// The spec's bounds on the physical constants a request may set are the
/// validation's own (`core::api::limits`): utoipa takes only literals, so
/// this holds the two together.
#[test]
fn the_specs_maxima_are_the_validations_limits() {
    use gaitlab_core::api::limits::{MAX_FRICTION_COEFFICIENT, MAX_GRAVITY_MPS2, MAX_SAMPLE_PERIOD_S};
    let spec = spec();
    let limits =
        [("gravity_mps2", MAX_GRAVITY_MPS2), ("dt_s", MAX_SAMPLE_PERIOD_S), ("friction", MAX_FRICTION_COEFFICIENT)];
    let mut checked = 0;
    for (name, schema) in spec["components"]["schemas"].as_object().unwrap() {
        for (field, max) in limits {
            let Some(maximum) = schema["properties"][field].get("maximum") else { continue };
            assert_eq!(maximum.as_f64(), Some(max), "{name}.{field}: maximum {maximum}, the validation allows {max}");
            checked += 1;
        }
    }
    assert!(checked >= 5, "only {checked} bounded fields found");
    let walk = &spec["components"]["schemas"]["WalkIn"]["properties"];
    assert_eq!(walk["steps"]["maximum"].as_u64(), Some(gaitlab_core::gait::footsteps::MAX_STEPS as u64));
    // The batched operations' states: the schema's maxItems is the cap.
    let batch = gaitlab_core::api::limits::MAX_BATCH_STATES as u64;
    for request in ["RneaRequest", "MassMatrixRequest", "JacobianRequest"] {
        let states = &spec["components"]["schemas"][request]["properties"]["states"];
        assert_eq!(states["maxItems"].as_u64(), Some(batch), "{request}.states: {states}");
    }
}
