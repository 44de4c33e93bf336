//! The `inner_loop.rkhs` block: the kernel term of the rotational loop over the body rates
//! (SPEC §20, defaults §20.5).

use super::checks::{field, non_negative, positive};
use super::{ControllerKind, CubeConfig, ScenarioError};
use crate::rkhs::MAX_CENTERS;
use crate::rkhs::kernel::Kernel;
use serde::{Deserialize, Serialize};

/// The inner-loop RKHS term `Θ̂_N,rotᵀ k_rot(ω)` (SPEC §20).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct InnerRkhsConfig {
    /// Whether the term is active (false; not allowed with `baseline`).
    pub enabled: bool,
    /// Adaptation rate `γ_N,rot` (1e3).
    pub gamma: f64,
    /// Kernel length scale `ℓ_rot` [rad/s] (0.5).
    pub length_scale: f64,
    /// The kernel `W` (SPEC §19; `wendland_3_1`).
    pub kernel: Kernel,
    /// The centre lattice in body-rate space (20.1).
    pub cube: RateCubeConfig,
}

impl Default for InnerRkhsConfig {
    fn default() -> Self {
        Self {
            enabled: false,
            gamma: 1e3,
            length_scale: 0.5,
            kernel: Kernel::default(),
            cube: RateCubeConfig::default(),
        }
    }
}

/// A cube lattice of body rates (the cube (7.4) with `n_rot`, `s_rot`, `c_rot`), with the §20.5
/// defaults: `{−0.25, 0, 0.25}³` rad/s.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RateCubeConfig {
    /// Centres per axis `n_rot` (3; `n_rot³ ≤ 2000`).
    pub n_per_axis: u32,
    /// Lattice spacing `s_rot` [rad/s] (0.25).
    pub spacing: f64,
    /// Lattice centre `c_rot` [rad/s] (origin).
    pub center: [f64; 3],
}

impl Default for RateCubeConfig {
    fn default() -> Self {
        Self {
            n_per_axis: 3,
            spacing: 0.25,
            center: [0.0; 3],
        }
    }
}

impl RateCubeConfig {
    /// The same lattice as a [`CubeConfig`] (one cube formula, (7.4)).
    pub fn lattice(&self) -> CubeConfig {
        CubeConfig {
            n_per_axis: self.n_per_axis,
            spacing: self.spacing,
            center: self.center,
        }
    }

    /// `N_rot = n_rot³`.
    pub fn n_centers(&self) -> usize {
        (self.n_per_axis as usize).saturating_pow(3)
    }
}

impl InnerRkhsConfig {
    /// `N_rot` if the term is active, else 0.
    pub fn n_centers(&self) -> usize {
        if self.enabled {
            self.cube.n_centers()
        } else {
            0
        }
    }

    /// `γ_N,rot ≥ 0`, `ℓ_rot > 0`, a valid lattice of at most 2000 centres; `enabled` only with an
    /// adaptive controller. `at` is the block's path.
    pub fn validate(&self, at: &str, controller: ControllerKind) -> Result<(), ScenarioError> {
        non_negative(&field(at, "gamma"), self.gamma)?;
        positive(&field(at, "length_scale"), self.length_scale)?;
        let cube = field(at, "cube");
        self.cube.lattice().validate(&cube)?;
        let n = self.cube.n_centers();
        if n > MAX_CENTERS {
            return Err(ScenarioError::new(
                field(&cube, "n_per_axis"),
                format!(
                    "{} per axis is {n} centres; at most {MAX_CENTERS} are supported (n_per_axis³ ≤ {MAX_CENTERS})",
                    self.cube.n_per_axis
                ),
            ));
        }
        if self.enabled && !controller.is_adaptive() {
            return Err(ScenarioError::new(
                field(at, "enabled"),
                format!(
                    "the inner RKHS term needs an adaptive controller (mrac or an RKHS kind), got {}",
                    controller.as_str()
                ),
            ));
        }
        Ok(())
    }
}
