//! The `plant` block (SPEC §3, §14).

use super::ScenarioError;
use super::checks::{each_non_negative, each_positive, field, finite, non_negative, positive};
use serde::{Deserialize, Serialize};

/// Plant parameters (SPEC §3, §14).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlantConfig {
    /// Mass `m` [kg] (1.0).
    pub mass_kg: f64,
    /// Gravity `g` [m/s²] (9.81), along +z (NED).
    pub gravity_mps2: f64,
    /// Air density `ρ` [kg/m³] (1.225).
    pub air_density_kgpm3: f64,
    /// Reference area `S` [m²] (0.07).
    pub reference_area_m2: f64,
    /// Drag coefficients `c_D` per inertial axis [–] (0.001 each).
    pub drag_coefficients: [f64; 3],
    /// Principal inertias `I_x, I_y, I_z` [kg·m²].
    pub inertia_kgm2: [f64; 3],
}

impl Default for PlantConfig {
    fn default() -> Self {
        Self {
            mass_kg: 1.0,
            gravity_mps2: 9.81,
            air_density_kgpm3: 1.225,
            reference_area_m2: 0.07,
            drag_coefficients: [0.001; 3],
            inertia_kgm2: [2.27199e-2, 2.20204e-2, 1.61469e-2],
        }
    }
}

impl PlantConfig {
    /// Mass and inertias > 0, density, area and drag ≥ 0, gravity finite; `at` is the block's path.
    pub fn validate(&self, at: &str) -> Result<(), ScenarioError> {
        positive(&field(at, "mass_kg"), self.mass_kg)?;
        finite(&field(at, "gravity_mps2"), self.gravity_mps2)?;
        non_negative(&field(at, "air_density_kgpm3"), self.air_density_kgpm3)?;
        non_negative(&field(at, "reference_area_m2"), self.reference_area_m2)?;
        each_non_negative(&field(at, "drag_coefficients"), &self.drag_coefficients)?;
        each_positive(&field(at, "inertia_kgm2"), &self.inertia_kgm2)
    }
}
