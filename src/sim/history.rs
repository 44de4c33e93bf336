//! A bounded, downsampled record of a run's samples (for plots and live views; a run records one
//! only when asked, see `Simulation::with_history`).
//!
//! Samples are kept every `stride` steps. When the buffer is full, every other sample is dropped
//! and the stride doubles, so memory stays bounded and the samples stay uniform in time over the
//! whole run. The adaptation and saturation flags of a sample say whether adaptation was on (a
//! clamp active) at *any* step since the previous kept sample, so a short burst is never lost by
//! the downsampling. Each sample also keeps the per-centre weight magnitudes `‖row i of Θ̂_N‖`,
//! as many as the state had centres at that step (online growth adds centres, SPEC §22).
//!
//! For the plots only, each kept sample also carries an [`Envelope`]: the smallest and largest
//! `‖e‖` (6.5) and `‖e_ω‖` (9.5) of every step since the previous kept sample, so a one-step
//! spike dropped by the thinning is still drawn. The samples themselves stay the exact steps on
//! the stride (what the CSV export writes, identical to `run --series` at that stride).

use super::closed_loop::{Signals, StateLayout};
use super::sample::{PendingFlags, Sample};

/// The range `[min, max]` of the error norms over the steps a kept sample stands for (its own
/// step and those dropped since the previous kept sample).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Envelope {
    /// `[min, max]` of `‖e‖` (6.5).
    pub e_norm: [f64; 2],
    /// `[min, max]` of `‖e_ω‖` (9.5) [rad/s].
    pub e_rot_norm: [f64; 2],
}

impl Envelope {
    /// The envelope of one step.
    fn of(e_norm: f64, e_rot_norm: f64) -> Self {
        Self {
            e_norm: [e_norm; 2],
            e_rot_norm: [e_rot_norm; 2],
        }
    }

    /// Widens to cover `other` too. A NaN is kept (`f64::min`/`max` would drop it): a plot must
    /// not hide that a step was not finite.
    fn absorb(&mut self, other: &Self) {
        fn widen(a: &mut [f64; 2], b: [f64; 2]) {
            let nan = a[0].is_nan() || b[0].is_nan() || a[1].is_nan() || b[1].is_nan();
            *a = if nan {
                [f64::NAN; 2]
            } else {
                [a[0].min(b[0]), a[1].max(b[1])]
            };
        }
        widen(&mut self.e_norm, other.e_norm);
        widen(&mut self.e_rot_norm, other.e_rot_norm);
    }
}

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
    /// The envelope of every kept sample (as many as samples).
    envelopes: Vec<Envelope>,
    /// The envelope of the steps since the last kept sample.
    pending_envelope: Option<Envelope>,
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
            envelopes: Vec::new(),
            pending_envelope: None,
        }
    }

    /// The envelope of each sample, for plots: as many as [`History::samples`].
    pub fn envelopes(&self) -> &[Envelope] {
        &self.envelopes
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
        let step = Envelope::of(s.e_norm, s.e_rot_norm);
        let envelope = match self.pending_envelope.as_mut() {
            Some(e) => {
                e.absorb(&step);
                *e
            }
            None => step,
        };
        if !k.is_multiple_of(self.stride) {
            self.pending_envelope = Some(envelope);
            return;
        }
        self.pending_envelope = None;
        self.envelopes.push(envelope);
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
        let mut kept_envelopes = Vec::with_capacity(self.capacity);
        let mut carry = PendingFlags::default();
        let mut carry_envelope: Option<Envelope> = None;
        for (i, s) in self.samples.iter().enumerate() {
            let mut envelope = self
                .envelopes
                .get(i)
                .copied()
                .unwrap_or_else(|| Envelope::of(s.e_norm, s.e_rot_norm));
            if let Some(c) = carry_envelope.take() {
                envelope.absorb(&c);
            }
            if s.step.is_multiple_of(stride) {
                kept.push(carry.stamp(*s));
                kept_weights.extend_from_slice(self.center_weights(i));
                kept_starts.push(kept_weights.len());
                kept_envelopes.push(envelope);
            } else {
                carry.absorb(PendingFlags::of_sample(s));
                carry_envelope = Some(envelope);
            }
        }
        self.pending.absorb(carry);
        if let Some(c) = carry_envelope {
            match self.pending_envelope.as_mut() {
                Some(e) => e.absorb(&c),
                None => self.pending_envelope = Some(c),
            }
        }
        self.envelopes = kept_envelopes;
        self.samples = kept;
        self.weights = kept_weights;
        self.weight_starts = kept_starts;
        self.stride = stride;
    }
}
