//! The `inner_loop` block and its command filters (SPEC §9, §14).

use super::checks::{each_positive, field, non_negative, positive};
use super::{ControllerKind, InnerRkhsConfig, ScenarioError};
use serde::{Deserialize, Serialize};

/// Second-order command filter (9.1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FilterConfig {
    /// Natural frequency `ω_f` [rad/s] (40).
    pub omega_radps: f64,
    /// Damping ratio `ζ_f` [–] (1).
    pub zeta: f64,
}

impl Default for FilterConfig {
    fn default() -> Self {
        Self {
            omega_radps: 40.0,
            zeta: 1.0,
        }
    }
}

impl FilterConfig {
    /// Frequency > 0, damping ≥ 0; `at` is the filter's path.
    pub fn validate(&self, at: &str) -> Result<(), ScenarioError> {
        positive(&field(at, "omega_radps"), self.omega_radps)?;
        non_negative(&field(at, "zeta"), self.zeta)
    }
}

/// Inner-loop parameters (SPEC §9, §14).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct InnerLoopConfig {
    /// `I_est` [kg·m²].
    pub inertia_estimate_kgm2: [f64; 3],
    /// `k_η` [1/s] (10).
    pub kp_attitude: f64,
    /// `k_ω` [1/s] (10).
    pub kp_rate: f64,
    /// `k_iω` [1/s²] (10).
    pub ki_rate: f64,
    /// Diagonal of `Q_rot` (`[1,1,1]`).
    pub q_diag: [f64; 3],
    /// `γ_x,rot` (5e2).
    pub gamma_x: f64,
    /// `γ_r,rot` (1e3).
    pub gamma_r: f64,
    /// `γ_θ,rot` (5e2).
    pub gamma_theta: f64,
    /// Dead-zone width `d_rot` on `‖e_ω‖` [rad/s] (0.1).
    pub dead_zone: f64,
    /// Filter of `η_d`.
    pub attitude_filter: FilterConfig,
    /// Filter of `ω_cmd`.
    pub rate_filter: FilterConfig,
    /// The kernel term over the body rates (SPEC §20; off).
    pub rkhs: InnerRkhsConfig,
}

impl Default for InnerLoopConfig {
    fn default() -> Self {
        Self {
            inertia_estimate_kgm2: [2.33e-2, 2.25e-2, 1.60e-2],
            kp_attitude: 10.0,
            kp_rate: 10.0,
            ki_rate: 10.0,
            q_diag: [1.0; 3],
            gamma_x: 5e2,
            gamma_r: 1e3,
            gamma_theta: 5e2,
            dead_zone: 0.1,
            attitude_filter: FilterConfig::default(),
            rate_filter: FilterConfig::default(),
            rkhs: InnerRkhsConfig::default(),
        }
    }
}

impl InnerLoopConfig {
    /// Inertias, `k_ω` and `Q_rot` > 0, the other gains, rates and the dead zone ≥ 0, both
    /// filters and the kernel term (for `controller`) valid; `at` is the block's path.
    pub fn validate(&self, at: &str, controller: ControllerKind) -> Result<(), ScenarioError> {
        each_positive(
            &field(at, "inertia_estimate_kgm2"),
            &self.inertia_estimate_kgm2,
        )?;
        non_negative(&field(at, "kp_attitude"), self.kp_attitude)?;
        positive(&field(at, "kp_rate"), self.kp_rate)?;
        non_negative(&field(at, "ki_rate"), self.ki_rate)?;
        each_positive(&field(at, "q_diag"), &self.q_diag)?;
        non_negative(&field(at, "gamma_x"), self.gamma_x)?;
        non_negative(&field(at, "gamma_r"), self.gamma_r)?;
        non_negative(&field(at, "gamma_theta"), self.gamma_theta)?;
        non_negative(&field(at, "dead_zone"), self.dead_zone)?;
        self.attitude_filter
            .validate(&field(at, "attitude_filter"))?;
        self.rate_filter.validate(&field(at, "rate_filter"))?;
        self.rkhs.validate(&field(at, "rkhs"), controller)
    }
}
