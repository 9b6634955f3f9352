//! The ZMP from 6-axis force/torque sensors: the centre of pressure (CoP)
//! of each foot, and the ZMP of both feet together in double support.
//!
//! # What a reading is
//!
//! A reading is the wrench `(f, τ)` of the **ground reaction on the foot**,
//! carried to the sensor origin and written in sensor axes: `f` \[N\] is
//! the force, `τ` \[N·m\] its moment about the sensor origin. The foot's
//! own weight and inertia below the sensor are neglected (as Şanlıtürk & Kocabaş 2024
//! does). A sensor that reports the opposite wrench (the leg's action on
//! the foot) must be negated first, both `f` and `τ`: the CoP formulas are
//! homogeneous and do not notice a common sign, but the contact test below
//! does.
//!
//! # The general formula (any sensor frame)
//!
//! The sole frame has its origin on the sole, z along the sole's outward
//! normal (into the foot, up when the foot is flat on the ground) and x, y
//! in the sole plane. The sensor's pose in it is a rotation `R` and an
//! origin `s`. In the sole frame the force is `F = R f` and its moment
//! about `s` is `T = R τ`. The moment about a point `q` of the sole plane
//! (`q_z = 0`) is `T_q = T + (s − q) × F`; the CoP is the `q` at which its
//! tangential (x, y) components vanish:
//!
//! ```text
//! T_q,x = T_x + (s_y − q_y) F_z − s_z F_y = 0   ⇒   p_y = s_y + (T_x − s_z F_y) / F_z
//! T_q,y = T_y + s_z F_x − (s_x − q_x) F_z = 0   ⇒   p_x = s_x − (T_y + s_z F_x) / F_z
//! ```
//!
//! What remains is the free moment about the normal through the CoP,
//! `τ_n = T_z + (s_x − p_x) F_y − (s_y − p_y) F_x` \[N·m\]. For a sensor
//! with axes parallel to the sole's at height `d` above the sole origin this
//! is the familiar `p_x = (−τ_y − d f_x) / f_z`, `p_y = (τ_x − d f_y) / f_z`
//! (Kajita et al., *Introduction to Humanoid Robotics*, §3.2).
//!
//! A foot is **loaded** when its normal force `F_z` is at least a threshold
//! ([`DEFAULT_CONTACT_THRESHOLD`] = 1 N, a parameter): below it (a foot in
//! the air reads sensor noise, a negative `F_z` would be the ground pulling)
//! the CoP is undefined and the result is [`FootLoad::Unloaded`], never a
//! division by a tiny number.
//!
//! # Şanlıtürk & Kocabaş 2024 eqs 15–16 and how they relate
//!
//! Şanlıtürk & Kocabaş 2024 (§2.4) has the sensor at the ankle with axes x′ along the leg
//! from the ankle towards the sole, z′ forward, and y′ = z′ × x′ (to the
//! left, for a right-handed frame), the sole a distance `l3` below the
//! sensor along x′:
//!
//! ```text
//! p_z = (M_y + l3 F_z) / F_x     (15)
//! p_y = (l3 F_y − M_z) / F_x     (16)
//! ```
//!
//! These invert `M = p × F + τ_n x̂′` for a CoP `p = (l3, p_y, p_z)` on the
//! sole plane `x′ = l3`: the y′ and z′ components of `p × F` are
//! `p_z F_x − l3 F_z` and `l3 F_y − p_y F_x`. They are the general formula
//! with `R = [[0, 0, 1], [0, 1, 0], [−1, 0, 0]]` (x′ ↦ −z, y′ ↦ y,
//! z′ ↦ x) and `s = (0, 0, l3)`: then `F = (F_z′, F_y′, −F_x′)`,
//! `T = (M_z, M_y, −M_x)`, and `p_x = −(M_y + l3 F_z′)/(−F_x′)` is eq 15's
//! `p_z` (forward), `p_y = (M_z − l3 F_y′)/(−F_x′)` is eq 16's `p_y`, with
//! no sign change (the test `paper_axes_reduce_to_eqs_15_16` checks it).
//! The sole's normal force is `−F_x′` (x′ points into the ground), so a
//! loaded foot reads `F_x′ < 0` in the paper's axes. [`cop_sanliturk2024`]
//! evaluates eqs 15–16 literally, in those axes.
//!
//! # Both feet: the ZMP
//!
//! Each loaded foot's ground reaction is equivalent to its force `F_i` at its
//! CoP `c_i` plus its free moment `τ_n,i` about its sole normal `n_i` (all
//! in the world). Summing the wrenches of the loaded feet and asking, as for
//! one foot, where on the horizontal plane `z = z_p` the total tangential
//! moment vanishes:
//!
//! ```text
//! q_x = Σ [c_x,i F_z,i − (c_z,i − z_p) F_x,i − τ_n,i n_y,i] / Σ F_z,i
//! q_y = Σ [c_y,i F_z,i − (c_z,i − z_p) F_y,i + τ_n,i n_x,i] / Σ F_z,i
//! ```
//!
//! with `z_p = Σ F_z,i c_z,i / Σ F_z,i`. When both soles lie flat in one
//! horizontal plane (the ground), `c_z,i = z_p` and `n_i = ẑ`, and this is
//! the `F_z`-weighted mean of the CoPs, `q = Σ F_z,i c_i / Σ F_z,i`; the
//! extra terms only matter for soles at different heights or tilted. An
//! unloaded foot contributes nothing (what its sensor reads is not a ground
//! reaction); no loaded foot, or a total vertical force below the threshold,
//! means no ZMP (`None`).
//!
//! Units: metres, newtons, newton-metres.

use crate::model::Side;
use nalgebra::{Isometry3, Matrix3, Point3, Vector3};
use std::fmt;

/// Default contact threshold \[N\]: a foot whose normal force is below
/// 1 N has no CoP. Well above the noise of a typical small 6-axis sensor
/// (0.1–0.5 N) and well below the load of any standing robot (a 1 kg robot
/// weighs 9.8 N).
pub const DEFAULT_CONTACT_THRESHOLD: f64 = 1.0;

/// A force and its moment about a point \[N, N·m\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wrench {
    /// Force \[N\].
    pub force: Vector3<f64>,
    /// Moment about the point \[N·m\].
    pub torque: Vector3<f64>,
}

/// One foot's centre of pressure, in the frame of the call that made it
/// (the sole frame for [`foot_cop`], the world for [`foot_cop_world`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cop {
    /// The CoP \[m\] (on the sole plane).
    pub point: Point3<f64>,
    /// The ground reaction force \[N\].
    pub force: Vector3<f64>,
    /// The sole's outward unit normal.
    pub normal: Vector3<f64>,
    /// The normal force `force · normal` \[N\], at least the threshold.
    pub normal_force: f64,
    /// The free moment about the normal through the CoP \[N·m\].
    pub free_moment: f64,
}

impl Cop {
    /// The same CoP seen from another frame: `frame` is this CoP's frame
    /// in the new one (for a sole-frame CoP, the sole's pose in the world).
    pub fn transformed(&self, frame: &Isometry3<f64>) -> Cop {
        Cop {
            point: frame * self.point,
            force: frame.rotation * self.force,
            normal: frame.rotation * self.normal,
            ..*self
        }
    }
}

/// A foot's load: a CoP, or too little normal force to have one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FootLoad {
    /// The normal force reaches the threshold.
    Loaded(Cop),
    /// The normal force \[N\] is below the threshold (it may be negative).
    Unloaded {
        /// Normal force \[N\].
        normal_force: f64,
    },
}

impl FootLoad {
    /// The CoP, if loaded.
    pub fn cop(&self) -> Option<&Cop> {
        match self {
            FootLoad::Loaded(c) => Some(c),
            FootLoad::Unloaded { .. } => None,
        }
    }
}

/// The ZMP of the loaded feet together, in the world.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Zmp {
    /// The ZMP \[m\] on the horizontal plane `z = point.z` (the
    /// `F_z`-weighted mean height of the CoPs).
    pub point: Point3<f64>,
    /// Total vertical ground reaction of the loaded feet \[N\].
    pub vertical_force: f64,
    /// How many feet are loaded.
    pub loaded_feet: usize,
}

/// Şanlıtürk & Kocabaş 2024's result in its sensor axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PaperCop {
    /// The CoP's coordinates in the sensor axes \[m\]: `p_y` (y′, left) and
    /// `p_z` (z′, forward), on the sole plane `x′ = l3`.
    Loaded {
        /// Eq 16 \[m\].
        p_y: f64,
        /// Eq 15 \[m\].
        p_z: f64,
    },
    /// The normal force `−F_x′` \[N\] is below the threshold.
    Unloaded {
        /// Normal force `−F_x′` \[N\].
        normal_force: f64,
    },
}

/// What is wrong with an input.
#[derive(Debug, Clone, PartialEq)]
pub enum FtZmpError {
    /// A number is NaN or infinite.
    NonFinite {
        /// The sample of a series, if any.
        sample: Option<usize>,
        /// The foot, if any.
        side: Option<Side>,
        /// The input: `"force"`, `"torque"`, `"sensor_pose"`, `"sole_pose"`,
        /// `"l3"`, or `"cop"` when finite inputs overflow the result.
        field: &'static str,
    },
    /// The contact threshold is not finite and > 0 \[N\].
    Threshold {
        /// The value given.
        value: f64,
    },
}

impl fmt::Display for FtZmpError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NonFinite { sample, side, field } => {
                write!(f, "{field} is not finite")?;
                if let Some(side) = side {
                    write!(f, " for the {side:?} foot")?;
                }
                if let Some(k) = sample {
                    write!(f, " at sample {k}")?;
                }
                Ok(())
            }
            Self::Threshold { value } => write!(f, "the contact threshold must be finite and > 0 N, got {value}"),
        }
    }
}

impl std::error::Error for FtZmpError {}

fn finite3(v: &Vector3<f64>) -> bool {
    v.iter().all(|x| x.is_finite())
}

fn finite_pose(p: &Isometry3<f64>) -> bool {
    finite3(&p.translation.vector) && p.rotation.coords.iter().all(|x| x.is_finite())
}

fn check_threshold(threshold: f64) -> Result<(), FtZmpError> {
    if threshold.is_finite() && threshold > 0.0 { Ok(()) } else { Err(FtZmpError::Threshold { value: threshold }) }
}

fn non_finite(field: &'static str) -> FtZmpError {
    FtZmpError::NonFinite { sample: None, side: None, field }
}

/// Şanlıtürk & Kocabaş 2024 eqs 15–16 as printed, in the paper's sensor axes (x′ along the
/// leg towards the sole, y′ left, z′ forward; see the module doc): `force`
/// = (F_x, F_y, F_z) \[N\] and `moment` = (M_x, M_y, M_z) \[N·m\] of the
/// ground reaction about the sensor origin, `l3` \[m\] the sensor's height
/// above the sole. Unloaded when the normal force `−F_x` is below
/// `threshold` \[N\].
pub fn cop_sanliturk2024(force: [f64; 3], moment: [f64; 3], l3: f64, threshold: f64) -> Result<PaperCop, FtZmpError> {
    check_threshold(threshold)?;
    if !force.iter().all(|x| x.is_finite()) {
        return Err(non_finite("force"));
    }
    if !moment.iter().all(|x| x.is_finite()) {
        return Err(non_finite("torque"));
    }
    if !l3.is_finite() {
        return Err(non_finite("l3"));
    }
    let [fx, fy, fz] = force;
    let [_, my, mz] = moment;
    if -fx < threshold {
        return Ok(PaperCop::Unloaded { normal_force: -fx });
    }
    let (p_y, p_z) = ((l3 * fy - mz) / fx, (my + l3 * fz) / fx);
    if !(p_y.is_finite() && p_z.is_finite()) {
        return Err(non_finite("cop"));
    }
    Ok(PaperCop::Loaded { p_y, p_z })
}

/// The CoP of one foot in its sole frame (the general formula of the
/// module doc): `sensor_in_sole` is the sensor's pose in the sole frame,
/// `wrench` the reading in sensor axes about the sensor origin, `threshold`
/// \[N\] the least normal force of a loaded foot. The CoP's `z` is 0 and its
/// normal is the sole's z axis.
pub fn foot_cop(sensor_in_sole: &Isometry3<f64>, wrench: &Wrench, threshold: f64) -> Result<FootLoad, FtZmpError> {
    check_threshold(threshold)?;
    if !finite_pose(sensor_in_sole) {
        return Err(non_finite("sensor_pose"));
    }
    if !finite3(&wrench.force) {
        return Err(non_finite("force"));
    }
    if !finite3(&wrench.torque) {
        return Err(non_finite("torque"));
    }
    sole_cop(sensor_in_sole, wrench, threshold).ok_or(non_finite("cop"))
}

/// [`foot_cop`] on checked inputs; `None` if the result overflows (inputs
/// near f64::MAX).
fn sole_cop(sensor_in_sole: &Isometry3<f64>, wrench: &Wrench, threshold: f64) -> Option<FootLoad> {
    let r: Matrix3<f64> = sensor_in_sole.rotation.to_rotation_matrix().into_inner();
    let s = sensor_in_sole.translation.vector;
    let f = r * wrench.force;
    let t = r * wrench.torque;
    if !(finite3(&f) && finite3(&t)) {
        return None;
    }
    if f.z < threshold {
        return Some(FootLoad::Unloaded { normal_force: f.z });
    }
    let px = s.x - (t.y + s.z * f.x) / f.z;
    let py = s.y + (t.x - s.z * f.y) / f.z;
    let free_moment = t.z + (s.x - px) * f.y - (s.y - py) * f.x;
    let finite = px.is_finite() && py.is_finite() && free_moment.is_finite();
    finite.then_some(FootLoad::Loaded(Cop {
        point: Point3::new(px, py, 0.0),
        force: f,
        normal: Vector3::z(),
        normal_force: f.z,
        free_moment,
    }))
}

/// [`foot_cop`] carried into the world: `sole_in_world` is the sole frame's
/// pose in the world.
pub fn foot_cop_world(
    sole_in_world: &Isometry3<f64>,
    sensor_in_sole: &Isometry3<f64>,
    wrench: &Wrench,
    threshold: f64,
) -> Result<FootLoad, FtZmpError> {
    if !finite_pose(sole_in_world) {
        return Err(non_finite("sole_pose"));
    }
    Ok(match foot_cop(sensor_in_sole, wrench, threshold)? {
        FootLoad::Loaded(c) => FootLoad::Loaded(c.transformed(sole_in_world)),
        unloaded => unloaded,
    })
}

/// The ZMP of the loaded feet among `feet` (CoPs in the world), by the
/// summed wrench of the module doc; `threshold` \[N\] is the least total
/// vertical force. `None` when no foot is loaded or the loaded feet's total
/// vertical force is below `threshold` (or the sums overflow).
pub fn combined_zmp(feet: &[FootLoad], threshold: f64) -> Option<Zmp> {
    let mut fz = 0.0;
    let mut z_weighted = 0.0;
    let mut loaded_feet = 0;
    for c in feet.iter().filter_map(FootLoad::cop) {
        fz += c.force.z;
        z_weighted += c.force.z * c.point.z;
        loaded_feet += 1;
    }
    // Written so that a NaN threshold also rejects.
    let enough = fz >= threshold;
    if loaded_feet == 0 || !enough {
        return None;
    }
    let zp = z_weighted / fz;
    let (mut sx, mut sy) = (0.0, 0.0);
    for c in feet.iter().filter_map(FootLoad::cop) {
        let (p, f, n, tn) = (&c.point, &c.force, &c.normal, c.free_moment);
        sx += p.x * f.z - (p.z - zp) * f.x - tn * n.y;
        sy += p.y * f.z - (p.z - zp) * f.y + tn * n.x;
    }
    let point = Point3::new(sx / fz, sy / fz, zp);
    point.coords.iter().all(|x| x.is_finite()).then_some(Zmp { point, vertical_force: fz, loaded_feet })
}

/// The F/T sensors of both feet: where each is mounted and the threshold.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FtSensors {
    /// Each sensor's pose in its sole frame, `[left, right]`.
    pub sensor_in_sole: [Isometry3<f64>; 2],
    /// Least normal force of a loaded foot \[N\] (see [`DEFAULT_CONTACT_THRESHOLD`]).
    pub threshold: f64,
}

/// One foot at one sample: where its sole is and what its sensor reads.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootReading {
    /// The sole frame's pose in the world.
    pub sole_in_world: Isometry3<f64>,
    /// The reading, in sensor axes about the sensor origin.
    pub wrench: Wrench,
}

/// The result for one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZmpSample {
    /// Each foot's load with its CoP in the world, `[left, right]`.
    pub feet: [FootLoad; 2],
    /// The ZMP of both feet, if any is loaded.
    pub zmp: Option<Zmp>,
}

/// The CoPs and the ZMP at every sample of a time series (`readings[k]` =
/// `[left, right]`). Allocates only the output.
pub fn zmp_series(sensors: &FtSensors, readings: &[[FootReading; 2]]) -> Result<Vec<ZmpSample>, FtZmpError> {
    let mut out = Vec::with_capacity(readings.len());
    zmp_series_to(sensors, readings, &mut out)?;
    Ok(out)
}

/// [`zmp_series`] into a caller's buffer (cleared first); allocates only if
/// `out` is too small. On an error `out` holds the samples before it.
pub fn zmp_series_to(
    sensors: &FtSensors,
    readings: &[[FootReading; 2]],
    out: &mut Vec<ZmpSample>,
) -> Result<(), FtZmpError> {
    out.clear();
    check_threshold(sensors.threshold)?;
    for (side, pose) in Side::BOTH.into_iter().zip(&sensors.sensor_in_sole) {
        if !finite_pose(pose) {
            return Err(FtZmpError::NonFinite { sample: None, side: Some(side), field: "sensor_pose" });
        }
    }
    for (k, sample) in readings.iter().enumerate() {
        let mut feet = [FootLoad::Unloaded { normal_force: 0.0 }; 2];
        for (i, side) in Side::BOTH.into_iter().enumerate() {
            let r = &sample[i];
            let bad = |field| FtZmpError::NonFinite { sample: Some(k), side: Some(side), field };
            if !finite_pose(&r.sole_in_world) {
                return Err(bad("sole_pose"));
            }
            if !finite3(&r.wrench.force) {
                return Err(bad("force"));
            }
            if !finite3(&r.wrench.torque) {
                return Err(bad("torque"));
            }
            let load = sole_cop(&sensors.sensor_in_sole[i], &r.wrench, sensors.threshold).ok_or(bad("cop"))?;
            feet[i] = match load {
                FootLoad::Loaded(c) => FootLoad::Loaded(c.transformed(&r.sole_in_world)),
                unloaded => unloaded,
            };
        }
        out.push(ZmpSample { feet, zmp: combined_zmp(&feet, sensors.threshold) });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Rotation3, Translation3, UnitQuaternion};

    /// The reading a sensor at `sensor_in_sole` takes of a ground reaction
    /// `force` (sole frame) at the sole point `cop` with free moment `tn`
    /// about the sole normal: the wrench moved to the sensor origin, then
    /// rotated into sensor axes. The inverse of the formula under test.
    fn reading(sensor_in_sole: &Isometry3<f64>, cop: [f64; 2], force: Vector3<f64>, tn: f64) -> Wrench {
        let s = sensor_in_sole.translation.vector;
        let c = Vector3::new(cop[0], cop[1], 0.0);
        let torque_at_s = (c - s).cross(&force) + Vector3::new(0.0, 0.0, tn);
        let inv = sensor_in_sole.rotation.inverse();
        Wrench { force: inv * force, torque: inv * torque_at_s }
    }

    fn loaded(l: FootLoad) -> Cop {
        match l {
            FootLoad::Loaded(c) => c,
            FootLoad::Unloaded { normal_force } => panic!("unloaded ({normal_force} N)"),
        }
    }

    /// The general formula by hand. Sensor axes parallel to the sole's,
    /// origin s = (0.02, −0.01, 0.1) m; f = (5, −3, 200) N,
    /// τ = (4, −6, 0.5) N·m:
    /// p_x = 0.02 − (−6 + 0.1·5)/200 = 0.02 + 0.0275 = 0.0475 m,
    /// p_y = −0.01 + (4 − 0.1·(−3))/200 = −0.01 + 0.0215 = 0.0115 m,
    /// τ_n = 0.5 + (0.02 − 0.0475)(−3) − (−0.01 − 0.0115)·5
    ///     = 0.5 + 0.0825 + 0.1075 = 0.69 N·m.
    /// Round-off only: 1e-15 m, 1e-14 N·m.
    #[test]
    fn general_formula_by_hand() {
        let sensor = Isometry3::translation(0.02, -0.01, 0.1);
        let w = Wrench { force: Vector3::new(5.0, -3.0, 200.0), torque: Vector3::new(4.0, -6.0, 0.5) };
        let c = loaded(foot_cop(&sensor, &w, DEFAULT_CONTACT_THRESHOLD).unwrap());
        assert!((c.point.x - 0.0475).abs() < 1e-15 && (c.point.y - 0.0115).abs() < 1e-15, "{c:?}");
        assert_eq!(c.point.z, 0.0);
        assert!((c.free_moment - 0.69).abs() < 1e-14, "{}", c.free_moment);
        assert_eq!(c.normal_force, 200.0);
    }

    /// Eqs 15–16 by hand: l3 = 0.1 m, F′ = (−300, 6, −9) N (x′ points down,
    /// so a 300 N upward reaction is F_x′ = −300), M′ = (0.4, 12, −3) N·m:
    /// p_z = (12 + 0.1·(−9))/(−300) = −0.037 m,
    /// p_y = (0.1·6 − (−3))/(−300) = −0.012 m. Round-off only (1e-15 m).
    #[test]
    fn eqs_15_16_by_hand() {
        let PaperCop::Loaded { p_y, p_z } =
            cop_sanliturk2024([-300.0, 6.0, -9.0], [0.4, 12.0, -3.0], 0.1, DEFAULT_CONTACT_THRESHOLD).unwrap()
        else {
            panic!("unloaded")
        };
        assert!((p_z + 0.037).abs() < 1e-15 && (p_y + 0.012).abs() < 1e-15, "{p_y} {p_z}");
        // The same reading with the sign of the paper's x′ flipped (a
        // pulling ground) is no contact, not a CoP.
        assert_eq!(
            cop_sanliturk2024([300.0, 6.0, -9.0], [0.4, 12.0, -3.0], 0.1, 1.0),
            Ok(PaperCop::Unloaded { normal_force: -300.0 })
        );
    }

    /// The general formula with the paper's axes (x′ ↦ −z, y′ ↦ y,
    /// z′ ↦ x, R = [[0,0,1],[0,1,0],[−1,0,0]]) and the sensor l3 = 0.12 m
    /// above the sole reduces to eqs 15–16: eq 15's p_z is the sole x
    /// (forward), eq 16's p_y the sole y, with no sign change. Verified
    /// sign conventions: the wrench is the ground reaction on the foot, the
    /// moment is about the sensor origin, and a reading built from a known
    /// CoP by M = (p − s) × F + τ_n n gives back that CoP through both.
    /// Round-off only (1e-14 m).
    #[test]
    fn paper_axes_reduce_to_eqs_15_16() {
        let l3 = 0.12;
        let r: Rotation3<f64> =
            Rotation3::from_matrix_unchecked(Matrix3::new(0.0, 0.0, 1.0, 0.0, 1.0, 0.0, -1.0, 0.0, 0.0));
        assert!((r.matrix().determinant() - 1.0).abs() < 1e-15);
        let sensor = Isometry3::from_parts(Translation3::new(0.0, 0.0, l3), UnitQuaternion::from_rotation_matrix(&r));
        for (cop, force, tn) in [
            ([0.03, -0.02], Vector3::new(4.0, -7.0, 250.0), 0.3),
            ([-0.05, 0.04], Vector3::new(-20.0, 15.0, 80.0), -1.2),
            ([0.11, 0.0], Vector3::new(0.0, 0.0, 5.0), 0.0),
        ] {
            let w = reading(&sensor, cop, force, tn);
            // In sensor axes the normal force is −F_x′.
            assert!((w.force.x + force.z).abs() < 1e-12);
            let general = loaded(foot_cop(&sensor, &w, 1.0).unwrap());
            let PaperCop::Loaded { p_y, p_z } = cop_sanliturk2024(w.force.into(), w.torque.into(), l3, 1.0).unwrap()
            else {
                panic!("unloaded")
            };
            assert!((general.point.x - p_z).abs() < 1e-14 && (general.point.y - p_y).abs() < 1e-14);
            assert!((p_z - cop[0]).abs() < 1e-14 && (p_y - cop[1]).abs() < 1e-14, "{p_y} {p_z} vs {cop:?}");
            assert!((general.free_moment - tn).abs() < 1e-12);
        }
    }

    /// A sensor rotated arbitrarily (yaw 0.4, pitch −0.2, roll 0.1 rad) and
    /// offset in the sole frame gives back the CoP it was built from (round
    /// trip through [`reading`]); 1e-14 m.
    #[test]
    fn any_sensor_frame_round_trips() {
        let sensor = Isometry3::from_parts(
            Translation3::new(0.01, 0.005, 0.08),
            UnitQuaternion::from_euler_angles(0.1, -0.2, 0.4),
        );
        let w = reading(&sensor, [0.07, -0.03], Vector3::new(12.0, -9.0, 310.0), 0.8);
        let c = loaded(foot_cop(&sensor, &w, 1.0).unwrap());
        assert!((c.point.x - 0.07).abs() < 1e-14 && (c.point.y + 0.03).abs() < 1e-14, "{c:?}");
        assert!((c.free_moment - 0.8).abs() < 1e-13);
    }

    /// Both feet combined, by hand. Left CoP (0.05, 0.10, 0) with 300 N,
    /// right CoP (0.25, −0.10, 0) with 100 N, both soles level on z = 0
    /// (the right one yawed by 0.3 rad, the sensors 0.1 m above the soles):
    /// ZMP x = (0.05·300 + 0.25·100)/400 = 40/400 = 0.1 m,
    /// y = (0.10·300 − 0.10·100)/400 = 20/400 = 0.05 m, 400 N in total.
    /// Tangential forces and free moments of level coplanar soles do not
    /// move it. Round-off only (1e-14 m).
    #[test]
    fn both_feet_combined_by_hand() {
        let sensor = Isometry3::translation(0.0, 0.0, 0.1);
        let soles = [
            Isometry3::translation(0.0, 0.1, 0.0),
            Isometry3::from_parts(Translation3::new(0.2, -0.1, 0.0), UnitQuaternion::from_euler_angles(0.0, 0.0, 0.3)),
        ];
        // The CoPs in each sole frame that land on the world points above.
        let cops = [[0.05, 0.0], {
            let local = soles[1].inverse() * Point3::new(0.25, -0.1, 0.0);
            [local.x, local.y]
        }];
        let forces = [Vector3::new(10.0, -4.0, 300.0), Vector3::new(-6.0, 2.0, 100.0)];
        let tns = [0.4, -0.2];
        let readings = [[0, 1]
            .map(|i| FootReading { sole_in_world: soles[i], wrench: reading(&sensor, cops[i], forces[i], tns[i]) })];
        let sensors = FtSensors { sensor_in_sole: [sensor; 2], threshold: DEFAULT_CONTACT_THRESHOLD };
        let out = zmp_series(&sensors, &readings).unwrap();
        let zmp = out[0].zmp.unwrap();
        assert!((zmp.point - Point3::new(0.1, 0.05, 0.0)).norm() < 1e-14, "{zmp:?}");
        assert_eq!(zmp.loaded_feet, 2);
        assert!((zmp.vertical_force - 400.0).abs() < 1e-12);
        let right = out[0].feet[1].cop().unwrap();
        assert!((right.point - Point3::new(0.25, -0.1, 0.0)).norm() < 1e-14);
    }

    /// Soles at different heights and tilted: the combined ZMP still zeroes
    /// the total tangential moment about itself (an identity, 1e-10 N·m),
    /// and differs from the plain weighted mean of the CoPs' x.
    #[test]
    fn combined_zmp_zeroes_the_tangential_moment() {
        let tilt = UnitQuaternion::from_euler_angles(0.0, 0.15, 0.2);
        let feet = [
            FootLoad::Loaded(Cop {
                point: Point3::new(0.0, 0.1, 0.0),
                force: Vector3::new(15.0, -5.0, 250.0),
                normal: Vector3::z(),
                normal_force: 250.0,
                free_moment: 0.5,
            }),
            FootLoad::Loaded(
                Cop {
                    point: Point3::new(0.05, -0.02, 0.0),
                    force: Vector3::new(-8.0, 3.0, 150.0),
                    normal: Vector3::z(),
                    normal_force: 150.0,
                    free_moment: -0.3,
                }
                .transformed(&Isometry3::from_parts(Translation3::new(0.2, -0.1, 0.12), tilt)),
            ),
        ];
        let zmp = combined_zmp(&feet, 1.0).unwrap();
        let mut moment = Vector3::zeros();
        for c in feet.iter().filter_map(FootLoad::cop) {
            moment += (c.point - zmp.point).cross(&c.force) + c.normal * c.free_moment;
        }
        assert!(moment.x.abs() < 1e-10 && moment.y.abs() < 1e-10, "{moment:?}");
        let mean_x =
            feet.iter().filter_map(FootLoad::cop).map(|c| c.point.x * c.force.z).sum::<f64>() / zmp.vertical_force;
        // Here by 0.8 mm (the raised foot's tangential force and free moment).
        assert!((zmp.point.x - mean_x).abs() > 5e-4, "{} vs {mean_x}", zmp.point.x);
    }

    /// A foot below the threshold has no CoP; one loaded foot's CoP is the
    /// ZMP; no foot loaded is no ZMP; NaN is an error naming the sample and
    /// the foot.
    #[test]
    fn unloaded_feet_and_bad_readings() {
        let sensor = Isometry3::translation(0.0, 0.0, 0.1);
        let sensors = FtSensors { sensor_in_sole: [sensor; 2], threshold: 1.0 };
        let stand = reading(&sensor, [0.02, 0.01], Vector3::new(0.0, 0.0, 200.0), 0.0);
        let air = Wrench { force: Vector3::new(0.1, 0.0, 0.6), torque: Vector3::new(0.01, 0.02, 0.0) };
        let foot = |w| FootReading { sole_in_world: Isometry3::translation(0.3, 0.1, 0.0), wrench: w };
        let out = zmp_series(&sensors, &[[foot(stand), foot(air)], [foot(air), foot(air)]]).unwrap();
        assert_eq!(out[0].feet[1], FootLoad::Unloaded { normal_force: 0.6 });
        let zmp = out[0].zmp.unwrap();
        assert!((zmp.point - Point3::new(0.32, 0.11, 0.0)).norm() < 1e-15 && zmp.loaded_feet == 1);
        assert_eq!(out[1].zmp, None);
        let mut bad = air;
        bad.torque.y = f64::NAN;
        assert_eq!(
            zmp_series(&sensors, &[[foot(stand), foot(stand)], [foot(stand), foot(bad)]]),
            Err(FtZmpError::NonFinite { sample: Some(1), side: Some(Side::Right), field: "torque" })
        );
        assert_eq!(foot_cop(&sensor, &stand, 0.0), Err(FtZmpError::Threshold { value: 0.0 }));
    }
}
