//! Sizing: an actuator's ratings held against the loads a motion puts on
//! it, with a verdict, a margin and a reason for every check.
//!
//! Input: the actuator-side effort (torque \[N·m\] or force \[N\]) and speed
//! (\[rad/s\] or \[m/s\]) at every sample, signed, as a drive model
//! ([`super::Drive`]) maps them from the joint; a safety factor S ≥ 1
//! multiplies every effort demand (speeds and the duty cycle are held
//! against their ratings as they are). Checks, each `pass`, `fail` or `not_rated`
//! (the datasheet gives no number to hold it against):
//!
//! - **peak**: S·max|τ| ≤ the peak rating (stall torque, maximum torque or
//!   maximum force);
//! - **rms**: S·√(mean τ²) ≤ the continuous rating, over the whole motion
//!   (the thermal load of a repeated gait cycle);
//! - **torque–speed**: at every sample S·|τ| ≤ τ_max(|ω|), the envelope at
//!   the supply voltage: the line τ_s (1 − |ω|/ω₀) for a DC servo, the box
//!   (τ_max, ω_max) for a drive published as two limits, and for a linear
//!   actuator the line through its peak-power point and no-load speed,
//!   capped at its rated force;
//! - **speed**: max|ω| ≤ the no-load (maximum) speed;
//! - **duty cycle** (linear actuators with a published limit): the fraction
//!   of time the actuator moves (|v| above 1 % of its no-load speed) ≤ the
//!   limit;
//! - **holding** (self-locking actuators): while it is still, the load stays
//!   below the back-drive force, so it holds without power (Virgala et al. 2022: the
//!   L12 holds its position unpowered).
//!
//! The margin of a check is the safety factor achieved, available /
//! demand (with the demand already multiplied by S, a margin ≥ 1 passes);
//! the worst sample is where it is smallest.
//!
//! Energy: the positive mechanical work at the actuator output, Σ max(τω, 0)
//! dt (no regeneration assumed), plus the copper losses (τ/k_t)² R dt where
//! motor constants are known; per step and per metre when those are
//! given, and the cost of transport E / (m g d).

use super::catalog::{Actuator, Linear, Ratings, TorqueSpeed};

/// A check's outcome.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// Within the rating.
    Pass,
    /// Beyond it.
    Fail,
    /// The actuator publishes no rating for this.
    NotRated,
}

/// Which check.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CheckKind {
    /// Peak effort against the peak rating.
    Peak,
    /// RMS effort against the continuous rating.
    Rms,
    /// Every sample against the torque–speed envelope.
    TorqueSpeed,
    /// Peak speed against the no-load speed.
    Speed,
    /// Time moving against the duty-cycle limit.
    DutyCycle,
    /// Load while still against the back-drive force.
    Holding,
}

impl CheckKind {
    /// The wire name.
    pub fn name(self) -> &'static str {
        match self {
            CheckKind::Peak => "peak",
            CheckKind::Rms => "rms",
            CheckKind::TorqueSpeed => "torque_speed",
            CheckKind::Speed => "speed",
            CheckKind::DutyCycle => "duty_cycle",
            CheckKind::Holding => "holding",
        }
    }
}

/// One check.
#[derive(Debug, Clone, PartialEq)]
pub struct Check {
    /// Which.
    pub kind: CheckKind,
    /// The outcome.
    pub verdict: Verdict,
    /// The demand, safety factor included (torque, force, speed or a fraction).
    pub demand: f64,
    /// What the actuator offers, if rated.
    pub available: Option<f64>,
    /// available / demand (≥ 1 passes), if rated and the demand is not zero.
    pub margin: Option<f64>,
    /// The sample where the margin is smallest, if it is a per-sample check.
    pub worst_sample: Option<usize>,
    /// Why, in a sentence.
    pub reason: String,
}

/// What the motion asks and what the actuator uses.
#[derive(Debug, Clone, PartialEq)]
pub struct SizingReport {
    /// The checks.
    pub checks: Vec<Check>,
    /// Fail if any check fails, else pass.
    pub overall: Verdict,
    /// The smallest margin of the rated checks.
    pub margin: Option<f64>,
    /// max|effort| (no safety factor) and its sample.
    pub peak_effort: (f64, usize),
    /// √(mean effort²).
    pub rms_effort: f64,
    /// max|speed| and its sample.
    pub peak_speed: (f64, usize),
    /// max|effort·speed| \[W\] and its sample.
    pub peak_power: (f64, usize),
    /// Energy over the motion \[J\]: positive mechanical work plus copper
    /// losses where motor constants are known.
    pub energy: f64,
    /// Whether `energy` includes copper losses.
    pub energy_includes_losses: bool,
    /// Fraction of the time the actuator moves.
    pub duty_cycle: f64,
    /// Time the actuator is still \[s\].
    pub holding_time: f64,
    /// Mean electrical power while still \[W\]: 0 for a self-locking
    /// actuator that holds unpowered, the copper losses where motor
    /// constants are known, `None` otherwise.
    pub holding_power: Option<f64>,
}

/// Sizing settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SizingSettings {
    /// Multiplies every demand, ≥ 1 (1.5 is a common design rule).
    pub safety_factor: f64,
    /// Supply voltage \[V\], to choose the rating (default the highest rated).
    pub supply_v: Option<f64>,
    /// Sample period \[s\].
    pub dt: f64,
}

/// A demand below this fraction of its rating gets no margin (it would be
/// a meaningless ×10³⁰ for a joint that does not move).
pub const MIN_DEMAND: f64 = 1e-9;

/// A speed counts as "still" below this fraction of the no-load speed (or,
/// unrated, below this absolute speed in rad/s or m/s): a hundredth, far
/// below any commanded motion and above differentiation noise.
pub const STILL_FRACTION: f64 = 0.01;

/// The effort an actuator offers against speed.
enum Envelope<'a> {
    /// A rotary rating (none published: no envelope).
    Rotary(Option<TorqueSpeed>),
    /// A linear actuator's force–speed line.
    Linear(&'a Linear),
}

impl Envelope<'_> {
    /// Effort available at speed magnitude `speed`, if published.
    fn available(&self, speed: f64) -> Option<f64> {
        match self {
            Envelope::Rotary(ts) => ts.and_then(|t| t.torque_at(speed)),
            Envelope::Linear(l) => Some(l.force_at(speed)),
        }
    }
}

/// The corners of the torque–speed (force–speed) envelope `(speed,
/// effort)` at the supply voltage, speed rising, for plotting: the line of
/// a servo, the box of a joint drive, a linear actuator's force cap and
/// line; empty where no speed is published.
pub fn envelope_points(actuator: &Actuator, supply_v: Option<f64>) -> Vec<[f64; 2]> {
    match actuator.ratings() {
        Ratings::RotaryServo(_) | Ratings::JointDrive(_) => match actuator.rating_for(supply_v).map(|r| r.torque_speed)
        {
            Some(TorqueSpeed::Line { stall_torque_nm, no_load_speed_radps }) => {
                vec![[0.0, stall_torque_nm], [no_load_speed_radps, 0.0]]
            }
            Some(TorqueSpeed::Limits { max_torque_nm, max_speed_radps }) => {
                vec![[0.0, max_torque_nm], [max_speed_radps, max_torque_nm], [max_speed_radps, 0.0]]
            }
            Some(TorqueSpeed::StallTorqueOnly { .. }) | None => Vec::new(),
        },
        Ratings::LinearActuator(l) => match (l.no_load_speed_mps, l.peak_power) {
            (Some(v0), Some(p)) if v0 > p.speed_mps => {
                // The line F = slope (v0 − v) meets the cap at v = v0 − cap/slope.
                let slope = p.force_n / (v0 - p.speed_mps);
                let knee = (v0 - l.max_force_n / slope).max(0.0);
                vec![[0.0, l.force_at(0.0)], [knee, l.force_at(knee)], [v0, 0.0]]
            }
            (Some(v0), _) => vec![[0.0, l.max_force_n], [v0, l.max_force_n], [v0, 0.0]],
            (None, _) => Vec::new(),
        },
    }
}

/// Sizes `actuator` for the actuator-side `effort` and `speed` series.
pub fn size(actuator: &Actuator, effort: &[f64], speed: &[f64], settings: &SizingSettings) -> SizingReport {
    let n = effort.len().min(speed.len());
    let sf = settings.safety_factor;
    let dt = settings.dt;
    let argmax = |v: &mut dyn Iterator<Item = f64>| {
        v.enumerate().fold((0.0f64, 0usize), |(m, at), (k, x)| if x > m { (x, k) } else { (m, at) })
    };
    let peak_effort = argmax(&mut effort[..n].iter().map(|e| e.abs()));
    let peak_speed = argmax(&mut speed[..n].iter().map(|s| s.abs()));
    let peak_power = argmax(&mut (0..n).map(|k| (effort[k] * speed[k]).abs()));
    let rms_effort = if n == 0 { 0.0 } else { (effort[..n].iter().map(|e| e * e).sum::<f64>() / n as f64).sqrt() };

    // The envelope (effort available at a speed), the peak and continuous
    // ratings, the maximum speed and the motor constants.
    let (rating, peak_rating, continuous, max_speed, motor) = match actuator.ratings() {
        Ratings::RotaryServo(r) | Ratings::JointDrive(r) => {
            let ts = actuator.rating_for(settings.supply_v).map(|r| r.torque_speed);
            let peak = ts.map_or(0.0, |t| t.peak_torque_nm());
            (Envelope::Rotary(ts), peak, r.continuous_torque_nm, ts.and_then(|t| t.max_speed_radps()), r.motor)
        }
        Ratings::LinearActuator(l) => (Envelope::Linear(l), l.max_force_n, None, l.no_load_speed_mps, None),
    };

    let mut checks = Vec::new();
    let check = |kind, demand: f64, available: Option<f64>, worst: Option<usize>, what: &str, unit: &str| {
        // The safety factor multiplies efforts only: speeds and the duty
        // cycle are held against their ratings as they are.
        let factored = matches!(kind, CheckKind::Peak | CheckKind::Rms | CheckKind::TorqueSpeed | CheckKind::Holding);
        let (verdict, margin, reason) = match available {
            None => (
                Verdict::NotRated,
                None,
                format!("no published {what} rating to hold the demand of {demand:.4} {unit} against"),
            ),
            Some(a) => {
                // A demand below a billionth of the rating is no demand
                // (a joint that does not move): no margin to speak of.
                let margin = (demand > MIN_DEMAND * a).then(|| a / demand);
                let ok = demand <= a;
                let reason = format!(
                    "{what}: needs {demand:.4} {unit}{}, {} {a:.4} {unit}{}",
                    if factored { format!(" (safety factor {sf} included)") } else { String::new() },
                    if ok { "within" } else { "beyond" },
                    margin.map_or(String::new(), |m| format!(" — margin ×{m:.2}"))
                );
                (if ok { Verdict::Pass } else { Verdict::Fail }, margin, reason)
            }
        };
        Check { kind, verdict, demand, available, margin, worst_sample: worst, reason }
    };
    let unit = if matches!(actuator.ratings(), Ratings::LinearActuator(_)) { "N" } else { "N·m" };
    let speed_unit = if unit == "N" { "m/s" } else { "rad/s" };
    checks.push(check(
        CheckKind::Peak,
        sf * peak_effort.0,
        (peak_rating > 0.0).then_some(peak_rating),
        Some(peak_effort.1),
        "peak",
        unit,
    ));
    checks.push(check(CheckKind::Rms, sf * rms_effort, continuous, None, "continuous (RMS)", unit));

    // Torque–speed: the sample with the smallest available / demand.
    let mut worst: Option<(f64, usize, f64, f64)> = None;
    let mut rated = true;
    for k in 0..n {
        let demand = sf * effort[k].abs();
        match rating.available(speed[k].abs()) {
            None => {
                rated = false;
                break;
            }
            Some(available) => {
                let ratio = if demand > 0.0 { available / demand } else { f64::INFINITY };
                if worst.is_none_or(|(r, ..)| ratio < r) {
                    worst = Some((ratio, k, demand, available));
                }
            }
        }
    }
    checks.push(match (rated, worst) {
        (true, Some((_, k, demand, available))) => {
            let mut c = check(CheckKind::TorqueSpeed, demand, Some(available), Some(k), "torque–speed envelope", unit);
            let w = speed[k].abs();
            c.reason = match max_speed {
                Some(top) if available == 0.0 && w >= top => format!(
                    "at {w:.4} {speed_unit}, at or beyond the envelope's top speed {top:.4} {speed_unit}: \
                     the actuator gives no effort there and {demand:.4} {unit} is needed"
                ),
                _ => format!("at {w:.4} {speed_unit}, {}", c.reason),
            };
            c
        }
        _ => check(CheckKind::TorqueSpeed, sf * peak_effort.0, None, None, "torque–speed", unit),
    });
    checks.push(check(CheckKind::Speed, peak_speed.0, max_speed, Some(peak_speed.1), "no-load speed", speed_unit));

    let still = max_speed.map_or(STILL_FRACTION, |w| STILL_FRACTION * w);
    let moving = (0..n).filter(|&k| speed[k].abs() > still).count();
    let duty_cycle = if n == 0 { 0.0 } else { moving as f64 / n as f64 };
    let holding_time = (n - moving) as f64 * dt;
    let max_holding = (0..n).filter(|&k| speed[k].abs() <= still).map(|k| effort[k].abs()).fold(0.0, f64::max);
    let mut holding_power = None;
    if let Ratings::LinearActuator(l) = actuator.ratings() {
        if let Some(limit) = l.duty_cycle_limit {
            checks.push(check(
                CheckKind::DutyCycle,
                duty_cycle,
                Some(limit),
                None,
                "duty cycle",
                "(fraction of time moving)",
            ));
        }
        if l.self_locking {
            let c = check(
                CheckKind::Holding,
                sf * max_holding,
                l.back_drive_force_n,
                None,
                "back-drive (holding unpowered)",
                unit,
            );
            // Self-locking with no published back-drive force: the
            // datasheet's word that it holds unpowered, up to its rated force.
            let holds =
                c.verdict == Verdict::Pass || (c.verdict == Verdict::NotRated && sf * max_holding <= l.max_force_n);
            if holds {
                holding_power = Some(0.0);
            }
            checks.push(c);
        }
    }
    // Copper losses (τ / (k_t N))² R where the motor constants are known.
    let copper =
        |e: f64| motor.map(|m| (e / (m.torque_constant_nm_per_a * m.gear_ratio)).powi(2) * m.terminal_resistance_ohm);
    let work: f64 = (0..n).map(|k| (effort[k] * speed[k]).max(0.0) * dt).sum();
    let losses: Option<f64> = motor.map(|_| (0..n).filter_map(|k| copper(effort[k])).sum::<f64>() * dt);
    let energy = work + losses.unwrap_or(0.0);
    if motor.is_some() && holding_time > 0.0 {
        let still_losses: f64 =
            (0..n).filter(|&k| speed[k].abs() <= still).filter_map(|k| copper(effort[k])).sum::<f64>() * dt;
        holding_power = holding_power.or(Some(still_losses / holding_time));
    }
    let overall = if checks.iter().any(|c| c.verdict == Verdict::Fail) { Verdict::Fail } else { Verdict::Pass };
    let margin = checks.iter().filter_map(|c| c.margin).reduce(f64::min);
    SizingReport {
        checks,
        overall,
        margin,
        peak_effort,
        rms_effort,
        peak_speed,
        peak_power,
        energy,
        energy_includes_losses: losses.is_some(),
        duty_cycle,
        holding_time,
        holding_power,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actuation::catalog::{Rotary, RotaryRating};

    fn settings(sf: f64) -> SizingSettings {
        SizingSettings { safety_factor: sf, supply_v: Some(6.0), dt: 0.01 }
    }

    /// The catalogue's HS-645MG at 6 V (9.6 kg·cm, 0.20 s/60°); the
    /// catalogue's own entries are checked against their papers in
    /// `api/catalog.rs`.
    fn hs645mg() -> Actuator {
        let rating = RotaryRating {
            supply_v: Some(6.0),
            torque_speed: TorqueSpeed::Line { stall_torque_nm: 0.9414384, no_load_speed_radps: 5.235987755982988 },
        };
        let r = Ratings::RotaryServo(Rotary { ratings: vec![rating], continuous_torque_nm: None, motor: None });
        Actuator::custom("hitec_hs645mg", "Hitec HS-645MG", Some(0.055), r).unwrap()
    }

    /// Zhu & Thomas 2023 Table 2's knee drive: 195 N·m, 15.8 rpm.
    fn forrest_knee() -> Actuator {
        let rating = RotaryRating {
            supply_v: None,
            torque_speed: TorqueSpeed::Limits {
                max_torque_nm: 195.0,
                max_speed_radps: 15.8 * std::f64::consts::PI / 30.0,
            },
        };
        let r = Ratings::JointDrive(Rotary { ratings: vec![rating], continuous_torque_nm: None, motor: None });
        Actuator::custom("forrest_knee", "FORREST knee", None, r).unwrap()
    }

    /// The torque–speed line of a DC servo: at half the no-load speed only
    /// half the stall torque is available. HS-645MG at 6 V: τ_s = 0.94144,
    /// ω₀ = 5.236 rad/s; 0.5 N·m at 2.618 rad/s needs more than 0.4707.
    #[test]
    fn the_torque_speed_line_binds_at_speed() {
        let a = &hs645mg();
        let r = size(a, &[0.5, 0.3], &[2.618, 0.0], &settings(1.0));
        let ts = r.checks.iter().find(|c| c.kind == CheckKind::TorqueSpeed).unwrap();
        assert_eq!(ts.verdict, Verdict::Fail);
        assert_eq!(ts.worst_sample, Some(0));
        assert!((ts.available.unwrap() - 0.94144 * 0.5).abs() < 1e-3);
        // The peak alone passes: the speed is what fails it.
        assert_eq!(r.checks[0].verdict, Verdict::Pass);
    }

    /// RMS of a known signal: a sine of amplitude A has RMS A/√2 over whole
    /// periods (here 100 samples of one period: exact to round-off).
    #[test]
    fn rms_of_a_sine() {
        let a = &hs645mg();
        let effort: Vec<f64> = (0..100).map(|k| 0.4 * (std::f64::consts::TAU * k as f64 / 100.0).sin()).collect();
        let r = size(a, &effort, &vec![0.0; 100], &settings(1.0));
        assert!((r.rms_effort - 0.4 / 2f64.sqrt()).abs() < 1e-12);
        // The HS-645MG publishes no continuous torque.
        assert_eq!(r.checks[1].verdict, Verdict::NotRated);
    }

    /// Energy is the positive mechanical work: 1 N·m at 2 rad/s for 1 s is
    /// 2 J; braking (negative power) adds nothing.
    #[test]
    fn energy_counts_positive_work() {
        let a = &forrest_knee();
        let mut effort = vec![1.0; 100];
        effort.extend(vec![-1.0; 100]);
        let r = size(a, &effort, &vec![2.0; 200], &settings(1.0));
        assert!((r.energy - 2.0).abs() < 1e-12, "{}", r.energy);
        assert!((r.peak_power.0 - 2.0).abs() < 1e-12);
    }
}
