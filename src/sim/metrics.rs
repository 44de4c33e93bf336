//! Run metrics and static diagnostics (SPEC §13).
//!
//! Samples are the step states `x_k`, `k = 0…K`, with the signals of `F(t_k, x_k)`. The "steady
//! state" is `k = k_ss…K`, `k_ss = floor(3K/4)`. [`MetricsAccumulator`] keeps running sums, so a
//! run's metrics cost no memory and can be read while the run is in progress.

use super::closed_loop::{ClosedLoop, Signals, StateLayout, layout};
use super::growth::GrowthLog;
use super::rkhs::diagnostics::{RkhsDiagnostics, VelocityDomain};
use super::scenario::DiagnosticsConfig;
use serde::{Deserialize, Serialize};

/// The `metrics` object of a finished, finite run (SPEC §13; field names and order as there and in
/// the v2 reference results: the saturation times in every run, the kernel-term metrics of §22–§23
/// in RKHS runs, the inner kernel term's with §20 active).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FiniteMetrics {
    /// Always `true`.
    pub finite: bool,
    /// Mean of `‖e_k‖` over all samples.
    pub mean_error: f64,
    /// Max of `‖e_k‖`.
    pub max_error: f64,
    /// Mean of `‖e_k‖` over `k_ss…K`.
    pub steady_state_error: f64,
    /// `sqrt(mean ‖r_k − r_u(t_k)‖²)` [m].
    pub rms_position_error_user: f64,
    /// The same over `k_ss…K` [m].
    pub rms_position_error_user_ss: f64,
    /// Mean of `‖e_ω,k‖` [rad/s].
    pub mean_error_rot: f64,
    /// Max of `‖e_ω,k‖` [rad/s].
    pub max_error_rot: f64,
    /// Mean of `‖e_ω,k‖` over `k_ss…K` [rad/s].
    pub steady_state_error_rot: f64,
    /// `dt · #{k < K : ‖e_k‖ < d}` [s].
    pub time_in_dead_zone_s: f64,
    /// `dt · #{k < K : ‖e_ω,k‖ < d_rot}` [s].
    pub time_in_dead_zone_rot_s: f64,
    /// Min of `u1` [N].
    pub min_thrust_n: f64,
    /// Max of `u1` [N].
    pub max_thrust_n: f64,
    /// Min of `m_est g − μ_z` [N].
    pub min_mg_minus_mu_z: f64,
    /// Max of `|φ_k|` [rad].
    pub max_abs_roll_rad: f64,
    /// Max of `|θ_k|` [rad].
    pub max_abs_pitch_rad: f64,
    /// Max over samples and components of `|x_k,i|`.
    pub max_abs_state: f64,
    /// `‖K̂_x‖_F` at `t_K`.
    pub final_norm_kx: f64,
    /// `‖K̂_r‖_F` at `t_K`.
    pub final_norm_kr: f64,
    /// `‖Θ̂‖_F` at `t_K`.
    pub final_norm_theta: f64,
    /// `‖Θ̂_N‖_F` at `t_K` (0 when `N = 0`).
    pub final_norm_theta_n: f64,
    /// `‖K̂_x,rot‖_F` at `t_K`.
    pub final_norm_kx_rot: f64,
    /// `‖K̂_r,rot‖_F` at `t_K`.
    pub final_norm_kr_rot: f64,
    /// `‖Θ̂_rot‖_F` at `t_K`.
    pub final_norm_theta_rot: f64,
    /// `r_K` [m].
    pub final_position: [f64; 3],
    /// `dt · #{k < K : the thrust clamp is active in F(t_k, x_k)}` [s] (SPEC §21).
    pub time_thrust_saturated_s: f64,
    /// `dt · #{k < K : the torque clamp is active in F(t_k, x_k)}` [s] (SPEC §21).
    pub time_torque_saturated_s: f64,
    /// The kernel term's metrics (RKHS controllers only).
    #[serde(flatten)]
    pub kernel: Option<KernelMetrics>,
    /// The inner kernel term's metrics (SPEC §20 active only).
    #[serde(flatten)]
    pub inner_kernel: Option<InnerKernelMetrics>,
    /// `horizon_s` [s].
    pub simulated_time_s: f64,
    /// `K`.
    pub n_steps: u64,
    /// Wall-clock time of the integration loop [s], measured by the caller (the core has no clock).
    pub wall_time_s: Option<f64>,
    /// `wall_time_s / horizon_s`.
    pub normalized_run_time: Option<f64>,
}

/// The metrics of the outer kernel term (SPEC §13 v2, §22, §23; also with growth off).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KernelMetrics {
    /// `N` at `t_K`.
    pub n_centers_final: usize,
    /// Centres added online.
    pub centers_added: usize,
    /// When the last centre was added [s]; `null` if none was.
    pub last_center_added_at_s: Option<f64>,
    /// `sqrt(mean_ss ‖F_dist(t_k) − f̂_N(t_k)‖²)` [N] (23.1).
    pub rms_estimate_error_n: f64,
}

/// The metrics of the inner kernel term (SPEC §20, §23).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InnerKernelMetrics {
    /// `N_rot`.
    pub n_centers_rot: usize,
    /// `‖Θ̂_N,rot‖_F` at `t_K`.
    pub final_norm_theta_n_rot: f64,
    /// `sqrt(mean_ss ‖τ_dist(t_k) − f̂_N,rot(t_k)‖²)` [N·m] (23.2).
    pub rms_estimate_error_rot_nm: f64,
}

/// The `metrics` object of a run that produced a non-finite state (SPEC §11, §13; the reason is
/// this implementation's addition).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DivergedMetrics {
    /// Always `false`.
    pub finite: bool,
    /// `t_k` of the first non-finite sample [s].
    pub nonfinite_at_s: f64,
    /// `horizon_s` [s], as in a finite run (§13 defines it so; the run stopped at
    /// `nonfinite_at_s`).
    pub simulated_time_s: f64,
    /// `K`, as in a finite run.
    pub n_steps: u64,
    /// Wall-clock time of the integration loop [s], measured by the caller.
    pub wall_time_s: Option<f64>,
    /// `wall_time_s / horizon_s`.
    pub normalized_run_time: Option<f64>,
    /// Which state component became non-finite, and the largest component the step before.
    pub nonfinite_reason: String,
}

/// Metrics of a run: finite (all §13 fields) or diverged.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
#[allow(
    clippy::large_enum_variant,
    reason = "one value per run; on 32-bit targets the variants differ by more than the lint's limit"
)]
pub enum Metrics {
    /// All states stayed finite.
    Finite(FiniteMetrics),
    /// A state became non-finite.
    Diverged(DivergedMetrics),
}

impl Metrics {
    /// Fills in the caller's wall-clock measurement of the integration loop.
    #[must_use]
    pub fn with_wall_time(mut self, wall_time_s: f64, horizon_s: f64) -> Self {
        let (wall, norm) = match &mut self {
            Self::Finite(m) => (&mut m.wall_time_s, &mut m.normalized_run_time),
            Self::Diverged(m) => (&mut m.wall_time_s, &mut m.normalized_run_time),
        };
        *wall = Some(wall_time_s);
        *norm = Some(wall_time_s / horizon_s);
        self
    }

    /// Whether the run stayed finite.
    pub fn is_finite(&self) -> bool {
        matches!(self, Self::Finite(_))
    }

    /// The finite metrics, if the run stayed finite.
    pub fn finite(&self) -> Option<&FiniteMetrics> {
        match self {
            Self::Finite(m) => Some(m),
            Self::Diverged(_) => None,
        }
    }
}

/// The `static` object of the result (SPEC §13): `‖PB‖₂`, `λ_min(Q)` and, for RKHS controllers,
/// the §7.5 diagnostics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StaticDiagnostics {
    /// `‖P B‖₂`.
    #[serde(rename = "norm_PB")]
    pub norm_pb: f64,
    /// `λ_min(Q)`.
    #[serde(rename = "lambda_min_Q")]
    pub lambda_min_q: f64,
    /// RKHS diagnostics (absent for baseline and MRAC).
    #[serde(flatten)]
    pub rkhs: Option<RkhsDiagnostics>,
}

impl StaticDiagnostics {
    /// `‖PB‖₂`, `λ_min(Q)` and, for RKHS controllers, the §7.5 diagnostics of a model over the
    /// velocity domain sampled as `config` says.
    pub fn of_model(model: &ClosedLoop, config: &DiagnosticsConfig) -> Self {
        let norm_pb = model.outer().norm_pb();
        let lambda_min_q = model.outer().lambda_min_q();
        let rkhs = model.rkhs().map(|term| {
            let domain = VelocityDomain::sample(model.trajectory(), config);
            term.diagnostics(&domain, norm_pb, lambda_min_q)
        });
        Self {
            norm_pb,
            lambda_min_q,
            rkhs,
        }
    }

    /// Whether [`StaticDiagnostics::of_model`] gives the same result for both models: the same
    /// `P` and `Q` of the outer loop, trajectory, domain sampling, centres and length scale (a new
    /// dead zone, rate or disturbance leaves the diagnostics as they were).
    pub fn same_inputs(
        a: (&ClosedLoop, &DiagnosticsConfig),
        b: (&ClosedLoop, &DiagnosticsConfig),
    ) -> bool {
        let ((ma, ca), (mb, cb)) = (a, b);
        let kernels_equal = match (ma.rkhs(), mb.rkhs()) {
            (None, None) => true,
            (Some(x), Some(y)) => {
                x.length_scale() == y.length_scale()
                    && x.kernel() == y.kernel()
                    && x.centers() == y.centers()
            }
            _ => false,
        };
        ca == cb
            && ma.outer().p == mb.outer().p
            && ma.outer().q == mb.outer().q
            && ma.trajectory() == mb.trajectory()
            && kernels_equal
    }
}

/// Frobenius norms of the adaptive gains at one state.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct GainNorms {
    /// `‖K̂_x‖_F`.
    pub kx: f64,
    /// `‖K̂_r‖_F`.
    pub kr: f64,
    /// `‖Θ̂‖_F`.
    pub theta: f64,
    /// `‖Θ̂_N‖_F`.
    pub theta_n: f64,
    /// `‖K̂_x,rot‖_F`.
    pub kx_rot: f64,
    /// `‖K̂_r,rot‖_F`.
    pub kr_rot: f64,
    /// `‖Θ̂_rot‖_F`.
    pub theta_rot: f64,
    /// `‖Θ̂_N,rot‖_F` (0 without the inner kernel term).
    pub theta_n_rot: f64,
}

fn frobenius(block: &[f64]) -> f64 {
    block.iter().map(|x| x * x).sum::<f64>().sqrt()
}

impl GainNorms {
    /// Norms of the gain blocks of a state laid out as `state_layout` (SPEC §10.1).
    pub fn of_state(x: &[f64], state_layout: &StateLayout) -> Self {
        use layout::*;
        Self {
            kx: frobenius(&x[KX]),
            kr: frobenius(&x[KR]),
            theta: frobenius(&x[THETA]),
            theta_n: frobenius(x.get(state_layout.kernel_weights()).unwrap_or(&[])),
            kx_rot: frobenius(&x[KX_ROT]),
            kr_rot: frobenius(&x[KR_ROT]),
            theta_rot: frobenius(&x[THETA_ROT]),
            theta_n_rot: frobenius(x.get(state_layout.inner_kernel_weights()).unwrap_or(&[])),
        }
    }
}

/// Running sums of the §13 metrics over the samples recorded so far.
#[derive(Debug, Clone, PartialEq)]
pub struct MetricsAccumulator {
    n_steps: u64,
    k_ss: u64,
    dt_s: f64,
    count: u64,
    count_ss: u64,
    sum_e: f64,
    max_e: f64,
    sum_e_ss: f64,
    sum_pos2: f64,
    sum_pos2_ss: f64,
    sum_e_rot: f64,
    max_e_rot: f64,
    sum_e_rot_ss: f64,
    dead_zone_count: u64,
    dead_zone_rot_count: u64,
    min_thrust: f64,
    max_thrust: f64,
    min_mg_minus_mu_z: f64,
    max_abs_roll: f64,
    max_abs_pitch: f64,
    max_abs_state: f64,
    thrust_saturated_count: u64,
    torque_saturated_count: u64,
    sum_estimate_error2_ss: f64,
    sum_estimate_error_rot2_ss: f64,
}

impl MetricsAccumulator {
    /// An empty accumulator for a run of `n_steps` steps of `dt_s`.
    pub fn new(n_steps: u64, dt_s: f64) -> Self {
        Self {
            n_steps,
            k_ss: 3 * n_steps / 4,
            dt_s,
            count: 0,
            count_ss: 0,
            sum_e: 0.0,
            max_e: 0.0,
            sum_e_ss: 0.0,
            sum_pos2: 0.0,
            sum_pos2_ss: 0.0,
            sum_e_rot: 0.0,
            max_e_rot: 0.0,
            sum_e_rot_ss: 0.0,
            dead_zone_count: 0,
            dead_zone_rot_count: 0,
            min_thrust: f64::INFINITY,
            max_thrust: f64::NEG_INFINITY,
            min_mg_minus_mu_z: f64::INFINITY,
            max_abs_roll: 0.0,
            max_abs_pitch: 0.0,
            max_abs_state: 0.0,
            thrust_saturated_count: 0,
            torque_saturated_count: 0,
            sum_estimate_error2_ss: 0.0,
            sum_estimate_error_rot2_ss: 0.0,
        }
    }

    /// First sample of the steady-state window, `k_ss = floor(3K/4)`.
    pub fn k_ss(&self) -> u64 {
        self.k_ss
    }

    /// Records sample `k` (state `x_k`, signals of `F(t_k, x_k)`), with the dead zones in force.
    pub fn record(&mut self, k: u64, x: &[f64], s: &Signals, dead_zone: f64, dead_zone_rot: f64) {
        let pos_err2 = (layout_r(x) - s.r_user).norm_squared();
        self.count += 1;
        self.sum_e += s.e_norm;
        self.max_e = self.max_e.max(s.e_norm);
        self.sum_pos2 += pos_err2;
        self.sum_e_rot += s.e_rot_norm;
        self.max_e_rot = self.max_e_rot.max(s.e_rot_norm);
        if k >= self.k_ss {
            self.count_ss += 1;
            self.sum_e_ss += s.e_norm;
            self.sum_pos2_ss += pos_err2;
            self.sum_e_rot_ss += s.e_rot_norm;
            self.sum_estimate_error2_ss += (s.f_dist - s.f_hat_n).norm_squared();
            self.sum_estimate_error_rot2_ss += (s.tau_dist - s.f_hat_n_rot).norm_squared();
        }
        if k < self.n_steps {
            self.dead_zone_count += u64::from(s.e_norm < dead_zone);
            self.dead_zone_rot_count += u64::from(s.e_rot_norm < dead_zone_rot);
            self.thrust_saturated_count += u64::from(s.thrust_saturated);
            self.torque_saturated_count += u64::from(s.torque_saturated);
        }
        self.min_thrust = self.min_thrust.min(s.u1);
        self.max_thrust = self.max_thrust.max(s.u1);
        self.min_mg_minus_mu_z = self.min_mg_minus_mu_z.min(s.mg_minus_mu_z);
        self.max_abs_roll = self.max_abs_roll.max(x[layout::ETA].abs());
        self.max_abs_pitch = self.max_abs_pitch.max(x[layout::ETA + 1].abs());
        self.max_abs_state = self.max_abs_state.max(max_abs(x));
    }

    /// Number of samples recorded.
    pub fn count(&self) -> u64 {
        self.count
    }

    /// Mean `‖e‖` so far.
    pub fn mean_error(&self) -> f64 {
        self.sum_e / self.count.max(1) as f64
    }

    /// Max `‖e‖` so far.
    pub fn max_error(&self) -> f64 {
        self.max_e
    }

    /// Mean `‖e‖` over the steady-state samples recorded so far (`None` before `k_ss`).
    pub fn steady_state_error(&self) -> Option<f64> {
        (self.count_ss > 0).then(|| self.sum_e_ss / self.count_ss as f64)
    }

    /// Time spent in the outer dead zone so far [s].
    pub fn time_in_dead_zone_s(&self) -> f64 {
        self.dt_s * self.dead_zone_count as f64
    }

    /// Time spent in the inner dead zone so far [s].
    pub fn time_in_dead_zone_rot_s(&self) -> f64 {
        self.dt_s * self.dead_zone_rot_count as f64
    }

    /// The §13 metrics of a completed run whose final state is `x_final` (laid out as `layout`);
    /// `growth` is the run's growth record for an RKHS controller (`None` for baseline and MRAC),
    /// the inner kernel term's metrics come with a layout that has inner centres.
    pub fn finish(
        &self,
        x_final: &[f64],
        layout: &StateLayout,
        horizon_s: f64,
        growth: Option<&GrowthLog>,
    ) -> FiniteMetrics {
        let n = self.count.max(1) as f64;
        let n_ss = self.count_ss.max(1) as f64;
        let g = GainNorms::of_state(x_final, layout);
        let kernel = growth.map(|log| KernelMetrics {
            n_centers_final: layout.n_centers(),
            centers_added: log.centers_added,
            last_center_added_at_s: log.last_added_at_s(),
            rms_estimate_error_n: (self.sum_estimate_error2_ss / n_ss).sqrt(),
        });
        let inner_kernel = (layout.n_centers_rot() > 0).then(|| InnerKernelMetrics {
            n_centers_rot: layout.n_centers_rot(),
            final_norm_theta_n_rot: g.theta_n_rot,
            rms_estimate_error_rot_nm: (self.sum_estimate_error_rot2_ss / n_ss).sqrt(),
        });
        FiniteMetrics {
            finite: true,
            mean_error: self.sum_e / n,
            max_error: self.max_e,
            steady_state_error: self.sum_e_ss / n_ss,
            rms_position_error_user: (self.sum_pos2 / n).sqrt(),
            rms_position_error_user_ss: (self.sum_pos2_ss / n_ss).sqrt(),
            mean_error_rot: self.sum_e_rot / n,
            max_error_rot: self.max_e_rot,
            steady_state_error_rot: self.sum_e_rot_ss / n_ss,
            time_in_dead_zone_s: self.time_in_dead_zone_s(),
            time_in_dead_zone_rot_s: self.time_in_dead_zone_rot_s(),
            min_thrust_n: self.min_thrust,
            max_thrust_n: self.max_thrust,
            min_mg_minus_mu_z: self.min_mg_minus_mu_z,
            max_abs_roll_rad: self.max_abs_roll,
            max_abs_pitch_rad: self.max_abs_pitch,
            max_abs_state: self.max_abs_state,
            final_norm_kx: g.kx,
            final_norm_kr: g.kr,
            final_norm_theta: g.theta,
            final_norm_theta_n: g.theta_n,
            final_norm_kx_rot: g.kx_rot,
            final_norm_kr_rot: g.kr_rot,
            final_norm_theta_rot: g.theta_rot,
            final_position: [x_final[0], x_final[1], x_final[2]],
            time_thrust_saturated_s: self.dt_s * self.thrust_saturated_count as f64,
            time_torque_saturated_s: self.dt_s * self.torque_saturated_count as f64,
            kernel,
            inner_kernel,
            simulated_time_s: horizon_s,
            n_steps: self.n_steps,
            wall_time_s: None,
            normalized_run_time: None,
        }
    }
}

/// `max_i |x_i|` with four independent lanes (vectorisable; the state is finite when recorded).
fn max_abs(x: &[f64]) -> f64 {
    let mut lanes = [0.0_f64; 4];
    let chunks = x.chunks_exact(4);
    let tail = chunks.remainder();
    for c in chunks {
        for (m, v) in lanes.iter_mut().zip(c) {
            *m = max_not_nan(*m, v.abs());
        }
    }
    let tail_max = tail.iter().fold(0.0_f64, |m, v| max_not_nan(m, v.abs()));
    lanes.iter().fold(tail_max, |m, &v| max_not_nan(m, v))
}

/// `m.max(a)` for a non-NaN `m` as a compare-and-select: `a` if it is larger, else `m` (so a NaN
/// `a` leaves `m`, as `f64::max` does). The same double as `f64::max` here, but it vectorises on
/// wasm, where `f64::max` is a call to `fmax` per element (wasm's `f64.max` propagates NaN).
#[inline]
fn max_not_nan(m: f64, a: f64) -> f64 {
    if a > m { a } else { m }
}

fn layout_r(x: &[f64]) -> nalgebra::Vector3<f64> {
    nalgebra::Vector3::new(x[layout::R], x[layout::R + 1], x[layout::R + 2])
}
