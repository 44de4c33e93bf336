//! One step of online centre growth (SPEC §22): the power function at a candidate centre and the
//! bordered (Schur-complement) inverse that appends it without refactorising `K`.
//!
//! For a candidate `ξ = v`, (22.2) forms `b = k(v)`, `u = K⁻¹ b` and the Schur complement
//! `s = 1 − bᵀu` (so `P_N(v) = sqrt(max(0, s))`, (7.10)); the inverse of `[[K, b], [bᵀ, 1]]` is
//! then (22.3)–(22.5). The test `P_N(v) > P̄` bounds `s ≥ P̄² > 0` away from zero whatever the
//! kernel, so the update never divides by a vanishing number.

use super::gram::{Gram, GramError};
use super::{ActiveCenter, RkhsTerm};
use nalgebra::{DMatrix, Vector3};

/// The quantities (22.2) of a candidate centre.
#[derive(Debug, Clone, PartialEq)]
pub struct Border {
    /// `b = k(v)` over the current centres (7.3).
    pub b: Vec<f64>,
    /// `u = K⁻¹ b` (the stored inverse times `b`).
    pub u: Vec<f64>,
    /// `s = 1 − bᵀu`, the Schur complement of `K` in the bordered Gram matrix.
    pub s: f64,
}

impl Border {
    /// `P_N(v) = sqrt(max(0, s))` (7.10).
    pub fn power_function(&self) -> f64 {
        self.s.max(0.0).sqrt()
    }
}

impl RkhsTerm {
    /// `s = 1 − k(v)ᵀ K⁻¹ k(v)` from the active centres alone, `O(n_active²)`: the same double
    /// as [`RkhsTerm::border`]`(v).s` (the sums run over the same nonzero terms in the same
    /// order; the inactive ones add exact zeros). `active` is scratch space.
    pub fn schur_complement(&self, v: &Vector3<f64>, active: &mut Vec<ActiveCenter>) -> f64 {
        self.kernel_vector_sparse(v, active);
        let inv = &self.gram().inverse;
        let mut quad = 0.0;
        for a in active.iter() {
            let mut row = 0.0;
            for b in active.iter() {
                row += inv[(a.index, b.index)] * b.value;
            }
            quad += a.value * row;
        }
        1.0 - quad
    }

    /// `b`, `u` and `s` of (22.2) for the candidate centre `v`.
    pub fn border(&self, v: &Vector3<f64>) -> Border {
        let mut active = Vec::new();
        self.kernel_vector_sparse(v, &mut active);
        let mut b = vec![0.0; self.len()];
        for a in &active {
            b[a.index] = a.value;
        }
        let mut u = vec![0.0; self.len()];
        self.gram_weights(&active, &mut u);
        let quad = b.iter().zip(&u).fold(0.0, |acc, (bi, ui)| acc + bi * ui);
        Border {
            b,
            u,
            s: 1.0 - quad,
        }
    }

    /// Appends the centre `v` whose [`Border`] is `border` (computed by [`RkhsTerm::border`] on
    /// this term): `K` gains the row and column `b` and the diagonal `𝔎(v, v) = 1`, `K⁻¹` is
    /// replaced by the bordered inverse (22.3)–(22.5), the centre grid is rebuilt. Refused, with
    /// nothing changed, unless `s` is positive and finite and the border has this term's size.
    pub fn append_center(&mut self, v: Vector3<f64>, border: &Border) -> Result<(), GramError> {
        let n = self.len();
        let Border { b, u, s } = border;
        let s = *s;
        if !(s > 0.0 && s.is_finite()) || b.len() != n || u.len() != n {
            return Err(GramError::NotPositiveDefinite);
        }
        let gram = self.gram();
        let (k, inv) = (&gram.matrix, &gram.inverse);
        let matrix = DMatrix::from_fn(n + 1, n + 1, |i, j| match (i < n, j < n) {
            (true, true) => k[(i, j)],
            (true, false) => b[i],
            (false, true) => b[j],
            (false, false) => self.kernel().value(0.0),
        });
        let inverse = DMatrix::from_fn(n + 1, n + 1, |i, j| match (i < n, j < n) {
            // (22.3)
            (true, true) => inv[(i, j)] + (u[i] * u[j]) / s,
            // (22.4): `u` serves the new column and the new row.
            (true, false) => -u[i] / s,
            (false, true) => -u[j] / s,
            // (22.5)
            (false, false) => 1.0 / s,
        });
        self.push_center(v, Gram { matrix, inverse });
        Ok(())
    }
}
