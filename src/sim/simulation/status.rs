//! Where a run stands, and what became of a change asked of it.

use crate::scenario::ScenarioError;
use std::fmt;

/// Where a run stands.
#[derive(Debug, Clone, PartialEq)]
pub enum Status {
    /// Steps remain.
    Running,
    /// All `K` steps done, all states finite.
    Finished,
    /// A state became non-finite at `t_s`; the run stopped there.
    Diverged {
        /// `t_k` of the first non-finite sample [s].
        t_s: f64,
        /// Which component, and the largest component one step earlier.
        reason: String,
    },
}

impl Status {
    /// Steps remain.
    pub fn is_running(&self) -> bool {
        matches!(self, Self::Running)
    }

    /// The run stopped on a non-finite state.
    pub fn is_diverged(&self) -> bool {
        matches!(self, Self::Diverged { .. })
    }
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Running => write!(f, "running"),
            Self::Finished => write!(f, "finished"),
            Self::Diverged { t_s, reason } => write!(f, "diverged at t = {t_s:.3} s: {reason}"),
        }
    }
}

/// Why a live change was not applied.
#[derive(Debug, Clone, PartialEq)]
pub enum ChangeError {
    /// The new scenario is invalid (the run continues unchanged).
    Invalid(ScenarioError),
    /// The change alters the state layout or the time grid: restart to apply it.
    NeedsRestart(String),
}

impl fmt::Display for ChangeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Invalid(e) => write!(f, "{e}"),
            Self::NeedsRestart(why) => write!(f, "needs a restart: {why}"),
        }
    }
}

impl std::error::Error for ChangeError {}

impl From<ScenarioError> for ChangeError {
    fn from(e: ScenarioError) -> Self {
        Self::Invalid(e)
    }
}

/// How [`super::Simulation::apply_or_restart`] took a change.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Applied {
    /// In flight: the state (every learned weight included) and the time were kept.
    Live,
    /// From `t = 0`: the change alters the time grid or the state layout, for this reason.
    Restarted(String),
}
