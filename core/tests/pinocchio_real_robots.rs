//! gaitlab against Pinocchio 4.1.0 on the humanoids of example-robot-data
//! 6.0.0: each URDF of `tests/data/example-robot-data.json` imported by our
//! URDF import and by Pinocchio's own parser
//! (`tests/reference/pinocchio_real_robots.py` wrote the references under
//! `tests/reference/example-robot-data/`; its header has the conventions).
//! Per file, at five random configurations with random base orientations:
//! the centre of mass, the CoM Jacobian (3 × (6 + n), base columns in the
//! world frame), RNEA with the base fixed at the identity and RNEA on a
//! moving floating base (base wrench in the local base frame, then the
//! joints). Inertias that are not physical are kept (`InertiaPolicy::Keep`),
//! as Pinocchio keeps them. Mimic joints (Talos's and Romeo's grippers) are
//! Pinocchio 3+'s: no coordinate of their own, columns and torques folded
//! onto their sources.
//!
//! Tolerance: 1e-12 relative to the largest magnitude of each compared
//! vector (the CoM's position, a Jacobian's entries, a torque vector).
//! Both sides evaluate the same equations in double precision with
//! different operation orders (Pinocchio's local spatial algebra, our
//! world-frame vectors, rpy through a quaternion on both sides, merged
//! fixed links lumped in different orders): the round-off is a few hundred
//! ε ≈ 1e-14 of the vector's scale over chains of 10–15 bodies. A
//! modelling difference (an inertia frame, a lumped child, a joint axis, an
//! rpy convention) shows at 1e-6 or more; iCub's joint origins near
//! pitch ±π/2 used to cost 4e-11 through an Euler-angle round trip.
//!
//! Needs the URDFs (`./dev.sh robot-data`); each file's sha256 is checked
//! against the manifest and the reference.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use gaitlab_core::api::model::RobotModel;
use gaitlab_core::api::urdf::URDF_CAPS;
use gaitlab_core::dynamics::{BaseMotion, RneaData, rnea_fixed, rnea_floating};
use gaitlab_core::kinematics::{center_of_mass, com_jacobian, forward_kinematics};
use gaitlab_core::model::inertia::InertiaPolicy;
use gaitlab_core::model::urdf::{UrdfFoot, UrdfOptions, import};
use gaitlab_core::model::{Data, Model, Side};
use nalgebra::{Isometry3, Point2, Quaternion, Translation3, UnitQuaternion, Vector3};
use serde_json::Value;
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

/// Relative tolerance (module doc).
const TOLERANCE: f64 = 1e-12;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap().to_path_buf()
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

fn vector(v: &Value) -> Vector3<f64> {
    Vector3::from_column_slice(&floats(v))
}

/// The largest error of `got` against `want`, relative to `want`'s largest
/// magnitude; fails above the tolerance, naming the robot, case and entry.
fn relative(what: &str, got: &[f64], want: &[f64]) -> f64 {
    assert_eq!(got.len(), want.len(), "{what}: lengths");
    let scale = want.iter().fold(0.0_f64, |m, x| m.max(x.abs())).max(f64::MIN_POSITIVE);
    let mut worst: f64 = 0.0;
    for (k, (a, b)) in got.iter().zip(want).enumerate() {
        let e = (a - b).abs() / scale;
        assert!(e <= TOLERANCE, "{what}[{k}]: ours {a} vs Pinocchio {b} (relative error {e:e}, scale {scale:e})");
        worst = worst.max(e);
    }
    worst
}

/// CoM, CoM Jacobian, fixed and floating RNEA of `model` at every case of
/// `reference`; the largest relative error of each.
fn compare(name: &str, model: &Model, reference: &Value) -> [f64; 4] {
    let g = reference["gravity"].as_f64().unwrap();
    assert!((model.total_mass() - reference["mass"].as_f64().unwrap()).abs() <= TOLERANCE * model.total_mass());

    let order: Vec<usize> = reference["joint_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| model.joint_index(n.as_str().unwrap()).unwrap_or_else(|| panic!("{name}: no joint {n}")))
        .collect();
    assert_eq!(order.len(), model.nq(), "{name}: joint count");
    let ours = |pin: &[f64]| {
        let mut v = vec![0.0; model.nq()];
        for (k, &j) in order.iter().enumerate() {
            v[j] = pin[k];
        }
        v
    };
    let (mut data, mut rnea) = (Data::new(model), RneaData::new(model));
    let mut tau = vec![0.0; model.nq()];
    let mut worst = [0.0_f64; 4];
    for (c, case) in reference["cases"].as_array().unwrap().iter().enumerate() {
        let what = |q: &str| format!("{name} case {c}: {q}");
        let (q, v, a) = (ours(&floats(&case["q"])), ours(&floats(&case["v"])), ours(&floats(&case["a"])));
        let b = &case["base"];
        let xyzw = floats(&b["quaternion_xyzw"]);
        let rotation = UnitQuaternion::from_quaternion(Quaternion::new(xyzw[3], xyzw[0], xyzw[1], xyzw[2]));
        let placement = Isometry3::from_parts(Translation3::from(vector(&b["position"])), rotation);

        forward_kinematics(model, &mut data, &placement, &q);
        let com = center_of_mass(model, &mut data);
        worst[0] = worst[0].max(relative(&what("com"), com.coords.as_slice(), &floats(&case["com"])));
        com_jacobian(model, &mut data);
        let want = floats(&case["com_jacobian"]);
        let n = 6 + model.nq();
        let mut got = vec![0.0; 3 * n];
        for r in 0..3 {
            for k in 0..6 {
                got[r * n + k] = data.com_jacobian[(r, k)];
            }
            for (p, &j) in order.iter().enumerate() {
                got[r * n + 6 + p] = data.com_jacobian[(r, 6 + j)];
            }
        }
        worst[1] = worst[1].max(relative(&what("com_jacobian"), &got, &want));

        rnea_fixed(model, &mut data, &mut rnea, &q, &v, &a, g, &mut tau);
        let got: Vec<f64> = order.iter().map(|&j| tau[j]).collect();
        worst[2] = worst[2].max(relative(&what("fixed_tau"), &got, &floats(&case["fixed_tau"])));

        let base = BaseMotion {
            placement,
            linear_velocity: vector(&b["linear_velocity"]),
            angular_velocity: vector(&b["angular_velocity"]),
            linear_acceleration: vector(&b["linear_acceleration"]),
            angular_acceleration: vector(&b["angular_acceleration"]),
        };
        let residual = rnea_floating(model, &mut data, &mut rnea, &base, &q, &v, &a, g, &[], &mut tau);
        let local = residual.in_frame(&rotation);
        let got: Vec<f64> =
            local.force.iter().chain(local.moment.iter()).copied().chain(order.iter().map(|&j| tau[j])).collect();
        worst[3] = worst[3].max(relative(&what("floating_tau"), &got, &floats(&case["floating_tau"])));
    }
    worst
}

#[test]
fn every_imported_humanoid_agrees_with_pinocchio() {
    let root = repo();
    let manifest: Value =
        serde_json::from_str(&std::fs::read_to_string(root.join("tests/data/example-robot-data.json")).unwrap())
            .unwrap();
    let mut compared = 0;
    let mut table = Vec::new();
    for f in manifest["files"].as_array().unwrap() {
        let name = f["name"].as_str().unwrap();
        let reference = root.join(format!("tests/reference/example-robot-data/{name}.json"));
        let reference = std::fs::read_to_string(&reference).unwrap_or_else(|e| panic!("{name}: no reference ({e})"));
        let reference: Value = serde_json::from_str(&reference).unwrap();
        assert_eq!(reference["pinocchio_version"], "4.1.0");
        assert_eq!(reference["urdf_sha256"], f["sha256"], "{name}: the reference is of another file");
        let path = root.join("target/example-robot-data").join(f["path"].as_str().unwrap());
        let bytes = std::fs::read(&path)
            .unwrap_or_else(|e| panic!("{name}: {} ({e}); run `./dev.sh robot-data`", path.display()));
        let digest: String = Sha256::digest(&bytes).iter().map(|b| format!("{b:02x}")).collect();
        assert_eq!(digest, f["sha256"].as_str().unwrap(), "{name}: {} is not the manifest's file", path.display());
        let sole = vec![
            Point2::new(0.05, 0.025),
            Point2::new(-0.05, 0.025),
            Point2::new(-0.05, -0.025),
            Point2::new(0.05, -0.025),
        ];
        let feet: Vec<UrdfFoot> = [(Side::Left, "left"), (Side::Right, "right")]
            .into_iter()
            .map(|(side, key)| UrdfFoot {
                side,
                link: f["feet"][key].as_str().unwrap().into(),
                sole: Some((Isometry3::identity(), sole.clone())),
            })
            .collect();
        let text = String::from_utf8(bytes).unwrap();
        let options = UrdfOptions { inertia: InertiaPolicy::Keep };
        let (model, _) =
            import(&text, &feet, None, &URDF_CAPS, &options).unwrap_or_else(|e| panic!("{name}: rejected: {e:?}"));
        // The model as imported, and as it comes back from the wire (the
        // import's reply sent inline: origins as xyz + rpy, inertias as six
        // entries), which is what a user of the API computes with.
        let wire: RobotModel =
            serde_json::from_str(&serde_json::to_string(&RobotModel::from_model(&model)).unwrap()).unwrap();
        let wired = wire.to_model("/robot/model").unwrap_or_else(|p| panic!("{name}: the wire model: {p:?}"));
        let worst = compare(name, &model, &reference);
        let worst_wire = compare(&format!("{name} (wire)"), &wired, &reference);
        compared += 1;
        table.push(format!(
            "{name}: {} joints, max relative error (imported | through the wire): CoM {:.1e} | {:.1e}, CoM Jacobian {:.1e} | {:.1e}, fixed RNEA {:.1e} | {:.1e}, floating RNEA {:.1e} | {:.1e}",
            model.nq(),
            worst[0],
            worst_wire[0],
            worst[1],
            worst_wire[1],
            worst[2],
            worst_wire[2],
            worst[3],
            worst_wire[3]
        ));
    }
    println!("{}", table.join("\n"));
    assert_eq!(compared, 20, "every file of the manifest is compared");
}

/// Mimic joints (Pinocchio 3+'s: no coordinate of their own, Jacobian
/// columns and torques folded onto the source): `tests/data/biped12_mimic.urdf`
/// has a revolute, an unaligned revolute and a prismatic mimic joint on arms
/// (Talos's and Romeo's grippers, compared above, are all revolute). Same
/// comparisons and tolerance, on the imported and the wire model.
#[test]
fn mimic_joints_agree_with_pinocchio() {
    let root = repo();
    let reference: Value = serde_json::from_str(
        &std::fs::read_to_string(root.join("tests/reference/pinocchio_biped12_mimic.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(reference["pinocchio_version"], "4.1.0");
    assert_eq!(reference["mimic_joints"].as_array().unwrap().len(), 3);
    let text = std::fs::read_to_string(root.join("tests/data/biped12_mimic.urdf")).unwrap();
    let feet = [(Side::Left, "l_sole"), (Side::Right, "r_sole")].map(|(side, link)| UrdfFoot {
        side,
        link: link.into(),
        sole: None,
    });
    let (model, _) = import(&text, &feet, None, &URDF_CAPS, &UrdfOptions::default()).unwrap();
    assert_eq!((model.nq(), model.moving_joints().len()), (14, 17));
    let wire: RobotModel =
        serde_json::from_str(&serde_json::to_string(&RobotModel::from_model(&model)).unwrap()).unwrap();
    let wired = wire.to_model("/robot/model").unwrap();
    assert_eq!(wired.nq(), 14);
    let worst = compare("biped12_mimic", &model, &reference);
    let worst_wire = compare("biped12_mimic (wire)", &wired, &reference);
    println!("biped12_mimic: max relative error (imported | wire): {worst:?} | {worst_wire:?}");
}
