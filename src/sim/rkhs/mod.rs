//! The non-parametric adaptive term `Θ̂_Nᵀ k(v)` in the RKHS of the Wendland kernel (SPEC §7).
//!
//! The kernel input is the vehicle velocity `v` (3-D). Because the kernel has compact support, only
//! the centres within one length scale of `v` contribute: [`RkhsTerm::kernel_vector_sparse`] lists
//! those ("active") centres and everything downstream multiplies only them. A uniform grid over the
//! centres ([`grid::CenterGrid`], for `N ≥ 64`) finds the candidates without checking all `N`, so one
//! evaluation costs `O(n_active)` for `k(v)` and `Θ̂_Nᵀ k(v)`, plus `O(N · n_active)` for
//! `K⁻¹ k(v)` — only while the dead zone is open.

pub mod diagnostics;
pub mod gram;
pub mod grid;
pub mod kernel;
pub mod layout;

use gram::{Gram, GramError};
use grid::CenterGrid;
use kernel::wendland;
use nalgebra::{DVector, Vector3};

/// Largest number of centres supported. `K⁻¹` is dense (`N²` doubles: 32 MB at 2000) and its
/// Cholesky inverse costs `O(N³)` at start-up and after every centre move (≈1 s at 2000 here).
pub const MAX_CENTERS: usize = 2000;

/// One nonzero entry of `k(v)`: centre index and kernel value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActiveCenter {
    /// Index `i` of the centre.
    pub index: usize,
    /// `𝔎(v, ξ_i) > 0`.
    pub value: f64,
}

/// Centres, length scale and Gram inverse of the kernel term.
#[derive(Debug, Clone)]
pub struct RkhsTerm {
    centers: Vec<Vector3<f64>>,
    length_scale: f64,
    gram: Gram,
    grid: Option<CenterGrid>,
}

impl RkhsTerm {
    /// Builds `K` and `K⁻¹` for the centres (SPEC §7.4).
    pub fn new(centers: Vec<Vector3<f64>>, length_scale: f64) -> Result<Self, GramError> {
        let gram = Gram::new(&centers, length_scale)?;
        let grid = CenterGrid::new(&centers, length_scale);
        Ok(Self {
            centers,
            length_scale,
            gram,
            grid,
        })
    }

    /// Moves centre `index` to `position` [m/s] and rebuilds `K`, `K⁻¹` and the grid (`O(N³)`);
    /// on an error (no such centre, coinciding centres, a singular or ill-conditioned `K`) the
    /// term is unchanged.
    pub fn relocate_center(
        &mut self,
        index: usize,
        position: Vector3<f64>,
    ) -> Result<(), GramError> {
        let mut centers = self.centers.clone();
        let n_centers = centers.len();
        let Some(slot) = centers.get_mut(index) else {
            return Err(GramError::NoSuchCenter { index, n_centers });
        };
        *slot = position;
        *self = Self::new(centers, self.length_scale)?;
        Ok(())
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

    /// Length scale `ℓ` [m/s].
    pub fn length_scale(&self) -> f64 {
        self.length_scale
    }

    /// `K` and `K⁻¹`.
    pub fn gram(&self) -> &Gram {
        &self.gram
    }

    /// The nonzero entries of `k(v)` (SPEC eq. 7.3), in centre order, written into `out`.
    #[inline]
    pub fn kernel_vector_sparse(&self, v: &Vector3<f64>, out: &mut Vec<ActiveCenter>) {
        out.clear();
        let l2 = self.length_scale * self.length_scale;
        let value_at = |c: &Vector3<f64>| {
            let d2 = (v - c).norm_squared();
            if d2 < l2 {
                wendland(d2.sqrt() / self.length_scale)
            } else {
                0.0
            }
        };
        match &self.grid {
            Some(grid) => {
                // Candidates first (`out` doubles as the scratch list), in index order, then the
                // ones inside the support keep their kernel value.
                grid.for_each_candidate(v, |index| out.push(ActiveCenter { index, value: 0.0 }));
                out.sort_unstable_by_key(|a| a.index);
                out.retain_mut(|a| {
                    a.value = value_at(&self.centers[a.index]);
                    a.value > 0.0
                });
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
    #[inline]
    pub fn gram_weights(&self, active: &[ActiveCenter], w: &mut [f64]) {
        w.fill(0.0);
        let inv = &self.gram.inverse;
        for a in active {
            let column = inv.column(a.index);
            for (wi, &kij) in w.iter_mut().zip(column.iter()) {
                *wi += kij * a.value;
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
        self.kernel_vector_sparse(x, active);
        let inv = &self.gram.inverse;
        let mut quad = 0.0;
        for a in active.iter() {
            let mut row = 0.0;
            for b in active.iter() {
                row += inv[(a.index, b.index)] * b.value;
            }
            quad += a.value * row;
        }
        (1.0 - quad).max(0.0)
    }
}
