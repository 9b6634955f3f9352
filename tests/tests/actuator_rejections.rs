//! Every way an inverse-dynamics, drive or sizing request can be wrong
//! gets a 422 problem pointing at the field — through core, the HTTP
//! server and the WASM bundle alike.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use gaitlab_tests::{Rejection, assert_rejections};
use serde_json::{Value, json};

fn walk() -> Value {
    json!({
        "robot": {"preset": "forrest"},
        "walk": {"steps": 2, "step_length_m": 0.2, "step_width_m": 0.24, "single_support_s": 0.8, "double_support_s": 0.2},
        "com_height_m": 0.7,
        "generator": {"type": "capture_point"}
    })
}

fn standing(samples: usize) -> Value {
    json!({"robot": {"preset": "forrest"}, "dt_s": 0.01, "joints": ["l_knee"], "q": vec![[0.0]; samples],
           "base_m": vec![[0.0, 0.0, 0.915]; samples]})
}

fn loads() -> Value {
    json!({"dt_s": 0.01, "joints": ["ankle"], "effort": [[0.5]]})
}

#[test]
fn every_actuator_rejection_points_at_its_field_on_all_three_paths() {
    let mut short_support = standing(4);
    short_support["support"] = json!(["left"]);
    let mut huge_dt = standing(4);
    huge_dt["dt_s"] = json!(1e308);
    let cases: Vec<Rejection> = vec![
        ("inverse: nothing", "inverse_dynamics", json!({}), "/plan"),
        ("inverse: both", "inverse_dynamics", json!({"plan": walk(), "trajectory": standing(4)}), "/trajectory"),
        ("inverse: too few samples", "inverse_dynamics", json!({"trajectory": standing(2)}), "/trajectory/q"),
        ("inverse: support length", "inverse_dynamics", json!({"trajectory": short_support}), "/trajectory/support"),
        (
            "inverse: negative contact threshold",
            "inverse_dynamics",
            json!({"plan": walk(), "contact": {"min_normal_force_n": -1.0}}),
            "/contact/min_normal_force_n",
        ),
        (
            "inverse: no friction",
            "inverse_dynamics",
            json!({"plan": walk(), "contact": {"friction": 0.0}}),
            "/contact/friction",
        ),
        (
            "inverse: negative gravity",
            "inverse_dynamics",
            json!({"plan": walk(), "gravity_mps2": -9.8}),
            "/gravity_mps2",
        ),
        (
            "inverse: a bad plan",
            "inverse_dynamics",
            json!({"plan": {"robot": {"preset": "forrest"}}}),
            "/plan/com_height_m",
        ),
        (
            "drive: bad ratio",
            "evaluate_drive",
            json!({"drive": {"type": "gear", "ratio": 0.0}, "range": [0.0, 1.0]}),
            "/drive/ratio",
        ),
        // Issue 10: gravity 1e308 was reported inside the response; an
        // array stood for the contact settings; the paths into the
        // internally tagged drive and the inline actuator were lost.
        ("inverse: huge gravity", "inverse_dynamics", json!({"plan": walk(), "gravity_mps2": 1e308}), "/gravity_mps2"),
        ("inverse: contact an array", "inverse_dynamics", json!({"plan": walk(), "contact": [null, null]}), "/contact"),
        (
            "inverse: friction of 100",
            "inverse_dynamics",
            json!({"plan": walk(), "contact": {"friction": 100.0}}),
            "/contact/friction",
        ),
        ("inverse: dt of 1e308", "inverse_dynamics", json!({"trajectory": huge_dt}), "/trajectory/dt_s"),
        (
            "drive: a string ratio",
            "evaluate_drive",
            json!({"drive": {"type": "gear", "ratio": "ten"}, "range": [0.0, 1.0]}),
            "/drive/ratio",
        ),
        (
            "drive: a linear link's geometry wrong inside",
            "evaluate_drive",
            json!({"drive": {"type": "linear_link", "geometry": {"type": "revolute", "parent_point_m": [0.0, 0.1, 0.2],
                   "child_point_m": [0.1, 0.0], "retracted_length_m": 0.1}}}),
            "/drive/geometry/parent_point_m",
        ),
        // Each drive parameter reaches its field through one typed match
        // (`api/drives.rs::spec_field`).
        (
            "drive: a linear link whose stroke cannot reach its pins",
            "evaluate_drive",
            json!({"drive": {"type": "linear_link", "geometry": {"type": "revolute", "parent_point_m": [0.1, 0.0],
                   "child_point_m": [0.0, 0.05], "retracted_length_m": 1.0}}, "range": [0.0, 0.1]}),
            "/drive/geometry/retracted_length_m",
        ),
        (
            "drive: a linear link with no stroke",
            "evaluate_drive",
            json!({"drive": {"type": "linear_link", "stroke_m": 0.0}, "range": [0.0, 0.1]}),
            "/drive/stroke_m",
        ),
        (
            "drive: an ankle whose rods are too short",
            "evaluate_drive",
            json!({"drive": {"type": "parallel_ankle", "rod_length_m": 0.001}, "range": [-0.1, 0.1]}),
            "/drive/rod_length_m",
        ),
        (
            "drive: an ankle with a reversed slider travel",
            "evaluate_drive",
            json!({"drive": {"type": "parallel_ankle", "slider_travel_m": [0.1, 0.0]}, "range": [-0.1, 0.1]}),
            "/drive/slider_travel_m",
        ),
        (
            "drive: a knee with an efficiency above 1",
            "evaluate_drive",
            json!({"drive": {"type": "ball_screw_knee", "efficiency": {"forward": 1.5, "backward": 0.9}}, "range": [-1.0, -0.1]}),
            "/drive/efficiency",
        ),
        (
            "drive: an array for the drive",
            "evaluate_drive",
            json!({"drive": ["gear", 10.0], "range": [0.0, 1.0]}),
            "/drive",
        ),
        (
            "size: a string in an inline actuator's rating",
            "size_actuators",
            json!({"loads": {"dt_s": 0.01, "joints": ["a", "b"], "effort": [[0.5, 0.5]]},
                   "joints": [{"joints": ["a"], "actuator": "hitec_hs645mg"},
                              {"joints": ["b"], "actuator": {"kind": "rotary_servo", "id": "x", "name": "x",
                               "ratings": [{"supply_v": 6.0, "stall_torque_nm": 1.0, "no_load_speed_radps": "fast"}]}}]}),
            "/joints/1/actuator/ratings/0/no_load_speed_radps",
        ),
        (
            "size: an array for an inline actuator's rating",
            "size_actuators",
            json!({"loads": loads(), "joints": [{"joints": ["ankle"], "actuator": {"kind": "rotary_servo", "id": "x", "name": "x",
                "ratings": [[6.0, 1.0]]}}]}),
            "/joints/0/actuator/ratings/0",
        ),
        (
            "size: dt of 1e308",
            "size_actuators",
            json!({"loads": {"dt_s": 1e308, "joints": ["ankle"], "effort": [[0.5]]}}),
            "/loads/dt_s",
        ),
        ("drive: no range", "evaluate_drive", json!({"drive": {"type": "direct"}}), "/range"),
        (
            "drive: reversed range",
            "evaluate_drive",
            json!({"drive": {"type": "direct"}, "range": [1.0, 0.0]}),
            "/range",
        ),
        (
            "drive: past the knee's dead centre",
            "evaluate_drive",
            json!({"drive": {"type": "ball_screw_knee"}, "range": [-2.5, 0.0]}),
            "/range",
        ),
        (
            "drive: bad screw pitch",
            "evaluate_drive",
            json!({"drive": {"type": "ball_screw_knee", "screw_pitch_m": -0.004}}),
            "/drive/screw_pitch_m",
        ),
        (
            "drive: unknown field",
            "evaluate_drive",
            json!({"drive": {"type": "ball_screw_knee", "pitch": 0.004}}),
            "/drive/pitch",
        ),
        (
            "drive: too many samples",
            "evaluate_drive",
            json!({"drive": {"type": "direct"}, "range": [0.0, 1.0], "samples": 1_000_000}),
            "/samples",
        ),
        (
            "drive: unknown actuator",
            "evaluate_drive",
            json!({"drive": {"type": "direct"}, "range": [0.0, 1.0], "actuator": "hs999"}),
            "/actuator",
        ),
        (
            "drive: bad ankle sign",
            "evaluate_drive",
            json!({"drive": {"type": "parallel_ankle", "joint_signs": [1.0, 0.5]}, "range": [-0.1, 0.1]}),
            "/drive/joint_signs/1",
        ),
        (
            "drive: zero effort limit",
            "evaluate_drive",
            json!({"drive": {"type": "direct"}, "range": [0.0, 1.0], "actuator_limits": {"effort": 0.0, "speed": 1.0}}),
            "/actuator_limits/effort",
        ),
        (
            "drive: negative speed limit",
            "evaluate_drive",
            json!({"drive": {"type": "direct"}, "range": [0.0, 1.0], "actuator_limits": {"effort": 1.0, "speed": -1.0}}),
            "/actuator_limits/speed",
        ),
        ("size: zero supply", "size_actuators", json!({"loads": loads(), "supply_v": 0.0}), "/supply_v"),
        (
            "size: safety factor below 1",
            "size_actuators",
            json!({"loads": loads(), "safety_factor": 0.9}),
            "/safety_factor",
        ),
        ("size: two sources", "size_actuators", json!({"loads": loads(), "plan": walk()}), "/loads"),
        (
            "size: no samples",
            "size_actuators",
            json!({"loads": {"dt_s": 0.01, "joints": ["a"], "effort": []}}),
            "/loads/effort",
        ),
        (
            "size: a short row",
            "size_actuators",
            json!({"loads": {"dt_s": 0.01, "joints": ["a", "b"], "effort": [[1.0, 2.0], [1.0]]}}),
            "/loads/effort/1",
        ),
        (
            "size: velocity length",
            "size_actuators",
            json!({"loads": {"dt_s": 0.01, "joints": ["a"], "effort": [[1.0], [2.0]], "velocity": [[0.0]]}}),
            "/loads/velocity",
        ),
        (
            "size: a joint named twice",
            "size_actuators",
            json!({"loads": {"dt_s": 0.01, "joints": ["a", "a"], "effort": [[1.0, 2.0]]}}),
            "/loads/joints/1",
        ),
        (
            "size: unknown joint",
            "size_actuators",
            json!({"plan": walk(), "joints": [{"joints": ["l_elbow"], "actuator": "hitec_hs645mg"}]}),
            "/joints/0/joints/0",
        ),
        (
            "size: ankle needs two joints",
            "size_actuators",
            json!({"loads": loads(), "joints": [{"joints": ["ankle"], "drive": {"type": "parallel_ankle"}}]}),
            "/joints/0/joints",
        ),
        (
            "size: linear actuator behind a gear",
            "size_actuators",
            json!({"loads": loads(), "joints": [{"joints": ["ankle"], "drive": {"type": "gear", "ratio": 10.0},
                                                  "actuator": "actuonix_l12_100_50"}]}),
            "/joints/0/actuator",
        ),
        (
            "size: joint drive behind a ball screw",
            "size_actuators",
            json!({"loads": loads(), "joints": [{"joints": ["ankle"], "drive": {"type": "ball_screw_knee"},
                                                  "actuator": "forrest_knee"}]}),
            "/joints/0/actuator",
        ),
        (
            "size: a linear link on a revolute joint",
            "size_actuators",
            json!({"plan": walk(), "joints": [{"joints": ["l_knee"], "drive": {"type": "linear_link"}}]}),
            "/joints/0/drive",
        ),
        (
            "size: inline actuator with a negative torque",
            "size_actuators",
            json!({"loads": loads(), "joints": [{"joints": ["ankle"], "actuator": {"kind": "rotary_servo", "id": "x", "name": "x",
                "ratings": [{"supply_v": 6.0, "stall_torque_nm": -1.0}]}}]}),
            "/joints/0/actuator/ratings/0/stall_torque_nm",
        ),
        (
            "size: inline actuator without a name",
            "size_actuators",
            json!({"loads": loads(), "joints": [{"joints": ["ankle"], "actuator": {"kind": "rotary_servo", "id": "x",
                "ratings": [{"supply_v": 6.0, "stall_torque_nm": 1.0}]}}]}),
            "/joints/0/actuator/name",
        ),
        (
            "drive: a joint drive behind a ball screw",
            "evaluate_drive",
            json!({"drive": {"type": "ball_screw_knee"}, "actuator": "forrest_knee"}),
            "/actuator",
        ),
        (
            "size: knee outside its working range",
            "size_actuators",
            json!({"loads": {"dt_s": 0.01, "joints": ["knee"], "effort": [[10.0]], "position": [[-2.5]]},
                   "joints": [{"joints": ["knee"], "drive": {"type": "ball_screw_knee"}}]}),
            "/joints/0/drive",
        ),
    ];
    assert_rejections(&cases);
}
