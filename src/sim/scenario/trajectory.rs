//! The `trajectory` block (SPEC §5).

use super::ScenarioError;
use super::checks::{each_finite, field, finite, positive};
use serde::{Deserialize, Serialize};

/// Shape of the user trajectory (SPEC §5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum TrajectoryKind {
    /// Tilted circle (5.1).
    #[default]
    Loop,
    /// Lemniscate (5.2).
    FigureEight,
    /// Fixed point (5.3).
    Hover,
}

/// User trajectory parameters (SPEC §5).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TrajectoryConfig {
    /// Shape (`loop`).
    pub kind: TrajectoryKind,
    /// Radius `R_t` [m] (0.4).
    pub radius_m: f64,
    /// Height `H` [m] (0.4).
    pub height_m: f64,
    /// Angular rate `w` [rad/s] (1); the period is `2π/w`.
    pub omega_radps: f64,
    /// Hover point [m] (origin), for `hover`.
    pub hover_point_m: [f64; 3],
    /// Constant yaw command `ψ_u` [rad] (0).
    pub yaw_rad: f64,
}

impl Default for TrajectoryConfig {
    fn default() -> Self {
        Self {
            kind: TrajectoryKind::Loop,
            radius_m: 0.4,
            height_m: 0.4,
            omega_radps: 1.0,
            hover_point_m: [0.0; 3],
            yaw_rad: 0.0,
        }
    }
}

impl TrajectoryConfig {
    /// Every number finite, the rate `w` > 0; `at` is the block's path.
    pub fn validate(&self, at: &str) -> Result<(), ScenarioError> {
        finite(&field(at, "radius_m"), self.radius_m)?;
        finite(&field(at, "height_m"), self.height_m)?;
        positive(&field(at, "omega_radps"), self.omega_radps)?;
        each_finite(&field(at, "hover_point_m"), &self.hover_point_m)?;
        finite(&field(at, "yaw_rad"), self.yaw_rad)
    }
}
