//! The experiment the app shows: several controllers flying the same scenario side by side, the
//! commands that change it, and how many fixed steps each frame advances.
//!
//! No UI dependency: the app's widgets emit [`Command`]s, [`Workbench::apply`] is the one place
//! they take effect, and the widgets read the runs' state back. Every change is applied live
//! when the state layout allows it (dead zone, disturbance, gains, centre positions); a change
//! of the number of centres or of the time grid restarts the runs it concerns, and says so.

use crate::presets::Preset;
use crate::sim::history::DEFAULT_CAPACITY;
use crate::sim::scenario::{ControllerKind, DisturbanceKind, Scenario, ScenarioError};
use crate::sim::simulation::too_close;
use crate::sim::{Applied, Prepared, Simulation, Status};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Fixed steps one run may take per frame: bounds the frame time whatever the speed setting.
pub const MAX_STEPS_PER_FRAME: u64 = 4000;

/// Simulation speed range [× real time].
pub const SPEED_RANGE: std::ops::RangeInclusive<f64> = 0.05..=50.0;

/// A dragged centre may come no closer than this fraction of `ℓ` to another centre: the Gram
/// matrix would be singular to working precision long before the centres meet exactly (the core
/// itself refuses only `1e-9 ℓ`, or an ill-conditioned matrix).
pub const MOVE_MIN_SEPARATION_FRACTION: f64 = 1e-3;

/// What the user chose; persisted across restarts (never the runtime state).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Settings {
    /// The edited scenario; each run uses it with its own `controller.kind`.
    pub scenario: Scenario,
    /// Controllers flown side by side, in display order.
    pub compare: Vec<ControllerKind>,
    /// The controller whose centres, gains and plots are shown in detail.
    pub focus: ControllerKind,
    /// Simulated seconds per real second.
    pub speed: f64,
    /// Whether time runs.
    pub playing: bool,
    /// Restart every run when all have reached the horizon.
    pub loop_runs: bool,
}

impl Default for Settings {
    fn default() -> Self {
        Preset::LearningVisible.settings(DisturbanceKind::Sine)
    }
}

/// One controller's run.
#[derive(Debug, Clone)]
pub struct Run {
    /// The controller (its kind may become `rkhs_custom` when a centre is dragged).
    pub kind: ControllerKind,
    /// The simulation.
    pub sim: Simulation,
}

/// How serious a notice is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Level {
    /// Something happened as asked, with a side effect worth knowing (a restart).
    Info,
    /// The change was refused or adjusted.
    Warning,
}

/// A message for the user about the last change.
#[derive(Debug, Clone, PartialEq)]
pub struct Notice {
    /// Severity.
    pub level: Level,
    /// What happened, in words.
    pub text: String,
}

/// Everything the UI can ask for.
#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    /// Start or stop time.
    SetPlaying(bool),
    /// Restart every run from `t = 0`.
    Reset,
    /// Advance every run by this many simulated seconds (rounded to whole steps), paused or not.
    Step(f64),
    /// Simulated seconds per real second (clamped to [`SPEED_RANGE`]).
    SetSpeed(f64),
    /// Restart automatically at the horizon.
    SetLoop(bool),
    /// Replace the settings by a preset (restarts).
    ApplyPreset(Preset),
    /// Outer dead-zone width `d` (live).
    SetDeadZone(f64),
    /// Disturbance waveform (live).
    SetDisturbance(DisturbanceKind),
    /// Amplitude `A` [N] of the active waveform (live).
    SetDisturbanceAmplitude(f64),
    /// Kernel length scale `ℓ` [m/s] (live).
    SetLengthScale(f64),
    /// Kernel adaptation rate `γ_N` (live).
    SetKernelGamma(f64),
    /// Cube lattice: centres per axis and spacing [m/s] (a new `n` restarts the cube run).
    SetCube {
        /// `n_per_axis`.
        n_per_axis: u32,
        /// `spacing` [m/s].
        spacing: f64,
    },
    /// Torus layout (a new centre count restarts the torus run).
    SetTorus {
        /// `n_rings`.
        n_rings: u32,
        /// `n_per_ring`.
        n_per_ring: u32,
        /// `radius` [m/s].
        radius: f64,
    },
    /// Which controller is shown in detail (added to the comparison if absent).
    SetFocus(ControllerKind),
    /// Add or remove a controller from the comparison.
    SetCompared(ControllerKind, bool),
    /// Move centre `index` of the focused run to `position` [m/s] (live; the layout becomes custom).
    MoveCenter {
        /// Centre index.
        index: usize,
        /// New position [m/s].
        position: [f64; 3],
    },
    /// Replace the scenario (import), restarting every run.
    LoadScenario(Box<Scenario>),
}

/// The runs and the settings they come from.
#[derive(Debug, Clone)]
pub struct Workbench {
    settings: Settings,
    runs: Vec<Run>,
    notice: Option<Notice>,
    /// Fractional steps carried between frames so the average speed is exact.
    step_debt: f64,
}

impl Workbench {
    /// Builds the runs of `settings`; settings that no longer validate (e.g. an old saved file) are
    /// replaced by the defaults, with a notice.
    pub fn new(settings: Settings) -> Self {
        let mut wb = Self {
            settings,
            runs: Vec::new(),
            notice: None,
            step_debt: 0.0,
        };
        wb.normalise_settings();
        if let Err(e) = wb.rebuild_runs() {
            wb.settings = Settings::default();
            wb.normalise_settings();
            // The defaults are valid by construction (tested), so this cannot fail twice.
            let _ = wb.rebuild_runs();
            wb.warn(format!(
                "the saved scenario was not usable ({e}); defaults restored"
            ));
        }
        wb
    }

    /// The user's settings.
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// Runs, in comparison order.
    pub fn runs(&self) -> &[Run] {
        &self.runs
    }

    /// The focused run.
    pub fn focused(&self) -> Option<&Run> {
        self.runs.iter().find(|r| r.kind == self.settings.focus)
    }

    /// Mutable access to the focused run (for cached diagnostics).
    pub fn focused_mut(&mut self) -> Option<&mut Run> {
        let focus = self.settings.focus;
        self.runs.iter_mut().find(|r| r.kind == focus)
    }

    /// The last notice, if any.
    pub fn notice(&self) -> Option<&Notice> {
        self.notice.as_ref()
    }

    /// Clears the notice.
    pub fn dismiss_notice(&mut self) {
        self.notice = None;
    }

    /// Simulated time of the focused run [s].
    pub fn time_s(&self) -> f64 {
        self.focused()
            .or(self.runs.first())
            .map_or(0.0, |r| r.sim.time_s())
    }

    /// Whether any run still has steps to take.
    pub fn any_running(&self) -> bool {
        self.runs.iter().any(|r| r.sim.status().is_running())
    }

    fn warn(&mut self, text: String) {
        self.notice = Some(Notice {
            level: Level::Warning,
            text,
        });
    }

    fn inform(&mut self, text: String) {
        self.notice = Some(Notice {
            level: Level::Info,
            text,
        });
    }

    /// The scenario of one controller: the edited scenario with that `controller.kind`.
    pub fn scenario_for(&self, kind: ControllerKind) -> Scenario {
        let mut s = self.settings.scenario.clone();
        s.controller.kind = kind;
        s
    }

    /// Keeps the comparison non-empty, without duplicates, and containing the focus.
    fn normalise_settings(&mut self) {
        let s = &mut self.settings;
        let mut seen = Vec::new();
        s.compare.retain(|k| {
            let new = !seen.contains(k);
            seen.push(*k);
            new
        });
        if !s.compare.contains(&s.focus) {
            s.compare.push(s.focus);
        }
        s.speed = s.speed.clamp(*SPEED_RANGE.start(), *SPEED_RANGE.end());
        if !s.speed.is_finite() {
            s.speed = 1.0;
        }
    }

    /// A run of `scenario` recording the history the plots draw.
    fn fly(scenario: Scenario) -> Result<Simulation, ScenarioError> {
        Simulation::new(scenario).map(|sim| sim.with_history(DEFAULT_CAPACITY))
    }

    /// Restarts every run from the settings.
    fn rebuild_runs(&mut self) -> Result<(), String> {
        let runs = self
            .settings
            .compare
            .iter()
            .map(|&kind| {
                Self::fly(self.scenario_for(kind))
                    .map(|sim| Run { kind, sim })
                    .map_err(|e| format!("{}: {e}", kind.as_str()))
            })
            .collect::<Result<Vec<_>, _>>()?;
        self.runs = runs;
        self.step_debt = 0.0;
        Ok(())
    }

    /// Applies a new edited scenario to every run: live where possible, restarting the runs whose
    /// state layout changes. Refused as a whole (nothing changes) if any run rejects it.
    fn change_scenario(&mut self, scenario: Scenario) {
        // Build every run's model before touching any run, so a refused change leaves all of
        // them as they were, and no model is built twice.
        let mut built = Vec::with_capacity(self.runs.len());
        for run in &self.runs {
            let mut s = scenario.clone();
            s.controller.kind = run.kind;
            match Prepared::new(s) {
                Ok(prepared) => built.push(prepared),
                Err(e) => {
                    self.warn(format!("change refused: {e}"));
                    return;
                }
            }
        }
        self.settings.scenario = scenario;
        let mut restarted = Vec::new();
        for (run, prepared) in self.runs.iter_mut().zip(built) {
            if let Applied::Restarted(why) = run.sim.apply_or_restart(prepared) {
                restarted.push(format!("{} ({why})", run.kind.as_str()));
            }
        }
        if restarted.is_empty() {
            self.notice = None;
        } else {
            self.inform(format!("restarted {}", restarted.join(", ")));
        }
    }

    /// Applies one command (the only place the UI changes the experiment).
    pub fn apply(&mut self, command: Command) {
        let mut s = self.settings.scenario.clone();
        match command {
            Command::SetPlaying(on) => self.settings.playing = on,
            Command::Reset => {
                if let Err(e) = self.rebuild_runs() {
                    self.warn(e);
                }
                self.notice = None;
            }
            Command::Step(seconds) => {
                let dt = self.settings.scenario.dt_s;
                let steps = (seconds / dt).round().max(1.0) as u64;
                for run in &mut self.runs {
                    run.sim.advance(steps);
                }
            }
            Command::SetLoop(on) => self.settings.loop_runs = on,
            Command::SetSpeed(x) => {
                let clamped = x.clamp(*SPEED_RANGE.start(), *SPEED_RANGE.end());
                if x.is_finite() {
                    self.settings.speed = clamped;
                }
            }
            Command::ApplyPreset(p) => {
                let (playing, speed, loop_runs) = (
                    self.settings.playing,
                    self.settings.speed,
                    self.settings.loop_runs,
                );
                self.settings = p.settings_from(&self.settings.scenario);
                self.settings.playing = playing;
                self.settings.speed = speed;
                self.settings.loop_runs = loop_runs;
                self.normalise_settings();
                if let Err(e) = self.rebuild_runs() {
                    self.warn(e);
                } else {
                    self.inform(format!("preset: {}", p.label()));
                }
            }
            Command::SetDeadZone(d) => {
                s.outer_loop.dead_zone = d;
                self.change_scenario(s);
            }
            Command::SetDisturbance(kind) => {
                s.disturbance.kind = kind;
                self.change_scenario(s);
            }
            Command::SetDisturbanceAmplitude(a) => {
                s.disturbance.set_amplitude_n(a);
                self.change_scenario(s);
            }
            Command::SetLengthScale(l) => {
                s.rkhs.length_scale = l;
                self.change_scenario(s);
            }
            Command::SetKernelGamma(g) => {
                s.rkhs.gamma = g;
                self.change_scenario(s);
            }
            Command::SetCube {
                n_per_axis,
                spacing,
            } => {
                s.rkhs.cube.n_per_axis = n_per_axis;
                s.rkhs.cube.spacing = spacing;
                self.change_scenario(s);
            }
            Command::SetTorus {
                n_rings,
                n_per_ring,
                radius,
            } => {
                s.rkhs.torus.n_rings = n_rings;
                s.rkhs.torus.n_per_ring = n_per_ring;
                s.rkhs.torus.radius = radius;
                self.change_scenario(s);
            }
            Command::SetFocus(kind) => {
                self.settings.focus = kind;
                self.add_compared(kind);
            }
            Command::SetCompared(kind, on) => {
                if on {
                    self.add_compared(kind);
                } else if self.settings.compare.len() > 1 {
                    self.settings.compare.retain(|k| *k != kind);
                    self.runs.retain(|r| r.kind != kind);
                    if self.settings.focus == kind {
                        self.settings.focus = self.settings.compare[0];
                    }
                } else {
                    self.warn("at least one controller must fly".to_owned());
                }
            }
            Command::MoveCenter { index, position } => self.move_center(index, position),
            Command::LoadScenario(scenario) => {
                let old = std::mem::replace(&mut self.settings.scenario, *scenario);
                if let Err(e) = self.rebuild_runs() {
                    self.settings.scenario = old;
                    let _ = self.rebuild_runs();
                    self.warn(format!("scenario refused: {e}"));
                } else {
                    self.inform("scenario loaded; runs restarted".to_owned());
                }
            }
        }
    }

    fn add_compared(&mut self, kind: ControllerKind) {
        if self.settings.compare.contains(&kind) {
            return;
        }
        match Self::fly(self.scenario_for(kind)) {
            Ok(sim) => {
                // Start the newcomer at the others' time so the comparison stays aligned.
                let mut run = Run { kind, sim };
                let steps = self.runs.first().map_or(0, |r| r.sim.step_index());
                run.sim.advance(steps);
                self.settings.compare.push(kind);
                self.runs.push(run);
            }
            Err(e) => self.warn(format!("cannot fly {}: {e}", kind.as_str())),
        }
    }

    /// Moves a centre of the focused run; the run becomes `rkhs_custom` with its other centres
    /// unchanged and its learned weights kept. A move closer than
    /// [`MOVE_MIN_SEPARATION_FRACTION`]` · ℓ` to another centre is refused.
    fn move_center(&mut self, index: usize, position: [f64; 3]) {
        let focus = self.settings.focus;
        let Some(i) = self.runs.iter().position(|r| r.kind == focus) else {
            return;
        };
        let run = &mut self.runs[i];
        let Some(length_scale) = run.sim.length_scale().filter(|_| run.kind.is_rkhs()) else {
            self.warn(format!("{} has no kernel centres", focus.as_str()));
            return;
        };
        let position = Vector3::from(position);
        let min_separation = MOVE_MIN_SEPARATION_FRACTION * length_scale;
        if index < run.sim.n_centers()
            && let Some((other, distance)) = run.sim.nearest_center(&position, index)
            && distance <= min_separation
        {
            let e = too_close(index, other, distance, min_separation);
            self.warn(format!("move refused: {e}"));
            return;
        }
        match run.sim.relocate_center(index, position) {
            Ok(()) => {
                let custom = ControllerKind::RkhsCustom;
                let centers = run.sim.scenario().rkhs.custom.centers.clone();
                let was_custom = run.kind == custom;
                run.kind = custom;
                self.settings.scenario.rkhs.custom.centers = centers;
                if !was_custom {
                    // A second custom run would duplicate this one.
                    if let Some(j) = self
                        .runs
                        .iter()
                        .enumerate()
                        .position(|(j, r)| j != i && r.kind == custom)
                    {
                        self.runs.remove(j);
                    }
                    self.settings.compare = self.runs.iter().map(|r| r.kind).collect();
                    self.settings.focus = custom;
                    self.inform(format!(
                        "{} centres are now a custom layout (the others stay where they were)",
                        focus.as_str()
                    ));
                }
            }
            Err(e) => self.warn(format!("move refused: {e}")),
        }
    }

    /// Advances the runs by `speed × real_dt_s` simulated seconds (whole steps, at most
    /// [`MAX_STEPS_PER_FRAME`] per run); returns the steps each run took.
    pub fn advance_frame(&mut self, real_dt_s: f64) -> u64 {
        if self.settings.playing && self.settings.loop_runs && !self.any_running() {
            // Diverged runs stop the loop: their status must stay readable.
            if self
                .runs
                .iter()
                .all(|r| *r.sim.status() == Status::Finished)
            {
                let _ = self.rebuild_runs();
            }
        }
        if !self.settings.playing || !self.any_running() {
            self.step_debt = 0.0;
            return 0;
        }
        let dt = self.settings.scenario.dt_s;
        let wanted = self.step_debt + self.settings.speed * real_dt_s.clamp(0.0, 0.25) / dt;
        let steps = (wanted.floor() as u64).min(MAX_STEPS_PER_FRAME);
        self.step_debt = (wanted - steps as f64).min(1.0);
        for run in &mut self.runs {
            run.sim.advance(steps);
        }
        steps
    }

    /// One line per run for the status display.
    pub fn statuses(&self) -> Vec<(ControllerKind, Status)> {
        self.runs
            .iter()
            .map(|r| (r.kind, r.sim.status().clone()))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_settings_fly_three_controllers() {
        let wb = Workbench::new(Settings::default());
        let kinds: Vec<_> = wb.runs().iter().map(|r| r.kind).collect();
        assert_eq!(
            kinds,
            [
                ControllerKind::Mrac,
                ControllerKind::RkhsCube,
                ControllerKind::RkhsTorus
            ]
        );
        assert!(wb.settings().playing);
        assert_eq!(wb.settings().scenario.outer_loop.dead_zone, 0.02);
        assert!(wb.notice().is_none());
    }

    #[test]
    fn frames_advance_at_the_set_speed() {
        let mut wb = Workbench::new(Settings::default());
        wb.apply(Command::SetSpeed(10.0));
        let mut total = 0;
        for _ in 0..60 {
            total += wb.advance_frame(1.0 / 60.0);
        }
        // 1 s of real time at 10× = 10 s of simulated time = 10 000 steps.
        assert!((9_999..=10_000).contains(&total), "{total}");
        assert!((wb.time_s() - 10.0).abs() <= 1e-3);
    }

    #[test]
    fn invalid_change_is_refused_and_nothing_changes() {
        let mut wb = Workbench::new(Settings::default());
        wb.apply(Command::SetLengthScale(-1.0));
        assert_eq!(wb.settings().scenario.rkhs.length_scale, 0.8);
        let n = wb.notice().expect("a warning");
        assert_eq!(n.level, Level::Warning);
        assert!(
            n.text.contains("rkhs.length_scale: must be > 0"),
            "{}",
            n.text
        );
    }

    #[test]
    fn more_cube_centres_restart_only_the_cube_run() {
        let mut wb = Workbench::new(Settings::default());
        wb.apply(Command::Step(1.0));
        wb.apply(Command::SetCube {
            n_per_axis: 4,
            spacing: 0.8 / 3.0,
        });
        let steps: Vec<_> = wb
            .runs()
            .iter()
            .map(|r| (r.kind, r.sim.step_index()))
            .collect();
        assert_eq!(steps[0], (ControllerKind::Mrac, 1000));
        assert_eq!(steps[1], (ControllerKind::RkhsCube, 0));
        assert_eq!(steps[2], (ControllerKind::RkhsTorus, 1000));
        assert_eq!(wb.runs()[1].sim.centers().len(), 64);
        assert!(
            wb.notice()
                .expect("info")
                .text
                .contains("restarted rkhs_cube")
        );
    }

    #[test]
    fn dragging_a_cube_centre_makes_the_focused_run_custom() {
        let mut wb = Workbench::new(Settings::default());
        wb.apply(Command::SetFocus(ControllerKind::RkhsCube));
        wb.apply(Command::Step(0.5));
        wb.apply(Command::MoveCenter {
            index: 0,
            position: [-0.5, -0.45, -0.4],
        });
        let focused = wb.focused().expect("focus");
        assert_eq!(focused.kind, ControllerKind::RkhsCustom);
        assert_eq!(focused.sim.step_index(), 500, "live, not restarted");
        assert_eq!(wb.settings().scenario.rkhs.custom.centers.len(), 27);
        assert_eq!(
            wb.settings().scenario.rkhs.custom.centers[0],
            [-0.5, -0.45, -0.4]
        );
        assert!(wb.settings().compare.contains(&ControllerKind::RkhsCustom));
        assert!(!wb.settings().compare.contains(&ControllerKind::RkhsCube));
    }

    #[test]
    fn a_drag_closer_than_the_minimum_separation_is_refused() {
        let mut wb = Workbench::new(Settings::default());
        wb.apply(Command::SetFocus(ControllerKind::RkhsCube));
        let run = wb.focused().expect("focus");
        let ell = run.sim.length_scale().expect("RKHS");
        // Half the workbench's minimum distance from centre 1: the core alone accepts it.
        let near =
            run.sim.centers()[1] + Vector3::new(0.5 * MOVE_MIN_SEPARATION_FRACTION * ell, 0.0, 0.0);
        let mut core_only = run.sim.clone();
        core_only
            .relocate_center(0, near)
            .expect("the core's own rules allow it");
        wb.apply(Command::MoveCenter {
            index: 0,
            position: near.into(),
        });
        let n = wb.notice().expect("a warning");
        assert_eq!(n.level, Level::Warning);
        assert!(
            n.text
                .starts_with("move refused: rkhs.custom.centers[0]: would coincide with centre 1"),
            "{}",
            n.text
        );
        let focused = wb.focused().expect("focus");
        assert_eq!(focused.kind, ControllerKind::RkhsCube, "nothing changed");
        assert_ne!(focused.sim.centers()[0], near);
    }

    #[test]
    fn settings_round_trip_through_json() {
        let s = Settings::default();
        let text = serde_json::to_string(&s).expect("serialises");
        let back: Settings = serde_json::from_str(&text).expect("parses");
        assert_eq!(back, s);
    }

    #[test]
    fn unusable_saved_settings_fall_back_to_defaults() {
        let mut s = Settings::default();
        s.scenario.rkhs.length_scale = -3.0;
        let wb = Workbench::new(s);
        assert_eq!(wb.settings().scenario.rkhs.length_scale, 0.8);
        assert!(wb.notice().is_some());
    }
}
