//! Online centre growth (SPEC §22): the rule that decides, between two RK4 steps, whether the
//! current velocity becomes a new kernel centre, and the record of what it has added.
//!
//! The arithmetic of an addition (the bordered inverse (22.2)–(22.5)) is
//! [`RkhsTerm::append_center`](super::rkhs::RkhsTerm::append_center); where in the run the check
//! happens (after `x_{k+1}`, before its first RK stage) is the simulation's
//! (`Simulation::step`).

use super::scenario::GrowthConfig;

/// When a centre is added: `N < N_max`, `t − t_last ≥ Δ_min` and `P_N(v) > P̄` (22.1)–(22.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GrowthRule {
    /// `P̄`, in (0, 1).
    pub power_threshold: f64,
    /// `N_max`.
    pub max_centers: usize,
    /// `Δ_min` [s].
    pub min_interval_s: f64,
}

impl GrowthRule {
    /// The rule of an enabled `rkhs.growth` block; `None` when growth is off.
    pub fn from_config(c: &GrowthConfig) -> Option<Self> {
        c.enabled.then_some(Self {
            power_threshold: c.power_threshold,
            max_centers: c.max_centers as usize,
            min_interval_s: c.min_interval_s,
        })
    }

    /// Whether the power function is worth evaluating at `t_s` with `n_centers` centres: room
    /// for another centre and `t − t_last ≥ Δ_min`, the doubles compared as they are — no
    /// tolerance, no counting of steps (`0.149 − 0.099 = 0.04999999999999999 < 0.05`).
    pub fn is_due(&self, n_centers: usize, t_s: f64, log: &GrowthLog) -> bool {
        n_centers < self.max_centers && t_s - log.last_added_s >= self.min_interval_s
    }

    /// Whether `P_N(v) = sqrt(max(0, s))` exceeds `P̄` for the Schur complement `s` of (22.2).
    pub fn admits(&self, schur_complement: f64) -> bool {
        schur_complement.max(0.0).sqrt() > self.power_threshold
    }
}

/// What growth has done in a run so far.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GrowthLog {
    /// `t_last` [s]: when the last centre was added (`−∞` before the first).
    pub last_added_s: f64,
    /// Centres added since the run started.
    pub centers_added: usize,
}

impl Default for GrowthLog {
    fn default() -> Self {
        Self {
            last_added_s: f64::NEG_INFINITY,
            centers_added: 0,
        }
    }
}

impl GrowthLog {
    /// Records an addition at `t_s`.
    pub fn record(&mut self, t_s: f64) {
        self.last_added_s = t_s;
        self.centers_added += 1;
    }

    /// When the last centre was added [s], `None` if none was.
    pub fn last_added_at_s(&self) -> Option<f64> {
        (self.centers_added > 0).then_some(self.last_added_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_interval_is_compared_as_doubles() {
        let rule = GrowthRule {
            power_threshold: 0.5,
            max_centers: 10,
            min_interval_s: 0.05,
        };
        let mut log = GrowthLog::default();
        assert!(rule.is_due(1, 0.0, &log), "t_last = −∞ at the start");
        log.record(99.0 * 0.001);
        assert!(!rule.is_due(1, 149.0 * 0.001, &log), "0.149 − 0.099 < 0.05");
        assert!(rule.is_due(1, 150.0 * 0.001, &log));
        assert!(!rule.is_due(10, 1.0, &log), "N_max reached");
        assert_eq!(log.last_added_at_s(), Some(0.099));
    }

    #[test]
    fn the_threshold_is_strict() {
        let rule = GrowthRule {
            power_threshold: 0.5,
            max_centers: 10,
            min_interval_s: 0.0,
        };
        assert!(!rule.admits(0.25), "P_N = 0.5 is not above 0.5");
        assert!(rule.admits(0.2500001));
        assert!(!rule.admits(-1.0));
        assert!(!rule.admits(f64::NAN));
    }
}
