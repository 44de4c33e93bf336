//! A bounded, downsampled record of a run's samples (for plots and live views; a run records one
//! only when asked, see `Simulation::with_history`).
//!
//! Samples are kept every `stride` steps. When the buffer is full, every other sample is dropped
//! and the stride doubles, so memory stays bounded and the samples stay uniform in time over the
//! whole run. The adaptation and saturation flags of a sample say whether adaptation was on (a
//! clamp active) at *any* step since the previous kept sample, so a short burst is never lost by
//! the downsampling. Each sample also keeps the per-centre weight magnitudes `‖row i of Θ̂_N‖`,
//! as many as the state had centres at that step (online growth adds centres, SPEC §22).

use super::closed_loop::{Signals, StateLayout};
use super::sample::{PendingFlags, Sample};

/// Default number of samples kept.
pub const DEFAULT_CAPACITY: usize = 4096;

/// The downsampled history of one simulation.
#[derive(Debug, Clone)]
pub struct History {
    samples: Vec<Sample>,
    /// The weight magnitudes of every kept sample, one after the other.
    weights: Vec<f32>,
    /// `weights[weight_starts[i]..weight_starts[i + 1]]` belong to sample `i` (one entry more
    /// than samples).
    weight_starts: Vec<usize>,
    stride: u64,
    capacity: usize,
    /// Flags of the steps since the last kept sample.
    pending: PendingFlags,
}

impl History {
    /// An empty history keeping at most `capacity` samples (≥ 2).
    pub fn new(capacity: usize) -> Self {
        Self {
            samples: Vec::new(),
            weights: Vec::new(),
            weight_starts: vec![0],
            stride: 1,
            capacity: capacity.max(2),
            pending: PendingFlags::default(),
        }
    }

    /// Samples, oldest first.
    pub fn samples(&self) -> &[Sample] {
        &self.samples
    }

    /// Steps between kept samples.
    pub fn stride(&self) -> u64 {
        self.stride
    }

    /// Most samples kept.
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// Per-centre weight magnitudes `‖row i of Θ̂_N‖` of sample `index` (empty if none).
    pub fn center_weights(&self, index: usize) -> &[f32] {
        match (
            self.weight_starts.get(index),
            self.weight_starts.get(index + 1),
        ) {
            (Some(&a), Some(&b)) => self.weights.get(a..b).unwrap_or(&[]),
            _ => &[],
        }
    }

    /// Offers step `k` (state `x` laid out as `layout`, signals `s`); it is kept if it falls on
    /// the stride.
    pub fn offer(&mut self, k: u64, x: &[f64], s: &Signals, layout: &StateLayout) {
        self.pending.absorb(PendingFlags::of_signals(s));
        if !k.is_multiple_of(self.stride) {
            return;
        }
        self.samples
            .push(self.pending.stamp(Sample::of(k, x, s, layout)));
        self.weights
            .extend(layout.kernel_weight_norms(x).map(|w| w as f32));
        self.weight_starts.push(self.weights.len());
        if self.samples.len() >= self.capacity {
            self.compact();
        }
    }

    /// Drops the samples off the doubled stride; their flags pass to the next kept one.
    fn compact(&mut self) {
        let stride = self.stride * 2;
        let mut kept = Vec::with_capacity(self.capacity);
        let mut kept_weights = Vec::with_capacity(self.weights.len() / 2 + 1);
        let mut kept_starts = Vec::with_capacity(self.capacity + 1);
        kept_starts.push(0);
        let mut carry = PendingFlags::default();
        for (i, s) in self.samples.iter().enumerate() {
            if s.step.is_multiple_of(stride) {
                kept.push(carry.stamp(*s));
                kept_weights.extend_from_slice(self.center_weights(i));
                kept_starts.push(kept_weights.len());
            } else {
                carry.absorb(PendingFlags::of_sample(s));
            }
        }
        self.pending.absorb(carry);
        self.samples = kept;
        self.weights = kept_weights;
        self.weight_starts = kept_starts;
        self.stride = stride;
    }
}
