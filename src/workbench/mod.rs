//! The experiment the app shows: several runs flying the same edited scenario side by side, the
//! commands that change it, and how many fixed steps each frame advances.
//!
//! No UI dependency: the app's widgets emit [`Command`]s, [`Workbench::apply`] is the one place
//! they take effect, and the widgets read the runs back through the core's read model. Scenario
//! edits apply live when the state layout allows it (dead zone, disturbance, gains, centre
//! positions); a change of the number of centres or of the time grid restarts the runs it
//! concerns, and says so.
//!
//! * [`command`] — the commands: scenario edits and run controls;
//! * [`run`] — what a run is ([`RunSpec`]: controller, per-run overrides, label) and its id;
//! * [`settings`] — what the user chose (persisted);
//! * [`presets`] — the starting points, [`future_work`] those of SPEC §19–§22;
//! * [`center_drag`] — the policy of a centre moved by hand;
//! * [`notice`] — the message about the last change;
//! * [`pending`] — runs being built off the frame (large Gram matrices), with their progress.

pub mod center_drag;
pub mod command;
pub mod future_work;
pub mod notice;
pub mod pending;
#[cfg(test)]
mod pending_tests;
pub mod presets;
pub mod run;
pub mod settings;
#[cfg(test)]
mod tests;

pub use center_drag::MOVE_MIN_SEPARATION_FRACTION;
pub use command::{Command, RunControl, ScenarioEdit};
pub use notice::{Level, Notice};
pub use pending::{BuildDone, BuildJob, BuildKind, BuildProgress, SYNC_MAX_WORK};
pub use presets::{LEARNING_DEAD_ZONE, Preset, Setup};
pub use run::{Run, RunId, RunSpec};
pub use settings::{DEFAULT_SPEED, SPEED_RANGE, Settings};

use crate::sim::scenario::{Scenario, ScenarioError};
use crate::sim::{Prepared, Status};
use pending::{PendingBuild, Plan};

/// Fixed steps one run may take per frame: bounds the frame time whatever the speed setting.
pub const MAX_STEPS_PER_FRAME: u64 = 4000;

/// The runs and the settings they come from.
#[derive(Debug, Clone)]
pub struct Workbench {
    settings: Settings,
    runs: Vec<Run>,
    notice: Option<Notice>,
    /// Fractional steps carried between frames so the average speed is exact.
    step_debt: f64,
    /// Runs being built to replace or change these ([`pending`]).
    pending: Option<PendingBuild>,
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
            pending: None,
        };
        wb.settings.normalise();
        if let Err(e) = wb.build_now() {
            wb.settings = Settings::default();
            // The defaults are valid by construction (tested), so this cannot fail twice.
            let _ = wb.build_now();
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
        self.runs.iter().find(|r| r.has_id(&self.settings.focus))
    }

    /// Mutable access to the focused run (for cached diagnostics).
    pub fn focused_mut(&mut self) -> Option<&mut Run> {
        let focus = &self.settings.focus;
        self.runs.iter_mut().find(|r| r.has_id(focus))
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

    /// The scenario one run flies: the edited scenario with the run's overrides and controller.
    pub fn scenario_for(&self, spec: &RunSpec) -> Result<Scenario, ScenarioError> {
        spec.scenario(&self.settings.scenario)
    }

    /// Applies one command (the only place the UI changes the experiment).
    pub fn apply(&mut self, command: impl Into<Command>) {
        match command.into() {
            Command::Edit(edit) => {
                let mut scenario = self.settings.scenario.clone();
                edit.apply_to(&mut scenario);
                self.change_scenario(scenario);
            }
            Command::Control(control) => self.control(control),
        }
    }

    fn control(&mut self, control: RunControl) {
        match control {
            RunControl::SetPlaying(on) => self.settings.playing = on,
            RunControl::Reset => self.reset(),
            RunControl::Step(seconds) => self.step(seconds),
            RunControl::SetSpeed(x) => {
                if let Some(speed) = Settings::clamped_speed(x) {
                    self.settings.speed = speed;
                }
            }
            RunControl::SetLoop(on) => self.settings.loop_runs = on,
            RunControl::SetFocus(spec) => {
                self.settings.focus = spec.id();
                self.add_compared(spec);
            }
            RunControl::SetCompared(spec, true) => self.add_compared(spec),
            RunControl::SetCompared(spec, false) => self.remove_compared(&spec.id()),
            RunControl::ApplyPreset(preset) => {
                let before = Some(self.before());
                self.settings
                    .adopt(preset.setup_from(&self.settings.scenario));
                let done = Some("preset applied; runs restarted".to_owned());
                let specs = self.settings.compare.clone();
                if let Err(e) =
                    self.start_build(BuildKind::Preset, Plan::Replace(done), "", specs, before)
                {
                    self.warn(e);
                }
            }
            RunControl::LoadScenario(scenario) => {
                self.load_scenario(*scenario, BuildKind::Scenario, "scenario loaded");
            }
            RunControl::LoadLink(fragment) => match crate::share::decode_fragment(&fragment) {
                Ok(scenario) => self.load_scenario(scenario, BuildKind::Link, "shared link loaded"),
                Err(e) => self.warn(format!("the shared link was not used: {e}")),
            },
            RunControl::MoveCenter { index, position } => self.move_center(index, position),
        }
    }

    fn warn(&mut self, text: String) {
        self.notice = Some(Notice::warning(text));
    }

    /// Builds every run of the settings in this frame (the start-up, before any frame is shown:
    /// its refusal falls back to the defaults, see [`Workbench::new`]).
    fn build_now(&mut self) -> Result<(), String> {
        let runs = self
            .settings
            .compare
            .iter()
            .map(|spec| {
                self.scenario_for(spec)
                    .and_then(Prepared::new)
                    .map(|prepared| pending::fly(spec.clone(), prepared))
                    .map_err(|e| format!("{}: {e}", spec.id()))
            })
            .collect::<Result<Vec<_>, _>>()?;
        self.runs = runs;
        self.step_debt = 0.0;
        Ok(())
    }

    /// Restarts every run from the settings (a [`pending`] build); on refusal the runs stay.
    fn rebuild_runs(&mut self, kind: BuildKind) -> Result<(), String> {
        let specs = self.settings.compare.clone();
        self.start_build(kind, Plan::Replace(None), "", specs, None)
    }

    fn reset(&mut self) {
        self.notice = None;
        if let Err(e) = self.rebuild_runs(BuildKind::Restart) {
            self.warn(e);
        }
    }

    fn step(&mut self, seconds: f64) {
        let steps = (seconds / self.settings.scenario.dt_s).round().max(1.0) as u64;
        for run in &mut self.runs {
            run.sim.advance(steps);
        }
    }

    /// Replaces the edited scenario and restarts every run; a scenario a run refuses changes
    /// nothing. `what` names the source in the notice ("scenario loaded", "shared link loaded").
    fn load_scenario(&mut self, scenario: Scenario, kind: BuildKind, what: &str) {
        let before = Some(self.before());
        let old = std::mem::replace(&mut self.settings.scenario, scenario);
        let done = Some(format!("{what}; runs restarted"));
        let specs = self.settings.compare.clone();
        let refused = "scenario refused: ";
        if let Err(e) = self.start_build(kind, Plan::Replace(done), refused, specs, before) {
            self.settings.scenario = old;
            self.warn(format!("{refused}{e}"));
        }
    }

    /// Reports saved settings that could not be read at all (`why`: the decoder's message); the
    /// runs keep the defaults they were built from.
    pub fn note_unreadable_settings(&mut self, why: &str) {
        self.warn(format!(
            "the saved settings could not be read ({why}); defaults restored"
        ));
    }

    /// Applies a new edited scenario to every run: live where possible, restarting the runs whose
    /// state layout changes. Refused as a whole (nothing changes) if any run rejects it: every
    /// run's model is built (a [`pending`] build) before any run is touched.
    fn change_scenario(&mut self, scenario: Scenario) {
        let before = Some(self.before());
        let old = std::mem::replace(&mut self.settings.scenario, scenario);
        let specs = self.runs.iter().map(|r| r.spec.clone()).collect();
        let refused = "change refused: ";
        if let Err(e) = self.start_build(BuildKind::Change, Plan::Change, refused, specs, before) {
            self.settings.scenario = old;
            self.warn(format!("{refused}{e}"));
        }
    }

    /// Adds the run of `spec` at the others' time, so the comparison stays aligned.
    fn add_compared(&mut self, spec: RunSpec) {
        let id = spec.id();
        if self.settings.compare.iter().any(|s| s.has_id(&id)) {
            return;
        }
        let before = Some(self.before());
        self.settings.compare.push(spec.clone());
        let refused = "cannot fly ";
        if let Err(e) = self.start_build(BuildKind::AddRun, Plan::Add, refused, vec![spec], before)
        {
            self.settings.compare.retain(|s| !s.has_id(&id));
            self.warn(format!("{refused}{e}"));
        }
    }

    /// Removes a run; the last one stays, and the focus moves to the first if it left.
    fn remove_compared(&mut self, id: &RunId) {
        if self.settings.compare.len() <= 1 {
            self.warn("at least one controller must fly".to_owned());
            return;
        }
        self.settings.compare.retain(|s| !s.has_id(id));
        self.runs.retain(|r| !r.has_id(id));
        if self.settings.focus == *id
            && let Some(first) = self.settings.compare.first()
        {
            self.settings.focus = first.id();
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
                && self.pending.is_none()
            {
                let _ = self.rebuild_runs(BuildKind::Loop);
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
}
