//! One sample of a run: the step state `x_k` with the signals of `F(t_k, x_k)` (SPEC §13), as
//! typed quantities in SI units (NED frame). What the series CSV writes ([`super::series`]) and
//! the history keeps ([`super::history`]).

use super::closed_loop::{Signals, StateLayout, layout};
use super::metrics::GainNorms;
use nalgebra::Vector3;

/// One sample (SI units; NED frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Step index `k`.
    pub step: u64,
    /// `t_k` [s].
    pub t_s: f64,
    /// `‖e‖` (6.5) (mixed m, m/s).
    pub e_norm: f64,
    /// `‖e_ω‖` (9.5) [rad/s].
    pub e_rot_norm: f64,
    /// `r` [m].
    pub position_m: Vector3<f64>,
    /// `r_ref` [m].
    pub reference_position_m: Vector3<f64>,
    /// `r_u` [m].
    pub user_position_m: Vector3<f64>,
    /// `v` [m/s].
    pub velocity_mps: Vector3<f64>,
    /// `v_ref` [m/s].
    pub reference_velocity_mps: Vector3<f64>,
    /// `v_u` [m/s].
    pub user_velocity_mps: Vector3<f64>,
    /// `η = [φ, θ, ψ]` [rad].
    pub euler_rad: Vector3<f64>,
    /// `ω` [rad/s].
    pub body_rates_radps: Vector3<f64>,
    /// `u1` (8.1) [N].
    pub thrust_n: f64,
    /// Virtual control `μ` (6.8) [N].
    pub virtual_control_n: Vector3<f64>,
    /// Torque `τ` (9.9) [N·m].
    pub torque_nm: Vector3<f64>,
    /// Disturbance waveform `f(t)` [N].
    pub disturbance_n: f64,
    /// Frobenius norms of the adaptive gains.
    pub gains: GainNorms,
    /// The outer adaptive laws ran (`‖e‖ ≥ d`); in a downsampled history: at some step since the
    /// previous kept sample.
    pub outer_adapting: bool,
    /// The inner adaptive laws ran (`‖e_ω‖ ≥ d_rot`); in a downsampled history: at some step
    /// since the previous kept sample.
    pub inner_adapting: bool,
    /// Thrust delivered, `u1_sat` (21.1) [N] (`thrust_n` is the commanded `u1`).
    pub thrust_applied_n: f64,
    /// Torque delivered, `τ_sat` (21.2) [N·m] (`torque_nm` is the commanded `τ`).
    pub torque_applied_nm: Vector3<f64>,
    /// The thrust clamp was active (SPEC §21); in a downsampled history: at some step since the
    /// previous kept sample.
    pub thrust_saturated: bool,
    /// The torque clamp was active (SPEC §21); in a downsampled history: at some step since the
    /// previous kept sample.
    pub torque_saturated: bool,
    /// The injected force `F_dist` (4.1) [N].
    pub disturbance_force_n: Vector3<f64>,
    /// The injected torque `τ_dist` (4.2) [N·m].
    pub disturbance_torque_nm: Vector3<f64>,
    /// The force the kernel term has learned, `f̂_N = Θ̂_Nᵀ k(v)` (23.1) [N].
    pub learned_force_n: Vector3<f64>,
    /// The torque the inner kernel term has learned, `f̂_N,rot = Θ̂_N,rotᵀ k_rot(ω)` (23.2) [N·m].
    pub learned_torque_nm: Vector3<f64>,
    /// Number of kernel centres `N` at this step (it grows with online growth, SPEC §22).
    pub n_centers: usize,
}

impl Sample {
    /// The sample of step `k`: state `x_k` (laid out as `layout`) and the signals of `F(t_k, x_k)`.
    pub fn of(step: u64, x: &[f64], s: &Signals, layout: &StateLayout) -> Self {
        let v3 = |at: usize| Vector3::new(x[at], x[at + 1], x[at + 2]);
        Self {
            step,
            t_s: s.t_s,
            e_norm: s.e_norm,
            e_rot_norm: s.e_rot_norm,
            position_m: v3(layout::R),
            reference_position_m: v3(layout::R_REF),
            user_position_m: s.r_user,
            velocity_mps: v3(layout::V),
            reference_velocity_mps: v3(layout::V_REF),
            user_velocity_mps: s.v_user,
            euler_rad: v3(layout::ETA),
            body_rates_radps: v3(layout::OMEGA),
            thrust_n: s.u1,
            virtual_control_n: s.mu,
            torque_nm: s.tau,
            disturbance_n: s.disturbance_n,
            gains: GainNorms::of_state(x, layout),
            outer_adapting: s.outer_adapting,
            inner_adapting: s.inner_adapting,
            thrust_applied_n: s.u1_sat,
            torque_applied_nm: s.tau_sat,
            thrust_saturated: s.thrust_saturated,
            torque_saturated: s.torque_saturated,
            disturbance_force_n: s.f_dist,
            disturbance_torque_nm: s.tau_dist,
            learned_force_n: s.f_hat_n,
            learned_torque_nm: s.f_hat_n_rot,
            n_centers: layout.n_centers(),
        }
    }
}

/// The flags of the steps since the last kept sample of a thinned series (a history, a
/// `--series-every` table), OR-ed: a kept sample says whether adaptation ran or an actuator
/// saturated at *any* of those steps, so a burst shorter than the stride is never lost. Every
/// thinning in the crate goes through this, so the app's export and the CLI's series of the same
/// run agree at any stride.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct PendingFlags {
    outer_adapting: bool,
    inner_adapting: bool,
    thrust_saturated: bool,
    torque_saturated: bool,
}

impl PendingFlags {
    /// The flags of one evaluation of `F(t_k, x_k)`.
    pub fn of_signals(s: &Signals) -> Self {
        Self {
            outer_adapting: s.outer_adapting,
            inner_adapting: s.inner_adapting,
            thrust_saturated: s.thrust_saturated,
            torque_saturated: s.torque_saturated,
        }
    }

    /// The flags a sample carries (e.g. one dropped in a compaction).
    pub fn of_sample(s: &Sample) -> Self {
        Self {
            outer_adapting: s.outer_adapting,
            inner_adapting: s.inner_adapting,
            thrust_saturated: s.thrust_saturated,
            torque_saturated: s.torque_saturated,
        }
    }

    /// Notes the flags of another step or pending set.
    pub fn absorb(&mut self, other: Self) {
        self.outer_adapting |= other.outer_adapting;
        self.inner_adapting |= other.inner_adapting;
        self.thrust_saturated |= other.thrust_saturated;
        self.torque_saturated |= other.torque_saturated;
    }

    /// `sample` with the flags of every step since the last kept sample (its own included), and
    /// a fresh start for the next one.
    pub fn stamp(&mut self, sample: Sample) -> Sample {
        self.absorb(Self::of_sample(&sample));
        let stamped = Sample {
            outer_adapting: self.outer_adapting,
            inner_adapting: self.inner_adapting,
            thrust_saturated: self.thrust_saturated,
            torque_saturated: self.torque_saturated,
            ..sample
        };
        *self = Self::default();
        stamped
    }
}
