//! Time plots (egui_plot), linked in time: tracking error with the dead-zone band and the
//! intervals where adaptation is on, inner error, adaptive-gain norms, position vs reference per
//! axis, and the disturbance force. All read the runs' downsampled histories.

use super::{labels, theme};
use crate::egui::{self, Color32};
use crate::sim::sample::Sample;
use crate::workbench::{Run, Workbench};
use egui_plot::{HLine, Legend, Line, Plot, PlotPoints, PlotUi, Span};

/// Points drawn per curve at most — about a plot's width in pixels (the history holds up to 4096
/// samples per run; tessellating all of them for ~25 curves costs milliseconds a frame in wasm).
pub const MAX_POINTS_PER_CURVE: usize = 700;

/// Adaptation intervals shaded at most (closer intervals are merged).
pub const MAX_SPANS: usize = 200;

fn time_group() -> egui::Id {
    egui::Id::unique("time_axis")
}

/// A plot with the time axis linked to the others, a legend, and hover labels with units.
pub fn time_plot<'a>(id: &'a str, y_label: &'a str, unit: &'a str, height: f32) -> Plot<'a> {
    Plot::new(id)
        .height(height)
        .link_axis(time_group(), [true, false])
        .link_cursor(time_group(), [true, false])
        .legend(
            Legend::default()
                .position(egui_plot::Corner::RightTop)
                .text_style(egui::TextStyle::Small)
                .background_alpha(0.5),
        )
        .x_axis_label("t [s]")
        .y_axis_label(y_label)
        .include_y(0.0)
        .label_formatter(move |pos| {
            let (name, p) = match pos {
                egui_plot::HoverPosition::NearDataPoint {
                    plot_name,
                    position,
                    ..
                } => (*plot_name, *position),
                egui_plot::HoverPosition::Elsewhere { position } => ("", *position),
            };
            let value = format!("t = {:.3} s\n{y_label} = {:.4} {unit}", p.x, p.y);
            Some(if name.is_empty() {
                value
            } else {
                format!("{name}\n{value}")
            })
        })
}

/// Every k-th sample so at most [`MAX_POINTS_PER_CURVE`] remain (the last is always kept).
pub fn thinned(samples: &[Sample]) -> impl Iterator<Item = &Sample> {
    let k = samples.len().div_ceil(MAX_POINTS_PER_CURVE).max(1);
    let last = samples.len().saturating_sub(1);
    samples
        .iter()
        .enumerate()
        .filter(move |(i, _)| i % k == 0 || *i == last)
        .map(|(_, s)| s)
}

fn series(run: &Run, value: impl Fn(&Sample) -> f64) -> PlotPoints<'static> {
    thinned(run.sim.samples())
        .map(|s| [s.t_s, value(s)])
        .collect()
}

/// One line per run of `value` over time, named and coloured as the run.
fn run_lines(plot: &mut PlotUi<'_>, wb: &Workbench, value: fn(&Sample) -> f64) {
    for run in wb.runs() {
        plot.line(
            Line::new(run_name(run), series(run, value))
                .color(theme::run_color(&run.spec))
                .width(1.5),
        );
    }
}

/// Intervals `[t_a, t_b]` where `flag` holds, each flagged sample covering the stride before it.
pub fn intervals(samples: &[Sample], flag: impl Fn(&Sample) -> bool) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::new();
    let mut prev_t: Option<f64> = None;
    for s in samples {
        if flag(s) {
            let start = prev_t.unwrap_or(s.t_s);
            match out.last_mut() {
                Some(last) if last.1 >= start => last.1 = s.t_s,
                _ => out.push((start, s.t_s)),
            }
        }
        prev_t = Some(s.t_s);
    }
    // Merge the closest neighbours until few enough remain to draw.
    while out.len() > MAX_SPANS {
        let mut merged = Vec::with_capacity(out.len() / 2 + 1);
        for pair in out.chunks(2) {
            merged.push((pair[0].0, pair[pair.len() - 1].1));
        }
        out = merged;
    }
    out
}

fn run_name(run: &Run) -> &str {
    labels::run_label(&run.spec)
}

/// Every time plot, in two columns: ‖e‖ and the gains, ‖e_ω‖ and the disturbance, then the
/// position per axis; each about a third of the available height.
pub fn time_plots_ui(ui: &mut egui::Ui, wb: &Workbench) {
    let plot_h = ((ui.available_height() - 16.0) / 3.0).clamp(90.0, 220.0);
    ui.columns(2, |cols| {
        error_plot(&mut cols[0], wb, plot_h);
        gains_plot(&mut cols[1], wb, plot_h);
        rate_error_plot(&mut cols[0], wb, plot_h);
        disturbance_plot(&mut cols[1], wb, plot_h);
        position_plot(&mut cols[0], wb, 0, plot_h / 1.5);
        position_plot(&mut cols[1], wb, 1, plot_h / 1.5);
        position_plot(&mut cols[0], wb, 2, plot_h / 1.5);
    });
}

/// ‖e‖ of every run, the band below the dead-zone width `d`, and (for the focused run) the
/// intervals where the outer adaptation is on.
pub fn error_plot(ui: &mut egui::Ui, wb: &Workbench, height: f32) {
    let d = wb.settings().scenario.outer_loop.dead_zone;
    let focus = wb.focused().map_or("", run_name);
    ui.label(
        egui::RichText::new(format!(
            "Tracking error ‖e‖ — grey band: dead zone ‖e‖ < d; green: {focus} adapting"
        ))
        .small(),
    );
    time_plot("error_norm", "‖e‖", "(m, m/s)", height).show(ui, |plot| {
        plot.span(
            Span::new("dead zone ‖e‖ < d", 0.0..=d)
                .axis(egui_plot::Axis::Y)
                .fill(theme::DEAD_ZONE),
        );
        plot.hline(
            HLine::new(format!("d = {d:.3}"), d)
                .color(theme::THRESHOLD)
                .width(1.0),
        );
        if let Some(focused) = wb.focused() {
            // Unnamed: a named span prints its name on every interval.
            for (a, b) in intervals(focused.sim.samples(), |s| s.outer_adapting) {
                plot.span(Span::new("", a..=b).fill(theme::ADAPTING));
            }
        }
        run_lines(plot, wb, |s| s.e_norm);
    });
}

/// ‖e_ω‖ of every run and the inner dead-zone width `d_rot`.
pub fn rate_error_plot(ui: &mut egui::Ui, wb: &Workbench, height: f32) {
    let d_rot = wb.settings().scenario.inner_loop.dead_zone;
    time_plot("rate_error_norm", "‖e_ω‖", "rad/s", height).show(ui, |plot| {
        plot.hline(
            HLine::new(format!("d_rot = {d_rot}"), d_rot)
                .color(theme::THRESHOLD)
                .width(1.0),
        );
        run_lines(plot, wb, |s| s.e_rot_norm);
    });
}

/// Frobenius norms of the focused run's adaptive gains.
pub fn gains_plot(ui: &mut egui::Ui, wb: &Workbench, height: f32) {
    time_plot("gain_norms", "‖gain‖_F", "", height).show(ui, |plot| {
        let Some(run) = wb.focused() else { return };
        type Curve = (&'static str, fn(&Sample) -> f64, Color32);
        let curves: [Curve; 7] = [
            ("K̂x", |s| s.gains.kx, theme::gains::KX),
            ("K̂r", |s| s.gains.kr, theme::gains::KR),
            ("Θ̂", |s| s.gains.theta, theme::gains::THETA),
            ("Θ̂_N", |s| s.gains.theta_n, theme::gains::THETA_N),
            ("K̂x,rot", |s| s.gains.kx_rot, theme::gains::KX_ROT),
            ("K̂r,rot", |s| s.gains.kr_rot, theme::gains::KR_ROT),
            ("Θ̂_rot", |s| s.gains.theta_rot, theme::gains::THETA_ROT),
        ];
        for (name, value, color) in curves {
            if name == "Θ̂_N" && !run.kind().is_rkhs() {
                continue;
            }
            plot.line(Line::new(name, series(run, value)).color(color).width(1.5));
        }
    });
}

/// Position of the focused run against the reference model and the user trajectory, per axis.
pub fn position_plot(ui: &mut egui::Ui, wb: &Workbench, axis: usize, height: f32) {
    let label = ["x (N)", "y (E)", "z (D)"][axis];
    let id = ["position_x", "position_y", "position_z"][axis];
    time_plot(id, label, "m", height).show(ui, |plot| {
        let Some(run) = wb.focused() else { return };
        plot.line(
            Line::new("r_u (user)", series(run, |s| s.user_position_m[axis]))
                .color(theme::USER)
                .width(1.0),
        );
        plot.line(
            Line::new(
                "r_ref (reference)",
                series(run, |s| s.reference_position_m[axis]),
            )
            .color(theme::REFERENCE)
            .width(1.0),
        );
        plot.line(
            Line::new(
                format!("r ({})", run_name(run)),
                series(run, |s| s.position_m[axis]),
            )
            .color(theme::run_color(&run.spec))
            .width(1.5),
        );
    });
}

/// The disturbance waveform `f(t)`.
pub fn disturbance_plot(ui: &mut egui::Ui, wb: &Workbench, height: f32) {
    time_plot("disturbance", "f", "N", height).show(ui, |plot| {
        let Some(run) = wb.focused() else { return };
        plot.line(
            Line::new("f(t) (on x, y, z)", series(run, |s| s.disturbance_n))
                .color(theme::DISTURBANCE)
                .width(1.5),
        );
    });
}
