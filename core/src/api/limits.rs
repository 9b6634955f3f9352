//! Caps on request sizes, enforced by `core::api` and documented in the
//! OpenAPI spec. They bound the work one request can cause; the server adds
//! its own body-size, concurrency and time limits on top.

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
