//! The time plots of the extensions (SPEC §20–§23): what the kernel terms have learned against
//! what was injected, the number of centres while they grow, and the commanded against the
//! delivered thrust and torque with the saturated intervals shaded. Linked in time with the
//! plots of [`super::plots`].

use super::plots::{intervals, time_plot};
use super::{labels, theme};
use crate::egui;
use crate::sim::sample::Sample;
use crate::workbench::{Run, Workbench};
use egui_plot::{HLine, Line, LineStyle, PlotPoints, PlotUi, Span};
use nalgebra::Vector3;

const AXIS_NAMES: [&str; 3] = ["x", "y", "z"];

/// `value` over `run`'s history, min/max per column as every time plot draws it
/// ([`super::plots::curve`]).
fn series(run: &Run, value: impl Fn(&Sample) -> f64) -> PlotPoints<'static> {
    super::plots::curve(run, value, None, super::plots::MAX_POINTS_PER_CURVE / 2).into()
}

/// Per axis, `truth` dashed (what was injected or commanded) and `learned` solid (what was
/// learned or delivered), in the axis colours.
fn dashed_and_solid(
    plot: &mut PlotUi<'_>,
    run: &Run,
    names: [&str; 2],
    truth: fn(&Sample) -> Vector3<f64>,
    learned: fn(&Sample) -> Vector3<f64>,
) {
    for (k, color) in theme::AXES.into_iter().enumerate() {
        plot.line(
            Line::new(
                format!("{}_{}", names[0], AXIS_NAMES[k]),
                series(run, move |s| truth(s)[k]),
            )
            .color(color.gamma_multiply(0.7))
            .style(LineStyle::dashed_dense())
            .width(1.0),
        );
        plot.line(
            Line::new(
                format!("{}_{}", names[1], AXIS_NAMES[k]),
                series(run, move |s| learned(s)[k]),
            )
            .color(color)
            .width(1.5),
        );
    }
}

/// `f̂_N = Θ̂_Nᵀ k(v)` (23.1) of the focused run against the injected force `F_dist` (4.1), per
/// axis. Empty (with a note) when the focused controller has no kernel term.
pub fn learned_force_plot(ui: &mut egui::Ui, wb: &Workbench, height: f32) {
    let focus = wb.focused();
    let rkhs = focus.is_some_and(|r| r.kind().is_rkhs());
    let title = match focus {
        Some(run) if rkhs => format!(
            "Learned force f̂_N (solid) vs injected F_dist (dashed), {}",
            labels::run_label(&run.spec)
        ),
        _ => "Learned force f̂_N: the controller in detail has no kernel term".to_owned(),
    };
    ui.label(egui::RichText::new(title).small());
    time_plot("learned_force", "force", "N", height).show(ui, |plot| {
        let Some(run) = focus.filter(|_| rkhs) else {
            return;
        };
        dashed_and_solid(
            plot,
            run,
            ["F_dist", "f̂_N"],
            |s| s.disturbance_force_n,
            |s| s.learned_force_n,
        );
    });
}

/// `f̂_N,rot` (23.2) of the focused run against the injected torque `τ_dist` (4.2), per axis.
pub fn learned_torque_plot(ui: &mut egui::Ui, wb: &Workbench, height: f32) {
    let focus = wb.focused();
    let inner = focus.is_some_and(|r| r.sim.n_centers_rot() > 0);
    let title = if inner {
        "Learned torque f̂_N,rot (solid) vs injected τ_dist (dashed)"
    } else {
        "Learned torque f̂_N,rot: the inner RKHS term is off (τ_dist dashed)"
    };
    ui.label(egui::RichText::new(title).small());
    time_plot("learned_torque", "torque", "N·m", height).show(ui, |plot| {
        let Some(run) = focus else { return };
        dashed_and_solid(
            plot,
            run,
            ["τ_dist", "f̂_N,rot"],
            |s| s.disturbance_torque_nm,
            |s| s.learned_torque_nm,
        );
    });
}

/// The number of kernel centres `N` of every kernel run over time (it grows with SPEC §22).
pub fn centers_plot(ui: &mut egui::Ui, wb: &Workbench, height: f32) {
    let growing = wb.runs().iter().any(|r| r.sim.is_growing());
    let title = if growing {
        "Kernel centres N (growing online, SPEC §22)"
    } else {
        "Kernel centres N (fixed layouts; switch growth on to see it rise)"
    };
    ui.label(egui::RichText::new(title).small());
    time_plot("n_centers", "N", "centres", height).show(ui, |plot| {
        for run in wb.runs().iter().filter(|r| r.kind().is_rkhs()) {
            plot.line(
                Line::new(
                    labels::run_label(&run.spec).to_owned(),
                    series(run, |s| s.n_centers as f64),
                )
                .color(theme::run_color(&run.spec))
                .width(1.5),
            );
        }
    });
}

/// Shades the focused run's intervals where `flag` held.
fn saturated_spans(plot: &mut PlotUi<'_>, run: &Run, flag: fn(&Sample) -> bool) {
    for (a, b) in intervals(run.sim.samples(), flag) {
        // Unnamed: a named span prints its name on every interval.
        plot.span(Span::new("", a..=b).fill(theme::SATURATED));
    }
}

/// Commanded `u1` (dashed) and delivered `u1_sat` (solid) thrust of every run, the bounds in force
/// and, shaded, the focused run's intervals where the thrust clamp was active (SPEC 21.1).
pub fn thrust_plot(ui: &mut egui::Ui, wb: &Workbench, height: f32) {
    ui.label(
        egui::RichText::new(
            "Thrust: commanded u1 (dashed) vs delivered u1_sat (solid); red: clamp active",
        )
        .small(),
    );
    time_plot("thrust", "u1", "N", height).show(ui, |plot| {
        if let Some(run) = wb.focused() {
            saturated_spans(plot, run, |s| s.thrust_saturated);
            let a = run.sim.actuators();
            for (name, bound) in [("u1_min", a.thrust_min_n), ("u1_max", a.thrust_max_n)] {
                if let Some(b) = bound {
                    plot.hline(
                        HLine::new(format!("{name} = {b}"), b)
                            .color(theme::THRESHOLD)
                            .width(1.0),
                    );
                }
            }
        }
        for run in wb.runs() {
            let color = theme::run_color(&run.spec);
            let name = labels::run_label(&run.spec);
            plot.line(
                Line::new(format!("{name} u1"), series(run, |s| s.thrust_n))
                    .color(color)
                    .style(LineStyle::dashed_dense())
                    .width(1.0),
            );
            plot.line(
                Line::new(
                    format!("{name} u1_sat"),
                    series(run, |s| s.thrust_applied_n),
                )
                .color(color)
                .width(1.5),
            );
        }
    });
}

/// Commanded `τ` (dashed) and delivered `τ_sat` (solid) torque of the focused run per axis, with
/// its intervals where a torque clamp was active shaded (SPEC 21.2).
pub fn torque_plot(ui: &mut egui::Ui, wb: &Workbench, height: f32) {
    ui.label(
        egui::RichText::new("Torque: commanded τ (dashed) vs delivered τ_sat (solid); red: clamp")
            .small(),
    );
    time_plot("torque", "τ", "N·m", height).show(ui, |plot| {
        let Some(run) = wb.focused() else { return };
        saturated_spans(plot, run, |s| s.torque_saturated);
        dashed_and_solid(
            plot,
            run,
            ["τ", "τ_sat"],
            |s| s.torque_nm,
            |s| s.torque_applied_nm,
        );
    });
}
