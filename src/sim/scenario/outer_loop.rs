//! The `outer_loop` block (SPEC §6, §14).

use super::ScenarioError;
use super::checks::{each_non_negative, each_positive, field, non_negative, positive};
use serde::{Deserialize, Serialize};

/// Outer-loop parameters (SPEC §6, §14).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct OuterLoopConfig {
    /// `m_est` [kg] (1.0).
    pub mass_estimate_kg: f64,
    /// `ρ_est` [kg/m³] (1.23).
    pub air_density_estimate_kgpm3: f64,
    /// `c_D,est` [–].
    pub drag_coefficients_estimate: [f64; 3],
    /// `k_p` [1/s²] (8).
    pub kp: f64,
    /// `k_d` [1/s] (8).
    pub kd: f64,
    /// `k_i` [1/s³] (8).
    pub ki: f64,
    /// Diagonal of `Q` in (6.9), order `r, v` (`4e-3·[1,1,20,1,1,20]`).
    pub q_diag: [f64; 6],
    /// `γ_x` (1e3).
    pub gamma_x: f64,
    /// `γ_r` (3e2).
    pub gamma_r: f64,
    /// `γ_θ` (1e3).
    pub gamma_theta: f64,
    /// Dead-zone width `d` on `‖e‖` (0.2; mixed m and m/s).
    pub dead_zone: f64,
}

impl Default for OuterLoopConfig {
    fn default() -> Self {
        Self {
            mass_estimate_kg: 1.0,
            air_density_estimate_kgpm3: 1.23,
            drag_coefficients_estimate: [0.0013, 0.0008, 0.0011],
            kp: 8.0,
            kd: 8.0,
            ki: 8.0,
            q_diag: [4e-3, 4e-3, 8e-2, 4e-3, 4e-3, 8e-2],
            gamma_x: 1e3,
            gamma_r: 3e2,
            gamma_theta: 1e3,
            dead_zone: 0.2,
        }
    }
}

impl OuterLoopConfig {
    /// Estimates and gains in range and a Hurwitz reference model (`kd·kp > ki`, otherwise the
    /// Lyapunov matrix of (6.9) is not positive definite); `at` is the block's path.
    pub fn validate(&self, at: &str) -> Result<(), ScenarioError> {
        positive(&field(at, "mass_estimate_kg"), self.mass_estimate_kg)?;
        non_negative(
            &field(at, "air_density_estimate_kgpm3"),
            self.air_density_estimate_kgpm3,
        )?;
        each_non_negative(
            &field(at, "drag_coefficients_estimate"),
            &self.drag_coefficients_estimate,
        )?;
        positive(&field(at, "kp"), self.kp)?;
        positive(&field(at, "kd"), self.kd)?;
        positive(&field(at, "ki"), self.ki)?;
        if self.kd * self.kp <= self.ki {
            return Err(ScenarioError::new(
                field(at, "ki"),
                format!(
                    "the reference model s³ + kd s² + kp s + ki is not Hurwitz: need kd·kp > ki, got {}·{} ≤ {}",
                    self.kd, self.kp, self.ki
                ),
            ));
        }
        each_positive(&field(at, "q_diag"), &self.q_diag)?;
        non_negative(&field(at, "gamma_x"), self.gamma_x)?;
        non_negative(&field(at, "gamma_r"), self.gamma_r)?;
        non_negative(&field(at, "gamma_theta"), self.gamma_theta)?;
        non_negative(&field(at, "dead_zone"), self.dead_zone)
    }
}
