//! Actuators on the wire: `GET /v1/actuators` (the catalogue) and the
//! inline actuators of a sizing request, in one shape — the shape of the
//! catalogue file itself (`core/src/actuation/catalog.json`), which
//! [`super::catalog`] reads through these types.
//!
//! Units are SI and named by suffix: N·m (`_nm`), rad/s (`_radps`), N
//! (`_n`), m/s (`_mps`), m (`_m`), kg (`_kg`), V (`_v`).

use super::catalog::catalog;
use super::json;
use super::problem::{FieldError, Problem, ProblemKind};
use crate::actuation::catalog::{
    Access, Actuator, ActuatorProblem, ForceSpeed, Linear, MotorConstants, Ratings, Rotary, RotaryRating, Source,
    TorqueSpeed,
};
use serde::{Deserialize, Serialize};

/// An actuator: a hobby servo, a robot joint's whole drive, or a linear
/// actuator.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[cfg_attr(feature = "openapi", schema(example = json!({
    "kind": "rotary_servo",
    "id": "my_servo",
    "name": "A 20 kg·cm servo",
    "mass_kg": 0.06,
    "ratings": [{"supply_v": 6.0, "stall_torque_nm": 1.96, "no_load_speed_radps": 6.0}]
})))]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ActuatorSpec {
    /// A geared DC motor rated at its output shaft (a hobby servo, or any
    /// motor with a published torque–speed line).
    RotaryServo {
        /// Identifier, unique in the catalogue.
        id: String,
        /// Human-readable name.
        name: String,
        /// Mass (kg), where known: ranks recommendations.
        #[serde(default)]
        mass_kg: Option<f64>,
        /// One rating per supply voltage (at least one; with several, each names its voltage).
        ratings: Vec<ServoRatingSpec>,
        /// Torque sustained indefinitely (N·m): the RMS check's rating.
        #[serde(default)]
        continuous_torque_nm: Option<f64>,
        /// Motor constants, for copper losses in the energy.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        motor: Option<MotorSpec>,
        /// Where the numbers come from (catalogue entries; optional inline).
        #[serde(default, skip_serializing_if = "Vec::is_empty")]
        sources: Vec<SourceSpec>,
    },
    /// A joint's whole drive rated at the joint by a maximum torque and a
    /// maximum speed (Zhu & Thomas 2023 Table 2).
    JointDrive {
        /// Identifier, unique in the catalogue.
        id: String,
        /// Human-readable name.
        name: String,
        /// Mass (kg), where known: ranks recommendations.
        #[serde(default)]
        mass_kg: Option<f64>,
        /// One rating per supply voltage (at least one; with several, each names its voltage).
        ratings: Vec<JointRatingSpec>,
        /// Torque sustained indefinitely (N·m): the RMS check's rating.
        #[serde(default)]
        continuous_torque_nm: Option<f64>,
        /// Motor constants, for copper losses in the energy.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        motor: Option<MotorSpec>,
        /// Where the numbers come from (catalogue entries; optional inline).
        #[serde(default, skip_serializing_if = "Vec::is_empty")]
        sources: Vec<SourceSpec>,
    },
    /// A linear actuator rated at its rod.
    LinearActuator {
        /// Identifier, unique in the catalogue.
        id: String,
        /// Human-readable name.
        name: String,
        /// Mass (kg), where known: ranks recommendations.
        #[serde(default)]
        mass_kg: Option<f64>,
        /// Gearbox reduction before the lead screw.
        #[serde(default)]
        gear_ratio: Option<f64>,
        /// Stroke (m).
        #[serde(default)]
        stroke_m: Option<f64>,
        /// Pin-to-pin length fully retracted (m).
        #[serde(default)]
        closed_length_m: Option<f64>,
        /// Supply voltages the ratings hold for (V).
        #[serde(default)]
        rated_supply_v: Vec<f64>,
        /// Largest working force (N): the peak check's rating.
        max_force_n: f64,
        /// Force at stall (N), at least `max_force_n`.
        #[serde(default)]
        stall_force_n: Option<f64>,
        /// Largest static load (N).
        #[serde(default)]
        max_static_force_n: Option<f64>,
        /// Speed without load (m/s).
        #[serde(default)]
        no_load_speed_mps: Option<f64>,
        /// The operating point of peak mechanical power: with the no-load
        /// speed it sets the force–speed line.
        #[serde(default)]
        peak_power: Option<ForceSpeedSpec>,
        /// Load above which the unpowered rod is pushed back (N).
        #[serde(default)]
        back_drive_force_n: Option<f64>,
        /// Largest fraction of time it may run, in (0, 1].
        #[serde(default)]
        duty_cycle_limit: Option<f64>,
        /// Whether it holds its position unpowered.
        self_locking: bool,
        /// Where the numbers come from.
        #[serde(default, skip_serializing_if = "Vec::is_empty")]
        sources: Vec<SourceSpec>,
    },
}

/// [`ActuatorSpec`] read externally tagged ([`json::InternallyTagged`]).
#[derive(Serialize, Deserialize)]
#[serde(remote = "ActuatorSpec", rename_all = "snake_case", deny_unknown_fields)]
enum ActuatorSpecTwin {
    RotaryServo {
        id: String,
        name: String,
        #[serde(default)]
        mass_kg: Option<f64>,
        ratings: Vec<ServoRatingSpec>,
        #[serde(default)]
        continuous_torque_nm: Option<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        motor: Option<MotorSpec>,
        #[serde(default, skip_serializing_if = "Vec::is_empty")]
        sources: Vec<SourceSpec>,
    },
    JointDrive {
        id: String,
        name: String,
        #[serde(default)]
        mass_kg: Option<f64>,
        ratings: Vec<JointRatingSpec>,
        #[serde(default)]
        continuous_torque_nm: Option<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        motor: Option<MotorSpec>,
        #[serde(default, skip_serializing_if = "Vec::is_empty")]
        sources: Vec<SourceSpec>,
    },
    LinearActuator {
        id: String,
        name: String,
        #[serde(default)]
        mass_kg: Option<f64>,
        #[serde(default)]
        gear_ratio: Option<f64>,
        #[serde(default)]
        stroke_m: Option<f64>,
        #[serde(default)]
        closed_length_m: Option<f64>,
        #[serde(default)]
        rated_supply_v: Vec<f64>,
        max_force_n: f64,
        #[serde(default)]
        stall_force_n: Option<f64>,
        #[serde(default)]
        max_static_force_n: Option<f64>,
        #[serde(default)]
        no_load_speed_mps: Option<f64>,
        #[serde(default)]
        peak_power: Option<ForceSpeedSpec>,
        #[serde(default)]
        back_drive_force_n: Option<f64>,
        #[serde(default)]
        duty_cycle_limit: Option<f64>,
        self_locking: bool,
        #[serde(default, skip_serializing_if = "Vec::is_empty")]
        sources: Vec<SourceSpec>,
    },
}

json::deserialize_internally_tagged!(ActuatorSpec, "kind", ActuatorSpecTwin);

/// A servo rating: the torque–speed line at one supply voltage.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct ServoRatingSpec {
    /// Supply voltage (V).
    pub supply_v: f64,
    /// Torque at zero speed (N·m): 1 kg·cm = 0.0980665 N·m.
    pub stall_torque_nm: f64,
    /// Speed at zero torque (rad/s): 0.2 s/60° = 5.236 rad/s. Without it only the peak is checked.
    #[serde(default)]
    pub no_load_speed_radps: Option<f64>,
}

/// A joint drive rating: a maximum torque and a maximum speed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct JointRatingSpec {
    /// Supply voltage (V), where stated.
    #[serde(default)]
    pub supply_v: Option<f64>,
    /// Largest torque (N·m).
    pub max_torque_nm: f64,
    /// Largest speed (rad/s).
    pub max_speed_radps: f64,
}

/// Motor constants of a geared DC motor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct MotorSpec {
    /// Torque constant at the motor shaft (N·m/A).
    pub torque_constant_nm_per_a: f64,
    /// Terminal resistance (Ω).
    pub terminal_resistance_ohm: f64,
    /// Reduction from motor to output (motor speed / output speed).
    pub gear_ratio: f64,
}

/// A force and a speed at one operating point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct ForceSpeedSpec {
    /// Force (N).
    pub force_n: f64,
    /// Speed (m/s).
    pub speed_mps: f64,
}

/// How a source's numbers were obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum AccessSpec {
    /// The document's own text was read.
    Primary,
    /// The document was located but not read; its numbers are as quoted by `via`.
    Secondary,
}

/// Where some of an entry's numbers come from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct SourceSpec {
    /// JSON pointers, relative to the entry, of the numbers this source gives.
    pub what: Vec<String>,
    /// The document: datasheet, product page, paper and section.
    pub document: String,
    /// Its revision or date, where stated.
    pub revision: Option<String>,
    /// Where it was found.
    pub url: Option<String>,
    /// Whether its text was read.
    pub access: AccessSpec,
    /// For secondary access: who quotes the document.
    pub via: Option<String>,
    /// Published values, conversions, caveats.
    pub note: Option<String>,
}

impl ActuatorSpec {
    /// The entry's id.
    pub fn id(&self) -> &str {
        match self {
            ActuatorSpec::RotaryServo { id, .. }
            | ActuatorSpec::JointDrive { id, .. }
            | ActuatorSpec::LinearActuator { id, .. } => id,
        }
    }

    /// The validated actuator, or every problem found (fields named
    /// relative to the entry).
    pub fn to_actuator(&self) -> Result<Actuator, Vec<ActuatorProblem>> {
        let rotary = |ratings: Vec<RotaryRating>, continuous: &Option<f64>, motor: &Option<MotorSpec>| Rotary {
            ratings,
            continuous_torque_nm: *continuous,
            motor: motor.as_ref().map(|m| MotorConstants {
                torque_constant_nm_per_a: m.torque_constant_nm_per_a,
                terminal_resistance_ohm: m.terminal_resistance_ohm,
                gear_ratio: m.gear_ratio,
            }),
        };
        let (id, name, mass, ratings, sources) = match self {
            ActuatorSpec::RotaryServo { id, name, mass_kg, ratings, continuous_torque_nm, motor, sources } => {
                let ratings = ratings
                    .iter()
                    .map(|r| RotaryRating {
                        supply_v: Some(r.supply_v),
                        torque_speed: match r.no_load_speed_radps {
                            Some(w) => TorqueSpeed::Line { stall_torque_nm: r.stall_torque_nm, no_load_speed_radps: w },
                            None => TorqueSpeed::StallTorqueOnly { stall_torque_nm: r.stall_torque_nm },
                        },
                    })
                    .collect();
                (id, name, mass_kg, Ratings::RotaryServo(rotary(ratings, continuous_torque_nm, motor)), sources)
            }
            ActuatorSpec::JointDrive { id, name, mass_kg, ratings, continuous_torque_nm, motor, sources } => {
                let ratings = ratings
                    .iter()
                    .map(|r| RotaryRating {
                        supply_v: r.supply_v,
                        torque_speed: TorqueSpeed::Limits {
                            max_torque_nm: r.max_torque_nm,
                            max_speed_radps: r.max_speed_radps,
                        },
                    })
                    .collect();
                (id, name, mass_kg, Ratings::JointDrive(rotary(ratings, continuous_torque_nm, motor)), sources)
            }
            ActuatorSpec::LinearActuator {
                id,
                name,
                mass_kg,
                gear_ratio,
                stroke_m,
                closed_length_m,
                rated_supply_v,
                max_force_n,
                stall_force_n,
                max_static_force_n,
                no_load_speed_mps,
                peak_power,
                back_drive_force_n,
                duty_cycle_limit,
                self_locking,
                sources,
            } => {
                let ratings = Ratings::LinearActuator(Linear {
                    gear_ratio: *gear_ratio,
                    stroke_m: *stroke_m,
                    closed_length_m: *closed_length_m,
                    rated_supply_v: rated_supply_v.clone(),
                    max_force_n: *max_force_n,
                    stall_force_n: *stall_force_n,
                    max_static_force_n: *max_static_force_n,
                    no_load_speed_mps: *no_load_speed_mps,
                    peak_power: peak_power.map(|p| ForceSpeed { force_n: p.force_n, speed_mps: p.speed_mps }),
                    back_drive_force_n: *back_drive_force_n,
                    duty_cycle_limit: *duty_cycle_limit,
                    self_locking: *self_locking,
                });
                (id, name, mass_kg, ratings, sources)
            }
        };
        let sources = sources.iter().map(SourceSpec::to_source).collect();
        Actuator::custom(id.clone(), name.clone(), *mass, ratings).map(|a| a.with_sources(sources))
    }

    /// The wire form of a validated actuator.
    pub fn from_actuator(a: &Actuator) -> ActuatorSpec {
        let sources: Vec<SourceSpec> = a.sources().iter().map(SourceSpec::from_source).collect();
        let (id, name, mass_kg) = (a.id().to_string(), a.name().to_string(), a.mass_kg());
        let motor = |r: &Rotary| {
            r.motor.map(|m| MotorSpec {
                torque_constant_nm_per_a: m.torque_constant_nm_per_a,
                terminal_resistance_ohm: m.terminal_resistance_ohm,
                gear_ratio: m.gear_ratio,
            })
        };
        match a.ratings() {
            Ratings::RotaryServo(r) => ActuatorSpec::RotaryServo {
                id,
                name,
                mass_kg,
                ratings: r
                    .ratings
                    .iter()
                    .map(|x| ServoRatingSpec {
                        supply_v: x.supply_v.unwrap_or(0.0),
                        stall_torque_nm: x.torque_speed.peak_torque_nm(),
                        no_load_speed_radps: x.torque_speed.max_speed_radps(),
                    })
                    .collect(),
                continuous_torque_nm: r.continuous_torque_nm,
                motor: motor(r),
                sources,
            },
            Ratings::JointDrive(r) => ActuatorSpec::JointDrive {
                id,
                name,
                mass_kg,
                ratings: r
                    .ratings
                    .iter()
                    .map(|x| JointRatingSpec {
                        supply_v: x.supply_v,
                        max_torque_nm: x.torque_speed.peak_torque_nm(),
                        max_speed_radps: x.torque_speed.max_speed_radps().unwrap_or(0.0),
                    })
                    .collect(),
                continuous_torque_nm: r.continuous_torque_nm,
                motor: motor(r),
                sources,
            },
            Ratings::LinearActuator(l) => ActuatorSpec::LinearActuator {
                id,
                name,
                mass_kg,
                gear_ratio: l.gear_ratio,
                stroke_m: l.stroke_m,
                closed_length_m: l.closed_length_m,
                rated_supply_v: l.rated_supply_v.clone(),
                max_force_n: l.max_force_n,
                stall_force_n: l.stall_force_n,
                max_static_force_n: l.max_static_force_n,
                no_load_speed_mps: l.no_load_speed_mps,
                peak_power: l.peak_power.map(|p| ForceSpeedSpec { force_n: p.force_n, speed_mps: p.speed_mps }),
                back_drive_force_n: l.back_drive_force_n,
                duty_cycle_limit: l.duty_cycle_limit,
                self_locking: l.self_locking,
                sources,
            },
        }
    }
}

impl SourceSpec {
    fn to_source(&self) -> Source {
        Source {
            what: self.what.clone(),
            document: self.document.clone(),
            revision: self.revision.clone(),
            url: self.url.clone(),
            access: match self.access {
                AccessSpec::Primary => Access::Primary,
                AccessSpec::Secondary => Access::Secondary,
            },
            via: self.via.clone(),
            note: self.note.clone(),
        }
    }

    fn from_source(s: &Source) -> SourceSpec {
        SourceSpec {
            what: s.what.clone(),
            document: s.document.clone(),
            revision: s.revision.clone(),
            url: s.url.clone(),
            access: match s.access {
                Access::Primary => AccessSpec::Primary,
                Access::Secondary => AccessSpec::Secondary,
            },
            via: s.via.clone(),
            note: s.note.clone(),
        }
    }
}

/// A 422 listing an inline actuator's problems under `at`, its detail
/// naming the actuator at `described` (`at` itself but for the
/// parallelogram's sizing, see [`super::drives::ActuatorRefError`]).
pub(crate) fn actuator_problem(at: &str, described: &str, problems: &[ActuatorProblem]) -> Problem {
    let mut p = Problem::new(
        ProblemKind::InvalidRequest,
        format!("{} problem(s) in the actuator at {described}", problems.len()),
    );
    p.errors = problems
        .iter()
        .map(|e| FieldError {
            pointer: if e.field.is_empty() { at.to_string() } else { format!("{at}/{}", e.field) },
            message: e.message.clone(),
        })
        .collect();
    p
}

/// `GET /v1/actuators`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ActuatorList {
    /// Every catalogued actuator with its ratings and sources.
    pub actuators: Vec<ActuatorSpec>,
}

/// The actuator catalogue.
pub fn list_actuators() -> ActuatorList {
    ActuatorList { actuators: catalog().iter().map(ActuatorSpec::from_actuator).collect() }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The wire form round-trips every catalogue entry exactly: what
    /// GET /v1/actuators shows is what sizing uses.
    #[test]
    fn catalogue_round_trips_through_the_wire_form() {
        for a in catalog() {
            let spec = ActuatorSpec::from_actuator(a);
            let back = spec.to_actuator().unwrap_or_else(|e| panic!("{}: {e:?}", a.id()));
            assert_eq!(&back, a);
        }
    }

    /// An inline actuator with a bad number names the field.
    #[test]
    fn inline_problems_name_the_field() {
        let spec: ActuatorSpec = serde_json::from_value(serde_json::json!({
            "kind": "rotary_servo", "id": "x", "name": "x",
            "ratings": [{"supply_v": 6.0, "stall_torque_nm": -1.0}]
        }))
        .unwrap();
        let p = actuator_problem("/joints/0/actuator", "/joints/0/actuator", &spec.to_actuator().unwrap_err());
        assert_eq!(p.errors[0].pointer, "/joints/0/actuator/ratings/0/stall_torque_nm");
    }
}
