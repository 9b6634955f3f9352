//! Caps on request sizes, enforced by `core::api` and documented in the
//! OpenAPI spec. They bound the work one request can cause; the server adds
//! its own body-size, concurrency and time limits on top. Also the ranges
//! of the physical constants a request may set (gravity, friction, sample
//! period), so that none is taken at a value no robot meets.

/// Most links in a model.
pub const MAX_LINKS: usize = 256;
/// Most joints in a model.
pub const MAX_JOINTS: usize = 255;
/// Most extra named frames in a model.
pub const MAX_FRAMES: usize = 512;
/// Most vertices in a sole polygon.
pub const MAX_POLYGON_VERTICES: usize = 64;
/// Longest URDF text accepted (bytes) (inline meshes are ignored, so
/// real humanoid URDFs are far smaller).
pub const MAX_URDF_BYTES: usize = 1_500_000;
/// Deepest element nesting accepted in a URDF, the `<robot>` root being
/// level 1. Real URDFs nest about 6 deep (`robot › link › visual ›
/// geometry › mesh`; Gazebo plugin blocks a few more); the XML parsers
/// behind the import recurse once per level and overflowed the stack near
/// 3,000 levels, so 32 keeps two orders of magnitude between the two.
pub const MAX_URDF_DEPTH: usize = 32;
/// Most XML elements in a URDF. A decorated link (inertial, visual and
/// collision with their origins and geometry) is about 15 elements and a
/// joint about 8: 20,000 covers a URDF at the link and joint caps below,
/// while a real humanoid URDF has 200 to 3,000.
pub const MAX_URDF_ELEMENTS: usize = 20_000;
/// Most `<link>` elements in a URDF: every link becomes either a body
/// (at most [`MAX_LINKS`]) or, merged through a fixed joint, a named frame
/// (at most [`MAX_FRAMES`]), plus one massless `world` root that is dropped.
pub const MAX_URDF_LINKS: usize = MAX_LINKS + MAX_FRAMES + 1;
/// Most `<joint>` elements in a URDF: the moving joints (at most
/// [`MAX_JOINTS`]), the fixed joints of merged links (at most
/// [`MAX_FRAMES`]) and the `world` root's floating joint.
pub const MAX_URDF_JOINTS: usize = MAX_JOINTS + MAX_FRAMES + 1;
/// Default cap on a request body the server accepts (bytes).
pub const DEFAULT_MAX_BODY_BYTES: usize = 2 * 1024 * 1024;

/// Largest gravity accepted (m/s²): ten times Jupiter's 24.8, and far
/// below what makes a result overflow (1e308 did, and was reported as a
/// non-finite number in the response).
pub const MAX_GRAVITY_MPS2: f64 = 100.0;
/// Largest friction coefficient accepted: real sole–ground pairs are below
/// 2 (sticky rubber); 10 already means "never slips".
pub const MAX_FRICTION_COEFFICIENT: f64 = 10.0;
/// Longest sample period accepted (s): a slower sampling resolves no
/// step, and sample times `k·dt` stay finite.
pub const MAX_SAMPLE_PERIOD_S: f64 = 1.0;

/// A physical input's allowed range, for a 422 that states it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Bound {
    /// Lowest value.
    pub lo: f64,
    /// Whether `lo` itself is excluded.
    pub lo_open: bool,
    /// Highest value (included).
    pub hi: f64,
    /// The unit, for the message (`""` if none).
    pub unit: &'static str,
}

/// Gravity (m/s²): (0, 100].
pub(crate) const GRAVITY: Bound = Bound { lo: 0.0, lo_open: true, hi: MAX_GRAVITY_MPS2, unit: " m/s²" };
/// Gravity where zero means a weightless motion (inverse dynamics): [0, 100].
pub(crate) const GRAVITY_OR_ZERO: Bound = Bound { lo_open: false, ..GRAVITY };
/// A friction coefficient: (0, 10].
pub(crate) const FRICTION: Bound = Bound { lo: 0.0, lo_open: true, hi: MAX_FRICTION_COEFFICIENT, unit: "" };
/// A sample period (s): (0, 1].
pub(crate) const SAMPLE_PERIOD: Bound = Bound { lo: 0.0, lo_open: true, hi: MAX_SAMPLE_PERIOD_S, unit: " s" };

impl Bound {
    /// `Ok(v)` if `v` is finite and within the range, else a 422 at
    /// `pointer` saying what is allowed.
    pub(crate) fn check(&self, pointer: &str, v: f64) -> Result<f64, super::Problem> {
        let above = if self.lo_open { v > self.lo } else { v >= self.lo };
        if v.is_finite() && above && v <= self.hi {
            return Ok(v);
        }
        let open = if self.lo_open { "(" } else { "[" };
        Err(super::Problem::invalid(
            pointer,
            format!(
                "{} is outside the allowed range: a finite number in {open}{}, {}]{}",
                short(v),
                self.lo,
                self.hi,
                self.unit
            ),
        ))
    }
}

/// A number for a message: `1e308` rather than its 309 digits.
pub(crate) fn short(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-4..1e6).contains(&v.abs()) { format!("{v:e}") } else { format!("{v}") }
}
