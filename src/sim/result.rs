//! The result file of one run (SPEC §13): scenario, static diagnostics, metrics.

use super::metrics::{Metrics, StaticDiagnostics};
use super::scenario::{Scenario, ScenarioError};
use super::simulation::Simulation;
use serde::{Deserialize, Serialize};
use std::ops::ControlFlow;

/// `{"scenario_file", "scenario", "static", "metrics"}` (SPEC §13).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunResult {
    /// Path of the scenario file relative to the repository root (or `builtin:default`).
    pub scenario_file: String,
    /// The complete scenario that ran (every field spelled out).
    pub scenario: Scenario,
    /// `‖PB‖₂`, `λ_min(Q)` and the §7.5 diagnostics.
    #[serde(rename = "static")]
    pub static_diagnostics: StaticDiagnostics,
    /// The §13 metrics.
    pub metrics: Metrics,
}

impl RunResult {
    /// Assembles the result of a simulation that has ended (finished or diverged), with the
    /// caller's wall-clock time of its integration loop (SPEC §13). The static diagnostics come
    /// from the simulation's cache, so compute them before timing the loop.
    pub fn from_simulation(
        sim: &mut Simulation,
        scenario_file: &str,
        wall_time_s: f64,
    ) -> Result<Self, ScenarioError> {
        let horizon = sim.scenario().horizon_s;
        let metrics = sim
            .metrics()
            .ok_or_else(|| ScenarioError::new(".", "the run did not end"))?
            .with_wall_time(wall_time_s, horizon);
        Ok(Self {
            scenario_file: scenario_file.to_owned(),
            scenario: sim.scenario().clone(),
            static_diagnostics: sim.static_diagnostics().clone(),
            metrics,
        })
    }

    /// Pretty JSON.
    pub fn to_json_pretty(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    }
}

/// Runs a scenario to the end and assembles its result.
///
/// The core reads no clock: `clock()` returns seconds from any origin and only the integration
/// loop is timed (set-up and diagnostics are not). `on_sample` sees every sample `x_k` with its
/// signals, e.g. to write the time series; it runs inside the timed loop, so pass a no-op when
/// timing matters.
pub fn run(
    scenario: Scenario,
    scenario_file: &str,
    clock: impl FnMut() -> f64,
    mut on_sample: impl FnMut(&Simulation),
) -> Result<RunResult, ScenarioError> {
    let finished = run_while(scenario, scenario_file, clock, |sim| {
        on_sample(sim);
        ControlFlow::Continue(())
    })?;
    finished.ok_or_else(|| ScenarioError::new(".", "the run was stopped"))
}

/// [`run`], where `on_sample` may end the run early by returning `ControlFlow::Break` (its
/// reader went away, its file cannot be written): then there is no result, `Ok(None)`.
pub fn run_while(
    scenario: Scenario,
    scenario_file: &str,
    mut clock: impl FnMut() -> f64,
    mut on_sample: impl FnMut(&Simulation) -> ControlFlow<()>,
) -> Result<Option<RunResult>, ScenarioError> {
    let mut sim = Simulation::new(scenario)?;
    // Computed (and cached) before the clock starts: only the integration loop is timed.
    sim.static_diagnostics();
    let start = clock();
    if on_sample(&sim).is_break() {
        return Ok(None);
    }
    while sim.status().is_running() {
        sim.step();
        if !sim.status().is_diverged() && on_sample(&sim).is_break() {
            return Ok(None);
        }
    }
    let wall = clock() - start;
    RunResult::from_simulation(&mut sim, scenario_file, wall).map(Some)
}
