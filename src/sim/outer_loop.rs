//! Translational (outer) loop: reference model with integral state, baseline, robust MRAC laws with
//! a dead zone (SPEC §6).
//!
//! Symbols ↔ fields: `m_est` ↔ `mass_estimate_kg`, `D_est` ↔ `drag_estimate_kgpm`, `k_p, k_d, k_i` ↔
//! `kp, kd, ki`, `γ_x, γ_r, γ_θ` ↔ `gamma_x, gamma_r, gamma_theta`, `d` ↔ `dead_zone`, `P` ↔ `p`.

use super::lyapunov;
use super::scenario::{OuterLoopConfig, PlantConfig, ScenarioError};
use super::trajectory::TrajectoryPoint;
use nalgebra::{DMatrix, Matrix6, Matrix6x3, Vector3, Vector6};

/// Outer-loop gains, estimates and the Lyapunov matrix `P`.
#[derive(Debug, Clone, PartialEq)]
pub struct OuterLoop {
    /// `m_est` [kg].
    pub mass_estimate_kg: f64,
    /// `D_est = ½ ρ_est S c_D,est` [kg/m] (6.6).
    pub drag_estimate_kgpm: Vector3<f64>,
    /// `k_p` [1/s²].
    pub kp: f64,
    /// `k_d` [1/s].
    pub kd: f64,
    /// `k_i` [1/s³].
    pub ki: f64,
    /// `γ_x`.
    pub gamma_x: f64,
    /// `γ_r`.
    pub gamma_r: f64,
    /// `γ_θ`.
    pub gamma_theta: f64,
    /// Dead-zone width `d` on `‖e‖` (6.11).
    pub dead_zone: f64,
    /// `Q = diag(q_diag)`.
    pub q: Matrix6<f64>,
    /// `P`, solution of `A_refᵀ P + P A_ref = −Q` (6.9).
    pub p: Matrix6<f64>,
}

impl OuterLoop {
    /// Gains from the scenario, `D_est` with the plant's reference area, and `P` from (6.9).
    pub fn from_config(c: &OuterLoopConfig, plant: &PlantConfig) -> Result<Self, ScenarioError> {
        let q = Matrix6::from_diagonal(&Vector6::from(c.q_diag));
        let a_ref = reference_matrix(c.kp, c.kd);
        let p = lyapunov::solve(&a_ref, &DMatrix::from_iterator(6, 6, q.iter().copied()))
            .filter(lyapunov::is_positive_definite)
            .ok_or_else(|| {
                ScenarioError::new(
                    "outer_loop",
                    "the Lyapunov equation A_refᵀP + P A_ref = −Q has no positive definite solution",
                )
            })?;
        Ok(Self {
            mass_estimate_kg: c.mass_estimate_kg,
            drag_estimate_kgpm: Vector3::from(c.drag_coefficients_estimate)
                * (0.5 * c.air_density_estimate_kgpm3 * plant.reference_area_m2),
            kp: c.kp,
            kd: c.kd,
            ki: c.ki,
            gamma_x: c.gamma_x,
            gamma_r: c.gamma_r,
            gamma_theta: c.gamma_theta,
            dead_zone: c.dead_zone,
            q,
            p: Matrix6::from_iterator(p.iter().copied()),
        })
    }

    /// `P B` (6×3): columns 3..5 of `P`.
    pub fn pb(&self) -> Matrix6x3<f64> {
        self.p.fixed_columns::<3>(3).into_owned()
    }

    /// `‖P B‖₂`, the spectral norm used in (7.11).
    pub fn norm_pb(&self) -> f64 {
        self.pb()
            .singular_values()
            .iter()
            .copied()
            .fold(0.0, f64::max)
    }

    /// `λ_min(Q)`.
    pub fn lambda_min_q(&self) -> f64 {
        self.q
            .diagonal()
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min)
    }

    /// Command `r_cmd = m_est (k_p r_u + k_d v_u − k_i ξ + a_u)` [N] (SPEC eq. 6.2).
    pub fn command(&self, user: &TrajectoryPoint, integral: &Vector3<f64>) -> Vector3<f64> {
        (user.position_m * self.kp + user.velocity_mps * self.kd - integral * self.ki
            + user.acceleration_mps2)
            * self.mass_estimate_kg
    }

    /// Reference acceleration `v̇_ref = −k_p r_ref − k_d v_ref + r_cmd / m_est` (SPEC eq. 6.3).
    pub fn reference_acceleration(
        &self,
        r_ref: &Vector3<f64>,
        v_ref: &Vector3<f64>,
        r_cmd: &Vector3<f64>,
    ) -> Vector3<f64> {
        -r_ref * self.kp - v_ref * self.kd + r_cmd / self.mass_estimate_kg
    }

    /// Baseline `μ_bl = −m_est [k_p (r − r_ref) + k_d (v − v_ref) − v̇_ref] + D_est ⊙ (‖v‖ v)`
    /// (SPEC eq. 6.6).
    pub fn baseline(
        &self,
        error: &Vector6<f64>,
        vdot_ref: &Vector3<f64>,
        velocity: &Vector3<f64>,
        speed: f64,
    ) -> Vector3<f64> {
        let e_r = error.fixed_rows::<3>(0);
        let e_v = error.fixed_rows::<3>(3);
        -(e_r * self.kp + e_v * self.kd - vdot_ref) * self.mass_estimate_kg
            + self.drag_estimate_kgpm.component_mul(&(velocity * speed))
    }

    /// `s_e = Bᵀ P e` (SPEC eq. 6.11): rows 3..5 of `P` times `e`.
    pub fn projected_error(&self, error: &Vector6<f64>) -> Vector3<f64> {
        self.p.fixed_rows::<3>(3) * error
    }
}

/// `A_ref = [0 I3; −k_p I3  −k_d I3]` (SPEC §6.1), 6×6.
pub fn reference_matrix(kp: f64, kd: f64) -> DMatrix<f64> {
    let mut a = DMatrix::zeros(6, 6);
    for i in 0..3 {
        a[(i, i + 3)] = 1.0;
        a[(i + 3, i)] = -kp;
        a[(i + 3, i + 3)] = -kd;
    }
    a
}
