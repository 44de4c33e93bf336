//! The analysis panel: the thesis's chapter-5 experiments, computed in the app from the shipped
//! sweep files — steady-state error vs fill distance (Fig. 5.52), normalized run time vs number of
//! centres (Figs. 5.49–5.50), and steady-state error vs dead-zone width for MRAC vs RKHS.
//!
//! A sweep runs incrementally: each frame advances it by a time budget of fixed steps, so the UI
//! never freezes — the web build is single-threaded, and natively the same slicing keeps the code
//! one path. The plots are drawn from the finished points' §13 results, never from stored data.

use super::{labels, theme};
use crate::egui::{self, Color32};
use crate::sim::scenario::DisturbanceKind;
use crate::sim::sweep::{IncrementalSweep, SweepSpec, SweepState};
use crate::sim::{RunResult, ScenarioError};
use egui_plot::{Legend, Line, MarkerShape, Plot, Points};
use serde_json::Value;
use web_time::Instant;

/// Time spent stepping a sweep per frame [s]: keeps the frame rate while a sweep runs.
pub const FRAME_BUDGET_S: f64 = 0.012;

/// Steps per `advance` call inside the frame budget.
const STEPS_PER_CALL: u64 = 500;

/// Horizon of a quick sweep [s] (a full one uses the files' 40 s, as the CLI does).
pub const QUICK_HORIZON_S: f64 = 10.0;

/// The experiments offered.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Experiment {
    /// `sweeps/cube_size.json`: SSE against the fill distance of the cube (Fig. 5.52).
    FillDistance,
    /// `sweeps/run_time_vs_centers.json`: normalized run time against `N` (Figs. 5.49–5.50).
    RunTime,
    /// `sweeps/dead_zone.json`: SSE against the dead-zone width, MRAC vs RKHS.
    DeadZone,
    /// `sweeps/v2_growth_threshold.json`: SSE against the growth threshold P̄ (SPEC §22), growing
    /// from the cube or from one centre.
    GrowthThreshold,
    /// `sweeps/v2_inner_rkhs.json`: the rotational SSE against the inner dead zone, per inner
    /// RKHS rate γ_N,rot (SPEC §20; γ_N,rot = 0 is plain MRAC).
    InnerRkhs,
}

impl Experiment {
    /// All, in menu order.
    pub const ALL: [Self; 5] = [
        Self::FillDistance,
        Self::RunTime,
        Self::DeadZone,
        Self::GrowthThreshold,
        Self::InnerRkhs,
    ];

    /// Menu label.
    pub fn label(self) -> &'static str {
        match self {
            Self::FillDistance => "Steady-state error vs fill distance (cube size)",
            Self::RunTime => "Run time vs number of centres",
            Self::DeadZone => "Steady-state error vs dead-zone width",
            Self::GrowthThreshold => "Steady-state error vs growth threshold (§22)",
            Self::InnerRkhs => "Rotational error vs inner dead zone, inner RKHS (§20)",
        }
    }

    /// The shipped sweep file.
    fn file(self) -> (&'static str, &'static str) {
        match self {
            Self::FillDistance => (
                "cube_size.json",
                include_str!("../../sweeps/cube_size.json"),
            ),
            Self::RunTime => (
                "run_time_vs_centers.json",
                include_str!("../../sweeps/run_time_vs_centers.json"),
            ),
            Self::DeadZone => (
                "dead_zone.json",
                include_str!("../../sweeps/dead_zone.json"),
            ),
            Self::GrowthThreshold => (
                "v2_growth_threshold.json",
                include_str!("../../sweeps/v2_growth_threshold.json"),
            ),
            Self::InnerRkhs => (
                "v2_inner_rkhs.json",
                include_str!("../../sweeps/v2_inner_rkhs.json"),
            ),
        }
    }

    /// The sweep, with the horizon shortened when `quick`.
    pub fn spec(self, quick: bool) -> Result<SweepSpec, ScenarioError> {
        let (_, text) = self.file();
        let spec = SweepSpec::from_json_with(text, embedded_scenario)?;
        if !quick {
            return Ok(spec);
        }
        let mut overrides = spec.overrides().to_vec();
        overrides.retain(|(p, _)| p != "horizon_s");
        overrides.push(("horizon_s".to_owned(), Value::from(QUICK_HORIZON_S)));
        SweepSpec::from_parts(
            spec.name(),
            spec.description(),
            spec.base().clone(),
            overrides,
            spec.axes().to_vec(),
        )
    }
}

/// The base scenario the shipped sweeps name (`../scenarios/sine__rkhs_cube.json`), built in so
/// the web app needs no file system.
fn embedded_scenario(path: &str) -> Result<String, String> {
    if path.ends_with("scenarios/sine__rkhs_cube.json") {
        Ok(include_str!("../../scenarios/sine__rkhs_cube.json").to_owned())
    } else {
        Err(format!("{path} is not the scenario built into the app"))
    }
}

/// A running or finished sweep of one experiment.
pub struct SweepRun {
    /// Which experiment.
    pub experiment: Experiment,
    /// The points and their results so far.
    pub sweep: IncrementalSweep,
    started: Instant,
}

/// State of the panel.
pub struct AnalysisState {
    /// The experiment selected.
    pub experiment: Experiment,
    /// Shorter horizon for a faster look.
    pub quick: bool,
    /// The sweep of the selected experiment, if one was started.
    pub run: Option<SweepRun>,
    /// Why the last sweep could not start.
    pub error: Option<String>,
    /// An imported `summary.csv` ([`super::analysis_import`]).
    pub import: super::analysis_import::SummaryImport,
}

impl Default for AnalysisState {
    fn default() -> Self {
        Self {
            experiment: Experiment::FillDistance,
            quick: cfg!(target_arch = "wasm32"),
            run: None,
            error: None,
            import: Default::default(),
        }
    }
}

impl AnalysisState {
    /// Starts (or restarts) the selected experiment.
    pub fn start(&mut self) {
        self.error = None;
        match self
            .experiment
            .spec(self.quick)
            .and_then(|s| IncrementalSweep::new(&s))
        {
            Ok(sweep) => {
                self.run = Some(SweepRun {
                    experiment: self.experiment,
                    sweep,
                    started: Instant::now(),
                });
            }
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    /// Stops the sweep; finished points keep their results.
    pub fn cancel(&mut self) {
        if let Some(r) = self.run.as_mut() {
            r.sweep.cancel();
        }
    }

    /// Whether a sweep is running.
    pub fn is_running(&self) -> bool {
        self.run
            .as_ref()
            .is_some_and(|r| *r.sweep.state() == SweepState::Running)
    }

    /// Advances the running sweep by at most `budget_s` of stepping; returns whether it runs on.
    pub fn advance(&mut self, budget_s: f64) -> bool {
        let Some(run) = self.run.as_mut() else {
            return false;
        };
        let origin = Instant::now();
        let clock = || origin.elapsed().as_secs_f64();
        while *run.sweep.state() == SweepState::Running && clock() < budget_s {
            run.sweep.advance(STEPS_PER_CALL, clock);
        }
        *run.sweep.state() == SweepState::Running
    }

    /// The curves of the current results: `(series name, colour, points [x, y])`.
    pub fn curves(&self) -> Vec<(String, Color32, Vec<[f64; 2]>)> {
        self.run
            .as_ref()
            .map_or_else(Vec::new, |r| curves(r.experiment, r.sweep.results()))
    }
}

/// The plotted series of an experiment's results (finite runs only; diverged ones are counted in
/// the table).
pub fn curves(
    experiment: Experiment,
    results: &[RunResult],
) -> Vec<(String, Color32, Vec<[f64; 2]>)> {
    let mut out: Vec<(String, Color32, Vec<[f64; 2]>)> = Vec::new();
    for r in results {
        let Some(m) = r.metrics.finite() else {
            continue;
        };
        let s = &r.scenario;
        let rkhs = r.static_diagnostics.rkhs.as_ref();
        let (name, color, point) = match experiment {
            Experiment::FillDistance => {
                let Some(d) = rkhs else { continue };
                (
                    format!(
                        "{}, d = {}",
                        s.disturbance.kind.as_str(),
                        s.outer_loop.dead_zone
                    ),
                    theme::disturbance_color(s.disturbance.kind)
                        .gamma_multiply(dead_zone_shade(s.outer_loop.dead_zone)),
                    [d.fill_distance, m.steady_state_error],
                )
            }
            Experiment::RunTime => {
                let n = rkhs.map_or(0.0, |d| d.n_centers as f64);
                let Some(norm) = m.normalized_run_time else {
                    continue;
                };
                (
                    s.controller.kind.as_str().to_owned(),
                    theme::controller_color(s.controller.kind),
                    [n, norm],
                )
            }
            Experiment::DeadZone => (
                format!(
                    "{}, {}",
                    labels::controller_label(s.controller.kind),
                    s.disturbance.kind.as_str()
                ),
                theme::controller_color(s.controller.kind).gamma_multiply(
                    match s.disturbance.kind {
                        DisturbanceKind::Square => 0.55,
                        DisturbanceKind::Triangle => 0.8,
                        _ => 1.0,
                    },
                ),
                [s.outer_loop.dead_zone, m.steady_state_error],
            ),
            Experiment::GrowthThreshold => (
                format!(
                    "{}, d = {}",
                    labels::controller_label(s.controller.kind),
                    s.outer_loop.dead_zone
                ),
                theme::controller_color(s.controller.kind)
                    .gamma_multiply(dead_zone_shade(s.outer_loop.dead_zone)),
                [s.rkhs.growth.power_threshold, m.steady_state_error],
            ),
            Experiment::InnerRkhs => {
                let gamma = s.inner_loop.rkhs.gamma;
                (
                    format!("γ_N,rot = {gamma}, {}", s.disturbance.kind.as_str()),
                    // Brighter for a faster inner rate (0, 1e2, 1e3, 1e4 in the shipped file).
                    theme::disturbance_color(s.disturbance.kind)
                        .gamma_multiply((0.4 + 0.15 * (gamma.max(1.0).log10())).min(1.0) as f32),
                    [s.inner_loop.dead_zone, m.steady_state_error_rot],
                )
            }
        };
        match out.iter_mut().find(|(n, _, _)| *n == name) {
            Some((_, _, pts)) => pts.push(point),
            None => out.push((name, color, vec![point])),
        }
    }
    for (_, _, pts) in &mut out {
        pts.sort_by(|a, b| a[0].total_cmp(&b[0]));
    }
    out
}

/// How bright a curve of dead-zone width `d` is drawn: the thesis's d = 0.2 full, a narrow one dimmer.
fn dead_zone_shade(d: f64) -> f32 {
    if d >= 0.1 { 1.0 } else { 0.6 }
}

fn axis_labels(experiment: Experiment) -> (&'static str, &'static str) {
    match experiment {
        Experiment::FillDistance => ("fill distance h_X [m/s]", "steady-state ‖e‖"),
        Experiment::RunTime => (
            "number of centres N",
            "normalized run time (wall / simulated)",
        ),
        Experiment::DeadZone => ("dead-zone width d", "steady-state ‖e‖"),
        Experiment::GrowthThreshold => ("growth threshold P̄ (power function)", "steady-state ‖e‖"),
        Experiment::InnerRkhs => ("inner dead zone d_rot", "steady-state ‖e_ω‖ [rad/s]"),
    }
}

/// Draws the panel.
pub fn analysis_ui(ui: &mut egui::Ui, state: &mut AnalysisState) {
    super::analysis_import::summary_import_ui(ui, &mut state.import);
    sweep_controls_ui(ui, state);
    if let Some(e) = &state.error {
        ui.colored_label(theme::WARNING, e);
    }
    let Some(run) = state.run.as_ref() else {
        ui.label("Choose an experiment and press Run sweep.");
        return;
    };
    progress_ui(ui, run);
    let (x_label, y_label) = axis_labels(run.experiment);
    let curves = curves(run.experiment, run.sweep.results());
    Plot::new("analysis_plot")
        .height((ui.available_height() * 0.6).max(200.0))
        .legend(Legend::default().text_style(egui::TextStyle::Small))
        .x_axis_label(x_label)
        .y_axis_label(y_label)
        .include_y(0.0)
        .show(ui, |plot| {
            for (name, color, pts) in curves {
                plot.line(Line::new(name.clone(), pts.clone()).color(color).width(1.5));
                plot.points(
                    Points::new(name, pts)
                        .color(color)
                        .radius(3.0)
                        .shape(MarkerShape::Circle),
                );
            }
        });
    results_table_ui(ui, run);
}

/// The experiment, the quick switch and the run/cancel button, with the sweep file it runs.
fn sweep_controls_ui(ui: &mut egui::Ui, state: &mut AnalysisState) {
    ui.horizontal_wrapped(|ui| {
        egui::ComboBox::from_label("Experiment")
            .selected_text(state.experiment.label())
            .show_ui(ui, |ui| {
                for e in Experiment::ALL {
                    ui.selectable_value(&mut state.experiment, e, e.label());
                }
            });
        ui.checkbox(
            &mut state.quick,
            format!("Quick ({QUICK_HORIZON_S:.0} s horizon)"),
        )
        .on_hover_text(
            "Unchecked: the files' 40 s horizon, exactly the runs `rkhs-mrac sweep` makes.",
        );
        if state.is_running() {
            if ui.button("Cancel sweep").clicked() {
                state.cancel();
            }
        } else if ui.button("Run sweep").clicked() {
            state.start();
        }
    });
    let file = state.experiment.file().0;
    ui.label(
        egui::RichText::new(format!(
            "Runs sweeps/{file} point by point without blocking the UI; CLI: rkhs-mrac sweep sweeps/{file}"
        ))
        .small()
        .weak(),
    );
}

/// Points done of all, what runs now, and the time left.
fn progress_ui(ui: &mut egui::Ui, run: &SweepRun) {
    let p = run.sweep.progress();
    let elapsed = run.started.elapsed().as_secs_f64();
    let eta = if p.fraction() > 0.0 && p.is_running() {
        format!(
            ", ETA {:.0} s",
            elapsed * (1.0 - p.fraction()) / p.fraction()
        )
    } else {
        String::new()
    };
    let status = match &p.state {
        SweepState::Running => format!(
            "running {}",
            run.sweep
                .current()
                .map_or(String::new(), |(pt, _)| pt.label.clone())
        ),
        SweepState::Finished => format!("finished in {elapsed:.1} s"),
        SweepState::Cancelled => "cancelled".to_owned(),
        SweepState::Failed(e) => format!("failed: {e}"),
    };
    ui.add(egui::ProgressBar::new(p.fraction() as f32).text(format!(
        "{}/{} points — {status}{eta}",
        p.points_done, p.points_total
    )));
}

fn results_table_ui(ui: &mut egui::Ui, run: &SweepRun) {
    egui::ScrollArea::vertical()
        .id_salt("analysis_results")
        .show(ui, |ui| {
            egui::Grid::new("analysis_table")
                .striped(true)
                .show(ui, |ui| {
                    for h in [
                        "point",
                        "finite",
                        "steady-state ‖e‖",
                        "fill distance",
                        "N",
                        "normalized run time",
                    ] {
                        ui.strong(h);
                    }
                    ui.end_row();
                    for (pt, r) in run.sweep.points().iter().zip(run.sweep.results()) {
                        ui.label(&pt.label);
                        let finite = r.metrics.finite();
                        match finite {
                            Some(m) => {
                                ui.label("yes");
                                ui.label(format!("{:.5}", m.steady_state_error));
                            }
                            None => {
                                ui.colored_label(theme::WARNING, "diverged");
                                ui.label("—");
                            }
                        }
                        let rkhs = r.static_diagnostics.rkhs.as_ref();
                        ui.label(
                            rkhs.map_or("—".to_owned(), |d| format!("{:.4}", d.fill_distance)),
                        );
                        ui.label(rkhs.map_or("0".to_owned(), |d| d.n_centers.to_string()));
                        ui.label(
                            finite
                                .and_then(|m| m.normalized_run_time)
                                .map_or("—".to_owned(), |n| format!("{n:.2e}")),
                        );
                        ui.end_row();
                    }
                });
        });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::sweep::{IncrementalSweep, SweepState};

    /// Every experiment's shipped sweep builds with the app's embedded scenario, and its first
    /// points (quick horizon) give a curve point at the swept value.
    #[test]
    fn every_experiment_runs_and_plots() {
        for e in Experiment::ALL {
            let spec = e
                .spec(true)
                .unwrap_or_else(|err| panic!("{}: {err}", e.label()));
            let mut sweep = IncrementalSweep::new(&spec).expect("points");
            let t0 = std::time::Instant::now();
            while sweep.results().is_empty() && *sweep.state() == SweepState::Running {
                sweep.advance(20_000, || t0.elapsed().as_secs_f64());
            }
            let curves = curves(e, sweep.results());
            assert!(
                curves.iter().map(|(_, _, p)| p.len()).sum::<usize>() >= 1,
                "{}: no curve point from {} results",
                e.label(),
                sweep.results().len()
            );
            for (name, _, points) in &curves {
                assert!(
                    points.iter().all(|p| p[0].is_finite() && p[1].is_finite()),
                    "{}: {name}",
                    e.label()
                );
            }
        }
    }
}
