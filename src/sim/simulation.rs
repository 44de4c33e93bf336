//! The stepping API the app and the CLI drive: a closed loop, its state, status, metrics and
//! history, advanced one fixed RK4 step at a time (SPEC §11), with live parameter changes.

use super::closed_loop::{ClosedLoop, Signals, Workspace, layout};
use super::history::{DEFAULT_CAPACITY, History};
use super::integrator::Rk4;
use super::metrics::{DivergedMetrics, Metrics, MetricsAccumulator, StaticDiagnostics};
use super::rkhs::diagnostics::VelocityDomain;
use super::rkhs::gram::closest_pair_below;
use super::sample::Sample;
use super::scenario::{ControllerKind, DisturbanceKind, Scenario, ScenarioError};
use nalgebra::Vector3;
use std::fmt;

/// An interactive move closer than this fraction of `ℓ` to another centre counts as coinciding:
/// the Gram matrix would be singular to working precision long before the centres meet exactly.
pub const MOVE_MIN_SEPARATION_FRACTION: f64 = 1e-3;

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
    history: History,
    diagnostics: Option<StaticDiagnostics>,
}

impl Simulation {
    /// Validates the scenario, builds the model and starts from the zero state at `t = 0`.
    pub fn new(scenario: Scenario) -> Result<Self, ScenarioError> {
        scenario.validate()?;
        let model = ClosedLoop::new(&scenario)?;
        Ok(Self::from_model(scenario, model))
    }

    /// Starts a validated scenario from the zero state with its model already built (the model
    /// must come from `ClosedLoop::new(&scenario)`).
    pub fn from_model(scenario: Scenario, model: ClosedLoop) -> Self {
        let state = vec![0.0; model.state_len()];
        Self::start(scenario, model, 0, state)
    }

    /// Starts from `state` at step `step_index` (`t = step_index · dt`), e.g. to replay a
    /// reference from a saved state. The state must have the model's length `102 + 3N`.
    pub fn with_state(
        scenario: Scenario,
        step_index: u64,
        state: Vec<f64>,
    ) -> Result<Self, ScenarioError> {
        scenario.validate()?;
        let model = ClosedLoop::new(&scenario)?;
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

    fn start(scenario: Scenario, model: ClosedLoop, step: u64, state: Vec<f64>) -> Self {
        let n_steps = scenario.n_steps();
        let mut sim = Self {
            rk4: Rk4::with_blocks(model.blocks()),
            workspace: model.workspace(),
            metrics: MetricsAccumulator::new(n_steps, scenario.dt_s),
            history: History::new(DEFAULT_CAPACITY),
            signals: Signals::default(),
            status: Status::Running,
            diagnostics: None,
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
        self.history
            .offer(self.step, &self.state, &self.signals, &self.model.layout());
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
        let largest = self
            .state
            .iter()
            .enumerate()
            .filter(|(_, v)| v.is_finite())
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
            .map(|(i, v)| {
                format!(
                    "; largest finite state {} = {v:.3e}",
                    layout::component_name(i)
                )
            })
            .unwrap_or_default();
        format!(
            "state {} became {}{largest}; one step earlier ‖e‖ = {:.3e}, ‖e_ω‖ = {:.3e} rad/s, \
             adaptation outer {} / inner {}",
            layout::component_name(bad),
            self.state[bad],
            self.signals.e_norm,
            self.signals.e_rot_norm,
            if self.signals.outer_adapting {
                "on"
            } else {
                "off"
            },
            if self.signals.inner_adapting {
                "on"
            } else {
                "off"
            },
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

    /// The scenario in force (it reflects live changes).
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The model built from the scenario.
    pub fn model(&self) -> &ClosedLoop {
        &self.model
    }

    /// Current state `x_k` (SPEC §10.1 layout).
    pub fn state(&self) -> &[f64] {
        &self.state
    }

    /// The current sample: `x_k` with the signals of `F(t_k, x_k)`, as typed quantities.
    pub fn sample(&self) -> Sample {
        Sample::of(self.step, &self.state, &self.signals, &self.model.layout())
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

    /// The downsampled history.
    pub fn history(&self) -> &History {
        &self.history
    }

    /// Running metrics.
    pub fn metrics_so_far(&self) -> &MetricsAccumulator {
        &self.metrics
    }

    /// Kernel centres `ξ_i` [m/s] (empty for baseline and MRAC).
    pub fn centers(&self) -> &[Vector3<f64>] {
        self.model.rkhs().map_or(&[], |r| r.centers())
    }

    /// Weights of centre `i`: row `i` of `Θ̂_N` (one per output channel).
    pub fn center_weights(&self, i: usize) -> Option<[f64; 3]> {
        let at = layout::THETA_N + 3 * i;
        self.state.get(at..at + 3).map(|w| [w[0], w[1], w[2]])
    }

    /// The §13 metrics: `None` while running; wall times are left for the caller to fill in.
    pub fn metrics(&self) -> Option<Metrics> {
        match &self.status {
            Status::Running => None,
            Status::Finished => Some(Metrics::Finite(self.metrics.finish(
                &self.state,
                &self.model.layout(),
                self.scenario.horizon_s,
            ))),
            Status::Diverged { t_s, reason } => Some(Metrics::Diverged(DivergedMetrics {
                finite: false,
                nonfinite_at_s: *t_s,
                nonfinite_reason: reason.clone(),
                wall_time_s: None,
                normalized_run_time: None,
            })),
        }
    }

    /// The §13 `static` diagnostics of the current model (computed once, cached until a change).
    pub fn static_diagnostics(&mut self) -> &StaticDiagnostics {
        let model = &self.model;
        let scenario = &self.scenario;
        self.diagnostics
            .get_or_insert_with(|| static_diagnostics(model, scenario))
    }

    /// Applies a new scenario without restarting when the state layout and time grid are
    /// unchanged: the model (Lyapunov matrices, centres, Gram inverse) is rebuilt, the state —
    /// including every centre's weights — is kept. Otherwise nothing changes.
    pub fn apply(&mut self, scenario: Scenario) -> Result<(), ChangeError> {
        scenario.validate()?;
        let model = ClosedLoop::new(&scenario)?;
        self.apply_model(scenario, model)
    }

    /// Why a validated `scenario` and its `model` cannot replace the current ones without a
    /// restart (another time grid or state layout), or `None` if they can.
    pub fn restart_reason(&self, scenario: &Scenario, model: &ClosedLoop) -> Option<String> {
        if scenario.dt_s != self.scenario.dt_s || scenario.n_steps() != self.n_steps {
            return Some("the time step or the horizon changed".to_owned());
        }
        (model.state_len() != self.state.len()).then(|| {
            format!(
                "the number of centres changes from {} to {}",
                self.model.n_centers(),
                model.n_centers()
            )
        })
    }

    /// [`Simulation::apply`] with the model already built from the (validated) scenario.
    pub fn apply_model(
        &mut self,
        scenario: Scenario,
        model: ClosedLoop,
    ) -> Result<(), ChangeError> {
        if let Some(why) = self.restart_reason(&scenario, &model) {
            return Err(ChangeError::NeedsRestart(why));
        }
        self.workspace = model.workspace();
        self.model = model;
        self.scenario = scenario;
        self.diagnostics = None;
        if self.status == Status::Running {
            // The next step's first stage must see the new parameters.
            self.prime();
        }
        Ok(())
    }

    /// Sets the outer dead-zone width `d` (≥ 0) live.
    pub fn set_dead_zone(&mut self, dead_zone: f64) -> Result<(), ChangeError> {
        let mut s = self.scenario.clone();
        s.outer_loop.dead_zone = dead_zone;
        self.apply(s)
    }

    /// Switches the disturbance waveform live.
    pub fn set_disturbance(&mut self, kind: DisturbanceKind) -> Result<(), ChangeError> {
        let mut s = self.scenario.clone();
        s.disturbance.kind = kind;
        self.apply(s)
    }

    /// Moves centre `index` to `position` [m/s] live: the layout becomes `rkhs_custom` with the
    /// other centres where they are, `K` and `K⁻¹` are rebuilt, every centre keeps its weights.
    /// A move onto (within `MOVE_MIN_SEPARATION_FRACTION · ℓ` of) another centre is refused.
    pub fn move_center(&mut self, index: usize, position: Vector3<f64>) -> Result<(), ChangeError> {
        let mut centers: Vec<Vector3<f64>> = self.centers().to_vec();
        let n = centers.len();
        let Some(slot) = centers.get_mut(index) else {
            return Err(ChangeError::Invalid(ScenarioError::new(
                "rkhs.custom.centers",
                format!("no centre {index}: the controller has {n}"),
            )));
        };
        *slot = position;
        let min_sep = MOVE_MIN_SEPARATION_FRACTION * self.scenario.rkhs.length_scale;
        if let Some((i, j, d)) = closest_pair_below(&centers, min_sep) {
            let other = if i == index { j } else { i };
            return Err(ChangeError::Invalid(ScenarioError::new(
                format!("rkhs.custom.centers[{index}]"),
                format!(
                    "would coincide with centre {other} (distance {d:.2e} m/s < {min_sep:.2e} m/s): the Gram matrix would be singular"
                ),
            )));
        }
        let mut s = self.scenario.clone();
        s.controller.kind = ControllerKind::RkhsCustom;
        s.rkhs.custom.centers = centers.iter().map(|c| [c.x, c.y, c.z]).collect();
        self.apply(s)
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

/// `‖PB‖₂`, `λ_min(Q)` and, for RKHS controllers, the §7.5 diagnostics of a model.
pub fn static_diagnostics(model: &ClosedLoop, scenario: &Scenario) -> StaticDiagnostics {
    let norm_pb = model.outer().norm_pb();
    let lambda_min_q = model.outer().lambda_min_q();
    let rkhs = model.rkhs().map(|term| {
        let domain = VelocityDomain::sample(model.trajectory(), &scenario.diagnostics);
        term.diagnostics(&domain, norm_pb, lambda_min_q)
    });
    StaticDiagnostics {
        norm_pb,
        lambda_min_q,
        rkhs,
    }
}
