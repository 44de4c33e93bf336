//! The `diagnostics` block: how the velocity domain of the §7.5 diagnostics is sampled.

use super::ScenarioError;
use super::checks::{at_least_one, field};
use serde::{Deserialize, Serialize};

/// Domain sampling for the §7.5 diagnostics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DiagnosticsConfig {
    /// Grid points per axis `G` (21).
    pub grid_per_axis: u32,
    /// Samples of the velocity curve `M` (360).
    pub curve_samples: u32,
}

impl Default for DiagnosticsConfig {
    fn default() -> Self {
        Self {
            grid_per_axis: 21,
            curve_samples: 360,
        }
    }
}

impl DiagnosticsConfig {
    /// At least one grid point per axis and one curve sample; `at` is the block's path.
    pub fn validate(&self, at: &str) -> Result<(), ScenarioError> {
        at_least_one(&field(at, "grid_per_axis"), self.grid_per_axis)?;
        at_least_one(&field(at, "curve_samples"), self.curve_samples)
    }
}
