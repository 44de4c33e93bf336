//! The `diagnostics` block: how the velocity domain of the §7.5 diagnostics is sampled.

use super::ScenarioError;
use super::checks::{at_least_one, field};
use crate::limits;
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
    /// At least one grid point per axis and one curve sample, at most [`limits::GRID_PER_AXIS`]
    /// and [`limits::CURVE_SAMPLES`]; `at` is the block's path. (Their product with the number of
    /// centres is the scenario's check.)
    pub fn validate(&self, at: &str) -> Result<(), ScenarioError> {
        let grid = field(at, "grid_per_axis");
        at_least_one(&grid, self.grid_per_axis)?;
        limits::GRID_PER_AXIS.check(&grid, u64::from(self.grid_per_axis))?;
        let curve = field(at, "curve_samples");
        at_least_one(&curve, self.curve_samples)?;
        limits::CURVE_SAMPLES.check(&curve, u64::from(self.curve_samples))
    }
}
