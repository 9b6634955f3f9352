//! The humanoid URDFs of PyPI's `example-robot-data` 6.0.0 wheel, imported
//! as users bring them: every file listed in
//! `tests/data/example-robot-data.json` must import, and a file that is
//! rejected fails this test by name with the import's error.
//!
//! The files are not committed (the wheel is 131 MB): `./dev.sh test`
//! (or `./dev.sh robot-data` alone) downloads the wheel into
//! `target/example-robot-data/`, checks its sha256 and unpacks its URDFs.
//! Each file's sha256 is checked here again before it is imported, so a
//! changed file fails by name rather than changing what is tested.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use gaitlab_core::api::urdf::URDF_CAPS;
use gaitlab_core::model::Side;
use gaitlab_core::model::inertia::InertiaPolicy;
use gaitlab_core::model::urdf::{UrdfFoot, UrdfOptions, import};
use nalgebra::{Isometry3, Point2};
use serde_json::Value;
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap().to_path_buf()
}

/// One URDF of the manifest: its name, text and the feet it names.
pub struct Robot {
    name: String,
    text: String,
    feet: Vec<UrdfFoot>,
}

/// Every URDF of the manifest, each checked against its sha256.
fn robots() -> Vec<Robot> {
    let root = repo();
    let manifest: Value =
        serde_json::from_str(&std::fs::read_to_string(root.join("tests/data/example-robot-data.json")).unwrap())
            .unwrap();
    let dir = root.join("target/example-robot-data");
    let mut out = Vec::new();
    for f in manifest["files"].as_array().unwrap() {
        let name = f["name"].as_str().unwrap().to_string();
        let path = dir.join(f["path"].as_str().unwrap());
        let bytes = std::fs::read(&path).unwrap_or_else(|e| {
            panic!("{name}: cannot read {} ({e}); run `./dev.sh robot-data` to fetch the wheel's URDFs", path.display())
        });
        let digest: String = Sha256::digest(&bytes).iter().map(|b| format!("{b:02x}")).collect();
        assert_eq!(digest, f["sha256"].as_str().unwrap(), "{name}: {} is not the file of the manifest", path.display());
        // A 10 cm × 5 cm sole at the foot link's origin: the feet's
        // collision geometry is not what these tests are about.
        let sole = || {
            let polygon = vec![
                Point2::new(0.05, 0.025),
                Point2::new(-0.05, 0.025),
                Point2::new(-0.05, -0.025),
                Point2::new(0.05, -0.025),
            ];
            Some((Isometry3::identity(), polygon))
        };
        let feet = [(Side::Left, "left"), (Side::Right, "right")]
            .into_iter()
            .map(|(side, key)| UrdfFoot { side, link: f["feet"][key].as_str().unwrap().to_string(), sole: sole() })
            .collect();
        out.push(Robot { name, text: String::from_utf8(bytes).unwrap(), feet });
    }
    assert_eq!(out.len(), 20, "the manifest lists the 20 humanoid URDFs of the wheel");
    out
}

/// Files that the import still rejects, each with a piece of its error:
/// the list only shrinks (a listed file that imports fails the test too).
const STILL_REJECTED: &[(&str, &str)] = &[];

#[test]
fn every_humanoid_of_example_robot_data_imports() {
    let mut failures = Vec::new();
    let mut report = Vec::new();
    for robot in robots() {
        let expected = STILL_REJECTED.iter().find(|(n, _)| *n == robot.name).map(|(_, m)| *m);
        match (import(&robot.text, &robot.feet, None, &URDF_CAPS, &UrdfOptions::default()), expected) {
            (Ok((model, warnings)), None) => {
                let inertias: Vec<&String> = warnings.iter().filter(|w| w.contains("kept as given")).collect();
                report.push(format!(
                    "{}: imported, {} joints, {} warnings, {} unphysical inertias kept{}",
                    robot.name,
                    model.nq(),
                    warnings.len(),
                    inertias.len(),
                    inertias.iter().map(|w| format!("\n    {w}")).collect::<String>()
                ));
                // The same file imports with its inertias repaired.
                let repair = UrdfOptions { inertia: InertiaPolicy::Repair };
                if let Err(e) = import(&robot.text, &robot.feet, None, &URDF_CAPS, &repair) {
                    failures.push(format!("{}: rejected with inertia repair: {e:?}", robot.name));
                }
            }
            (Ok(_), Some(_)) => failures.push(format!("{}: imports now; take it off STILL_REJECTED", robot.name)),
            (Err(e), Some(m)) if format!("{e:?}").contains(m) => {
                report.push(format!("{}: still rejected ({m})", robot.name))
            }
            (Err(e), _) => failures.push(format!("{}: rejected: {e:?}", robot.name)),
        }
    }
    println!("{}", report.join("\n"));
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
