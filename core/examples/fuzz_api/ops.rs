//! The operations under test and their seed inputs.
//!
//! [`OPS`] is every POST operation of `core::api::OPERATIONS`, called
//! exactly as the server and the WASM bundle call it: the table's entry on
//! the body bytes (and, for the CSV upload, the query string).

use crate::mutate::J;
use gaitlab_core::api::{self, Media, Method, Reply};
use serde_json::{Value, json};
use std::path::Path;
use std::sync::LazyLock;

/// One case's input: the body bytes, and for the CSV form of the F/T ZMP
/// the query parameters as a JSON object (mutated as JSON, sent as a URL
/// query string).
#[derive(Debug, Clone, Default)]
pub struct Input {
    pub body: Vec<u8>,
    pub query: Option<Vec<u8>>,
}

impl Input {
    /// The query as a URL query string: each member of the JSON object as
    /// `key=value`; `None` when it is not a JSON object (sent as it is).
    pub fn query_string(&self) -> Option<String> {
        let q = self.query.as_ref()?;
        match serde_json::from_slice::<serde_json::Map<String, Value>>(q) {
            Ok(m) => Some(
                m.iter().map(|(k, v)| format!("{k}={}", v.to_string().trim_matches('"'))).collect::<Vec<_>>().join("&"),
            ),
            Err(_) => Some(String::from_utf8_lossy(q).into_owned()),
        }
    }
}

/// How an operation's inputs are generated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A JSON body, mutated as a tree and as bytes.
    Json,
    /// A JSON body whose `urdf` string is also mutated as XML text.
    Urdf,
    /// A CSV body (mutated as text and bytes) and a JSON query object.
    FtCsv,
}

/// An operation under test.
pub struct Op {
    /// The table's entry.
    pub operation: &'static api::Operation,
    /// Its name (`core::api::OPERATIONS`).
    pub name: &'static str,
    /// Its HTTP path.
    pub path: &'static str,
    /// The `curl` header for the route's body.
    pub header: &'static str,
    pub kind: Kind,
}

impl Op {
    /// The call, exactly as the server and the WASM bundle make it.
    pub fn call(&self, input: &Input) -> Reply {
        let query = input.query_string().unwrap_or_default();
        self.operation
            .call(&api::Input { body: &input.body, query: &query, ..api::Input::default() }, &api::Ctx::detached())
    }
}

/// Every POST operation.
pub static OPS: LazyLock<Vec<Op>> = LazyLock::new(|| {
    api::OPERATIONS
        .iter()
        .filter(|o| o.method == Method::Post)
        .map(|o| Op {
            operation: o,
            name: o.name,
            path: o.path,
            header: match o.media {
                Media::Json | Media::CsvReply => "content-type: application/json",
                Media::CsvRequest => "content-type: text/csv",
            },
            kind: match o.media {
                Media::CsvRequest => Kind::FtCsv,
                _ if o.name == "import_urdf" => Kind::Urdf,
                _ => Kind::Json,
            },
        })
        .collect()
});

/// A seed: a JSON tree (for the CSV form, `{"csv": text, "query": {…}}`).
pub type Seed = J;

/// The repository root (the example runs from anywhere).
pub fn repo_root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap_or(Path::new(".."))
}

fn read_json(path: &Path) -> Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Seeds of `op`: its request schema's example in `openapi/openapi.json`,
/// the golden cases' inputs for it, a few hand-picked variants (the URDF
/// of `tests/data`, an explicit trajectory, the CSV form), and each of
/// these again with its preset robots replaced by their inline models.
pub fn seeds(op: &Op, spec: &Value) -> Vec<Seed> {
    let mut seeds: Vec<Value> = Vec::new();
    let schema_ref = spec["paths"][op.path]["post"]["requestBody"]["content"]["application/json"]["schema"]["$ref"]
        .as_str()
        .and_then(|r| r.rsplit('/').next())
        .unwrap_or_default();
    let example = &spec["components"]["schemas"][schema_ref]["example"];
    if !example.is_null() && op.kind != Kind::FtCsv {
        seeds.push(example.clone());
    }
    let golden_op = op.name.trim_end_matches("_csv");
    if let Ok(dir) = std::fs::read_dir(repo_root().join("tests/golden")) {
        let mut files: Vec<_> = dir.filter_map(Result::ok).map(|e| e.path()).collect();
        files.sort();
        for file in files {
            let case = read_json(&file);
            if case["call"]["op"] == golden_op && op.kind != Kind::FtCsv {
                seeds.push(case["call"]["arg"].clone());
            }
        }
    }
    let forrest_walk = json!({"robot": {"preset": "forrest"}, "walk": {"steps": 4, "step_length_m": 0.2, "step_width_m": 0.24,
        "single_support_s": 0.8, "double_support_s": 0.2}, "com_height_m": 0.7});
    let trajectory = json!({"robot": {"preset": "forrest"}, "dt_s": 0.01, "joints": ["l_knee", "r_knee"],
        "q": [[0.0, 0.0], [0.1, 0.1], [0.2, 0.15], [0.25, 0.2], [0.2, 0.2]],
        "base_m": [[0.0, 0.0, 0.9], [0.001, 0.0, 0.9], [0.002, 0.0, 0.9], [0.003, 0.0, 0.9], [0.004, 0.0, 0.9]],
        "support": ["double", "double", "left", "left", "double"]});
    match op.name {
        "import_urdf" => {
            let urdf = std::fs::read_to_string(repo_root().join("tests/data/biped12.urdf")).unwrap_or_default();
            seeds.push(json!({"urdf": urdf, "feet": [{"side": "left", "link": "l_sole"}, {"side": "right", "link": "r_sole"}]}));
        }
        "multibody_zmp" | "inverse_dynamics" => seeds.push(json!({"trajectory": trajectory})),
        "size_actuators" => {
            seeds.push(
                json!({"trajectory": trajectory, "joints": [{"joints": ["l_knee"], "actuator": "forrest_knee"}]}),
            );
        }
        "zmp_check" => seeds.push(json!({"plan": forrest_walk, "required_margin_m": 0.02})),
        "ft_zmp_csv" => {
            seeds.push(json!({"csv": "t_s,left_fx_n,left_fy_n,left_fz_n,left_mx_nm,left_my_nm,left_mz_nm,right_fx_n,right_fy_n,right_fz_n,right_mx_nm,right_my_nm,right_mz_nm\n0,1,0,120,0.5,-2,0,0,0,80,0,1,0\n0.005,2,0,140,0.4,-2.5,0,0,0,60,0,1.2,0\n",
                "query": {"sensor_height_m": 0.03, "left_y_m": 0.12, "right_y_m": -0.12, "mu": 0.8}}));
            seeds.push(json!({"csv": "left_fx_n,left_fy_n,left_fz_n,left_mx_nm,left_my_nm,left_mz_nm,left_x_m,left_y_m,left_yaw_rad\n0,0,100,0,-2,0,0,0.1,0\n0,0,100,0,-4,0,0.01,0.1,0.1\n",
                "query": {"dt_s": 0.01, "threshold_n": 5}}));
        }
        _ => {}
    }
    let inline: Vec<Value> = seeds.iter().filter_map(inline_robots).collect();
    seeds.extend(inline);
    seeds.iter().map(J::from_value).collect()
}

/// `value` with every `{"preset": id}` replaced by `{"model": …}`, the
/// preset's full model (`GET /v1/robots/{id}`); `None` if it has none.
fn inline_robots(value: &Value) -> Option<Value> {
    fn walk(v: &mut Value, found: &mut bool) {
        match v {
            Value::Object(m) => {
                if let (1, Some(Value::String(id))) = (m.len(), m.get("preset"))
                    && let Ok(model) = api::get_robot(id)
                    && let Ok(model) = serde_json::to_value(model)
                {
                    *v = json!({"model": model});
                    *found = true;
                    return;
                }
                m.values_mut().for_each(|v| walk(v, found));
            }
            Value::Array(a) => a.iter_mut().for_each(|v| walk(v, found)),
            _ => {}
        }
    }
    let mut out = value.clone();
    let mut found = false;
    walk(&mut out, &mut found);
    found.then_some(out)
}

/// The strings the mutators draw from: the spec's enum values, property
/// names and string examples.
pub fn spec_strings(spec: &Value, out: &mut Vec<String>) {
    match spec {
        Value::Object(m) => {
            for (k, v) in m {
                match (k.as_str(), v) {
                    ("enum", Value::Array(values)) => {
                        out.extend(values.iter().filter_map(|s| s.as_str().map(String::from)))
                    }
                    ("properties", Value::Object(props)) => out.extend(props.keys().cloned()),
                    ("description", _) => continue,
                    _ => {}
                }
                spec_strings(v, out);
            }
        }
        Value::Array(a) => a.iter().for_each(|v| spec_strings(v, out)),
        Value::String(s) if s.len() < 40 && !s.contains(' ') => out.push(s.clone()),
        _ => {}
    }
}

/// The spec (`openapi/openapi.json`).
pub fn spec() -> Value {
    read_json(&repo_root().join("openapi/openapi.json"))
}
