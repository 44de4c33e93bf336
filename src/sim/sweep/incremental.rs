//! A sweep run a few steps at a time, for a single-threaded caller such as the web app: each
//! [`IncrementalSweep::advance`] takes at most a given number of RK4 steps (SPEC §11), spread over
//! the points in order, and returns at once.
//!
//! Each point is a [`Simulation`] like any other and its [`RunResult`] is assembled by
//! [`RunResult::from_simulation`], exactly as [`crate::run`] does, so the metrics equal those
//! of a single run of the point's scenario; only the wall time differs: it is the sum of the clock
//! deltas spent stepping that point (the set-up — model, Gram inverse, §7.5 diagnostics — is not
//! timed, as in `run`). The set-up of a point happens inside the `advance` call that starts it and
//! is not bounded by the step budget (for `N` in the hundreds it takes a noticeable fraction of a
//! second).
//!
//! The clock must be read when it is called (`std::time::Instant`, `performance.now()` on the web),
//! not a time stamp frozen for the frame, or every stretch measures zero.
//!
//! ```
//! use rkhs_mrac_sim::sweep::{IncrementalSweep, SweepSpec, SweepState};
//!
//! let text = r#"{"schema_version": 1, "name": "demo", "base": {"horizon_s": 0.5},
//!                "axes": [{"path": "controller.kind", "values": ["mrac", "rkhs_cube"]}]}"#;
//! let spec = SweepSpec::from_json(text)?;
//! let mut sweep = IncrementalSweep::new(&spec)?;
//! let origin = std::time::Instant::now();
//! // One call per frame; draw the bar from the progress and the live run from `sweep.current()`.
//! while sweep.advance(200, || origin.elapsed().as_secs_f64()).is_running() {}
//! assert_eq!(*sweep.state(), SweepState::Finished);
//! assert_eq!(sweep.results().len(), 2);
//! let csv = sweep.summary_csv();
//! # assert_eq!(csv.lines().count(), 3);
//! # Ok::<(), rkhs_mrac_sim::ScenarioError>(())
//! ```

use super::{SweepPoint, SweepSpec, summary_csv};
use crate::{RunResult, ScenarioError, Simulation};

/// Where an incremental sweep stands.
#[derive(Debug, Clone, PartialEq)]
pub enum SweepState {
    /// Points remain.
    Running,
    /// Every point has a result.
    Finished,
    /// [`IncrementalSweep::cancel`] was called; the finished points keep their results.
    Cancelled,
    /// A point could not be set up (e.g. coinciding centres make the Gram matrix singular); the
    /// error names the scenario field and the point. Earlier points keep their results.
    Failed(ScenarioError),
}

/// Counts of an incremental sweep, for a progress bar.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepProgress {
    /// Points with a result.
    pub points_done: usize,
    /// Points in the sweep.
    pub points_total: usize,
    /// RK4 steps taken, counting the remaining steps of a diverged point as done.
    pub steps_done: u64,
    /// Sum of `K = horizon_s / dt_s` over the points.
    pub steps_total: u64,
    /// Running, finished, cancelled or failed.
    pub state: SweepState,
}

impl SweepProgress {
    /// `steps_done / steps_total` in `[0, 1]` (1 for an empty sweep).
    pub fn fraction(&self) -> f64 {
        if self.steps_total == 0 {
            1.0
        } else {
            self.steps_done as f64 / self.steps_total as f64
        }
    }

    /// Whether more calls to `advance` would do anything.
    pub fn is_running(&self) -> bool {
        self.state == SweepState::Running
    }
}

/// The point being stepped.
#[derive(Debug)]
struct CurrentRun {
    sim: Simulation,
    wall_time_s: f64,
}

/// Runs the points of a sweep one after another, a step budget at a time.
#[derive(Debug)]
pub struct IncrementalSweep {
    axis_paths: Vec<String>,
    points: Vec<SweepPoint>,
    results: Vec<RunResult>,
    current: Option<CurrentRun>,
    steps_total: u64,
    steps_done: u64,
    state: SweepState,
}

impl IncrementalSweep {
    /// Expands the sweep's points; nothing runs until [`IncrementalSweep::advance`].
    pub fn new(spec: &SweepSpec) -> Result<Self, ScenarioError> {
        let axis_paths = spec.axis_paths().into_iter().map(str::to_owned).collect();
        Ok(Self::from_points(axis_paths, spec.points()?))
    }

    /// A sweep over given points; `axis_paths` name the swept-value columns of the summary.
    pub fn from_points(axis_paths: Vec<String>, points: Vec<SweepPoint>) -> Self {
        let steps_total = points.iter().map(|p| p.scenario.n_steps()).sum();
        let state = if points.is_empty() {
            SweepState::Finished
        } else {
            SweepState::Running
        };
        Self {
            axis_paths,
            results: Vec::with_capacity(points.len()),
            points,
            current: None,
            steps_total,
            steps_done: 0,
            state,
        }
    }

    /// Takes up to `max_steps` RK4 steps, finishing points and starting the next ones as it goes.
    /// `clock()` returns seconds from any origin; it is read around each stretch of stepping.
    pub fn advance(&mut self, max_steps: u64, mut clock: impl FnMut() -> f64) -> SweepProgress {
        let mut budget = max_steps;
        while budget > 0 && self.state == SweepState::Running {
            let Some(point) = self.points.get(self.results.len()) else {
                self.state = SweepState::Finished;
                break;
            };
            let mut run = match self.current.take() {
                Some(run) => run,
                None => match Simulation::new(point.scenario.clone()) {
                    Ok(mut sim) => {
                        sim.static_diagnostics();
                        CurrentRun {
                            sim,
                            wall_time_s: 0.0,
                        }
                    }
                    Err(e) => {
                        self.state = SweepState::Failed(point.error(e));
                        break;
                    }
                },
            };
            let start = clock();
            let taken = run.sim.advance(budget);
            run.wall_time_s += clock() - start;
            budget = budget.saturating_sub(taken);
            self.steps_done += taken;
            if run.sim.status().is_running() {
                self.current = Some(run);
                continue;
            }
            match RunResult::from_simulation(&mut run.sim, &point.scenario_file, run.wall_time_s) {
                Ok(result) => {
                    // A diverged point skips its remaining steps; count them as done.
                    let skipped = point
                        .scenario
                        .n_steps()
                        .saturating_sub(run.sim.step_index());
                    self.steps_done += skipped;
                    self.results.push(result);
                    if self.results.len() == self.points.len() {
                        self.state = SweepState::Finished;
                    }
                }
                Err(e) => self.state = SweepState::Failed(point.error(e)),
            }
        }
        self.progress()
    }

    /// Stops the sweep: the point in progress is dropped (its steps stay counted), finished points
    /// keep their results and later calls to `advance` do nothing. No effect on a sweep that has already ended.
    pub fn cancel(&mut self) {
        if self.state == SweepState::Running {
            self.current = None;
            self.state = SweepState::Cancelled;
        }
    }

    /// The counts and state.
    pub fn progress(&self) -> SweepProgress {
        SweepProgress {
            points_done: self.results.len(),
            points_total: self.points.len(),
            steps_done: self.steps_done,
            steps_total: self.steps_total,
            state: self.state.clone(),
        }
    }

    /// Where the sweep stands.
    pub fn state(&self) -> &SweepState {
        &self.state
    }

    /// The points, in order.
    pub fn points(&self) -> &[SweepPoint] {
        &self.points
    }

    /// Results of the finished points: `results()[i]` belongs to `points()[i]`.
    pub fn results(&self) -> &[RunResult] {
        &self.results
    }

    /// The point being stepped and its simulation (for a live view), if any.
    pub fn current(&self) -> Option<(&SweepPoint, &Simulation)> {
        let run = self.current.as_ref()?;
        Some((self.points.get(self.results.len())?, &run.sim))
    }

    /// The summary CSV of the finished points (see [`super::summary`]).
    pub fn summary_csv(&self) -> String {
        let paths: Vec<&str> = self.axis_paths.iter().map(String::as_str).collect();
        summary_csv(&paths, &self.points, &self.results)
    }

    /// The points and the results of the finished ones.
    pub fn into_parts(self) -> (Vec<SweepPoint>, Vec<RunResult>) {
        (self.points, self.results)
    }
}
