//! Gram matrix `K[i][j] = 𝔎(ξ_i, ξ_j)` and its inverse (SPEC §7.4, with any kernel of §19).

use super::kernel::Kernel;
use super::staged::GramBuild;
use nalgebra::{DMatrix, Vector3};
use std::fmt;

/// Centres closer than this fraction of the length scale count as coincident.
pub const COINCIDENT_FRACTION: f64 = 1e-9;

/// Largest condition number accepted: beyond it `K⁻¹` has no correct digits worth adapting with.
pub const MAX_CONDITION_NUMBER: f64 = 1e12;

/// Why a set of centres cannot be used.
#[derive(Debug, Clone, PartialEq)]
pub enum GramError {
    /// Two centres (0-based indices) coincide; the Gram matrix is singular.
    Coincident {
        /// First centre.
        i: usize,
        /// Second centre.
        j: usize,
        /// Their distance [m/s].
        distance: f64,
    },
    /// Cholesky failed: the Gram matrix is not numerically positive definite.
    NotPositiveDefinite,
    /// `cond₂(K)` exceeds [`MAX_CONDITION_NUMBER`].
    IllConditioned {
        /// `λ_max/λ_min`.
        condition_number: f64,
    },
    /// No centres.
    Empty,
    /// A centre index beyond the layout.
    NoSuchCenter {
        /// The index asked for.
        index: usize,
        /// Centres in the layout.
        n_centers: usize,
    },
}

impl fmt::Display for GramError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Coincident { i, j, distance } => write!(
                f,
                "centres {i} and {j} coincide (distance {distance:.3e} m/s): the Gram matrix is singular"
            ),
            Self::NotPositiveDefinite => {
                write!(
                    f,
                    "the Gram matrix is not positive definite (Cholesky failed)"
                )
            }
            Self::IllConditioned { condition_number } => write!(
                f,
                "the Gram matrix is too ill-conditioned (cond₂ = {condition_number:.3e} > {MAX_CONDITION_NUMBER:.0e}); move the centres apart or shorten the length scale"
            ),
            Self::Empty => write!(f, "at least one centre is needed"),
            Self::NoSuchCenter { index, n_centers } => {
                write!(f, "no centre {index}: the layout has {n_centers}")
            }
        }
    }
}

impl std::error::Error for GramError {}

/// `K` and `K⁻¹` for a centre set.
#[derive(Debug, Clone)]
pub struct Gram {
    /// `K` (N×N, symmetric).
    pub matrix: DMatrix<f64>,
    /// `K⁻¹` from the Cholesky factor solved against the identity, not symmetrised (SPEC §7.4).
    /// Stored column-major, so column `j` (the weights of `k_j`) is contiguous.
    pub inverse: DMatrix<f64>,
}

/// Smallest and largest eigenvalue of a symmetric matrix ([`super::spectrum`]: the same sliceable
/// recipe on every platform).
pub use super::spectrum::symmetric_spectrum;

impl Gram {
    /// Builds `K` (7.7) and `K⁻¹`; refuses coincident centres and singular or ill-conditioned `K`.
    ///
    /// The condition check uses the Cholesky factor's diagonal as a cheap lower bound on `cond₂`
    /// (`(max L_ii / min L_ii)² ≤ cond₂(K)`) so it never costs an eigen-decomposition. This is
    /// [`GramBuild`] run to the end: the same recipe as a build spread over frames.
    pub fn new(
        centers: &[Vector3<f64>],
        length_scale: f64,
        kernel: Kernel,
    ) -> Result<Self, GramError> {
        GramBuild::new(centers, length_scale, kernel)?.run()
    }

    /// Number of centres `N`.
    pub fn len(&self) -> usize {
        self.matrix.nrows()
    }

    /// Whether there are no centres (never true for a constructed `Gram`).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// The first pair of centres closer than `tolerance`, if any.
pub fn closest_pair_below(centers: &[Vector3<f64>], tolerance: f64) -> Option<(usize, usize, f64)> {
    for i in 0..centers.len() {
        for j in i + 1..centers.len() {
            let d = (centers[i] - centers[j]).norm();
            if d <= tolerance {
                return Some((i, j, d));
            }
        }
    }
    None
}

/// The centre nearest to `position` other than centre `excluding`, and its distance [m/s];
/// `None` if there is no other centre.
pub fn nearest_center(
    centers: &[Vector3<f64>],
    position: &Vector3<f64>,
    excluding: usize,
) -> Option<(usize, f64)> {
    centers
        .iter()
        .enumerate()
        .filter(|&(i, _)| i != excluding)
        .map(|(i, c)| (i, (c - position).norm()))
        .min_by(|a, b| a.1.total_cmp(&b.1))
}

/// `min_{i≠j} ‖ξ_i − ξ_j‖`, `None` for fewer than two centres.
pub fn min_separation(centers: &[Vector3<f64>]) -> Option<f64> {
    let mut best: Option<f64> = None;
    for i in 0..centers.len() {
        for j in i + 1..centers.len() {
            let d = (centers[i] - centers[j]).norm();
            best = Some(best.map_or(d, |b| b.min(d)));
        }
    }
    best
}
