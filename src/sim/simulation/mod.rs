//! The stepping API the app, the CLI and the sweeps drive: a closed loop, its state, status and
//! metrics, advanced one fixed RK4 step at a time (SPEC §11).
//!
//! * [`read_model`] — everything a view needs, so no caller indexes the state or the model;
//! * [`build`] — a model built in bounded slices of work (large Gram matrices off the frame);
//! * [`diagnostics_build`] — the static diagnostics in bounded slices of work;
//! * [`changes`] — live changes (scenario edits, centre moves) and restarts;
//! * [`status`] — where a run stands;
//! * `growth` — online centre growth between steps (SPEC §22).
//!
//! Policy-free: a run records no plotting history unless asked ([`Simulation::with_history`]),
//! and the rules of interaction (how close a dragged centre may come to another, what a drag does
//! to the comparison) belong to the caller.

pub mod build;
pub mod changes;
pub mod diagnostics_build;
mod growth;
pub mod read_model;
pub mod status;

pub use build::PreparedBuild;
pub use changes::{Prepared, too_close};
pub use diagnostics_build::StaticDiagnosticsBuild;
pub use read_model::DeadZones;
pub use status::{Applied, ChangeError, Status};

use super::closed_loop::{ClosedLoop, Signals, Workspace};
use super::growth::GrowthLog;
use super::history::History;
use super::integrator::Rk4;
use super::metrics::{DivergedMetrics, Metrics, MetricsAccumulator, StaticDiagnostics};
use super::sample::Sample;
use super::scenario::{Scenario, ScenarioError};
use std::sync::atomic::{AtomicU64, Ordering};

/// One simulation run.
#[derive(Debug, Clone)]
pub struct Simulation {
    scenario: Scenario,
    model: ClosedLoop,
    state: Vec<f64>,
    step: u64,
    n_steps: u64,
    rk4: Rk4,
    workspace: Workspace,
    signals: Signals,
    status: Status,
    metrics: MetricsAccumulator,
    history: Option<History>,
    diagnostics: Option<StaticDiagnostics>,
    generation: u64,
    growth: GrowthLog,
}

/// A stamp no other model of this process has had (see [`Simulation::generation`]). A global
/// counter rather than one per run, so that a cache keyed on it can never confuse a replaced run
/// with its successor; it never enters a number of the simulation.
fn fresh_generation() -> u64 {
    static NEXT: AtomicU64 = AtomicU64::new(1);
    NEXT.fetch_add(1, Ordering::Relaxed)
}

impl Simulation {
    /// Validates the scenario, builds the model and starts from the zero state at `t = 0`.
    pub fn new(scenario: Scenario) -> Result<Self, ScenarioError> {
        Ok(Self::from_prepared(Prepared::new(scenario)?))
    }

    /// Starts a prepared scenario from the zero state at `t = 0`.
    pub fn from_prepared(prepared: Prepared) -> Self {
        let (scenario, model) = prepared.into_parts();
        let state = vec![0.0; model.state_len()];
        Self::start(scenario, model, 0, state)
    }

    /// Starts from `state` at step `step_index` (`t = step_index · dt`), e.g. to replay a
    /// reference from a saved state. The state must have the model's length (SPEC §10.1).
    pub fn with_state(
        scenario: Scenario,
        step_index: u64,
        state: Vec<f64>,
    ) -> Result<Self, ScenarioError> {
        let (scenario, model) = Prepared::new(scenario)?.into_parts();
        if state.len() != model.state_len() {
            return Err(ScenarioError::new(
                ".",
                format!(
                    "initial state has {} components, the model needs {}",
                    state.len(),
                    model.state_len()
                ),
            ));
        }
        Ok(Self::start(scenario, model, step_index, state))
    }

    /// The same run, recording a downsampled [`History`] of at most `capacity` samples from the
    /// current step on (for plots; the CLI and the sweeps record none).
    #[must_use]
    pub fn with_history(mut self, capacity: usize) -> Self {
        let mut history = History::new(capacity);
        if all_finite(&self.state) {
            // A finite state has been primed: its signals are those of the current sample.
            history.offer(self.step, &self.state, &self.signals, &self.model.layout());
        }
        self.history = Some(history);
        self
    }

    fn start(scenario: Scenario, model: ClosedLoop, step: u64, mut state: Vec<f64>) -> Self {
        let n_steps = scenario.n_steps();
        // Room for every centre growth may add (SPEC §22): no allocation per step.
        let capacity = model.max_state_len();
        state.reserve(capacity.saturating_sub(state.len()));
        let mut sim = Self {
            rk4: Rk4::with_blocks_and_capacity(model.blocks(), capacity),
            workspace: model.workspace(),
            metrics: MetricsAccumulator::new(n_steps, scenario.dt_s),
            history: None,
            signals: Signals::default(),
            status: Status::Running,
            diagnostics: None,
            generation: fresh_generation(),
            growth: GrowthLog::default(),
            scenario,
            model,
            state,
            step,
            n_steps,
        };
        if !sim.state.iter().all(|x| x.is_finite()) {
            sim.status = Status::Diverged {
                t_s: sim.time_s(),
                reason: "the initial state is not finite".to_owned(),
            };
            return sim;
        }
        sim.prime();
        sim.record_sample();
        if sim.step >= sim.n_steps {
            sim.status = Status::Finished;
        }
        sim
    }

    /// Evaluates `k1 = F(t_k, x_k)` for the current state and keeps its signals.
    fn prime(&mut self) {
        let t = self.time_s();
        let Self {
            model,
            rk4,
            state,
            workspace,
            ..
        } = self;
        self.signals = rk4.prime(
            t,
            state,
            |t, x, dx| model.derivative_nonzero_blocks(t, x, dx, workspace),
            ClosedLoop::zero_blocks,
        );
    }

    fn record_sample(&mut self) {
        let (d, d_rot) = (self.model.outer().dead_zone, self.model.inner().dead_zone);
        self.metrics
            .record(self.step, &self.state, &self.signals, d, d_rot);
        if let Some(history) = self.history.as_mut() {
            history.offer(self.step, &self.state, &self.signals, &self.model.layout());
        }
    }

    /// Advances one RK4 step (no-op unless [`Status::Running`]) and returns the status.
    pub fn step(&mut self) -> &Status {
        if self.status != Status::Running {
            return &self.status;
        }
        let t = self.time_s();
        let dt = self.scenario.dt_s;
        let Self {
            model,
            rk4,
            state,
            workspace,
            ..
        } = self;
        rk4.advance(
            t,
            dt,
            state,
            |t, x, dx| model.derivative_nonzero_blocks(t, x, dx, workspace),
            ClosedLoop::zero_blocks,
        );
        self.step += 1;
        if !all_finite(&self.state)
            && let Some(bad) = self.state.iter().position(|x| !x.is_finite())
        {
            self.status = Status::Diverged {
                t_s: self.time_s(),
                reason: self.divergence_reason(bad),
            };
            return &self.status;
        }
        // Between steps, on the finite x_{k+1}, before its first stage (SPEC §22.1).
        self.grow();
        self.prime();
        self.record_sample();
        if self.step >= self.n_steps {
            self.status = Status::Finished;
        }
        &self.status
    }

    /// Names the first non-finite component, the largest finite one, and the errors one step
    /// earlier (the signals still describe the last finite state).
    fn divergence_reason(&self, bad: usize) -> String {
        let layout = self.model.layout();
        let largest = self
            .state
            .iter()
            .enumerate()
            .filter(|(_, v)| v.is_finite())
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
            .map(|(i, v)| {
                format!(
                    "; largest finite state {} = {v:.3e}",
                    layout.component_name(i)
                )
            })
            .unwrap_or_default();
        let on_off = |on: bool| if on { "on" } else { "off" };
        format!(
            "state {} became {}{largest}; one step earlier ‖e‖ = {:.3e}, ‖e_ω‖ = {:.3e} rad/s, \
             adaptation outer {} / inner {}",
            layout.component_name(bad),
            self.state[bad],
            self.signals.e_norm,
            self.signals.e_rot_norm,
            on_off(self.signals.outer_adapting),
            on_off(self.signals.inner_adapting),
        )
    }

    /// Advances up to `max_steps` steps; returns how many were taken.
    pub fn advance(&mut self, max_steps: u64) -> u64 {
        let mut taken = 0;
        while taken < max_steps && self.status == Status::Running {
            self.step();
            taken += 1;
        }
        taken
    }

    /// Advances until `t ≥ t_s` (or the run ends); returns the steps taken.
    pub fn advance_to(&mut self, t_s: f64) -> u64 {
        let target = (t_s / self.scenario.dt_s).round().max(0.0) as u64;
        self.advance(target.saturating_sub(self.step))
    }

    /// Runs to the end of the horizon (or divergence).
    pub fn run_to_end(&mut self) -> &Status {
        while self.status == Status::Running {
            self.step();
        }
        &self.status
    }

    /// The scenario in force: it reflects live changes and rebuilds the current model (a relocated
    /// centre turns its layout into `rkhs_custom`) — except for centres added online (SPEC §22),
    /// which are run state like the weights: the scenario keeps the layout they grew from, so
    /// that flying it from `t = 0` reproduces the run (see [`changes`]).
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The model built from the scenario (for the core and its tests; views use the read model).
    pub fn model(&self) -> &ClosedLoop {
        &self.model
    }

    /// Current state `x_k` (SPEC §10.1 layout; views use the read model instead of offsets).
    pub fn state(&self) -> &[f64] {
        &self.state
    }

    /// Signals of `F(t_k, x_k)` at the current state.
    pub fn signals(&self) -> &Signals {
        &self.signals
    }

    /// Current step index `k`.
    pub fn step_index(&self) -> u64 {
        self.step
    }

    /// Total steps `K`.
    pub fn n_steps(&self) -> u64 {
        self.n_steps
    }

    /// `t_k = k · dt` [s] (a product, never accumulated).
    pub fn time_s(&self) -> f64 {
        self.step as f64 * self.scenario.dt_s
    }

    /// Where the run stands.
    pub fn status(&self) -> &Status {
        &self.status
    }

    /// The downsampled history, if this run records one ([`Simulation::with_history`]).
    pub fn history(&self) -> Option<&History> {
        self.history.as_ref()
    }

    /// The recorded samples, oldest first (empty if the run records no history).
    pub fn samples(&self) -> &[Sample] {
        self.history.as_ref().map_or(&[], History::samples)
    }

    /// Running metrics.
    pub fn metrics_so_far(&self) -> &MetricsAccumulator {
        &self.metrics
    }

    /// The §13 metrics: `None` while running; wall times are left for the caller to fill in.
    pub fn metrics(&self) -> Option<Metrics> {
        match &self.status {
            Status::Running => None,
            Status::Finished => Some(Metrics::Finite(self.metrics.finish(
                &self.state,
                &self.model.layout(),
                self.scenario.horizon_s,
                self.model.rkhs().map(|_| &self.growth),
            ))),
            Status::Diverged { t_s, reason } => Some(Metrics::Diverged(DivergedMetrics {
                finite: false,
                nonfinite_at_s: *t_s,
                simulated_time_s: self.scenario.horizon_s,
                n_steps: self.n_steps,
                wall_time_s: None,
                normalized_run_time: None,
                nonfinite_reason: reason.clone(),
            })),
        }
    }

    /// The §13 `static` diagnostics (computed once, kept until a change alters what they depend
    /// on): those of the layout the scenario in force describes — with online growth the layout
    /// the run started from, not the grown one (SPEC §22).
    pub fn static_diagnostics(&mut self) -> &StaticDiagnostics {
        let (model, scenario) = (&self.model, &self.scenario);
        self.diagnostics.get_or_insert_with(|| {
            let grown = model.n_centers() != scenario.n_centers();
            let initial = grown.then(|| ClosedLoop::new(scenario).ok()).flatten();
            StaticDiagnostics::of_model(initial.as_ref().unwrap_or(model), &scenario.diagnostics)
        })
    }

    /// The work of [`Simulation::static_diagnostics`] as a job that owns its inputs (a copy of
    /// the model, or of the scenario in force when the run has grown centres), so a caller can run
    /// it elsewhere — the app runs it on a worker thread, the core stays thread-free — and hand the
    /// result back with [`Simulation::set_static_diagnostics`]. `None` when they are cached.
    pub fn static_diagnostics_job(
        &self,
    ) -> Option<impl FnOnce() -> StaticDiagnostics + Send + 'static> {
        if self.diagnostics.is_some() {
            return None;
        }
        let config = self.scenario.diagnostics.clone();
        let grown = self.model.n_centers() != self.scenario.n_centers();
        let scenario = grown.then(|| self.scenario.clone());
        let model = self.model.clone();
        Some(move || {
            let initial = scenario.and_then(|s| ClosedLoop::new(&s).ok());
            StaticDiagnostics::of_model(initial.as_ref().unwrap_or(&model), &config)
        })
    }

    /// Stores diagnostics a [`Simulation::static_diagnostics_job`] computed, if the model is
    /// still that of `generation` (otherwise they describe a model no longer in force: `false`).
    pub fn set_static_diagnostics(&mut self, generation: u64, d: StaticDiagnostics) -> bool {
        let current = generation == self.generation;
        if current {
            self.diagnostics = Some(d);
        }
        current
    }

    /// A new model or layout is in force: a new generation, and the next step's first stage
    /// must see the new parameters.
    fn model_changed(&mut self) {
        self.generation = fresh_generation();
        if self.status == Status::Running {
            self.prime();
        }
    }
}

/// Whether every component is finite, in one pass the compiler can vectorise: `v · 0` is 0 for a
/// finite `v` and NaN otherwise.
fn all_finite(x: &[f64]) -> bool {
    let mut acc = [0.0_f64; 4];
    let chunks = x.chunks_exact(4);
    let tail = chunks.remainder();
    for c in chunks {
        for (a, v) in acc.iter_mut().zip(c) {
            *a += v * 0.0;
        }
    }
    let tail_sum: f64 = tail.iter().map(|v| v * 0.0).sum();
    acc.iter().sum::<f64>() + tail_sum == 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_diagnostics_job_gives_what_static_diagnostics_gives() {
        let mut scenario = Scenario::default();
        scenario.controller.kind = crate::scenario::ControllerKind::RkhsCube;
        let mut sim = Simulation::new(scenario).expect("valid");
        let job = sim.static_diagnostics_job().expect("nothing cached yet");
        let generation = sim.generation();
        let computed = job();
        let mut other = sim.clone();
        assert_eq!(&computed, other.static_diagnostics());
        assert!(sim.set_static_diagnostics(generation, computed));
        assert!(sim.static_diagnostics_job().is_none(), "cached now");
        // A job for a model no longer in force is dropped.
        let stale = other.generation();
        other
            .relocate_center(0, nalgebra::Vector3::new(0.01, 0.02, 0.03))
            .expect("free spot");
        let d = other.static_diagnostics().clone();
        let mut moved = other.clone();
        moved.diagnostics = None;
        assert!(!moved.set_static_diagnostics(stale, d));
        assert!(moved.static_diagnostics_job().is_some());
    }
}
