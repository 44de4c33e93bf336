//! Thrust magnitude and desired attitude from the virtual control (SPEC §8).

use super::trig::sin_cos;
use nalgebra::Vector3;

/// Thrust and attitude command realising a virtual control `μ`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThrustCommand {
    /// `u1 = ‖a‖` [N] (8.1).
    pub thrust_n: f64,
    /// `η_d = [φ_d, θ_d, ψ_u]` [rad] (8.5).
    pub attitude_rad: Vector3<f64>,
    /// `m_est g − μ_z` [N]; the inversion assumes it is > 0 (no clamp is applied).
    pub mg_minus_mu_z: f64,
}

/// Inverts `μ = −u1 R(φ_d, θ_d, ψ_u) e3 + m_est g e3` (SPEC eqs. 8.1–8.5):
///
/// `a = [−μ_x, −μ_y, m_est g − μ_z]`, `u1 = ‖a‖`, `b_x = cψ a_x + sψ a_y`, `b_y = sψ a_x − cψ a_y`,
/// `θ_d = atan2(b_x, a_z)`, `φ_d = atan2(b_y, √(b_x² + a_z²))`.
pub fn invert(
    mu: &Vector3<f64>,
    mass_estimate_kg: f64,
    gravity_mps2: f64,
    yaw_rad: f64,
) -> ThrustCommand {
    invert_with_yaw_trig(
        mu,
        mass_estimate_kg,
        gravity_mps2,
        yaw_rad,
        sin_cos(yaw_rad),
    )
}

/// [`invert`] with `(sin ψ_u, cos ψ_u)` precomputed (the yaw command is constant over a run).
pub fn invert_with_yaw_trig(
    mu: &Vector3<f64>,
    mass_estimate_kg: f64,
    gravity_mps2: f64,
    yaw_rad: f64,
    (s, c): (f64, f64),
) -> ThrustCommand {
    let mg_minus_mu_z = mass_estimate_kg * gravity_mps2 - mu.z;
    let a = Vector3::new(-mu.x, -mu.y, mg_minus_mu_z);
    let bx = c * a.x + s * a.y;
    let by = s * a.x - c * a.y;
    let theta = bx.atan2(a.z);
    let phi = by.atan2((bx * bx + a.z * a.z).sqrt());
    ThrustCommand {
        thrust_n: a.norm(),
        attitude_rad: Vector3::new(phi, theta, yaw_rad),
        mg_minus_mu_z,
    }
}
