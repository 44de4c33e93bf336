//! Continuous Lyapunov equation `Aᵀ P + P A = −Q` (SPEC eqs. 6.9, 9.10).

use nalgebra::{DMatrix, DVector};

/// Solves `Aᵀ P + P A = −Q` for `P` through the Kronecker form (SPEC §6.4):
/// `(Aᵀ ⊗ I + I ⊗ Aᵀ) vec(P) = −vec(Q)` with row-major `vec`, an `n²×n²` LU solve, then
/// `P ← (P + Pᵀ)/2`.
///
/// Returns `None` when the linear system is singular (some pair of eigenvalues of `A` sums to 0).
pub fn solve(a: &DMatrix<f64>, q: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let n = a.nrows();
    debug_assert!(a.is_square() && q.shape() == (n, n));
    let at = a.transpose();
    let mut m = DMatrix::<f64>::zeros(n * n, n * n);
    for i in 0..n {
        for j in 0..n {
            let row = i * n + j;
            for k in 0..n {
                // (Aᵀ ⊗ I): coefficient of P[k][j] in equation (i, j) is Aᵀ[i][k].
                m[(row, k * n + j)] += at[(i, k)];
                // (I ⊗ Aᵀ): coefficient of P[i][k] in equation (i, j) is Aᵀ[j][k].
                m[(row, i * n + k)] += at[(j, k)];
            }
        }
    }
    let rhs = DVector::from_iterator(n * n, (0..n * n).map(|idx| -q[(idx / n, idx % n)]));
    let sol = m.lu().solve(&rhs)?;
    if sol.iter().any(|x| !x.is_finite()) {
        return None;
    }
    let p = DMatrix::from_fn(n, n, |i, j| sol[i * n + j]);
    Some((&p + p.transpose()) * 0.5)
}

/// Whether a symmetric matrix is positive definite (its Cholesky factorisation exists).
pub fn is_positive_definite(p: &DMatrix<f64>) -> bool {
    p.clone().cholesky().is_some()
}
