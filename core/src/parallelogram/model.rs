//! The parallelogram biped's parameters (Virgala et al. 2022 §5, Fig. 4), their
//! validation, and a preset.
//!
//! # Parameters
//!
//! ```text
//! n, h      the ankle pivot (point 1) sits at (h, n) from its sole centre    (eq 2)
//! l         rocker-lever length, ankle pivot to top pivot                    (eqs 4, 9)
//! ch_x, ch_y   foot CoG       = ankle pivot  + (−ch_x, −ch_y)               (eqs 12, 19)
//! u_x,  u_y    upper part U   = top pivot    + (−u_x,  −u_y)                (eqs 14, 17)
//! z_x,  z_y    base Z         = point Z      + (−z_x,  −z_y)                (eq 15)
//! h_x,  h_y    part H         = point Z      + (−h_x,  +h_y)                (eq 16: H is above Z)
//! levers N     CoG halfway along the lever                                   (eqs 13, 18)
//! ```
//!
//! The offsets keep the paper's signs: a positive constant puts the CoG
//! behind (−x) and below (−y, except H: above) its reference point, as
//! the paper's Fig. 4 draws them. Both legs are identical and not
//! mirrored (the paper uses one set of constants for both), so one angle
//! range serves α and β and one stroke serves v_L and v_P.
//!
//! The model is validated once ([`ParallelogramModel::new`]) and then
//! never changes; it caches the mass sums of eqs 51–54 and 63–70
//! ([`MassSums`]) so that per-sample solves only do arithmetic.
//!
//! # The preset ([`ParallelogramParams::preset`])
//!
//! The paper gives no dimension and no CoG offset, and the masses only of
//! the bought parts (§7: Firgelli L12 56 g, HS-645MG 55 g, HS-82MG 19 g,
//! two Li-Pol 1600 mAh/11.1 V batteries of 159 g; "polycarbonate" for the
//! made parts, steel rocker levers). Every other number below is ours,
//! chosen for a robot built from those parts, and said why:
//!
//! | part | mass | what is in it |
//! | --- | --- | --- |
//! | CH (each foot) | 0.114 kg | HS-645MG ankle servo 55 g + HS-82MG pad servo 19 g (both "in the foot", §4, Fig. 2) + 40 g of polycarbonate (ρ = 1.20 g/cm³: a 120 × 50 × 3 mm sole, 18 cm³, plus servo brackets and the rotating pad, ~15 cm³) |
//! | N (each leg) | 0.052 kg | the parallelogram's two steel rocker levers (§7): 10 × 3 mm flat bar, 110 mm long, 7.85 g/cm³ → 25.9 g each |
//! | U (each leg) | 0.076 kg | the L12 (56 g) and the parallelogram's upper link, 20 g of polycarbonate |
//! | Z (base) | 0.378 kg | both batteries (2 × 159 g) and a 60 g polycarbonate base with the linear guides (a 120 × 80 × 4 mm plate, 38 cm³, and ~12 cm³ of guides) |
//! | H | 0.040 kg | the part the paper draws on the base (unnamed): here the control electronics (a controller and a servo driver with wiring, assumed) |
//!
//! Total 0.902 kg. **Where the batteries are** is a reading: §7 says only
//! that they are "located in the lowest position to lower the robot's
//! center of gravity". In the feet (the lowest parts) each foot would
//! weigh 273 g and eq 54 would move the base back by
//! (m_NP/2 + m_CHP)/B = 0.299/0.304 = 0.98 of any forward move of the
//! swing foot; §7
//! calls the base's backward move during the step (Fig. 16) "slight".
//! Under the base the ratio is 0.14/0.622 = 0.23: "slight". So they hang
//! under the base plate, in Z, whose CoG is therefore below point Z.
//!
//! | constant | value | why |
//! | --- | --- | --- |
//! | l | 0.100 m | a lever a hobby servo can carry: the static ankle torque stays a fraction of the HS-645MG's 0.94 N·m at 6 V |
//! | n | 0.040 m | the HS-645MG lies on its side in the foot (19.8 mm thick) above the sole, pad and pad servo |
//! | h | 0.010 m | the HS-645MG's spline is off its 40.6 mm case's centre; the case is centred on the sole |
//! | ch_x, ch_y | 0.010, 0.020 m | the foot's mass is centred on the sole (so ch_x = h) and 20 mm above it |
//! | u_x, u_y | 0, −0.045 m | the L12 (52 mm + stroke long closed) stands on the upper link with its rod down to the base (it cannot hang below: it would reach the ground); its mass puts U's CoG 45 mm *above* point 3 — a negative u_y in the paper's sign |
//! | z_x, z_y | 0, 0.013 m | batteries (about 22 mm thick) under a 4 mm base plate, centred on the axle: CoG 13 mm below Z |
//! | h_x, h_y | 0, 0.015 m | the electronics on standoffs above the base, centred on the axle |
//! | stroke | \[0, 0.100\] m | v is the L12's extension ("extrusions", §5) and the L12 with the paper's 56 g is the 100 mm stroke (the catalogue's `actuonix_l12_100_50`, [`L12_STROKE_M`]) |
//! | angle | \[−π/3, π/3\] | the HS-645MG turns about 180° (the catalogue's Phidgets table); the rockers meeting the foot or the base stop a real build sooner — ±60° is assumed |
//! | sole | 0.120 m | long enough for the servos and a 120 mm sole plate |
//!
//! [`PRESET_BASE_HEIGHT_M`] is a standing height for it: with both legs
//! vertical both actuators are at mid-stroke, 50 mm, with 50 mm left to
//! lift a foot and 50 mm for the legs to tilt (a tilted leg is shorter
//! vertically by l(1 − cos β): 29 mm at 45°).

use super::error::{ModelField, ParallelogramError, ParameterProblem};
use crate::actuation::linear_link::L12_STROKE_M;
use std::f64::consts::{FRAC_PI_2, FRAC_PI_3};

/// Mass of a Firgelli L12 linear actuator \[kg\] (Virgala et al. 2022 §7).
pub const L12_MASS_KG: f64 = 0.056;
/// Mass of a Hitec HS-645MG servo \[kg\] (Virgala et al. 2022 §7).
pub const HS645MG_MASS_KG: f64 = 0.055;
/// Mass of a Hitec HS-82MG servo \[kg\] (Virgala et al. 2022 §7).
pub const HS82MG_MASS_KG: f64 = 0.019;
/// Mass of one Li-Pol 1600 mAh / 11.1 V battery \[kg\]; the robot has two
/// (Virgala et al. 2022 §7).
pub const BATTERY_MASS_KG: f64 = 0.159;
/// A standing base height for the preset \[m\]: v_L = v_P = n + l − v_Z =
/// 50 mm, mid-stroke, with both legs vertical.
pub const PRESET_BASE_HEIGHT_M: f64 = 0.090;

/// The dimensional constants (Fig. 4) \[m\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dimensions {
    /// n: height of the ankle pivot (point 1) above its sole centre, ≥ 0.
    pub n: f64,
    /// h: the ankle pivot's offset along x from its sole centre (any sign).
    pub h: f64,
    /// l: rocker-lever length, > 0.
    pub l: f64,
}

/// The CoG offsets of the parts from their reference points, in the
/// paper's signs (module doc) \[m\]; any finite values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CogOffsets {
    /// ch_x: a foot's CoG is ch_x behind its ankle pivot.
    pub ch_x: f64,
    /// ch_y: a foot's CoG is ch_y below its ankle pivot.
    pub ch_y: f64,
    /// u_x: U's CoG is u_x behind its top pivot.
    pub u_x: f64,
    /// u_y: U's CoG is u_y below its top pivot.
    pub u_y: f64,
    /// z_x: the base's CoG is z_x behind point Z.
    pub z_x: f64,
    /// z_y: the base's CoG is z_y below point Z.
    pub z_y: f64,
    /// h_x: H's CoG is h_x behind point Z.
    pub h_x: f64,
    /// h_y: H's CoG is h_y *above* point Z.
    pub h_y: f64,
}

/// The masses of the eight parts \[kg\], each ≥ 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Masses {
    /// m_CHL: the left foot (with its ankle and pad servos).
    pub ch_l: f64,
    /// m_NL: the left rocker levers.
    pub n_l: f64,
    /// m_UL: the left upper part (top of the parallelogram, at point 3).
    pub u_l: f64,
    /// m_Z: the base.
    pub z: f64,
    /// m_H: the part on the base at (−h_x, +h_y) from Z.
    pub h: f64,
    /// m_UP: the right upper part (at point 4).
    pub u_p: f64,
    /// m_NP: the right rocker levers.
    pub n_p: f64,
    /// m_CHP: the right foot.
    pub ch_p: f64,
}

impl Masses {
    /// In [`super::Part::ALL`] order: CH_L, N_L, U_L, Z, H, U_P, N_P, CH_P.
    pub fn to_array(&self) -> [f64; 8] {
        [self.ch_l, self.n_l, self.u_l, self.z, self.h, self.u_p, self.n_p, self.ch_p]
    }

    /// The total mass m \[kg\].
    pub fn total(&self) -> f64 {
        self.to_array().iter().sum()
    }
}

/// Everything that defines a parallelogram biped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParallelogramParams {
    /// n, h, l.
    pub dimensions: Dimensions,
    /// The parts' CoG offsets.
    pub cog_offsets: CogOffsets,
    /// The parts' masses.
    pub masses: Masses,
    /// \[min, max\] of α and of β \[rad\] (the ankle servos), with
    /// −π/2 < min < max < π/2: the levers stay above their pivots, which
    /// eqs 40 and 76 assume (cos α, cos β > 0).
    pub angle_range: [f64; 2],
    /// \[min, max\] of v_L and of v_P \[m\] (the linear actuators'
    /// extensions), min < max.
    pub stroke_range: [f64; 2],
    /// Length of each sole along x, centred on its sole centre \[m\], > 0.
    /// Not used by the configuration solver; it bounds the support
    /// polygon for the static-stability checks.
    pub sole_length: f64,
}

impl ParallelogramParams {
    /// The preset: the paper's bought parts in a robot of our dimensions
    /// (module doc).
    pub fn preset() -> ParallelogramParams {
        let foot = HS645MG_MASS_KG + HS82MG_MASS_KG + 0.040;
        let lever = 0.052;
        let upper = L12_MASS_KG + 0.020;
        ParallelogramParams {
            dimensions: Dimensions { n: 0.040, h: 0.010, l: 0.100 },
            cog_offsets: CogOffsets {
                ch_x: 0.010,
                ch_y: 0.020,
                u_x: 0.0,
                u_y: -0.045,
                z_x: 0.0,
                z_y: 0.013,
                h_x: 0.0,
                h_y: 0.015,
            },
            masses: Masses {
                ch_l: foot,
                n_l: lever,
                u_l: upper,
                z: 2.0 * BATTERY_MASS_KG + 0.060,
                h: 0.040,
                u_p: upper,
                n_p: lever,
                ch_p: foot,
            },
            angle_range: [-FRAC_PI_3, FRAC_PI_3],
            stroke_range: [0.0, L12_STROKE_M],
            sole_length: 0.120,
        }
    }
}

/// The mass sums of eqs 51–54 and 63–70, computed once per model.
///
/// ```text
/// m      = Σ m_i
/// B      = m_NL/2 + m_UL + m_Z + m_H + m_UP + m_NP/2            (eq 67)
/// D      = m_NL/2 + m_UL                                          (eq 69)
/// k_foot = m_NP/2 + m_CHP         the factor of x_P in E and of y_P in C
/// c_z    = m_H + m_Z + m_UP + m_NP/2        the factor of v_Z in C
/// c_p    = m_UP + m_NP/2                    the factor of v_P in C
/// k_0    = h m − ch_x (m_CHL + m_CHP) − u_x (m_UL + m_UP) − z_x m_Z − h_x m_H
///        so that  E = k_0 + k_foot x_P − m x_T                   (eq 70)
/// c_0    = n (m_CHL + m_NL + m_UL + m_CHP + m_NP/2) − ch_y (m_CHL + m_CHP)
///          − z_y m_Z + h_y m_H − u_y (m_UL + m_UP)
///        so that  C = c_0 + c_p v_P + c_z v_Z + k_foot y_P       (eq 68)
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassSums {
    /// m \[kg\].
    pub total: f64,
    /// B \[kg\].
    pub b: f64,
    /// D \[kg\].
    pub d: f64,
    /// k_foot \[kg\].
    pub k_foot: f64,
    /// c_z \[kg\].
    pub c_z: f64,
    /// c_p \[kg\].
    pub c_p: f64,
    /// k_0 \[kg·m\].
    pub k_0: f64,
    /// c_0 \[kg·m\].
    pub c_0: f64,
}

impl MassSums {
    fn new(p: &ParallelogramParams) -> MassSums {
        let Masses { ch_l, n_l, u_l, z, h, u_p, n_p, ch_p } = p.masses;
        let CogOffsets { ch_x, ch_y, u_x, u_y, z_x, z_y, h_x, h_y } = p.cog_offsets;
        let Dimensions { n, h: h_dim, .. } = p.dimensions;
        let total = p.masses.total();
        MassSums {
            total,
            b: n_l / 2.0 + u_l + z + h + u_p + n_p / 2.0,
            d: n_l / 2.0 + u_l,
            k_foot: n_p / 2.0 + ch_p,
            c_z: h + z + u_p + n_p / 2.0,
            c_p: u_p + n_p / 2.0,
            k_0: h_dim * total - ch_x * (ch_l + ch_p) - u_x * (u_l + u_p) - z_x * z - h_x * h,
            c_0: n * (ch_l + n_l + u_l + ch_p + n_p / 2.0) - ch_y * (ch_l + ch_p) - z_y * z + h_y * h
                - u_y * (u_l + u_p),
        }
    }
}

/// A validated parallelogram biped; immutable.
#[derive(Debug, Clone, PartialEq)]
pub struct ParallelogramModel {
    params: ParallelogramParams,
    sums: MassSums,
}

impl ParallelogramModel {
    /// Validates `params`, reporting every problem by field: finite
    /// numbers everywhere; l > 0, n ≥ 0; masses ≥ 0 with m > 0 and B > 0
    /// (B is the mass α moves along x, eq 54's divisor); an angle range
    /// with −π/2 < min < max < π/2; a stroke range with min < max; a sole
    /// length > 0.
    pub fn new(params: ParallelogramParams) -> Result<ParallelogramModel, ParallelogramError> {
        let mut problems = Vec::new();
        let mut check = |field: ModelField, value: f64, ok: bool, expected: &'static str| {
            if !(value.is_finite() && ok) {
                problems.push(ParameterProblem { field, value, expected });
            }
        };
        let Dimensions { n, h, l } = params.dimensions;
        check(ModelField::DimensionN, n, n >= 0.0, "finite and ≥ 0");
        check(ModelField::DimensionH, h, true, "finite");
        check(ModelField::DimensionL, l, l > 0.0, "finite and > 0");
        let o = params.cog_offsets;
        for (field, value) in [
            (ModelField::CogChX, o.ch_x),
            (ModelField::CogChY, o.ch_y),
            (ModelField::CogUX, o.u_x),
            (ModelField::CogUY, o.u_y),
            (ModelField::CogZX, o.z_x),
            (ModelField::CogZY, o.z_y),
            (ModelField::CogHX, o.h_x),
            (ModelField::CogHY, o.h_y),
        ] {
            check(field, value, true, "finite");
        }
        let m = params.masses;
        let mut masses_ok = true;
        for (field, value) in [
            (ModelField::MassChL, m.ch_l),
            (ModelField::MassNL, m.n_l),
            (ModelField::MassUL, m.u_l),
            (ModelField::MassZ, m.z),
            (ModelField::MassH, m.h),
            (ModelField::MassUP, m.u_p),
            (ModelField::MassNP, m.n_p),
            (ModelField::MassChP, m.ch_p),
        ] {
            masses_ok &= value.is_finite() && value >= 0.0;
            check(field, value, value >= 0.0, "finite and ≥ 0 kg");
        }
        if masses_ok {
            let total = m.total();
            check(ModelField::Masses, total, total > 0.0, "a total mass > 0 kg");
            let b = m.n_l / 2.0 + m.u_l + m.z + m.h + m.u_p + m.n_p / 2.0;
            check(
                ModelField::Masses,
                b,
                b > 0.0,
                "such that B = m_NL/2 + m_UL + m_Z + m_H + m_UP + m_NP/2 > 0 kg (eq 67)",
            );
        }
        let [a0, a1] = params.angle_range;
        check(ModelField::AngleMin, a0, a0 > -FRAC_PI_2 && a0 < FRAC_PI_2, "within (−π/2, π/2) rad");
        check(ModelField::AngleMax, a1, a1 > a0 && a1 < FRAC_PI_2, "above the minimum and below π/2 rad");
        let [s0, s1] = params.stroke_range;
        check(ModelField::StrokeMin, s0, true, "finite");
        check(ModelField::StrokeMax, s1, s1 > s0, "finite and above the minimum");
        let sole = params.sole_length;
        check(ModelField::SoleLength, sole, sole > 0.0, "finite and > 0 m");
        if !problems.is_empty() {
            return Err(ParallelogramError::InvalidModel { problems });
        }
        Ok(ParallelogramModel { params, sums: MassSums::new(&params) })
    }

    /// The preset ([`ParallelogramParams::preset`]).
    pub fn preset() -> ParallelogramModel {
        ParallelogramModel {
            params: ParallelogramParams::preset(),
            sums: MassSums::new(&ParallelogramParams::preset()),
        }
    }

    /// The parameters.
    pub fn params(&self) -> &ParallelogramParams {
        &self.params
    }

    /// The mass sums.
    pub fn sums(&self) -> &MassSums {
        &self.sums
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The preset's masses add up as the module doc's table says:
    /// 2·(0.114 + 0.052 + 0.076) + 0.378 + 0.040 = 0.902 kg, with
    /// B = 0.026 + 0.076 + 0.378 + 0.040 + 0.076 + 0.026 = 0.622 kg and
    /// k_foot = 0.026 + 0.114 = 0.140 kg (the battery reading's 0.23).
    #[test]
    fn preset_is_valid_and_its_masses_add_up() {
        let model = ParallelogramModel::new(ParallelogramParams::preset()).unwrap();
        assert_eq!(model, ParallelogramModel::preset());
        let s = model.sums();
        assert!((s.total - 0.902).abs() < 1e-12 && (s.b - 0.622).abs() < 1e-12 && (s.k_foot - 0.140).abs() < 1e-12);
        assert!((s.k_foot / s.b - 0.225).abs() < 1e-3);
        // Batteries in the feet instead: k_foot/B = (0.026 + 0.273)/(0.622 − 0.318) = 0.98.
        let feet = 0.026 + 0.114 + BATTERY_MASS_KG;
        assert!((feet / (0.622 - 2.0 * BATTERY_MASS_KG) - 0.98).abs() < 0.01);
    }

    /// Every bad field is reported, by name, in one error.
    #[test]
    fn every_problem_is_reported_by_field() {
        let mut p = ParallelogramParams::preset();
        p.dimensions.l = 0.0;
        p.dimensions.h = f64::NAN;
        p.cog_offsets.z_y = f64::INFINITY;
        p.masses.n_p = -0.1;
        p.angle_range = [-1.0, 1.6];
        p.stroke_range = [0.05, 0.05];
        p.sole_length = -1.0;
        let Err(ParallelogramError::InvalidModel { problems }) = ParallelogramModel::new(p) else {
            panic!("expected an invalid model");
        };
        let fields: Vec<_> = problems.iter().map(|p| p.field.path()).collect();
        assert_eq!(
            fields,
            [
                "dimensions/h",
                "dimensions/l",
                "cog_offsets/z_y",
                "masses/n_p",
                "angle_range/1",
                "stroke_range/1",
                "sole_length"
            ]
        );
        let text = ParallelogramModel::new(p).unwrap_err().to_string();
        assert!(text.contains("dimensions/l must be finite and > 0, got 0"), "{text}");
    }

    /// Massless parts are allowed, but not a robot whose α moves no mass.
    #[test]
    fn b_must_be_positive() {
        let mut p = ParallelogramParams::preset();
        p.masses = Masses { ch_l: 0.1, n_l: 0.0, u_l: 0.0, z: 0.0, h: 0.0, u_p: 0.0, n_p: 0.0, ch_p: 0.1 };
        let Err(ParallelogramError::InvalidModel { problems }) = ParallelogramModel::new(p) else {
            panic!("expected an invalid model");
        };
        assert_eq!(problems.len(), 1);
        assert_eq!((problems[0].field, problems[0].value), (ModelField::Masses, 0.0));
        p.masses.h = 0.05;
        assert!(ParallelogramModel::new(p).is_ok());
    }
}
