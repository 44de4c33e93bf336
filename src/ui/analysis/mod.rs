//! The analysis panel: the thesis's chapter-5 experiments ([`Experiment`]) — steady-state error vs
//! fill distance (Fig. 5.52), normalized run time vs number of centres (Figs. 5.49–5.50),
//! steady-state error vs dead-zone width for MRAC vs RKHS, and the v2 growth threshold and inner
//! RKHS term.
//!
//! The tab opens with the shipped results of the selected experiment (`assets/analysis/`,
//! computed by `rkhs-mrac sweep` at the files' full horizon: [`shipped`]). "Run sweep" runs the
//! same sweep live and incrementally — each frame advances it by a time budget of fixed steps, so
//! the UI never freezes (the web build is single-threaded, and natively the same slicing keeps the
//! code one path) — and its points replace the shipped ones as they finish; "Show shipped results"
//! goes back. Both are drawn by the one [`curves`] function.

pub mod experiments;
pub mod shipped;

pub use experiments::{Curve, Experiment, Metric, Outcome, QUICK_HORIZON_S, curves};
pub use shipped::Shipped;

use super::theme;
use crate::egui;
use crate::sim::sweep::{IncrementalSweep, SweepPoint, SweepState};
use egui_plot::{Legend, Line, MarkerShape, Plot, Points};
use std::cell::OnceCell;
use web_time::Instant;

/// Time spent stepping a sweep per frame [s]: keeps the frame rate while a sweep runs.
pub const FRAME_BUDGET_S: f64 = 0.012;

/// Steps per `advance` call inside the frame budget.
const STEPS_PER_CALL: u64 = 500;

/// A running or finished sweep of one experiment.
pub struct SweepRun {
    /// Which experiment.
    pub experiment: Experiment,
    /// The points and their results so far.
    pub sweep: IncrementalSweep,
    started: Instant,
}

/// What the plot and the table show.
pub enum Shown<'a> {
    /// The live sweep of the selected experiment.
    Live(&'a SweepRun),
    /// The shipped results of the selected experiment.
    Shipped(&'a Shipped),
    /// The shipped results could not be read (why).
    Unavailable(&'a str),
}

/// State of the panel.
pub struct AnalysisState {
    /// The experiment selected.
    pub experiment: Experiment,
    /// Shorter horizon for a faster look.
    pub quick: bool,
    /// The sweep of the last experiment started, if one was.
    pub run: Option<SweepRun>,
    /// Whether the live sweep is shown (when it is of the selected experiment) rather than the
    /// shipped results.
    pub show_live: bool,
    /// Why the last sweep could not start.
    pub error: Option<String>,
    /// An imported `summary.csv` ([`super::analysis_import`]).
    pub import: super::analysis_import::SummaryImport,
    /// The shipped results per experiment (in [`Experiment::ALL`] order), read when first shown.
    shipped: [OnceCell<Result<Shipped, String>>; Experiment::ALL.len()],
}

impl Default for AnalysisState {
    fn default() -> Self {
        Self {
            experiment: Experiment::FillDistance,
            quick: cfg!(target_arch = "wasm32"),
            run: None,
            show_live: false,
            error: None,
            import: Default::default(),
            shipped: Default::default(),
        }
    }
}

impl AnalysisState {
    /// Starts (or restarts) the selected experiment live; its points replace the shipped ones.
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
                self.show_live = true;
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

    /// The live sweep of the selected experiment, if there is one.
    fn live_run(&self) -> Option<&SweepRun> {
        self.run
            .as_ref()
            .filter(|r| r.experiment == self.experiment)
    }

    /// The shipped results of `experiment` (read on first use).
    pub fn shipped(&self, experiment: Experiment) -> Result<&Shipped, &str> {
        let i = Experiment::ALL
            .iter()
            .position(|&e| e == experiment)
            .unwrap_or_default();
        self.shipped[i]
            .get_or_init(|| Shipped::load(experiment))
            .as_ref()
            .map_err(String::as_str)
    }

    /// What the plot shows: the live sweep when it is of the selected experiment and chosen,
    /// else the shipped results.
    pub fn shown(&self) -> Shown<'_> {
        match self.live_run() {
            Some(run) if self.show_live => Shown::Live(run),
            _ => match self.shipped(self.experiment) {
                Ok(s) => Shown::Shipped(s),
                Err(e) => Shown::Unavailable(e),
            },
        }
    }

    /// The curves plotted now ([`Self::shown`]).
    pub fn curves(&self) -> Vec<Curve> {
        match self.shown() {
            Shown::Live(run) => curves(run.experiment, run.sweep.points(), &live_outcomes(run)),
            Shown::Shipped(s) => curves(self.experiment, &s.points, &s.outcomes),
            Shown::Unavailable(_) => Vec::new(),
        }
    }
}

/// The outcomes of a live sweep's finished points.
fn live_outcomes(run: &SweepRun) -> Vec<Outcome> {
    run.sweep.results().iter().map(Outcome::of_result).collect()
}

/// Draws the panel.
pub fn analysis_ui(ui: &mut egui::Ui, state: &mut AnalysisState) {
    super::analysis_import::summary_import_ui(ui, &mut state.import);
    sweep_controls_ui(ui, state);
    if let Some(e) = &state.error {
        ui.colored_label(theme::WARNING, e);
    }
    let experiment = state.experiment;
    let live;
    let (points, outcomes): (&[SweepPoint], &[Outcome]) = match state.shown() {
        Shown::Live(run) => {
            progress_ui(ui, run);
            live = live_outcomes(run);
            (run.sweep.points(), &live)
        }
        Shown::Shipped(s) => {
            provenance_ui(ui, experiment, s);
            (&s.points, &s.outcomes)
        }
        Shown::Unavailable(e) => {
            ui.colored_label(theme::WARNING, format!("No shipped results: {e}"));
            ui.label("Press Run sweep to compute them.");
            return;
        }
    };
    let (x_label, y_label) = experiment.axis_labels();
    Plot::new("analysis_plot")
        .height((ui.available_height() * 0.6).max(200.0))
        .legend(Legend::default().text_style(egui::TextStyle::Small))
        .x_axis_label(x_label)
        .y_axis_label(y_label)
        .include_y(0.0)
        .show(ui, |plot| {
            for (name, color, pts) in curves(experiment, points, outcomes) {
                plot.line(Line::new(name.clone(), pts.clone()).color(color).width(1.5));
                plot.points(
                    Points::new(name, pts)
                        .color(color)
                        .radius(3.0)
                        .shape(MarkerShape::Circle),
                );
            }
        });
    results_table_ui(ui, experiment, points, outcomes);
}

/// The experiment, the quick switch, the run/cancel button and the live/shipped switch, with the
/// sweep file it runs.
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
        } else if ui
            .button("Run sweep")
            .on_hover_text(
                "Runs the sweep live; its points replace the shipped results as they finish.",
            )
            .clicked()
        {
            state.start();
        }
        if state.live_run().is_some() {
            let (label, live) = if state.show_live {
                ("Show shipped results", false)
            } else {
                ("Show live results", true)
            };
            if ui.button(label).clicked() {
                state.show_live = live;
            }
        }
    });
    if let Some(run) = state
        .run
        .as_ref()
        .filter(|r| r.experiment != state.experiment && *r.sweep.state() == SweepState::Running)
    {
        ui.label(
            egui::RichText::new(format!(
                "The live sweep of {} runs on in the background.",
                run.experiment.label()
            ))
            .small(),
        );
    }
    let file = state.experiment.sweep_file();
    ui.label(
        egui::RichText::new(format!(
            "Runs sweeps/{file} point by point without blocking the UI; CLI: rkhs-mrac sweep sweeps/{file}"
        ))
        .small()
        .weak(),
    );
}

/// Where the shipped results come from; for a machine-dependent metric (the run time), that it
/// was measured on another machine, on which day.
fn provenance_ui(ui: &mut egui::Ui, experiment: Experiment, s: &Shipped) {
    let p = &s.provenance;
    ui.label(
        egui::RichText::new(format!(
            "Shipped results: computed by rkhs-mrac sweep, {} s horizon ({}, {})",
            crate::sim::csv_text::Number(p.horizon_s),
            p.tool,
            p.date
        ))
        .small(),
    )
    .on_hover_text(format!(
        "assets/analysis/{}: `{}` on {}. Run sweep to compute them here.",
        experiment.shipped_file(),
        p.command,
        p.machine
    ));
    if experiment
        .metrics()
        .iter()
        .any(|m| m.is_machine_dependent())
    {
        ui.colored_label(
            theme::WARNING,
            egui::RichText::new(format!(
                "The shipped run times were measured on the machine that computed them ({}, {}); \
                 Run sweep (Quick off) to time this one.",
                p.machine, p.date
            ))
            .small(),
        )
        .on_hover_text(
            "Normalized run time = wall time of the integration per simulated second: it \
             measures the machine and its load, not the code, and is not checked by the tests.",
        );
    }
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
        "live: {}/{} points — {status}{eta}",
        p.points_done, p.points_total
    )));
}

/// One row per point with an outcome: label, finite (or when it diverged), the experiment's
/// metrics.
fn results_table_ui(
    ui: &mut egui::Ui,
    experiment: Experiment,
    points: &[SweepPoint],
    outcomes: &[Outcome],
) {
    egui::ScrollArea::vertical()
        .id_salt("analysis_results")
        .show(ui, |ui| {
            egui::Grid::new("analysis_table")
                .striped(true)
                .show(ui, |ui| {
                    ui.strong("point");
                    ui.strong("finite");
                    for m in experiment.metrics() {
                        ui.strong(m.heading());
                    }
                    ui.end_row();
                    for (pt, o) in points.iter().zip(outcomes) {
                        ui.label(&pt.label);
                        match o.diverged_at_s {
                            None => ui.label("yes"),
                            Some(t) => {
                                ui.colored_label(theme::WARNING, format!("diverged at {t} s"))
                            }
                        };
                        for &m in experiment.metrics() {
                            ui.label(o.get(m).map_or("—".to_owned(), |v| m.text(v)));
                        }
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
            let outcomes: Vec<Outcome> = sweep.results().iter().map(Outcome::of_result).collect();
            let curves = curves(e, sweep.points(), &outcomes);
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

    /// The tab opens with every experiment's shipped points; a live run replaces them, and the
    /// switch goes back.
    #[test]
    fn shipped_results_are_shown_until_a_live_run_replaces_them() {
        let mut state = AnalysisState::default();
        for e in Experiment::ALL {
            state.experiment = e;
            let shipped = state.shipped(e).expect("shipped");
            let finite = shipped
                .outcomes
                .iter()
                .filter(|o| o.diverged_at_s.is_none())
                .count();
            assert!(matches!(state.shown(), Shown::Shipped(_)), "{e:?}");
            let plotted: usize = state.curves().iter().map(|(_, _, p)| p.len()).sum();
            assert_eq!(
                plotted, finite,
                "{e:?}: every finite shipped point is plotted"
            );
        }
        state.experiment = Experiment::DeadZone;
        state.quick = true;
        state.start();
        assert!(matches!(state.shown(), Shown::Live(_)));
        assert!(state.curves().is_empty(), "no live point has finished yet");
        state.show_live = false;
        assert!(matches!(state.shown(), Shown::Shipped(_)));
        // Another experiment shows its shipped results while the live one runs on.
        state.show_live = true;
        state.experiment = Experiment::FillDistance;
        assert!(matches!(state.shown(), Shown::Shipped(_)));
        assert!(state.is_running());
    }
}
