//! A non-parametric adaptive term `Θ̂ᵀ k(x)` in the RKHS of a kernel (SPEC §7, §19): the outer
//! loop's term over the velocity `v` (6.7) and the inner loop's over the body rates `ω` (§20) are
//! two values of [`RkhsTerm`].
//!
//! With a compactly supported kernel (the Wendland functions) only the centres within one length
//! scale of `x` contribute: [`RkhsTerm::kernel_vector_sparse`] lists those ("active") centres and
//! everything downstream multiplies only them. A uniform grid over the centres
//! ([`grid::CenterGrid`], for `N ≥ 64`) finds the candidates without checking all `N`, and
//! [`scan::Coords`] tests them four at a time (vectorised), so one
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
pub mod scan;
pub mod spectrum;
pub mod staged;

use gram::{Gram, GramError};
use grid::CenterGrid;
use kernel::Kernel;
use nalgebra::{DVector, Vector3};
use scan::{Coords, Query};

/// Largest number of centres supported ([`crate::limits::CENTERS`]): `K⁻¹` is dense (`N²`
/// doubles: 32 MB at 2000) and its Cholesky inverse costs `O(N³)` at start-up (≈1 s at 2000
/// here); a centre move updates it in `O(N²)` ([`moved`]).
pub const MAX_CENTERS: usize = crate::limits::CENTERS.max as usize;

/// One entry of `k(v)` that can be nonzero: centre index and kernel value.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ActiveCenter {
    /// Index `i` of the centre.
    pub index: usize,
    /// `𝔎(v, ξ_i)` (> 0 for a compactly supported kernel; a global kernel lists every centre).
    pub value: f64,
}

/// How the active centres of a query are found.
#[derive(Debug, Clone)]
enum Search {
    /// A global kernel: every centre is active, no support test.
    Dense,
    /// A compactly supported kernel and few centres (or a support that covers them all): every
    /// centre is tested, in index order.
    Linear(Coords),
    /// A compactly supported kernel and a grid that prunes.
    Grid(CenterGrid),
}

/// Centres, length scale, kernel and Gram inverse of a kernel term.
#[derive(Debug, Clone)]
pub struct RkhsTerm {
    centers: Vec<Vector3<f64>>,
    length_scale: f64,
    kernel: Kernel,
    gram: Gram,
    /// Where the candidates of a query come from (rebuilt whenever the centres change).
    search: Search,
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
        let search = Self::search_for(&centers, length_scale, kernel);
        Self {
            centers,
            length_scale,
            kernel,
            gram,
            search,
            moves: 0,
        }
    }

    fn search_for(centers: &[Vector3<f64>], length_scale: f64, kernel: Kernel) -> Search {
        if !kernel.is_compactly_supported() {
            Search::Dense
        } else if let Some(grid) = CenterGrid::new(centers, length_scale) {
            Search::Grid(grid)
        } else {
            Search::Linear(Coords::new(centers, 0..centers.len() as u32))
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
    ///
    /// Compactly supported: the candidates (every centre, or the grid's runs) go through
    /// [`Coords::scan`], the scalar recipe `d² = ‖v − ξ_i‖²`, kept iff `d² < ℓ²` and
    /// `W(sqrt(d²)/ℓ) > 0`, vectorised; the grid's runs come in index order for a cube (checked,
    /// sorted otherwise), so every sum over `out` runs as a linear scan's would.
    #[inline]
    pub fn kernel_vector_sparse(&self, v: &Vector3<f64>, out: &mut Vec<ActiveCenter>) {
        out.clear();
        // The kernel dispatched once per query: each arm is the whole search with a constant
        // kernel (the scan inlined into the grid's run loop).
        match self.kernel {
            Kernel::Wendland31 => self.sparse_with(v, out, Kernel::Wendland31),
            Kernel::Wendland32 => self.sparse_with(v, out, Kernel::Wendland32),
            Kernel::Wendland33 => self.sparse_with(v, out, Kernel::Wendland33),
            k => self.sparse_with(v, out, k),
        }
    }

    #[inline(always)]
    fn sparse_with(&self, v: &Vector3<f64>, out: &mut Vec<ActiveCenter>, kernel: Kernel) {
        let ell = self.length_scale;
        let query = Query {
            v: *v,
            length_scale: ell,
            kernel,
        };
        match &self.search {
            Search::Dense => {
                out.extend(
                    self.centers
                        .iter()
                        .enumerate()
                        .map(|(index, c)| ActiveCenter {
                            index,
                            value: kernel.value((v - c).norm() / ell),
                        }),
                )
            }
            Search::Linear(coords) => coords.scan_with(0..coords.len(), &query, out, kernel),
            Search::Grid(grid) => {
                let coords = grid.centers();
                grid.for_each_run(v, ell, |run| coords.scan_with(run, &query, out, kernel));
                if !out.is_sorted_by_key(|a| a.index) {
                    out.sort_unstable_by_key(|a| a.index);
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
    /// [`bordered`]); rebuilds the search structure (grid).
    fn push_center(&mut self, center: Vector3<f64>, gram: Gram) {
        self.centers.push(center);
        self.gram = gram;
        self.search = Self::search_for(&self.centers, self.length_scale, self.kernel);
    }

    /// Room for `additional` more centres without reallocating the centre list.
    pub fn reserve(&mut self, additional: usize) {
        self.centers.reserve(additional);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The linear scan `kernel_vector_sparse` ran before the grid and [`scan`]: every centre in
    /// index order, `d² = ‖v − ξ‖²`, kept iff `d² < ℓ²` and `W(sqrt(d²)/ℓ) > 0`.
    fn linear_scan(term: &RkhsTerm, v: &Vector3<f64>) -> Vec<(usize, u64)> {
        let ell = term.length_scale();
        let mut out = Vec::new();
        for (index, c) in term.centers().iter().enumerate() {
            let d2 = (v - c).norm_squared();
            let value = if d2 < ell * ell {
                term.kernel().value(d2.sqrt() / ell)
            } else {
                0.0
            };
            if value > 0.0 {
                out.push((index, value.to_bits()));
            }
        }
        out
    }

    fn active_bits(
        term: &RkhsTerm,
        v: &Vector3<f64>,
        out: &mut Vec<ActiveCenter>,
    ) -> Vec<(usize, u64)> {
        term.kernel_vector_sparse(v, out);
        out.iter().map(|a| (a.index, a.value.to_bits())).collect()
    }

    fn rnd(seed: &mut u64) -> f64 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }

    fn cloud(seed: &mut u64, n: usize, min_gap: f64) -> Vec<Vector3<f64>> {
        let mut centers: Vec<Vector3<f64>> = Vec::new();
        while centers.len() < n {
            let c = Vector3::new(rnd(seed), rnd(seed), 0.6 * rnd(seed));
            if centers.iter().all(|d| (c - d).norm() > min_gap) {
                centers.push(c);
            }
        }
        centers
    }

    #[test]
    fn random_clouds_give_the_linear_scans_active_set_in_its_order_bit_for_bit() {
        let mut seed = 17u64;
        let mut out = Vec::new();
        for (n, ell, kernel) in [
            (40, 0.7, Kernel::Wendland31),
            (64, 0.5, Kernel::Wendland32),
            (150, 0.35, Kernel::Wendland33),
            (300, 0.3, Kernel::Wendland31),
        ] {
            let term = RkhsTerm::new(cloud(&mut seed, n, 0.05), ell, kernel).expect("a term");
            for q in 0..1500 {
                let v = if q % 5 == 0 {
                    // At a centre, and one ulp-sized step off it.
                    term.centers()[q % n] + Vector3::repeat(f64::EPSILON * (q % 3) as f64)
                } else {
                    Vector3::new(1.2 * rnd(&mut seed), 1.2 * rnd(&mut seed), rnd(&mut seed))
                };
                assert_eq!(
                    active_bits(&term, &v, &mut out),
                    linear_scan(&term, &v),
                    "N = {n}"
                );
            }
        }
    }

    #[test]
    fn a_cube_on_cell_boundaries_gives_the_linear_scan() {
        // ℓ = 2 × spacing: cells of ℓ/2 = one spacing, so every centre is on a cell boundary.
        for n in [6usize, 7, 10] {
            let s = 0.8 / (n - 1) as f64;
            let config = crate::scenario::CubeConfig {
                n_per_axis: n as u32,
                spacing: s,
                ..Default::default()
            };
            let term = RkhsTerm::new(layout::cube_centers(&config), 2.0 * s, Kernel::Wendland31)
                .expect("a term");
            assert!(matches!(term.search, Search::Grid(_)), "n = {n}");
            let mut out = Vec::new();
            let mut seed = n as u64;
            for (q, c) in term.centers().iter().enumerate() {
                let half = Vector3::repeat(0.5 * s * (q % 2) as f64);
                for v in [*c, c + half, c + Vector3::new(rnd(&mut seed), 0.0, 0.0) * s] {
                    assert_eq!(active_bits(&term, &v, &mut out), linear_scan(&term, &v));
                }
            }
        }
    }

    #[test]
    fn a_growing_set_keeps_the_linear_scans_active_set() {
        // Online growth (§22) from below the grid threshold to well above it.
        let mut seed = 29u64;
        let start = cloud(&mut seed, 40, 0.08);
        let mut term = RkhsTerm::new(start, 0.4, Kernel::Wendland32).expect("a term");
        let mut out = Vec::new();
        let mut appended = 0;
        while term.len() < 200 {
            let v = Vector3::new(rnd(&mut seed), rnd(&mut seed), 0.6 * rnd(&mut seed));
            let border = term.border(&v);
            if border.power_function() > 0.2 && term.append_center(v, &border).is_ok() {
                appended += 1;
            }
            let probe = Vector3::new(rnd(&mut seed), rnd(&mut seed), 0.6 * rnd(&mut seed));
            for p in [v, probe] {
                assert_eq!(active_bits(&term, &p, &mut out), linear_scan(&term, &p));
            }
        }
        assert!(appended >= 160 && matches!(term.search, Search::Grid(_)));
    }
}
