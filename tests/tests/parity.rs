//! Server/WASM parity (ARCHITECTURE.md, invariant 2): the same requests through
//! the HTTP server and through the WASM bundle in Node give equal answers —
//! status, shape and strings exactly, numbers within 1e-12 relative (the
//! two builds may round transcendental functions differently; the JSON
//! text is produced by the same code), relative to each series' largest
//! magnitude: a 0.001 rad entry of a joint-angle series carries the
//! round-off of the O(1) quantities it is computed from, and accelerations
//! differenced at dt = 5 ms carry 1/dt² = 4e4 times the angles' round-off.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use gaitlab_server::Config;
use gaitlab_tests::{Call, TestServer, call_core, call_wasm, deterministic, json_diff_with, repo_root};
use serde_json::{Value, json};

/// Fields computed by differencing sampled values at dt = 5 ms: their
/// build-to-build differences are the samples' round-off times 2/dt (rates)
/// or 4/dt² (accelerations, and what is computed from them), so they are
/// held to 1e-12 times those factors (4e-10 and 1.6e-7), still far below
/// any physical difference. `(prefix, relative, absolute)`.
const LOOSER: [(&str, f64, f64); 24] = [
    ("/joints/qd", 4e-10, 1e-15),
    ("/joints/qdd", 1.6e-7, 1e-15),
    // The multibody ZMP, the inverse dynamics and the sizing are computed
    // from the joint accelerations.
    ("/zmp_m", 1.6e-7, 1e-15),
    ("/distance_m", 1.6e-7, 1e-15),
    ("/max_distance_m", 1.6e-7, 1e-15),
    ("/rms_distance_m", 1.6e-7, 1e-15),
    ("/effort", 1.6e-7, 1e-15),
    ("/peaks", 1.6e-7, 1e-15),
    // The feet's share in double support is an interior-point solve
    // stopped at a 1e-9 scaled tolerance: two builds may stop an iteration
    // apart, so forces (~300 N), moments, CoPs and friction ratios agree
    // to that tolerance times the force scale, 1e-6, not to round-off.
    ("/left_foot", 1e-6, 1e-6),
    ("/right_foot", 1e-6, 1e-6),
    // The sizing groups of the calls below, one entry each (the gait
    // plan's `/joints` is an object, not an array, and stays at 1e-12).
    ("/joints/0", 1.6e-7, 1e-15),
    ("/joints/1", 1.6e-7, 1e-15),
    ("/joints/2", 1.6e-7, 1e-15),
    ("/joints/3", 1.6e-7, 1e-15),
    ("/energy", 1.6e-7, 1e-15),
    ("/cost_of_transport", 1.6e-7, 1e-15),
    // The base wrench residual is round-off itself (~1e-11 N): the builds
    // agree on its size, not its digits.
    ("/max_base_residual", 0.0, 1e-9),
    // The parallelogram gait's rates and accelerations are central
    // differences at its dt (0.05 s below: factors 40 and 1600 on the
    // angles' round-off, inside the bounds above), and its loads and
    // sizing are computed from them.
    ("/rates", 4e-10, 1e-15),
    ("/accelerations", 1.6e-7, 1e-15),
    ("/loads", 1.6e-7, 1e-15),
    ("/peak_loads", 1.6e-7, 1e-15),
    ("/friction_needed", 1.6e-7, 1e-15),
    ("/max_friction_needed", 1.6e-7, 1e-15),
    ("/sizing", 1.6e-7, 1e-15),
];

fn calls() -> Vec<Call> {
    let call = |op: &str, arg: Value| Call { op: op.into(), arg };
    let forrest = serde_json::to_value(gaitlab_core::api::get_robot("forrest").unwrap()).unwrap();
    let urdf = std::fs::read_to_string(repo_root().join("tests/data/biped12.urdf")).unwrap();
    let import =
        json!({"urdf": urdf, "feet": [{"side": "left", "link": "l_sole"}, {"side": "right", "link": "r_sole"}]});
    let imported = gaitlab_tests::call_core(&call("import_urdf", import.clone())).body["model"].clone();
    let forrest_walk = json!({
        "robot": {"preset": "forrest"},
        "walk": {"steps": 3, "step_length_m": 0.2, "step_width_m": 0.24, "single_support_s": 0.8, "double_support_s": 0.2},
        "com_height_m": 0.7,
        "generator": {"type": "extended_capture_point"}
    });
    let mut bad_model = forrest.clone();
    bad_model["links"][0]["mass_kg"] = json!(-2.0);
    bad_model["joints"][1]["axis"] = json!([0.0, 0.0, 0.0]);
    let mut calls = vec![
        call("health", Value::Null),
        call("list_robots", Value::Null),
        call("get_robot", json!("forrest")),
        call("get_robot", json!("itu-biped")),
        call("get_robot", json!("atlas")),
        call(
            "forward_kinematics",
            json!({
                "robot": {"preset": "forrest"},
                "joint_positions": {"l_hip_pitch": 0.4, "l_knee": -0.9, "l_ankle_pitch": 0.5, "r_hip_roll": 0.1, "r_ankle_roll": -0.1},
                "base": {"xyz_m": [0.1, -0.05, 0.9], "rpy_rad": [0.02, -0.03, 0.7]},
                "contact": ["right"],
                "com_jacobian": true
            }),
        ),
        call(
            "forward_kinematics",
            json!({"robot": {"preset": "itu-biped"}, "joint_positions": {"l_knee": 3.0}, "com_jacobian": true}),
        ),
        call("forward_kinematics", json!({"robot": {"model": forrest}, "joint_positions": {"r_knee": -0.3}})),
        call("forward_kinematics", json!({"robot": {"model": bad_model}})),
        call("forward_kinematics", json!({"robot": {"preset": "forrest"}, "joint_positions": {"l_knee": "bent"}})),
        call("import_urdf", import),
        call(
            "forward_kinematics",
            json!({"robot": {"model": imported}, "joint_positions": {"l_knee": 0.7}, "com_jacobian": true}),
        ),
    ];
    // Every generator on a turning FORREST walk.
    for g in ["lipm", "preview_control", "capture_point", "extended_capture_point", "zmp_qp"] {
        calls.push(call(
            "gait_plan",
            json!({
                "robot": {"preset": "forrest"},
                "walk": {"steps": 4, "step_length_m": 0.2, "step_width_m": 0.24, "turn_rad": 0.1,
                         "single_support_s": 0.8, "double_support_s": 0.2},
                "com_height_m": 0.7,
                "generator": {"type": g}
            }),
        ));
    }
    // The CSV plan: its cells compared as numbers (below), to the JSON
    // plan's strict tolerance (no joints, whose rates have looser bounds).
    calls.push(call(
        "gait_plan_csv",
        json!({
            "robot": {"preset": "itu-biped"},
            "walk": {"steps": 2, "step_length_m": 0.3, "step_width_m": 0.065, "single_support_s": 0.8, "double_support_s": 0.2},
            "com_height_m": 0.45, "step_height_m": 0.075, "generator": {"type": "preview_control"}
        }),
    ));
    calls.extend([
        // An unreachable step, CoM IK through a plan, CoM IK on its own.
        call(
            "gait_plan",
            json!({"robot": {"preset": "forrest"}, "walk": {"steps": 2, "step_length_m": 2.0, "step_width_m": 0.24,
                   "single_support_s": 0.8, "double_support_s": 0.2}, "com_height_m": 0.7}),
        ),
        call(
            "gait_plan",
            json!({
                "robot": {"preset": "itu-biped"},
                "walk": {"steps": 3, "step_length_m": 0.3, "step_width_m": 0.065, "single_support_s": 0.8, "double_support_s": 0.2},
                "com_height_m": 0.45, "step_height_m": 0.075, "generator": {"type": "lipm"}, "com_ik": {"method": "ccgd"}
            }),
        ),
        call(
            "com_ik",
            json!({"robot": {"preset": "forrest"}, "ik": {"method": "newton"}, "left_sole": {"xyz_m": [0.0, 0.12, 0.0]},
                   "right_sole": {"xyz_m": [0.1, -0.12, 0.0], "rpy_rad": [0.0, 0.0, 0.2]},
                   "com_m": [[0.03, 0.0, 0.7], [0.05, -0.03, 0.69]]}),
        ),
        call(
            "com_ik",
            json!({"robot": {"preset": "forrest"}, "ik": {"method": "ccgd"}, "left_sole": {"xyz_m": [0.0, 0.12, 0.0]},
                   "right_sole": {"xyz_m": [0.0, -0.12, 0.0]}, "com_m": [[0.0, 0.0, 0.95]]}),
        ),
        // Stability, each endpoint.
        call("zmp_check", json!({"plan": forrest_walk.clone(), "required_margin_m": 0.02})),
        call("multibody_zmp", json!({"plan": forrest_walk.clone()})),
        call(
            "static_check",
            json!({"pose": {"robot": {"preset": "itu-biped"},
                            "joint_positions": {"l_knee": 0.5, "r_knee": 0.5, "l_hip_pitch": -0.25, "r_hip_pitch": -0.25}},
                   "slope_rad": -0.1}),
        ),
        call(
            "push_test",
            json!({"plan": forrest_walk.clone(), "push": {"impulse_ns": 8.0, "direction_rad": 0.3, "t_s": 1.7}, "find_limit": true}),
        ),
        call(
            "ft_zmp",
            json!({"setup": {"left_sensor": {"xyz_m": [0.01, 0.0, 0.04], "rpy_rad": [0.0, 0.1, 0.0]},
                             "left_sole": {"xyz_m": [0.1, 0.1, 0.0], "rpy_rad": [0.0, 0.0, 0.3]}, "mu": 0.6},
                   "readings": [{"left": {"force_n": [10.0, -4.0, 200.0], "torque_nm": [1.0, -2.0, 0.3]}},
                                {"right": {"force_n": [0.0, 0.0, 0.5], "torque_nm": [0.0, 0.0, 0.0]}}]}),
        ),
        call(
            "ft_zmp_csv",
            json!({"csv": "t_s,left_fx_n,left_fy_n,left_fz_n,left_mx_nm,left_my_nm,left_mz_nm,right_fx_n,right_fy_n,right_fz_n,right_mx_nm,right_my_nm,right_mz_nm\n0,1,0,120,0.5,-2,0,0,0,80,0,1,0\n0.005,2,0,140,0.4,-2.5,0,0,0,60,0,1.2,0\n",
                   "query": {"sensor_height_m": 0.03, "left_y_m": 0.12, "right_y_m": -0.12, "mu": 0.8}}),
        ),
        // Inverse dynamics, the catalogue, sizing and drives.
        call("inverse_dynamics", json!({"plan": forrest_walk.clone()})),
        call(
            "rnea",
            json!({"robot": {"preset": "forrest"}, "gravity_mps2": 9.81, "states": [
                {"joint_positions": {"l_hip_pitch": -0.4, "l_knee": 0.8, "r_ankle_roll": 0.1},
                 "joint_velocities": {"l_knee": 1.5, "r_hip_yaw": -0.5}, "joint_accelerations": {"l_knee": -4.0}},
                {"external_wrenches": [{"link": "l_sole", "force_n": [5.0, 0.0, 150.0], "moment_nm": [0.0, 2.0, 0.0]}]}
            ]}),
        ),
        call(
            "rnea",
            json!({"robot": {"model": imported.clone()}, "base": "floating", "states": [
                {"joint_positions": {"l_knee": 0.6, "r_hip_pitch": -0.3}, "joint_velocities": {"l_knee": 2.0},
                 "base_motion": {"xyz_m": [0.2, 0.1, 0.7], "quat_xyzw": [0.0, 0.0, 0.3826834323650898, 0.9238795325112867],
                                 "linear_velocity_mps": [0.4, 0.0, 0.05], "angular_velocity_radps": [0.0, 0.2, 0.1],
                                 "linear_acceleration_mps2": [0.5, -0.2, 1.0], "angular_acceleration_radps2": [0.3, 0.0, -0.1]},
                 "external_wrenches": [{"link": "r_sole", "force_n": [0.0, 0.0, 200.0]}]}
            ]}),
        ),
        call(
            "mass_matrix",
            json!({"robot": {"model": imported.clone()}, "base": "floating", "gravity_mps2": 3.7, "states": [
                {"joint_positions": {"l_knee": 0.6, "r_hip_pitch": -0.3}, "joint_velocities": {"l_knee": 2.0, "r_knee": -1.0},
                 "base_motion": {"xyz_m": [0.2, 0.1, 0.7], "rpy_rad": [0.1, -0.2, 0.8],
                                 "linear_velocity_mps": [0.4, 0.0, 0.05], "angular_velocity_radps": [0.0, 0.2, 0.1]}}
            ]}),
        ),
        call("mass_matrix", json!({"robot": {"preset": "itu-biped"}, "states": [{"joint_positions": {"l_knee": 0.4}}, {}]})),
        call(
            "jacobian",
            json!({"robot": {"model": imported.clone()}, "link": "l_sole", "reference": "world", "base": "floating", "states": [
                {"joint_positions": {"l_knee": 0.6, "l_hip_pitch": -0.3}, "base_pose": {"xyz_m": [0.2, 0.1, 0.7], "rpy_rad": [0.1, -0.2, 0.8]}},
                {"joint_positions": {"l_knee": 0.2}}
            ]}),
        ),
        call("jacobian", json!({"robot": {"preset": "forrest"}, "link": "r_calf", "reference": "local",
                                "states": [{"joint_positions": {"r_knee": 0.9, "r_hip_roll": 0.1}}]})),
        call("rnea", json!({"robot": {"preset": "forrest"}, "base": "floating",
                            "states": [{"base_motion": {"quat_xyzw": [0.0, 0.0, 0.0, 0.5]}}]})),
        call("list_actuators", Value::Null),
        call(
            "size_actuators",
            json!({"plan": forrest_walk.clone(), "safety_factor": 1.5, "joints": [
                {"joints": ["l_knee"], "actuator": "forrest_knee"},
                {"joints": ["r_knee"], "drive": {"type": "ball_screw_knee"},
                 "actuator": {"kind": "rotary_servo", "id": "knee_motor", "name": "knee motor",
                              "ratings": [{"supply_v": 48.0, "stall_torque_nm": 1.3, "no_load_speed_radps": 500.0}]}},
                {"joints": ["l_ankle_pitch", "l_ankle_roll"], "drive": {"type": "parallel_ankle"},
                 "actuator": {"kind": "rotary_servo", "id": "ankle_motor", "name": "ankle motor",
                              "ratings": [{"supply_v": 48.0, "stall_torque_nm": 8.5, "no_load_speed_radps": 60.0}]}},
                {"joints": ["l_hip_roll"]}
            ]}),
        ),
        call(
            "size_actuators",
            json!({"loads": {"dt_s": 0.01, "joints": ["link"], "effort": [[5.0], [12.0], [8.0]], "velocity": [[0.0], [0.01], [0.0]]},
                   "joints": [{"joints": ["link"], "drive": {"type": "linear_link"}, "actuator": "actuonix_l12_100_210"}],
                   "supply_v": 6.0}),
        ),
        call("evaluate_drive", json!({"drive": {"type": "ball_screw_knee"}, "samples": 51, "actuator": "hitec_hs645mg"})),
        call(
            "evaluate_drive",
            json!({"drive": {"type": "parallel_ankle"}, "range": [-0.5, 0.5], "samples": 5,
                   "actuator_limits": {"effort": 8.5, "speed": 42.0}}),
        ),
        call("parallelogram_preset", Value::Null),
        call(
            "parallelogram_configuration",
            json!({"x_p_m": 0.03, "v_z_m": 0.09, "x_t_m": 0.015, "slope_rad": 0.1396, "method": "two_pass"}),
        ),
        call(
            "parallelogram_configuration",
            json!({"x_p_m": 0.03, "y_p_m": -0.02, "v_z_m": 0.07, "x_t_m": 0.03, "slope_rad": -0.1396,
                   "support": "right", "method": "exact"}),
        ),
        call("parallelogram_configuration", json!({"x_p_m": 0.5, "v_z_m": 0.09, "x_t_m": 0.1})),
        call(
            "parallelogram_forward",
            json!({"coordinates": {"alpha_rad": 0.2, "beta_rad": -1.2, "v_l_m": 0.05, "v_p_m": 0.05}, "slope_rad": 0.1}),
        ),
        call("parallelogram_gait", json!({"steps": 1, "dt_s": 0.05, "slope_rad": 0.1396, "points": false})),
        call("parallelogram_turn", json!({"profile": {"type": "trapezoid", "ramp_s": 0.1}, "slope_rad": 0.1})),
    ]);
    calls
}

/// A CSV reply as rows of cells, each a number where it parses as one, so
/// that the comparison holds the numbers to their tolerances; any other
/// reply as it is.
fn cells(v: Value) -> Value {
    match v {
        Value::String(text) if text.contains(',') => text
            .lines()
            .map(|row| {
                row.split(',')
                    .map(|c| {
                        c.parse::<f64>().ok().and_then(serde_json::Number::from_f64).map_or(json!(c), Value::Number)
                    })
                    .collect::<Value>()
            })
            .collect(),
        other => other,
    }
}

#[test]
fn server_and_wasm_give_equal_answers() {
    let calls = calls();
    let server = TestServer::start(Config::default());
    let wasm = call_wasm(&calls);
    assert_eq!(wasm.len(), calls.len());
    for (call, w) in calls.iter().zip(&wasm) {
        let http = server.call(call);
        assert_eq!(http.status, w.status, "{}: HTTP {} vs WASM {}", call.op, http.body, w.body);
        let (h, w) = (cells(deterministic(http.body.clone())), cells(deterministic(w.body.clone())));
        if let Some(d) = json_diff_with(&h, &w, 1e-12, 1e-15, &LOOSER) {
            panic!("{}: HTTP and WASM differ at {d}", call.op);
        }
        // The server is a shell around core: its answers are core's, exactly.
        let core = call_core(call);
        assert_eq!((http.status, h), (core.status, cells(deterministic(core.body))), "{}", call.op);
    }
    // The list covers successes and failures, and every operation.
    assert!(wasm.iter().any(|a| a.status == 422) && wasm.iter().any(|a| a.status == 404));
    for op in gaitlab_core::api::OPERATIONS {
        assert!(calls.iter().any(|c| c.op == op.name), "parity does not cover {}", op.name);
    }
}
