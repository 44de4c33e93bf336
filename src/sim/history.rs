//! A bounded, downsampled record of what the app plots.
//!
//! Samples are kept every `stride` steps. When the buffer is full, every other sample is dropped
//! and the stride doubles, so memory stays bounded and the samples stay uniform in time over the
//! whole run. The dead-zone flags of a sample say whether adaptation was on at *any* step since the
//! previous kept sample, so a short burst of adaptation is never lost by the downsampling.

use super::closed_loop::{Signals, layout};
use super::metrics::GainNorms;
use nalgebra::Vector3;

/// Default number of samples kept.
pub const DEFAULT_CAPACITY: usize = 4096;

/// One recorded sample (SI units; NED frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HistorySample {
    /// Step index `k`.
    pub step: u64,
    /// `t_k` [s].
    pub t_s: f64,
    /// `‖e‖` (mixed m, m/s).
    pub e_norm: f64,
    /// `‖e_ω‖` [rad/s].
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
    /// `η` [rad].
    pub euler_rad: Vector3<f64>,
    /// `u1` [N].
    pub thrust_n: f64,
    /// `f(t)` [N].
    pub disturbance_n: f64,
    /// Frobenius norms of the adaptive gains.
    pub gains: GainNorms,
    /// Outer adaptation was on at some step since the previous sample.
    pub adapt: bool,
    /// Inner adaptation was on at some step since the previous sample.
    pub adapt_rot: bool,
}

/// The downsampled history of one simulation.
#[derive(Debug, Clone)]
pub struct History {
    samples: Vec<HistorySample>,
    weights: Vec<f32>,
    n_centers: usize,
    stride: u64,
    capacity: usize,
    pending_adapt: bool,
    pending_adapt_rot: bool,
}

impl History {
    /// An empty history for `n_centers` centres keeping at most `capacity` samples (≥ 2).
    pub fn new(n_centers: usize, capacity: usize) -> Self {
        Self {
            samples: Vec::new(),
            weights: Vec::new(),
            n_centers,
            stride: 1,
            capacity: capacity.max(2),
            pending_adapt: false,
            pending_adapt_rot: false,
        }
    }

    /// Samples, oldest first.
    pub fn samples(&self) -> &[HistorySample] {
        &self.samples
    }

    /// Steps between kept samples.
    pub fn stride(&self) -> u64 {
        self.stride
    }

    /// Per-centre weight magnitudes `‖row i of Θ̂_N‖` of sample `index`.
    pub fn center_weights(&self, index: usize) -> &[f32] {
        let n = self.n_centers;
        self.weights.get(index * n..(index + 1) * n).unwrap_or(&[])
    }

    /// Offers step `k`; it is kept if it falls on the stride.
    pub fn offer(&mut self, k: u64, x: &[f64], s: &Signals) {
        self.pending_adapt |= s.outer_adapting;
        self.pending_adapt_rot |= s.inner_adapting;
        if !k.is_multiple_of(self.stride) {
            return;
        }
        let v3 = |at: usize| Vector3::new(x[at], x[at + 1], x[at + 2]);
        self.samples.push(HistorySample {
            step: k,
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
            thrust_n: s.u1,
            disturbance_n: s.disturbance_n,
            gains: GainNorms::of_state(x),
            adapt: self.pending_adapt,
            adapt_rot: self.pending_adapt_rot,
        });
        let theta_n = x.get(layout::THETA_N..).unwrap_or(&[]);
        self.weights.extend(
            theta_n
                .chunks_exact(3)
                .map(|w| (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt() as f32),
        );
        self.pending_adapt = false;
        self.pending_adapt_rot = false;
        if self.samples.len() >= self.capacity {
            self.compact();
        }
    }

    /// Drops the samples off the doubled stride; their dead-zone flags pass to the next kept one.
    fn compact(&mut self) {
        let stride = self.stride * 2;
        let n = self.n_centers;
        let mut kept = Vec::with_capacity(self.capacity);
        let mut kept_weights = Vec::with_capacity(self.capacity * n);
        let (mut carry, mut carry_rot) = (false, false);
        for (i, s) in self.samples.iter().enumerate() {
            carry |= s.adapt;
            carry_rot |= s.adapt_rot;
            if s.step.is_multiple_of(stride) {
                kept.push(HistorySample {
                    adapt: carry,
                    adapt_rot: carry_rot,
                    ..*s
                });
                kept_weights.extend_from_slice(&self.weights[i * n..(i + 1) * n]);
                carry = false;
                carry_rot = false;
            }
        }
        self.pending_adapt |= carry;
        self.pending_adapt_rot |= carry_rot;
        self.samples = kept;
        self.weights = kept_weights;
        self.stride = stride;
    }
}
