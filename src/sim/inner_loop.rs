//! Rotational (inner) loop: command filters, angular-velocity command, reference model, baseline and
//! MRAC torque with a dead zone (SPEC §9).
//!
//! Symbols ↔ fields: `I_est` ↔ `inertia_estimate_kgm2`, `k_η` ↔ `kp_attitude`, `k_ω` ↔ `kp_rate`,
//! `k_iω` ↔ `ki_rate`, `d_rot` ↔ `dead_zone`, `P_rot` ↔ `p_rot`.

use super::kinematics::EulerTrig;
use super::lyapunov;
use super::scenario::{FilterConfig, InnerLoopConfig, ScenarioError};
use nalgebra::{DMatrix, Matrix3, Vector3};

/// Second-order low-pass `H(s) = ω_f² / (s² + 2ζ_f ω_f s + ω_f²)` per channel (SPEC eq. 9.1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CommandFilter {
    /// `ω_f` [rad/s].
    pub omega_radps: f64,
    /// `ζ_f` [–].
    pub zeta: f64,
}

impl CommandFilter {
    /// From the scenario block.
    pub fn from_config(c: &FilterConfig) -> Self {
        Self {
            omega_radps: c.omega_radps,
            zeta: c.zeta,
        }
    }

    /// `(ẏ, ẏ_d) = (y_d, ω_f² (u − y) − 2 ζ_f ω_f y_d)` (SPEC eq. 9.1).
    pub fn rates(
        &self,
        y: &Vector3<f64>,
        y_dot: &Vector3<f64>,
        input: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let w = self.omega_radps;
        (
            *y_dot,
            (input - y) * (w * w) - y_dot * (2.0 * self.zeta * w),
        )
    }
}

/// Inner-loop gains, estimates and `P_rot`.
#[derive(Debug, Clone, PartialEq)]
pub struct InnerLoop {
    /// `I_est` [kg·m²].
    pub inertia_estimate_kgm2: Vector3<f64>,
    /// `k_η` [1/s].
    pub kp_attitude: f64,
    /// `k_ω` [1/s]; `A_ref,rot = −k_ω I3`.
    pub kp_rate: f64,
    /// `k_iω` [1/s²].
    pub ki_rate: f64,
    /// `γ_x,rot`.
    pub gamma_x: f64,
    /// `γ_r,rot`.
    pub gamma_r: f64,
    /// `γ_θ,rot`.
    pub gamma_theta: f64,
    /// Dead-zone width `d_rot` on `‖e_ω‖` [rad/s] (9.11).
    pub dead_zone: f64,
    /// `P_rot`, solution of `A_ref,rotᵀ P + P A_ref,rot = −Q_rot` (9.10).
    pub p_rot: Matrix3<f64>,
    /// Filter of `η_d` → `(η_c, η̇_c)`.
    pub attitude_filter: CommandFilter,
    /// Filter of `ω_cmd` → `(ω_c, ω̇_c)`.
    pub rate_filter: CommandFilter,
}

impl InnerLoop {
    /// Gains from the scenario and `P_rot` from (9.10).
    pub fn from_config(c: &InnerLoopConfig) -> Result<Self, ScenarioError> {
        let a = DMatrix::from_diagonal_element(3, 3, -c.kp_rate);
        let q = DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(&c.q_diag));
        let p = lyapunov::solve(&a, &q)
            .filter(lyapunov::is_positive_definite)
            .ok_or_else(|| {
                ScenarioError::new(
                    "inner_loop",
                    "the Lyapunov equation A_ref,rotᵀP + P A_ref,rot = −Q_rot has no positive definite solution",
                )
            })?;
        Ok(Self {
            inertia_estimate_kgm2: c.inertia_estimate_kgm2.into(),
            kp_attitude: c.kp_attitude,
            kp_rate: c.kp_rate,
            ki_rate: c.ki_rate,
            gamma_x: c.gamma_x,
            gamma_r: c.gamma_r,
            gamma_theta: c.gamma_theta,
            dead_zone: c.dead_zone,
            p_rot: Matrix3::from_iterator(p.iter().copied()),
            attitude_filter: CommandFilter::from_config(&c.attitude_filter),
            rate_filter: CommandFilter::from_config(&c.rate_filter),
        })
    }

    /// `ω_cmd = J(φ, θ) [−k_η (η − η_c) + η̇_c]` with the vehicle's `φ, θ` (SPEC eq. 9.2).
    pub fn rate_command(
        &self,
        trig: &EulerTrig,
        euler: &Vector3<f64>,
        euler_cmd: &Vector3<f64>,
        euler_cmd_dot: &Vector3<f64>,
    ) -> Vector3<f64> {
        trig.body_rates_from_euler_rates()
            * (-(euler - euler_cmd) * self.kp_attitude + euler_cmd_dot)
    }

    /// `r_cmd,rot = k_ω ω_c + ω̇_c` (SPEC eq. 9.3).
    pub fn command(&self, rate_cmd: &Vector3<f64>, rate_cmd_dot: &Vector3<f64>) -> Vector3<f64> {
        rate_cmd * self.kp_rate + rate_cmd_dot
    }

    /// `ω̇_ref = −k_ω ω_ref + r_cmd,rot` (SPEC eq. 9.4).
    pub fn reference_acceleration(
        &self,
        omega_ref: &Vector3<f64>,
        r_cmd_rot: &Vector3<f64>,
    ) -> Vector3<f64> {
        -omega_ref * self.kp_rate + r_cmd_rot
    }

    /// `τ_bl = I_est ⊙ (ω̇_ref − k_ω e_ω − k_iω ζ) + ω × (I_est ⊙ ω)` (SPEC eq. 9.6).
    pub fn baseline(
        &self,
        omegadot_ref: &Vector3<f64>,
        e_rot: &Vector3<f64>,
        integral: &Vector3<f64>,
        omega: &Vector3<f64>,
    ) -> Vector3<f64> {
        let i = &self.inertia_estimate_kgm2;
        i.component_mul(&(omegadot_ref - e_rot * self.kp_rate - integral * self.ki_rate))
            + omega.cross(&i.component_mul(omega))
    }

    /// `s_ω = P_rot e_ω` (SPEC eq. 9.11).
    pub fn projected_error(&self, e_rot: &Vector3<f64>) -> Vector3<f64> {
        self.p_rot * e_rot
    }
}

/// Gyroscopic regressor `Φ_rot(ω) = [ω_y ω_z, ω_x ω_z, ω_x ω_y]` (SPEC eq. 9.7).
pub fn gyroscopic_regressor(omega: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(omega.y * omega.z, omega.x * omega.z, omega.x * omega.y)
}
