//! `…/v1/parallelogram/…`: Virgala et al. 2022's parallelogram biped
//! ([`crate::parallelogram`]): the preset, the configuration solver, the
//! forward kinematics, the static gait with its actuator loads and
//! sizing, and the turn on the rotating pads.
//!
//! Frames on the wire: points are `[x, z]` in the robot's sagittal plane.
//! The **ground frame** has x along the ground in the walking direction and
//! z along its normal; the **gravity frame** has the same origin, x
//! horizontal and z up. For `configuration` and `forward` the origin is the
//! left sole centre (the paper's g0); for `gait` it is the left sole
//! centre at the start, fixed to the ground. The slope is > 0 uphill (the
//! paper's φ is −slope).
//!
//! One file per operation (`preset.rs`, `configuration.rs`, `forward.rs`,
//! `gait.rs`, `turn.rs`); `common.rs` holds the wire types they share and
//! the core's errors as problems, `sizing.rs` the gait's and the turn's
//! sizing through [`crate::actuation::group_sizing`].

mod common;
mod configuration;
mod forward;
mod gait;
mod preset;
mod sizing;
mod turn;

pub use common::{
    CogOffsetsIn, CoordinatesWire, DimensionsIn, EffortsOut, FrameOut, MassesIn, MethodName, ParallelogramModelIn,
    PointNames, PoseOut,
};
pub use configuration::{ConfigurationRequest, ConfigurationResponse, parallelogram_configuration};
pub use forward::{ParallelogramForwardRequest, ParallelogramForwardResponse, parallelogram_forward};
pub use gait::{
    AccelerationSeries, ContactOut, CoordinateSeries, EffortSeries, ParallelogramActuator, ParallelogramActuatorsIn,
    ParallelogramGaitRequest, ParallelogramGaitResponse, PeakLoad, RateSeries, parallelogram_gait,
};
pub use preset::{ParallelogramPreset, parallelogram_preset};
pub use turn::{ParallelogramTurnRequest, ParallelogramTurnResponse, TurnProfileIn, parallelogram_turn};
