//! Every way a parallelogram-biped request can be wrong gets a 422 problem
//! pointing at the field — through core, the HTTP server and the WASM
//! bundle alike.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use gaitlab_tests::{Call, Rejection, assert_rejections, call_core};
use serde_json::{Value, json};

fn configuration() -> Value {
    json!({"x_p_m": 0.02, "v_z_m": 0.09, "x_t_m": 0.01})
}

fn with(mut base: Value, key: &str, value: Value) -> Value {
    base[key] = value;
    base
}

fn preset_model() -> Value {
    call_core(&Call { op: "parallelogram_preset".into(), arg: Value::Null }).body["model"].clone()
}

fn model_with(path: &[&str], value: Value) -> Value {
    let mut m = preset_model();
    let mut at = &mut m;
    for p in &path[..path.len() - 1] {
        at = &mut at[*p];
    }
    at[path[path.len() - 1]] = value;
    m
}

fn gait(key: &str, value: Value) -> Value {
    with(json!({"steps": 1, "dt_s": 0.1, "points": false}), key, value)
}

#[test]
fn every_parallelogram_rejection_points_at_its_field_on_all_three_paths() {
    let cases: Vec<Rejection> = vec![
        ("configuration: x_p missing", "parallelogram_configuration", json!({"v_z_m": 0.09, "x_t_m": 0.0}), "/x_p_m"),
        (
            "configuration: x_p a string",
            "parallelogram_configuration",
            with(configuration(), "x_p_m", json!("far")),
            "/x_p_m",
        ),
        (
            "configuration: slope vertical",
            "parallelogram_configuration",
            with(configuration(), "slope_rad", json!(1.6)),
            "/slope_rad",
        ),
        (
            "configuration: CoG unreachable",
            "parallelogram_configuration",
            with(configuration(), "x_t_m", json!(0.5)),
            "/x_t_m",
        ),
        (
            "configuration: foot out of reach",
            "parallelogram_configuration",
            json!({"x_p_m": 0.5, "v_z_m": 0.09, "x_t_m": 0.1}),
            "/x_p_m",
        ),
        (
            "configuration: unknown method",
            "parallelogram_configuration",
            with(configuration(), "method", json!("newton")),
            "/method",
        ),
        (
            "configuration: unknown field",
            "parallelogram_configuration",
            with(configuration(), "x_q_m", json!(0.0)),
            "/x_q_m",
        ),
        (
            "configuration: negative mass",
            "parallelogram_configuration",
            with(configuration(), "model", model_with(&["masses_kg", "z"], json!(-0.1))),
            "/model/masses_kg/z",
        ),
        (
            "configuration: zero lever",
            "parallelogram_configuration",
            with(configuration(), "model", model_with(&["dimensions_m", "l"], json!(0.0))),
            "/model/dimensions_m/l",
        ),
        (
            "configuration: angle range reversed",
            "parallelogram_configuration",
            with(configuration(), "model", model_with(&["angle_range_rad"], json!([0.5, 0.2]))),
            "/model/angle_range_rad/1",
        ),
        (
            "configuration: zero sole",
            "parallelogram_configuration",
            with(configuration(), "model", model_with(&["sole_length_m"], json!(0.0))),
            "/model/sole_length_m",
        ),
        (
            "forward: coordinate missing",
            "parallelogram_forward",
            json!({"coordinates": {"alpha_rad": 0.0, "beta_rad": 0.0, "v_l_m": 0.05}}),
            "/coordinates/v_p_m",
        ),
        (
            "forward: slope vertical",
            "parallelogram_forward",
            json!({"coordinates": {"alpha_rad": 0.0, "beta_rad": 0.0, "v_l_m": 0.05, "v_p_m": 0.05}, "slope_rad": -2.0}),
            "/slope_rad",
        ),
        ("gait: zero step", "parallelogram_gait", gait("step_length_m", json!(0.0)), "/step_length_m"),
        ("gait: negative lift", "parallelogram_gait", gait("step_height_m", json!(-0.01)), "/step_height_m"),
        ("gait: no steps", "parallelogram_gait", gait("steps", json!(0)), "/steps"),
        ("gait: too many steps", "parallelogram_gait", gait("steps", json!(101)), "/steps"),
        (
            "gait: zero lift phase",
            "parallelogram_gait",
            gait("phase_durations_s", json!([1, 0, 2, 2, 2, 2])),
            "/phase_durations_s",
        ),
        (
            "gait: five phases",
            "parallelogram_gait",
            gait("phase_durations_s", json!([1, 2, 2, 2, 2])),
            "/phase_durations_s",
        ),
        ("gait: too many samples", "parallelogram_gait", gait("dt_s", json!(1e-6)), "/dt_s"),
        ("gait: slope vertical", "parallelogram_gait", gait("slope_rad", json!(1.6)), "/slope_rad"),
        ("gait: no friction", "parallelogram_gait", gait("friction_coefficient", json!(0.0)), "/friction_coefficient"),
        ("gait: unknown swing foot", "parallelogram_gait", gait("first_swing", json!("middle")), "/first_swing"),
        (
            "gait: unknown ankle servo",
            "parallelogram_gait",
            gait("actuators", json!({"ankle": "hitec_hs9999"})),
            "/actuators/ankle",
        ),
        (
            "gait: a servo as the linear actuator",
            "parallelogram_gait",
            gait("actuators", json!({"linear": "hitec_hs645mg"})),
            "/actuators/linear",
        ),
        (
            "gait: safety factor below 1",
            "parallelogram_gait",
            gait("actuators", json!({"safety_factor": 0.5})),
            "/actuators/safety_factor",
        ),
        (
            "gait: invalid model",
            "parallelogram_gait",
            gait("model", model_with(&["stroke_range_m"], json!([0.1, 0.0]))),
            "/model/stroke_range_m/1",
        ),
        ("turn: no angle", "parallelogram_turn", json!({"angle_rad": 0.0}), "/angle_rad"),
        ("turn: more than half a turn", "parallelogram_turn", json!({"angle_rad": 4.0}), "/angle_rad"),
        ("turn: no time", "parallelogram_turn", json!({"duration_s": 0.0}), "/duration_s"),
        (
            "turn: ramp too long",
            "parallelogram_turn",
            json!({"profile": {"type": "trapezoid", "ramp_s": 1.5}}),
            "/profile/ramp_s",
        ),
        ("turn: unknown profile", "parallelogram_turn", json!({"profile": {"type": "bang_bang"}}), "/profile/type"),
        ("turn: too many samples", "parallelogram_turn", json!({"dt_s": 1e-6}), "/dt_s"),
        ("turn: negative lift", "parallelogram_turn", json!({"lift_m": -0.01}), "/lift_m"),
        ("turn: zero track", "parallelogram_turn", json!({"track_m": 0.0}), "/track_m"),
        ("turn: zero sole width", "parallelogram_turn", json!({"sole_width_m": 0.0}), "/sole_width_m"),
        ("turn: zero pad", "parallelogram_turn", json!({"pad_radius_m": 0.0}), "/pad_radius_m"),
        ("turn: no friction", "parallelogram_turn", json!({"friction_coefficient": -1.0}), "/friction_coefficient"),
        ("turn: zero inertia", "parallelogram_turn", json!({"yaw_inertia_kg_m2": 0.0}), "/yaw_inertia_kg_m2"),
        ("turn: unknown servo", "parallelogram_turn", json!({"actuator": "hitec_hs1"}), "/actuator"),
        ("turn: safety factor below 1", "parallelogram_turn", json!({"safety_factor": 0.9}), "/safety_factor"),
        ("turn: slope vertical", "parallelogram_turn", json!({"slope_rad": 1.6}), "/slope_rad"),
        // Issue 10: accepted (forward outside the stroke, an array for the
        // request, friction no sole has), pointed at the wrong field
        // (x_P at /x_t_m), or infeasible with no field at all.
        (
            "forward: v_L outside the stroke",
            "parallelogram_forward",
            json!({"coordinates": {"alpha_rad": 0.0, "beta_rad": 0.0, "v_l_m": -10.0, "v_p_m": 0.05}}),
            "/coordinates/v_l_m",
        ),
        (
            "forward: β outside the servo's range",
            "parallelogram_forward",
            json!({"coordinates": {"alpha_rad": 0.0, "beta_rad": -1.2, "v_l_m": 0.05, "v_p_m": 0.05}}),
            "/coordinates/beta_rad",
        ),
        (
            "forward: coordinates an array",
            "parallelogram_forward",
            json!({"coordinates": [0.0, 0.0, 0.05, 0.05]}),
            "/coordinates",
        ),
        ("turn: an array of nulls", "parallelogram_turn", json!([null, null]), ""),
        ("turn: profile an array", "parallelogram_turn", json!({"profile": ["trapezoid", 0.1]}), "/profile"),
        (
            "turn: a string ramp",
            "parallelogram_turn",
            json!({"profile": {"type": "trapezoid", "ramp_s": "slow"}}),
            "/profile/ramp_s",
        ),
        (
            "turn: friction of 100",
            "parallelogram_turn",
            json!({"friction_coefficient": 100.0}),
            "/friction_coefficient",
        ),
        ("turn: dt above a second", "parallelogram_turn", json!({"dt_s": 1.5}), "/dt_s"),
        ("gait: dt above a second", "parallelogram_gait", gait("dt_s", json!(1.5)), "/dt_s"),
        (
            "configuration: x_P of 1e308",
            "parallelogram_configuration",
            with(configuration(), "x_p_m", json!(1e308)),
            "/x_p_m",
        ),
        (
            "configuration: base too high for the left stroke",
            "parallelogram_configuration",
            with(configuration(), "v_z_m", json!(0.5)),
            "/v_z_m",
        ),
        (
            "configuration: right foot lifted beyond its stroke",
            "parallelogram_configuration",
            with(configuration(), "y_p_m", json!(0.08)),
            "/y_p_m",
        ),
        ("gait: base too high", "parallelogram_gait", gait("base_height_m", json!(0.2)), "/base_height_m"),
        ("gait: step too long", "parallelogram_gait", gait("step_length_m", json!(0.3)), "/step_length_m"),
    ];
    assert_rejections(&cases);
}

#[test]
fn infeasible_gait_names_the_step_phase_and_coordinate() {
    // A 0.3 m step is beyond a 0.1 m lever: the problem says where and why.
    let answer = call_core(&Call { op: "parallelogram_gait".into(), arg: gait("step_length_m", json!(0.3)) });
    assert_eq!(answer.status, 422, "{}", answer.body);
    assert_eq!(answer.body["code"], "infeasible");
    let detail = answer.body["detail"].as_str().unwrap();
    assert!(detail.starts_with("step 1, phase "), "{detail}");
    assert!(detail.contains("outside its range") || detail.contains("cannot be reached"), "{detail}");
    // Issue 10: infeasible problems had no field; this one is the step length's.
    assert_eq!(answer.body["errors"][0]["pointer"], "/step_length_m", "{}", answer.body);
}
