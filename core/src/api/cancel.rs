//! Cancellation on the wire: the crate's [`Cancel`] token
//! ([`crate::cancel`]), re-exported here so callers keep `api::Cancel`, and
//! the problem a cancelled solve returns (503 `solve_timeout`).
//!
//! Every solve stops within about 50 ms of the flag being set for any
//! request the caps of [`super::limits`] allow; that module lists the
//! measured worst cases.

use super::problem::{Problem, ProblemKind};
pub use crate::cancel::{Cancel, Cancelled};

impl From<Cancelled> for Problem {
    fn from(_: Cancelled) -> Problem {
        cancelled()
    }
}

/// The problem a cancelled solve returns: 503 `solve_timeout` (the server
/// replaces the detail with its own, naming its limit).
pub fn cancelled() -> Problem {
    Problem::new(ProblemKind::SolveTimeout, "the solve was cancelled before it finished (its deadline passed)")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::api::{self, Ctx, NoClock, Reply};
    use serde_json::{Value, json};

    #[test]
    fn cancelled_is_a_solve_timeout() {
        let p = Problem::from(Cancelled);
        assert_eq!((p.status, p.code), (503, ProblemKind::SolveTimeout));
    }

    type Op = fn(&[u8], &Ctx) -> Reply;

    fn walk(steps: usize) -> Value {
        json!({"steps": steps, "step_length_m": 0.2, "step_width_m": 0.24, "single_support_s": 0.8, "double_support_s": 0.2})
    }

    fn plan(generator: Value, steps: usize) -> Value {
        json!({"robot": {"preset": "forrest"}, "walk": walk(steps), "com_height_m": 0.7, "generator": generator})
    }

    fn com_ik(ik: Value, targets: usize) -> Value {
        let com: Vec<[f64; 3]> =
            (0..targets).map(|k| [0.03, if k % 2 == 0 { 0.00009 } else { -0.00009 }, 0.7]).collect();
        json!({"robot": {"preset": "forrest"}, "ik": ik, "left_sole": {"xyz_m": [0.0, 0.12, 0.0]},
               "right_sole": {"xyz_m": [0.0, -0.12, 0.0]}, "com_m": com})
    }

    fn reading() -> Value {
        json!({"left": {"force_n": [2.0, 0.0, 150.0], "torque_nm": [0.5, -3.0, 0.1]},
               "right": {"force_n": [-2.0, 0.0, 160.0], "torque_nm": [-0.4, -2.5, 0.0]}})
    }

    fn csv(rows: usize) -> String {
        let mut s = String::from(
            "left_fx_n,left_fy_n,left_fz_n,left_mx_nm,left_my_nm,left_mz_nm,right_fx_n,right_fy_n,right_fz_n,right_mx_nm,right_my_nm,right_mz_nm\n",
        );
        for _ in 0..rows {
            s.push_str("2,0,150,0.5,-3,0.1,-2,0,160,-0.4,-2.5,0\n");
        }
        s
    }

    fn ft_csv(body: &[u8], ctx: &Ctx) -> Reply {
        let query = api::FtCsvQuery { mu: Some(0.8), ..Default::default() };
        api::json::reply_until(api::ft_zmp_csv(std::str::from_utf8(body).unwrap_or(""), &query, ctx), ctx.cancel)
    }

    /// Every POST operation whose work grows with its request, with a
    /// request that takes seconds (release build; far longer in debug) and
    /// a small one: (name, operation, large, small).
    fn long_operations() -> Vec<(&'static str, Op, Value, Value)> {
        let call_gait: Op = |b, c| api::call(b, c, api::gait_plan);
        let trajectory = |n: usize| {
            json!({"robot": {"preset": "forrest"}, "dt_s": 0.005, "joints": ["l_knee"],
                   "q": (0..n).map(|k| vec![0.3 + 0.1 * (k as f64 * 0.01).sin()]).collect::<Vec<_>>(),
                   "base_m": vec![[0.0, 0.0, 0.8]; n]})
        };
        let polygon: Vec<[f64; 2]> = (0..256)
            .map(|i| {
                let a = i as f64 / 256.0 * std::f64::consts::TAU;
                [0.1 * a.cos(), 0.1 * a.sin()]
            })
            .collect();
        let points = |n: usize| (0..n).map(|k| [(k % 200) as f64 * 0.001 - 0.1, 0.0]).collect::<Vec<_>>();
        let mut gait_ik = plan(json!({"type": "lipm"}), 170);
        gait_ik["com_ik"] = json!({"method": "newton"});
        let mut small_ik = plan(json!({"type": "lipm"}), 2);
        small_ik["com_ik"] = json!({"method": "ccgd"});
        vec![
            (
                "com_ik ccgd",
                |b, c| api::call(b, c, api::com_ik),
                com_ik(json!({"method": "ccgd", "step_m": 1e-6, "tolerance_m": 1e-6, "max_iterations": 257}), 60_000),
                com_ik(json!({"method": "ccgd"}), 3),
            ),
            (
                "com_ik newton",
                |b, c| api::call(b, c, api::com_ik),
                com_ik(json!({"method": "newton"}), 60_000),
                com_ik(json!({"method": "newton"}), 3),
            ),
            ("gait_plan with CoM IK", call_gait, gait_ik.clone(), small_ik.clone()),
            ("gait_plan csv", |b, c| api::call_csv(b, c, api::gait_plan_csv), gait_ik, small_ik),
            (
                "gait_plan preview_control",
                call_gait,
                plan(json!({"type": "preview_control", "preview_horizon_s": 400.0}), 290),
                plan(json!({"type": "preview_control"}), 2),
            ),
            ("gait_plan zmp_qp", call_gait, plan(json!({"type": "zmp_qp"}), 10), plan(json!({"type": "zmp_qp"}), 2)),
            (
                "zmp_check",
                |b, c| api::call(b, c, api::zmp_check),
                json!({"points": {"points_m": points(200_000), "polygons_m": [polygon.clone()]}}),
                json!({"plan": plan(json!({"type": "lipm"}), 2), "required_margin_m": 0.01}),
            ),
            (
                "multibody_zmp",
                |b, c| api::call(b, c, api::multibody_zmp),
                json!({"plan": plan(json!({"type": "lipm"}), 290)}),
                json!({"trajectory": trajectory(50)}),
            ),
            (
                "ft_zmp",
                |b, c| api::call(b, c, api::ft_zmp),
                json!({"setup": {"mu": 0.8}, "readings": vec![reading(); 60_000]}),
                json!({"setup": {"mu": 0.8}, "readings": vec![reading(); 5]}),
            ),
            ("ft_zmp csv", ft_csv, Value::String(csv(60_000)), Value::String(csv(5))),
            (
                "push_test",
                |b, c| api::call(b, c, api::push_test),
                json!({"plan": plan(json!({"type": "extended_capture_point"}), 290),
                       "push": {"impulse_ns": 5.0, "direction_rad": 1.5, "t_s": 200.0}, "find_limit": true}),
                json!({"plan": plan(json!({"type": "extended_capture_point"}), 2),
                       "push": {"impulse_ns": 5.0, "direction_rad": 1.5, "t_s": 2.0}, "find_limit": true}),
            ),
            (
                "inverse_dynamics",
                |b, c| api::call(b, c, api::inverse_dynamics),
                json!({"plan": plan(json!({"type": "lipm"}), 290)}),
                json!({"plan": plan(json!({"type": "lipm"}), 1)}),
            ),
            (
                "size_actuators",
                |b, c| api::call(b, c, api::size_actuators),
                json!({"plan": plan(json!({"type": "lipm"}), 290), "series": false}),
                json!({"trajectory": trajectory(50), "joints": [{"joints": ["l_knee"], "actuator": "forrest_knee"}]}),
            ),
            (
                "evaluate_drive",
                |b, c| api::call(b, c, api::evaluate_drive),
                json!({"drive": {"type": "parallel_ankle"}, "range": [-0.5, 0.5], "samples": 200,
                       "actuator_limits": {"effort": 1.0, "speed": 10.0}}),
                json!({"drive": {"type": "parallel_ankle"}, "range": [-0.3, 0.3], "samples": 3,
                       "actuator_limits": {"effort": 1.0, "speed": 10.0}}),
            ),
            (
                "parallelogram_gait",
                |b, c| api::call(b, c, api::parallelogram::parallelogram_gait),
                json!({"steps": 60, "dt_s": 0.0111, "method": "exact", "points": false}),
                json!({"steps": 1, "dt_s": 0.5}),
            ),
            (
                "parallelogram_turn",
                |b, c| api::call(b, c, api::parallelogram::parallelogram_turn),
                json!({"duration_s": 2.0, "dt_s": 0.0000201}),
                json!({"dt_s": 0.5}),
            ),
        ]
    }

    fn body(v: &Value) -> Vec<u8> {
        match v {
            Value::String(s) => s.clone().into_bytes(),
            v => serde_json::to_vec(v).unwrap(),
        }
    }

    /// With its token already set, every long operation gives up at its
    /// first poll with 503 `solve_timeout` instead of working for seconds
    /// (minutes in a debug build: a missing poll shows as a hung test).
    #[test]
    fn a_set_token_stops_every_long_operation_with_solve_timeout() {
        let cancel = Cancel::new();
        cancel.cancel();
        let ctx = Ctx::new(&NoClock, &cancel);
        for (name, op, large, _) in long_operations() {
            let r = op(&body(&large), &ctx);
            assert_eq!(r.status, 503, "{name}: {}", &r.body[..r.body.len().min(400)]);
            let p: Problem = serde_json::from_str(&r.body).unwrap();
            assert_eq!(p.code, ProblemKind::SolveTimeout, "{name}");
        }
    }

    /// A token that is not set changes nothing: the same bytes as with
    /// the never-set token, for every operation (the cheap ones included).
    #[test]
    fn an_unset_token_gives_byte_identical_replies() {
        let mut cases: Vec<(&str, Op, Value)> =
            long_operations().into_iter().map(|(name, op, _, small)| (name, op, small)).collect();
        cases.extend([
            (
                "forward_kinematics",
                (|b, c| api::call(b, c, api::forward_kinematics)) as Op,
                json!({"robot": {"preset": "forrest"}, "joint_positions": {"l_knee": 0.4}, "com_jacobian": true}),
            ),
            (
                "static_check",
                |b, c| api::call(b, c, api::static_check),
                json!({"pose": {"robot": {"preset": "itu-biped"}}, "slope_rad": 0.1}),
            ),
            (
                "parallelogram_configuration",
                |b, c| api::call(b, c, api::parallelogram::parallelogram_configuration),
                json!({"x_p_m": 0.03, "v_z_m": 0.09, "x_t_m": 0.015, "slope_rad": 0.1396, "method": "exact"}),
            ),
            (
                "parallelogram_forward",
                |b, c| api::call(b, c, api::parallelogram::parallelogram_forward),
                json!({"coordinates": {"alpha_rad": 0.2, "beta_rad": 0.1, "v_l_m": 0.05, "v_p_m": 0.05}}),
            ),
        ]);
        for (name, op, small) in cases {
            let b = body(&small);
            let fresh = Cancel::new();
            let with_token = op(&b, &Ctx::new(&NoClock, &fresh));
            let detached = op(&b, &Ctx::detached());
            assert_eq!(with_token.status, 200, "{name}: {}", &with_token.body[..with_token.body.len().min(400)]);
            assert_eq!(with_token, detached, "{name}");
        }
    }
}
