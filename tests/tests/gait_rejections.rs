//! Every way a gait request can be wrong gets a 422 problem pointing at
//! the field — through core, the HTTP server and the WASM bundle alike.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use gaitlab_tests::{Rejection, assert_rejections};
use serde_json::{Value, json};

fn walk() -> Value {
    json!({"steps": 4, "step_length_m": 0.2, "step_width_m": 0.24, "single_support_s": 0.8, "double_support_s": 0.2})
}

fn request(patch: impl FnOnce(&mut Value)) -> Value {
    let mut r = json!({"robot": {"preset": "forrest"}, "walk": walk(), "com_height_m": 0.7});
    patch(&mut r);
    r
}

fn footsteps() -> Value {
    json!({
        "initial_left": {"x_m": 0.0, "y_m": 0.12},
        "initial_right": {"x_m": 0.0, "y_m": -0.12},
        "steps": [
            {"side": "right", "x_m": 0.2, "y_m": -0.12, "liftoff_s": 1.0, "touchdown_s": 1.8},
            {"side": "left", "x_m": 0.4, "y_m": 0.12, "liftoff_s": 2.0, "touchdown_s": 2.8}
        ],
        "end_s": 3.8
    })
}

#[test]
fn every_gait_rejection_points_at_its_field_on_all_three_paths() {
    let cases: Vec<(&str, Value, &str)> = vec![
        ("zero single support", request(|r| r["walk"]["single_support_s"] = json!(0.0)), "/walk/single_support_s"),
        ("negative double support", request(|r| r["walk"]["double_support_s"] = json!(-0.1)), "/walk/double_support_s"),
        ("no steps", request(|r| r["walk"]["steps"] = json!(0)), "/walk/steps"),
        ("unreachable step", request(|r| r["walk"]["step_length_m"] = json!(2.0)), "/walk/step_length_m"),
        ("CoM above straight legs", request(|r| r["com_height_m"] = json!(0.9)), "/com_height_m"),
        ("non-positive dt", request(|r| r["dt_s"] = json!(0.0)), "/dt_s"),
        ("too many samples", request(|r| r["dt_s"] = json!(1e-5)), "/dt_s"),
        (
            // At dt = 0.5 s the 0.2 s double support rounds to no sample.
            "a phase shorter than dt",
            request(|r| {
                r["dt_s"] = json!(0.5);
                r["walk"]["initial_double_support_s"] = json!(2.0);
                r["walk"]["final_double_support_s"] = json!(2.0);
            }),
            "/walk/double_support_s",
        ),
        (
            "initial double support under 4 samples",
            request(|r| r["dt_s"] = json!(0.3)),
            "/walk/initial_double_support_s",
        ),
        (
            "non-increasing times",
            request(|r| {
                r.as_object_mut().unwrap().remove("walk");
                let mut f = footsteps();
                f["steps"][1]["liftoff_s"] = json!(1.5);
                r["footsteps"] = f;
            }),
            "/footsteps/steps/1/liftoff_s",
        ),
        (
            "touch-down before lift-off",
            request(|r| {
                r.as_object_mut().unwrap().remove("walk");
                let mut f = footsteps();
                f["steps"][0]["touchdown_s"] = json!(0.9);
                r["footsteps"] = f;
            }),
            "/footsteps/steps/0/touchdown_s",
        ),
        (
            "end before the last touch-down",
            request(|r| {
                r.as_object_mut().unwrap().remove("walk");
                let mut f = footsteps();
                f["end_s"] = json!(2.5);
                r["footsteps"] = f;
            }),
            "/footsteps/end_s",
        ),
        ("walk and footsteps", request(|r| r["footsteps"] = footsteps()), "/footsteps"),
        ("neither walk nor footsteps", request(|r| drop(r.as_object_mut().unwrap().remove("walk"))), "/walk"),
        ("unknown generator", request(|r| r["generator"] = json!({"type": "magic"})), "/generator/type"),
        (
            "QP margin larger than the soles",
            request(|r| r["generator"] = json!({"type": "zmp_qp", "margin_m": 0.2})),
            "/generator/margin_m",
        ),
        (
            "bad preview horizon",
            request(|r| r["generator"] = json!({"type": "preview_control", "preview_horizon_s": -1.0})),
            "/generator/preview_horizon_s",
        ),
        // Issue 10: these pointed at /walk/initial_double_support_s and /generator.
        ("a huge dt", request(|r| r["dt_s"] = json!(1e308)), "/dt_s"),
        ("dt above a second", request(|r| r["dt_s"] = json!(1.5)), "/dt_s"),
        ("a phase shorter than dt names dt too", request(|r| r["dt_s"] = json!(0.3)), "/dt_s"),
        (
            "a preview horizon of 1e6 s",
            request(|r| r["generator"] = json!({"type": "preview_control", "preview_horizon_s": 1e6})),
            "/generator/preview_horizon_s",
        ),
        ("a huge gravity", request(|r| r["gravity_mps2"] = json!(1e308)), "/gravity_mps2"),
        (
            "a string inside the generator",
            request(|r| r["generator"] = json!({"type": "zmp_qp", "margin_m": "wide"})),
            "/generator/margin_m",
        ),
        (
            "an array for the generator",
            request(|r| r["generator"] = json!(["preview_control", 1.6, 1.0, 1e-6])),
            "/generator",
        ),
        ("an array for the walk", request(|r| r["walk"] = json!([4, 0.2, 0.24, 0.8, 0.2])), "/walk"),
    ];
    let mut cases: Vec<Rejection> =
        cases.into_iter().map(|(name, arg, pointer)| (name, "gait_plan", arg, pointer)).collect();
    // CoM IK: through the gait plan and on its own.
    let ik = |patch: &dyn Fn(&mut Value)| {
        let mut r = json!({"robot": {"preset": "forrest"}, "ik": {"method": "newton"}, "left_sole": {"xyz_m": [0.0, 0.12, 0.0]},
                           "right_sole": {"xyz_m": [0.0, -0.12, 0.0]}, "com_m": [[0.03, 0.0, 0.7]]});
        patch(&mut r);
        r
    };
    let more: Vec<(&str, &str, Value, &str)> = vec![
        (
            "gait with a zero Newton tolerance",
            "gait_plan",
            request(|r| r["com_ik"] = json!({"method": "newton", "tolerance_m": 0.0})),
            "/com_ik/tolerance_m",
        ),
        ("gait with no CoM height", "gait_plan", request(|r| r["com_height_m"] = json!(0.0)), "/com_height_m"),
        ("gait with a negative lift", "gait_plan", request(|r| r["step_height_m"] = json!(-0.01)), "/step_height_m"),
        (
            "gait with a zero ramp-in",
            "gait_plan",
            request(|r| r["generator"] = json!({"type": "extended_capture_point", "ramp_in_s": 0.0})),
            "/generator/ramp_in_s",
        ),
        (
            "gait with a negative initial CoM height",
            "gait_plan",
            request(|r| r["generator"] = json!({"type": "extended_capture_point", "initial_com_height_m": -0.7})),
            "/generator/initial_com_height_m",
        ),
        (
            "gait with a bad CCGD step",
            "gait_plan",
            request(|r| r["com_ik"] = json!({"method": "ccgd", "step_m": 0.0})),
            "/com_ik/step_m",
        ),
        (
            "CoM target above reach",
            "com_ik",
            ik(&|r| r["com_m"] = json!([[0.03, 0.0, 0.7], [0.03, 0.0, 0.95]])),
            "/com_m/1",
        ),
        ("no CoM targets", "com_ik", ik(&|r| r["com_m"] = json!([])), "/com_m"),
        ("unknown IK method", "com_ik", ik(&|r| r["ik"] = json!({"method": "magic"})), "/ik/method"),
        (
            "non-finite sole",
            "com_ik",
            ik(&|r| r["left_sole"] = json!({"xyz_m": [0.0, null, 0.0]})),
            "/left_sole/xyz_m/1",
        ),
    ];
    cases.extend(more);
    // The CSV form answers its problems as JSON like the JSON form.
    cases.push(("a huge dt, as CSV", "gait_plan_csv", request(|r| r["dt_s"] = json!(1e308)), "/dt_s"));
    assert_rejections(&cases);
}
