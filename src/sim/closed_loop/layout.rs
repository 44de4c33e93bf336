//! Offsets of the closed-loop state vector (SPEC §10.1) and its partition into the blocks of the
//! block-sparse integrator.
//!
//! The first [`BASE_LEN`] components have fixed offsets (the constants below); the kernel weights
//! `Θ̂_N` follow, `3N` of them, then the inner-loop kernel weights `Θ̂_N,rot`, `3N_rot` of them
//! (SPEC §20; `N_rot = 0` when that term is off). The variable part is a [`StateLayout`] value, so
//! every reader asks it for ranges instead of assuming a length: `N` grows between steps when
//! centres are added online (SPEC §22), which shifts `Θ̂_N,rot`.

use crate::integrator::ZeroBlocks;
use std::ops::Range;

/// Position `r` [m] (NED).
pub const R: usize = 0;
/// Velocity `v` [m/s] (NED).
pub const V: usize = 3;
/// Euler angles `η = [φ, θ, ψ]` [rad].
pub const ETA: usize = 6;
/// Body rates `ω` [rad/s].
pub const OMEGA: usize = 9;
/// Outer reference position `r_ref` [m].
pub const R_REF: usize = 12;
/// Outer reference velocity `v_ref` [m/s].
pub const V_REF: usize = 15;
/// Integral state `ξ = ∫(r_ref − r_u)` [m·s].
pub const XI: usize = 18;
/// Attitude filter output `η_c` [rad].
pub const ETA_C: usize = 21;
/// Attitude filter derivative `η̇_c` [rad/s].
pub const ETA_C_DOT: usize = 24;
/// Rate filter output `ω_c` [rad/s].
pub const OMEGA_C: usize = 27;
/// Rate filter derivative `ω̇_c` [rad/s²].
pub const OMEGA_C_DOT: usize = 30;
/// Inner reference `ω_ref` [rad/s].
pub const OMEGA_REF: usize = 33;
/// Integral state `ζ = ∫(ω − ω_ref)` [rad].
pub const ZETA: usize = 36;
/// `K̂_x`, 6×3 row-major.
pub const KX: Range<usize> = 39..57;
/// `K̂_r`, 3×3.
pub const KR: Range<usize> = 57..66;
/// `Θ̂`, 3×3.
pub const THETA: Range<usize> = 66..75;
/// `K̂_x,rot`, 3×3.
pub const KX_ROT: Range<usize> = 75..84;
/// `K̂_r,rot`, 3×3.
pub const KR_ROT: Range<usize> = 84..93;
/// `Θ̂_rot`, 3×3.
pub const THETA_ROT: Range<usize> = 93..102;
/// Start of `Θ̂_N` (N×3 row-major, row i = centre i).
pub const THETA_N: usize = 102;
/// First adaptive state.
pub const ADAPTIVE: usize = 39;
/// Length without the kernel weights.
pub const BASE_LEN: usize = 102;

/// The blocks of the state, in state order: what the block-sparse integrator may skip while a
/// dead zone holds their derivative at exactly zero.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Block {
    /// Plant, reference models, filters and integrals (offsets 0..39): always moving.
    Dynamics,
    /// Outer gains `K̂_x, K̂_r, Θ̂` (6.11)–(6.13): zero while `‖e‖ < d`.
    OuterGains,
    /// Inner gains `K̂_x,rot, K̂_r,rot, Θ̂_rot` (9.11): zero while `‖e_ω‖ < d_rot`.
    InnerGains,
    /// Kernel weights `Θ̂_N` (6.15): zero while `‖e‖ < d`.
    KernelWeights,
    /// Inner-loop kernel weights `Θ̂_N,rot` (20.4): zero while `‖e_ω‖ < d_rot`.
    InnerKernelWeights,
}

impl Block {
    /// Every block, in state order (the order of [`StateLayout::blocks`]).
    pub const ALL: [Self; 5] = [
        Self::Dynamics,
        Self::OuterGains,
        Self::InnerGains,
        Self::KernelWeights,
        Self::InnerKernelWeights,
    ];

    /// This block's bit in a [`ZeroBlocks`] set (its position in [`Block::ALL`]).
    pub const fn bit(self) -> ZeroBlocks {
        1 << self as u32
    }
}

/// The layout of one model's state: the fixed offsets above, `3N` kernel weights and `3N_rot`
/// inner-loop kernel weights.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StateLayout {
    n_centers: usize,
    n_centers_rot: usize,
}

impl StateLayout {
    /// The layout for `n_centers` kernel centres and `n_centers_rot` inner-loop centres.
    pub const fn new(n_centers: usize, n_centers_rot: usize) -> Self {
        Self {
            n_centers,
            n_centers_rot,
        }
    }

    /// Number of kernel centres `N`.
    pub const fn n_centers(&self) -> usize {
        self.n_centers
    }

    /// Number of inner-loop kernel centres `N_rot`.
    pub const fn n_centers_rot(&self) -> usize {
        self.n_centers_rot
    }

    /// Length of the state, `102 + 3N + 3N_rot`.
    pub const fn state_len(&self) -> usize {
        BASE_LEN + 3 * self.n_centers + 3 * self.n_centers_rot
    }

    /// `Θ̂_N`, all rows.
    pub const fn kernel_weights(&self) -> Range<usize> {
        THETA_N..THETA_N + 3 * self.n_centers
    }

    /// `Θ̂_N,rot`, all rows: after `Θ̂_N`, at `102 + 3N` (SPEC §20).
    pub const fn inner_kernel_weights(&self) -> Range<usize> {
        let start = THETA_N + 3 * self.n_centers;
        start..start + 3 * self.n_centers_rot
    }

    /// Row `i` of `Θ̂_N` (the weights of centre `i`, one per output channel), if it exists.
    pub fn kernel_weight_row(&self, i: usize) -> Option<Range<usize>> {
        (i < self.n_centers).then(|| THETA_N + 3 * i..THETA_N + 3 * i + 3)
    }

    /// Row `i` of `Θ̂_N,rot` (the weights of inner centre `i`), if it exists.
    pub fn inner_kernel_weight_row(&self, i: usize) -> Option<Range<usize>> {
        let start = self.inner_kernel_weights().start + 3 * i;
        (i < self.n_centers_rot).then(|| start..start + 3)
    }

    /// The same layout with one more kernel centre: the zero row of a centre added online goes
    /// in at [`StateLayout::inner_kernel_weights`]`().start` (SPEC §22).
    pub const fn with_one_more_center(&self) -> Self {
        Self::new(self.n_centers + 1, self.n_centers_rot)
    }

    /// `‖row i of Θ̂_N‖` for every centre `i` of the state `x`: the magnitude of centre `i`'s
    /// learned weights (one implementation for the history, the read model and the views).
    pub fn kernel_weight_norms<'a>(&self, x: &'a [f64]) -> impl Iterator<Item = f64> + 'a {
        x.get(self.kernel_weights())
            .unwrap_or(&[])
            .chunks_exact(3)
            .map(|w| (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt())
    }

    /// The state range of one block.
    pub fn block(&self, block: Block) -> Range<usize> {
        match block {
            Block::Dynamics => 0..ADAPTIVE,
            Block::OuterGains => KX.start..THETA.end,
            Block::InnerGains => KX_ROT.start..THETA_ROT.end,
            Block::KernelWeights => self.kernel_weights(),
            Block::InnerKernelWeights => self.inner_kernel_weights(),
        }
    }

    /// The ranges of [`Block::ALL`], in order: contiguous and covering the state.
    pub fn blocks(&self) -> Vec<Range<usize>> {
        Block::ALL.iter().map(|&b| self.block(b)).collect()
    }
}

impl StateLayout {
    /// Human-readable name of the state component at `offset` (for divergence reports):
    /// `Kr_rot[4]`, `Theta_N[7]` (row-major: centre 2, channel 1), `Theta_N_rot[0]`.
    pub fn component_name(&self, offset: usize) -> String {
        const BLOCKS: [(&str, usize, usize); 19] = [
            ("r", 0, 3),
            ("v", 3, 3),
            ("eta", 6, 3),
            ("omega", 9, 3),
            ("r_ref", 12, 3),
            ("v_ref", 15, 3),
            ("xi", 18, 3),
            ("eta_c", 21, 3),
            ("eta_c_dot", 24, 3),
            ("omega_c", 27, 3),
            ("omega_c_dot", 30, 3),
            ("omega_ref", 33, 3),
            ("zeta", 36, 3),
            ("Kx", 39, 18),
            ("Kr", 57, 9),
            ("Theta", 66, 9),
            ("Kx_rot", 75, 9),
            ("Kr_rot", 84, 9),
            ("Theta_rot", 93, 9),
        ];
        let variable = [
            ("Theta_N", self.kernel_weights()),
            ("Theta_N_rot", self.inner_kernel_weights()),
        ];
        let fixed = BLOCKS
            .iter()
            .map(|&(name, start, len)| (name, start..start + len));
        fixed
            .chain(variable)
            .find(|(_, range)| range.contains(&offset))
            .map_or_else(
                || format!("x[{offset}]"),
                |(name, range)| format!("{name}[{}]", offset - range.start),
            )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocks_are_contiguous_and_cover_the_state() {
        for (n, n_rot) in [(0, 0), (1, 0), (27, 0), (0, 27), (5, 8)] {
            let layout = StateLayout::new(n, n_rot);
            let blocks = layout.blocks();
            assert_eq!(blocks[0].start, 0);
            assert!(blocks.windows(2).all(|w| w[0].end == w[1].start));
            assert_eq!(blocks.last().map(|b| b.end), Some(layout.state_len()));
        }
        assert_eq!(StateLayout::new(2, 0).kernel_weight_row(1), Some(105..108));
        assert_eq!(StateLayout::new(2, 0).kernel_weight_row(2), None);
        assert_eq!(
            StateLayout::new(2, 3).inner_kernel_weight_row(0),
            Some(108..111)
        );
        assert_eq!(StateLayout::new(2, 3).inner_kernel_weight_row(3), None);
    }

    #[test]
    fn component_names_follow_the_layout() {
        let layout = StateLayout::new(2, 1);
        assert_eq!(layout.component_name(0), "r[0]");
        assert_eq!(layout.component_name(101), "Theta_rot[8]");
        assert_eq!(layout.component_name(107), "Theta_N[5]");
        assert_eq!(layout.component_name(108), "Theta_N_rot[0]");
        assert_eq!(layout.component_name(111), "x[111]");
    }
}
