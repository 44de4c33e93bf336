//! `K` and `K⁻¹` (SPEC §7.4, eq. 7.7) built in bounded slices of work, so a caller can spread a
//! large set-up over frames or run it elsewhere; [`Gram::new`] is this builder run to the end
//! (one path, whatever drives it).
//!
//! The stages and their items, each item a bounded piece of work:
//! 1. the coincidence scan ([`super::gram::closest_pair_below`]), one centre `i` against the
//!    centres after it — the same first pair is found;
//! 2. `K`, one column of kernel values;
//! 3. the Cholesky factor, one column `j` — left-looking, exactly nalgebra's loop
//!    (`Cholesky::new`: column `j` subtracts `L_jk · L_{j.., k}` for `k < j` by `axpy`, then takes
//!    the square root and divides), so the factor is bit for bit nalgebra's;
//! 4. the condition bound from the factor's diagonal (part of the last column's item);
//! 5. `K⁻¹`, one column `c` — nalgebra's `Cholesky::solve_mut` on `e_c` (forward then adjoint
//!    substitution on the packed factor), which is exactly what `Cholesky::inverse` does column
//!    by column, so `K⁻¹` is bit for bit `cholesky().inverse()`.
//!
//! Work is counted in units of about one multiply-add: an item costs what its loop does
//! ([`GramBuild::total_work`] ≈ `N³/6` for the factor plus `N³` for the inverse at large `N`). The
//! core has no clock: the caller turns a time budget into units. An item is never split, so one
//! [`GramBuild::advance`] may overrun its budget by at most one item (`≤ N²` units, an inverse
//! column: ≈ 1 ms natively at `N = 1000`).

use super::gram::{COINCIDENT_FRACTION, Gram, GramError, MAX_CONDITION_NUMBER};
use super::kernel::Kernel;
use nalgebra::{ComplexField, DMatrix, Dyn, Vector3, linalg::Cholesky};

/// Units charged for one kernel evaluation (a distance, a square root and a polynomial or an
/// exponential: about as much as eight multiply-adds).
pub const KERNEL_UNITS: u64 = 8;

/// Where a [`GramBuild`] stands.
#[derive(Debug, Clone)]
enum Stage {
    /// Scanning centre `i` against the later ones.
    Separation(usize),
    /// Filling column `j` of `K`.
    Matrix(usize),
    /// Factorising column `j`.
    Factor(usize),
    /// Solving column `c` of `K⁻¹` with the finished factor.
    Inverse(usize, Box<Cholesky<f64, Dyn>>),
    /// `K⁻¹` is complete and checked.
    Done,
}

/// A Gram matrix and its inverse under construction.
#[derive(Debug, Clone)]
pub struct GramBuild {
    centers: Vec<Vector3<f64>>,
    length_scale: f64,
    kernel: Kernel,
    stage: Stage,
    /// `K` (filled column by column, then kept).
    matrix: DMatrix<f64>,
    /// The factor being built in a copy of `K` (nalgebra's in-place layout), then the inverse.
    work: DMatrix<f64>,
    done: u64,
}

impl GramBuild {
    /// Starts building `K` and `K⁻¹` for `centers`; refuses an empty set at once. Allocates
    /// `2 N²` doubles (the caller bounds `N`, [`crate::limits::CENTERS`]).
    pub fn new(
        centers: &[Vector3<f64>],
        length_scale: f64,
        kernel: Kernel,
    ) -> Result<Self, GramError> {
        if centers.is_empty() {
            return Err(GramError::Empty);
        }
        let n = centers.len();
        Ok(Self {
            centers: centers.to_vec(),
            length_scale,
            kernel,
            stage: Stage::Separation(0),
            matrix: DMatrix::zeros(n, n),
            work: DMatrix::zeros(0, 0),
            done: 0,
        })
    }

    /// Work of a whole build of `n` centres, in the units of [`GramBuild::advance`].
    pub fn work_for(n: usize) -> u64 {
        let n = n as u64;
        let separation = n * (n + 1) / 2;
        let matrix = n * n * KERNEL_UNITS;
        // Column j: j axpys of length n − j, then n − j divisions.
        let factor: u64 = (0..n).map(|j| (j + 1) * (n - j)).sum();
        let inverse = n * Self::inverse_column_units(n);
        separation + matrix + factor + inverse
    }

    /// Forward and adjoint substitution of one column: `n(n−1)/2` multiply-adds each, plus `n`.
    fn inverse_column_units(n: u64) -> u64 {
        n * n
    }

    /// Total work of this build.
    pub fn total_work(&self) -> u64 {
        Self::work_for(self.centers.len())
    }

    /// Work done so far (reaches [`GramBuild::total_work`] exactly when done).
    pub fn work_done(&self) -> u64 {
        self.done
    }

    /// Whether `K⁻¹` is complete.
    pub fn is_done(&self) -> bool {
        matches!(self.stage, Stage::Done)
    }

    /// Does whole items until at least `budget` units are spent (at least one item, unless done);
    /// returns the units spent. A refusal (coincident centres, not positive definite,
    /// ill-conditioned: those of [`Gram::new`], found at the same point of the recipe) ends the
    /// build.
    pub fn advance(&mut self, budget: u64) -> Result<u64, GramError> {
        let start = self.done;
        while !self.is_done() && (self.done == start || self.done - start < budget) {
            self.done += self.item()?;
        }
        Ok(self.done - start)
    }

    /// Runs the build to the end.
    pub fn run(mut self) -> Result<Gram, GramError> {
        self.advance(u64::MAX)?;
        Ok(self.finish())
    }

    /// The finished `K` and `K⁻¹`. Panics unless [`GramBuild::is_done`] (a caller's bug).
    pub fn finish(self) -> Gram {
        assert!(self.is_done(), "GramBuild::finish before the build is done");
        Gram {
            matrix: self.matrix,
            inverse: self.work,
        }
    }

    /// One item of the current stage; returns its units.
    fn item(&mut self) -> Result<u64, GramError> {
        let n = self.centers.len();
        let units = match std::mem::replace(&mut self.stage, Stage::Done) {
            Stage::Separation(i) => {
                self.separation_row(i)?;
                self.stage = if i + 1 < n {
                    Stage::Separation(i + 1)
                } else {
                    Stage::Matrix(0)
                };
                (n - i) as u64
            }
            Stage::Matrix(j) => {
                let (c, l, k) = (&self.centers, self.length_scale, self.kernel);
                for (i, x) in self.matrix.column_mut(j).iter_mut().enumerate() {
                    *x = k.between(&c[i], &c[j], l);
                }
                self.stage = if j + 1 < n {
                    Stage::Matrix(j + 1)
                } else {
                    self.work = self.matrix.clone();
                    Stage::Factor(0)
                };
                n as u64 * KERNEL_UNITS
            }
            Stage::Factor(j) => {
                self.factor_column(j)?;
                self.stage = if j + 1 < n {
                    Stage::Factor(j + 1)
                } else {
                    self.check_condition()?;
                    let factor = std::mem::replace(&mut self.work, DMatrix::identity(n, n));
                    Stage::Inverse(0, Box::new(Cholesky::pack_dirty(factor)))
                };
                ((j + 1) * (n - j)) as u64
            }
            Stage::Inverse(c, chol) => {
                let mut column = self.work.column_mut(c);
                chol.solve_mut(&mut column);
                if column.iter().any(|x| !x.is_finite()) {
                    return Err(GramError::NotPositiveDefinite);
                }
                if c + 1 < n {
                    self.stage = Stage::Inverse(c + 1, chol);
                }
                Self::inverse_column_units(n as u64)
            }
            Stage::Done => 0,
        };
        Ok(units)
    }

    /// Centre `i` against every later centre: the first pair closer than `1e-9 ℓ`, in the order
    /// [`super::gram::closest_pair_below`] scans.
    fn separation_row(&self, i: usize) -> Result<(), GramError> {
        let tolerance = COINCIDENT_FRACTION * self.length_scale;
        let c = &self.centers;
        for j in i + 1..c.len() {
            let distance = (c[i] - c[j]).norm();
            if distance <= tolerance {
                return Err(GramError::Coincident { i, j, distance });
            }
        }
        Ok(())
    }

    /// Column `j` of the Cholesky factor in place, with nalgebra's operations in nalgebra's order
    /// (`Cholesky::new`, nalgebra 0.35): the result is bit-identical to `K.cholesky()`.
    fn factor_column(&mut self, j: usize) -> Result<(), GramError> {
        let m = &mut self.work;
        for k in 0..j {
            let factor = -m[(j, k)];
            let (mut col_j, col_k) = m.columns_range_pair_mut(j, k);
            let mut col_j = col_j.rows_range_mut(j..);
            let col_k = col_k.rows_range(j..);
            col_j.axpy(factor.conjugate(), &col_k, 1.0);
        }
        let diag = m[(j, j)];
        let denom = if diag == 0.0 { None } else { diag.try_sqrt() }
            .ok_or(GramError::NotPositiveDefinite)?;
        m[(j, j)] = denom;
        let mut col = m.view_range_mut(j + 1.., j);
        col /= denom;
        Ok(())
    }

    /// `(max L_ii / min L_ii)² ≤ cond₂(K)`: a cheap lower bound, refused beyond
    /// [`MAX_CONDITION_NUMBER`] (as [`Gram::new`] always has).
    fn check_condition(&self) -> Result<(), GramError> {
        let (lo, hi) = self
            .work
            .diagonal()
            .iter()
            .fold((f64::INFINITY, 0.0_f64), |(lo, hi), &d| {
                (lo.min(d), hi.max(d))
            });
        let bound = (hi / lo).powi(2);
        if !bound.is_finite() || bound > MAX_CONDITION_NUMBER {
            return Err(GramError::IllConditioned {
                condition_number: bound,
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::super::gram::closest_pair_below;
    use super::*;

    /// `Gram::new` as it was before the staged builder: nalgebra's own calls.
    fn reference(c: &[Vector3<f64>], l: f64, kernel: Kernel) -> Result<Gram, GramError> {
        if c.is_empty() {
            return Err(GramError::Empty);
        }
        if let Some((i, j, distance)) = closest_pair_below(c, COINCIDENT_FRACTION * l) {
            return Err(GramError::Coincident { i, j, distance });
        }
        let matrix = DMatrix::from_fn(c.len(), c.len(), |i, j| kernel.between(&c[i], &c[j], l));
        let chol = matrix
            .clone()
            .cholesky()
            .ok_or(GramError::NotPositiveDefinite)?;
        let d = chol.l_dirty().diagonal();
        let (lo, hi) = d.iter().fold((f64::INFINITY, 0.0_f64), |(lo, hi), &d| {
            (lo.min(d), hi.max(d))
        });
        let bound = (hi / lo).powi(2);
        if !bound.is_finite() || bound > MAX_CONDITION_NUMBER {
            return Err(GramError::IllConditioned {
                condition_number: bound,
            });
        }
        let inverse = chol.inverse();
        if inverse.iter().any(|x| !x.is_finite()) {
            return Err(GramError::NotPositiveDefinite);
        }
        Ok(Gram { matrix, inverse })
    }

    fn bits(m: &DMatrix<f64>) -> Vec<u64> {
        m.iter().map(|x| x.to_bits()).collect()
    }

    /// Builds in slices of `budget` units and checks the progress on the way.
    fn sliced(c: &[Vector3<f64>], l: f64, kernel: Kernel, budget: u64) -> Result<Gram, GramError> {
        let mut b = GramBuild::new(c, l, kernel)?;
        let total = b.total_work();
        let mut last = 0;
        while !b.is_done() {
            let spent = b.advance(budget)?;
            assert!(spent > 0, "an advance does at least one item");
            assert!(b.work_done() > last && b.work_done() <= total);
            last = b.work_done();
        }
        assert_eq!(b.work_done(), total, "the count reaches the total exactly");
        Ok(b.finish())
    }

    fn assert_same(c: &[Vector3<f64>], l: f64, kernel: Kernel, budget: u64) {
        let want = reference(c, l, kernel);
        let got = sliced(c, l, kernel, budget);
        match (want, got) {
            (Ok(w), Ok(g)) => {
                assert_eq!(bits(&w.matrix), bits(&g.matrix), "K, {kernel:?}");
                assert_eq!(bits(&w.inverse), bits(&g.inverse), "K⁻¹, {kernel:?}");
            }
            (w, g) => assert_eq!(w.err(), g.err(), "{kernel:?}"),
        }
    }

    fn cube(n: usize, spacing: f64) -> Vec<Vector3<f64>> {
        let h = (n - 1) as f64 / 2.0;
        let mut c = Vec::new();
        for i in 0..n {
            for j in 0..n {
                for k in 0..n {
                    let p = |a: usize| (a as f64 - h) * spacing;
                    c.push(Vector3::new(p(i), p(j), p(k)));
                }
            }
        }
        c
    }

    /// A deterministic pseudo-random generator (no dependency for a test).
    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (*seed >> 11) as f64 / (1u64 << 53) as f64
    }

    #[test]
    fn random_centres_give_nalgebras_inverse_bit_for_bit() {
        let mut seed = 7;
        for (n, budget) in [(1, 1), (2, 3), (17, 50), (60, 1000), (150, 100_000)] {
            let c: Vec<_> = (0..n)
                .map(|_| Vector3::new(lcg(&mut seed), lcg(&mut seed), lcg(&mut seed)) * 2.0)
                .collect();
            for kernel in Kernel::ALL {
                assert_same(&c, 0.7, kernel, budget);
            }
        }
    }

    #[test]
    fn cube_layouts_give_nalgebras_inverse_bit_for_bit() {
        for kernel in Kernel::ALL {
            // ℓ tied to the spacing and a wide ℓ (dense, ill-conditioned for the global kernels).
            assert_same(&cube(7, 0.2), 0.4, kernel, 2_000_000);
            assert_same(&cube(7, 0.2), 0.8, kernel, 2_000_000);
        }
        assert_same(&cube(10, 0.2), 0.4, Kernel::Wendland31, 5_000_000);
    }

    #[test]
    fn refusals_are_those_of_the_synchronous_build() {
        let mut c = cube(3, 0.4);
        c[20] = c[5];
        assert!(matches!(
            sliced(&c, 0.8, Kernel::Wendland31, 1),
            Err(GramError::Coincident { i: 5, j: 20, .. })
        ));
        // Nearly coincident: not refused by the scan, but by the factor or the bound.
        let mut c = cube(3, 0.4);
        c[20] = c[5] + Vector3::new(1e-8, 0.0, 0.0);
        assert_same(&c, 0.8, Kernel::Gaussian, 7);
        assert!(sliced(&c, 0.8, Kernel::Gaussian, 7).is_err());
        assert_eq!(
            GramBuild::new(&[], 1.0, Kernel::Gaussian).err(),
            Some(GramError::Empty)
        );
    }

    #[test]
    fn the_work_count_bounds_an_item_by_n_squared() {
        let c = cube(5, 0.3);
        let n = c.len() as u64;
        let mut b = GramBuild::new(&c, 0.6, Kernel::Wendland31).expect("non-empty");
        while !b.is_done() {
            let spent = b.advance(1).expect("a valid cube");
            assert!(spent <= n * n, "{spent} > N² = {}", n * n);
        }
    }
}
