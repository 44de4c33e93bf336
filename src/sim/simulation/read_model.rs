//! The read model of a run: what views, tables and exports need, as typed quantities, so that
//! none of them indexes the state vector or reaches into the model (the state layout can change
//! without them noticing, SPEC §10.1).

use super::Simulation;
use crate::actuators::Actuators;
use crate::closed_loop::{StateLayout, layout};
use crate::metrics::{FiniteMetrics, GainNorms};
use crate::rkhs::RkhsTerm;
use crate::rkhs::diagnostics::PlaneSlice;
use crate::rkhs::gram::nearest_center;
use crate::rkhs::kernel::Kernel;
use crate::sample::Sample;
use nalgebra::Vector3;

/// The dead-zone widths in force (SPEC §6.5, §9.4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeadZones {
    /// `d` on `‖e‖` (mixed m, m/s).
    pub outer: f64,
    /// `d_rot` on `‖e_ω‖` [rad/s].
    pub inner_radps: f64,
}

impl Simulation {
    /// A stamp of the model and state layout in force, unique in the process: it changes with
    /// every live change, centre move and restart, and two runs never share one. Caches of
    /// anything derived from the model (diagnostics, power maps) key on it.
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// The layout of the state (SPEC §10.1).
    pub fn layout(&self) -> StateLayout {
        self.model.layout()
    }

    fn vector_at(&self, at: usize) -> Vector3<f64> {
        let x = &self.state;
        Vector3::new(x[at], x[at + 1], x[at + 2])
    }

    /// Position `r` [m] (NED).
    pub fn position_m(&self) -> Vector3<f64> {
        self.vector_at(layout::R)
    }

    /// Velocity `v` [m/s] (NED).
    pub fn velocity_mps(&self) -> Vector3<f64> {
        self.vector_at(layout::V)
    }

    /// Euler angles `η = [φ, θ, ψ]` [rad].
    pub fn euler_rad(&self) -> Vector3<f64> {
        self.vector_at(layout::ETA)
    }

    /// Body rates `ω` [rad/s].
    pub fn body_rates_radps(&self) -> Vector3<f64> {
        self.vector_at(layout::OMEGA)
    }

    /// Reference-model position `r_ref` [m].
    pub fn reference_position_m(&self) -> Vector3<f64> {
        self.vector_at(layout::R_REF)
    }

    /// Reference-model velocity `v_ref` [m/s].
    pub fn reference_velocity_mps(&self) -> Vector3<f64> {
        self.vector_at(layout::V_REF)
    }

    /// User position `r_u(t_k)` [m].
    pub fn user_position_m(&self) -> Vector3<f64> {
        self.signals.r_user
    }

    /// User velocity `v_u(t_k)` [m/s].
    pub fn user_velocity_mps(&self) -> Vector3<f64> {
        self.signals.v_user
    }

    /// The user trajectory `r_u` [m] over one period, `segments + 1` points (closed).
    pub fn user_curve(&self, segments: usize) -> Vec<Vector3<f64>> {
        let trajectory = self.model.trajectory();
        trajectory
            .over_one_period(segments)
            .map(|p| p.position_m)
            .collect()
    }

    /// The user velocity curve `v_u` [m/s] over one period, `segments + 1` points (closed).
    pub fn user_velocity_curve(&self, segments: usize) -> Vec<Vector3<f64>> {
        let trajectory = self.model.trajectory();
        trajectory
            .over_one_period(segments)
            .map(|p| p.velocity_mps)
            .collect()
    }

    /// Kernel centres `ξ_i` [m/s] (empty for baseline and MRAC).
    pub fn centers(&self) -> &[Vector3<f64>] {
        self.model.rkhs().map_or(&[], |r| r.centers())
    }

    /// Number of kernel centres `N`.
    pub fn n_centers(&self) -> usize {
        self.model.n_centers()
    }

    /// Weights of centre `i`: row `i` of `Θ̂_N` (one per output channel).
    pub fn center_weights(&self, i: usize) -> Option<[f64; 3]> {
        let row = self.layout().kernel_weight_row(i)?;
        self.state.get(row).map(|w| [w[0], w[1], w[2]])
    }

    /// `‖row i of Θ̂_N‖` for every centre, in centre order: how much each centre has learned.
    pub fn center_weight_norms(&self) -> Vec<f64> {
        self.layout().kernel_weight_norms(&self.state).collect()
    }

    /// The centre nearest to `position` [m/s] other than centre `excluding`, with its distance
    /// [m/s]; `None` without another centre.
    pub fn nearest_center(
        &self,
        position: &Vector3<f64>,
        excluding: usize,
    ) -> Option<(usize, f64)> {
        nearest_center(self.centers(), position, excluding)
    }

    /// Number of centres whose kernel is nonzero at the current velocity (within one length
    /// scale of `v`); 0 without a kernel term.
    pub fn n_active_centers(&self) -> usize {
        self.model.rkhs().map_or(0, |term| {
            let mut active = Vec::new();
            term.kernel_vector_sparse(&self.velocity_mps(), &mut active);
            active.len()
        })
    }

    /// Kernel length scale `ℓ` [m/s]; `None` without a kernel term.
    pub fn length_scale(&self) -> Option<f64> {
        self.model.rkhs().map(|term| term.length_scale())
    }

    /// Frobenius norms of the adaptive gains at the current state.
    pub fn gain_norms(&self) -> GainNorms {
        GainNorms::of_state(&self.state, &self.layout())
    }

    /// The dead-zone widths in force.
    pub fn dead_zones(&self) -> DeadZones {
        DeadZones {
            outer: self.model.outer().dead_zone,
            inner_radps: self.model.inner().dead_zone,
        }
    }

    /// The fixed step `dt` [s].
    pub fn dt_s(&self) -> f64 {
        self.scenario.dt_s
    }

    /// Start of the steady-state window of the §13 metrics, `k_ss · dt` [s].
    pub fn steady_state_start_s(&self) -> f64 {
        self.metrics.k_ss() as f64 * self.scenario.dt_s
    }

    /// The power function `P_N` (7.10) at the cell centres of a plane slice of velocity space,
    /// row by row; `None` without a kernel term.
    pub fn power_function_slice(&self, slice: &PlaneSlice) -> Option<Vec<f64>> {
        self.model
            .rkhs()
            .map(|term| term.power_function_slice(slice))
    }

    /// The kernel `W` of the outer term (SPEC §19); `None` without a kernel term.
    pub fn kernel(&self) -> Option<Kernel> {
        self.model.rkhs().map(RkhsTerm::kernel)
    }

    /// The force the kernel term has learned at the velocity `v` [m/s], with the current
    /// weights: `f̂_N(v) = Θ̂_Nᵀ k(v)` [N] (23.1; at `v = v_k` it is the sample's
    /// `learned_force_n`); `None` without a kernel term.
    pub fn learned_force_at(&self, v: &Vector3<f64>) -> Option<Vector3<f64>> {
        let term = self.model.rkhs()?;
        let theta = self.state.get(self.layout().kernel_weights())?;
        let mut active = Vec::new();
        term.kernel_vector_sparse(v, &mut active);
        Some(RkhsTerm::weighted_sum(theta, &active))
    }

    /// [`Simulation::learned_force_at`] at the cell centres of a plane slice of velocity space,
    /// row by row as [`Simulation::power_function_slice`] [N]; `None` without a kernel term.
    pub fn learned_force_slice(&self, slice: &PlaneSlice) -> Option<Vec<Vector3<f64>>> {
        let term = self.model.rkhs()?;
        let theta = self.state.get(self.layout().kernel_weights())?;
        let mut active = Vec::new();
        let [nu, nw] = slice.cells;
        let mut out = Vec::with_capacity(nu.saturating_mul(nw));
        for j in 0..nw {
            for i in 0..nu {
                term.kernel_vector_sparse(&slice.cell_center(i, j), &mut active);
                out.push(RkhsTerm::weighted_sum(theta, &active));
            }
        }
        Some(out)
    }

    /// Inner-loop kernel centres `ζ_i` [rad/s] (SPEC §20; empty unless that term is on).
    pub fn inner_centers(&self) -> &[Vector3<f64>] {
        self.model.inner_rkhs().map_or(&[], |r| r.centers())
    }

    /// Number of inner-loop kernel centres `N_rot`.
    pub fn n_centers_rot(&self) -> usize {
        self.model.n_centers_rot()
    }

    /// Inner kernel length scale `ℓ_rot` [rad/s]; `None` without the inner kernel term.
    pub fn inner_length_scale(&self) -> Option<f64> {
        self.model.inner_rkhs().map(RkhsTerm::length_scale)
    }

    /// `‖row i of Θ̂_N,rot‖` for every inner centre, in centre order.
    pub fn inner_center_weight_norms(&self) -> Vec<f64> {
        let layout = self.layout();
        self.state
            .get(layout.inner_kernel_weights())
            .unwrap_or(&[])
            .chunks_exact(3)
            .map(|w| (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt())
            .collect()
    }

    /// The torque the inner kernel term has learned at the body rates `omega` [rad/s], with the
    /// current weights: `f̂_N,rot(ω)` [N·m] (23.2); `None` without that term.
    pub fn learned_torque_at(&self, omega: &Vector3<f64>) -> Option<Vector3<f64>> {
        let term = self.model.inner_rkhs()?;
        let theta = self.state.get(self.layout().inner_kernel_weights())?;
        let mut active = Vec::new();
        term.kernel_vector_sparse(omega, &mut active);
        Some(RkhsTerm::weighted_sum(theta, &active))
    }

    /// The thrust and torque bounds in force and whether hedging is on (SPEC §21).
    pub fn actuators(&self) -> &Actuators {
        self.model.actuators()
    }

    /// Whether centres are added online (SPEC §22).
    pub fn is_growing(&self) -> bool {
        self.model.growth().is_some()
    }

    /// The §13 metrics of the run so far, formed as at the end of a run from the running sums
    /// and the current state (the steady-state means read 0 before `k_ss`; `simulated_time_s`
    /// is the time so far): what a live table shows of the metrics that have no getter of their
    /// own (saturated times, the §23 estimate errors, the centres added).
    pub fn metrics_so_far_finished(&self) -> FiniteMetrics {
        self.metrics.finish(
            &self.state,
            &self.layout(),
            self.time_s(),
            self.model.rkhs().map(|_| &self.growth),
        )
    }

    /// The current sample: `x_k` with the signals of `F(t_k, x_k)`, as typed quantities.
    pub fn sample(&self) -> Sample {
        Sample::of(self.step, &self.state, &self.signals, &self.layout())
    }
}
