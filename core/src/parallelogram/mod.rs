//! Virgala et al. 2022's parallelogram biped (Virgala et al., *A Non-Anthropomorphic
//! Bipedal Walking Robot with a Vertically Stabilized Base*, Appl. Sci.
//! 2022, 12, 4108, §4–§6, eqs 1–78): a planar walker whose two legs are
//! parallelograms, each driven by a rotary actuator in its foot (α, β:
//! Hitec HS-645MG) and a linear actuator between its top and the base
//! (v_L, v_P: Firgelli L12), so that the base stays level and at a
//! constant height while the feet, side by side, pass each other.
//!
//! # The mechanism and its equations
//!
//! ```text
//!                         point 3 ── U_L        point 4 ── U_P
//!                  v_L ↕   │                     │   ↕ v_P           (both above the base Z,
//!                     Z ───┴──── base (+ H) ─────┴                    on one vertical through Z)
//!   left lever N_L, length l, angle α          right lever N_P, length l, angle β
//!                  point 1 (ankle)                point 6 (ankle)
//!   left sole centre (origin of g0)              right sole centre (x_P, y_P)
//!
//! point 1 = (h, n)                         point 3 = (h − l sin α, n + l cos α)
//! Z       = point 3 − (0, v_L)             point 4 = Z + (0, v_P)
//! point 6 = point 4 + (l sin β, −l cos β)  right sole = point 6 − (h, n)
//!
//! v_Z = l cos α + n − v_L          x_P = l sin β − l sin α          y_P = l cos α − v_L + v_P − l cos β
//! m x_T = k_0 + k_foot x_P − B l sin α          m y_T = C + D l cos α
//! ```
//!
//! - [`model`]: the parameters (n, h, l; ch_x … h_y; the eight masses;
//!   angle and stroke ranges; sole length), validation by field, the
//!   preset with every number's reason;
//! - [`mod@forward`]: eqs 1–19 (flat) and 20–38 (slope): every joint point and
//!   part CoG and the total CoG, in the ground frame g0 and the gravity
//!   frame gG, as a chain of SE(2) products;
//! - [`mod@inverse`]: eqs 39–48: β, v_L, v_P from α, v_Z and (x_P, y_P);
//! - [`cog`]: eqs 49–54: α from the desired CoG x-position on flat ground;
//! - [`slope`]: eqs 55–78: the configuration that keeps the CoG's
//!   vertical projection on the desired point on a slope, by the paper's
//!   two-pass method or exactly, with the deviations measured;
//! - [`mod@gait`]: the static gait of Fig. 10 (six phases a step), flat and on
//!   slopes, with the static-stability margin and the base height;
//! - [`mod@loads`]: the actuator efforts along it by virtual work (static and
//!   with the motion's inertia);
//! - [`mod@turn`]: the turn on the rotating foot pad (§7.1).
//!
//! Every solver takes the model by reference and returns plain data
//! (`Copy`) or a [`ParallelogramError`] naming the quantity at fault; no
//! call after [`ParallelogramModel::new`] allocates, so a gait generator
//! can call [`configuration`] at every sample.
//!
//! # Frames, units and signs
//!
//! SI units and radians. The paper is planar with x forward and y up; its
//! y is our z (REP 103: x forward, z up; its lateral z is our −y), so a
//! point is a [`SagittalPoint`] `{x, z}` and the paper's scalar names
//! (x_P, y_P, v_Z, x_T) are kept for the inputs they name. g0 lies on the
//! ground (x along the slope in the walking direction), with its origin at
//! the left sole centre; gG has the same origin, x horizontal and z up.
//! **The slope is > 0 uphill**, the convention of
//! [`crate::stability::incline`]: the paper's eq 20 rotates g0 by −φ from
//! gG, so for its φ > 0 the walking direction goes *downhill* (and its
//! eq 65 shifts the CoG back, which is right for downhill), while §7 calls
//! its "+8°" slope uphill; the equations and the figures disagree, and
//! gaitlab's slope is the paper's −φ. α and β keep the paper's sense
//! (counter-clockwise from the up axis): α > 0 puts the base behind the
//! left ankle, β > 0 puts the right foot ahead of the base.
//!
//! # Readings of the paper
//!
//! Each place the OCR'd text is garbled, ambiguous or wrong, and what we
//! did (the tests named check each):
//!
//! 1. **Eq 9** prints `T(0, −1)`; it is `T(0, −l)` (OCR "1" for "l"),
//!    as eq 10's result shows. Eq 10 and eq 11 are each printed twice.
//! 2. **Eq 11** gives the right foot's frame G_CH,g0 equal to G6 (point
//!    6): it lacks the sole offset. The right sole centre is
//!    `G6 · T(−h, −n)`, the mirror of eq 2, and eqs 41 and 46 define
//!    x_P, y_P as point 6 minus point 1 — the same thing because both feet
//!    have the same (h, n) ([`mod@forward`]'s `chain_matches_the_printed_closed_forms`).
//! 3. **Eq 19** prints the right foot's CoG without its offsets; with
//!    them it is `(l sin β − l sin α + h − ch_x, l cos α − l cos β + n −
//!    v_L + v_P − ch_y)`, as eq 38 and eq 50 have it. Eq 18 (N_P's CoG)
//!    has no number in the text.
//! 4. **Eqs 21–38** are garbled beyond use in the text (entries repeated,
//!    `sin(−φ)` where the product has `cos(−φ)`, v_L and v_P mixed up in
//!    the G4 block). Each is `G0,gG · X_g0` (eq 20 times the flat-ground
//!    matrix), which is what we compute; the gravity frame is tested as
//!    the ground frame rotated by the slope.
//! 5. **Eq 16** puts H *above* Z (`+h_y`), every other CoG offset is
//!    subtracted; eqs 35, 57 and 58 agree, so the signs are kept as
//!    printed.
//! 6. **Eq 42** has a sign error: `α = asin((l sin β − x_P)/l)`
//!    ([`inverse::alpha_from_beta`]; the printed form returns −α). Eq 40
//!    loses α's sign (acos).
//! 7. **The IK has one free coordinate**: eqs 39–48 are three conditions
//!    on four unknowns. [`inverse()`] takes α; the CoG fixes it (eq 54).
//! 8. **Eq 57** has two typos: `(1/2)cos α` is `(l/2)cos α`, and the Z
//!    term `l cos α + n + v_L + z_Y` is `l cos α + n − v_L − z_y`. Eq 58,
//!    its expansion, is right ([`cog`]'s `closed_forms_equal_the_chain`
//!    tests eqs 51, 58 and 63 against the chain).
//! 9. **Eq 64 is wrong**: it prints `v_P = v_Z − y_P − n −
//!    √(l² + (x_P + l sin α)²)`; from eqs 43 and 48,
//!    `v_P = n − v_Z + y_P + √(l² − (x_P + l sin α)²)`.
//! 10. **§6.2 says G contains v_P**; it is H, through C (eqs 68, 74). G
//!     (eq 73) holds only masses and the slope.
//! 11. **Eq 78 evaluates to an imaginary number**: with the principal
//!     branches, the printed `−log(−(H − √(−G² + H² − 1))(G − i)/((G² + 1) i))`
//!     equals `i(π/2 − α)`. It reads as MATLAB's solve output with the
//!     factor i misplaced: `α = −i log(−(H − √(−G² + H² − 1))(G − i)/(G² + 1))`,
//!     which is the real `α = atan G + asin(H/√(1 + G²))` wherever
//!     |H| ≤ √(1 + G²) (and complex beyond: no configuration). We
//!     implement the real form ([`solve_sin_minus_g_cos`], with the second
//!     branch `atan G + π − asin(…)`), and the tests evaluate both printed
//!     and read forms in complex arithmetic against it.
//! 12. **Eq 55's projection plane**: `x_N = y_T tan φ` measures the CoG's
//!     height from g0's x axis, the left sole's plane. When the right foot
//!     stands and the left one is lifted (y_P ≠ 0), the projection belongs
//!     on the right sole's plane; the paper's form would then miss by
//!     y_P tan φ (2.8 mm for 20 mm at 8°). [`ConfigurationInput::support`]
//!     chooses the plane; `Left` is the paper's.
//! 13. **§6.2's "(21) to (30)"** for the part positions also needs eqs
//!     31–38 (the CoGs); we compute all.
//! 14. **No dimensions, offsets or made-part masses are given**; the
//!     preset's are ours, each with its reason ([`model`]), including where
//!     the batteries are (under the base, not in the feet: Fig. 16's
//!     "slight" backward base motion).
//!
//! # What the paper claims, measured
//!
//! The two-pass method's CoG deviation is within the paper's "±1 mm"
//! after pass 1 and ten times inside its "±0.1 mm" after pass 2 on the
//! preset over −8°…+8°; the exact solve is at round-off. The numbers and
//! how they were measured are in [`slope`].

//! # The actuator loads against the paper's (§7)
//!
//! The preset's gait ([`gait::GaitParams::preset`], two 40 mm steps, our
//! dimensions and made-part masses) needs at most 0.159 N·m at an ankle
//! on flat ground (0.149 N·m up 8°, 0.173 N·m down 8°), 6.50 N in a
//! linear actuator, and, turning 30° in 2 s with the quintic, 1.24 N·mm at
//! the pad ([`mod@turn`]); the paper's SolidWorks Motion run reads 585 N·mm,
//! 12 N and 28.5 N·mm. The differences are explained, not fitted:
//!
//! - **Linear actuator.** In single support it carries everything hung
//!   below its top pivot, g·(m_Z + m_H + the other leg): 0.660 kg → 6.47 N
//!   static here. The paper's 12 N is that of ≈ 1.22 kg: its robot is
//!   heavier than the preset (its polycarbonate parts' masses came from
//!   its CAD model and are not given), or its run was dynamic at the
//!   phase changes (below).
//! - **Ankle.** The static ankle torque is the carried weight times the
//!   horizontal distance of its CoG from the ankle pivot, which the
//!   dimensions n, h, l and the offsets set — none given in the paper.
//!   0.149 N·m for 0.788 kg is a 19 mm lever arm; 585 N·mm for the
//!   ≈ 1.2 kg above would be ≈ 50 mm: a larger robot, or a pivot further
//!   from the sole centre than our h = 10 mm.
//! - **Double support** is statically indeterminate (the loop closes
//!   through the ground, [`mod@loads`]): position-controlled servos in a
//!   closed loop share the load by their stiffness, and a multibody solver
//!   driven by data-point motor functions (piecewise-linear positions,
//!   speed steps at every point) produces internal forces and
//!   acceleration spikes that a static analysis does not have. The
//!   paper's peak ankle torque at 9.95 s is at such a transition; our
//!   least-effort split gives the lower bound a controller can reach.
//! - **Pad.** The inertial torque of a smooth turn is small; a command
//!   that jumps to constant speed within 15 ms needs the paper's
//!   28.5 N·mm ([`mod@turn`]'s table).
//!
//! With the paper's own loads the sizing reproduces its verdicts (golden
//! case `virgala2022_actuator_checks`); with ours, the HS-645MG passes with
//! margin ×4 (the HS-82MG would do), and the L12-100-50 fails its 20 %
//! duty cycle: in a static gait the linear actuators move about half the
//! time (the paper does not check duty).

pub mod cog;
pub mod error;
pub mod forward;
pub mod gait;
pub mod inverse;
pub mod loads;
pub mod model;
pub mod slope;
pub mod turn;

pub use cog::{alpha_for_cog, cog_closed_form, cog_height, place_cog};
pub use error::{ModelField, ParallelogramError, ParameterProblem, Quantity};
pub use forward::{Coordinates, FramePoints, Joint, Part, Pose, SagittalPoint, forward};
pub use inverse::{FootTarget, alpha_from_beta, alpha_magnitude_from_stroke, check_limits, inverse};
pub use model::{CogOffsets, Dimensions, MassSums, Masses, ParallelogramModel, ParallelogramParams};
pub use slope::{
    Configuration, ConfigurationInput, Method, MethodDetail, SlopeCoefficients, configuration, slope_coefficients,
    solve_sin_minus_g_cos,
};

/// A model whose offsets and masses are all distinct and non-zero, so that
/// a wrong sign or a swapped term anywhere shows in a test.
#[cfg(test)]
pub(crate) fn test_model() -> ParallelogramModel {
    let mut p = ParallelogramParams::preset();
    p.dimensions = Dimensions { n: 0.037, h: 0.011, l: 0.105 };
    p.cog_offsets = CogOffsets {
        ch_x: 0.007,
        ch_y: 0.019,
        u_x: 0.004,
        u_y: -0.031,
        z_x: -0.006,
        z_y: 0.012,
        h_x: 0.009,
        h_y: 0.017,
    };
    p.masses = Masses { ch_l: 0.121, n_l: 0.049, u_l: 0.081, z: 0.352, h: 0.063, u_p: 0.077, n_p: 0.055, ch_p: 0.109 };
    p.angle_range = [-1.2, 1.15];
    p.stroke_range = [-0.02, 0.11];
    ParallelogramModel::new(p).expect("the test model is valid")
}
