//! The parallelogram biped's errors: every one names the quantity at fault,
//! its value and what is allowed.
//!
//! Only [`ParallelogramError::InvalidModel`] (the list of parameter
//! problems, made once when a model is built) and
//! [`ParallelogramError::AtSample`] (a gait's or a turn's failing sample,
//! boxed once when it stops) own heap memory; every error a per-sample
//! call ([`mod@super::forward`], [`mod@super::inverse`], [`super::configuration`])
//! can return is plain data.

use std::fmt;

/// A named quantity of Virgala et al. 2022's model (the paper's symbol in
/// [`Quantity::symbol`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Quantity {
    /// α, the left leg's angle \[rad\].
    Alpha,
    /// β, the right leg's angle \[rad\].
    Beta,
    /// v_L, the left linear actuator's extension \[m\].
    VL,
    /// v_P, the right linear actuator's extension \[m\].
    VP,
    /// x_P, the right sole centre along the ground from the left one \[m\].
    XP,
    /// y_P, the right sole centre's height above the left sole's plane \[m\].
    YP,
    /// v_Z, the base height above the left sole's plane \[m\].
    VZ,
    /// x_T, the desired ground position of the CoG's projection \[m\].
    XT,
    /// The slope angle (−φ of the paper) \[rad\].
    Slope,
    /// A gait's step length: how far the landing foot ends ahead of the
    /// stance foot \[m\].
    StepLength,
    /// A gait's step height: the swing foot's lift \[m\].
    StepHeight,
    /// A gait's base height above the ground plane \[m\].
    BaseHeight,
    /// A gait's number of steps.
    Steps,
    /// One of a gait's six phase durations \[s\].
    PhaseDuration,
    /// A sample period \[s\].
    Dt,
    /// A turn's angle \[rad\].
    TurnAngle,
    /// A turn's duration \[s\].
    TurnDuration,
    /// A trapezoidal turn profile's ramp time \[s\].
    RampTime,
    /// The lateral distance between the two sole centres \[m\].
    Track,
    /// The rotating pad's radius \[m\].
    PadRadius,
    /// A friction coefficient μ (dimensionless).
    Friction,
    /// A yaw moment of inertia \[kg·m²\].
    YawInertia,
    /// A sole's width across the walking direction \[m\].
    SoleWidth,
}

impl Quantity {
    /// The paper's symbol (`"α"`, `"v_L"`, …; the slope is `"slope"`, the
    /// negative of the paper's φ).
    pub fn symbol(self) -> &'static str {
        match self {
            Quantity::Alpha => "α",
            Quantity::Beta => "β",
            Quantity::VL => "v_L",
            Quantity::VP => "v_P",
            Quantity::XP => "x_P",
            Quantity::YP => "y_P",
            Quantity::VZ => "v_Z",
            Quantity::XT => "x_T",
            Quantity::Slope => "slope",
            Quantity::StepLength => "step length",
            Quantity::StepHeight => "step height",
            Quantity::BaseHeight => "base height",
            Quantity::Steps => "steps",
            Quantity::PhaseDuration => "phase duration",
            Quantity::Dt => "dt",
            Quantity::TurnAngle => "turn angle",
            Quantity::TurnDuration => "turn duration",
            Quantity::RampTime => "ramp time",
            Quantity::Track => "track",
            Quantity::PadRadius => "pad radius",
            Quantity::Friction => "μ",
            Quantity::YawInertia => "yaw inertia",
            Quantity::SoleWidth => "sole width",
        }
    }

    /// A snake_case name (`"alpha"`, `"v_l"`, `"x_t"`, `"slope"`) for
    /// error codes and field paths.
    pub fn name(self) -> &'static str {
        match self {
            Quantity::Alpha => "alpha",
            Quantity::Beta => "beta",
            Quantity::VL => "v_l",
            Quantity::VP => "v_p",
            Quantity::XP => "x_p",
            Quantity::YP => "y_p",
            Quantity::VZ => "v_z",
            Quantity::XT => "x_t",
            Quantity::Slope => "slope",
            Quantity::StepLength => "step_length",
            Quantity::StepHeight => "step_height",
            Quantity::BaseHeight => "base_height",
            Quantity::Steps => "steps",
            Quantity::PhaseDuration => "phase_durations",
            Quantity::Dt => "dt",
            Quantity::TurnAngle => "angle",
            Quantity::TurnDuration => "duration",
            Quantity::RampTime => "ramp",
            Quantity::Track => "track",
            Quantity::PadRadius => "pad_radius",
            Quantity::Friction => "friction_coefficient",
            Quantity::YawInertia => "yaw_inertia",
            Quantity::SoleWidth => "sole_width",
        }
    }

    /// The inputs of a configuration this quantity follows from, when it is
    /// not an input itself (eqs 43, 45, 48: α from the CoG's target x_T, β
    /// from x_P, v_L from v_Z, v_P from y_P and v_Z).
    pub fn follows_from(self) -> &'static [Quantity] {
        match self {
            Quantity::Alpha => &[Quantity::XT],
            Quantity::Beta => &[Quantity::XP],
            Quantity::VL => &[Quantity::VZ],
            Quantity::VP => &[Quantity::YP, Quantity::VZ],
            Quantity::XP
            | Quantity::YP
            | Quantity::VZ
            | Quantity::XT
            | Quantity::Slope
            | Quantity::StepLength
            | Quantity::StepHeight
            | Quantity::BaseHeight
            | Quantity::Steps
            | Quantity::PhaseDuration
            | Quantity::Dt
            | Quantity::TurnAngle
            | Quantity::TurnDuration
            | Quantity::RampTime
            | Quantity::Track
            | Quantity::PadRadius
            | Quantity::Friction
            | Quantity::YawInertia
            | Quantity::SoleWidth => &[],
        }
    }

    /// The SI unit: `"rad"` for angles, `"s"` for times, `""` for counts
    /// and μ, `"kg·m²"` for inertia, `"m"` otherwise.
    pub fn unit(self) -> &'static str {
        match self {
            Quantity::Alpha | Quantity::Beta | Quantity::Slope | Quantity::TurnAngle => "rad",
            Quantity::PhaseDuration | Quantity::Dt | Quantity::TurnDuration | Quantity::RampTime => "s",
            Quantity::Steps | Quantity::Friction => "",
            Quantity::YawInertia => "kg·m²",
            _ => "m",
        }
    }
}

/// A parameter of the model ([`super::ParallelogramParams`]), as a
/// [`ParameterProblem`] names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ModelField {
    /// n, the ankle pivot's height above its sole centre (`dimensions/n`).
    DimensionN,
    /// h, the ankle pivot's offset along x (`dimensions/h`).
    DimensionH,
    /// l, the rocker-lever length (`dimensions/l`).
    DimensionL,
    /// A foot's CoG behind its ankle pivot (`cog_offsets/ch_x`).
    CogChX,
    /// A foot's CoG below its ankle pivot (`cog_offsets/ch_y`).
    CogChY,
    /// U's CoG behind its top pivot (`cog_offsets/u_x`).
    CogUX,
    /// U's CoG below its top pivot (`cog_offsets/u_y`).
    CogUY,
    /// The base's CoG behind point Z (`cog_offsets/z_x`).
    CogZX,
    /// The base's CoG below point Z (`cog_offsets/z_y`).
    CogZY,
    /// H's CoG behind point Z (`cog_offsets/h_x`).
    CogHX,
    /// H's CoG above point Z (`cog_offsets/h_y`).
    CogHY,
    /// CH_L's mass (`masses/ch_l`).
    MassChL,
    /// N_L's mass (`masses/n_l`).
    MassNL,
    /// U_L's mass (`masses/u_l`).
    MassUL,
    /// Z's mass (`masses/z`).
    MassZ,
    /// H's mass (`masses/h`).
    MassH,
    /// U_P's mass (`masses/u_p`).
    MassUP,
    /// N_P's mass (`masses/n_p`).
    MassNP,
    /// CH_P's mass (`masses/ch_p`).
    MassChP,
    /// A condition on the masses together (the total, B) (`masses`).
    Masses,
    /// The least α and β (`angle_range/0`).
    AngleMin,
    /// The greatest α and β (`angle_range/1`).
    AngleMax,
    /// The least v_L and v_P (`stroke_range/0`).
    StrokeMin,
    /// The greatest v_L and v_P (`stroke_range/1`).
    StrokeMax,
    /// A sole's length along x (`sole_length`).
    SoleLength,
}

impl ModelField {
    /// Its path in the parameters (`"dimensions/l"`, `"masses/ch_l"`,
    /// `"stroke_range/1"`, `"masses"` for a condition on several).
    pub fn path(self) -> &'static str {
        match self {
            ModelField::DimensionN => "dimensions/n",
            ModelField::DimensionH => "dimensions/h",
            ModelField::DimensionL => "dimensions/l",
            ModelField::CogChX => "cog_offsets/ch_x",
            ModelField::CogChY => "cog_offsets/ch_y",
            ModelField::CogUX => "cog_offsets/u_x",
            ModelField::CogUY => "cog_offsets/u_y",
            ModelField::CogZX => "cog_offsets/z_x",
            ModelField::CogZY => "cog_offsets/z_y",
            ModelField::CogHX => "cog_offsets/h_x",
            ModelField::CogHY => "cog_offsets/h_y",
            ModelField::MassChL => "masses/ch_l",
            ModelField::MassNL => "masses/n_l",
            ModelField::MassUL => "masses/u_l",
            ModelField::MassZ => "masses/z",
            ModelField::MassH => "masses/h",
            ModelField::MassUP => "masses/u_p",
            ModelField::MassNP => "masses/n_p",
            ModelField::MassChP => "masses/ch_p",
            ModelField::Masses => "masses",
            ModelField::AngleMin => "angle_range/0",
            ModelField::AngleMax => "angle_range/1",
            ModelField::StrokeMin => "stroke_range/0",
            ModelField::StrokeMax => "stroke_range/1",
            ModelField::SoleLength => "sole_length",
        }
    }
}

/// One problem with a model's parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterProblem {
    /// The parameter.
    pub field: ModelField,
    /// The value given (for a condition on several fields, the quantity
    /// the condition is on).
    pub value: f64,
    /// What is allowed.
    pub expected: &'static str,
}

impl fmt::Display for ParameterProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} must be {}, got {}", self.field.path(), self.expected, self.value)
    }
}

/// What went wrong in the parallelogram biped's model or solvers.
#[derive(Debug, Clone, PartialEq)]
pub enum ParallelogramError {
    /// The model's parameters: every problem found, by field.
    InvalidModel {
        /// The problems, in field order.
        problems: Vec<ParameterProblem>,
    },
    /// An input is NaN or infinite.
    NonFinite {
        /// The input.
        quantity: Quantity,
    },
    /// An input outside its fixed domain (the slope must be within
    /// (−π/2, π/2)).
    OutOfRange {
        /// The input.
        quantity: Quantity,
        /// The value given.
        value: f64,
        /// The open interval allowed.
        range: [f64; 2],
    },
    /// A generalised coordinate outside its actuator's range (α, β: the
    /// model's angle range; v_L, v_P: its stroke).
    Limit {
        /// The coordinate.
        quantity: Quantity,
        /// The value the inputs need.
        value: f64,
        /// The closed interval the model allows.
        range: [f64; 2],
    },
    /// A target the mechanism cannot reach with the other inputs as given:
    /// x_P beyond the right leg's reach (|sin β| > 1, or no α and β within
    /// their ranges), or x_T beyond where the CoG's projection can go.
    Unreachable {
        /// The input that cannot be met.
        quantity: Quantity,
        /// Its value.
        value: f64,
        /// The values it could take with the other inputs unchanged.
        reachable: [f64; 2],
    },
    /// A configuration of a gait or a turn failed at one sample.
    AtSample {
        /// The step (from 1; 0 for a turn).
        step: usize,
        /// The phase of Fig. 10 (1–6; 0 for a turn).
        phase: u8,
        /// The sample's time \[s\].
        t: f64,
        /// What failed there.
        error: Box<ParallelogramError>,
    },
    /// The exact CoG solve did not converge (not expected: it is a
    /// bracketed Newton–bisection; see [`super::slope`]).
    NotConverged {
        /// Iterations run.
        iterations: u32,
        /// The CoG condition's residual at the last iterate \[m\].
        residual: f64,
    },
    /// The caller's [`Cancel`](crate::cancel::Cancel) was set.
    Cancelled,
}

impl From<crate::cancel::Cancelled> for ParallelogramError {
    fn from(_: crate::cancel::Cancelled) -> Self {
        Self::Cancelled
    }
}

impl fmt::Display for ParallelogramError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::InvalidModel { problems } => {
                write!(f, "invalid parallelogram model:")?;
                for (i, p) in problems.iter().enumerate() {
                    write!(f, "{} {p}", if i == 0 { "" } else { ";" })?;
                }
                Ok(())
            }
            Self::NonFinite { quantity } => write!(f, "{} is not finite", quantity.symbol()),
            Self::OutOfRange { quantity, value, range } => write!(
                f,
                "{} = {value} {} is outside ({}, {}) {}",
                quantity.symbol(),
                quantity.unit(),
                range[0],
                range[1],
                quantity.unit()
            ),
            Self::Limit { quantity, value, range } => write!(
                f,
                "{} = {value} {} is outside its range [{}, {}] {}",
                quantity.symbol(),
                quantity.unit(),
                range[0],
                range[1],
                quantity.unit()
            ),
            Self::Unreachable { quantity, value, reachable } => write!(
                f,
                "{} = {value} {} cannot be reached: with the other inputs it must be within [{}, {}] {}",
                quantity.symbol(),
                quantity.unit(),
                reachable[0],
                reachable[1],
                quantity.unit()
            ),
            Self::AtSample { step, phase, t, error } => {
                if *step > 0 {
                    write!(f, "step {step}, phase {phase} (t = {t:.3} s): {error}")
                } else {
                    write!(f, "at t = {t:.3} s: {error}")
                }
            }
            Self::NotConverged { iterations, residual } => {
                write!(f, "the exact CoG solve did not converge in {iterations} iterations (residual {residual} m)")
            }
            Self::Cancelled => crate::cancel::Cancelled.fmt(f),
        }
    }
}

impl std::error::Error for ParallelogramError {}

/// `Ok(x)` if `x` is finite, else [`ParallelogramError::NonFinite`].
pub(crate) fn finite(x: f64, quantity: Quantity) -> Result<f64, ParallelogramError> {
    if x.is_finite() { Ok(x) } else { Err(ParallelogramError::NonFinite { quantity }) }
}

/// `Ok(x)` if `x` is finite and `ok(x)`, else the error naming `quantity`
/// with `range` (what is allowed).
pub(crate) fn checked(
    x: f64,
    quantity: Quantity,
    range: [f64; 2],
    ok: impl Fn(f64) -> bool,
) -> Result<f64, ParallelogramError> {
    finite(x, quantity)?;
    if ok(x) { Ok(x) } else { Err(ParallelogramError::OutOfRange { quantity, value: x, range }) }
}

/// `Ok(x)` if `x` is within `range` (closed), else
/// [`ParallelogramError::Limit`].
pub(crate) fn within(x: f64, range: [f64; 2], quantity: Quantity) -> Result<f64, ParallelogramError> {
    if x >= range[0] && x <= range[1] { Ok(x) } else { Err(ParallelogramError::Limit { quantity, value: x, range }) }
}

/// Checks a slope angle: finite and within (−π/2, π/2).
pub(crate) fn check_slope(slope: f64) -> Result<f64, ParallelogramError> {
    let half = std::f64::consts::FRAC_PI_2;
    finite(slope, Quantity::Slope)?;
    if slope.abs() < half {
        Ok(slope)
    } else {
        Err(ParallelogramError::OutOfRange { quantity: Quantity::Slope, value: slope, range: [-half, half] })
    }
}
