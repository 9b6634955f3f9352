//! The actuator catalogue: real actuators' ratings, every number with its
//! source, and user-defined actuators checked by the same rules.
//!
//! The data live in `catalog.json` next to this file. It is in the wire
//! form of an actuator (the shape `GET /v1/actuators` returns and a sizing
//! request's inline actuators take), so the API layer loads it
//! (`api/catalog.rs`: embedded at compile time, parsed and validated once,
//! every number's source checked) through [`Actuator::custom`] into the
//! domain types below, which derive nothing from serde (ARCHITECTURE.md,
//! "core"); the catalogue's own tests, which hold these numbers against
//! their sources and papers, are there too.
//!
//! [`Actuator`] holds an actuator's own ratings ([`Ratings`]: at the servo
//! shaft, the linear actuator's rod or, for a joint drive, the joint);
//! mapping a joint's demand through a transmission to the actuator is the
//! job of the drive models in the parent module.
//!
//! Units are SI (N·m, rad/s, N, m/s, m, kg, V) in the file and here. The
//! datasheets' kg·cm, s/60°, rpm and mm/s are converted once, in the data,
//! with [`kg_cm_to_nm`], [`s_per_60deg_to_radps`] and [`rpm_to_radps`]; each
//! source note shows the published value and the conversion, and the tests
//! redo them by hand.
//!
//! # Sources
//!
//! Every number and claim of an entry is named, by a JSON pointer relative
//! to the entry, in the `what` of at least one of its sources, each with
//! its document, revision where stated, URL and a note; loading fails
//! otherwise. `access` says how far to trust it: `primary` means the
//! document's own text was read; `secondary` means the document was found
//! but its text could not be read here (no live web, only stored copies),
//! and the numbers are as quoted by the third parties named in `via`.
//!
//! | entry | numbers | source |
//! |---|---|---|
//! | Hitec HS-645MG | 4.8 V: 7.7 kg·cm = 0.7551 N·m, 0.24 s/60° = 4.363 rad/s; 6.0 V: 9.6 kg·cm = 0.9414 N·m, 0.20 s/60° = 5.236 rad/s; 55 g | Hitec product page (secondary); Virgala et al. 2022 §7 (6 V torque, mass) |
//! | Hitec HS-82MG | 6.0 V: 3.4 kg·cm = 0.3334 N·m; 19 g | Virgala et al. 2022 §7; Hitec product page (secondary) |
//! | Actuonix L12-100-50 | 22 N max force lifted, 25 mm/s no load, peak power 17 N at 14 mm/s, back-drive 12 N, 20 % duty, 56 g, 100 mm stroke, 152 mm closed | L12 datasheet rev F, Nov 2019 (secondary) |
//! | Actuonix L12-100-100 | 42 N, 12 mm/s, 20 % duty, 56 g | L12 datasheet (secondary) |
//! | Actuonix L12-100-210 | 80 N, 6.5 mm/s, peak power 62 N at 3.2 mm/s, back-drive 45 N, 200 N static, 20 % duty, 56 g, 6 V and 12 V | L12 datasheet (secondary) |
//! | Firgelli L12 of Virgala et al. 2022 | 24.5 N "maximum working load", 56 g, self-locking | Virgala et al. 2022 §7 |
//! | FORREST hip 1–3, knee, ankle 1–2 | 120 / 107 / 315 / 195 / 212 / 138 N·m at 31.9 / 19.9 / 29 / 15.8 / 35 / 47 rpm | Zhu & Thomas 2023 Table 2 |
//!
//! # Readings, gaps and disagreements
//!
//! - Virgala et al. 2022 quotes the HS-645MG at 9.6 kg·cm = "942 N·mm" at 6 V:
//!   9.6 kg·cm is 941.4 N·mm (the paper rounds up), and the HS-82MG at
//!   3.4 kg·cm = "333.5 N·mm": 333.4 N·mm.
//! - HS-82MG: its 4.8 V torque and its no-load speeds were not found in any
//!   source readable here, so its one rating (6 V) has a stall torque and no
//!   speed ([`TorqueSpeed::StallTorqueOnly`]).
//! - L12 100:1: the peak-power point and the back-drive force were not
//!   found; they are absent. The masses of the 10, 30 and 50 mm strokes were
//!   not found either, so the catalogue holds the 100 mm stroke (56 g, the
//!   mass Virgala et al. 2022 gives its "Firgelli L12").
//! - Virgala et al. 2022's "maximum working load of the Firgelli L12 … 24.5 N" matches
//!   no gearing of the Actuonix rev F figures (max force lifted 22 N at
//!   50:1, 42 N at 100:1, 80 N at 210:1); 24.5 N is 2.5 kgf, and the
//!   variant and catalogue edition are not identifiable. It is kept as its
//!   own entry, `firgelli_l12_virgala2022`, so the paper's check reproduces; the
//!   paper's 12 N demand is below every gearing's rating anyway. (Firgelli
//!   sold the L12 before its maker was renamed Actuonix; the Phidgets
//!   library's Firgelli-era table has 23 / 12 / 5 mm/s where Actuonix now
//!   quotes 25 / 12 / 6.5 mm/s.)
//! - "Max force lifted" is a working maximum at the 20 % duty limit, not a
//!   continuous rating; no L12 stall force is published. The peak-power
//!   point and the max force are different operating points.
//! - Zhu & Thomas 2023's Table 2 gives each FORREST joint a maximum torque and a
//!   maximum speed "considering the gear and drive system", not a
//!   torque–speed line ([`TorqueSpeed::Limits`]); no mass or voltage. The
//!   knee's figures pass through a ball-screw linkage whose ratio varies
//!   with the angle, and the two ankle axes share two motors, so their
//!   maxima are not available at once. The FORREST preset reads hip 1–3 as
//!   yaw, roll, pitch and ankle 1–2 as pitch, roll.
//! - The L12 is self-locking: unpowered it holds until the load
//!   exceeds the back-drive force.

use crate::STANDARD_GRAVITY;
use std::f64::consts::PI;
use std::fmt;

/// Relative tolerance for calling two supply voltages the same \[1\].
const SAME_VOLTAGE_RELATIVE: f64 = 1e-9;

// ---------------------------------------------------------------------------
// Unit conversions.

/// kg·cm (kilogram-force centimetre, the hobby-servo torque unit) → N·m:
/// × 9.80665 N/kgf × 0.01 m/cm = × 9.80665e-2.
pub fn kg_cm_to_nm(kg_cm: f64) -> f64 {
    kg_cm * STANDARD_GRAVITY * 1e-2
}

/// Seconds per 60° (the hobby-servo speed unit) → rad/s: (π/3) / t.
pub fn s_per_60deg_to_radps(seconds_per_60deg: f64) -> f64 {
    (PI / 3.0) / seconds_per_60deg
}

/// Revolutions per minute → rad/s: × 2π/60.
pub fn rpm_to_radps(rpm: f64) -> f64 {
    rpm * 2.0 * PI / 60.0
}

// ---------------------------------------------------------------------------
// Domain types.

/// What an actuator is, which decides the shape of its ratings.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ActuatorKind {
    /// A hobby servo: a geared DC motor with a position loop, rated at its
    /// output shaft at each supply voltage.
    RotaryServo,
    /// A linear actuator: motor, gears and lead screw, rated at the rod.
    LinearActuator,
    /// A robot joint's whole drive (motor, gear, linkage), rated at the
    /// joint.
    JointDrive,
}

impl ActuatorKind {
    /// The kind's name in the catalogue file (`"rotary_servo"`).
    pub fn name(self) -> &'static str {
        match self {
            ActuatorKind::RotaryServo => "rotary_servo",
            ActuatorKind::LinearActuator => "linear_actuator",
            ActuatorKind::JointDrive => "joint_drive",
        }
    }
}

/// An actuator with validated ratings: from the [`catalog`] or built with
/// [`Actuator::custom`]. Every number is finite and positive.
#[derive(Debug, Clone, PartialEq)]
pub struct Actuator {
    id: String,
    name: String,
    mass_kg: Option<f64>,
    ratings: Ratings,
    sources: Vec<Source>,
}

/// The kind-specific ratings of an actuator.
#[derive(Debug, Clone, PartialEq)]
pub enum Ratings {
    /// A hobby servo's output shaft.
    RotaryServo(Rotary),
    /// A joint drive, rated at the joint.
    JointDrive(Rotary),
    /// A linear actuator's rod.
    LinearActuator(Linear),
}

/// Ratings of a rotary output (servo shaft or joint).
#[derive(Debug, Clone, PartialEq)]
pub struct Rotary {
    /// One rating per supply voltage; at least one. Either every rating
    /// names its voltage or there is exactly one rating.
    pub ratings: Vec<RotaryRating>,
    /// Torque the drive sustains indefinitely \[N·m\], where published; at
    /// most the largest peak torque.
    pub continuous_torque_nm: Option<f64>,
    /// Motor constants, where known.
    pub motor: Option<MotorConstants>,
}

/// A rotary rating at one supply voltage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotaryRating {
    /// Supply voltage \[V\]; `None` where the source gives none.
    pub supply_v: Option<f64>,
    /// Torque available against speed.
    pub torque_speed: TorqueSpeed,
}

/// How much torque is available at which speed, as published.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TorqueSpeed {
    /// The DC-motor line of a servo datasheet: stall torque at zero speed,
    /// falling linearly to zero at the no-load speed.
    Line {
        /// Torque at zero speed \[N·m\].
        stall_torque_nm: f64,
        /// Speed at zero torque \[rad/s\].
        no_load_speed_radps: f64,
    },
    /// A maximum torque and a maximum speed published separately (Zhu & Thomas 2023
    /// Table 2); the envelope between them is not, and reading it as a box
    /// is the optimistic choice.
    Limits {
        /// Largest torque magnitude \[N·m\].
        max_torque_nm: f64,
        /// Largest speed magnitude \[rad/s\].
        max_speed_radps: f64,
    },
    /// A stall torque without a published speed.
    StallTorqueOnly {
        /// Torque at zero speed \[N·m\].
        stall_torque_nm: f64,
    },
}

impl TorqueSpeed {
    /// The largest torque this rating allows \[N·m\] (the stall torque, or
    /// the maximum torque).
    pub fn peak_torque_nm(&self) -> f64 {
        match *self {
            TorqueSpeed::Line { stall_torque_nm, .. } | TorqueSpeed::StallTorqueOnly { stall_torque_nm } => {
                stall_torque_nm
            }
            TorqueSpeed::Limits { max_torque_nm, .. } => max_torque_nm,
        }
    }

    /// The largest speed this rating allows \[rad/s\] (no-load or maximum
    /// speed), or `None` if it is not published.
    pub fn max_speed_radps(&self) -> Option<f64> {
        match *self {
            TorqueSpeed::Line { no_load_speed_radps, .. } => Some(no_load_speed_radps),
            TorqueSpeed::Limits { max_speed_radps, .. } => Some(max_speed_radps),
            TorqueSpeed::StallTorqueOnly { .. } => None,
        }
    }

    /// Torque magnitude available at speed magnitude `|speed_radps|`
    /// \[N·m\]: on a [`TorqueSpeed::Line`] `τ_s (1 − |ω|/ω_0)`, on
    /// [`TorqueSpeed::Limits`] the maximum torque up to the maximum speed;
    /// 0 beyond the speed rating. `None` for a non-finite speed or when no
    /// speed is published.
    pub fn torque_at(&self, speed_radps: f64) -> Option<f64> {
        if !speed_radps.is_finite() {
            return None;
        }
        let w = speed_radps.abs();
        match *self {
            TorqueSpeed::Line { stall_torque_nm, no_load_speed_radps } => {
                Some((stall_torque_nm * (1.0 - w / no_load_speed_radps)).max(0.0))
            }
            TorqueSpeed::Limits { max_torque_nm, max_speed_radps } => {
                Some(if w <= max_speed_radps { max_torque_nm } else { 0.0 })
            }
            TorqueSpeed::StallTorqueOnly { .. } => None,
        }
    }
}

/// Motor constants of a geared DC motor, for current and heat estimates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotorConstants {
    /// Torque constant at the motor shaft \[N·m/A\].
    pub torque_constant_nm_per_a: f64,
    /// Terminal resistance \[Ω\].
    pub terminal_resistance_ohm: f64,
    /// Reduction from motor to output, motor speed / output speed \[1\].
    pub gear_ratio: f64,
}

/// Ratings of a linear actuator's rod.
#[derive(Debug, Clone, PartialEq)]
pub struct Linear {
    /// Reduction of the gearbox before the lead screw \[1\].
    pub gear_ratio: Option<f64>,
    /// Stroke \[m\].
    pub stroke_m: Option<f64>,
    /// Retracted length between the mounting holes \[m\].
    pub closed_length_m: Option<f64>,
    /// Supply voltages (windings) the ratings are stated for \[V\].
    pub rated_supply_v: Vec<f64>,
    /// Largest working force \[N\]: the force the actuator moves (Actuonix's
    /// "max force lifted", at its duty limit), or a continuous force.
    pub max_force_n: f64,
    /// Force at stall \[N\], where published; at least `max_force_n`.
    pub stall_force_n: Option<f64>,
    /// Largest static (not moving) load \[N\], where published.
    pub max_static_force_n: Option<f64>,
    /// Speed without load \[m/s\].
    pub no_load_speed_mps: Option<f64>,
    /// The operating point of peak mechanical power.
    pub peak_power: Option<ForceSpeed>,
    /// Load above which the unpowered rod is pushed back \[N\].
    pub back_drive_force_n: Option<f64>,
    /// Largest fraction of time the actuator may run, in (0, 1].
    pub duty_cycle_limit: Option<f64>,
    /// Whether it holds its position unpowered (up to the back-drive force).
    pub self_locking: bool,
}

impl Linear {
    /// Force magnitude available at speed magnitude `speed_mps` \[N\]:
    /// the line through the peak-power point and the no-load speed, capped
    /// at the maximum force; without a peak-power point, the maximum force
    /// up to the no-load speed; without a no-load speed, the maximum force
    /// at any speed. 0 beyond the no-load speed.
    pub fn force_at(&self, speed_mps: f64) -> f64 {
        let v = speed_mps.abs();
        match (self.no_load_speed_mps, self.peak_power) {
            (Some(v0), Some(p)) if v0 > p.speed_mps => {
                (p.force_n / (v0 - p.speed_mps) * (v0 - v)).clamp(0.0, self.max_force_n)
            }
            (Some(v0), _) => {
                if v <= v0 {
                    self.max_force_n
                } else {
                    0.0
                }
            }
            (None, _) => self.max_force_n,
        }
    }
}

/// A force and a speed at the same operating point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceSpeed {
    /// Force \[N\].
    pub force_n: f64,
    /// Speed \[m/s\].
    pub speed_mps: f64,
}

/// Where some of an entry's numbers come from.
#[derive(Debug, Clone, PartialEq)]
pub struct Source {
    /// JSON pointers, relative to the entry, of the numbers this source
    /// gives (`"/ratings/0"` covers everything under it).
    pub what: Vec<String>,
    /// The document: datasheet, product page, paper and section.
    pub document: String,
    /// Its revision or date, where stated.
    pub revision: Option<String>,
    /// Where it was found.
    pub url: Option<String>,
    /// Whether its text was read here.
    pub access: Access,
    /// For secondary access: who quotes the document, and what they say.
    pub via: Option<String>,
    /// Published values, conversions, caveats.
    pub note: Option<String>,
}

/// How a source's numbers were obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Access {
    /// The document's own text was read.
    Primary,
    /// The document was located but not readable here; its numbers are as
    /// quoted by the third parties in [`Source::via`].
    Secondary,
}

/// One problem with an actuator specification: the field (a path with the
/// catalogue's field names, `"ratings/1/stall_torque_nm"`, or `""` for the
/// whole) and what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct ActuatorProblem {
    /// The offending field.
    pub field: String,
    /// What is wrong and what is allowed.
    pub message: String,
}

impl fmt::Display for ActuatorProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.field.is_empty() {
            write!(f, "{}", self.message)
        } else {
            write!(f, "{}: {}", self.field, self.message)
        }
    }
}

impl Actuator {
    /// A user-defined actuator (one given inline in a request), checked by
    /// the catalogue's rules: every number finite and positive, at least one
    /// rating, distinct supply voltages, continuous torque at most the peak,
    /// stall force at least the working force, the peak-power point inside
    /// the stall force and no-load speed, duty cycle at most 1. Returns
    /// every problem found. It carries no sources.
    pub fn custom(
        id: impl Into<String>,
        name: impl Into<String>,
        mass_kg: Option<f64>,
        ratings: Ratings,
    ) -> Result<Actuator, Vec<ActuatorProblem>> {
        let actuator = Actuator { id: id.into(), name: name.into(), mass_kg, ratings, sources: Vec::new() };
        let problems = actuator.problems();
        if problems.is_empty() { Ok(actuator) } else { Err(problems) }
    }

    /// The same actuator with its sources.
    pub fn with_sources(mut self, sources: Vec<Source>) -> Actuator {
        self.sources = sources;
        self
    }

    /// Identifier (`"hitec_hs645mg"`).
    pub fn id(&self) -> &str {
        &self.id
    }

    /// Human-readable name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// What it is.
    pub fn kind(&self) -> ActuatorKind {
        match self.ratings {
            Ratings::RotaryServo(_) => ActuatorKind::RotaryServo,
            Ratings::JointDrive(_) => ActuatorKind::JointDrive,
            Ratings::LinearActuator(_) => ActuatorKind::LinearActuator,
        }
    }

    /// Mass \[kg\], where known.
    pub fn mass_kg(&self) -> Option<f64> {
        self.mass_kg
    }

    /// The kind-specific ratings.
    pub fn ratings(&self) -> &Ratings {
        &self.ratings
    }

    /// The rotary ratings of a servo or joint drive.
    pub fn rotary(&self) -> Option<&Rotary> {
        match &self.ratings {
            Ratings::RotaryServo(r) | Ratings::JointDrive(r) => Some(r),
            Ratings::LinearActuator(_) => None,
        }
    }

    /// The ratings of a linear actuator.
    pub fn linear(&self) -> Option<&Linear> {
        match &self.ratings {
            Ratings::LinearActuator(l) => Some(l),
            _ => None,
        }
    }

    /// The rotary rating at supply voltage `supply_v` \[V\] (relative
    /// tolerance 1e-9), if there is one.
    pub fn rating_at(&self, supply_v: f64) -> Option<&RotaryRating> {
        self.rotary()?.ratings.iter().find(|r| r.supply_v.is_some_and(|v| same_voltage(v, supply_v)))
    }

    /// The rotary rating sizing uses: the one at `supply_v` when given and
    /// published, else the one with the highest peak torque.
    pub fn rating_for(&self, supply_v: Option<f64>) -> Option<&RotaryRating> {
        let r = self.rotary()?;
        supply_v.and_then(|v| self.rating_at(v)).or_else(|| {
            r.ratings.iter().max_by(|a, b| a.torque_speed.peak_torque_nm().total_cmp(&b.torque_speed.peak_torque_nm()))
        })
    }

    /// Where the numbers come from (empty for a custom actuator).
    pub fn sources(&self) -> &[Source] {
        &self.sources
    }

    /// Every problem with this specification (empty if valid).
    fn problems(&self) -> Vec<ActuatorProblem> {
        let mut p = Problems::default();
        if self.id.trim().is_empty() || self.id.trim() != self.id {
            p.push("id", "must be non-empty without surrounding spaces");
        }
        if self.name.trim().is_empty() {
            p.push("name", "must be non-empty");
        }
        p.optional_positive("mass_kg", self.mass_kg);
        match &self.ratings {
            Ratings::RotaryServo(r) | Ratings::JointDrive(r) => check_rotary(&mut p, r),
            Ratings::LinearActuator(l) => check_linear(&mut p, l),
        }
        p.0
    }
}

/// Collects problems.
#[derive(Default)]
struct Problems(Vec<ActuatorProblem>);

impl Problems {
    fn push(&mut self, field: impl Into<String>, message: impl Into<String>) {
        self.0.push(ActuatorProblem { field: field.into(), message: message.into() });
    }

    /// Checks that `x` is finite and positive; returns whether it is.
    fn positive(&mut self, field: impl Into<String>, x: f64) -> bool {
        let ok = x.is_finite() && x > 0.0;
        if !ok {
            self.push(field, format!("must be a finite number > 0, got {x}"));
        }
        ok
    }

    fn optional_positive(&mut self, field: impl Into<String>, x: Option<f64>) -> bool {
        x.is_none_or(|x| self.positive(field, x))
    }
}

fn same_voltage(a: f64, b: f64) -> bool {
    (a - b).abs() <= SAME_VOLTAGE_RELATIVE * a.abs().max(b.abs())
}

fn check_rotary(p: &mut Problems, r: &Rotary) {
    if r.ratings.is_empty() {
        p.push("ratings", "needs at least one rating");
    }
    let mut all_ok = true;
    for (i, rating) in r.ratings.iter().enumerate() {
        all_ok &= p.optional_positive(format!("ratings/{i}/supply_v"), rating.supply_v);
        all_ok &= match rating.torque_speed {
            TorqueSpeed::Line { stall_torque_nm, no_load_speed_radps } => {
                let a = p.positive(format!("ratings/{i}/stall_torque_nm"), stall_torque_nm);
                p.positive(format!("ratings/{i}/no_load_speed_radps"), no_load_speed_radps) && a
            }
            TorqueSpeed::Limits { max_torque_nm, max_speed_radps } => {
                let a = p.positive(format!("ratings/{i}/max_torque_nm"), max_torque_nm);
                p.positive(format!("ratings/{i}/max_speed_radps"), max_speed_radps) && a
            }
            TorqueSpeed::StallTorqueOnly { stall_torque_nm } => {
                p.positive(format!("ratings/{i}/stall_torque_nm"), stall_torque_nm)
            }
        };
    }
    if r.ratings.len() > 1 {
        for (i, rating) in r.ratings.iter().enumerate() {
            match rating.supply_v {
                None => p.push(format!("ratings/{i}/supply_v"), "is required when there is more than one rating"),
                Some(v) if r.ratings[..i].iter().any(|o| o.supply_v.is_some_and(|u| same_voltage(u, v))) => {
                    p.push(format!("ratings/{i}/supply_v"), format!("repeats the supply voltage {v} V"))
                }
                Some(_) => {}
            }
        }
    }
    if let Some(c) = r.continuous_torque_nm
        && p.positive("continuous_torque_nm", c)
        && all_ok
    {
        let peak = r.ratings.iter().map(|x| x.torque_speed.peak_torque_nm()).fold(0.0, f64::max);
        if !r.ratings.is_empty() && c > peak {
            p.push("continuous_torque_nm", format!("{c} N·m exceeds the largest peak torque, {peak} N·m"));
        }
    }
    if let Some(m) = &r.motor {
        p.positive("motor/torque_constant_nm_per_a", m.torque_constant_nm_per_a);
        p.positive("motor/terminal_resistance_ohm", m.terminal_resistance_ohm);
        p.positive("motor/gear_ratio", m.gear_ratio);
    }
}

fn check_linear(p: &mut Problems, l: &Linear) {
    p.optional_positive("gear_ratio", l.gear_ratio);
    p.optional_positive("stroke_m", l.stroke_m);
    p.optional_positive("closed_length_m", l.closed_length_m);
    for (i, &v) in l.rated_supply_v.iter().enumerate() {
        if p.positive(format!("rated_supply_v/{i}"), v) && l.rated_supply_v[..i].iter().any(|&u| same_voltage(u, v)) {
            p.push(format!("rated_supply_v/{i}"), format!("repeats the supply voltage {v} V"));
        }
    }
    let force_ok = p.positive("max_force_n", l.max_force_n);
    if let Some(s) = l.stall_force_n
        && p.positive("stall_force_n", s)
        && force_ok
        && s < l.max_force_n
    {
        p.push("stall_force_n", format!("{s} N is below max_force_n, {} N", l.max_force_n));
    }
    p.optional_positive("max_static_force_n", l.max_static_force_n);
    p.optional_positive("no_load_speed_mps", l.no_load_speed_mps);
    if let Some(pp) = l.peak_power {
        if p.positive("peak_power/force_n", pp.force_n)
            && let Some(s) = l.stall_force_n.filter(|s| s.is_finite())
            && pp.force_n > s
        {
            p.push("peak_power/force_n", format!("{} N exceeds the stall force, {s} N", pp.force_n));
        }
        if p.positive("peak_power/speed_mps", pp.speed_mps)
            && let Some(v) = l.no_load_speed_mps.filter(|v| v.is_finite())
            && pp.speed_mps > v
        {
            p.push("peak_power/speed_mps", format!("{} m/s exceeds the no-load speed, {v} m/s", pp.speed_mps));
        }
    }
    p.optional_positive("back_drive_force_n", l.back_drive_force_n);
    if let Some(d) = l.duty_cycle_limit
        && p.positive("duty_cycle_limit", d)
        && d > 1.0
    {
        p.push("duty_cycle_limit", format!("is a fraction in (0, 1], got {d}"));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Relative closeness for numbers that went through a decimal
    /// conversion: only f64 round-off separates them.
    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * a.abs().max(b.abs())
    }

    /// Hand conversions: 1 kg·cm = 9.80665 N × 0.01 m; 60° = π/3 rad;
    /// 1 rpm = 2π/60 rad/s.
    #[test]
    fn unit_conversions_by_hand() {
        assert!(close(kg_cm_to_nm(1.0), 0.0980665));
        assert!(close(kg_cm_to_nm(9.6), 0.9414384));
        assert!(close(kg_cm_to_nm(3.4), 0.3334261));
        assert!(close(s_per_60deg_to_radps(0.20), 5.235987755982988)); // π/0.6
        assert!(close(s_per_60deg_to_radps(0.24), 4.363323129985824)); // π/0.72
        assert!(close(rpm_to_radps(60.0), 2.0 * PI));
        assert!(close(rpm_to_radps(31.9), 3.3405601883171467)); // 31.9 π/30
    }

    #[test]
    fn torque_speed_line_and_limits() {
        let line = TorqueSpeed::Line { stall_torque_nm: 2.0, no_load_speed_radps: 4.0 };
        assert_eq!(line.torque_at(0.0), Some(2.0));
        assert_eq!(line.torque_at(-1.0), Some(1.5));
        assert_eq!(line.torque_at(2.0), Some(1.0));
        assert_eq!(line.torque_at(5.0), Some(0.0));
        assert_eq!(line.torque_at(f64::NAN), None);
        let limits = TorqueSpeed::Limits { max_torque_nm: 120.0, max_speed_radps: 3.0 };
        assert_eq!(limits.torque_at(2.9), Some(120.0));
        assert_eq!(limits.torque_at(3.1), Some(0.0));
        assert_eq!(TorqueSpeed::StallTorqueOnly { stall_torque_nm: 1.0 }.torque_at(0.5), None);
    }

    fn servo(ratings: Vec<RotaryRating>) -> Ratings {
        Ratings::RotaryServo(Rotary { ratings, continuous_torque_nm: None, motor: None })
    }

    fn line(v: f64, t: f64, w: f64) -> RotaryRating {
        RotaryRating {
            supply_v: Some(v),
            torque_speed: TorqueSpeed::Line { stall_torque_nm: t, no_load_speed_radps: w },
        }
    }

    #[test]
    fn custom_actuator_is_validated_like_the_catalogue() {
        let ok = Actuator::custom("my_servo", "My servo", Some(0.06), servo(vec![line(6.0, 1.2, 6.0)]))
            .expect("a valid servo");
        assert_eq!(ok.kind(), ActuatorKind::RotaryServo);
        assert!(ok.sources().is_empty());
        assert_eq!(ok.rating_at(6.0).map(|r| r.torque_speed.peak_torque_nm()), Some(1.2));

        let bad = Ratings::RotaryServo(Rotary {
            ratings: vec![line(6.0, f64::NAN, 6.0), line(6.0, 1.0, -2.0)],
            continuous_torque_nm: Some(0.5),
            motor: Some(MotorConstants {
                torque_constant_nm_per_a: 0.01,
                terminal_resistance_ohm: 0.0,
                gear_ratio: 300.0,
            }),
        });
        let problems = Actuator::custom(" ", "", Some(-1.0), bad).expect_err("invalid");
        let fields: Vec<_> = problems.iter().map(|p| p.field.as_str()).collect();
        assert_eq!(
            fields,
            [
                "id",
                "name",
                "mass_kg",
                "ratings/0/stall_torque_nm",
                "ratings/1/no_load_speed_radps",
                "ratings/1/supply_v",
                "motor/terminal_resistance_ohm"
            ]
        );

        let over = Ratings::JointDrive(Rotary {
            ratings: vec![RotaryRating {
                supply_v: None,
                torque_speed: TorqueSpeed::Limits { max_torque_nm: 10.0, max_speed_radps: 2.0 },
            }],
            continuous_torque_nm: Some(12.0),
            motor: None,
        });
        let problems = Actuator::custom("j", "joint", None, over).expect_err("continuous above peak");
        assert_eq!(problems.len(), 1);
        assert_eq!(problems[0].field, "continuous_torque_nm");

        let empty = Actuator::custom("e", "empty", None, servo(vec![])).expect_err("no rating");
        assert_eq!(empty[0].field, "ratings");

        let two_unnamed = servo(vec![
            RotaryRating { supply_v: None, torque_speed: TorqueSpeed::StallTorqueOnly { stall_torque_nm: 1.0 } },
            line(6.0, 1.0, 5.0),
        ]);
        let problems = Actuator::custom("u", "unnamed voltage", None, two_unnamed).expect_err("voltage needed");
        assert_eq!(problems[0].field, "ratings/0/supply_v");
    }

    #[test]
    fn custom_linear_actuator_checks() {
        let l = Linear {
            gear_ratio: Some(100.0),
            stroke_m: Some(0.05),
            closed_length_m: None,
            rated_supply_v: vec![12.0, 12.0],
            max_force_n: 40.0,
            stall_force_n: Some(30.0),
            max_static_force_n: None,
            no_load_speed_mps: Some(0.01),
            peak_power: Some(ForceSpeed { force_n: 35.0, speed_mps: 0.02 }),
            back_drive_force_n: Some(20.0),
            duty_cycle_limit: Some(1.5),
            self_locking: true,
        };
        let problems =
            Actuator::custom("lin", "linear", Some(0.05), Ratings::LinearActuator(l.clone())).expect_err("bad");
        let fields: Vec<_> = problems.iter().map(|p| p.field.as_str()).collect();
        assert_eq!(
            fields,
            ["rated_supply_v/1", "stall_force_n", "peak_power/force_n", "peak_power/speed_mps", "duty_cycle_limit"]
        );
        let fixed = Linear {
            rated_supply_v: vec![12.0],
            stall_force_n: Some(60.0),
            peak_power: Some(ForceSpeed { force_n: 35.0, speed_mps: 0.005 }),
            duty_cycle_limit: Some(0.25),
            ..l
        };
        let a = Actuator::custom("lin", "linear", Some(0.05), Ratings::LinearActuator(fixed)).expect("valid");
        assert_eq!(a.kind(), ActuatorKind::LinearActuator);
        assert!(a.rotary().is_none() && a.linear().is_some());
    }
}
