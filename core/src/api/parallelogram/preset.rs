//! `GET /v1/parallelogram/preset`: the preset parallelogram biped.

use super::common::{ParallelogramModelIn, PointNames, point_names};
use crate::parallelogram::ParallelogramModel;
use crate::parallelogram::model::PRESET_BASE_HEIGHT_M;
use serde::{Deserialize, Serialize};

/// `GET /v1/parallelogram/preset`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ParallelogramPreset {
    /// The preset: the paper's bought parts (Firgelli L12 56 g, HS-645MG
    /// 55 g, HS-82MG 19 g, two 159 g batteries) in a robot of our
    /// dimensions (every number's reason: the core's `parallelogram::model` docs).
    pub model: ParallelogramModelIn,
    /// A standing base height for it (m): both actuators at mid-stroke with the legs vertical.
    pub base_height_m: f64,
    /// Its total mass (kg).
    pub total_mass_kg: f64,
    /// The point names used in every pose.
    #[serde(flatten)]
    pub names: PointNames,
}

/// The preset parallelogram biped.
pub fn parallelogram_preset() -> ParallelogramPreset {
    let m = ParallelogramModel::preset();
    ParallelogramPreset {
        model: m.params().into(),
        base_height_m: PRESET_BASE_HEIGHT_M,
        total_mass_kg: m.params().masses.total(),
        names: point_names(),
    }
}
