//! Mimic joints (Pinocchio 3 mimic joints): a model with mimic joints
//! against the same robot with every joint independent, set to the mimic
//! laws' positions. `tests/data/biped12_mimic.urdf`, read here with its
//! hand on a chain (`r_wrist = 2 · r_arm_pitch − 0.1`, `r_arm_pitch =
//! −0.7 · l_arm_pitch + 0.2`), and the same text with the `<mimic>`
//! elements removed: the placements and CoM must be equal, the mimic
//! model's Jacobian columns the independent model's folded
//! (`J_source += multiplier · J_mimic`), its RNEA torques the independent
//! torques folded (`τ_source += multiplier · τ_mimic`) for velocities and
//! accelerations that follow the laws, and its CoM Jacobian the central
//! finite differences of its CoM.
//!
//! Tolerances: 1e-12 between the two models (the same arithmetic, sums
//! taken in another order; values ≤ 100); 1e-6 for the finite
//! differences (step 1e-5: truncation ≈ 1e-10, round-off ≈ 1e-11).

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use gaitlab_core::api::urdf::URDF_CAPS;
use gaitlab_core::dynamics::{BaseMotion, RneaData, rnea_fixed, rnea_floating};
use gaitlab_core::kinematics::{center_of_mass, com_jacobian, forward_kinematics, frame_jacobian_to};
use gaitlab_core::model::urdf::{UrdfFoot, UrdfOptions, import};
use gaitlab_core::model::{Data, Model, Side};
use nalgebra::{Isometry3, Matrix6xX, Translation3, UnitQuaternion, Vector3};

const URDF: &str = include_str!("../../tests/data/biped12_mimic.urdf");

fn load(text: &str) -> Model {
    let feet = [(Side::Left, "l_sole"), (Side::Right, "r_sole")].map(|(side, link)| UrdfFoot {
        side,
        link: link.into(),
        sole: None,
    });
    import(text, &feet, None, &URDF_CAPS, &UrdfOptions::default()).unwrap().0
}

/// The mimic model (with the chain) and the independent one.
fn models() -> (Model, Model) {
    let chain = URDF.replace(
        "<mimic joint=\"l_arm_pitch\" multiplier=\"-1.4\" offset=\"0.3\"/>",
        "<mimic joint=\"r_arm_pitch\" multiplier=\"2\" offset=\"-0.1\"/>",
    );
    assert_ne!(chain, URDF);
    let independent: String = URDF.lines().filter(|l| !l.contains("<mimic")).map(|l| format!("{l}\n")).collect();
    (load(&chain), load(&independent))
}

/// The independent model's vector from the mimic model's: every moving
/// joint at its coordinate's law (`laws` true) or its derivative (false:
/// rates and accelerations carry the multiplier only).
fn expand(mimic: &Model, independent: &Model, q: &[f64], laws: bool) -> Vec<f64> {
    let mut out = vec![0.0; independent.nq()];
    for (m, joint) in mimic.moving_joints().iter().enumerate() {
        let c = mimic.coordinate(m);
        let k = independent.joint_index(&joint.name).unwrap();
        out[k] = if laws { c.position(q) } else { c.multiplier * q[c.index] };
    }
    out
}

/// Folds an independent model's joint columns (or torques) onto the mimic
/// model's coordinates.
fn fold(mimic: &Model, independent: &Model, value: impl Fn(usize) -> f64) -> Vec<f64> {
    let mut out = vec![0.0; mimic.nq()];
    for (m, joint) in mimic.moving_joints().iter().enumerate() {
        let c = mimic.coordinate(m);
        out[c.index] += c.multiplier * value(independent.joint_index(&joint.name).unwrap());
    }
    out
}

fn close(what: &str, a: &[f64], b: &[f64], tol: f64) {
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        assert!((x - y).abs() <= tol, "{what}[{k}]: {x} vs {y}");
    }
    assert_eq!(a.len(), b.len(), "{what}");
}

#[test]
fn the_chain_resolves_to_the_independent_joint_at_its_end() {
    let (mimic, independent) = models();
    assert_eq!((mimic.nq(), mimic.moving_joints().len(), independent.nq()), (14, 17, 17));
    let wrist = mimic.moving_joints().iter().position(|j| j.name == "r_wrist").unwrap();
    let c = mimic.coordinate(wrist);
    assert_eq!(mimic.joints()[c.index].name, "l_arm_pitch");
    // 2 · (−0.7 q + 0.2) − 0.1 = −1.4 q + 0.3.
    assert!((c.multiplier + 1.4).abs() < 1e-15 && (c.offset - 0.3).abs() < 1e-15, "{c:?}");
    assert!(mimic.joint_index("r_wrist").is_none(), "a mimic joint has no coordinate");
    assert!(mimic.is_mimic(wrist));
}

#[test]
fn kinematics_and_dynamics_fold_onto_the_sources() {
    let (mimic, independent) = models();
    let (mut dm, mut di) = (Data::new(&mimic), Data::new(&independent));
    let (mut rm, mut ri) = (RneaData::new(&mimic), RneaData::new(&independent));
    let (mut tm, mut ti) = (vec![0.0; mimic.nq()], vec![0.0; independent.nq()]);
    let fingertip = |m: &Model| m.frames().iter().position(|f| f.name == "r_fingertip").unwrap();
    let (mut jm, mut ji) = (Matrix6xX::zeros(6 + mimic.nq()), Matrix6xX::zeros(6 + independent.nq()));
    for k in 0..8 {
        let t = k as f64;
        let q: Vec<f64> = (0..mimic.nq()).map(|i| 0.6 * (1.3 * i as f64 + t).sin()).collect();
        let qd: Vec<f64> = (0..mimic.nq()).map(|i| 1.5 * (0.7 * i as f64 - t).cos()).collect();
        let qdd: Vec<f64> = (0..mimic.nq()).map(|i| 4.0 * (0.4 * i as f64 + 2.0 * t).sin()).collect();
        let (qi, qdi, qddi) = (
            expand(&mimic, &independent, &q, true),
            expand(&mimic, &independent, &qd, false),
            expand(&mimic, &independent, &qdd, false),
        );
        let base = Isometry3::from_parts(
            Translation3::new(0.1 * t, -0.2, 0.9),
            UnitQuaternion::from_euler_angles(0.3 - 0.1 * t, 0.2, -0.5 + t),
        );
        forward_kinematics(&mimic, &mut dm, &base, &q);
        forward_kinematics(&independent, &mut di, &base, &qi);
        for (a, b) in dm.body_placements.iter().zip(&di.body_placements) {
            assert!((a.to_homogeneous() - b.to_homogeneous()).abs().max() < 1e-12);
        }
        let (cm, ci) = (center_of_mass(&mimic, &mut dm), center_of_mass(&independent, &mut di));
        assert!((cm - ci).norm() < 1e-12);
        com_jacobian(&mimic, &mut dm);
        com_jacobian(&independent, &mut di);
        for r in 0..3 {
            let base_cols = |d: &Data| (0..6).map(|k| d.com_jacobian[(r, k)]).collect::<Vec<f64>>();
            close("com jacobian, base", &base_cols(&dm), &base_cols(&di), 1e-12);
            let got: Vec<f64> = (0..mimic.nq()).map(|j| dm.com_jacobian[(r, 6 + j)]).collect();
            close("com jacobian", &got, &fold(&mimic, &independent, |j| di.com_jacobian[(r, 6 + j)]), 1e-12);
        }
        frame_jacobian_to(&mimic, &dm, fingertip(&mimic), &mut jm);
        frame_jacobian_to(&independent, &di, fingertip(&independent), &mut ji);
        for r in 0..6 {
            let got: Vec<f64> = (0..mimic.nq()).map(|j| jm[(r, 6 + j)]).collect();
            close("fingertip jacobian", &got, &fold(&mimic, &independent, |j| ji[(r, 6 + j)]), 1e-12);
        }

        rnea_fixed(&mimic, &mut dm, &mut rm, &q, &qd, &qdd, 9.80665, &mut tm);
        rnea_fixed(&independent, &mut di, &mut ri, &qi, &qdi, &qddi, 9.80665, &mut ti);
        close("fixed rnea", &tm, &fold(&mimic, &independent, |j| ti[j]), 1e-12);
        let motion = BaseMotion {
            placement: base,
            linear_velocity: Vector3::new(0.2, -0.1, 0.05 * t),
            angular_velocity: Vector3::new(-0.3, 0.4, 0.1),
            linear_acceleration: Vector3::new(1.0, 0.5, -0.3 * t),
            angular_acceleration: Vector3::new(0.7, -1.1, 0.2),
        };
        let wm = rnea_floating(&mimic, &mut dm, &mut rm, &motion, &q, &qd, &qdd, 9.80665, &[], &mut tm);
        let wi = rnea_floating(&independent, &mut di, &mut ri, &motion, &qi, &qdi, &qddi, 9.80665, &[], &mut ti);
        close("floating rnea", &tm, &fold(&mimic, &independent, |j| ti[j]), 1e-12);
        assert!((wm.force - wi.force).norm() < 1e-12 && (wm.moment - wi.moment).norm() < 1e-12);
    }
}

#[test]
fn the_com_jacobian_is_the_derivative_of_the_com_over_the_coordinates() {
    let (mimic, _) = models();
    let mut d = Data::new(&mimic);
    let q: Vec<f64> = (0..mimic.nq()).map(|i| 0.4 * (2.1 * i as f64).cos()).collect();
    let base = Isometry3::translation(0.0, 0.0, 0.8);
    forward_kinematics(&mimic, &mut d, &base, &q);
    center_of_mass(&mimic, &mut d);
    com_jacobian(&mimic, &mut d);
    let jac = d.com_jacobian.clone();
    let h = 1e-5;
    for j in 0..mimic.nq() {
        let mut com = |s: f64| {
            let mut q2 = q.clone();
            q2[j] += s;
            forward_kinematics(&mimic, &mut d, &base, &q2);
            center_of_mass(&mimic, &mut d).coords
        };
        let fd = (com(h) - com(-h)) / (2.0 * h);
        assert!((fd - jac.column(6 + j)).norm() < 1e-6, "{}: {fd} vs {}", mimic.joints()[j].name, jac.column(6 + j));
    }
}
