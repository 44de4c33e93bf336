//! A non-parametric adaptive term `Θ̂ᵀ k(x)` in the RKHS of a kernel (SPEC §7, §19): the outer
//! loop's term over the velocity `v` (6.7) and the inner loop's over the body rates `ω` (§20) are
//! two values of [`RkhsTerm`].
//!
//! With a compactly supported kernel (the Wendland functions) only the centres within one length
//! scale of `x` contribute: [`RkhsTerm::kernel_vector_sparse`] lists those ("active") centres and
//! everything downstream multiplies only them. A uniform grid over the centres
//! ([`grid::CenterGrid`], for `N ≥ 64`) finds the candidates without checking all `N`, so one
//! evaluation costs `O(n_active)` for `k(x)` and `Θ̂ᵀ k(x)`, plus `O(N · n_active)` for
//! `K⁻¹ k(x)` — only while the dead zone is open. With a global kernel (Gaussian, inverse
//! multiquadric) every centre is active: there is no grid and no support test (a dense path,
//! `O(N)` and `O(N²)`).
//!
//! Online growth (§22) appends centres with the bordered inverse of [`bordered`]; a centre moved by
//! hand updates `K⁻¹` in `O(N²)` ([`moved`]).

pub mod bordered;
pub mod diagnostics;
pub mod gram;
pub mod grid;
pub mod kernel;
pub mod layout;
pub mod moved;
pub mod spectrum;
pub mod staged;

use gram::{Gram, GramError};
use grid::CenterGrid;
use kernel::Kernel;
use nalgebra::{DVector, Vector3};

/// Largest number of centres supported ([`crate::limits::CENTERS`]): `K⁻¹` is dense (`N²`
/// doubles: 32 MB at 2000) and its Cholesky inverse costs `O(N³)` at start-up (≈1 s at 2000
/// here); a centre move updates it in `O(N²)` ([`moved`]).
pub const MAX_CENTERS: usize = crate::limits::CENTERS.max as usize;

/// One entry of `k(v)` that can be nonzero: centre index and kernel value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActiveCenter {
    /// Index `i` of the centre.
    pub index: usize,
    /// `𝔎(v, ξ_i)` (> 0 for a compactly supported kernel; a global kernel lists every centre).
    pub value: f64,
}

/// Centres, length scale, kernel and Gram inverse of a kernel term.
#[derive(Debug, Clone)]
pub struct RkhsTerm {
    centers: Vec<Vector3<f64>>,
    length_scale: f64,
    kernel: Kernel,
    gram: Gram,
    /// Only for a compactly supported kernel (a global kernel has every centre active).
    grid: Option<CenterGrid>,
    /// Centre moves so far ([`moved`]; picks the column its drift check rotates through).
    moves: u64,
}

impl RkhsTerm {
    /// Builds `K` and `K⁻¹` for the centres (SPEC §7.4) with the kernel `W` of §19.
    pub fn new(
        centers: Vec<Vector3<f64>>,
        length_scale: f64,
        kernel: Kernel,
    ) -> Result<Self, GramError> {
        let gram = Gram::new(&centers, length_scale, kernel)?;
        Ok(Self::from_gram(centers, length_scale, kernel, gram))
    }

    /// The term of `centers` with a Gram matrix already built for them (a
    /// [`staged::GramBuild`] run to the end): the same term as [`RkhsTerm::new`].
    pub fn from_gram(
        centers: Vec<Vector3<f64>>,
        length_scale: f64,
        kernel: Kernel,
        gram: Gram,
    ) -> Self {
        debug_assert_eq!(gram.len(), centers.len());
        let grid = Self::grid_for(&centers, length_scale, kernel);
        Self {
            centers,
            length_scale,
            kernel,
            gram,
            grid,
            moves: 0,
        }
    }

    fn grid_for(centers: &[Vector3<f64>], length_scale: f64, kernel: Kernel) -> Option<CenterGrid> {
        if kernel.is_compactly_supported() {
            CenterGrid::new(centers, length_scale)
        } else {
            None
        }
    }

    /// Centres `ξ_i` [m/s].
    pub fn centers(&self) -> &[Vector3<f64>] {
        &self.centers
    }

    /// Number of centres `N`.
    pub fn len(&self) -> usize {
        self.centers.len()
    }

    /// Whether there are no centres (never true for a constructed term).
    pub fn is_empty(&self) -> bool {
        self.centers.is_empty()
    }

    /// Length scale `ℓ` (in the units of the kernel input: m/s outside, rad/s inside).
    pub fn length_scale(&self) -> f64 {
        self.length_scale
    }

    /// The kernel `W` (SPEC §19).
    pub fn kernel(&self) -> Kernel {
        self.kernel
    }

    /// `K` and `K⁻¹`.
    pub fn gram(&self) -> &Gram {
        &self.gram
    }

    /// The entries of `k(v)` (SPEC eq. 7.3) that can be nonzero, in centre order, written into
    /// `out`: with a compactly supported kernel the centres within one length scale of `v` (a
    /// centre at `σ` within rounding of 1 has `W < 1e−60` and may be left out), with a global
    /// kernel every centre.
    #[inline]
    pub fn kernel_vector_sparse(&self, v: &Vector3<f64>, out: &mut Vec<ActiveCenter>) {
        out.clear();
        let kernel = self.kernel;
        let ell = self.length_scale;
        if !kernel.is_compactly_supported() {
            out.extend(
                self.centers
                    .iter()
                    .enumerate()
                    .map(|(index, c)| ActiveCenter {
                        index,
                        value: kernel.value((v - c).norm() / ell),
                    }),
            );
            return;
        }
        let l2 = ell * ell;
        let value_at = |c: &Vector3<f64>| {
            let d2 = (v - c).norm_squared();
            if d2 < l2 {
                kernel.value(d2.sqrt() / ell)
            } else {
                0.0
            }
        };
        match &self.grid {
            Some(grid) => {
                // The candidates inside the support, then in index order: only the active ones
                // are sorted (a few tens, where the 3×3×3 cells hold several times as many).
                grid.for_each_candidate(v, |index| {
                    let value = value_at(&self.centers[index]);
                    if value > 0.0 {
                        out.push(ActiveCenter { index, value });
                    }
                });
                out.sort_unstable_by_key(|a| a.index);
            }
            None => {
                for (index, c) in self.centers.iter().enumerate() {
                    let value = value_at(c);
                    if value > 0.0 {
                        out.push(ActiveCenter { index, value });
                    }
                }
            }
        }
    }

    /// `Θ̂ᵀ k(v)` for the weights `theta` (row-major `N×3`, row `i` = centre `i`) and the active
    /// entries of `k(v)`: the learned function at `v` (23.1, 23.2).
    #[inline]
    pub fn weighted_sum(theta: &[f64], active: &[ActiveCenter]) -> Vector3<f64> {
        let mut out = Vector3::zeros();
        for a in active {
            let row = &theta[3 * a.index..3 * a.index + 3];
            out.x += row[0] * a.value;
            out.y += row[1] * a.value;
            out.z += row[2] * a.value;
        }
        out
    }

    /// `k(v)` as a dense vector (SPEC eq. 7.3).
    pub fn kernel_vector(&self, v: &Vector3<f64>) -> DVector<f64> {
        let mut active = Vec::new();
        self.kernel_vector_sparse(v, &mut active);
        let mut k = DVector::zeros(self.len());
        for a in &active {
            k[a.index] = a.value;
        }
        k
    }

    /// `w = K⁻¹ k(v)` from the sparse `k(v)`: only the columns of `K⁻¹` of active centres are read.
    ///
    /// Each `w_i` is summed in the order of `active`, `w_i = ((0 + K⁻¹_{i,a₀} k_{a₀}) + K⁻¹_{i,a₁}
    /// k_{a₁}) + …`, the order of a column-at-a-time loop, so the result is the same double
    /// whatever the grouping below. The columns are contiguous slices of the column-major
    /// inverse, taken four at a time: one pass over `w` per four columns (a quarter of the loads
    /// and stores of `w`), a loop without bounds checks that the compiler vectorises (SSE2,
    /// wasm `simd128`). Rust never contracts `a·b + c` into a fused multiply-add, so the
    /// vectorised sums round as the scalar ones.
    #[inline]
    pub fn gram_weights(&self, active: &[ActiveCenter], w: &mut [f64]) {
        w.fill(0.0);
        let n = self.gram.inverse.nrows();
        let inv = self.gram.inverse.as_slice();
        debug_assert_eq!(w.len(), n);
        let column = |a: &ActiveCenter| (&inv[a.index * n..(a.index + 1) * n], a.value);
        let mut groups = active.chunks_exact(4);
        for group in &mut groups {
            let [(c0, k0), (c1, k1), (c2, k2), (c3, k3)] = [
                column(&group[0]),
                column(&group[1]),
                column(&group[2]),
                column(&group[3]),
            ];
            for ((((wi, &x0), &x1), &x2), &x3) in w.iter_mut().zip(c0).zip(c1).zip(c2).zip(c3) {
                *wi = *wi + x0 * k0 + x1 * k1 + x2 * k2 + x3 * k3;
            }
        }
        for a in groups.remainder() {
            let (c, k) = column(a);
            for (wi, &x) in w.iter_mut().zip(c) {
                *wi += x * k;
            }
        }
    }

    /// `K⁻¹ k(v)` as a dense vector.
    pub fn gram_weights_dense(&self, v: &Vector3<f64>) -> DVector<f64> {
        let mut active = Vec::new();
        self.kernel_vector_sparse(v, &mut active);
        let mut w = DVector::zeros(self.len());
        self.gram_weights(&active, w.as_mut_slice());
        w
    }

    /// Squared power function `P_N(x)² = max(0, 1 − k(x)ᵀ K⁻¹ k(x))` (SPEC eq. 7.10), from the
    /// active centres only.
    pub fn power_function_squared(&self, x: &Vector3<f64>, active: &mut Vec<ActiveCenter>) -> f64 {
        self.schur_complement(x, active).max(0.0)
    }

    /// Appends a centre with the Gram matrix and inverse of the grown set (see
    /// [`bordered`]); rebuilds the grid.
    fn push_center(&mut self, center: Vector3<f64>, gram: Gram) {
        self.centers.push(center);
        self.gram = gram;
        self.grid = Self::grid_for(&self.centers, self.length_scale, self.kernel);
    }

    /// Room for `additional` more centres without reallocating the centre list.
    pub fn reserve(&mut self, additional: usize) {
        self.centers.reserve(additional);
    }
}
