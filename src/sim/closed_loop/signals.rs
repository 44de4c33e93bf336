//! The algebraic signals of one evaluation of `F(t, x)` (SPEC §10.2, the §16 "intermediates",
//! v1 and v2).

use nalgebra::{Vector3, Vector6};

/// Algebraic signals of one evaluation of `F(t, x)` (the §16 "intermediates").
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Signals {
    /// `t` [s].
    pub t_s: f64,
    /// `r_u(t)` [m].
    pub r_user: Vector3<f64>,
    /// `v_u(t)` [m/s].
    pub v_user: Vector3<f64>,
    /// `a_u(t)` [m/s²].
    pub a_user: Vector3<f64>,
    /// `r_cmd` (6.2) [N].
    pub r_cmd: Vector3<f64>,
    /// `v̇_ref` (6.3) [m/s²].
    pub vdot_ref: Vector3<f64>,
    /// `e = [r − r_ref; v − v_ref]` (6.5).
    pub e: Vector6<f64>,
    /// `‖e‖`.
    pub e_norm: f64,
    /// `μ_bl` (6.6) [N].
    pub mu_bl: Vector3<f64>,
    /// `μ_ad` (6.7) [N].
    pub mu_ad: Vector3<f64>,
    /// `μ` (6.8) [N].
    pub mu: Vector3<f64>,
    /// `u1` (8.1) [N].
    pub u1: f64,
    /// `η_d` (8.5) [rad].
    pub eta_d: Vector3<f64>,
    /// `ω_cmd` (9.2) [rad/s].
    pub omega_cmd: Vector3<f64>,
    /// `r_cmd,rot` (9.3) [rad/s²].
    pub r_cmd_rot: Vector3<f64>,
    /// `ω̇_ref` (9.4) [rad/s²].
    pub omegadot_ref: Vector3<f64>,
    /// `e_ω = ω − ω_ref` (9.5) [rad/s].
    pub e_rot: Vector3<f64>,
    /// `‖e_ω‖` [rad/s].
    pub e_rot_norm: f64,
    /// `τ_bl` (9.6) [N·m].
    pub tau_bl: Vector3<f64>,
    /// `τ_ad` (9.8) [N·m].
    pub tau_ad: Vector3<f64>,
    /// `τ` (9.9) [N·m].
    pub tau: Vector3<f64>,
    /// Scalar disturbance waveform `f(t)` [N] (4.3)–(4.6).
    pub disturbance_n: f64,
    /// `F_dist` (4.1) [N].
    pub f_dist: Vector3<f64>,
    /// `τ_dist` (4.2) [N·m].
    pub tau_dist: Vector3<f64>,
    /// The outer adaptive laws run: the controller is adaptive and `‖e‖ ≥ d` (6.11).
    pub outer_adapting: bool,
    /// The inner adaptive laws run: the controller is adaptive and `‖e_ω‖ ≥ d_rot` (9.11).
    pub inner_adapting: bool,
    /// `m_est g − μ_z` [N] (must stay > 0).
    pub mg_minus_mu_z: f64,
    /// Thrust the actuators deliver, `u1_sat` (21.1) [N]; `u1` itself when unbounded.
    pub u1_sat: f64,
    /// The thrust clamp replaced `u1` (21.1).
    pub thrust_saturated: bool,
    /// Torque the actuators deliver, `τ_sat` (21.2) [N·m]; `τ` itself when unbounded.
    pub tau_sat: Vector3<f64>,
    /// The torque clamp replaced a component of `τ` (21.2).
    pub torque_saturated: bool,
    /// Outer hedge `Δμ = (u1_sat − u1) R(η_d) e3` (21.3) [N]; 0 without hedging or clamp.
    pub delta_mu: Vector3<f64>,
    /// Inner hedge `Δτ = τ − τ_sat` (21.4) [N·m]; 0 without hedging or clamp.
    pub delta_tau: Vector3<f64>,
    /// The derivative stored for `v_ref`: `v̇_ref − Δμ / m_est` (21.5) [m/s²].
    pub vdot_ref_hedged: Vector3<f64>,
    /// The derivative stored for `ω_ref`: `ω̇_ref − Δτ ⊘ I_est` (21.6) [rad/s²].
    pub omegadot_ref_hedged: Vector3<f64>,
    /// `f̂_N = Θ̂_Nᵀ k(v)` (23.1) [N], the force the kernel term has learned (0 without it).
    pub f_hat_n: Vector3<f64>,
    /// `f̂_N,rot = Θ̂_N,rotᵀ k_rot(ω)` (23.2) [N·m], the torque the inner kernel term has
    /// learned (0 without it).
    pub f_hat_n_rot: Vector3<f64>,
}
