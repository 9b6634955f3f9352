//! Requests over a work cap or the reply budget (`core::api::limits`) get a
//! 422 `invalid_request` naming the field to shrink, before anything is
//! solved — through core, the HTTP server and the WASM bundle alike.
//!
//! Only requests whose reply (or work) is large for their size can be over
//! the reply budget within the server's default 2 MiB body; the caps of
//! data-heavy requests (points, readings, trajectories) are tested in core.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use gaitlab_core::api::limits::{MAX_COM_IK_WORK, MAX_OUTPUT_VALUES, MAX_ZMP_QP_SAMPLES};
use gaitlab_tests::{Call, Rejection, assert_rejections, call_core};
use serde_json::{Value, json};

fn walk(steps: usize) -> Value {
    json!({"steps": steps, "step_length_m": 0.2, "step_width_m": 0.24, "single_support_s": 0.8, "double_support_s": 0.2})
}

fn plan(steps: usize, extra: Value) -> Value {
    let mut p = json!({"robot": {"preset": "forrest"}, "walk": walk(steps), "com_height_m": 0.7});
    for (k, v) in extra.as_object().unwrap() {
        p[k] = v.clone();
    }
    p
}

/// Two steps and a long final double support: `end_s` seconds in all.
fn footsteps_plan(end_s: f64, extra: Value) -> Value {
    let mut p = plan(1, extra);
    p.as_object_mut().unwrap().remove("walk");
    p["footsteps"] = json!({
        "initial_left": {"x_m": 0.0, "y_m": 0.12}, "initial_right": {"x_m": 0.0, "y_m": -0.12},
        "steps": [{"side": "right", "x_m": 0.2, "y_m": -0.12, "liftoff_s": 1.0, "touchdown_s": 1.8},
                  {"side": "left", "x_m": 0.2, "y_m": 0.12, "liftoff_s": 2.0, "touchdown_s": 2.8}],
        "end_s": end_s
    });
    p
}

fn com_ik(robot: Value, ik: Value, targets: usize) -> Value {
    json!({"robot": robot, "ik": ik, "left_sole": {"xyz_m": [0.0, 0.12, 0.0]},
           "right_sole": {"xyz_m": [0.0, -0.12, 0.0]}, "com_m": vec![[0.03, 0.0, 0.7]; targets]})
}

/// FORREST with a chain of `extra` light links on its base (one joint each).
fn forrest_with(extra: usize) -> Value {
    let mut m = call_core(&Call { op: "get_robot".into(), arg: json!("forrest") }).body;
    let (link, joint) = (m["links"][1].clone(), m["joints"][0].clone());
    let mut parent = m["links"][0]["name"].clone();
    for i in 0..extra {
        let mut l = link.clone();
        l["name"] = json!(format!("extra_{i}"));
        l["mass_kg"] = json!(0.001);
        let mut j = joint.clone();
        j["name"] = json!(format!("extra_joint_{i}"));
        j["parent_link"] = parent;
        j["child_link"] = json!(format!("extra_{i}"));
        j["origin"] = json!({"xyz_m": [0.0, 0.0, 0.001]});
        m["links"].as_array_mut().unwrap().push(l);
        m["joints"].as_array_mut().unwrap().push(j);
        parent = json!(format!("extra_{i}"));
    }
    json!({"model": m})
}

fn cases() -> Vec<Rejection<'static>> {
    vec![
        (
            // 200 × 100,001 × (13 + 16) = 580 M > 450 M.
            "CoM IK: CCGD at 100,000 iterations for 200 targets",
            "com_ik",
            com_ik(json!({"preset": "forrest"}), json!({"method": "ccgd", "max_iterations": 100_000}), 200),
            "/ik/max_iterations",
        ),
        (
            // 58,401 samples × 501 evaluations × 29 = 848 M.
            "a 290-step plan with CCGD's default iteration cap",
            "gait_plan",
            plan(290, json!({"com_ik": {"method": "ccgd"}})),
            "/com_ik/max_iterations",
        ),
        (
            "the multibody ZMP of that plan",
            "multibody_zmp",
            json!({"plan": plan(290, json!({"com_ik": {"method": "ccgd"}}))}),
            "/plan/com_ik/max_iterations",
        ),
        (
            "the ZMP QP over 2,500 samples (10 steps at 5 ms: 2,401; 11: 2,601)",
            "gait_plan",
            plan(11, json!({"generator": {"type": "zmp_qp"}})),
            "/walk/steps",
        ),
        (
            "the ZMP QP over explicit footsteps of 12.5 s",
            "gait_plan",
            footsteps_plan(12.5, json!({"generator": {"type": "zmp_qp"}})),
            "/footsteps",
        ),
        (
            // The 267-byte request that answered 69 MB: 58,401 × 71 = 4.1 M numbers.
            "290 steps with Newton joint trajectories",
            "gait_plan",
            plan(290, json!({"com_ik": {"method": "newton"}})),
            "/walk/steps",
        ),
        (
            "explicit footsteps over 290 s with joint trajectories",
            "gait_plan",
            footsteps_plan(290.0, json!({"com_ik": {"method": "newton"}})),
            "/footsteps",
        ),
        (
            // 60,000 × (42 + 8) = 3.0 M numbers (one iteration each keeps
            // the work at 60,000 × 13 × 58 = 45 M).
            "60,000 CoM targets on a 42-joint robot",
            "com_ik",
            com_ik(forrest_with(30), json!({"method": "newton", "max_iterations": 1}), 60_000),
            "/com_m",
        ),
        (
            // 58,401 × (4 × 12 + 3) = 3.0 M numbers.
            "sizing a 290-step plan with its series",
            "size_actuators",
            json!({"plan": plan(290, json!({}))}),
            "/plan/walk/steps",
        ),
        (
            // 55,001 samples × 70 numbers = 3.9 M.
            "a 100-step parallelogram gait with its points",
            "parallelogram_gait",
            json!({"steps": 100}),
            "/dt_s",
        ),
    ]
}

#[test]
fn requests_over_the_work_and_reply_caps_point_at_the_field_to_shrink_on_all_three_paths() {
    assert_rejections(&cases());
}

/// The messages say the cap and what fits; and one step back from each
/// edge is accepted (checked through core; the solves themselves are not
/// run where they are long).
#[test]
fn the_cap_messages_give_the_allowed_range() {
    let detail = |op: &str, arg: Value| {
        let a = call_core(&Call { op: op.into(), arg });
        assert_eq!(a.status, 422, "{}", a.body);
        a.body["detail"].as_str().unwrap().to_string()
    };
    let d = detail(
        "com_ik",
        com_ik(json!({"preset": "forrest"}), json!({"method": "ccgd", "max_iterations": 100_000}), 200),
    );
    // 450 M / (200 × 29) = 77,586 evaluations: the start and 77,585 iterations.
    assert!(d.contains(&format!("cap of {MAX_COM_IK_WORK}")) && d.ends_with("give max_iterations 1 to 77585"), "{d}");
    let d = detail("gait_plan", plan(290, json!({"com_ik": {"method": "newton"}})));
    assert!(
        d.contains(&format!("cap of {MAX_OUTPUT_VALUES} numbers"))
            && d.contains("58361 samples × 71 numbers")
            && d.contains("at most 34892 samples"),
        "{d}"
    );
    let d = detail("gait_plan", plan(11, json!({"generator": {"type": "zmp_qp"}})));
    assert!(d.contains(&format!("at most {MAX_ZMP_QP_SAMPLES}")), "{d}");
    let ok = |op: &str, arg: Value| {
        let a = call_core(&Call { op: op.into(), arg });
        assert_eq!(a.status, 200, "{}", a.body);
    };
    ok("com_ik", com_ik(json!({"preset": "forrest"}), json!({"method": "ccgd", "max_iterations": 77_585}), 200));
    ok("gait_plan", plan(10, json!({"generator": {"type": "zmp_qp"}})));
    ok("parallelogram_gait", json!({"steps": 100, "points": false, "dt_s": 0.04}));
}
