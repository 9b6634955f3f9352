//! Every way a URDF import can be wrong gets a 422 problem pointing at the
//! field — through core, the HTTP server and the WASM bundle alike — and
//! none of them, nor any malformed request, kills the process or the WASM
//! instance.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use gaitlab_tests::{Call, Rejection, assert_rejections, call_wasm, repo_root};
use serde_json::{Value, json};

fn biped12() -> String {
    std::fs::read_to_string(repo_root().join("tests/data/biped12.urdf")).unwrap()
}

fn feet() -> Value {
    json!([{"side": "left", "link": "l_sole"}, {"side": "right", "link": "r_sole"}])
}

const INERTIAL: &str = "<inertial><mass value=\"1\"/><inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>";

/// The finding's crasher: 28 KB, 4,000 nested elements inside `<robot>`
/// (the URDF parser of the time overflowed the stack on it).
fn deep() -> String {
    format!("<robot name=\"t\"><link name=\"a\"/>{}{}</robot>", "<x>".repeat(4000), "</x>".repeat(4000))
}

/// 10,000 links on fixed joints: merged, few bodies but 10,000 frames.
fn fixed_chain() -> String {
    let mut urdf = format!("<robot name=\"f\"><link name=\"l0\">{INERTIAL}</link>");
    for i in 1..10_000 {
        urdf += &format!(
            "<link name=\"l{i}\"/><joint name=\"j{i}\" type=\"fixed\"><parent link=\"l{}\"/><child link=\"l{i}\"/></joint>",
            i - 1
        );
    }
    urdf + "</robot>"
}

/// 10,000 moving (massless) links in a chain, 1.1 MB.
fn long_chain() -> String {
    let mut urdf = format!("<robot name=\"c\"><link name=\"l0\">{INERTIAL}</link>");
    for i in 1..10_000 {
        urdf += &format!(
            "<link name=\"l{i}\"/><joint name=\"j{i}\" type=\"continuous\"><parent link=\"l{}\"/><child link=\"l{i}\"/></joint>",
            i - 1
        );
    }
    urdf + "</robot>"
}

/// A hub with 299 moving links: within the XML caps, over the model's.
fn star() -> String {
    let mut urdf = format!("<robot name=\"s\"><link name=\"hub\">{INERTIAL}</link>");
    for i in 0..299 {
        urdf += &format!(
            "<link name=\"s{i}\">{INERTIAL}</link><joint name=\"j{i}\" type=\"continuous\"><parent link=\"hub\"/><child link=\"s{i}\"/><axis xyz=\"0 0 1\"/></joint>"
        );
    }
    urdf + "</robot>"
}

/// biped12 with l_shank's principal moments 0.0015 + 0.012 < 0.03.
fn unphysical() -> String {
    let urdf = biped12().replacen(
        "<inertia ixx=\"0.012\" iyy=\"0.012\" izz=\"0.0015\"",
        "<inertia ixx=\"0.03\" iyy=\"0.012\" izz=\"0.0015\"",
        1,
    );
    assert_ne!(urdf, biped12());
    urdf
}

/// biped12 with r_knee mimicking `source`.
fn mimic(source: &str) -> String {
    let urdf = biped12()
        .replace("<child link=\"r_shank\"/>", &format!("<child link=\"r_shank\"/><mimic joint=\"{source}\"/>"));
    assert_ne!(urdf, biped12());
    urdf
}

fn polygon(n: usize) -> Value {
    let v: Vec<[f64; 2]> = (0..n)
        .map(|k| {
            let a = k as f64 * std::f64::consts::TAU / n as f64;
            [0.1 * a.cos(), 0.05 * a.sin()]
        })
        .collect();
    json!(v)
}

/// Every crasher of issue 10, with the pointer its 422 names.
fn crashers() -> Vec<Rejection<'static>> {
    let mut many_sides = feet();
    many_sides[0]["sole_polygon_m"] = polygon(65);
    let f = feet();
    vec![
        ("deep nesting", "import_urdf", json!({"urdf": deep(), "feet": []}), "/urdf"),
        ("deep nesting, good feet", "import_urdf", json!({"urdf": deep(), "feet": feet()}), "/urdf"),
        ("10,000 fixed links", "import_urdf", json!({"urdf": fixed_chain(), "feet": feet()}), "/urdf"),
        ("10,000 moving links", "import_urdf", json!({"urdf": long_chain(), "feet": feet()}), "/urdf"),
        ("300-link star", "import_urdf", json!({"urdf": star(), "feet": feet()}), "/urdf"),
        ("65-vertex sole", "import_urdf", json!({"urdf": biped12(), "feet": many_sides}), "/feet/0/sole_polygon_m"),
        ("no feet", "import_urdf", json!({"urdf": biped12(), "feet": []}), "/feet"),
        ("three feet", "import_urdf", json!({"urdf": biped12(), "feet": [f[0], f[1], f[0]]}), "/feet/2"),
        ("two left feet", "import_urdf", json!({"urdf": biped12(), "feet": [f[0], f[0]]}), "/feet/1/side"),
        (
            "root not <robot>",
            "import_urdf",
            json!({"urdf": "<model name=\"x\"><link name=\"a\"/></model>", "feet": feet()}),
            "/urdf",
        ),
        (
            "a DTD",
            "import_urdf",
            json!({"urdf": "<!DOCTYPE robot [<!ENTITY e \"<x/>\">]><robot name=\"x\">&e;</robot>", "feet": feet()}),
            "/urdf",
        ),
        (
            "a cycle",
            "import_urdf",
            json!({"urdf": "<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/><link name=\"c\"/>\
                <joint name=\"j1\" type=\"revolute\"><parent link=\"b\"/><child link=\"c\"/></joint>\
                <joint name=\"j2\" type=\"revolute\"><parent link=\"c\"/><child link=\"b\"/></joint></robot>", "feet": feet()}),
            "/urdf",
        ),
        (
            "two roots",
            "import_urdf",
            json!({"urdf": "<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/><link name=\"c\"/>\
                <joint name=\"j1\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/></joint></robot>", "feet": feet()}),
            "/urdf",
        ),
        (
            "an external entity",
            "import_urdf",
            json!({"urdf": "<!DOCTYPE robot SYSTEM \"file:///etc/passwd\"><robot name=\"r\"/>", "feet": feet()}),
            "/urdf",
        ),
        (
            "an unphysical inertia, strict",
            "import_urdf",
            json!({"urdf": unphysical(), "feet": feet(), "inertia": "strict"}),
            "/urdf",
        ),
        (
            "an unknown inertia option",
            "import_urdf",
            json!({"urdf": unphysical(), "feet": feet(), "inertia": "fix"}),
            "/inertia",
        ),
        ("a mimic of a fixed joint", "import_urdf", json!({"urdf": mimic("imu_mount"), "feet": feet()}), "/urdf"),
        ("a mimic on a leg", "import_urdf", json!({"urdf": mimic("l_knee"), "feet": feet()}), "/feet/1/link"),
        (
            "an unknown foot link",
            "import_urdf",
            json!({"urdf": biped12(), "feet": [f[0], {"side": "right", "link": "r_toe"}]}),
            "/feet/1/link",
        ),
        // Valid JSON of the wrong shape (issue 10, finding 2: these were 400s).
        (
            "a position of four numbers",
            "forward_kinematics",
            json!({"robot": {"preset": "forrest"}, "base": {"xyz_m": [0, 0, 0, 0]}}),
            "/base/xyz_m",
        ),
        ("an empty robot", "forward_kinematics", json!({"robot": {}}), "/robot"),
        // Arrays where objects belong (finding 3: these were 200s).
        ("an array for the request", "forward_kinematics", json!([{"preset": "forrest"}]), ""),
        ("an array of nulls for the request", "parallelogram_turn", json!([null, null]), ""),
    ]
}

#[test]
fn every_urdf_rejection_points_at_its_field_on_all_three_paths() {
    assert_rejections(&crashers());
}

/// WASM runs every call on one instance: a trap (a stack overflow, a
/// panic) would kill it and fail every call after it. After every crasher
/// the same instance still answers a normal request.
#[test]
fn the_wasm_instance_survives_every_crasher() {
    let normal = Call { op: "forward_kinematics".into(), arg: json!({"robot": {"preset": "forrest"}}) };
    let mut calls: Vec<Call> = crashers().into_iter().map(|(_, op, arg, _)| Call { op: op.into(), arg }).collect();
    calls.push(normal.clone());
    calls.insert(0, normal);
    let answers = call_wasm(&calls);
    assert_eq!(answers.len(), calls.len());
    let (first, rest) = answers.split_first().unwrap();
    let (last, crashers) = rest.split_last().unwrap();
    assert_eq!(first.status, 200, "{}", first.body);
    for (call, answer) in calls[1..].iter().zip(crashers) {
        assert!((400..500).contains(&answer.status), "{}: {} {}", call.op, answer.status, answer.body);
    }
    assert_eq!(last.status, 200, "after the crashers: {}", last.body);
    assert_eq!(last.body, first.body, "the instance answers as before");
}
