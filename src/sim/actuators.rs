//! Control-output bounds (SPEC §21.1–21.2): the thrust and torque the actuators deliver, and
//! whether they had to clamp the command. The hedge that feeds the clamped part back into the
//! reference models ((21.3)–(21.6)) is formed in the closed loop, where those models live.
//!
//! With every bound `None` (the default) the delivered values are the commanded doubles
//! themselves and no clamp is ever active, so a v1 scenario's numbers are untouched.

use super::scenario::ActuatorsConfig;
use nalgebra::Vector3;

/// Thrust and per-axis torque bounds, and whether hedging is on.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Actuators {
    /// Least thrust [N], if bounded.
    pub thrust_min_n: Option<f64>,
    /// Most thrust [N], if bounded.
    pub thrust_max_n: Option<f64>,
    /// Largest `|τ_i|` per body axis [N·m], if bounded.
    pub torque_max_nm: [Option<f64>; 3],
    /// Pseudo-control hedging (21.3)–(21.6).
    pub hedging: bool,
}

impl Actuators {
    /// From the scenario block.
    pub fn from_config(c: &ActuatorsConfig) -> Self {
        Self {
            thrust_min_n: c.thrust_min_n,
            thrust_max_n: c.thrust_max_n,
            torque_max_nm: c.torque_max_nm,
            hedging: c.hedging,
        }
    }

    /// `u1_sat` (21.1) and whether the thrust clamp is active (the value was replaced): the
    /// minimum is tested first, then the maximum.
    #[inline]
    pub fn clamp_thrust(&self, u1: f64) -> (f64, bool) {
        match (self.thrust_min_n, self.thrust_max_n) {
            (Some(min), _) if u1 < min => (min, true),
            (_, Some(max)) if u1 > max => (max, true),
            _ => (u1, false),
        }
    }

    /// `τ_sat` (21.2) and whether any component was replaced: `T_i` if `τ_i > T_i`, `−T_i` if
    /// `τ_i < −T_i`, else `τ_i`, per axis with a bound.
    #[inline]
    pub fn clamp_torque(&self, tau: &Vector3<f64>) -> (Vector3<f64>, bool) {
        let mut out = *tau;
        let mut active = false;
        for (i, bound) in self.torque_max_nm.iter().enumerate() {
            if let Some(t) = *bound {
                if out[i] > t {
                    out[i] = t;
                    active = true;
                } else if out[i] < -t {
                    out[i] = -t;
                    active = true;
                }
            }
        }
        (out, active)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unbounded_actuators_pass_the_command_through_unchanged() {
        let a = Actuators::default();
        for u1 in [-1.0, 0.0, 9.81, 1e300, f64::NAN] {
            let (sat, active) = a.clamp_thrust(u1);
            assert!(!active);
            assert_eq!(sat.to_bits(), u1.to_bits());
        }
        let tau = Vector3::new(-3.0, 0.0, 1e9);
        assert_eq!(a.clamp_torque(&tau), (tau, false));
    }

    #[test]
    fn bounds_clamp_and_say_so() {
        let a = Actuators {
            thrust_min_n: Some(9.7),
            thrust_max_n: Some(10.4),
            torque_max_nm: [None, Some(0.05), Some(0.01)],
            hedging: true,
        };
        assert_eq!(a.clamp_thrust(9.0), (9.7, true));
        assert_eq!(a.clamp_thrust(11.0), (10.4, true));
        assert_eq!(a.clamp_thrust(10.0), (10.0, false));
        assert_eq!(
            a.clamp_thrust(10.4),
            (10.4, false),
            "at the bound: not replaced"
        );
        let (tau, active) = a.clamp_torque(&Vector3::new(5.0, -0.2, 0.005));
        assert!(active);
        assert_eq!(tau, Vector3::new(5.0, -0.05, 0.005));
    }
}
