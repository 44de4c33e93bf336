//! Wendland kernel (SPEC §7.1).

use nalgebra::Vector3;

/// Wendland ψ₃,₁: `W(σ) = max(1 − σ, 0)⁴ (4σ + 1)` for `σ ≥ 0` (SPEC eq. 7.1).
///
/// Positive definite on R³, `W(0) = 1`, zero for `σ ≥ 1` (compact support).
#[inline]
pub fn wendland(sigma: f64) -> f64 {
    let a = 1.0 - sigma;
    if a <= 0.0 {
        return 0.0;
    }
    let a2 = a * a;
    a2 * a2 * (4.0 * sigma + 1.0)
}

/// `𝔎(a, b) = W(‖a − b‖ / ℓ)` (SPEC eq. 7.2); `ℓ` [m/s] is the length scale.
#[inline]
pub fn kernel(a: &Vector3<f64>, b: &Vector3<f64>, length_scale: f64) -> f64 {
    wendland((a - b).norm() / length_scale)
}
