//! What the user chose, persisted across restarts (never the runtime state): the edited scenario,
//! the runs compared, the one in detail, and how time runs.

use super::presets::{Preset, Setup};
use super::run::{RunId, RunSpec};
use crate::sim::scenario::{ControllerKind, DisturbanceKind, Scenario};
use serde::{Deserialize, Serialize};

/// Simulation speed range [× real time].
pub const SPEED_RANGE: std::ops::RangeInclusive<f64> = 0.05..=50.0;

/// Speed of a fresh start [× real time]: the loop's 6.3 s period in about 3 s.
pub const DEFAULT_SPEED: f64 = 2.0;

/// What the user chose.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Settings {
    /// The edited scenario; each run flies it with its own controller and overrides.
    pub scenario: Scenario,
    /// Runs flown side by side, in display order (settings saved before run specs existed list
    /// bare controllers here, which read as plain runs).
    pub compare: Vec<RunSpec>,
    /// The run whose centres, gains and plots are shown in detail.
    pub focus: RunId,
    /// Simulated seconds per real second.
    pub speed: f64,
    /// Whether time runs.
    pub playing: bool,
    /// Restart every run when all have reached the horizon.
    pub loop_runs: bool,
}

impl Default for Settings {
    /// The "learning visible" preset on the sine disturbance, flying.
    fn default() -> Self {
        let Setup {
            scenario,
            compare,
            focus,
        } = Preset::LearningVisible.setup(DisturbanceKind::Sine);
        Self {
            scenario,
            compare,
            focus,
            speed: DEFAULT_SPEED,
            playing: true,
            loop_runs: false,
        }
    }
}

impl Settings {
    /// Takes what a preset flies, keeping speed, play and loop.
    pub fn adopt(&mut self, setup: Setup) {
        self.scenario = setup.scenario;
        self.compare = setup.compare;
        self.focus = setup.focus;
        self.normalise();
    }

    /// The speed `x` clamped to [`SPEED_RANGE`]; `None` for a non-finite `x`.
    pub fn clamped_speed(x: f64) -> Option<f64> {
        x.is_finite()
            .then(|| x.clamp(*SPEED_RANGE.start(), *SPEED_RANGE.end()))
    }

    /// Keeps the comparison non-empty, without two runs of one id, and containing the focus; the
    /// speed finite and in range.
    pub fn normalise(&mut self) {
        let mut seen = Vec::new();
        self.compare.retain(|spec| {
            let id = spec.id();
            let new = !seen.contains(&id);
            seen.push(id);
            new
        });
        if !seen.contains(&self.focus) {
            // A focus that names a controller brings its plain run (as choosing it in the UI does).
            match (self.focus.controller(), self.compare.first()) {
                (Some(kind), _) => self.compare.push(RunSpec::plain(kind)),
                (None, Some(first)) => self.focus = first.id(),
                (None, None) => {
                    let spec = RunSpec::plain(ControllerKind::default());
                    self.focus = spec.id();
                    self.compare.push(spec);
                }
            }
        }
        self.speed = Self::clamped_speed(self.speed).unwrap_or(1.0);
    }

    /// The spec of the focused run.
    pub fn focused_spec(&self) -> Option<&RunSpec> {
        self.compare.iter().find(|s| s.has_id(&self.focus))
    }

    /// Whether `kind` can fly the edited scenario: every controller but `rkhs_custom`, which
    /// needs the centres a drag leaves in the scenario.
    pub fn offers(&self, kind: ControllerKind) -> bool {
        kind != ControllerKind::RkhsCustom || !self.scenario.rkhs.custom.centers.is_empty()
    }
}
