//! The `rkhs` block: kernel parameters, the centre layouts and online growth (SPEC §7, §14, §19,
//! §22).

use super::checks::{at_least_one, each_finite, field, non_negative, positive};
use super::{ControllerKind, GrowthConfig, ScenarioError};
use crate::limits;
use crate::rkhs::kernel::Kernel;
use serde::{Deserialize, Serialize};

/// Kernel term parameters (SPEC §7, §14).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RkhsConfig {
    /// Adaptation rate `γ_N` (1e5).
    pub gamma: f64,
    /// Kernel length scale `ℓ` [m/s] (0.8).
    pub length_scale: f64,
    /// Cube lattice (7.4).
    pub cube: CubeConfig,
    /// Torus around the velocity curve (7.5)-(7.6).
    pub torus: TorusConfig,
    /// Free-form centres (§7.3b).
    pub custom: CustomConfig,
    /// The kernel `W` (SPEC §19; `wendland_3_1`).
    pub kernel: Kernel,
    /// Online centre growth (SPEC §22; off).
    pub growth: GrowthConfig,
}

impl Default for RkhsConfig {
    fn default() -> Self {
        Self {
            gamma: 1e5,
            length_scale: 0.8,
            cube: CubeConfig::default(),
            torus: TorusConfig::default(),
            custom: CustomConfig::default(),
            kernel: Kernel::default(),
            growth: GrowthConfig::default(),
        }
    }
}

impl RkhsConfig {
    /// Rate ≥ 0, length scale > 0, every layout well formed (whichever is in use), growth within
    /// its bounds for `controller` starting from `initial_centers`; `at` is the block's path.
    /// Whether the layout in use has centres at all is the scenario's check.
    pub fn validate(
        &self,
        at: &str,
        controller: ControllerKind,
        initial_centers: usize,
    ) -> Result<(), ScenarioError> {
        non_negative(&field(at, "gamma"), self.gamma)?;
        positive(&field(at, "length_scale"), self.length_scale)?;
        self.cube.validate(&field(at, "cube"))?;
        self.torus.validate(&field(at, "torus"))?;
        let centers = field(&field(at, "custom"), "centers");
        // Bounded whether or not the custom layout is in use: a list no controller could fly is
        // a mistake, and the app may switch to it (a dragged centre).
        limits::CENTERS.check(&centers, self.custom.centers.len() as u64)?;
        for (k, centre) in self.custom.centers.iter().enumerate() {
            each_finite(&format!("{centers}[{k}]"), centre)?;
        }
        self.growth
            .validate(&field(at, "growth"), controller, initial_centers)
    }
}

/// Cube lattice of `n³` centres (7.4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CubeConfig {
    /// Centres per axis `n` (3).
    pub n_per_axis: u32,
    /// Lattice spacing `s` [m/s] (0.4).
    pub spacing: f64,
    /// Lattice centre `c` [m/s] (origin).
    pub center: [f64; 3],
}

impl Default for CubeConfig {
    fn default() -> Self {
        Self {
            n_per_axis: 3,
            spacing: 0.4,
            center: [0.0; 3],
        }
    }
}

impl CubeConfig {
    /// Spacing > 0, at least one centre per axis, a finite centre; `at` is the lattice's path.
    pub fn validate(&self, at: &str) -> Result<(), ScenarioError> {
        positive(&field(at, "spacing"), self.spacing)?;
        at_least_one(&field(at, "n_per_axis"), self.n_per_axis)?;
        each_finite(&field(at, "center"), &self.center)
    }
}

/// Rings of centres around the user velocity curve (7.5)-(7.6).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TorusConfig {
    /// Rings `n_r` (9), equally spaced in time over one period.
    pub n_rings: u32,
    /// Centres per ring `n_c` (3).
    pub n_per_ring: u32,
    /// Ring radius `r_t` [m/s] (0.05).
    pub radius: f64,
}

impl Default for TorusConfig {
    fn default() -> Self {
        Self {
            n_rings: 9,
            n_per_ring: 3,
            radius: 0.05,
        }
    }
}

impl TorusConfig {
    /// At least one ring of at least one centre, radius ≥ 0; `at` is the layout's path.
    pub fn validate(&self, at: &str) -> Result<(), ScenarioError> {
        at_least_one(&field(at, "n_rings"), self.n_rings)?;
        at_least_one(&field(at, "n_per_ring"), self.n_per_ring)?;
        non_negative(&field(at, "radius"), self.radius)
    }
}

/// Free-form centre list (§7.3b).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct CustomConfig {
    /// Centres `ξ_i` [m/s].
    pub centers: Vec<[f64; 3]>,
}
