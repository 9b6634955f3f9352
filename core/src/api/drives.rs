//! Drives on the wire, and `POST /v1/drives/evaluate`: a drive model over
//! a range of joint angles — its ratio, the joint torque and speed an
//! actuator's limits give through it, and for the ball-screw knee the lever
//! arm and stiffness of Zhu & Thomas 2023 eqs 5–8 (Fig. 8); for the parallel ankle
//! a grid of poses with reach, slider positions and capability (Figs.
//! 10–11).
//!
//! Every one-joint drive is evaluated the same way, from its own map: at a
//! position q the joint → actuator map of a unit joint speed gives the
//! ratio N(q) = ω_actuator / q̇ and the actuator position; the actuator →
//! joint map of the actuator's peak effort at rest gives the joint effort
//! available, τ_max N(q) η_f; the joint speed available is ω_max / |N(q)|.

use super::Ctx;
use super::actuators::ActuatorSpec;
use super::catalog::find;
use super::json;
use super::problem::Problem;
use super::validate::Bound;
use crate::actuation::ball_screw_knee::KneeParams;
use crate::actuation::catalog::{Actuator, ActuatorProblem};
use crate::actuation::drive_sweep::{PeakLimits, SweepError, default_range, peak_limits, sweep_ankle, sweep_curve};
use crate::actuation::group_sizing::actuator_fits;
use crate::actuation::parallel_ankle::{AnkleMotorLimits, AnkleParams, AnkleReach};
use crate::actuation::{
    BallScrewKnee, Drive, DriveError, DriveParam, Efficiency, GearDrive, GearParams, LinearLink, LinearLinkParams,
    LinkGeometry, ParallelAnkle, ServoDrive, ServoParams, SignedDrive,
};
use serde::{Deserialize, Serialize};

use super::limits::{MAX_CURVE_SAMPLES, MAX_GRID_SAMPLES};

/// Motoring and back-driven efficiency.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct EfficiencySpec {
    /// Motoring efficiency η_f in (0, 1]: actuator power = joint power / η_f.
    pub forward: f64,
    /// Back-driven efficiency η_b in (0, 1]: actuator power = joint power × η_b.
    pub backward: f64,
}

impl EfficiencySpec {
    fn or(v: Option<EfficiencySpec>, default: Efficiency) -> Efficiency {
        v.map_or(default, |e| Efficiency { forward: e.forward, backward: e.backward })
    }
}

/// How a joint's actuator drives it.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum DriveSpec {
    /// The actuator is the joint: a hobby servo's horn, or a joint drive
    /// rated at the joint (Zhu & Thomas 2023 Table 2).
    Direct {
        /// Joint position at the actuator's zero (rad), default 0.
        #[serde(default)]
        #[cfg_attr(feature = "openapi", schema(default = default_direct_mounting_offset_rad))]
        mounting_offset_rad: f64,
    },
    /// A gear or harmonic drive.
    Gear {
        /// Reduction N = motor speed / joint speed, > 0.
        ratio: f64,
        /// Efficiencies; default lossless.
        #[serde(default)]
        efficiency: Option<EfficiencySpec>,
    },
    /// Zhu & Thomas 2023's ball-screw knee (eqs 1–9; knee frame: axis at the
    /// origin, thigh fixed); every field defaults to FORREST's.
    BallScrewKnee {
        /// Thigh pivot A (m), default (0.235, 0.065).
        #[serde(default)]
        #[cfg_attr(feature = "openapi", schema(default = default_ball_screw_knee_thigh_point_m, min_items = 2, max_items = 2))]
        thigh_point_m: Option<[f64; 2]>,
        /// Calf pivot B at q = 0 (m), default (−0.08, 0.065).
        #[serde(default)]
        #[cfg_attr(feature = "openapi", schema(default = default_ball_screw_knee_calf_point_m, min_items = 2, max_items = 2))]
        calf_point_m: Option<[f64; 2]>,
        /// Screw lead per revolution (m), default 0.004.
        #[serde(default)]
        #[cfg_attr(feature = "openapi", schema(default = default_ball_screw_knee_screw_pitch_m))]
        screw_pitch_m: Option<f64>,
        /// Series spring stiffness (N/m), default 74,000.
        #[serde(default)]
        #[cfg_attr(feature = "openapi", schema(default = default_ball_screw_knee_spring_stiffness_n_per_m))]
        spring_stiffness_n_per_m: Option<f64>,
        /// The spring's largest force (N), default 1800.
        #[serde(default)]
        #[cfg_attr(feature = "openapi", schema(default = default_ball_screw_knee_spring_max_force_n))]
        spring_max_force_n: Option<f64>,
        /// Screw efficiency, default 0.9 both ways.
        #[serde(default)]
        efficiency: Option<EfficiencySpec>,
        /// Shortest and longest pivot distance the screw allows (m); default no travel check.
        #[serde(default)]
        #[cfg_attr(feature = "openapi", schema(min_items = 2, max_items = 2))]
        screw_length_range_m: Option<[f64; 2]>,
    },
    /// Zhu & Thomas 2023's two-slider parallel ankle (eqs 10–17) on two joints
    /// (pitch, roll); every field defaults to FORREST's.
    ParallelAnkle {
        /// Rod ends on the foot, A1 and A2, in the ankle frame at q = 0 (m).
        #[serde(default)]
        #[cfg_attr(feature = "openapi", schema(default = default_parallel_ankle_foot_points_m))]
        foot_points_m: Option<[[f64; 3]; 2]>,
        /// (y, z) of each slider's line (m).
        #[serde(default)]
        #[cfg_attr(feature = "openapi", schema(default = default_parallel_ankle_slider_lines_m))]
        slider_lines_m: Option<[[f64; 2]; 2]>,
        /// Rod length (m), default 0.185.
        #[serde(default)]
        #[cfg_attr(feature = "openapi", schema(default = default_parallel_ankle_rod_length_m))]
        rod_length_m: Option<f64>,
        /// Knee-to-ankle distance (m), default 0.405.
        #[serde(default)]
        #[cfg_attr(feature = "openapi", schema(default = default_parallel_ankle_calf_length_m))]
        calf_length_m: Option<f64>,
        /// Cable drum radius of each motor (m), default 0.01.
        #[serde(default)]
        #[cfg_attr(feature = "openapi", schema(default = default_parallel_ankle_drum_radius_m, min_items = 2, max_items = 2))]
        drum_radius_m: Option<[f64; 2]>,
        /// Slider travel, as positions along the calf from the ankle (m), default 0.12–0.23.
        #[serde(default)]
        #[cfg_attr(feature = "openapi", schema(default = default_parallel_ankle_slider_travel_m, min_items = 2, max_items = 2))]
        slider_travel_m: Option<[f64; 2]>,
        /// Cable spring stiffness (N/m), default 64,000.
        #[serde(default)]
        #[cfg_attr(feature = "openapi", schema(default = default_parallel_ankle_spring_stiffness_n_per_m))]
        spring_stiffness_n_per_m: Option<f64>,
        /// The springs' largest force (N), default 760.
        #[serde(default)]
        #[cfg_attr(feature = "openapi", schema(default = default_parallel_ankle_spring_max_force_n))]
        spring_max_force_n: Option<f64>,
        /// Efficiency per motor, default lossless.
        #[serde(default)]
        efficiency: Option<EfficiencySpec>,
        /// Sign of the robot's two joints against the paper's q11 (about y)
        /// and q12 (about z); default (−1, −1), the FORREST preset's.
        #[serde(default)]
        #[cfg_attr(feature = "openapi", schema(min_items = 2, max_items = 2))]
        joint_signs: Option<[f64; 2]>,
    },
    /// A linear actuator on a prismatic joint or pinned across a revolute one.
    LinearLink {
        /// How it meets the joint; default prismatic with zero extension at q = 0 (Virgala et al. 2022's v_L).
        #[serde(default)]
        geometry: Option<LinkGeometrySpec>,
        /// Stroke (m), default 0.1 (the L12-100).
        #[serde(default)]
        #[cfg_attr(feature = "openapi", schema(default = default_linear_link_stroke_m))]
        stroke_m: Option<f64>,
        /// The linkage's efficiency, default lossless.
        #[serde(default)]
        efficiency: Option<EfficiencySpec>,
    },
}

// The drives' defaults, for the schema (the Rust fields stay `Option`:
// the internally tagged twin reads them, and `resolve` takes each absent
// one from the drive's preset parameters). An efficiency's default is in
// its description only: openapi-python-client rejects an object as the
// default of an optional object (`tests/tests/generated_clients.rs`).
#[cfg(feature = "openapi")]
fn default_direct_mounting_offset_rad() -> f64 {
    0.0
}

#[cfg(feature = "openapi")]
fn default_ball_screw_knee_thigh_point_m() -> [f64; 2] {
    KneeParams::default().thigh_point_m
}

#[cfg(feature = "openapi")]
fn default_ball_screw_knee_calf_point_m() -> [f64; 2] {
    KneeParams::default().calf_point_m
}

#[cfg(feature = "openapi")]
fn default_ball_screw_knee_screw_pitch_m() -> f64 {
    KneeParams::default().screw_pitch_m
}

#[cfg(feature = "openapi")]
fn default_ball_screw_knee_spring_stiffness_n_per_m() -> f64 {
    KneeParams::default().spring_stiffness_n_per_m
}

#[cfg(feature = "openapi")]
fn default_ball_screw_knee_spring_max_force_n() -> f64 {
    KneeParams::default().spring_max_force_n
}

#[cfg(feature = "openapi")]
fn default_parallel_ankle_foot_points_m() -> [[f64; 3]; 2] {
    AnkleParams::default().foot_points_m
}

#[cfg(feature = "openapi")]
fn default_parallel_ankle_slider_lines_m() -> [[f64; 2]; 2] {
    AnkleParams::default().slider_lines_m
}

#[cfg(feature = "openapi")]
fn default_parallel_ankle_rod_length_m() -> f64 {
    AnkleParams::default().rod_length_m
}

#[cfg(feature = "openapi")]
fn default_parallel_ankle_calf_length_m() -> f64 {
    AnkleParams::default().calf_length_m
}

#[cfg(feature = "openapi")]
fn default_parallel_ankle_drum_radius_m() -> [f64; 2] {
    AnkleParams::default().drum_radius_m
}

#[cfg(feature = "openapi")]
fn default_parallel_ankle_slider_travel_m() -> [f64; 2] {
    AnkleParams::default().slider_travel_m
}

#[cfg(feature = "openapi")]
fn default_parallel_ankle_spring_stiffness_n_per_m() -> f64 {
    AnkleParams::default().spring_stiffness_n_per_m
}

#[cfg(feature = "openapi")]
fn default_parallel_ankle_spring_max_force_n() -> f64 {
    AnkleParams::default().spring_max_force_n
}

#[cfg(feature = "openapi")]
fn default_linear_link_stroke_m() -> f64 {
    LinearLinkParams::virgala2022_l12().stroke_m
}

/// [`DriveSpec`] read externally tagged ([`json::InternallyTagged`]).
#[derive(Serialize, Deserialize)]
#[serde(remote = "DriveSpec", rename_all = "snake_case", deny_unknown_fields)]
enum DriveSpecTwin {
    Direct {
        #[serde(default)]
        mounting_offset_rad: f64,
    },
    Gear {
        ratio: f64,
        #[serde(default)]
        efficiency: Option<EfficiencySpec>,
    },
    BallScrewKnee {
        #[serde(default)]
        thigh_point_m: Option<[f64; 2]>,
        #[serde(default)]
        calf_point_m: Option<[f64; 2]>,
        #[serde(default)]
        screw_pitch_m: Option<f64>,
        #[serde(default)]
        spring_stiffness_n_per_m: Option<f64>,
        #[serde(default)]
        spring_max_force_n: Option<f64>,
        #[serde(default)]
        efficiency: Option<EfficiencySpec>,
        #[serde(default)]
        screw_length_range_m: Option<[f64; 2]>,
    },
    ParallelAnkle {
        #[serde(default)]
        foot_points_m: Option<[[f64; 3]; 2]>,
        #[serde(default)]
        slider_lines_m: Option<[[f64; 2]; 2]>,
        #[serde(default)]
        rod_length_m: Option<f64>,
        #[serde(default)]
        calf_length_m: Option<f64>,
        #[serde(default)]
        drum_radius_m: Option<[f64; 2]>,
        #[serde(default)]
        slider_travel_m: Option<[f64; 2]>,
        #[serde(default)]
        spring_stiffness_n_per_m: Option<f64>,
        #[serde(default)]
        spring_max_force_n: Option<f64>,
        #[serde(default)]
        efficiency: Option<EfficiencySpec>,
        #[serde(default)]
        joint_signs: Option<[f64; 2]>,
    },
    LinearLink {
        #[serde(default)]
        geometry: Option<LinkGeometrySpec>,
        #[serde(default)]
        stroke_m: Option<f64>,
        #[serde(default)]
        efficiency: Option<EfficiencySpec>,
    },
}

json::deserialize_internally_tagged!(DriveSpec, "type", DriveSpecTwin);

/// Where a linear actuator sits.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum LinkGeometrySpec {
    /// A prismatic joint whose coordinate is the extension plus an offset.
    Prismatic {
        /// Extension at q = 0 (m).
        extension_at_zero_m: f64,
    },
    /// Pinned between the links of a revolute joint (axis at the origin, plane of motion).
    Revolute {
        /// Rear pin on the parent (m).
        #[cfg_attr(feature = "openapi", schema(min_items = 2, max_items = 2))]
        parent_point_m: [f64; 2],
        /// Rod-end pin on the child at q = 0 (m).
        #[cfg_attr(feature = "openapi", schema(min_items = 2, max_items = 2))]
        child_point_m: [f64; 2],
        /// Pin-to-pin length fully retracted (m).
        retracted_length_m: f64,
    },
}

/// [`LinkGeometrySpec`] read externally tagged ([`json::InternallyTagged`]).
#[derive(Serialize, Deserialize)]
#[serde(remote = "LinkGeometrySpec", rename_all = "snake_case", deny_unknown_fields)]
enum LinkGeometrySpecTwin {
    Prismatic { extension_at_zero_m: f64 },
    Revolute { parent_point_m: [f64; 2], child_point_m: [f64; 2], retracted_length_m: f64 },
}

json::deserialize_internally_tagged!(LinkGeometrySpec, "type", LinkGeometrySpecTwin);

/// A drive's type, as its `type` tag names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum DriveType {
    /// `direct`.
    Direct,
    /// `gear`.
    Gear,
    /// `ball_screw_knee`.
    BallScrewKnee,
    /// `parallel_ankle`.
    ParallelAnkle,
    /// `linear_link`.
    LinearLink,
}

impl DriveType {
    /// The tag (`"ball_screw_knee"`), for messages.
    pub fn name(self) -> &'static str {
        match self {
            DriveType::Direct => "direct",
            DriveType::Gear => "gear",
            DriveType::BallScrewKnee => "ball_screw_knee",
            DriveType::ParallelAnkle => "parallel_ankle",
            DriveType::LinearLink => "linear_link",
        }
    }
}

/// A drive's construction error at its field below `at` (`/drive`).
fn drive_problem(at: &str, e: DriveError) -> Problem {
    match e {
        DriveError::Parameter { field, .. } => match spec_field(field) {
            Some(f) => Problem::invalid(format!("{at}/{f}"), e.to_string()),
            None => Problem::invalid(at, e.to_string()),
        },
        _ => Problem::invalid(at, e.to_string()),
    }
}

/// Where a drive parameter sits in [`DriveSpec`], relative to the drive;
/// `None` for the inputs that are not part of a drive's description. The
/// wire names are the domain's ([`DriveParam::name`]); a linear link's
/// geometry is an object of its own.
fn spec_field(p: DriveParam) -> Option<String> {
    match p {
        DriveParam::ExtensionAtZero
        | DriveParam::ParentPoint
        | DriveParam::ChildPoint
        | DriveParam::RetractedLength => Some(format!("geometry/{}", p.name())),
        DriveParam::Ratio
        | DriveParam::Efficiency
        | DriveParam::MountingOffset
        | DriveParam::ScrewPitch
        | DriveParam::SpringStiffness
        | DriveParam::SpringMaxForce
        | DriveParam::ScrewLengthRange
        | DriveParam::ThighPoint
        | DriveParam::CalfPoint
        | DriveParam::Stroke
        | DriveParam::FootPoints
        | DriveParam::SliderLines
        | DriveParam::RodLength
        | DriveParam::DrumRadius
        | DriveParam::SliderTravel => Some(p.name().to_string()),
        DriveParam::MotorTorque
        | DriveParam::MotorSpeed
        | DriveParam::MotorLimits
        | DriveParam::Samples
        | DriveParam::ActuatorInertia => None,
    }
}

impl DriveSpec {
    /// The wire name of the drive type.
    pub fn type_name(&self) -> DriveType {
        match self {
            DriveSpec::Direct { .. } => DriveType::Direct,
            DriveSpec::Gear { .. } => DriveType::Gear,
            DriveSpec::BallScrewKnee { .. } => DriveType::BallScrewKnee,
            DriveSpec::ParallelAnkle { .. } => DriveType::ParallelAnkle,
            DriveSpec::LinearLink { .. } => DriveType::LinearLink,
        }
    }

    /// The validated drive; problems point under `at`.
    pub(crate) fn resolve(&self, at: &str) -> Result<SignedDrive, Problem> {
        let err = |e| drive_problem(at, e);
        let mut signs = [1.0; 2];
        let drive = match self {
            DriveSpec::Direct { mounting_offset_rad } => {
                Drive::Servo(ServoDrive::new(ServoParams { mounting_offset_rad: *mounting_offset_rad }).map_err(err)?)
            }
            DriveSpec::Gear { ratio, efficiency } => Drive::Gear(
                GearDrive::new(GearParams {
                    ratio: *ratio,
                    efficiency: EfficiencySpec::or(*efficiency, Efficiency::IDEAL),
                })
                .map_err(err)?,
            ),
            DriveSpec::BallScrewKnee {
                thigh_point_m,
                calf_point_m,
                screw_pitch_m,
                spring_stiffness_n_per_m,
                spring_max_force_n,
                efficiency,
                screw_length_range_m,
            } => {
                let d = KneeParams::default();
                Drive::BallScrewKnee(
                    BallScrewKnee::new(KneeParams {
                        thigh_point_m: thigh_point_m.unwrap_or(d.thigh_point_m),
                        calf_point_m: calf_point_m.unwrap_or(d.calf_point_m),
                        screw_pitch_m: screw_pitch_m.unwrap_or(d.screw_pitch_m),
                        spring_stiffness_n_per_m: spring_stiffness_n_per_m.unwrap_or(d.spring_stiffness_n_per_m),
                        spring_max_force_n: spring_max_force_n.unwrap_or(d.spring_max_force_n),
                        efficiency: EfficiencySpec::or(*efficiency, d.efficiency),
                        screw_length_range_m: screw_length_range_m.or(d.screw_length_range_m),
                    })
                    .map_err(err)?,
                )
            }
            DriveSpec::ParallelAnkle {
                foot_points_m,
                slider_lines_m,
                rod_length_m,
                calf_length_m,
                drum_radius_m,
                slider_travel_m,
                spring_stiffness_n_per_m,
                spring_max_force_n,
                efficiency,
                joint_signs,
            } => {
                let d = AnkleParams::default();
                signs = joint_signs.unwrap_or(crate::actuation::parallel_ankle::PRESET_TO_PAPER_SIGNS);
                if let Some(i) = signs.iter().position(|s| s.abs() != 1.0) {
                    return Err(Problem::invalid(format!("{at}/joint_signs/{i}"), "must be 1 or −1"));
                }
                Drive::ParallelAnkle(
                    ParallelAnkle::new(AnkleParams {
                        foot_points_m: foot_points_m.unwrap_or(d.foot_points_m),
                        slider_lines_m: slider_lines_m.unwrap_or(d.slider_lines_m),
                        rod_length_m: rod_length_m.unwrap_or(d.rod_length_m),
                        calf_length_m: calf_length_m.unwrap_or(d.calf_length_m),
                        drum_radius_m: drum_radius_m.unwrap_or(d.drum_radius_m),
                        slider_travel_m: slider_travel_m.unwrap_or(d.slider_travel_m),
                        spring_stiffness_n_per_m: spring_stiffness_n_per_m.unwrap_or(d.spring_stiffness_n_per_m),
                        spring_max_force_n: spring_max_force_n.unwrap_or(d.spring_max_force_n),
                        efficiency: EfficiencySpec::or(*efficiency, d.efficiency),
                    })
                    .map_err(err)?,
                )
            }
            DriveSpec::LinearLink { geometry, stroke_m, efficiency } => {
                let d = LinearLinkParams::virgala2022_l12();
                let geometry = match *geometry {
                    None => d.geometry,
                    Some(LinkGeometrySpec::Prismatic { extension_at_zero_m }) => {
                        LinkGeometry::Prismatic { extension_at_zero_m }
                    }
                    Some(LinkGeometrySpec::Revolute { parent_point_m, child_point_m, retracted_length_m }) => {
                        LinkGeometry::Revolute { parent_point_m, child_point_m, retracted_length_m }
                    }
                };
                let params = LinearLinkParams {
                    geometry,
                    stroke_m: stroke_m.unwrap_or(d.stroke_m),
                    efficiency: EfficiencySpec::or(*efficiency, d.efficiency),
                };
                Drive::LinearLink(LinearLink::new(params).map_err(err)?)
            }
        };
        Ok(SignedDrive { drive, signs })
    }
}

/// A catalogue id or an inline actuator.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(untagged)]
pub enum ActuatorRef {
    /// A catalogue id (`GET /v1/actuators`), e.g. `"hitec_hs645mg"`.
    Id(String),
    /// An inline actuator.
    Inline(Box<ActuatorSpec>),
}

/// By hand rather than `untagged`, so that a wrong inline actuator says
/// what is wrong with it rather than "matches no variant", and read
/// through `json::nested`, so that the problem points inside it.
impl<'de> Deserialize<'de> for ActuatorRef {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        match serde_json::Value::deserialize(d)? {
            serde_json::Value::String(id) => Ok(ActuatorRef::Id(id)),
            v @ serde_json::Value::Object(_) => json::nested(&v).map(|s| ActuatorRef::Inline(Box::new(s))),
            other => Err(D::Error::custom(format!(
                "expected a catalogue id (a string) or an inline actuator (an object with a kind), got {other}"
            ))),
        }
    }
}

/// Why an actuator reference names no actuator.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum ActuatorRefError {
    /// No catalogue entry has the id.
    Unknown(String),
    /// The inline actuator's problems, by field relative to it.
    Inline(Vec<ActuatorProblem>),
}

impl ActuatorRefError {
    /// The problem, pointing at `at`.
    pub(crate) fn problem(&self, at: &str) -> Problem {
        self.problem_described(at, at)
    }

    /// The problem pointing at `at`, an inline actuator's detail naming
    /// `described` (the parallelogram's sizing names its joint's actuator
    /// there: the detail it has always sent).
    pub(crate) fn problem_described(&self, at: &str, described: &str) -> Problem {
        match self {
            ActuatorRefError::Unknown(id) => {
                Problem::invalid(at, format!("no actuator '{id}' in the catalogue; GET /v1/actuators lists them"))
            }
            ActuatorRefError::Inline(problems) => super::actuators::actuator_problem(at, described, problems),
        }
    }
}

impl ActuatorRef {
    /// The actuator, or why there is none.
    pub(crate) fn actuator(&self) -> Result<Actuator, ActuatorRefError> {
        match self {
            ActuatorRef::Id(id) => find(id).cloned().ok_or_else(|| ActuatorRefError::Unknown(id.clone())),
            ActuatorRef::Inline(spec) => spec.to_actuator().map_err(ActuatorRefError::Inline),
        }
    }

    /// The actuator; problems point at `at`.
    pub(crate) fn resolve(&self, at: &str) -> Result<Actuator, Problem> {
        self.actuator().map_err(|e| e.problem(at))
    }
}

/// An actuator's limits given as numbers.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct ActuatorLimitsIn {
    /// Peak effort at the actuator (N·m, or N for a linear actuator).
    pub effort: f64,
    /// Peak speed at the actuator (rad/s, or m/s).
    pub speed: f64,
}

/// A drive over a range of joint positions.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[cfg_attr(feature = "openapi", schema(example = json!({
    "drive": {"type": "ball_screw_knee", "efficiency": {"forward": 1.0, "backward": 1.0}},
    "range": [-2.0, 0.5],
    "samples": 6,
    "actuator_limits": {"effort": 1.204, "speed": 267.9}
})))]
#[serde(deny_unknown_fields)]
pub struct DriveEvaluateRequest {
    /// The drive.
    pub drive: DriveSpec,
    /// Joint positions to sample, from and to (rad, or m for a prismatic
    /// link); for the ankle the first joint (q11). Default: the drive's
    /// working range (knee: between its dead centres; linear link: its
    /// stroke); required for the others.
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(min_items = 2, max_items = 2))]
    pub range: Option<[f64; 2]>,
    /// Samples along the range (2 to 10,000; default 101; ankle: per axis, 2 to 200, default 41).
    #[serde(default)]
    pub samples: Option<usize>,
    /// Ankle only: the second joint's (q12) range, default the same as `range`.
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(min_items = 2, max_items = 2))]
    pub range_2: Option<[f64; 2]>,
    /// The actuator whose limits to carry to the joint: a catalogue id or inline.
    #[serde(default)]
    pub actuator: Option<ActuatorRef>,
    /// Supply voltage for the actuator's rating (V).
    #[serde(default)]
    pub supply_v: Option<f64>,
    /// The actuator's limits as numbers (instead of `actuator`).
    #[serde(default)]
    pub actuator_limits: Option<ActuatorLimitsIn>,
}

/// A one-joint drive along its range.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct DriveCurve {
    /// Joint positions (rad | m).
    pub positions: Vec<f64>,
    /// Actuator position: shaft angle from its angle at q = 0 (rad), or extension (m).
    pub actuator_positions: Vec<f64>,
    /// Ratio N(q) = actuator speed / joint speed (rad/rad, m/rad, or 1).
    pub ratio: Vec<f64>,
    /// Whether the actuator (screw, rod) is outside its travel there.
    pub outside_travel: Vec<bool>,
    /// Joint effort the actuator's peak gives (N·m | N), motoring; with an actuator.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_joint_effort: Option<Vec<f64>>,
    /// Joint speed the actuator's peak speed gives (rad/s | m/s); with an actuator that has one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_joint_speed: Option<Vec<f64>>,
    /// Ball-screw knee: lever arm h (m), eq 5.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lever_arm_m: Option<Vec<f64>>,
    /// Ball-screw knee: stiffness k_s h² (N·m/rad), eq 8.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness_nm_per_rad: Option<Vec<f64>>,
    /// Ball-screw knee: the torque the spring's largest force allows (N·m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spring_limited_torque_nm: Option<Vec<f64>>,
    /// Ball-screw knee: where the lever arm peaks (rad) and its value (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lever_arm_peak: Option<[f64; 2]>,
    /// The positions the drive works in (rad | m): knee between its dead
    /// centres, linear link within its stroke.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub working_range: Option<[f64; 2]>,
}

/// Whether the ankle reaches a pose.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum AnkleReachOut {
    /// Assembled, non-singular, sliders within their travel.
    Reachable,
    /// Assembled and non-singular, but a slider is beyond its travel.
    OutsideTravel,
    /// The linkage's Jacobian is singular there.
    Singular,
    /// The linkage cannot be assembled there.
    NoAssembly,
}

/// One ankle pose.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct AnklePoseOut {
    /// The robot's (first, second) joint angles (rad).
    pub position_rad: [f64; 2],
    /// Whether the ankle reaches it.
    pub reach: AnkleReachOut,
    /// Slider positions (m) where assembled and non-singular.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sliders_m: Option<[f64; 2]>,
    /// det J (m²/rad²) where assembled and non-singular.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub det_jacobian: Option<f64>,
    /// Joint torques with both motors at peak torque, same direction (N·m); with an actuator.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torque_same_nm: Option<[f64; 2]>,
    /// The same, motors in opposite directions (N·m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torque_opposite_nm: Option<[f64; 2]>,
    /// Joint speeds with both motors at peak speed, same direction (rad/s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_same_radps: Option<[f64; 2]>,
    /// The same, opposite directions (rad/s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_opposite_radps: Option<[f64; 2]>,
}

/// A drive evaluated.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct DriveEvaluateResponse {
    /// The drive type.
    pub drive: DriveType,
    /// One-joint drives: the curves.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub curve: Option<DriveCurve>,
    /// The parallel ankle: the grid of poses, first joint outer.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grid: Option<Vec<AnklePoseOut>>,
    /// The actuator limits used (effort, speed at the actuator).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub actuator_limits: Option<ActuatorLimitsIn>,
}

fn check_range(at: &str, r: [f64; 2]) -> Result<[f64; 2], Problem> {
    if r.iter().all(|v| v.is_finite()) && r[0] < r[1] {
        Ok(r)
    } else {
        Err(Problem::invalid(at, "must be two finite numbers, from < to"))
    }
}

/// A sweep error as a problem: the drive's own at `/range`.
fn sweep_problem(e: SweepError) -> Problem {
    match e {
        SweepError::Drive(_) | SweepError::UnboundedSpeed => Problem::invalid("/range", e.to_string()),
        SweepError::Cancelled => super::cancel::cancelled(),
    }
}

/// Evaluates a drive over a range of joint positions, polling `ctx.cancel`
/// once per pose (the ankle's grid: 40,000 poses, 86 ms measured at the
/// cap with the reply).
pub fn evaluate_drive(req: DriveEvaluateRequest, ctx: &Ctx) -> Result<DriveEvaluateResponse, Problem> {
    let resolved = req.drive.resolve("/drive")?;
    let limits = match (&req.actuator, req.actuator_limits) {
        (Some(_), Some(_)) => {
            return Err(Problem::invalid("/actuator_limits", "give actuator or actuator_limits, not both"));
        }
        (Some(a), None) => {
            let a = a.resolve("/actuator")?;
            actuator_fits(a.kind(), &resolved.drive).map_err(|e| Problem::invalid("/actuator", e))?;
            Some(peak_limits(&a, req.supply_v))
        }
        (None, Some(l)) => {
            Bound::positive("N·m | N").check("/actuator_limits/effort", l.effort)?;
            Bound::positive("rad/s | m/s").check("/actuator_limits/speed", l.speed)?;
            Some(PeakLimits { effort: l.effort, speed: Some(l.speed) })
        }
        (None, None) => None,
    };
    let limits_out = limits.map(|l| ActuatorLimitsIn { effort: l.effort, speed: l.speed.unwrap_or(0.0) });
    let mut out =
        DriveEvaluateResponse { drive: req.drive.type_name(), curve: None, grid: None, actuator_limits: limits_out };
    if let Drive::ParallelAnkle(ankle) = &resolved.drive {
        let n = req.samples.unwrap_or(41);
        if !(2..=MAX_GRID_SAMPLES).contains(&n) {
            return Err(Problem::invalid("/samples", format!("{n} per axis; give 2 to {MAX_GRID_SAMPLES}")));
        }
        let Some(r1) = req.range else {
            return Err(Problem::invalid("/range", "the parallel ankle needs a range of joint angles (rad)"));
        };
        let r1 = check_range("/range", r1)?;
        let r2 = check_range("/range_2", req.range_2.unwrap_or(r1))?;
        let motor = match limits {
            Some(PeakLimits { effort, speed: Some(speed) }) => {
                Some(AnkleMotorLimits { torque_nm: [effort; 2], speed_rad_s: [speed; 2] })
            }
            Some(PeakLimits { speed: None, .. }) => {
                return Err(Problem::invalid(
                    "/actuator",
                    "the ankle's capability needs an actuator with a speed rating",
                ));
            }
            None => None,
        };
        let poses = sweep_ankle(ankle, resolved.signs, [r1, r2], n, motor, ctx.cancel).map_err(sweep_problem)?;
        out.grid = Some(poses.iter().map(ankle_pose_out).collect());
        return Ok(out);
    }

    let n = req.samples.unwrap_or(101);
    if !(2..=MAX_CURVE_SAMPLES).contains(&n) {
        return Err(Problem::invalid("/samples", format!("{n} samples; give 2 to {MAX_CURVE_SAMPLES}")));
    }
    let range = match (req.range, default_range(&resolved.drive)) {
        (Some(r), _) => check_range("/range", r)?,
        (None, Some(r)) => r,
        (None, None) => {
            return Err(Problem::invalid(
                "/range",
                "give the joint range to sample (this drive has no working range of its own)",
            ));
        }
    };
    let c = sweep_curve(&resolved, range, n, limits, ctx.cancel).map_err(sweep_problem)?;
    let knee = c.knee;
    out.curve = Some(DriveCurve {
        positions: c.positions,
        actuator_positions: c.actuator_positions,
        ratio: c.ratio,
        outside_travel: c.outside_travel,
        max_joint_effort: c.max_joint_effort,
        max_joint_speed: c.max_joint_speed,
        lever_arm_peak: knee.as_ref().map(|k| k.lever_arm_peak),
        lever_arm_m: knee.as_ref().map(|k| k.lever_arm_m.clone()),
        stiffness_nm_per_rad: knee.as_ref().map(|k| k.stiffness_nm_per_rad.clone()),
        spring_limited_torque_nm: knee.map(|k| k.spring_limited_torque_nm),
        working_range: c.working_range,
    });
    Ok(out)
}

/// One pose of the ankle's grid on the wire.
fn ankle_pose_out(p: &crate::actuation::drive_sweep::AnklePose) -> AnklePoseOut {
    let (name, sliders, det) = match p.reach {
        AnkleReach::Reachable { sliders_m, det_jacobian } => {
            (AnkleReachOut::Reachable, Some(sliders_m), Some(det_jacobian))
        }
        AnkleReach::OutsideTravel { sliders_m, det_jacobian } => {
            (AnkleReachOut::OutsideTravel, Some(sliders_m), Some(det_jacobian))
        }
        AnkleReach::Singular { .. } => (AnkleReachOut::Singular, None, None),
        AnkleReach::NoAssembly { .. } => (AnkleReachOut::NoAssembly, None, None),
    };
    let cap = p.capability;
    AnklePoseOut {
        position_rad: p.position_rad,
        reach: name,
        sliders_m: sliders,
        det_jacobian: det,
        torque_same_nm: cap.map(|c| c.torque_same_nm),
        torque_opposite_nm: cap.map(|c| c.torque_opposite_nm),
        speed_same_radps: cap.map(|c| c.velocity_same_rad_s),
        speed_opposite_radps: cap.map(|c| c.velocity_opposite_rad_s),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn eval(v: serde_json::Value) -> Result<DriveEvaluateResponse, Problem> {
        evaluate_drive(serde_json::from_value(v).unwrap(), &Ctx::detached())
    }

    /// Zhu & Thomas 2023 Fig. 8 through the API: the ideal FORREST knee with the
    /// motor Table 2 implies (1.204 N·m, 267.9 rad/s) peaks at 195 N·m and
    /// its slowest 1.6546 rad/s at −60.45°, stiffness k_s h*² = 786 N·m/rad.
    #[test]
    fn knee_curves_peak_near_60_degrees() {
        let knee = BallScrewKnee::new(KneeParams { efficiency: Efficiency::IDEAL, ..KneeParams::default() }).unwrap();
        let m = knee.motor_limits_from_rating(195.0, 15.8 * std::f64::consts::PI / 30.0);
        let r = eval(serde_json::json!({
            "drive": {"type": "ball_screw_knee", "efficiency": {"forward": 1.0, "backward": 1.0}},
            "range": [-2.0, 0.5], "samples": 2501,
            "actuator_limits": {"effort": m.torque_nm, "speed": m.speed_rad_s}
        }))
        .unwrap();
        let c = r.curve.unwrap();
        let torque = c.max_joint_effort.unwrap();
        let (k, peak) = torque.iter().enumerate().fold((0, 0.0), |(a, m), (k, &t)| if t > m { (k, t) } else { (a, m) });
        // 1 mrad grid: the peak's value to 1e-6 relative (h is flat
        // there), its position to the grid step.
        assert!((peak - 195.0).abs() < 195.0 * 1e-6, "{peak}");
        assert!((c.positions[k] + 1.0551).abs() < 1.5e-3, "{}", c.positions[k]);
        let speed = c.max_joint_speed.unwrap();
        assert!((speed[k] - 1.6546).abs() < 1e-4, "{}", speed[k]);
        let stiff = c.stiffness_nm_per_rad.unwrap();
        assert!((stiff[k] - 74_000.0 * 0.10308f64.powi(2)).abs() < 0.5, "{}", stiff[k]);
        assert!((c.lever_arm_peak.unwrap()[0] + 1.0551).abs() < 1e-4);
    }

    /// A gear of ratio 100 with the HS-645MG at 6 V: 100 × 0.9414 N·m and
    /// 5.236 / 100 rad/s at every position, ratio 100.
    #[test]
    fn gear_carries_limits_by_its_ratio() {
        let r = eval(serde_json::json!({
            "drive": {"type": "gear", "ratio": 100.0}, "range": [-1.0, 1.0], "samples": 3,
            "actuator": "hitec_hs645mg", "supply_v": 6.0
        }))
        .unwrap();
        let c = r.curve.unwrap();
        assert!(c.ratio.iter().all(|&n| (n - 100.0).abs() < 1e-12));
        assert!(c.max_joint_effort.unwrap().iter().all(|&t| (t - 94.14384).abs() < 1e-9));
        assert!(c.max_joint_speed.unwrap().iter().all(|&w| (w - 0.05235987755982988).abs() < 1e-15));
    }

    /// The ankle grid: the neutral pose is reachable with det J ≠ 0.
    #[test]
    fn ankle_grid_reaches_neutral() {
        let r = eval(serde_json::json!({
            "drive": {"type": "parallel_ankle"}, "range": [-0.4, 0.4], "samples": 3,
            "actuator_limits": {"effort": 8.5, "speed": 42.0}
        }))
        .unwrap();
        let g = r.grid.unwrap();
        assert_eq!(g.len(), 9);
        let mid = &g[4];
        assert_eq!(mid.position_rad, [0.0, 0.0]);
        assert_eq!(mid.reach, AnkleReachOut::Reachable);
        assert!(mid.torque_same_nm.is_some());
    }

    /// Bad input names the field.
    #[test]
    fn rejections_name_the_field() {
        let p = eval(serde_json::json!({"drive": {"type": "gear", "ratio": -2.0}, "range": [0.0, 1.0]})).unwrap_err();
        assert_eq!(p.errors[0].pointer, "/drive/ratio");
        let p = eval(serde_json::json!({"drive": {"type": "gear", "ratio": 2.0}})).unwrap_err();
        assert_eq!(p.errors[0].pointer, "/range");
        let p = eval(serde_json::json!({"drive": {"type": "ball_screw_knee"}, "range": [-3.0, 0.0]})).unwrap_err();
        assert_eq!(p.errors[0].pointer, "/range");
        assert!(p.detail.contains("dead centre"), "{}", p.detail);
        let p = eval(serde_json::json!({"drive": {"type": "direct"}, "range": [0.0, 1.0], "actuator": "nope"}))
            .unwrap_err();
        assert_eq!(p.errors[0].pointer, "/actuator");
    }
}
