//! A centre moved by hand in `O(N²)`: moving centre `j` changes row and column `j` of `K`, so
//! `K⁻¹` is updated by removing centre `j` and bordering the set with it at its new place, instead
//! of a fresh `O(N³)` Cholesky inverse (SPEC §7.4).
//!
//! With `M = K⁻¹`, `c = M e_j`, `r = Mᵀ e_j` and `β = M_jj`, the inverse of `K` without centre `j`
//! is `A⁻¹ = M − c rᵀ/β` on the other indices (the Schur complement of `β`). The moved centre `ξ`
//! then borders it exactly as online growth does (22.2)–(22.5), with `b_i = 𝔎(ξ_i, ξ)` (`i ≠ j`),
//! `u = A⁻¹ b = M b − c (r·b)/β` and `s = W(0) − bᵀu`, but in place `j` rather than appended:
//!
//! * `N_ik = M_ik − c_i r_k/β + u_i u_k/s` for `i, k ≠ j`,
//! * `N_ij = −u_i/s`, `N_jk = −u_k/s`, `N_jj = 1/s`.
//!
//! One pass over `M` (`O(N²)`, `O(N · n_active)` for `M b` with a compactly supported kernel).
//!
//! The spec is silent on how a moved run's inverse is obtained; the choices here, as a control
//! engineer would expect them:
//!
//! * Below [`UPDATE_MIN_CENTERS`] a fresh inverse costs less than a frame, and a move keeps it:
//!   there the moved run equals flying the custom layout it makes, bit for bit.
//! * The update is checked, and a fresh inverse replaces it when the check fails: `s` and `β` must
//!   be positive and finite, every entry finite, and the residual `‖K N e_q − e_q‖_∞` of three
//!   columns — the moved one, the one whose diagonal the update changed most and one that rotates
//!   with every move, so accumulated drift is found anywhere — at most [`MAX_RESIDUAL`] (with a
//!   compactly supported kernel `K`'s rows come from the grid: `O(N · n_active)` per column).
//! * The refusals stay those of a fresh inverse. Coincident centres are refused before the
//!   update. For the condition bound, `K_ii = W(0) = 1`, so `N_ii ≤ λ_max(K⁻¹) ≤ cond₂(K)`, and
//!   the fresh check's bound `(max L_ii / min L_ii)²` is at most `max_i N_ii` (a Schur complement
//!   `L_ii²` of a leading block is at least `1/N_ii`). An update whose `max_i N_ii` is within a
//!   factor [`CONDITION_MARGIN`] of [`MAX_CONDITION_NUMBER`] is not trusted: a fresh Cholesky
//!   decides, as it would have without the update.

use super::RkhsTerm;
use super::gram::{COINCIDENT_FRACTION, GramError, MAX_CONDITION_NUMBER, nearest_center};
use nalgebra::{DMatrix, Vector3};

/// From this many centres on, a move updates `K⁻¹` in `O(N²)` instead of refactorising `K`
/// (a fresh inverse at 200 centres costs ≈ 5 ms here).
pub const UPDATE_MIN_CENTERS: usize = 200;

/// Largest residual `‖K K⁻¹ e_q − e_q‖_∞` of a checked column accepted from an update.
pub const MAX_RESIDUAL: f64 = 1e-9;

/// An update whose diagonal bound on `cond₂(K)` comes within this factor of
/// [`MAX_CONDITION_NUMBER`] is replaced by a fresh Cholesky inverse (which decides the refusal).
pub const CONDITION_MARGIN: f64 = 10.0;

/// How a move obtained the new `K⁻¹`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Refresh {
    /// A fresh Cholesky inverse (fewer than [`UPDATE_MIN_CENTERS`] centres).
    Fresh,
    /// The `O(N²)` update of this module, checked.
    Updated,
    /// The update failed its check; a fresh Cholesky inverse replaced it.
    Refactorised,
}

impl RkhsTerm {
    /// Moves centre `index` to `position` [m/s]: `K`, `K⁻¹` and the grid for the moved set, by a
    /// fresh inverse below [`UPDATE_MIN_CENTERS`] centres and by the checked `O(N²)` update from
    /// there on. On an error (no such centre, coinciding centres, a singular or ill-conditioned
    /// `K`) the term is unchanged.
    pub fn relocate_center(
        &mut self,
        index: usize,
        position: Vector3<f64>,
    ) -> Result<Refresh, GramError> {
        if self.len() < UPDATE_MIN_CENTERS {
            self.relocate_center_fresh(index, position)?;
            Ok(Refresh::Fresh)
        } else {
            self.relocate_center_updated(index, position)
        }
    }

    /// [`RkhsTerm::relocate_center`] by a fresh Cholesky inverse of the moved set (`O(N³)`).
    pub fn relocate_center_fresh(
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
        let moves = self.moves;
        *self = Self::new(centers, self.length_scale, self.kernel)?;
        self.moves = moves.wrapping_add(1);
        Ok(())
    }

    /// [`RkhsTerm::relocate_center`] by the checked `O(N²)` update of this module, whatever `N`;
    /// a fresh inverse when the check fails.
    pub fn relocate_center_updated(
        &mut self,
        index: usize,
        position: Vector3<f64>,
    ) -> Result<Refresh, GramError> {
        let n_centers = self.len();
        if index >= n_centers {
            return Err(GramError::NoSuchCenter { index, n_centers });
        }
        if let Some((other, distance)) = nearest_center(&self.centers, &position, index)
            && distance <= COINCIDENT_FRACTION * self.length_scale
        {
            return Err(GramError::Coincident {
                i: index.min(other),
                j: index.max(other),
                distance,
            });
        }
        let Some(inverse) = self.moved_inverse(index, &position) else {
            self.relocate_center_fresh(index, position)?;
            return Ok(Refresh::Refactorised);
        };
        // K, the centre and the grid in place (O(N)), the old ones kept until the check passes.
        let old_center = std::mem::replace(&mut self.centers[index], position);
        let old_column = self.set_gram_row_and_column(index);
        let old_inverse = std::mem::replace(&mut self.gram.inverse, inverse);
        let old_grid = std::mem::replace(
            &mut self.search,
            Self::search_for(&self.centers, self.length_scale, self.kernel),
        );
        let n = self.len();
        let most_changed = (0..n)
            .filter(|&i| i != index)
            .max_by(|&a, &b| {
                let d = |i: usize| (self.gram.inverse[(i, i)] - old_inverse[(i, i)]).abs();
                d(a).total_cmp(&d(b))
            })
            .unwrap_or(index);
        let rotating = (self.moves % n as u64) as usize;
        if [index, most_changed, rotating]
            .iter()
            .all(|&q| self.column_residual(q) <= MAX_RESIDUAL)
        {
            self.moves = self.moves.wrapping_add(1);
            return Ok(Refresh::Updated);
        }
        // The check failed: back to the old term, then a fresh inverse of the moved set.
        self.centers[index] = old_center;
        for (i, &k) in old_column.iter().enumerate() {
            self.gram.matrix[(i, index)] = k;
            self.gram.matrix[(index, i)] = k;
        }
        self.gram.inverse = old_inverse;
        self.search = old_grid;
        self.relocate_center_fresh(index, position)?;
        Ok(Refresh::Refactorised)
    }

    /// Writes row and column `j` of `K` for the (already moved) centre `j`; returns the old column.
    fn set_gram_row_and_column(&mut self, j: usize) -> Vec<f64> {
        let (kernel, ell) = (self.kernel, self.length_scale);
        let n = self.len();
        let old: Vec<f64> = self.gram.matrix.column(j).iter().copied().collect();
        for i in 0..n {
            let k = kernel.between(&self.centers[i], &self.centers[j], ell);
            let k = if i == j { kernel.value(0.0) } else { k };
            self.gram.matrix[(i, j)] = k;
            self.gram.matrix[(j, i)] = k;
        }
        old
    }

    /// `K⁻¹` with centre `j` at `p` by the update of this module, or `None` if `β` or `s` is not
    /// positive and finite, an entry is not finite or the diagonal bound on `cond₂` comes within
    /// [`CONDITION_MARGIN`] of [`MAX_CONDITION_NUMBER`].
    fn moved_inverse(&self, j: usize, p: &Vector3<f64>) -> Option<DMatrix<f64>> {
        let n = self.len();
        let kernel = self.kernel;
        let m = self.gram.inverse.as_slice();
        let beta = m[j * n + j];
        if !(beta > 0.0 && beta.is_finite()) {
            return None;
        }
        // The nonzero entries of b over the other centres (b_j = 0), c = M e_j, r = Mᵀ e_j.
        let mut active = Vec::new();
        self.kernel_vector_sparse(p, &mut active);
        active.retain(|a| a.index != j);
        let c = &m[j * n..(j + 1) * n];
        let r: Vec<f64> = (0..n).map(|k| m[k * n + j]).collect();
        let mut u = vec![0.0; n];
        let mut rb = 0.0;
        for a in &active {
            rb += r[a.index] * a.value;
            for (ui, &mik) in u.iter_mut().zip(&m[a.index * n..(a.index + 1) * n]) {
                *ui += mik * a.value;
            }
        }
        let rb_beta = rb / beta;
        for (ui, &ci) in u.iter_mut().zip(c) {
            *ui -= ci * rb_beta;
        }
        u[j] = 0.0;
        let bu: f64 = active.iter().map(|a| a.value * u[a.index]).sum();
        let s = kernel.value(0.0) - bu;
        if !(s > 0.0 && s.is_finite()) {
            return None;
        }
        let mut out = Vec::with_capacity(n * n);
        // `x · 0` is 0 for a finite `x` and NaN otherwise: one finiteness test for all entries.
        let mut nonfinite = 0.0;
        let mut max_diagonal = 0.0_f64;
        for k in 0..n {
            let start = out.len();
            if k == j {
                out.extend(u.iter().map(|&ui| -ui / s));
                out[start + j] = 1.0 / s;
            } else {
                let (rk, uk) = (r[k] / beta, u[k] / s);
                let old = &m[k * n..(k + 1) * n];
                out.extend(
                    old.iter()
                        .zip(c)
                        .zip(&u)
                        .map(|((&mik, &ci), &ui)| mik - ci * rk + ui * uk),
                );
                out[start + j] = -u[k] / s;
            }
            let column = &out[start..];
            nonfinite += column.iter().fold(0.0, |acc, &x| acc + x * 0.0);
            let diagonal = column[k];
            if diagonal > max_diagonal {
                max_diagonal = diagonal;
            }
        }
        let trusted = nonfinite == 0.0 && max_diagonal * CONDITION_MARGIN <= MAX_CONDITION_NUMBER;
        trusted.then(|| DMatrix::from_vec(n, n, out))
    }

    /// `‖K K⁻¹ e_q − e_q‖_∞` with the stored `K⁻¹`, `K`'s rows from the centres within one
    /// length scale (the grid) for a compactly supported kernel; NaN if any entry is NaN (which
    /// fails every comparison with a bound).
    fn column_residual(&self, q: usize) -> f64 {
        let n = self.len();
        let x = &self.gram.inverse.as_slice()[q * n..(q + 1) * n];
        let k = self.gram.matrix.as_slice();
        let mut active = Vec::new();
        let mut worst = 0.0_f64;
        for i in 0..n {
            let row_i = if self.kernel.is_compactly_supported() {
                self.kernel_vector_sparse(&self.centers[i], &mut active);
                active
                    .iter()
                    .map(|a| k[a.index * n + i] * x[a.index])
                    .sum::<f64>()
            } else {
                // K is symmetric: row i is the contiguous column i.
                k[i * n..(i + 1) * n]
                    .iter()
                    .zip(x)
                    .map(|(kil, xl)| kil * xl)
                    .sum::<f64>()
            };
            let e = (row_i - if i == q { 1.0 } else { 0.0 }).abs();
            if e.is_nan() {
                return f64::NAN;
            }
            if e > worst {
                worst = e;
            }
        }
        worst
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rkhs::kernel::Kernel;

    /// A 7³ cube of spacing 0.8/6 at ℓ = 2 × spacing (the N = 343 bench layout).
    fn cube343() -> RkhsTerm {
        let s = 0.8 / 6.0;
        let centers = (0..343)
            .map(|i| {
                let (x, y, z) = (i / 49, (i / 7) % 7, i % 7);
                Vector3::new(x as f64 - 3.0, y as f64 - 3.0, z as f64 - 3.0) * s
            })
            .collect();
        RkhsTerm::new(centers, 2.0 * s, Kernel::Wendland31).expect("valid cube")
    }

    fn max_abs_difference(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
        a.iter()
            .zip(b.iter())
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    }

    #[test]
    fn a_hundred_updated_moves_equal_a_fresh_inverse() {
        let mut term = cube343();
        let mut seed = 11u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let spacing = 0.8 / 6.0;
        let mut updated = 0;
        for _ in 0..100 {
            let index = (rnd() * 343.0) as usize;
            let jitter = Vector3::new(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5) * (0.6 * spacing);
            let target = term.centers()[index] + jitter;
            if term.relocate_center(index, target).expect("a free spot") == Refresh::Updated {
                updated += 1;
            }
        }
        assert!(updated >= 90, "only {updated} of 100 moves were updates");
        let fresh = RkhsTerm::new(term.centers().to_vec(), term.length_scale(), term.kernel())
            .expect("valid");
        assert_eq!(term.gram().matrix, fresh.gram().matrix, "K itself is exact");
        let scale = fresh
            .gram()
            .inverse
            .iter()
            .fold(1.0, |m: f64, x| m.max(x.abs()));
        let error = max_abs_difference(&term.gram().inverse, &fresh.gram().inverse);
        assert!(
            error <= 1e-9 * scale,
            "max |K^-1 - fresh| = {error:e} (scale {scale:e})"
        );
        // The active lists (and so the grid) follow the moved centres.
        let v = Vector3::new(0.05, -0.1, 0.02);
        let (mut a, mut b) = (Vec::new(), Vec::new());
        term.kernel_vector_sparse(&v, &mut a);
        fresh.kernel_vector_sparse(&v, &mut b);
        assert_eq!(a, b);
    }

    #[test]
    fn small_sets_keep_the_fresh_inverse_bit_for_bit() {
        let s = 0.2;
        let centers: Vec<_> = (0..27)
            .map(|i| Vector3::new((i / 9) as f64, ((i / 3) % 3) as f64, (i % 3) as f64) * s)
            .collect();
        let mut term = RkhsTerm::new(centers, 0.5, Kernel::Wendland31).expect("valid");
        let target = Vector3::new(0.1, 0.15, 0.05);
        assert_eq!(term.relocate_center(4, target), Ok(Refresh::Fresh));
        let mut centers = term.centers().to_vec();
        centers[4] = target;
        let fresh = RkhsTerm::new(centers, 0.5, Kernel::Wendland31).expect("valid");
        assert_eq!(term.gram().inverse, fresh.gram().inverse);
    }

    #[test]
    fn an_update_refuses_what_a_fresh_inverse_refuses() {
        let mut term = cube343();
        let before = term.gram().inverse.clone();
        let onto = term.centers()[8];
        assert!(matches!(
            term.relocate_center_updated(7, onto),
            Err(GramError::Coincident { i: 7, j: 8, .. })
        ));
        assert!(matches!(
            term.relocate_center_updated(343, onto),
            Err(GramError::NoSuchCenter { .. })
        ));
        assert_eq!(term.gram().inverse, before, "unchanged after a refusal");
        // Almost onto another centre: either the update or a fresh inverse refuses it, as a
        // fresh inverse would.
        let nearly = onto + Vector3::new(1e-7, 0.0, 0.0);
        let mut centers = term.centers().to_vec();
        centers[7] = nearly;
        let fresh = RkhsTerm::new(centers, term.length_scale(), term.kernel());
        let updated = term.relocate_center_updated(7, nearly);
        assert_eq!(fresh.is_ok(), updated.is_ok(), "{updated:?}");
    }
}
