//! What the GPU computes for a figure besides its samples (the session computes it:
//! src/session/inputs.rs).

use super::Panel;
use crate::figure::lecture::EstimatorRuns;

/// What the GPU computes for a figure's views besides its samples and integrations.
#[derive(Clone, Debug, Default)]
pub struct GpuInputs {
    pub ladder: Option<crate::stability::LadderReport>,
    /// The dimensions view's chart: error against dimension at the scene's budget.
    pub dimensions: Option<Panel>,
    /// The estimator view's F_N over many seeds.
    pub estimator: Option<EstimatorRuns>,
    /// The inverse view's check of the scene's hand-derived inverse (or why it failed).
    pub inverse: Option<Result<std::sync::Arc<crate::typed::inverse::InverseCheck>, String>>,
}
