//! Forward kinematics of the parallelogram biped on flat ground (Virgala et al. 2022
//! eqs 1–19) and on a slope (eqs 20–38): every joint point, every part's
//! CoG and the total CoG, in the ground frame g0 and in the gravity frame
//! gG.
//!
//! The chain is built as the paper builds it, one SE(2) factor at a time
//! (eq 1: `G(x, y, θ)` = rotation θ, then translation (x, y)), from the
//! left sole centre (the origin of g0):
//!
//! ```text
//! G1  = T(h, n)                 left ankle pivot, point 1          (eq 2)
//! G2  = G1 · R(α)                                                  (eq 3)
//! H2  = G2 · T(0, l)            left top pivot                     (eq 4)
//! G3  = H2 · R(−α)              point 3, level again               (eq 5)
//! GZ  = G3 · T(0, −v_L)         the base, point Z                  (eq 6)
//! G4  = GZ · T(0, v_P)          right top pivot, point 4           (eq 7)
//! H5  = G4 · R(β)                                                  (eq 8)
//! G5  = H5 · T(0, −l)           right ankle pivot                  (eq 9)
//! G6  = G5 · R(−β)              point 6, level again               (eq 10)
//! GCH = G6 · T(−h, −n)          right sole centre = (x_P, y_P)     (eq 11)
//!
//! T_CH_L = G1 · T(−ch_x, −ch_y)   T_N_L = G2 · T(0, l/2)   T_U_L = G3 · T(−u_x, −u_y)   (eqs 12–14)
//! T_Z    = GZ · T(−z_x, −z_y)     T_H   = GZ · T(−h_x, h_y)                           (eqs 15–16)
//! T_U_P  = G4 · T(−u_x, −u_y)     T_N_P = H5 · T(0, −l/2)  T_CH_P = G6 · T(−ch_x, −ch_y) (eqs 17–19)
//! CoG    = Σ m_i T_i / m                                                               (eqs 49, 56)
//!
//! X_gG = G0,gG · X_g0,   G0,gG = R(slope) = R(−φ)                                      (eqs 20–38)
//! ```
//!
//! Closed forms of the same points (what eqs 4–19 print):
//! point 3 = (h − l sin α, n + l cos α), Z = point 3 − (0, v_L),
//! point 4 = Z + (0, v_P), point 6 = point 4 + (l sin β, −l cos β).
//!
//! Units: metres and radians. Frames: g0 has x along the ground in the
//! walking direction and y normal to it (our z: see the parent module);
//! gG has the same origin, x horizontal and y up. The slope is ours:
//! > 0 walking uphill, the paper's φ with the sign changed.

use super::error::{ParallelogramError, Quantity, check_slope, finite};
use super::inverse::FootTarget;
use super::model::ParallelogramModel;
use crate::model::Side;

/// A point in the robot's sagittal plane \[m\]: `x` forward along the
/// frame's x axis, `z` up along its normal (the paper's y).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SagittalPoint {
    /// Along the frame's x \[m\].
    pub x: f64,
    /// Along the frame's up axis (the paper's y) \[m\].
    pub z: f64,
}

impl SagittalPoint {
    /// The point (x, z).
    pub const fn new(x: f64, z: f64) -> SagittalPoint {
        SagittalPoint { x, z }
    }

    /// Rotated by `angle` \[rad\] counter-clockwise (x towards z) about the
    /// origin.
    pub fn rotated(self, angle: f64) -> SagittalPoint {
        let (s, c) = angle.sin_cos();
        SagittalPoint { x: c * self.x - s * self.z, z: s * self.x + c * self.z }
    }
}

/// The generalised coordinates (§5).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Coordinates {
    /// α \[rad\]: the left lever's angle at the left ankle pivot, positive
    /// counter-clockwise (x towards up): α > 0 puts the left top pivot
    /// behind the ankle, the foot ahead of the base.
    pub alpha: f64,
    /// β \[rad\]: the right lever's angle at the right top pivot, same
    /// sense: β > 0 puts the right foot ahead of the base.
    pub beta: f64,
    /// v_L \[m\]: the left linear actuator's extension, point 3 above Z.
    pub v_l: f64,
    /// v_P \[m\]: the right one's, point 4 above Z.
    pub v_p: f64,
}

/// The chain's distinct points (coincident frames share one: 1 = 2,
/// h2 = 3, 4 = h5, 5 = 6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Joint {
    /// The left sole centre, the origin of g0.
    LeftSole,
    /// The left ankle pivot, points 1 and 2 (eqs 2–3).
    LeftAnkle,
    /// The left top pivot, points h2 and 3 (eqs 4–5).
    LeftTop,
    /// The base, point Z (eq 6).
    Base,
    /// The right top pivot, points 4 and h5 (eqs 7–8).
    RightTop,
    /// The right ankle pivot, points 5 and 6 (eqs 9–10).
    RightAnkle,
    /// The right sole centre, (x_P, y_P) in g0 (eq 11, read).
    RightSole,
}

impl Joint {
    /// All, in chain order (the index of [`FramePoints::joints`]).
    pub const ALL: [Joint; 7] = [
        Joint::LeftSole,
        Joint::LeftAnkle,
        Joint::LeftTop,
        Joint::Base,
        Joint::RightTop,
        Joint::RightAnkle,
        Joint::RightSole,
    ];

    /// Index into [`FramePoints::joints`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// A snake_case name (`"left_ankle"`).
    pub fn name(self) -> &'static str {
        match self {
            Joint::LeftSole => "left_sole",
            Joint::LeftAnkle => "left_ankle",
            Joint::LeftTop => "left_top",
            Joint::Base => "base",
            Joint::RightTop => "right_top",
            Joint::RightAnkle => "right_ankle",
            Joint::RightSole => "right_sole",
        }
    }
}

/// The eight parts (Fig. 4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Part {
    /// CH_L, the left foot.
    LeftFoot,
    /// N_L, the left rocker levers.
    LeftLever,
    /// U_L, the left upper part.
    LeftUpper,
    /// Z, the base.
    Base,
    /// H, the part on the base.
    BaseTop,
    /// U_P, the right upper part.
    RightUpper,
    /// N_P, the right rocker levers.
    RightLever,
    /// CH_P, the right foot.
    RightFoot,
}

impl Part {
    /// All, in the paper's order (the index of [`FramePoints::parts`] and
    /// of [`super::Masses::to_array`]).
    pub const ALL: [Part; 8] = [
        Part::LeftFoot,
        Part::LeftLever,
        Part::LeftUpper,
        Part::Base,
        Part::BaseTop,
        Part::RightUpper,
        Part::RightLever,
        Part::RightFoot,
    ];

    /// Index into [`FramePoints::parts`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// The paper's symbol (`"CH_L"`).
    pub fn symbol(self) -> &'static str {
        match self {
            Part::LeftFoot => "CH_L",
            Part::LeftLever => "N_L",
            Part::LeftUpper => "U_L",
            Part::Base => "Z",
            Part::BaseTop => "H",
            Part::RightUpper => "U_P",
            Part::RightLever => "N_P",
            Part::RightFoot => "CH_P",
        }
    }

    /// A snake_case name (`"left_foot"`).
    pub fn name(self) -> &'static str {
        match self {
            Part::LeftFoot => "left_foot",
            Part::LeftLever => "left_lever",
            Part::LeftUpper => "left_upper",
            Part::Base => "base",
            Part::BaseTop => "base_top",
            Part::RightUpper => "right_upper",
            Part::RightLever => "right_lever",
            Part::RightFoot => "right_foot",
        }
    }
}

/// Every point of one configuration in one frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FramePoints {
    /// The joint points, in [`Joint::ALL`] order \[m\].
    pub joints: [SagittalPoint; 7],
    /// Each part's CoG, in [`Part::ALL`] order \[m\].
    pub parts: [SagittalPoint; 8],
    /// The total CoG \[m\].
    pub cog: SagittalPoint,
}

impl FramePoints {
    /// One joint point.
    pub fn joint(&self, joint: Joint) -> SagittalPoint {
        self.joints[joint.index()]
    }

    /// One part's CoG.
    pub fn part(&self, part: Part) -> SagittalPoint {
        self.parts[part.index()]
    }

    /// Every point rotated by `angle` \[rad\] about the origin.
    pub(crate) fn rotated(&self, angle: f64) -> FramePoints {
        FramePoints {
            joints: self.joints.map(|p| p.rotated(angle)),
            parts: self.parts.map(|p| p.rotated(angle)),
            cog: self.cog.rotated(angle),
        }
    }
}

/// One configuration on a slope: the coordinates and every point in g0
/// and gG.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Pose {
    /// α, β, v_L, v_P.
    pub coordinates: Coordinates,
    /// The slope \[rad\] (> 0 uphill).
    pub slope: f64,
    /// In the ground frame g0 (eqs 2–19).
    pub ground: FramePoints,
    /// In the gravity frame gG (eqs 21–38).
    pub gravity: FramePoints,
}

impl Pose {
    /// The right sole centre (x_P, y_P) and the base height v_Z above the
    /// left sole's plane, read from the ground frame: what
    /// [`mod@super::inverse`] takes.
    pub fn foot_target(&self) -> FootTarget {
        let sole = self.ground.joint(Joint::RightSole);
        FootTarget { x_p: sole.x, y_p: sole.z, v_z: self.ground.joint(Joint::Base).z }
    }

    /// Where the vertical through the CoG meets the plane of the
    /// `support` sole, as a ground x \[m\]: `x_c − (z_c − z_s) tan(slope)`
    /// with z_s = 0 for the left sole and y_P for the right one.
    pub fn cog_projection(&self, support: Side) -> f64 {
        let z_s = match support {
            Side::Left => 0.0,
            Side::Right => self.ground.joint(Joint::RightSole).z,
        };
        let c = self.ground.cog;
        c.x - (c.z - z_s) * self.slope.tan()
    }
}

/// An SE(2) element (eq 1): rotation (cos, sin), then translation (x, y).
#[derive(Debug, Clone, Copy)]
struct Se2 {
    c: f64,
    s: f64,
    x: f64,
    y: f64,
}

impl Se2 {
    fn translation(x: f64, y: f64) -> Se2 {
        Se2 { c: 1.0, s: 0.0, x, y }
    }

    fn rotation(angle: f64) -> Se2 {
        let (s, c) = angle.sin_cos();
        Se2 { c, s, x: 0.0, y: 0.0 }
    }

    /// `self · other`: other's frame expressed in self's parent.
    fn then(self, o: Se2) -> Se2 {
        Se2 {
            c: self.c * o.c - self.s * o.s,
            s: self.s * o.c + self.c * o.s,
            x: self.c * o.x - self.s * o.y + self.x,
            y: self.s * o.x + self.c * o.y + self.y,
        }
    }

    fn origin(self) -> SagittalPoint {
        SagittalPoint { x: self.x, z: self.y }
    }
}

/// Forward kinematics: every point of configuration `q` in g0 and gG on a
/// slope of `slope` \[rad\] (> 0 uphill, |slope| < π/2). No limit is
/// checked here (see [`super::check_limits`]): any finite coordinates
/// have a pose.
pub fn forward(model: &ParallelogramModel, q: Coordinates, slope: f64) -> Result<Pose, ParallelogramError> {
    finite(q.alpha, Quantity::Alpha)?;
    finite(q.beta, Quantity::Beta)?;
    finite(q.v_l, Quantity::VL)?;
    finite(q.v_p, Quantity::VP)?;
    check_slope(slope)?;
    Ok(pose(model, q, slope))
}

/// [`forward`] on checked inputs.
pub(crate) fn pose(model: &ParallelogramModel, q: Coordinates, slope: f64) -> Pose {
    let ground = ground_points(model, q);
    Pose { coordinates: q, slope, ground, gravity: ground.rotated(slope) }
}

/// Eqs 2–19 and 49/56.
pub(crate) fn ground_points(model: &ParallelogramModel, q: Coordinates) -> FramePoints {
    let p = model.params();
    let d = p.dimensions;
    let o = p.cog_offsets;
    let t = Se2::translation;
    let g1 = t(d.h, d.n);
    let g2 = g1.then(Se2::rotation(q.alpha));
    let h2 = g2.then(t(0.0, d.l));
    let g3 = h2.then(Se2::rotation(-q.alpha));
    let gz = g3.then(t(0.0, -q.v_l));
    let g4 = gz.then(t(0.0, q.v_p));
    let h5 = g4.then(Se2::rotation(q.beta));
    let g5 = h5.then(t(0.0, -d.l));
    let g6 = g5.then(Se2::rotation(-q.beta));
    let right_sole = g6.then(t(-d.h, -d.n));
    let joints = [Se2::translation(0.0, 0.0), g1, h2, gz, g4, g5, right_sole].map(Se2::origin);
    let parts = [
        g1.then(t(-o.ch_x, -o.ch_y)),
        g2.then(t(0.0, d.l / 2.0)),
        g3.then(t(-o.u_x, -o.u_y)),
        gz.then(t(-o.z_x, -o.z_y)),
        gz.then(t(-o.h_x, o.h_y)),
        g4.then(t(-o.u_x, -o.u_y)),
        h5.then(t(0.0, -d.l / 2.0)),
        g6.then(t(-o.ch_x, -o.ch_y)),
    ]
    .map(Se2::origin);
    let masses = p.masses.to_array();
    let total = model.sums().total;
    let (mut x, mut z) = (0.0, 0.0);
    for (m, c) in masses.iter().zip(&parts) {
        x += m * c.x;
        z += m * c.z;
    }
    FramePoints { joints, parts, cog: SagittalPoint { x: x / total, z: z / total } }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parallelogram::model::ParallelogramParams;

    fn close(a: SagittalPoint, b: [f64; 2], tol: f64) -> bool {
        (a.x - b[0]).abs() < tol && (a.z - b[1]).abs() < tol
    }

    /// Hand calculation on the preset (l = 0.1, n = 0.04, h = 0.01) at
    /// α = 30°, β = −30°, v_L = 0.03, v_P = 0.05, slope 8° uphill.
    /// Tolerance 1e-10 m: the hand numbers carry ten digits.
    ///
    /// ```text
    /// s = l sin 30° = 0.05,   c = l cos 30° = 0.0866025404
    /// point 1 = (0.01, 0.04)        point 3 = (0.01 − s, 0.04 + c) = (−0.04, 0.1266025404)
    /// Z       = (−0.04, 0.0966025404)          point 4 = (−0.04, 0.1466025404)
    /// point 6 = (−0.04 − s, 0.1466025404 − c) = (−0.09, 0.06)
    /// right sole = (−0.10, 0.02):  x_P = l sin β − l sin α = −0.10 (eq 41),
    ///                              y_P = c − 0.03 + 0.05 − c = 0.02 (eq 46)
    /// CH_L = (0.01 − 0.01, 0.04 − 0.02) = (0, 0.02)
    /// N_L  = (0.01 − s/2, 0.04 + c/2)   = (−0.015, 0.0833012702)
    /// U_L  = point 3 + (0, 0.045)       = (−0.04, 0.1716025404)
    /// Z    = (−0.04, 0.0836025404)      H = (−0.04, 0.1116025404)
    /// U_P  = (−0.04, 0.1916025404)      N_P = point 4 + (−s/2, −c/2) = (−0.065, 0.1033012702)
    /// CH_P = (−0.10, 0.04)
    /// Σ m x = 0.114·0 + 0.052·(−0.015) + (0.076 + 0.378 + 0.040 + 0.076)·(−0.04)
    ///         + 0.052·(−0.065) + 0.114·(−0.10) = −0.03836   → x = −0.03836/0.902 = −0.0425277162
    /// Σ m z = 0.00228 + 0.0043316660 + 0.0130417931 + 0.0316017603 + 0.0044641016
    ///         + 0.0145617931 + 0.0053716660 + 0.00456 = 0.0802127801   → z = 0.0889276941
    /// gG (sin 8° = 0.1391731010, cos 8° = 0.9902680687):
    ///   (x cos − z sin, x sin + z cos) = (−0.0544901823, 0.0821435418)
    /// ```
    #[test]
    fn hand_computed_pose() {
        let model = ParallelogramModel::preset();
        let q = Coordinates { alpha: 30f64.to_radians(), beta: -30f64.to_radians(), v_l: 0.03, v_p: 0.05 };
        let pose = forward(&model, q, 8f64.to_radians()).unwrap();
        let g = &pose.ground;
        let tol = 1e-10;
        let expected_joints = [
            [0.0, 0.0],
            [0.01, 0.04],
            [-0.04, 0.1266025404],
            [-0.04, 0.0966025404],
            [-0.04, 0.1466025404],
            [-0.09, 0.06],
            [-0.10, 0.02],
        ];
        for (j, e) in Joint::ALL.iter().zip(expected_joints) {
            assert!(close(g.joint(*j), e, tol), "{j:?}: {:?} vs {e:?}", g.joint(*j));
        }
        let expected_parts = [
            [0.0, 0.02],
            [-0.015, 0.0833012702],
            [-0.04, 0.1716025404],
            [-0.04, 0.0836025404],
            [-0.04, 0.1116025404],
            [-0.04, 0.1916025404],
            [-0.065, 0.1033012702],
            [-0.10, 0.04],
        ];
        for (p, e) in Part::ALL.iter().zip(expected_parts) {
            assert!(close(g.part(*p), e, tol), "{p:?}: {:?} vs {e:?}", g.part(*p));
        }
        assert!(close(g.cog, [-0.0425277162, 0.0889276941], tol), "{:?}", g.cog);
        assert!(close(pose.gravity.cog, [-0.0544901823, 0.0821435418], tol), "{:?}", pose.gravity.cog);
        let target = pose.foot_target();
        assert!((target.x_p + 0.10).abs() < 1e-15 && (target.y_p - 0.02).abs() < 1e-15);
        assert!((target.v_z - 0.0966025404).abs() < tol);
    }

    /// The gravity frame is the ground frame turned by the slope: for
    /// every point, |p_G| = |p_0| and the angle grows by the slope
    /// (uphill: the ground's x axis points up in gG, so a point on it,
    /// the right sole at y_P = 0, rises by x_P sin(slope)).
    #[test]
    fn gravity_frame_is_the_ground_frame_rotated_by_the_slope() {
        let model = ParallelogramModel::preset();
        let q = Coordinates { alpha: 0.2, beta: 0.5, v_l: 0.04, v_p: 0.0316 };
        let slope = 0.12;
        let pose = forward(&model, q, slope).unwrap();
        for (a, b) in pose
            .ground
            .parts
            .iter()
            .chain(&pose.ground.joints)
            .zip(pose.gravity.parts.iter().chain(&pose.gravity.joints))
        {
            assert!((a.x.hypot(a.z) - b.x.hypot(b.z)).abs() < 1e-16);
            if a.x.hypot(a.z) > 1e-9 {
                let turn = b.z.atan2(b.x) - a.z.atan2(a.x);
                assert!((turn - slope).abs() < 1e-13, "{turn}");
            }
        }
        let sole = pose.ground.joint(Joint::RightSole);
        assert!(sole.z.abs() < 0.01, "nearly on the ground: {sole:?}");
        let up = pose.gravity.joint(Joint::RightSole).z - sole.z * slope.cos();
        assert!((up - sole.x * slope.sin()).abs() < 1e-16);
    }

    /// The chain's closed forms (eqs 4–10 as the paper prints them).
    #[test]
    fn chain_matches_the_printed_closed_forms() {
        let mut params = ParallelogramParams::preset();
        params.dimensions.h = -0.013;
        let model = ParallelogramModel::new(params).unwrap();
        let (n, h, l) = (0.04, -0.013, 0.1);
        for (alpha, beta, v_l, v_p) in [(0.3, -0.7, 0.01, 0.09), (-1.0, 0.9, 0.05, 0.0), (0.0, 0.0, 0.02, 0.03)] {
            let g = ground_points(&model, Coordinates { alpha, beta, v_l, v_p });
            let (sa, ca, sb, cb) = (alpha.sin(), alpha.cos(), beta.sin(), beta.cos());
            assert!(close(g.joint(Joint::LeftTop), [h - l * sa, n + l * ca], 1e-16));
            assert!(close(g.joint(Joint::Base), [h - l * sa, n + l * ca - v_l], 1e-16));
            assert!(close(g.joint(Joint::RightTop), [h - l * sa, n + l * ca - v_l + v_p], 1e-16));
            let six = [l * sb - l * sa + h, l * ca - l * cb + n - v_l + v_p];
            assert!(close(g.joint(Joint::RightAnkle), six, 1e-16));
            assert!(close(g.joint(Joint::RightSole), [six[0] - h, six[1] - n], 1e-16));
        }
    }

    /// Non-finite inputs and a vertical slope are errors naming the input.
    #[test]
    fn bad_inputs_are_named() {
        let model = ParallelogramModel::preset();
        let q = Coordinates::default();
        assert_eq!(
            forward(&model, Coordinates { v_p: f64::NAN, ..q }, 0.0),
            Err(ParallelogramError::NonFinite { quantity: Quantity::VP })
        );
        let err = forward(&model, q, 1.6).unwrap_err();
        assert!(matches!(err, ParallelogramError::OutOfRange { quantity: Quantity::Slope, .. }));
        assert!(err.to_string().starts_with("slope = 1.6 rad is outside ("), "{err}");
    }
}
