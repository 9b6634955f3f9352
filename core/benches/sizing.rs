//! Actuator sizing end to end on a 10 s FORREST walk at 200 Hz (2001
//! samples: 8 straight steps of 0.2 m, 0.24 m wide, 0.8 s single and 0.2 s
//! double support; CoM at 0.70 m; extended capture point; Newton CoM IK),
//! through `api::size_actuators` as the server and the WASM bundle call it:
//!
//! - `all_joints_table2`: every one of the 12 joints on its Zhu & Thomas 2023
//!   Table 2 joint drive (direct), with recommendations — the whole
//!   pipeline: plan, CoM IK, inverse dynamics (the double-support QPs),
//!   drive maps, checks, and each joint's recommendation sized over the
//!   catalogue's fitting entries;
//! - `left_leg_drives`: the left leg through its real drives — the knee's
//!   ball screw and the ankle's two-slider linkage with inline motors,
//!   the hips direct — without recommendations;
//! - `given_loads`: sizing alone (no plan, no dynamics) of the same 12
//!   joints' efforts and speeds given as loads, with recommendations: what
//!   the checks themselves cost.
//!
//! Medians on this machine are in the closing notes and the README.

#![allow(clippy::unwrap_used)] // a bench's setup failing is a bench failing

use criterion::{Criterion, criterion_group, criterion_main};
use gaitlab_core::api::Ctx;
use gaitlab_core::api::{SizingRequest, SizingResponse, size_actuators};
use serde_json::{Value, json};
use std::hint::black_box;

const TABLE2: [(&str, &str); 6] = [
    ("hip_yaw", "forrest_hip_1"),
    ("hip_roll", "forrest_hip_2"),
    ("hip_pitch", "forrest_hip_3"),
    ("knee", "forrest_knee"),
    ("ankle_pitch", "forrest_ankle_1"),
    ("ankle_roll", "forrest_ankle_2"),
];

fn walk() -> Value {
    json!({
        "robot": {"preset": "forrest"},
        "walk": {"steps": 8, "step_length_m": 0.2, "step_width_m": 0.24, "single_support_s": 0.8,
                 "double_support_s": 0.2, "initial_double_support_s": 1.0, "final_double_support_s": 1.2},
        "com_height_m": 0.7,
        "generator": {"type": "extended_capture_point"}
    })
}

fn request(v: Value) -> SizingRequest {
    serde_json::from_value(v).unwrap()
}

fn sizing(c: &mut Criterion) {
    let table2: Vec<Value> = ["l_", "r_"]
        .iter()
        .flat_map(|side| TABLE2.iter().map(move |(j, a)| json!({"joints": [format!("{side}{j}")], "actuator": a})))
        .collect();
    let all = json!({"plan": walk(), "joints": table2, "series": false});
    let motor = |torque: f64, speed: f64| {
        json!({"kind": "rotary_servo", "id": "motor", "name": "motor",
               "ratings": [{"supply_v": 48.0, "stall_torque_nm": torque, "no_load_speed_radps": speed}]})
    };
    let leg = json!({"plan": walk(), "recommend": false, "series": false, "joints": [
        {"joints": ["l_hip_yaw"], "actuator": "forrest_hip_1"},
        {"joints": ["l_hip_roll"], "actuator": "forrest_hip_2"},
        {"joints": ["l_hip_pitch"], "actuator": "forrest_hip_3"},
        {"joints": ["l_knee"], "drive": {"type": "ball_screw_knee"}, "actuator": motor(1.3, 500.0)},
        {"joints": ["l_ankle_pitch", "l_ankle_roll"], "drive": {"type": "parallel_ankle"}, "actuator": motor(8.5, 60.0)}
    ]});
    // The loads of the 10 s walk, from one full sizing with series.
    let full: SizingResponse =
        size_actuators(request(json!({"plan": walk(), "recommend": false})), &Ctx::detached()).unwrap();
    let n = full.samples;
    let names: Vec<String> = full.joints.iter().map(|g| g.joints[0].clone()).collect();
    let column = |f: &dyn Fn(&gaitlab_core::api::sizing::JointSizingOut) -> &Vec<f64>| -> Vec<Vec<f64>> {
        (0..n).map(|k| full.joints.iter().map(|g| f(g)[k]).collect()).collect()
    };
    let effort = column(&|g| &g.joint_effort.as_ref().unwrap()[0]);
    let velocity = column(&|g| &g.joint_speed.as_ref().unwrap()[0]);
    let loads = json!({"loads": {"dt_s": full.dt_s, "joints": names, "effort": effort, "velocity": velocity},
                       "joints": table2_for(&names), "series": false});

    let mut group = c.benchmark_group(format!("sizing/forrest_10s_{n}_samples"));
    group.sample_size(10);
    for (label, v) in [("all_joints_table2", all), ("left_leg_drives", leg), ("given_loads", loads)] {
        let req = request(v);
        group.bench_function(label, |b| b.iter(|| size_actuators(black_box(req.clone()), &Ctx::detached()).unwrap()));
    }
    group.finish();
}

fn table2_for(names: &[String]) -> Vec<Value> {
    names
        .iter()
        .map(|n| {
            let actuator = TABLE2.iter().find(|(j, _)| n.ends_with(j)).unwrap().1;
            json!({"joints": [n], "actuator": actuator})
        })
        .collect()
}

criterion_group!(benches, sizing);
criterion_main!(benches);
