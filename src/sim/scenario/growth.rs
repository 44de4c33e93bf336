//! The `rkhs.growth` block: online centre growth (SPEC §22, defaults §22.6).

use super::checks::{field, non_negative};
use super::{ControllerKind, ScenarioError};
use crate::rkhs::MAX_CENTERS;
use serde::{Deserialize, Serialize};

/// Online growth of the outer centre layout (SPEC §22): between RK4 steps a centre is added at
/// the current velocity where the power function exceeds `power_threshold`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GrowthConfig {
    /// Whether centres are added (false).
    pub enabled: bool,
    /// `P̄`: a centre is added where `P_N(v) > P̄` (0.5; in (0, 1), since `P_N ≤ 1`).
    pub power_threshold: f64,
    /// `N_max`: no centre is added once `N` reaches it (200; in `[1, 2000]`).
    pub max_centers: u32,
    /// `Δ_min` [s]: at least this long between two additions (0.05).
    pub min_interval_s: f64,
}

impl Default for GrowthConfig {
    fn default() -> Self {
        Self {
            enabled: false,
            power_threshold: 0.5,
            max_centers: 200,
            min_interval_s: 0.05,
        }
    }
}

impl GrowthConfig {
    /// `0 < P̄ < 1`, `1 ≤ N_max ≤ 2000`, `Δ_min ≥ 0`; with `enabled`, an RKHS controller whose
    /// initial layout of `initial_centers` fits under `N_max`. `at` is the block's path.
    pub fn validate(
        &self,
        at: &str,
        controller: ControllerKind,
        initial_centers: usize,
    ) -> Result<(), ScenarioError> {
        let threshold = self.power_threshold;
        if !(threshold > 0.0 && threshold < 1.0) {
            return Err(ScenarioError::new(
                field(at, "power_threshold"),
                format!("must be in (0, 1) (the power function is at most 1), got {threshold}"),
            ));
        }
        let max = self.max_centers as usize;
        if !(1..=MAX_CENTERS).contains(&max) {
            return Err(ScenarioError::new(
                field(at, "max_centers"),
                format!(
                    "must be an integer in [1, {MAX_CENTERS}] (the Gram inverse is dense), got {max}"
                ),
            ));
        }
        non_negative(&field(at, "min_interval_s"), self.min_interval_s)?;
        if !self.enabled {
            return Ok(());
        }
        if !controller.is_rkhs() {
            return Err(ScenarioError::new(
                field(at, "enabled"),
                format!(
                    "growth needs an RKHS controller (rkhs_cube, rkhs_torus or rkhs_custom), got {}",
                    controller.as_str()
                ),
            ));
        }
        if max < initial_centers {
            return Err(ScenarioError::new(
                field(at, "max_centers"),
                format!(
                    "must be at least the {initial_centers} centres of the initial layout, got {max}"
                ),
            ));
        }
        Ok(())
    }
}
