//! The `actuators` block: bounds on the commanded thrust and torque, and pseudo-control hedging
//! (SPEC §21). `null` means unbounded.

use super::ScenarioError;
use super::checks::{field, non_negative, positive};
use serde::{Deserialize, Serialize};

/// Control-output bounds and hedging (SPEC §21); every bound `null` (unbounded) by default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct ActuatorsConfig {
    /// Least thrust the rotors deliver [N] (`null`; else ≥ 0).
    pub thrust_min_n: Option<f64>,
    /// Most thrust the rotors deliver [N] (`null`; else > 0 and above `thrust_min_n`).
    pub thrust_max_n: Option<f64>,
    /// Largest `|τ_i|` per body axis [N·m] (`[null, null, null]`; each else > 0).
    pub torque_max_nm: [Option<f64>; 3],
    /// Slow the reference models by what the actuators could not deliver (21.3)–(21.6) (false).
    pub hedging: bool,
}

impl ActuatorsConfig {
    /// Whether every bound is `null` (the clamps can never act).
    pub fn is_unbounded(&self) -> bool {
        self.thrust_min_n.is_none()
            && self.thrust_max_n.is_none()
            && self.torque_max_nm.iter().all(Option::is_none)
    }

    /// `thrust_min_n` ≥ 0, `thrust_max_n` > 0, both numbers ⇒ `thrust_min_n < thrust_max_n`,
    /// each torque bound > 0; `at` is the block's path.
    pub fn validate(&self, at: &str) -> Result<(), ScenarioError> {
        if let Some(min) = self.thrust_min_n {
            non_negative(&field(at, "thrust_min_n"), min)?;
        }
        if let Some(max) = self.thrust_max_n {
            positive(&field(at, "thrust_max_n"), max)?;
        }
        if let (Some(min), Some(max)) = (self.thrust_min_n, self.thrust_max_n)
            && min >= max
        {
            return Err(ScenarioError::new(
                field(at, "thrust_min_n"),
                format!("must be < thrust_max_n = {max}, got {min}"),
            ));
        }
        let torque = field(at, "torque_max_nm");
        for (k, bound) in self.torque_max_nm.iter().enumerate() {
            if let Some(t) = bound {
                positive(&format!("{torque}[{k}]"), *t)?;
            }
        }
        Ok(())
    }
}
