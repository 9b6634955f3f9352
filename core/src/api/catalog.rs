//! The actuator catalogue: `core/src/actuation/catalog.json` (every entry
//! in the wire form of [`super::actuators::ActuatorSpec`], every number
//! with its source; the sources, readings and gaps are documented in
//! [`crate::actuation::catalog`]), embedded at compile time, parsed and
//! validated once, at the first call of [`catalog`], into the domain's
//! [`Actuator`]s.

use super::actuators::ActuatorSpec;
use crate::actuation::catalog::{Access, Actuator};
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::collections::HashSet;
use std::sync::OnceLock;

/// The catalogue data, embedded at compile time.
const CATALOG_JSON: &str = include_str!("../actuation/catalog.json");

/// The catalogue file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CatalogFile {
    /// What the file is.
    pub about: String,
    /// The entries.
    pub actuators: Vec<ActuatorSpec>,
}

/// Every catalogued actuator, in file order, parsed and validated at the
/// first call.
///
/// # Panics
///
/// If the embedded `catalog.json` is invalid, which is a bug caught by the
/// test `catalog_parses_and_validates`, never a consequence of input.
pub fn catalog() -> &'static [Actuator] {
    static CATALOG: OnceLock<Vec<Actuator>> = OnceLock::new();
    CATALOG.get_or_init(|| {
        load(CATALOG_JSON).unwrap_or_else(|e| panic!("the embedded actuator catalogue is invalid (a bug): {e}"))
    })
}

/// The catalogued actuator with this id.
pub fn find(id: &str) -> Option<&'static Actuator> {
    catalog().iter().find(|a| a.id() == id)
}

/// Parses and validates a catalogue: every entry valid by
/// [`Actuator::custom`]'s rules, unique ids, at least one source per entry
/// with a document and at least one pointer, secondary sources naming who
/// quotes them, every pointer resolving, and every number and boolean of
/// an entry covered by some source's pointer. Reports every problem.
fn load(text: &str) -> Result<Vec<Actuator>, String> {
    let file: CatalogFile = serde_json::from_str(text).map_err(|e| format!("catalog.json does not parse: {e}"))?;
    let tree: Value = serde_json::from_str(text).map_err(|e| format!("catalog.json does not parse: {e}"))?;
    let trees = tree.get("actuators").and_then(Value::as_array).map_or(&[][..], Vec::as_slice);
    let mut errors = Vec::new();
    let mut seen = HashSet::new();
    let mut actuators = Vec::with_capacity(file.actuators.len());
    for (i, spec) in file.actuators.iter().enumerate() {
        let label = format!("actuators/{i} ({})", spec.id());
        let mut say = |m: String| errors.push(format!("{label}: {m}"));
        let a = match spec.to_actuator() {
            Ok(a) => a,
            Err(problems) => {
                problems.iter().for_each(|p| say(p.to_string()));
                continue;
            }
        };
        if !seen.insert(a.id().to_string()) {
            say("repeats an id".into());
        }
        if a.sources().is_empty() {
            say("has no source".into());
        }
        let Some(tree) = trees.get(i) else {
            say("missing from the JSON tree".into());
            continue;
        };
        for (k, s) in a.sources().iter().enumerate() {
            if s.document.trim().is_empty() {
                say(format!("sources/{k}: names no document"));
            }
            if s.what.is_empty() {
                say(format!("sources/{k}: covers nothing (empty what)"));
            }
            if s.access == Access::Secondary && s.via.as_deref().is_none_or(|v| v.trim().is_empty()) {
                say(format!("sources/{k}: a secondary source must say who quotes the document (via)"));
            }
            for w in &s.what {
                if !w.starts_with('/') || w.starts_with("/sources") || tree.pointer(w).is_none() {
                    say(format!("sources/{k}: pointer {w:?} names no field of the entry"));
                }
            }
        }
        let mut leaves = Vec::new();
        leaf_pointers(tree, String::new(), &mut leaves);
        for leaf in leaves {
            let covered =
                a.sources().iter().flat_map(|s| &s.what).any(|w| {
                    leaf == *w || (leaf.starts_with(w.as_str()) && leaf.as_bytes().get(w.len()) == Some(&b'/'))
                });
            if !covered {
                say(format!("{leaf} has no source"));
            }
        }
        actuators.push(a);
    }
    if errors.is_empty() { Ok(actuators) } else { Err(errors.join("; ")) }
}

/// JSON pointers of every number and boolean under `v`, skipping the
/// entry's `sources`.
fn leaf_pointers(v: &Value, at: String, out: &mut Vec<String>) {
    match v {
        Value::Number(_) | Value::Bool(_) => out.push(at),
        Value::Array(items) => {
            for (i, x) in items.iter().enumerate() {
                leaf_pointers(x, format!("{at}/{i}"), out);
            }
        }
        Value::Object(fields) => {
            for (k, x) in fields {
                if !(at.is_empty() && k == "sources") {
                    leaf_pointers(x, format!("{at}/{k}"), out);
                }
            }
        }
        Value::Null | Value::String(_) => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actuation::catalog::{ForceSpeed, TorqueSpeed, kg_cm_to_nm, rpm_to_radps, s_per_60deg_to_radps};
    use crate::actuation::sizing::{SizingSettings, Verdict, size};

    /// Relative closeness for numbers that went through a decimal
    /// conversion: only f64 round-off separates them.
    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * a.abs().max(b.abs())
    }

    fn get(id: &str) -> &'static Actuator {
        find(id).unwrap_or_else(|| panic!("{id} is catalogued"))
    }

    fn stall_at(id: &str, supply_v: f64) -> f64 {
        get(id)
            .rating_at(supply_v)
            .map(|r| r.torque_speed.peak_torque_nm())
            .unwrap_or_else(|| panic!("{id} at {supply_v} V"))
    }

    #[test]
    fn catalog_parses_and_validates() {
        let list = load(CATALOG_JSON).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(list.len(), 12);
        assert_eq!(catalog().len(), 12);
        for a in &list {
            assert!(!a.sources().is_empty(), "{} has a source", a.id());
        }
        // Every number in the file, sources aside, is finite and positive
        // (JSON has no NaN; positivity is checked here independently of
        // the validation rules).
        let tree: Value = serde_json::from_str(CATALOG_JSON).expect("parses");
        let mut leaves = Vec::new();
        for entry in tree["actuators"].as_array().expect("a list") {
            leaves.clear();
            leaf_pointers(entry, String::new(), &mut leaves);
            for leaf in &leaves {
                if let Some(x) = entry.pointer(leaf).and_then(Value::as_f64) {
                    assert!(x.is_finite() && x > 0.0, "{}{leaf} = {x}", entry["id"]);
                }
            }
        }
    }

    #[test]
    fn kinds_and_ids() {
        let kinds: Vec<_> = catalog().iter().map(|a| (a.id(), a.kind().name())).collect();
        assert_eq!(
            kinds,
            [
                ("hitec_hs645mg", "rotary_servo"),
                ("hitec_hs82mg", "rotary_servo"),
                ("actuonix_l12_100_50", "linear_actuator"),
                ("actuonix_l12_100_100", "linear_actuator"),
                ("actuonix_l12_100_210", "linear_actuator"),
                ("firgelli_l12_virgala2022", "linear_actuator"),
                ("forrest_hip_1", "joint_drive"),
                ("forrest_hip_2", "joint_drive"),
                ("forrest_hip_3", "joint_drive"),
                ("forrest_knee", "joint_drive"),
                ("forrest_ankle_1", "joint_drive"),
                ("forrest_ankle_2", "joint_drive"),
            ]
        );
        assert!(find("no_such_actuator").is_none());
    }

    /// The catalogue's SI numbers are the datasheets' numbers converted.
    #[test]
    fn catalogue_numbers_are_the_published_ones_converted() {
        let hs645 = get("hitec_hs645mg");
        for (v, kg_cm, s60) in [(4.8, 7.7, 0.24), (6.0, 9.6, 0.20)] {
            let TorqueSpeed::Line { stall_torque_nm, no_load_speed_radps } =
                hs645.rating_at(v).expect("rated").torque_speed
            else {
                panic!("a servo datasheet gives a line");
            };
            assert!(close(stall_torque_nm, kg_cm_to_nm(kg_cm)), "{v} V");
            assert!(close(no_load_speed_radps, s_per_60deg_to_radps(s60)), "{v} V");
        }
        assert_eq!(hs645.mass_kg(), Some(0.055));
        assert!(close(stall_at("hitec_hs82mg", 6.0), kg_cm_to_nm(3.4)));
        assert!(get("hitec_hs82mg").rating_at(6.0).is_some_and(|r| r.torque_speed.max_speed_radps().is_none()));
        assert!(get("hitec_hs82mg").rating_at(4.8).is_none());
        assert_eq!(get("hitec_hs82mg").mass_kg(), Some(0.019));

        // Zhu & Thomas 2023 Table 2: max torque [N·m], max speed [rpm].
        let table2 = [
            ("forrest_hip_1", 120.0, 31.9),
            ("forrest_hip_2", 107.0, 19.9),
            ("forrest_hip_3", 315.0, 29.0),
            ("forrest_knee", 195.0, 15.8),
            ("forrest_ankle_1", 212.0, 35.0),
            ("forrest_ankle_2", 138.0, 47.0),
        ];
        for (id, torque, rpm) in table2 {
            let r = get(id).rotary().expect("rotary");
            assert_eq!(r.ratings.len(), 1);
            let TorqueSpeed::Limits { max_torque_nm, max_speed_radps } = r.ratings[0].torque_speed else {
                panic!("{id}: Table 2 gives limits");
            };
            assert!(close(max_torque_nm, torque) && close(max_speed_radps, rpm_to_radps(rpm)), "{id}");
            assert_eq!(r.ratings[0].supply_v, None);
            assert_eq!(get(id).mass_kg(), None);
        }
    }

    /// The FORREST preset's joint limits come from the same Table 2.
    #[test]
    fn forrest_joint_drives_match_the_preset_limits() {
        let model = crate::model::presets::preset("forrest").expect("preset");
        let pairs = [
            ("hip_yaw", "forrest_hip_1"),
            ("hip_roll", "forrest_hip_2"),
            ("hip_pitch", "forrest_hip_3"),
            ("knee", "forrest_knee"),
            ("ankle_pitch", "forrest_ankle_1"),
            ("ankle_roll", "forrest_ankle_2"),
        ];
        for side in ["l_", "r_"] {
            for (joint, id) in pairs {
                let name = format!("{side}{joint}");
                let j = &model.joints()[model.joint_index(&name).expect("joint")];
                let ts = get(id).rotary().expect("rotary").ratings[0].torque_speed;
                assert_eq!(j.limits.effort, Some(ts.peak_torque_nm()), "{name}");
                let (a, b) = (j.limits.velocity.expect("rated"), ts.max_speed_radps().expect("rated"));
                assert!(close(a, b), "{name}: {a} vs {b}");
            }
        }
    }

    /// Virgala et al. 2022 §7: the HS-645MG needs 585 N·mm against "9.6 kg·cm (i.e.,
    /// 942 N·mm)" at 6 V. 9.6 × 9.80665 × 10 = 941.4384 N·mm = 0.9414 N·m;
    /// the paper rounds up to 942.
    #[test]
    fn virgala2022_hs645mg_check() {
        let stall = stall_at("hitec_hs645mg", 6.0);
        assert!(close(stall, 9.6 * 9.80665 * 1e-2));
        assert!((stall - 0.9414).abs() < 5e-5);
        assert!((stall * 1e3 - 942.0).abs() < 1.0, "the paper's 942 N·mm is 941.4 rounded");
        assert!(0.585 < stall);
    }

    /// Virgala et al. 2022 §7.1: the HS-82MG needs 28.5 N·mm against "3.4 kg·cm (333.5
    /// N·mm)" at 6 V. 3.4 × 98.0665 = 333.4261 N·mm; the paper prints 333.5.
    #[test]
    fn virgala2022_hs82mg_check() {
        let stall = stall_at("hitec_hs82mg", 6.0);
        assert!(close(stall * 1e3, 333.4261));
        assert!((stall * 1e3 - 333.5).abs() < 0.1);
        assert!(0.0285 < stall);
    }

    /// Virgala et al. 2022 §7: the L12 needs 12 N against a "maximum working load …
    /// 24.5 N". The paper's figure is its own entry; no Actuonix gearing
    /// has it, and every one exceeds 12 N.
    #[test]
    fn virgala2022_l12_check() {
        let paper = get("firgelli_l12_virgala2022").linear().expect("linear");
        assert_eq!(paper.max_force_n, 24.5);
        assert!(12.0 < paper.max_force_n);
        assert!(paper.self_locking);
        assert_eq!(get("firgelli_l12_virgala2022").mass_kg(), Some(0.056));
        let gearings: Vec<_> = ["actuonix_l12_100_50", "actuonix_l12_100_100", "actuonix_l12_100_210"]
            .map(|id| {
                let l = get(id).linear().expect("linear");
                (l.gear_ratio, l.max_force_n)
            })
            .to_vec();
        assert_eq!(gearings, [(Some(50.0), 22.0), (Some(100.0), 42.0), (Some(210.0), 80.0)]);
        assert!(gearings.iter().all(|&(_, f)| f > 12.0 && (f - 24.5).abs() > 1.0));
    }

    #[test]
    fn l12_per_gearing_numbers() {
        let l50 = get("actuonix_l12_100_50").linear().expect("linear");
        assert_eq!(l50.no_load_speed_mps, Some(0.025));
        assert_eq!(l50.peak_power, Some(ForceSpeed { force_n: 17.0, speed_mps: 0.014 }));
        assert_eq!(l50.back_drive_force_n, Some(12.0));
        let l100 = get("actuonix_l12_100_100").linear().expect("linear");
        assert_eq!(l100.no_load_speed_mps, Some(0.012));
        assert_eq!((l100.peak_power, l100.back_drive_force_n), (None, None), "not found, so absent");
        let l210 = get("actuonix_l12_100_210").linear().expect("linear");
        assert_eq!(l210.no_load_speed_mps, Some(0.0065));
        assert_eq!(l210.peak_power, Some(ForceSpeed { force_n: 62.0, speed_mps: 0.0032 }));
        assert_eq!(l210.back_drive_force_n, Some(45.0));
        assert_eq!(l210.rated_supply_v, [6.0, 12.0]);
        for l in [l50, l100, l210] {
            assert_eq!((l.stroke_m, l.closed_length_m, l.duty_cycle_limit), (Some(0.1), Some(0.152), Some(0.2)));
            assert!(l.self_locking && l.stall_force_n.is_none());
        }
    }

    /// A catalogue is refused for an unknown field, an uncovered number, a
    /// stale pointer, a missing source, a repeated id or a bad number.
    #[test]
    fn broken_catalogues_are_refused() {
        let entry = |id: &str, extra: &str, sources: &str| {
            format!(
                r#"{{"id": "{id}", "name": "S", "kind": "rotary_servo", "mass_kg": 0.01,
                "ratings": [{{"supply_v": 6.0, "stall_torque_nm": 0.1}}]{extra}, "sources": {sources}}}"#
            )
        };
        let wrap = |entries: &[String]| format!(r#"{{"about": "", "actuators": [{}]}}"#, entries.join(", "));
        let one = |extra: &str, sources: &str| wrap(&[entry("s", extra, sources)]);
        let good = r#"[{"what": ["/mass_kg", "/ratings"], "document": "d", "revision": null, "url": null,
            "access": "primary", "via": null, "note": null}]"#;
        assert!(load(&one("", good)).is_ok());
        let unknown = load(&one(r#", "colour": 1"#, good)).expect_err("unknown field");
        assert!(unknown.contains("colour"), "{unknown}");
        let uncovered = load(&one(r#", "continuous_torque_nm": 0.05"#, good)).expect_err("uncovered");
        assert!(uncovered.contains("/continuous_torque_nm has no source"), "{uncovered}");
        let stale = load(&one("", &good.replace("/ratings\"", "/ratings/3\""))).expect_err("stale pointer");
        assert!(stale.contains("names no field"), "{stale}");
        assert!(load(&one("", "[]")).expect_err("no source").contains("has no source"));
        let secondary = load(&one("", &good.replace("primary", "secondary"))).expect_err("via");
        assert!(secondary.contains("via"), "{secondary}");
        let negative = load(&one("", good).replace("0.01", "-0.01")).expect_err("negative");
        assert!(negative.contains("mass_kg"), "{negative}");
        let twice = load(&wrap(&[entry("s", "", good), entry("s", "", good)])).expect_err("repeated id");
        assert!(twice.contains("repeats an id"), "{twice}");
        assert!(load(&wrap(&[entry("s", "", good), entry("t", "", good)])).is_ok());
    }

    fn settings(sf: f64) -> SizingSettings {
        SizingSettings { safety_factor: sf, supply_v: Some(6.0), dt: 0.01 }
    }

    /// Virgala et al. 2022 §7: the HS-645MG needs 585 N·mm; at 6 V it gives 9.6 kg·cm
    /// = 941.4 N·mm (the paper rounds to 942): it passes with a safety
    /// factor of 941.4 / 585 = 1.609, so at S = 1.6 and fails at S = 1.7.
    #[test]
    fn virgala2022_hs645mg_holds_the_ankle() {
        let a = get("hitec_hs645mg");
        let effort = [0.2, 0.585, 0.4];
        let speed = [0.0; 3];
        let r = size(a, &effort, &speed, &settings(1.0));
        let peak = &r.checks[0];
        assert_eq!(peak.verdict, Verdict::Pass);
        assert!((peak.margin.unwrap() - 0.94144 / 0.585).abs() < 1e-4, "{:?}", peak.margin);
        assert_eq!(size(a, &effort, &speed, &settings(1.6)).overall, Verdict::Pass);
        assert_eq!(size(a, &effort, &speed, &settings(1.7)).overall, Verdict::Fail);
    }

    /// Virgala et al. 2022: the L12 needs 12 N of its 24.5 N (safety factor 2.04), and
    /// the HS-82MG 28.5 N·mm of its 3.4 kg·cm = 333.4 N·mm (11.7).
    #[test]
    fn virgala2022_l12_and_hs82mg_verdicts() {
        let l12 = get("firgelli_l12_virgala2022");
        let r = size(l12, &[5.0, 12.0], &[0.0, 0.0], &settings(1.0));
        assert!((r.checks[0].margin.unwrap() - 24.5 / 12.0).abs() < 1e-12);
        assert_eq!(r.overall, Verdict::Pass);
        assert_eq!(r.holding_power, Some(0.0), "the L12 is self-locking: {r:?}");
        let hs82 = get("hitec_hs82mg");
        let r = size(hs82, &[0.0285], &[0.0], &settings(1.0));
        assert!((r.checks[0].margin.unwrap() - 0.33343 / 0.0285).abs() < 1e-3, "{:?}", r.checks[0].margin);
        assert_eq!(r.overall, Verdict::Pass);
    }
}
