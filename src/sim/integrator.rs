//! Classic fixed-step fourth-order Runge–Kutta (SPEC §11), block-sparse.
//!
//! The step is split in two so a caller can read the signals of `k1 = F(t_k, x_k)` before deciding
//! to advance: [`Rk4::prime`] evaluates `k1`, [`Rk4::advance`] completes the step with it. Each step
//! then costs exactly four evaluations, and the first evaluation of the next step doubles as the
//! sample of the new state (SPEC §13).
//!
//! The state is partitioned into blocks. An evaluation may report blocks whose derivative is
//! exactly zero — and leave them unwritten; here, the adaptive gains while a dead zone is closed,
//! which are most of the state (79 % at N = 27, 97 % at N = 1000). Such a block costs nothing:
//! its stage states are `x` itself and it is not updated. The arithmetic on every other block is
//! that of (11.1), so the result equals dense RK4 with zero derivatives (`x + 0 = x`).
//!
//! The state may change length between steps (a kernel centre added online, SPEC §22):
//! [`Rk4::relayout`] takes the new partition, reusing the buffers' reserved capacity.

use std::ops::Range;

/// Bit `b` set: the derivative of block `b` is exactly zero and was not written.
pub type ZeroBlocks = u32;

/// Stage buffers of RK4, allocated once for a state length and block partition.
#[derive(Debug, Clone, Default)]
pub struct Rk4 {
    blocks: Vec<Range<usize>>,
    k: [Vec<f64>; 4],
    zero: [ZeroBlocks; 4],
    stage: Vec<f64>,
    /// Bit `b` set: block `b` of `stage` currently equals block `b` of `x`.
    stage_is_x: ZeroBlocks,
}

impl Rk4 {
    /// Buffers for states of length `n`, one block.
    pub fn new(n: usize) -> Self {
        Self::with_blocks(std::iter::once(0..n).collect())
    }

    /// Buffers for a state partitioned into contiguous `blocks` (at most 32, covering `0..n`).
    pub fn with_blocks(blocks: Vec<Range<usize>>) -> Self {
        let n = blocks.last().map_or(0, |b| b.end);
        Self::with_blocks_and_capacity(blocks, n)
    }

    /// [`Rk4::with_blocks`] with room for states up to `capacity` long, so that a later
    /// [`Rk4::relayout`] within it does not allocate.
    pub fn with_blocks_and_capacity(blocks: Vec<Range<usize>>, capacity: usize) -> Self {
        debug_assert!(blocks.len() <= 32);
        debug_assert!(blocks.windows(2).all(|w| w[0].end == w[1].start));
        let n = blocks.last().map_or(0, |b| b.end);
        let buffer = || {
            let mut v = Vec::with_capacity(capacity.max(n));
            v.resize(n, 0.0);
            v
        };
        Self {
            blocks,
            k: std::array::from_fn(|_| buffer()),
            zero: [0; 4],
            stage: buffer(),
            stage_is_x: 0,
        }
    }

    /// Takes a new partition of a state whose length changed between steps: the buffers are
    /// resized in place and nothing is remembered of the old layout. [`Rk4::prime`] comes next.
    pub fn relayout(&mut self, blocks: Vec<Range<usize>>) {
        debug_assert!(blocks.len() <= 32);
        debug_assert!(blocks.windows(2).all(|w| w[0].end == w[1].start));
        let n = blocks.last().map_or(0, |b| b.end);
        for k in &mut self.k {
            k.resize(n, 0.0);
        }
        self.stage.resize(n, 0.0);
        self.blocks = blocks;
        self.zero = [0; 4];
        self.stage_is_x = 0;
    }

    fn len(&self) -> usize {
        self.stage.len()
    }

    /// `k1 = F(t, x)`; returns what `f` returns (the signals at `(t, x)`).
    ///
    /// `f(t, x, dx)` writes the derivative and returns its signals; `zero(&signals)` names the
    /// blocks it left unwritten because their derivative is exactly zero.
    pub fn prime<S>(
        &mut self,
        t: f64,
        x: &[f64],
        mut f: impl FnMut(f64, &[f64], &mut [f64]) -> S,
        zero: impl Fn(&S) -> ZeroBlocks,
    ) -> S {
        if self.len() != x.len() {
            *self = Self::new(x.len());
        }
        let s = f(t, x, &mut self.k[0]);
        self.zero[0] = zero(&s);
        s
    }

    /// Forms `stage = x + a·k_j` block by block; a zero block of `k_j` leaves `stage = x` there.
    fn form_stage(&mut self, x: &[f64], a: f64, j: usize) {
        for (b, range) in self.blocks.iter().enumerate() {
            let bit = 1 << b;
            if self.zero[j] & bit != 0 {
                if self.stage_is_x & bit == 0 {
                    self.stage[range.clone()].copy_from_slice(&x[range.clone()]);
                    self.stage_is_x |= bit;
                }
            } else {
                let (out, xs, ks) = (
                    &mut self.stage[range.clone()],
                    &x[range.clone()],
                    &self.k[j][range.clone()],
                );
                for ((o, &xi), &ki) in out.iter_mut().zip(xs).zip(ks) {
                    *o = xi + a * ki;
                }
                self.stage_is_x &= !bit;
            }
        }
    }

    /// Completes step (11.1) in place from the primed `k1`:
    /// `k2 = F(t + dt/2, x + dt/2 k1)`, `k3 = F(t + dt/2, x + dt/2 k2)`, `k4 = F(t + dt, x + dt k3)`,
    /// `x ← x + (dt/6)(k1 + 2k2 + 2k3 + k4)`.
    pub fn advance<S>(
        &mut self,
        t: f64,
        dt: f64,
        x: &mut [f64],
        mut f: impl FnMut(f64, &[f64], &mut [f64]) -> S,
        zero: impl Fn(&S) -> ZeroBlocks,
    ) {
        debug_assert_eq!(self.len(), x.len(), "prime() before advance()");
        let half = 0.5 * dt;
        for (j, (a, tj)) in [(half, t + half), (half, t + half), (dt, t + dt)]
            .into_iter()
            .enumerate()
        {
            self.form_stage(x, a, j);
            let s = f(tj, &self.stage, &mut self.k[j + 1]);
            self.zero[j + 1] = zero(&s);
        }
        let sixth = dt / 6.0;
        let [k1, k2, k3, k4] = &self.k;
        for (b, range) in self.blocks.iter().enumerate() {
            let bit = 1 << b;
            let live = [0, 1, 2, 3].map(|j| self.zero[j] & bit == 0);
            if live == [false; 4] {
                continue;
            }
            let xs = &mut x[range.clone()];
            if live == [true; 4] {
                let ks = k1[range.clone()]
                    .iter()
                    .zip(&k2[range.clone()])
                    .zip(&k3[range.clone()])
                    .zip(&k4[range.clone()]);
                for (xi, (((&a, &b), &c), &d)) in xs.iter_mut().zip(ks) {
                    *xi += sixth * (a + 2.0 * b + 2.0 * c + d);
                }
            } else {
                // Some stages are zero on this block: the same sum with those terms left out.
                let k = [k1, k2, k3, k4];
                for (i, xi) in range.clone().zip(xs.iter_mut()) {
                    let term = |j: usize, w: f64| if live[j] { w * k[j][i] } else { 0.0 };
                    *xi += sixth * (term(0, 1.0) + term(1, 2.0) + term(2, 2.0) + term(3, 1.0));
                }
            }
            self.stage_is_x &= !bit;
        }
    }

    /// One whole step; returns what `f` returned for stage 1.
    pub fn step<S>(
        &mut self,
        t: f64,
        dt: f64,
        x: &mut [f64],
        mut f: impl FnMut(f64, &[f64], &mut [f64]) -> S,
        zero: impl Fn(&S) -> ZeroBlocks,
    ) -> S {
        let first = self.prime(t, x, &mut f, &zero);
        self.advance(t, dt, x, f, zero);
        first
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ẋ = A x on two blocks where block 1 is declared zero whenever x[0] > 0.5.
    fn rhs(_t: f64, x: &[f64], dx: &mut [f64]) -> bool {
        dx[0] = -x[0] + 0.3 * x[2];
        dx[1] = x[0] * x[0];
        let frozen = x[0] > 0.5;
        if !frozen {
            dx[2] = -2.0 * x[2] + x[1];
            dx[3] = 0.1;
        }
        frozen
    }

    #[test]
    fn block_sparse_step_equals_dense_step() {
        let dense = |t: f64, x: &[f64], dx: &mut [f64]| {
            let frozen = rhs(t, x, dx);
            if frozen {
                dx[2] = 0.0;
                dx[3] = 0.0;
            }
        };
        for x0 in [0.2, 0.5000001, 0.9] {
            let mut a = vec![x0, 0.1, -0.4, 2.0];
            let mut b = a.clone();
            let mut sparse = Rk4::with_blocks(vec![0..2, 2..4]);
            let mut plain = Rk4::new(4);
            for k in 0..50 {
                let t = k as f64 * 0.01;
                sparse.step(
                    t,
                    0.01,
                    &mut a,
                    rhs,
                    |&frozen| if frozen { 0b10 } else { 0 },
                );
                plain.step(t, 0.01, &mut b, dense, |_| 0);
                assert_eq!(a, b, "x0 = {x0}, step {k}");
            }
        }
    }
}
