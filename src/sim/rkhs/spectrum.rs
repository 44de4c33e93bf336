//! The extreme eigenvalues `λ_min(K)`, `λ_max(K)` of a symmetric matrix (the Gram spectrum of
//! SPEC §7.5, `cond₂(K) = λ_max/λ_min`), computed in bounded slices of work so that a caller
//! without threads (the browser) can spread an `N = 1000` spectrum over frames; the native worker
//! and the CLI run the same build to the end ([`symmetric_spectrum`]), so every platform reports
//! the same numbers.
//!
//! The recipe (Golub & Van Loan, *Matrix Computations*, 4th ed., Alg. 8.3.1 and §8.4.1):
//! 1. **Householder tridiagonalisation, one column per item**: for column `k` the reflector
//!    `H_k = I − β v vᵀ` that zeroes `A[k+2.., k]`, applied to the trailing block from both sides
//!    as the symmetric rank-2 update `A ← A − v wᵀ − w vᵀ`, `w = p − (β pᵀv / 2) v`,
//!    `p = β A v` (lower triangle only: nalgebra's `sygemv` and `syger`). Orthogonal similarity:
//!    the eigenvalues are those of `K` to `O(ε ‖K‖)`. Item `k` costs `≈ 2 (N−k)²` multiply-adds.
//! 2. **Bisection with Sturm counts** on the tridiagonal `T` (one item, `O(N)` per halving): the
//!    number of negative pivots of `T − x I = L D Lᵀ` is the number of eigenvalues below `x`; the
//!    smallest and the largest eigenvalue are bracketed by Gershgorin's discs and halved until the
//!    bracket stops shrinking in floating point.
//!
//! Accuracy: both steps are backward stable, so each eigenvalue is found to a few `ε ‖K‖₂`
//! absolute — the accuracy of any dense symmetric eigensolver, nalgebra's included: `λ_max` to
//! ≈ 1e−15 relative, `λ_min` to ≈ 1e−15 `cond₂(K)` relative. Only the eigenvalues are formed
//! (no eigenvectors): about `4N³/3` flops instead of the ≈ `9N³` of a full `symmetric_eigen`.

use nalgebra::{DMatrix, DVector};

/// Where a [`SpectrumBuild`] stands.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Stage {
    /// Reducing column `k`.
    Reduce(usize),
    /// The tridiagonal is complete; bisection remains.
    Bisect,
    /// Done.
    Done,
}

/// The extreme eigenvalues of a symmetric matrix, under construction.
#[derive(Debug, Clone)]
pub struct SpectrumBuild {
    /// The matrix being reduced (lower triangle only is read and written).
    a: DMatrix<f64>,
    /// `N` (the matrix is dropped once reduced).
    n: usize,
    /// Diagonal of `T`.
    d: Vec<f64>,
    /// Sub-diagonal of `T` (`e[k] = T[k+1, k]`).
    e: Vec<f64>,
    stage: Stage,
    done: u64,
    result: (f64, f64),
}

impl SpectrumBuild {
    /// Starts on a copy of `m` (square, symmetric; its lower triangle is used).
    pub fn new(m: &DMatrix<f64>) -> Self {
        let n = m.nrows();
        Self {
            a: m.clone(),
            n,
            d: Vec::with_capacity(n),
            e: Vec::with_capacity(n.saturating_sub(1)),
            stage: if n == 0 {
                Stage::Done
            } else {
                Stage::Reduce(0)
            },
            done: 0,
            result: (f64::NAN, f64::NAN),
        }
    }

    /// Work of a whole build of an `n × n` matrix, in units of about one multiply-add.
    pub fn work_for(n: usize) -> u64 {
        let n = n as u64;
        (0..n).map(|k| Self::column_units(n - k)).sum::<u64>() + Self::bisect_units(n)
    }

    fn column_units(m: u64) -> u64 {
        2 * m * m + m
    }

    fn bisect_units(n: u64) -> u64 {
        // Two brackets, about 110 halvings each (≈ 2¹¹⁰ between Gershgorin's bounds and ε).
        220 * n
    }

    /// Total work of this build.
    pub fn total_work(&self) -> u64 {
        Self::work_for(self.n)
    }

    /// Work done so far (equals [`SpectrumBuild::total_work`] when done).
    pub fn work_done(&self) -> u64 {
        self.done
    }

    /// Whether the eigenvalues are known.
    pub fn is_done(&self) -> bool {
        self.stage == Stage::Done
    }

    /// Does whole items until at least `budget` units are spent (at least one, unless done);
    /// returns the units spent.
    pub fn advance(&mut self, budget: u64) -> u64 {
        let start = self.done;
        while !self.is_done() && (self.done == start || self.done - start < budget) {
            self.done += self.item();
        }
        self.done - start
    }

    /// `(λ_min, λ_max)`, once done (`NaN`s before, and for an empty or non-finite matrix).
    pub fn result(&self) -> (f64, f64) {
        self.result
    }

    /// Runs to the end.
    pub fn run(mut self) -> (f64, f64) {
        self.advance(u64::MAX);
        self.result
    }

    fn item(&mut self) -> u64 {
        let n = self.n;
        match self.stage {
            Stage::Reduce(k) => {
                self.reduce_column(k);
                self.stage = if k + 1 < n {
                    Stage::Reduce(k + 1)
                } else {
                    Stage::Bisect
                };
                Self::column_units((n - k) as u64)
            }
            Stage::Bisect => {
                self.result = extremes(&self.d, &self.e);
                self.stage = Stage::Done;
                // The units were counted for a full bisection, whatever it took.
                let _ = std::mem::take(&mut self.a);
                Self::bisect_units(n as u64)
            }
            Stage::Done => 0,
        }
    }

    /// Householder step `k` (Golub & Van Loan Alg. 8.3.1), on the lower triangle.
    fn reduce_column(&mut self, k: usize) {
        let n = self.a.nrows();
        self.d.push(self.a[(k, k)]);
        if k + 1 >= n {
            return;
        }
        let m = n - k - 1;
        let x = self.a.view((k + 1, k), (m, 1)).column(0).clone_owned();
        let norm = x.norm();
        if m == 1 || norm == 0.0 {
            // Nothing to annihilate below the sub-diagonal.
            self.e.push(x[0]);
            return;
        }
        // v = x − α e₁ with α = −sign(x₀) ‖x‖ (no cancellation), β = 2 / vᵀv.
        let alpha = if x[0] >= 0.0 { -norm } else { norm };
        let mut v = x;
        v[0] -= alpha;
        let beta = 2.0 / v.norm_squared();
        let mut a22 = self.a.view_mut((k + 1, k + 1), (m, m));
        let mut p = DVector::zeros(m);
        p.sygemv(beta, &a22, &v, 0.0);
        let kappa = 0.5 * beta * p.dot(&v);
        let w = p - &v * kappa;
        a22.syger(-1.0, &v, &w, 1.0);
        a22.syger(-1.0, &w, &v, 1.0);
        self.e.push(alpha);
    }
}

/// `(λ_min, λ_max)` of the symmetric tridiagonal `(d, e)` by bisection (see the module doc).
fn extremes(d: &[f64], e: &[f64]) -> (f64, f64) {
    let n = d.len();
    if n == 0 || d.iter().chain(e).any(|x| !x.is_finite()) {
        return (f64::NAN, f64::NAN);
    }
    // Gershgorin: every eigenvalue lies in [lo, hi].
    let radius = |i: usize| {
        let left = if i > 0 { e[i - 1].abs() } else { 0.0 };
        let right = if i + 1 < n { e[i].abs() } else { 0.0 };
        left + right
    };
    let lo = (0..n)
        .map(|i| d[i] - radius(i))
        .fold(f64::INFINITY, f64::min);
    let hi = (0..n)
        .map(|i| d[i] + radius(i))
        .fold(f64::NEG_INFINITY, f64::max);
    let scale = lo.abs().max(hi.abs()).max(f64::MIN_POSITIVE);
    let (lo, hi) = (
        lo - scale * 4.0 * f64::EPSILON,
        hi + scale * 4.0 * f64::EPSILON,
    );
    // A zero pivot is replaced by a tiny negative one (LAPACK's pivmin).
    let pivmin = f64::MIN_POSITIVE * e.iter().map(|x| x * x).fold(1.0, f64::max);
    let below = |x: f64| {
        let mut count = 0;
        let mut q = 1.0;
        for i in 0..n {
            let off = if i > 0 { e[i - 1] * e[i - 1] / q } else { 0.0 };
            q = d[i] - x - off;
            if q.abs() < pivmin {
                q = -pivmin;
            }
            if q < 0.0 {
                count += 1;
            }
        }
        count
    };
    // The smallest x with at least `rank` eigenvalues below it.
    let bisect = |rank: usize| {
        let (mut a, mut b) = (lo, hi);
        for _ in 0..200 {
            let mid = 0.5 * (a + b);
            if mid <= a || mid >= b {
                break;
            }
            if below(mid) >= rank {
                b = mid;
            } else {
                a = mid;
            }
        }
        0.5 * (a + b)
    };
    (bisect(1), bisect(n))
}

/// Smallest and largest eigenvalue of a symmetric matrix (the build above, run to the end).
pub fn symmetric_spectrum(m: &DMatrix<f64>) -> (f64, f64) {
    SpectrumBuild::new(m).run()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rkhs::kernel::Kernel;
    use nalgebra::Vector3;

    fn nalgebra_extremes(m: &DMatrix<f64>) -> (f64, f64) {
        let ev = m.clone().symmetric_eigen().eigenvalues;
        let lo = ev.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = ev.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        (lo, hi)
    }

    fn gram(n: usize, spacing: f64, l: f64, kernel: Kernel) -> DMatrix<f64> {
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
        DMatrix::from_fn(c.len(), c.len(), |i, j| kernel.between(&c[i], &c[j], l))
    }

    /// Sliced, with the work count checked on the way.
    fn sliced(m: &DMatrix<f64>, budget: u64) -> (f64, f64) {
        let mut b = SpectrumBuild::new(m);
        let total = b.total_work();
        while !b.is_done() {
            assert!(b.advance(budget) > 0);
            assert!(b.work_done() <= total);
        }
        assert_eq!(b.work_done(), total);
        b.result()
    }

    fn assert_agrees(m: &DMatrix<f64>, budget: u64, what: &str) {
        let (lo, hi) = sliced(m, budget);
        let (want_lo, want_hi) = nalgebra_extremes(m);
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
        let cond = want_hi / want_lo;
        assert!(rel(hi, want_hi) <= 1e-12, "{what}: λ_max {hi} vs {want_hi}");
        // λ_min to 1e-12 relative where K is well conditioned, to 1e-12 ‖K‖ where it is not.
        let tol = 1e-12 * cond.clamp(1.0, 1e3);
        assert!(
            rel(lo, want_lo) <= tol,
            "{what}: λ_min {lo} vs {want_lo} (cond {cond:.2e})"
        );
        assert!(
            (lo - want_lo).abs() <= 1e-12 * want_hi,
            "{what}: λ_min absolute"
        );
    }

    #[test]
    fn the_extremes_are_nalgebras_on_gram_matrices_of_every_kernel() {
        for kernel in Kernel::ALL {
            assert_agrees(
                &gram(5, 0.2, 0.4, kernel),
                1_000,
                &format!("{kernel:?} tied"),
            );
            assert_agrees(&gram(4, 0.3, 0.8, kernel), 50, &format!("{kernel:?} wide"));
        }
        assert_agrees(&gram(7, 0.2, 0.4, Kernel::Wendland31), 100_000, "N = 343");
    }

    #[test]
    fn small_and_special_matrices() {
        let one = DMatrix::from_element(1, 1, 2.5);
        assert_eq!(symmetric_spectrum(&one), (2.5, 2.5));
        let diag = DMatrix::from_diagonal(&DVector::from_vec(vec![3.0, 1.0, 2.0]));
        let (lo, hi) = symmetric_spectrum(&diag);
        assert!(
            (lo - 1.0).abs() < 1e-15 && (hi - 3.0).abs() < 1e-15,
            "{lo} {hi}"
        );
        let mut m = DMatrix::from_fn(6, 6, |i, j| 1.0 / (1.0 + i as f64 + j as f64));
        m[(0, 0)] = -4.0;
        assert_agrees(&(&m * m.transpose() + DMatrix::identity(6, 6)), 1, "SPD");
        let (lo, hi) = symmetric_spectrum(&m);
        let (want_lo, want_hi) = nalgebra_extremes(&m);
        assert!(
            (lo - want_lo).abs() < 1e-13 && (hi - want_hi).abs() < 1e-13,
            "indefinite"
        );
        let mut bad = diag.clone();
        bad[(1, 1)] = f64::NAN;
        assert!(symmetric_spectrum(&bad).0.is_nan());
        assert!(symmetric_spectrum(&DMatrix::zeros(0, 0)).0.is_nan());
    }
}
