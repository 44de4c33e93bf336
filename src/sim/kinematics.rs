//! Frames and Euler-angle kinematics (SPEC §1–§2).
//!
//! Inertial frame North-East-Down, body z axis down, 3-2-1 Euler angles `η = [φ, θ, ψ]`.

use super::trig::sin_cos;
use nalgebra::{Matrix3, Vector3};

/// Sines and cosines of the Euler angles, computed once per evaluation and shared by every
/// matrix below (the right-hand side needs `R e3`, `Γ_J` and `J` at the same angles).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EulerTrig {
    sf: f64,
    cf: f64,
    st: f64,
    ct: f64,
    sp: f64,
    cp: f64,
}

impl EulerTrig {
    /// `sin`, `cos` of `φ, θ, ψ`.
    #[inline]
    pub fn new(eta: &Vector3<f64>) -> Self {
        let (sf, cf) = sin_cos(eta.x);
        let (st, ct) = sin_cos(eta.y);
        let (sp, cp) = sin_cos(eta.z);
        Self {
            sf,
            cf,
            st,
            ct,
            sp,
            cp,
        }
    }

    /// `R(φ,θ,ψ) = R_z(ψ) R_y(θ) R_x(φ)`, body → inertial (SPEC eq. 2.1).
    pub fn world_from_body(&self) -> Matrix3<f64> {
        let Self {
            sf,
            cf,
            st,
            ct,
            sp,
            cp,
        } = *self;
        Matrix3::new(
            cp * ct,
            cp * st * sf - sp * cf,
            cp * st * cf + sp * sf,
            sp * ct,
            sp * st * sf + cp * cf,
            sp * st * cf - cp * sf,
            -st,
            ct * sf,
            ct * cf,
        )
    }

    /// Third column of `R`, the body z axis in the inertial frame: `R e3` (SPEC eq. 2.2).
    #[inline]
    pub fn body_z_in_world(&self) -> Vector3<f64> {
        let Self {
            sf,
            cf,
            st,
            ct,
            sp,
            cp,
        } = *self;
        Vector3::new(cp * st * cf + sp * sf, sp * st * cf - cp * sf, ct * cf)
    }

    /// `Γ_J(φ,θ)` with `η̇ = Γ_J ω` (SPEC eq. 2.3); singular at `|θ| = π/2`.
    #[inline]
    pub fn euler_rates_from_body_rates(&self) -> Matrix3<f64> {
        let Self { sf, cf, st, ct, .. } = *self;
        let tt = st / ct;
        Matrix3::new(1.0, sf * tt, cf * tt, 0.0, cf, -sf, 0.0, sf / ct, cf / ct)
    }

    /// `J = Γ_J⁻¹` with `ω = J η̇` (SPEC eq. 2.4).
    #[inline]
    pub fn body_rates_from_euler_rates(&self) -> Matrix3<f64> {
        let Self { sf, cf, st, ct, .. } = *self;
        Matrix3::new(1.0, 0.0, -st, 0.0, cf, sf * ct, 0.0, -sf, cf * ct)
    }
}

/// Rotation body → inertial, `R(φ,θ,ψ) = R_z(ψ) R_y(θ) R_x(φ)` (SPEC eq. 2.1).
pub fn world_from_body(eta: &Vector3<f64>) -> Matrix3<f64> {
    EulerTrig::new(eta).world_from_body()
}

/// Third column of `R`, the body z axis in the inertial frame: `R e3` (SPEC eq. 2.2).
///
/// Thrust `u1` acts along `−R e3`.
pub fn body_z_in_world(eta: &Vector3<f64>) -> Vector3<f64> {
    EulerTrig::new(eta).body_z_in_world()
}

/// Euler-angle rates from body rates, `η̇ = Γ_J(φ,θ) ω` (SPEC eq. 2.3); singular at `|θ| = π/2`.
pub fn euler_rates_from_body_rates(phi: f64, theta: f64) -> Matrix3<f64> {
    EulerTrig::new(&Vector3::new(phi, theta, 0.0)).euler_rates_from_body_rates()
}

/// Body rates from Euler-angle rates, `ω = J(φ,θ) η̇` with `J = Γ_J⁻¹` (SPEC eq. 2.4).
pub fn body_rates_from_euler_rates(phi: f64, theta: f64) -> Matrix3<f64> {
    EulerTrig::new(&Vector3::new(phi, theta, 0.0)).body_rates_from_euler_rates()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_is_orthonormal_and_its_third_column_matches() {
        let eta = Vector3::new(0.3, -0.2, 1.1);
        let r = world_from_body(&eta);
        assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-15);
        assert!((r.column(2) - body_z_in_world(&eta)).norm() < 1e-16);
    }

    #[test]
    fn rate_maps_are_inverse() {
        let (phi, theta) = (0.4, -0.7);
        let m = euler_rates_from_body_rates(phi, theta) * body_rates_from_euler_rates(phi, theta);
        assert!((m - Matrix3::identity()).norm() < 1e-14, "Γ_J·J = {m}");
    }
}
