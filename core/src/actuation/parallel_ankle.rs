//! Zhu & Thomas 2023's two-slider cable-driven parallel ankle (FORREST, §3.3 and
//! §4.3, eqs 10–17): two motors on the thigh pull cables that move two
//! sliders along the calf through moving pulleys; each slider pushes a
//! rod of length L whose other end is on the foot.
//!
//! In the calf frame O (origin at the ankle, x along the calf towards the
//! knee, the calf fixed), the foot-side rod ends A1, A2 rotate with the
//! ankle joints and the slider-side ends B1, B2 slide along x (eqs 10–12):
//!
//! ```text
//! A1 = (−0.015, 0.04, −0.06),  A2 = (−0.015, −0.04, −0.06) m,  L = 0.185 m
//! B_i = (x_Bi, ±0.04, −0.0345) m
//! A_i*   = R_y(q11) R_z(q12) A_i                                       (eq 11)
//! x_Bi*  = x_Ai* + s_i,   s_i = √(L² − (y_Ai* − y_Bi)² − (z_Ai* − z_Bi)²)  (eq 12)
//! ```
//!
//! At q = 0 that puts both sliders at x_B = −0.015 + √(0.185² − 0.0255²)
//! = 0.168234 m. The **Jacobian** J = ∂(x_B1*, x_B2*)/∂(q11, q12) follows
//! from differentiating |A_i* − B_i*|² = L² with B_i* moving along x only:
//!
//! ```text
//! d_i = A_i* − B_i*,   d_i·(∂A_i*/∂q_j − e_x ∂x_Bi/∂q_j) = 0,   d_i,x = −s_i
//! J_ij = ∂x_Bi/∂q_j = ∂x_Ai*/∂q_j − (Δy_i ∂y_Ai*/∂q_j + Δz_i ∂z_Ai*/∂q_j) / s_i
//! ∂A*/∂q11 = R_y'(q11) R_z(q12) A,   ∂A*/∂q12 = R_y(q11) R_z'(q12) A
//! ```
//!
//! (J = [[−0.057913, −0.04], [−0.057913, 0.04]] m/rad at q = 0.) Then
//! `ẋ = J q̇` and, by virtual work (f·ẋ = τ·q̇ for every q̇), `τ = Jᵀ f`
//! with f the slider forces along +x. A motor of drum radius r_i pays out
//! cable at r_i ω_i, and the moving pulley halves the speed and doubles
//! the force: `ẋ_i = r_i ω_i / 2`, `f_i = 2 τ_i / r_i` (eq 16), so the
//! motor angle per joint angle is `G = diag(2/r_i) J` and the rotors'
//! inertia appears at the joints as `Gᵀ diag(J_m) G`. The efficiency
//! (cable, pulleys, drum) is applied per motor by the sign of its power
//! (module [`super`]). With the motors locked, each slider is held by its
//! spring through the pulley, so the joint stiffness is
//! `K = Jᵀ diag(k_slider) J` (eq 17's k11 is K₁₁).
//!
//! **Readings of the paper** (all readings of the papers: docs/papers.md):
//! - §4.3 says A is on the calf and B on the foot; eq 11 rotates A with the
//!   ankle, so A is on the foot and B on the slider, as used here.
//! - Eq 12's "the calculation of z_B2* was identical" means x_B2*.
//! - Eq 13 mixes starred and unstarred points; the passive angles need the
//!   current A*. The paper's slider coordinate is q25 = 0.405 − x_B1*
//!   (from the knee), so its J (eq 14) is −J here; the sign convention
//!   here is the motor's: a positive motor turn moves the slider up
//!   (§3.3), towards +x.
//! - **Eqs 15 and 16 are not power-consistent.** Eq 16, τ = Jᵀ(2τ_m/r),
//!   is right. Eq 15, q̇ = J⁻¹(2π r n_m), uses the cable speed where the
//!   slider moves at half of it (the moving pulley's factor ½), and needs
//!   2π/60 if n_m is in rpm; with both as printed τ·q̇ is twice the motor
//!   power. Here `q̇ = J⁻¹ (r ω_m / 2)`.
//! - **Eq 17's k_s** ("the stiffness of the spring matrix") is not said to
//!   include the pulley. A slider displacement δ stretches its cable loop,
//!   hence its extension spring, by 2δ; the cable tension rises by 2 k_s δ
//!   and the slider feels twice that: k_slider = 4 k_s = 256 N/mm per taut
//!   cable ([`AnkleParams::slider_stiffness_n_per_m`]; twice that if the
//!   antagonist cable is preloaded too). With k_s itself (eq 17 read
//!   literally) every ankle stiffness is 4 times lower.
//! - **Eq 12's square root is real everywhere** for these dimensions: the
//!   rods' offsets |Δy|, |Δz| never exceed |A| + |B_yz| = 0.126 m < L, so
//!   the reachable range is set by the sliders' travel and by the
//!   singularities. With the default travel, pitch reaches
//!   q11 ∈ (−1.064, 1.318) rad at q12 = 0 (the sliders' ends, 0.23 and
//!   0.12 m); roll stays within the travel up to det J = 0 at
//!   |q12| ≈ 1.64 rad (q11 = 0); the nearest det J = 0 to the zero pose is
//!   1.47 rad away, at (q11, q12) ≈ (−1.42, −0.38) rad, far outside the
//!   preset's ankle limits.
//! - Not given, so parameters with documented defaults: the drum radius
//!   ([`DEFAULT_DRUM_RADIUS_M`], 10 mm), the sliders' travel
//!   ([`DEFAULT_SLIDER_TRAVEL_M`], chosen to cover the FORREST preset's
//!   ankle limits) and the motor data ([`AnkleMotorLimits`]).
//! - **Table 2** (ankle 1: 212 N·m, 35 rpm; ankle 2: 138 N·m, 47 rpm) fits
//!   one slider force for both axes if read as the peaks over the pitch
//!   range: 212 N·m at the peak of |τ11| (both motors pulling the same way,
//!   0.1250 m of lever per newton near q11 = −0.4 rad) and 138 N·m at the
//!   peak of |τ12| (opposite ways, 0.0808 m/N near q11 = −0.2 rad) both
//!   need 1.70 kN per slider ([`TABLE2_SLIDER_FORCE_N`]). That is 850 N of
//!   cable tension, above the extension springs' 760 N (§3.3). The speeds
//!   give 0.21 m/s at q = 0 ([`TABLE2_SLIDER_SPEED_M_S`]).
//! - **Joint signs.** The paper's q11 turns about the calf's y axis (the
//!   left rod A1 is at +y: y points left, x up, z backwards) and q12
//!   about its z axis. The FORREST preset's ankle pitch turns about −y
//!   (positive lifts the toes) and its roll about +x (forward), so
//!   q11 = −pitch and q12 = −roll ([`PRESET_TO_PAPER_SIGNS`],
//!   [`ParallelAnkle::paper_from_preset`]) — a reading: the paper's
//!   Fig. 9 with its axes is not in the text.

use super::{
    ActuatorLoad, ActuatorState, AnkleSingularity, DriveError, DriveParam, Efficiency, JointState, LimitFlags,
};
use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};

/// Foot-side rod ends A1, A2 at q = 0 in the calf frame \[m\] (eq 10).
pub const FORREST_FOOT_POINTS_M: [[f64; 3]; 2] = [[-0.015, 0.04, -0.06], [-0.015, -0.04, -0.06]];
/// The sliders' lines: (y, z) of B1, B2 in the calf frame \[m\] (eq 10).
pub const FORREST_SLIDER_LINES_M: [[f64; 2]; 2] = [[0.04, -0.0345], [-0.04, -0.0345]];
/// Rod length L \[m\] (§4.3).
pub const FORREST_ROD_LENGTH_M: f64 = 0.185;
/// Knee to ankle along the calf \[m\]: eq 13's 0.405 (Table 1's calf).
pub const FORREST_CALF_LENGTH_M: f64 = 0.405;
/// Cable drum radius \[m\]: not given by the paper; 10 mm assumed.
pub const DEFAULT_DRUM_RADIUS_M: f64 = 0.01;
/// Slider travel along the calf's x \[m\]: not given by the paper. Chosen
/// as the smallest 10 mm-rounded interval that holds every slider
/// position the FORREST preset's ankle limits need (pitch ±0.8 rad, roll
/// ±0.4 rad: 0.1207…0.2292 m).
pub const DEFAULT_SLIDER_TRAVEL_M: [f64; 2] = [0.12, 0.23];
/// Ankle extension-spring stiffness k_s \[N/m\]: 64 N/mm (§3.3).
pub const FORREST_ANKLE_SPRING_N_PER_M: f64 = 64_000.0;
/// Ankle extension spring's maximum force \[N\] (§3.3).
pub const FORREST_ANKLE_SPRING_MAX_FORCE_N: f64 = 760.0;
/// The moving pulley: slider force = 2 × cable tension, slider speed =
/// cable speed / 2 (§3.3).
pub const MOVING_PULLEY_RATIO: f64 = 2.0;
/// q_paper = sign × q_preset for (pitch, roll) (module doc, a reading).
pub const PRESET_TO_PAPER_SIGNS: [f64; 2] = [-1.0, -1.0];
/// The slider force Table 2's ankle torques imply \[N\] (module doc).
pub const TABLE2_SLIDER_FORCE_N: f64 = 1700.0;
/// The slider speed Table 2's ankle speeds imply at q = 0 \[m/s\].
pub const TABLE2_SLIDER_SPEED_M_S: f64 = 0.21;

/// A rod root s_i below this fraction of L counts as perpendicular.
const ROD_TOLERANCE: f64 = 1e-9;
/// |det J| below this fraction of ‖J‖²_F counts as singular.
const DET_TOLERANCE: f64 = 1e-9;

/// The ankle drive's parameters. [`Default`] is FORREST with
/// the documented defaults for what the paper does not give.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnkleParams {
    /// A1, A2 at q = 0 in the calf frame \[m\].
    pub foot_points_m: [[f64; 3]; 2],
    /// (y, z) of each slider's line \[m\].
    pub slider_lines_m: [[f64; 2]; 2],
    /// Rod length L \[m\].
    pub rod_length_m: f64,
    /// Knee to ankle along the calf \[m\], for eq 13's slider coordinates.
    pub calf_length_m: f64,
    /// Each motor's cable drum radius \[m\].
    pub drum_radius_m: [f64; 2],
    /// Lowest and highest slider position x_B \[m\], both sliders.
    pub slider_travel_m: [f64; 2],
    /// Each extension spring's stiffness k_s \[N/m\].
    pub spring_stiffness_n_per_m: f64,
    /// Each extension spring's maximum force \[N\]: a cable tension (half
    /// the slider force) above it sets [`LimitFlags::force`].
    pub spring_max_force_n: f64,
    /// Cable, pulleys and drum (motoring, back-driven); the paper gives
    /// none: lossless by default.
    pub efficiency: Efficiency,
}

impl Default for AnkleParams {
    fn default() -> AnkleParams {
        AnkleParams {
            foot_points_m: FORREST_FOOT_POINTS_M,
            slider_lines_m: FORREST_SLIDER_LINES_M,
            rod_length_m: FORREST_ROD_LENGTH_M,
            calf_length_m: FORREST_CALF_LENGTH_M,
            drum_radius_m: [DEFAULT_DRUM_RADIUS_M; 2],
            slider_travel_m: DEFAULT_SLIDER_TRAVEL_M,
            spring_stiffness_n_per_m: FORREST_ANKLE_SPRING_N_PER_M,
            spring_max_force_n: FORREST_ANKLE_SPRING_MAX_FORCE_N,
            efficiency: Efficiency::IDEAL,
        }
    }
}

impl AnkleParams {
    /// The stiffness a slider feels from one taut cable's spring through
    /// the moving pulley, `4 k_s` \[N/m\] (module doc).
    pub fn slider_stiffness_n_per_m(&self) -> f64 {
        MOVING_PULLEY_RATIO * MOVING_PULLEY_RATIO * self.spring_stiffness_n_per_m
    }
}

/// The motors' peak torque and speed at the drums.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnkleMotorLimits {
    /// Peak torque of each motor \[N·m\].
    pub torque_nm: [f64; 2],
    /// Peak speed of each motor \[rad/s\].
    pub speed_rad_s: [f64; 2],
}

impl AnkleMotorLimits {
    /// The motors that give slider force `force_n` \[N\] and speed
    /// `speed_m_s` \[m/s\] through drums of `drum_radius_m` and the moving
    /// pulley: `τ = f r / 2`, `ω = 2 v / r`.
    pub fn from_slider(force_n: f64, speed_m_s: f64, drum_radius_m: [f64; 2]) -> AnkleMotorLimits {
        AnkleMotorLimits {
            torque_nm: drum_radius_m.map(|r| force_n * r / MOVING_PULLEY_RATIO),
            speed_rad_s: drum_radius_m.map(|r| MOVING_PULLEY_RATIO * speed_m_s / r),
        }
    }

    /// The motors Table 2 implies ([`TABLE2_SLIDER_FORCE_N`],
    /// [`TABLE2_SLIDER_SPEED_M_S`]) on `params`' drums: 8.5 N·m and 42 rad/s
    /// (401 rpm) on 10 mm drums.
    pub fn forrest_table2(params: &AnkleParams) -> AnkleMotorLimits {
        AnkleMotorLimits::from_slider(TABLE2_SLIDER_FORCE_N, TABLE2_SLIDER_SPEED_M_S, params.drum_radius_m)
    }
}

/// What the ankle can do at one pose: Zhu & Thomas 2023's Figs. 10 and 11 as data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnkleCapability {
    /// (τ11, τ12) \[N·m\] with both motors at peak torque, same direction
    /// (Fig. 11 a, b), motoring.
    pub torque_same_nm: [f64; 2],
    /// (τ11, τ12) with the motors at peak torque in opposite directions
    /// (Fig. 11 c, d).
    pub torque_opposite_nm: [f64; 2],
    /// (q̇11, q̇12) \[rad/s\] with both motors at peak speed, same direction
    /// (Fig. 10 a, b).
    pub velocity_same_rad_s: [f64; 2],
    /// (q̇11, q̇12) with the motors at peak speed in opposite directions
    /// (Fig. 10 c, d).
    pub velocity_opposite_rad_s: [f64; 2],
}

/// Whether the drive reaches an ankle pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AnkleReach {
    /// Assembled, non-singular, both sliders within their travel.
    Reachable {
        /// (x_B1*, x_B2*) \[m\].
        sliders_m: [f64; 2],
        /// det J \[m²/rad²\].
        det_jacobian: f64,
    },
    /// Assembled and non-singular, but a slider is outside its travel.
    OutsideTravel {
        /// (x_B1*, x_B2*) \[m\].
        sliders_m: [f64; 2],
        /// det J \[m²/rad²\].
        det_jacobian: f64,
    },
    /// Assembled but singular.
    Singular {
        /// Which singularity.
        kind: AnkleSingularity,
    },
    /// A rod cannot reach its slider's line.
    NoAssembly {
        /// The slider, 0 or 1.
        slider: usize,
    },
}

impl AnkleReach {
    /// True for [`AnkleReach::Reachable`].
    pub fn is_reachable(&self) -> bool {
        matches!(self, AnkleReach::Reachable { .. })
    }
}

/// Eq 13's passive joints, per rod (index 0: q25, q26, q27; 1: q28, q29,
/// q30), with the current A*.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnklePassiveJoints {
    /// q25, q28 = calf length − x_B*: the sliders measured from the knee
    /// \[m\].
    pub slider_from_knee_m: [f64; 2],
    /// q26, q29 = asin((y_B − y_A*) / (L cos q27)) \[rad\].
    pub rod_lateral_rad: [f64; 2],
    /// q27, q30 = asin((x_B* − x_A*) / L) \[rad\].
    pub rod_axial_rad: [f64; 2],
}

/// One cell of [`ParallelAnkle::scan`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnkleScanPoint {
    /// (q11, q12) \[rad\].
    pub position: [f64; 2],
    /// What the drive does there.
    pub reach: AnkleReach,
}

/// The mechanism solved at one pose.
#[derive(Debug, Clone, Copy)]
struct Solved {
    sliders: [f64; 2],
    jacobian: Matrix2<f64>,
}

/// A validated two-slider ankle.
#[derive(Debug, Clone, PartialEq)]
pub struct ParallelAnkle {
    params: AnkleParams,
    sliders_at_zero: [f64; 2],
}

/// R_y(q11) R_z(q12) and its partial derivatives.
fn rotations(q: [f64; 2]) -> [Matrix3<f64>; 3] {
    let (sy, cy) = q[0].sin_cos();
    let (sz, cz) = q[1].sin_cos();
    let ry = Matrix3::new(cy, 0.0, sy, 0.0, 1.0, 0.0, -sy, 0.0, cy);
    let dry = Matrix3::new(-sy, 0.0, cy, 0.0, 0.0, 0.0, -cy, 0.0, -sy);
    let rz = Matrix3::new(cz, -sz, 0.0, sz, cz, 0.0, 0.0, 0.0, 1.0);
    let drz = Matrix3::new(-sz, -cz, 0.0, cz, -sz, 0.0, 0.0, 0.0, 0.0);
    [ry * rz, dry * rz, ry * drz]
}

impl ParallelAnkle {
    /// Checks the parameters (finite points; L, drum radii and spring
    /// force all > 0; stiffness ≥ 0; a travel with min < max; efficiencies
    /// in (0, 1]) and that the mechanism assembles at q = 0.
    pub fn new(params: AnkleParams) -> Result<ParallelAnkle, DriveError> {
        let foot = params.foot_points_m.iter().flatten().map(|&v| (DriveParam::FootPoints, v));
        let lines = params.slider_lines_m.iter().flatten().map(|&v| (DriveParam::SliderLines, v));
        if let Some((field, value)) = foot.chain(lines).find(|(_, v)| !v.is_finite()) {
            return Err(DriveError::Parameter { field, value, expected: "finite" });
        }
        super::positive(params.rod_length_m, DriveParam::RodLength)?;
        for r in params.drum_radius_m {
            super::positive(r, DriveParam::DrumRadius)?;
        }
        let [lo, hi] = params.slider_travel_m;
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return Err(DriveError::Parameter {
                field: DriveParam::SliderTravel,
                value: hi,
                expected: "finite with min < max",
            });
        }
        let k = params.spring_stiffness_n_per_m;
        if !(k.is_finite() && k >= 0.0) {
            return Err(DriveError::Parameter {
                field: DriveParam::SpringStiffness,
                value: k,
                expected: "finite and ≥ 0",
            });
        }
        super::positive(params.spring_max_force_n, DriveParam::SpringMaxForce)?;
        params.efficiency.validate(DriveParam::Efficiency)?;
        let mut ankle = ParallelAnkle { params, sliders_at_zero: [0.0; 2] };
        ankle.sliders_at_zero = ankle
            .solve([0.0, 0.0], false)
            .map_err(|_| DriveError::Parameter {
                field: DriveParam::RodLength,
                value: params.rod_length_m,
                expected: "long enough for both rods to reach their sliders at q = 0",
            })?
            .sliders;
        Ok(ankle)
    }

    /// FORREST's ankle ([`AnkleParams::default`]).
    pub fn forrest() -> ParallelAnkle {
        ParallelAnkle::new(AnkleParams::default()).expect("FORREST's ankle parameters are valid")
    }

    /// The parameters.
    pub fn params(&self) -> &AnkleParams {
        &self.params
    }

    /// The preset's (pitch, roll) joint states as the paper's (q11, q12):
    /// positions, velocities and efforts times [`PRESET_TO_PAPER_SIGNS`].
    /// The signs are ±1, so the same map takes the paper's back.
    pub fn paper_from_preset(joints: [JointState; 2]) -> [JointState; 2] {
        [0, 1].map(|i| {
            let s = PRESET_TO_PAPER_SIGNS[i];
            JointState {
                position: s * joints[i].position,
                velocity: s * joints[i].velocity,
                effort: s * joints[i].effort,
            }
        })
    }

    /// Eqs 11–12 and, if `with_jacobian`, J.
    fn solve(&self, q: [f64; 2], with_jacobian: bool) -> Result<Solved, DriveError> {
        if !(q[0].is_finite() && q[1].is_finite()) {
            return Err(DriveError::NonFinite { field: "position" });
        }
        let [r, dr11, dr12] = rotations(q);
        let l = self.params.rod_length_m;
        let mut sliders = [0.0; 2];
        let mut jacobian = Matrix2::zeros();
        for i in 0..2 {
            let a0 = Vector3::from(self.params.foot_points_m[i]);
            let a = r * a0;
            let [yb, zb] = self.params.slider_lines_m[i];
            let (dy, dz) = (a.y - yb, a.z - zb);
            let radicand = l * l - dy * dy - dz * dz;
            if radicand < 0.0 {
                return Err(DriveError::NoAssembly { slider: i, position: q });
            }
            let s = radicand.sqrt();
            sliders[i] = a.x + s;
            if with_jacobian {
                if s <= ROD_TOLERANCE * l {
                    let kind = AnkleSingularity::RodPerpendicular { slider: i };
                    return Err(DriveError::AnkleSingular { position: q, kind });
                }
                for (j, dr) in [dr11, dr12].iter().enumerate() {
                    let da = dr * a0;
                    jacobian[(i, j)] = da.x - (dy * da.y + dz * da.z) / s;
                }
            }
        }
        Ok(Solved { sliders, jacobian })
    }

    /// Solved with J, and J checked invertible.
    fn solve_invertible(&self, q: [f64; 2]) -> Result<Solved, DriveError> {
        let solved = self.solve(q, true)?;
        let j = solved.jacobian;
        if j.determinant().abs() <= DET_TOLERANCE * j.norm_squared() {
            return Err(DriveError::AnkleSingular { position: q, kind: AnkleSingularity::Jacobian });
        }
        Ok(solved)
    }

    /// Slider positions (x_B1*, x_B2*) \[m\] at (q11, q12) \[rad\] (eq 12).
    pub fn slider_positions(&self, q: [f64; 2]) -> Result<[f64; 2], DriveError> {
        Ok(self.solve(q, false)?.sliders)
    }

    /// Eq 13's passive joints at (q11, q12), read with the current A*
    /// (module doc). `L cos q27 = √(Δy² + Δz²)`; where that vanishes (the
    /// rod along the slide) q26 is taken as 0.
    pub fn passive_joints(&self, q: [f64; 2]) -> Result<AnklePassiveJoints, DriveError> {
        let sliders = self.slider_positions(q)?;
        let r = rotations(q)[0];
        let l = self.params.rod_length_m;
        let rod = |i: usize| {
            let a = r * Vector3::from(self.params.foot_points_m[i]);
            let [yb, zb] = self.params.slider_lines_m[i];
            let axial = ((sliders[i] - a.x) / l).clamp(-1.0, 1.0).asin();
            let across = (a.y - yb).hypot(a.z - zb);
            let lateral = if across > 0.0 { ((yb - a.y) / across).clamp(-1.0, 1.0).asin() } else { 0.0 };
            (lateral, axial)
        };
        let rods = [rod(0), rod(1)];
        let out = AnklePassiveJoints {
            slider_from_knee_m: sliders.map(|x| self.params.calf_length_m - x),
            rod_lateral_rad: rods.map(|r| r.0),
            rod_axial_rad: rods.map(|r| r.1),
        };
        Ok(out)
    }

    /// J = ∂(x_B1*, x_B2*)/∂(q11, q12) \[m/rad\], rows per slider (module
    /// doc).
    pub fn jacobian(&self, q: [f64; 2]) -> Result<Matrix2<f64>, DriveError> {
        Ok(self.solve(q, true)?.jacobian)
    }

    /// G = ∂(motor angles)/∂(q11, q12) = diag(2/r_i) J \[rad/rad\].
    pub fn motor_jacobian(&self, q: [f64; 2]) -> Result<Matrix2<f64>, DriveError> {
        let mut g = self.jacobian(q)?;
        for i in 0..2 {
            let scale = MOVING_PULLEY_RATIO / self.params.drum_radius_m[i];
            g.row_mut(i).scale_mut(scale);
        }
        Ok(g)
    }

    /// Whether the drive reaches (q11, q12): assembled, non-singular and
    /// both sliders within their travel. Errors only for a non-finite `q`.
    pub fn reach(&self, q: [f64; 2]) -> Result<AnkleReach, DriveError> {
        match self.solve(q, true) {
            Ok(solved) => {
                let j = solved.jacobian;
                let det = j.determinant();
                if det.abs() <= DET_TOLERANCE * j.norm_squared() {
                    return Ok(AnkleReach::Singular { kind: AnkleSingularity::Jacobian });
                }
                let [lo, hi] = self.params.slider_travel_m;
                let inside = solved.sliders.iter().all(|x| (lo..=hi).contains(x));
                let (sliders_m, det_jacobian) = (solved.sliders, det);
                Ok(if inside {
                    AnkleReach::Reachable { sliders_m, det_jacobian }
                } else {
                    AnkleReach::OutsideTravel { sliders_m, det_jacobian }
                })
            }
            Err(DriveError::NoAssembly { slider, .. }) => Ok(AnkleReach::NoAssembly { slider }),
            Err(DriveError::AnkleSingular { kind, .. }) => Ok(AnkleReach::Singular { kind }),
            Err(e) => Err(e),
        }
    }

    /// [`ParallelAnkle::reach`] on a grid: `samples[0]` values of q11 from
    /// `q11[0]` to `q11[1]` (outer) by `samples[1]` values of q12 (inner),
    /// each count ≥ 2 and at most 1000 (for the page's map of the range).
    pub fn scan(&self, q11: [f64; 2], q12: [f64; 2], samples: [usize; 2]) -> Result<Vec<AnkleScanPoint>, DriveError> {
        for n in samples {
            if !(2..=1000).contains(&n) {
                return Err(DriveError::Parameter {
                    field: DriveParam::Samples,
                    value: n as f64,
                    expected: "2 to 1000 per axis",
                });
            }
        }
        for v in q11.iter().chain(&q12) {
            if !v.is_finite() {
                return Err(DriveError::NonFinite { field: "scan range" });
            }
        }
        let at = |range: [f64; 2], n: usize, k: usize| {
            if k + 1 == n { range[1] } else { range[0] + (range[1] - range[0]) * k as f64 / (n - 1) as f64 }
        };
        let mut out = Vec::with_capacity(samples[0] * samples[1]);
        for i in 0..samples[0] {
            for k in 0..samples[1] {
                let position = [at(q11, samples[0], i), at(q12, samples[1], k)];
                out.push(AnkleScanPoint { position, reach: self.reach(position)? });
            }
        }
        Ok(out)
    }

    /// Ideal slider forces `f = J⁻ᵀ τ` \[N\] for joint torques (τ11, τ12)
    /// \[N·m\] at `q`.
    pub fn slider_forces(&self, q: [f64; 2], torque_nm: [f64; 2]) -> Result<[f64; 2], DriveError> {
        if !(torque_nm[0].is_finite() && torque_nm[1].is_finite()) {
            return Err(DriveError::NonFinite { field: "torque" });
        }
        let j = self.solve_invertible(q)?.jacobian;
        let f = solve2(&j.transpose(), Vector2::from(torque_nm), q)?;
        Ok([super::finite(f.x, "slider force")?, super::finite(f.y, "slider force")?])
    }

    /// Joint torques `τ = Jᵀ f` \[N·m\] for slider forces `force_n` \[N\] at `q`.
    pub fn joint_torques(&self, q: [f64; 2], force_n: [f64; 2]) -> Result<[f64; 2], DriveError> {
        if !(force_n[0].is_finite() && force_n[1].is_finite()) {
            return Err(DriveError::NonFinite { field: "force" });
        }
        let t = self.solve(q, true)?.jacobian.transpose() * Vector2::from(force_n);
        Ok([super::finite(t.x, "joint torque")?, super::finite(t.y, "joint torque")?])
    }

    /// Joints → motors. Per motor i: `ẋ = J q̇`, ideal slider force
    /// `f = J⁻ᵀ τ`, `ω_i = 2 ẋ_i / r_i`, `τ_i = f_i r_i / 2` divided by η_f
    /// when the slider's power `f_i ẋ_i` ≥ 0 (motoring), times η_b when it
    /// is negative. Positions: motor angles `2 (x_i − x_i(0)) / r_i`.
    /// Flags: travel when a slider leaves its travel, force when a cable
    /// tension `|f_i| / 2` exceeds the spring's maximum.
    pub fn to_actuator(&self, joints: [JointState; 2]) -> Result<[ActuatorState; 2], DriveError> {
        for j in &joints {
            super::check_joint(j)?;
        }
        let q = [joints[0].position, joints[1].position];
        let solved = self.solve_invertible(q)?;
        let j = solved.jacobian;
        let xdot = j * Vector2::new(joints[0].velocity, joints[1].velocity);
        let f = solve2(&j.transpose(), Vector2::new(joints[0].effort, joints[1].effort), q)?;
        let [lo, hi] = self.params.slider_travel_m;
        let mut out = [ActuatorState::default(); 2];
        for i in 0..2 {
            let r = self.params.drum_radius_m[i];
            let (effort, flow) = self.params.efficiency.actuator_effort(f[i] * r / MOVING_PULLEY_RATIO, f[i] * xdot[i]);
            let x = solved.sliders[i];
            out[i] = ActuatorState {
                position: MOVING_PULLEY_RATIO * (x - self.sliders_at_zero[i]) / r,
                velocity: super::finite(MOVING_PULLEY_RATIO * xdot[i] / r, "motor velocity")?,
                effort: super::finite(effort, "motor torque")?,
                flow,
                limits: LimitFlags {
                    travel: !(lo..=hi).contains(&x),
                    force: f[i].abs() / MOVING_PULLEY_RATIO > self.params.spring_max_force_n,
                },
            };
        }
        Ok(out)
    }

    /// Motors → joints at (q11, q12) = `position`: the inverse of
    /// [`ParallelAnkle::to_actuator`], `q̇ = J⁻¹ (r ω / 2)`,
    /// `τ = Jᵀ (2 τ_m / r)` with each motor's efficiency by the sign of its
    /// power.
    pub fn to_joint(&self, position: [f64; 2], motors: [ActuatorLoad; 2]) -> Result<[JointState; 2], DriveError> {
        for (p, m) in position.iter().zip(&motors) {
            super::check_load(*p, m)?;
        }
        let j = self.solve_invertible(position)?.jacobian;
        let mut xdot = Vector2::zeros();
        let mut f = Vector2::zeros();
        for i in 0..2 {
            let r = self.params.drum_radius_m[i];
            xdot[i] = r * motors[i].velocity / MOVING_PULLEY_RATIO;
            let ideal = MOVING_PULLEY_RATIO * motors[i].effort / r;
            f[i] = self.params.efficiency.joint_effort(ideal, motors[i].effort * motors[i].velocity).0;
        }
        let qdot = solve2(&j, xdot, position)?;
        let tau = j.transpose() * f;
        let mut out = [JointState::default(); 2];
        for i in 0..2 {
            out[i] = JointState {
                position: position[i],
                velocity: super::finite(qdot[i], "joint velocity")?,
                effort: super::finite(tau[i], "joint torque")?,
            };
        }
        Ok(out)
    }

    /// The joint stiffness with both motors locked, `K = Jᵀ (4 k_s I) J`
    /// \[N·m/rad\] (eq 17; K₁₁ is the paper's k11).
    pub fn stiffness(&self, q: [f64; 2]) -> Result<Matrix2<f64>, DriveError> {
        let j = self.jacobian(q)?;
        Ok(j.transpose() * j * self.params.slider_stiffness_n_per_m())
    }

    /// The rotors' inertias `rotor_inertia` \[kg·m²\] seen at the joints:
    /// `Gᵀ diag(J_m) G` \[kg·m²\].
    pub fn reflected_inertia(&self, q: [f64; 2], rotor_inertia: [f64; 2]) -> Result<Matrix2<f64>, DriveError> {
        for value in rotor_inertia {
            super::check_inertia(value)?;
        }
        let g = self.motor_jacobian(q)?;
        Ok(g.transpose() * Matrix2::from_diagonal(&Vector2::from(rotor_inertia)) * g)
    }

    /// Zhu & Thomas 2023's Figs. 10–11 at one pose: the joint torques with both
    /// motors at peak torque, motoring, in the same and in opposite
    /// directions, and the joint speeds with both at peak speed.
    pub fn capability(&self, q: [f64; 2], motor: AnkleMotorLimits) -> Result<AnkleCapability, DriveError> {
        for v in motor.torque_nm.iter().chain(&motor.speed_rad_s) {
            super::positive(*v, DriveParam::MotorLimits)?;
        }
        let j = self.solve_invertible(q)?.jacobian;
        let r = self.params.drum_radius_m;
        let eta = self.params.efficiency.forward;
        let f = [0, 1].map(|i| MOVING_PULLEY_RATIO * motor.torque_nm[i] * eta / r[i]);
        let v = [0, 1].map(|i| r[i] * motor.speed_rad_s[i] / MOVING_PULLEY_RATIO);
        let torque = |s: f64| j.transpose() * Vector2::new(f[0], s * f[1]);
        let speed = |s: f64| solve2(&j, Vector2::new(v[0], s * v[1]), q);
        let (ts, to, vs, vo) = (torque(1.0), torque(-1.0), speed(1.0)?, speed(-1.0)?);
        Ok(AnkleCapability {
            torque_same_nm: [ts.x, ts.y],
            torque_opposite_nm: [to.x, to.y],
            velocity_same_rad_s: [vs.x, vs.y],
            velocity_opposite_rad_s: [vo.x, vo.y],
        })
    }
}

/// Solves the 2×2 system `m x = b` (m checked invertible by the caller).
fn solve2(m: &Matrix2<f64>, b: Vector2<f64>, q: [f64; 2]) -> Result<Vector2<f64>, DriveError> {
    m.lu()
        .solve(&b)
        .filter(|x| x.iter().all(|v| v.is_finite()))
        .ok_or(DriveError::AnkleSingular { position: q, kind: AnkleSingularity::Jacobian })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actuation::PowerFlow;
    use std::f64::consts::PI;

    /// Eq 12 at q = 0 by hand: Δy = 0, Δz = −0.06 + 0.0345 = −0.0255 m,
    /// s = √(0.185² − 0.0255²) = 0.1832341 m, x_B = −0.015 + s = 0.1682341 m.
    /// J by hand: ∂A/∂q11 = (z_A, 0, −x_A) = (−0.06, 0, 0.015), so
    /// J_i1 = −0.06 − (−0.0255·0.015)/0.1832341 = −0.0579125;
    /// ∂A/∂q12 = (−y_A, x_A, 0) with Δy = 0: J_12 = −0.04, J_22 = +0.04.
    #[test]
    fn zero_pose_by_hand() {
        let ankle = ParallelAnkle::forrest();
        let s = (0.185f64.powi(2) - 0.0255f64.powi(2)).sqrt();
        let x = ankle.slider_positions([0.0, 0.0]).unwrap();
        assert!((x[0] - (s - 0.015)).abs() < 1e-15 && (x[1] - x[0]).abs() < 1e-15 && (x[0] - 0.1682341).abs() < 1e-7);
        let j = ankle.jacobian([0.0, 0.0]).unwrap();
        let j11 = -0.06 + 0.0255 * 0.015 / s;
        assert!((j[(0, 0)] - j11).abs() < 1e-15 && (j[(1, 0)] - j11).abs() < 1e-15 && (j11 + 0.0579125).abs() < 1e-7);
        assert!((j[(0, 1)] + 0.04).abs() < 1e-15 && (j[(1, 1)] - 0.04).abs() < 1e-15);
    }

    /// The analytic J against central differences of eq 12 (step 1e-5 rad:
    /// truncation ~1e-12, round-off ~1e-11), within 1e-7, over a grid that
    /// spans the preset's ankle range and beyond.
    #[test]
    fn jacobian_matches_finite_differences() {
        let ankle = ParallelAnkle::forrest();
        let eps = 1e-5;
        let mut worst: f64 = 0.0;
        for a in -6..=6 {
            for b in -6..=6 {
                let q = [0.2 * a as f64, 0.15 * b as f64];
                let j = ankle.jacobian(q).unwrap();
                for k in 0..2 {
                    let mut qp = q;
                    let mut qm = q;
                    qp[k] += eps;
                    qm[k] -= eps;
                    let (xp, xm) = (ankle.slider_positions(qp).unwrap(), ankle.slider_positions(qm).unwrap());
                    for i in 0..2 {
                        worst = worst.max((j[(i, k)] - (xp[i] - xm[i]) / (2.0 * eps)).abs());
                    }
                }
            }
        }
        assert!(worst <= 1e-7, "worst |J − FD| = {worst:e}");
    }

    /// Power balance, lossless: for any joint motion and load, the motors'
    /// power equals the joint power (f·ẋ = τ·q̇), and the inverse map
    /// returns the joints. With η_f = 0.9, η_b = 0.8 each motor's power is
    /// its slider's ideal power / 0.9 or × 0.8 by its own sign.
    #[test]
    fn power_consistency_and_round_trip() {
        let ideal = ParallelAnkle::forrest();
        let lossy = ParallelAnkle::new(AnkleParams {
            efficiency: Efficiency { forward: 0.9, backward: 0.8 },
            ..AnkleParams::default()
        })
        .unwrap();
        let cases = [
            ([0.3, -0.2], [1.0, 2.0], [40.0, -15.0]),
            ([-0.6, 0.35], [-2.0, 0.5], [-80.0, 30.0]),
            ([0.0, 0.0], [0.0, 3.0], [10.0, 10.0]),
        ];
        for (q, v, t) in cases {
            let joints = [0, 1].map(|i| JointState { position: q[i], velocity: v[i], effort: t[i] });
            let joint_power = joints[0].power() + joints[1].power();
            let m = ideal.to_actuator(joints).unwrap();
            assert!((m[0].power() + m[1].power() - joint_power).abs() < 1e-9, "{q:?}");
            // f·ẋ per slider from the public maps.
            let f = ideal.slider_forces(q, t).unwrap();
            let xdot = ideal.jacobian(q).unwrap() * Vector2::from(v);
            assert!((f[0] * xdot[0] + f[1] * xdot[1] - joint_power).abs() < 1e-9);
            let back = ideal.to_joint(q, [m[0].load(), m[1].load()]).unwrap();
            for i in 0..2 {
                assert!((back[i].effort - t[i]).abs() < 1e-9 && (back[i].velocity - v[i]).abs() < 1e-12);
            }
            let ml = lossy.to_actuator(joints).unwrap();
            for i in 0..2 {
                let p = f[i] * xdot[i];
                let (expected, flow) =
                    if p >= 0.0 { (p / 0.9, PowerFlow::Motoring) } else { (p * 0.8, PowerFlow::BackDriven) };
                assert!((ml[i].power() - expected).abs() < 1e-9 && ml[i].flow == flow, "{q:?} motor {i}");
            }
            let back = lossy.to_joint(q, [ml[0].load(), ml[1].load()]).unwrap();
            assert!((back[0].effort - t[0]).abs() < 1e-9 && (back[1].effort - t[1]).abs() < 1e-9);
        }
    }

    /// Eqs 15–16 as printed are not power-consistent: with the motors at
    /// ω (rad/s, i.e. n = ω/2π rev/s), eq 15's J⁻¹(2π r n) = J⁻¹(r ω) is
    /// twice the joint speed the moving pulley allows, J⁻¹(r ω/2), so eq 16's
    /// torques times eq 15's speeds give twice the motor power.
    #[test]
    fn eq15_as_printed_doubles_the_power() {
        let ankle = ParallelAnkle::forrest();
        let q = [0.2, -0.1];
        let motors = [ActuatorLoad { velocity: 30.0, effort: 2.0 }, ActuatorLoad { velocity: -10.0, effort: 1.5 }];
        let j = ankle.jacobian(q).unwrap();
        let r = DEFAULT_DRUM_RADIUS_M;
        let printed = j.lu().solve(&Vector2::new(r * 30.0, r * -10.0)).unwrap();
        let ours = ankle.to_joint(q, motors).unwrap();
        assert!(
            (printed.x - 2.0 * ours[0].velocity).abs() < 1e-12 && (printed.y - 2.0 * ours[1].velocity).abs() < 1e-12
        );
        let motor_power = 30.0 * 2.0 + -10.0 * 1.5;
        let tau = [ours[0].effort, ours[1].effort];
        assert!((tau[0] * ours[0].velocity + tau[1] * ours[1].velocity - motor_power).abs() < 1e-9);
        assert!((tau[0] * printed.x + tau[1] * printed.y - 2.0 * motor_power).abs() < 1e-9);
    }

    /// Table 2 read as peaks over the pitch range (q12 = 0, q11 in
    /// ±0.8 rad): 1700 N per slider gives max |τ11| (motors the same way)
    /// ≈ 212 N·m and max |τ12| (opposite ways) ≈ 138 N·m, within 1 %; at
    /// q = 0, 0.21 m/s gives |q̇11| = 0.21/0.0579 = 3.63 rad/s (34.6 rpm vs
    /// 35) and |q̇12| = 0.21/0.04 = 5.25 rad/s (50.1 rpm vs 47). 850 N of
    /// cable tension exceeds the 760 N spring: the force flag is set.
    #[test]
    fn table_2_regression_implied_slider_force() {
        let ankle =
            ParallelAnkle::new(AnkleParams { slider_travel_m: [0.0, 0.405], ..AnkleParams::default() }).unwrap();
        let motor = AnkleMotorLimits::forrest_table2(ankle.params());
        assert!((motor.torque_nm[0] - 8.5).abs() < 1e-12 && (motor.speed_rad_s[0] - 42.0).abs() < 1e-12);
        let (mut same, mut opposite): (f64, f64) = (0.0, 0.0);
        for k in 0..=1600 {
            let c = ankle.capability([-0.8 + 1.6 * k as f64 / 1600.0, 0.0], motor).unwrap();
            same = same.max(c.torque_same_nm[0].abs());
            opposite = opposite.max(c.torque_opposite_nm[1].abs());
            assert!(c.torque_same_nm[1].abs() < 1e-9 && c.torque_opposite_nm[0].abs() < 1e-9, "symmetry");
        }
        assert!((same / 212.0 - 1.0).abs() < 0.01 && (opposite / 138.0 - 1.0).abs() < 0.01, "{same} {opposite}");
        let c = ankle.capability([0.0, 0.0], motor).unwrap();
        let rpm = |w: f64| w.abs() * 30.0 / PI;
        assert!(
            (rpm(c.velocity_same_rad_s[0]) - 34.63).abs() < 0.01
                && (rpm(c.velocity_opposite_rad_s[1]) - 50.13).abs() < 0.01
        );
        let joints = [JointState { position: -0.4, velocity: 0.0, effort: -212.0 }, JointState::default()];
        let m = ankle.to_actuator(joints).unwrap();
        assert!(m[0].limits.force && m[1].limits.force);
    }

    /// Motor → slider by hand: 8.5 N·m on a 10 mm drum is 850 N of cable,
    /// 1700 N on the slider; 42 rad/s is 0.42 m/s of cable, 0.21 m/s of
    /// slider. At q = 0, both motors at +1 rad/s move both sliders up by
    /// 0.005 m/s: q̇ = J⁻¹(0.005, 0.005) = (0.005/J11, 0) = (−0.0863, 0).
    #[test]
    fn pulley_and_drum_by_hand() {
        let ankle = ParallelAnkle::forrest();
        let j = ankle
            .to_joint(
                [0.0, 0.0],
                [ActuatorLoad { velocity: 1.0, effort: 8.5 }, ActuatorLoad { velocity: 1.0, effort: 8.5 }],
            )
            .unwrap();
        let j11 = ankle.jacobian([0.0, 0.0]).unwrap()[(0, 0)];
        assert!((j[0].velocity - 0.005 / j11).abs() < 1e-12 && j[1].velocity.abs() < 1e-12);
        assert!((j[0].effort - 2.0 * 1700.0 * j11).abs() < 1e-9 && j[1].effort.abs() < 1e-9);
        let m = AnkleMotorLimits::from_slider(1700.0, 0.21, [0.01, 0.02]);
        assert_eq!((m.torque_nm, m.speed_rad_s), ([8.5, 17.0], [42.0, 21.0]));
    }

    /// Eq 17 at q = 0 by hand, k_slider = 4·64 N/mm = 256 kN/m:
    /// K11 = 256000·2·0.0579125² = 1717.2 N·m/rad, K22 = 256000·2·0.04²
    /// = 819.2 N·m/rad, K12 = 0 (the rows' cross terms cancel). A 1e-4 kg·m²
    /// rotor on a 10 mm drum (G = 200 J): 1e-4·200²·2·0.0579125² = 0.026831.
    #[test]
    fn stiffness_and_reflected_inertia_by_hand() {
        let ankle = ParallelAnkle::forrest();
        let k = ankle.stiffness([0.0, 0.0]).unwrap();
        let j11 = 0.0579125f64;
        assert!((k[(0, 0)] - 256000.0 * 2.0 * j11 * j11).abs() < 1e-2 && (k[(0, 0)] - 1717.2).abs() < 0.1);
        assert!((k[(1, 1)] - 819.2).abs() < 1e-9 && k[(0, 1)].abs() < 1e-9);
        let m = ankle.reflected_inertia([0.0, 0.0], [1e-4, 1e-4]).unwrap();
        assert!((m[(0, 0)] - 1e-4 * 200.0f64.powi(2) * 2.0 * j11 * j11).abs() < 1e-6);
        assert!((m[(1, 1)] - 1e-4 * 40000.0 * 2.0 * 0.0016).abs() < 1e-12 && m[(0, 1)].abs() < 1e-12);
    }

    /// The reachable range. Every slider position the preset's ankle
    /// limits need (pitch ±0.8, roll ±0.4 rad, mapped to q11 = −pitch,
    /// q12 = −roll) is within the default travel (0.1207…0.2292 m). Along
    /// q11 (q12 = 0) the travel ends the range at x = 0.23 m (q11 ≈ −1.06)
    /// and x = 0.12 m (q11 ≈ +1.32). The nearest det J = 0 to the zero pose
    /// is 1.47 rad away (1.4–1.7 on this 0.05 rad grid); along q12 det J
    /// changes sign between 1.6 and 1.7 rad. A short rod fails to assemble.
    #[test]
    fn reachable_range_and_singularities() {
        let ankle = ParallelAnkle::forrest();
        let preset = ankle.scan([-0.8, 0.8], [-0.4, 0.4], [33, 17]).unwrap();
        assert!(preset.iter().all(|p| p.reach.is_reachable()));
        let (lo, hi) = preset.iter().fold((f64::MAX, f64::MIN), |(lo, hi), p| match p.reach {
            AnkleReach::Reachable { sliders_m: [a, b], .. } => (lo.min(a).min(b), hi.max(a).max(b)),
            _ => (lo, hi),
        });
        assert!((lo - 0.1207).abs() < 1e-4 && (hi - 0.2292).abs() < 1e-4, "{lo} {hi}");

        // Along q11: bisect the travel's ends.
        let edge = |mut inside: f64, mut outside: f64| {
            for _ in 0..60 {
                let mid = 0.5 * (inside + outside);
                if ankle.reach([mid, 0.0]).unwrap().is_reachable() { inside = mid } else { outside = mid }
            }
            inside
        };
        let (low, high) = (edge(0.0, -1.4), edge(0.0, 1.45));
        assert!(
            (ankle.slider_positions([low, 0.0]).unwrap()[0] - 0.23).abs() < 1e-9 && (low + 1.06).abs() < 0.01,
            "{low}"
        );
        assert!(
            (ankle.slider_positions([high, 0.0]).unwrap()[0] - 0.12).abs() < 1e-9 && (high - 1.32).abs() < 0.01,
            "{high}"
        );

        // det J changes sign on the scan; its nearest sign change.
        let wide = ParallelAnkle::new(AnkleParams { slider_travel_m: [-1.0, 1.0], ..AnkleParams::default() }).unwrap();
        let scan = wide.scan([-1.8, 1.8], [-1.8, 1.8], [73, 73]).unwrap();
        let nearest = scan
            .iter()
            .filter(|p| match p.reach {
                AnkleReach::Reachable { det_jacobian, .. } => det_jacobian >= 0.0,
                AnkleReach::Singular { .. } => true,
                _ => false,
            })
            .map(|p| p.position[0].hypot(p.position[1]))
            .fold(f64::MAX, f64::min);
        assert!((1.4..1.7).contains(&nearest), "{nearest}");
        assert!(scan.iter().all(|p| !matches!(p.reach, AnkleReach::NoAssembly { .. })), "eq 12's root is real");
        let det = |q12: f64| wide.jacobian([0.0, q12]).unwrap().determinant();
        assert!(det(1.6) < 0.0 && det(1.7) > 0.0 && det(-1.6) < 0.0 && det(-1.7) > 0.0);

        let short = ParallelAnkle::new(AnkleParams { rod_length_m: 0.02, ..AnkleParams::default() });
        assert!(short.is_err());
        let shortish = ParallelAnkle::new(AnkleParams {
            rod_length_m: 0.027,
            slider_travel_m: [-1.0, 1.0],
            ..AnkleParams::default()
        })
        .unwrap();
        assert_eq!(shortish.reach([0.0, 0.6]).unwrap(), AnkleReach::NoAssembly { slider: 0 });
        assert!(matches!(shortish.slider_positions([0.0, 0.6]), Err(DriveError::NoAssembly { slider: 0, .. })));
    }

    /// Eq 13 at q = 0 by hand: q25 = 0.405 − 0.1682341 = 0.2367659 m,
    /// q27 = asin(0.1832341/0.185) = 1.43252 rad (the rods 82° from the
    /// calf's y–z plane), q26 = 0 (Δy = 0). At q12 = 0.3 rad,
    /// y_A1* = −0.015 sin 0.3 + 0.04 cos 0.3 = 0.033781 m, and the rod's
    /// angles recompose it: L cos q27 sin q26 = y_B1 − y_A1* and
    /// (L cos q27)² + (x_B1* − x_A1*)² = L².
    #[test]
    fn passive_joints_by_hand() {
        let ankle = ParallelAnkle::forrest();
        let p = ankle.passive_joints([0.0, 0.0]).unwrap();
        let s = (0.185f64.powi(2) - 0.0255f64.powi(2)).sqrt();
        assert!((p.slider_from_knee_m[0] - (0.405 + 0.015 - s)).abs() < 1e-15);
        assert!((p.rod_axial_rad[1] - (s / 0.185).asin()).abs() < 1e-14 && (p.rod_axial_rad[0] - 1.43252).abs() < 1e-5);
        assert_eq!(p.rod_lateral_rad, [0.0, 0.0]);
        let t = ankle.passive_joints([0.0, 0.3]).unwrap();
        let (ya, xa) = (-0.015 * 0.3f64.sin() + 0.04 * 0.3f64.cos(), -0.015 * 0.3f64.cos() - 0.04 * 0.3f64.sin());
        assert!((ya - 0.033781).abs() < 1e-6);
        let across = 0.185 * t.rod_axial_rad[0].cos();
        assert!((across * t.rod_lateral_rad[0].sin() - (0.04 - ya)).abs() < 1e-14);
        let x = ankle.slider_positions([0.0, 0.3]).unwrap();
        assert!((across.powi(2) + (x[0] - xa).powi(2) - 0.185f64.powi(2)).abs() < 1e-14);
    }

    /// The preset's (pitch, roll) map to (−q11, −q12): positions, speeds
    /// and torques all flip, so the power is unchanged.
    #[test]
    fn preset_signs() {
        let preset = [
            JointState { position: 0.3, velocity: -1.0, effort: 20.0 },
            JointState { position: -0.1, velocity: 0.5, effort: -4.0 },
        ];
        let paper = ParallelAnkle::paper_from_preset(preset);
        assert_eq!(paper[0], JointState { position: -0.3, velocity: 1.0, effort: -20.0 });
        assert_eq!(paper[1].power(), preset[1].power());
        assert_eq!(ParallelAnkle::paper_from_preset(paper), preset);
    }

    /// Bad parameters and inputs are errors.
    #[test]
    fn rejects_bad_input() {
        let bad = |p: AnkleParams| ParallelAnkle::new(p).is_err();
        assert!(bad(AnkleParams { drum_radius_m: [0.01, 0.0], ..AnkleParams::default() }));
        assert!(bad(AnkleParams { slider_travel_m: [0.2, 0.1], ..AnkleParams::default() }));
        assert!(bad(AnkleParams {
            foot_points_m: [[f64::NAN, 0.0, 0.0], FORREST_FOOT_POINTS_M[1]],
            ..AnkleParams::default()
        }));
        let ankle = ParallelAnkle::forrest();
        assert_eq!(ankle.jacobian([f64::NAN, 0.0]), Err(DriveError::NonFinite { field: "position" }));
        assert!(ankle.reach([f64::INFINITY, 0.0]).is_err());
        assert!(ankle.scan([0.0, 1.0], [0.0, 1.0], [1, 5]).is_err());
    }
}
