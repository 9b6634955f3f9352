//! Every way a stability request can be wrong gets a 422 problem pointing
//! at the field — through core, the HTTP server and the WASM bundle alike.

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

fn rect() -> Value {
    json!([[-0.09, -0.06], [0.15, -0.06], [0.15, 0.06], [-0.09, 0.06]])
}

#[test]
fn every_stability_rejection_points_at_its_field_on_all_three_paths() {
    let mut bad_walk = walk();
    bad_walk["walk"]["steps"] = json!(0);
    let cases: Vec<Rejection> = vec![
        ("zmp-check: nothing", "zmp_check", json!({}), "/points"),
        (
            "zmp-check: both",
            "zmp_check",
            json!({"plan": walk(), "points": {"points_m": [[0.0, 0.0]], "polygons_m": [rect()]}}),
            "/plan",
        ),
        (
            "zmp-check: no points",
            "zmp_check",
            json!({"points": {"points_m": [], "polygons_m": [rect()]}}),
            "/points/points_m",
        ),
        (
            "zmp-check: null coordinate",
            "zmp_check",
            json!({"points": {"points_m": [[0.0, 0.0], [0.1, null]], "polygons_m": [rect()]}}),
            "/points/points_m/1/1",
        ),
        (
            "zmp-check: bad polygon index",
            "zmp_check",
            json!({"points": {"points_m": [[0.0, 0.0], [0.1, 0.0]], "polygons_m": [rect()], "polygon_of_sample": [0, 3]}}),
            "/points/polygon_of_sample/1",
        ),
        (
            "zmp-check: which polygon",
            "zmp_check",
            json!({"points": {"points_m": [[0.0, 0.0]], "polygons_m": [rect(), rect()]}}),
            "/points/polygon_of_sample",
        ),
        ("zmp-check: a bad plan", "zmp_check", json!({"plan": bad_walk}), "/plan/walk/steps"),
        (
            "multibody: unknown joint",
            "multibody_zmp",
            json!({"trajectory": {"robot": {"preset": "forrest"}, "dt_s": 0.01, "joints": ["knee"], "q": vec![[0.0]; 4], "base_m": vec![[0.0, 0.0, 0.9]; 4]}}),
            "/trajectory/joints/0",
        ),
        (
            "multibody: base samples",
            "multibody_zmp",
            json!({"trajectory": {"robot": {"preset": "forrest"}, "dt_s": 0.01, "joints": ["l_knee"], "q": vec![[0.0]; 4], "base_m": vec![[0.0, 0.0, 0.9]; 3]}}),
            "/trajectory/base_m",
        ),
        ("ft-zmp: no readings", "ft_zmp", json!({"readings": []}), "/readings"),
        (
            "ft-zmp: null force",
            "ft_zmp",
            json!({"readings": [{"left": {"force_n": [0.0, 0.0, null], "torque_nm": [0.0, 0.0, 0.0]}}]}),
            "/readings/0/left/force_n/2",
        ),
        (
            "ft-zmp: zero contact threshold",
            "ft_zmp",
            json!({"setup": {"threshold_n": 0.0}, "readings": [{"left": {"force_n": [0.0, 0.0, 10.0], "torque_nm": [0.0, 0.0, 0.0]}}]}),
            "/setup/threshold_n",
        ),
        (
            "ft-zmp: bad mu",
            "ft_zmp",
            json!({"setup": {"mu": -1.0}, "readings": [{"left": {"force_n": [0.0, 0.0, 10.0], "torque_nm": [0.0, 0.0, 0.0]}}]}),
            "/setup/mu",
        ),
        ("ft-zmp CSV: unknown column", "ft_zmp_csv", json!({"csv": "t_s,left_fz\n0,1\n", "query": {}}), ""),
        // Issue 10: a duplicated column, a zero-area polygon, gravity 1e308
        // (its error pointed into the response) and friction or sample
        // periods no robot meets were accepted.
        (
            "ft-zmp CSV: a column twice",
            "ft_zmp_csv",
            json!({"csv": "left_fx_n,left_fy_n,left_fz_n,left_mx_nm,left_my_nm,left_mz_nm,left_fz_n\n0,0,10,0,0,0,10\n", "query": {}}),
            "",
        ),
        (
            "ft-zmp: friction of 100",
            "ft_zmp",
            json!({"setup": {"mu": 100.0}, "readings": [{"left": {"force_n": [0.0, 0.0, 10.0], "torque_nm": [0.0, 0.0, 0.0]}}]}),
            "/setup/mu",
        ),
        (
            "ft-zmp: dt of 1e308",
            "ft_zmp",
            json!({"setup": {"dt_s": 1e308}, "readings": [{"left": {"force_n": [0.0, 0.0, 10.0], "torque_nm": [0.0, 0.0, 0.0]}}]}),
            "/setup/dt_s",
        ),
        (
            "ft-zmp: an array for a reading",
            "ft_zmp",
            json!({"readings": [[{"force_n": [0.0, 0.0, 10.0], "torque_nm": [0.0, 0.0, 0.0]}, null]]}),
            "/readings/0",
        ),
        (
            "ft-zmp: a force of four numbers",
            "ft_zmp",
            json!({"readings": [{"left": {"force_n": [0.0, 0.0, 10.0, 1.0], "torque_nm": [0.0, 0.0, 0.0]}}]}),
            "/readings/0/left/force_n",
        ),
        (
            "zmp-check: a two-vertex polygon",
            "zmp_check",
            json!({"points": {"points_m": [[0.0, 0.0]], "polygons_m": [[[0.0, 0.0], [1.0, 0.0]]]}}),
            "/points/polygons_m/0",
        ),
        (
            "zmp-check: three collinear vertices",
            "zmp_check",
            json!({"points": {"points_m": [[0.0, 0.0]], "polygons_m": [rect(), [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]],
                   "polygon_of_sample": [1]}}),
            "/points/polygons_m/1",
        ),
        (
            "zmp-check: dt of 1e308",
            "zmp_check",
            json!({"points": {"points_m": [[0.0, 0.0], [0.1, 0.0]], "dt_s": 1e308, "polygons_m": [rect()]}}),
            "/points/dt_s",
        ),
        ("multibody: huge gravity", "multibody_zmp", json!({"plan": walk(), "gravity_mps2": 1e308}), "/gravity_mps2"),
        (
            "static: friction of 100",
            "static_check",
            json!({"cog_m": [0.0, 0.0, 0.3], "support_polygon_m": rect(), "slope_rad": 0.1, "mu": 100.0}),
            "/mu",
        ),
        (
            "static: vertical slope",
            "static_check",
            json!({"cog_m": [0.0, 0.0, 0.3], "support_polygon_m": rect(), "slope_rad": 2.0}),
            "/slope_rad",
        ),
        (
            "static: no friction",
            "static_check",
            json!({"cog_m": [0.0, 0.0, 0.3], "support_polygon_m": rect(), "slope_rad": 0.1, "mu": 0.0}),
            "/mu",
        ),
        ("static: nothing to check", "static_check", json!({"slope_rad": 0.1}), "/pose"),
        (
            "push: after the end",
            "push_test",
            json!({"plan": walk(), "push": {"impulse_ns": 1.0, "t_s": 60.0}}),
            "/push/t_s",
        ),
        (
            "push: before the start",
            "push_test",
            json!({"plan": walk(), "push": {"impulse_ns": 1.0, "t_s": -0.1}}),
            "/push/t_s",
        ),
        (
            "push: negative impulse",
            "push_test",
            json!({"plan": walk(), "push": {"impulse_ns": -1.0, "t_s": 1.0}}),
            "/push/impulse_ns",
        ),
        (
            "push: unstable gain",
            "push_test",
            json!({"plan": walk(), "push": {"impulse_ns": 1.0, "t_s": 1.0}, "gain_per_s": 1e6}),
            "/gain_per_s",
        ),
    ];
    assert_rejections(&cases);
}
