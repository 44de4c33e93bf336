//! Rigid-body quadcopter (SPEC §3): translational and rotational dynamics, NED frame.
//!
//! Rotor dynamics are not modelled; thrust `u1` and torque `τ` act instantly, unsaturated.

use super::kinematics::EulerTrig;
use super::scenario::PlantConfig;
use nalgebra::Vector3;

/// Physical parameters of the vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct Plant {
    /// `m` [kg].
    pub mass_kg: f64,
    /// `g` [m/s²], acting along +z (down).
    pub gravity_mps2: f64,
    /// `D = ½ ρ S c_D` per inertial axis [kg/m] (3.2).
    pub drag_kgpm: Vector3<f64>,
    /// Principal inertias `I` [kg·m²].
    pub inertia_kgm2: Vector3<f64>,
}

/// Time derivatives of the plant states.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantRates {
    /// `ṙ` [m/s].
    pub position: Vector3<f64>,
    /// `v̇` [m/s²].
    pub velocity: Vector3<f64>,
    /// `η̇` [rad/s].
    pub euler: Vector3<f64>,
    /// `ω̇` [rad/s²].
    pub body_rates: Vector3<f64>,
}

impl Plant {
    /// From the scenario block; `D = ½ ρ S c_D`.
    pub fn from_config(c: &PlantConfig) -> Self {
        Self {
            mass_kg: c.mass_kg,
            gravity_mps2: c.gravity_mps2,
            drag_kgpm: Vector3::from(c.drag_coefficients)
                * (0.5 * c.air_density_kgpm3 * c.reference_area_m2),
            inertia_kgm2: c.inertia_kgm2.into(),
        }
    }

    /// The plant right-hand side (SPEC eqs. 3.1–3.4) at the state's Euler angles `euler`:
    ///
    /// * `ṙ = v` (3.1)
    /// * `m v̇ = −u1 R(η) e3 + m g e3 − D ⊙ (‖v‖ v) + F_dist` (3.2)
    /// * `η̇ = Γ_J(φ,θ) ω` (3.3)
    /// * `I ω̇ = τ − ω × (I ω) + τ_dist`, solved element-wise (3.4)
    #[allow(clippy::too_many_arguments)]
    pub fn rates(
        &self,
        velocity_mps: &Vector3<f64>,
        euler: &EulerTrig,
        body_rates_radps: &Vector3<f64>,
        thrust_n: f64,
        torque_nm: &Vector3<f64>,
        force_dist_n: &Vector3<f64>,
        torque_dist_nm: &Vector3<f64>,
    ) -> PlantRates {
        let v = velocity_mps;
        let w = body_rates_radps;
        let speed = v.norm();
        let mut force = -euler.body_z_in_world() * thrust_n
            - self.drag_kgpm.component_mul(&(v * speed))
            + force_dist_n;
        force.z += self.mass_kg * self.gravity_mps2;
        let gyro = w.cross(&self.inertia_kgm2.component_mul(w));
        PlantRates {
            position: *v,
            velocity: force / self.mass_kg,
            euler: euler.euler_rates_from_body_rates() * w,
            body_rates: (torque_nm - gyro + torque_dist_nm).component_div(&self.inertia_kgm2),
        }
    }
}
