//! The kernel family of SPEC §19: three compactly supported Wendland functions and two global
//! kernels, each a radial function `W(σ)` of `σ = ‖a − b‖ / ℓ` (7.2).
//!
//! Every function is evaluated exactly as (19.1)–(19.5) write it, products left to right, so the
//! numbers are those of the reference to the last bit where only `+ − × /` are involved.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// The radial function `W` of the kernel `𝔎(a, b) = W(‖a − b‖/ℓ)` (`rkhs.kernel`,
/// `inner_loop.rkhs.kernel`; JSON names as in SPEC §19).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub enum Kernel {
    /// Wendland ψ₃,₁ (C²), the v1 kernel (19.1).
    #[default]
    #[serde(rename = "wendland_3_1")]
    Wendland31,
    /// Wendland ψ₃,₂ (C⁴) (19.2).
    #[serde(rename = "wendland_3_2")]
    Wendland32,
    /// Wendland ψ₃,₃ (C⁶) (19.3).
    #[serde(rename = "wendland_3_3")]
    Wendland33,
    /// Gaussian `exp(−σ²)` (19.4), not compactly supported.
    #[serde(rename = "gaussian")]
    Gaussian,
    /// Inverse multiquadric `1/√(1 + σ²)` (19.5), not compactly supported.
    #[serde(rename = "inverse_multiquadric")]
    InverseMultiquadric,
}

impl Kernel {
    /// Every kernel, in the order of SPEC §19.
    pub const ALL: [Self; 5] = [
        Self::Wendland31,
        Self::Wendland32,
        Self::Wendland33,
        Self::Gaussian,
        Self::InverseMultiquadric,
    ];

    /// The JSON name.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Wendland31 => "wendland_3_1",
            Self::Wendland32 => "wendland_3_2",
            Self::Wendland33 => "wendland_3_3",
            Self::Gaussian => "gaussian",
            Self::InverseMultiquadric => "inverse_multiquadric",
        }
    }

    /// `W = 0` for `σ ≥ 1` (the Wendland functions): only centres within one length scale
    /// contribute to `k(v)`, and the centre grid can find them.
    pub fn is_compactly_supported(self) -> bool {
        matches!(self, Self::Wendland31 | Self::Wendland32 | Self::Wendland33)
    }

    /// `W(σ)` for `σ ≥ 0`, with `t = max(1 − σ, 0)` (SPEC eqs. 19.1–19.5):
    ///
    /// * ψ₃,₁: `t·t·t·t·(4σ + 1)`
    /// * ψ₃,₂: `(t·t·t·t·t·t) · (((35σ + 18)σ + 3)/3)`
    /// * ψ₃,₃: `(t·t·t·t·t·t·t·t) · (((32σ + 25)σ + 8)σ + 1)`
    /// * Gaussian: `exp(−(σ·σ))`
    /// * inverse multiquadric: `1/√(1 + σ·σ)`
    ///
    /// All are positive definite on R³ with `W(0) = 1`. The Wendland kernels return exactly `0`
    /// for every `σ ≥ 1`, also `σ = ∞` (centres 1e300 apart), where the polynomial factor would
    /// otherwise make `0 · ∞ = NaN`; a NaN `σ` still gives NaN.
    #[inline]
    pub fn value(self, sigma: f64) -> f64 {
        if sigma >= 1.0 && self.is_compactly_supported() {
            return 0.0;
        }
        let t = || (1.0 - sigma).max(0.0);
        match self {
            Self::Wendland31 => {
                let t = t();
                t * t * t * t * (4.0 * sigma + 1.0)
            }
            Self::Wendland32 => {
                let t = t();
                (t * t * t * t * t * t) * (((35.0 * sigma + 18.0) * sigma + 3.0) / 3.0)
            }
            Self::Wendland33 => {
                let t = t();
                (t * t * t * t * t * t * t * t)
                    * (((32.0 * sigma + 25.0) * sigma + 8.0) * sigma + 1.0)
            }
            Self::Gaussian => (-(sigma * sigma)).exp(),
            Self::InverseMultiquadric => 1.0 / (1.0 + sigma * sigma).sqrt(),
        }
    }

    /// `𝔎(a, b) = W(‖a − b‖ / ℓ)` (SPEC eq. 7.2), `‖a − b‖ = sqrt(d_x·d_x + d_y·d_y + d_z·d_z)`;
    /// `ℓ` is the length scale.
    #[inline]
    pub fn between(self, a: &Vector3<f64>, b: &Vector3<f64>, length_scale: f64) -> f64 {
        self.value((a - b).norm() / length_scale)
    }
}

/// Wendland ψ₃,₁, the default kernel (SPEC eqs. 7.1, 19.1).
#[inline]
pub fn wendland(sigma: f64) -> f64 {
    Kernel::Wendland31.value(sigma)
}

/// `𝔎(a, b)` of the default kernel (SPEC eq. 7.2); `ℓ` [m/s] is the length scale.
#[inline]
pub fn kernel(a: &Vector3<f64>, b: &Vector3<f64>, length_scale: f64) -> f64 {
    Kernel::Wendland31.between(a, b, length_scale)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kernel_is_one_at_zero_and_the_wendlands_vanish_from_one_on() {
        for k in Kernel::ALL {
            assert_eq!(k.value(0.0), 1.0, "{}", k.as_str());
            for sigma in [1.0, 1.0 + 1e-12, 2.0, 5.0] {
                assert_eq!(
                    k.value(sigma) == 0.0,
                    k.is_compactly_supported(),
                    "{} at σ = {sigma}",
                    k.as_str()
                );
            }
        }
    }

    #[test]
    fn the_wendlands_are_zero_at_infinity_not_nan() {
        for k in Kernel::ALL
            .into_iter()
            .filter(|k| k.is_compactly_supported())
        {
            assert_eq!(k.value(f64::INFINITY), 0.0, "{}", k.as_str());
            assert_eq!(k.value(1e300), 0.0, "{}", k.as_str());
            assert!(k.value(f64::NAN).is_nan(), "{}", k.as_str());
        }
    }

    #[test]
    fn the_v1_order_would_differ_in_the_last_bit() {
        // Guards the evaluation order of (19.1): at σ = 0.2, (t·t)·(t·t) ≠ t·t·t·t.
        let sigma = 0.2_f64;
        let t = 1.0 - sigma;
        let left_to_right = t * t * t * t * (4.0 * sigma + 1.0);
        let squared = (t * t) * (t * t) * (4.0 * sigma + 1.0);
        assert_eq!(wendland(sigma), left_to_right);
        assert_ne!(left_to_right, squared, "pick a σ where the orders differ");
    }
}
