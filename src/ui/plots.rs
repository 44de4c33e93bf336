//! Time plots (egui_plot), linked in time: tracking error with the dead-zone band and the
//! intervals where adaptation is on, inner error, adaptive-gain norms, position vs reference per
//! axis, and the disturbance force. All read the runs' downsampled histories.
//!
//! Every curve goes through [`plot_data`] in one place ([`curve`]): decimated per pixel column
//! with min/max (a one-sample spike survives), and — for a run that diverged — cut where its
//! blow-up begins, so the auto-scaled y-axis fits the healthy samples; the time of divergence is
//! marked with a vertical line and a label ([`divergence_marks`]). Axis numbers use
//! [`plot_data::tick_label`] (plain or scientific, bounded width).

use super::plot_data::{self, Point};
use super::{labels, theme};
use crate::egui::{self, Color32};
use crate::sim::Status;
use crate::sim::history::Envelope;
use crate::sim::sample::Sample;
use crate::workbench::{Run, Workbench};
use egui_plot::{HLine, Legend, Line, Plot, PlotPoint, PlotUi, Span, Text, VLine};

/// Points drawn per curve at most — about a plot's width in pixels (the history holds up to 4096
/// samples per run; tessellating all of them for ~25 curves costs milliseconds a frame in wasm).
/// Decimation keeps two points (min and max) per column, so a plot has half as many columns.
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
        .y_axis_formatter(|mark, _range| plot_data::tick_label(mark.value, mark.step_size))
        .label_formatter(move |pos| {
            let (name, p) = match pos {
                egui_plot::HoverPosition::NearDataPoint {
                    plot_name,
                    position,
                    ..
                } => (*plot_name, *position),
                egui_plot::HoverPosition::Elsewhere { position } => ("", *position),
            };
            let value = format!(
                "t = {:.3} s\n{y_label} = {} {unit}",
                p.x,
                plot_data::value_label(p.y)
            );
            Some(if name.is_empty() {
                value
            } else {
                format!("{name}\n{value}")
            })
        })
}

/// Pixel columns a curve is decimated to: the plot's width, at most half of
/// [`MAX_POINTS_PER_CURVE`].
fn columns(ui: &egui::Ui) -> usize {
    (ui.available_width().max(1.0).round() as usize).clamp(64, MAX_POINTS_PER_CURVE / 2)
}

/// The time of divergence of `run`, if it diverged.
fn diverged_at(run: &Run) -> Option<f64> {
    match run.sim.status() {
        Status::Diverged { t_s, .. } => Some(*t_s),
        _ => None,
    }
}

/// What is drawn of `value` over `run`'s history: for a diverged run only the samples before its
/// blow-up (healthy scale `scale`, or the curve's own if `None`), then min/max per column.
pub fn curve(
    run: &Run,
    value: impl Fn(&Sample) -> f64,
    scale: Option<f64>,
    cols: usize,
) -> Vec<Point> {
    let points: Vec<Point> = run
        .sim
        .samples()
        .iter()
        .map(|s| [s.t_s, value(s)])
        .collect();
    plot_data::drawn(&points, diverged_at(run).is_some(), scale, cols)
}

/// Like [`curve`], from the history's [`Envelope`]s: each kept sample is drawn as the range
/// `[min, max]` of the steps it stands for (at its own time, at most one stride after the step
/// where an extreme occurred), so a spike the history's thinning dropped is still drawn.
fn envelope_curve(
    run: &Run,
    range: fn(&Envelope) -> [f64; 2],
    scale: Option<f64>,
    cols: usize,
) -> Vec<Point> {
    let Some(history) = run.sim.history() else {
        return Vec::new();
    };
    let mut points: Vec<Point> = Vec::with_capacity(2 * history.samples().len());
    for (s, e) in history.samples().iter().zip(history.envelopes()) {
        let [lo, hi] = range(e);
        points.push([s.t_s, lo]);
        if hi != lo {
            points.push([s.t_s, hi]);
        }
    }
    plot_data::drawn(&points, diverged_at(run).is_some(), scale, cols)
}

/// One line per run of `value` over time (drawn from its envelope `range`), named and coloured as
/// the run. The healthy scale for
/// the diverged runs is the largest `|value|` of the runs that did not diverge (`None` — each
/// diverged run's own — if all did).
fn run_lines(
    plot: &mut PlotUi<'_>,
    wb: &Workbench,
    value: fn(&Sample) -> f64,
    range: fn(&Envelope) -> [f64; 2],
    cols: usize,
) {
    let healthy = wb
        .runs()
        .iter()
        .filter(|r| diverged_at(r).is_none())
        .flat_map(|r| r.sim.samples().iter().map(value))
        .filter(|y| y.is_finite())
        .map(f64::abs)
        .reduce(f64::max);
    let mut top = f64::NEG_INFINITY;
    for run in wb.runs() {
        let points = envelope_curve(run, range, healthy, cols);
        top = top.max(plot_data::y_extent(&points).map_or(top, |(_, hi)| hi));
        plot.line(
            Line::new(run_name(run), points)
                .color(theme::run_color(&run.spec))
                .width(1.5),
        );
    }
    divergence_marks(plot, wb.runs().iter(), top);
}

/// A vertical line at the time each of `runs` that diverged did, with a label at height `top`
/// (the highest drawn sample; nothing is labelled if none is finite).
fn divergence_marks<'a>(plot: &mut PlotUi<'_>, runs: impl Iterator<Item = &'a Run>, top: f64) {
    for run in runs {
        let Some(t_s) = diverged_at(run) else {
            continue;
        };
        let name = labels::diverged_mark(run_name(run), t_s);
        plot.vline(
            VLine::new(name.clone(), t_s)
                .color(theme::WARNING)
                .style(egui_plot::LineStyle::dashed_dense())
                .width(1.0),
        );
        if top.is_finite() {
            plot.text(
                Text::new("", PlotPoint::new(t_s, top), name)
                    .color(theme::WARNING)
                    .anchor(egui::Align2::RIGHT_TOP),
            );
        }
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
    let cols = columns(ui);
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
        run_lines(plot, wb, |s| s.e_norm, |e| e.e_norm, cols);
    });
}

/// ‖e_ω‖ of every run and the inner dead-zone width `d_rot`.
pub fn rate_error_plot(ui: &mut egui::Ui, wb: &Workbench, height: f32) {
    let d_rot = wb.settings().scenario.inner_loop.dead_zone;
    let cols = columns(ui);
    time_plot("rate_error_norm", "‖e_ω‖", "rad/s", height).show(ui, |plot| {
        plot.hline(
            HLine::new(format!("d_rot = {d_rot}"), d_rot)
                .color(theme::THRESHOLD)
                .width(1.0),
        );
        run_lines(plot, wb, |s| s.e_rot_norm, |e| e.e_rot_norm, cols);
    });
}

/// The focused run's curves of one plot, each `(name, value, colour, width)`, cut and decimated
/// by [`curve`] (each with its own healthy scale), then its divergence mark.
fn focused_lines(plot: &mut PlotUi<'_>, run: &Run, curves: Vec<FocusedCurve<'_>>, cols: usize) {
    let mut top = f64::NEG_INFINITY;
    for (name, value, color, width) in curves {
        let points = curve(run, value, None, cols);
        top = top.max(plot_data::y_extent(&points).map_or(top, |(_, hi)| hi));
        plot.line(Line::new(name, points).color(color).width(width));
    }
    divergence_marks(plot, std::iter::once(run), top);
}

/// A curve of a focused-run plot: name, value, colour, line width.
type FocusedCurve<'a> = (String, Box<dyn Fn(&Sample) -> f64 + 'a>, Color32, f32);

/// Frobenius norms of the focused run's adaptive gains.
pub fn gains_plot(ui: &mut egui::Ui, wb: &Workbench, height: f32) {
    let cols = columns(ui);
    time_plot("gain_norms", "‖gain‖_F", "", height).show(ui, |plot| {
        let Some(run) = wb.focused() else { return };
        type Gain = (&'static str, fn(&Sample) -> f64, Color32);
        let gains: [Gain; 7] = [
            ("K̂x", |s| s.gains.kx, theme::gains::KX),
            ("K̂r", |s| s.gains.kr, theme::gains::KR),
            ("Θ̂", |s| s.gains.theta, theme::gains::THETA),
            ("Θ̂_N", |s| s.gains.theta_n, theme::gains::THETA_N),
            ("K̂x,rot", |s| s.gains.kx_rot, theme::gains::KX_ROT),
            ("K̂r,rot", |s| s.gains.kr_rot, theme::gains::KR_ROT),
            ("Θ̂_rot", |s| s.gains.theta_rot, theme::gains::THETA_ROT),
        ];
        let curves = gains
            .into_iter()
            .filter(|(name, ..)| *name != "Θ̂_N" || run.kind().is_rkhs())
            .map(|(name, value, color)| -> FocusedCurve<'_> {
                (name.to_owned(), Box::new(value), color, 1.5)
            })
            .collect();
        focused_lines(plot, run, curves, cols);
    });
}

/// Position of the focused run against the reference model and the user trajectory, per axis.
pub fn position_plot(ui: &mut egui::Ui, wb: &Workbench, axis: usize, height: f32) {
    let label = ["x (N)", "y (E)", "z (D)"][axis];
    let id = ["position_x", "position_y", "position_z"][axis];
    let cols = columns(ui);
    time_plot(id, label, "m", height).show(ui, |plot| {
        let Some(run) = wb.focused() else { return };
        let curves: Vec<FocusedCurve<'_>> = vec![
            (
                "r_u (user)".to_owned(),
                Box::new(move |s| s.user_position_m[axis]),
                theme::USER,
                1.0,
            ),
            (
                "r_ref (reference)".to_owned(),
                Box::new(move |s| s.reference_position_m[axis]),
                theme::REFERENCE,
                1.0,
            ),
            (
                format!("r ({})", run_name(run)),
                Box::new(move |s| s.position_m[axis]),
                theme::run_color(&run.spec),
                1.5,
            ),
        ];
        focused_lines(plot, run, curves, cols);
    });
}

/// The disturbance waveform `f(t)`.
pub fn disturbance_plot(ui: &mut egui::Ui, wb: &Workbench, height: f32) {
    let cols = columns(ui);
    time_plot("disturbance", "f", "N", height).show(ui, |plot| {
        let Some(run) = wb.focused() else { return };
        let curves: Vec<FocusedCurve<'_>> = vec![(
            "f(t) (on x, y, z)".to_owned(),
            Box::new(|s| s.disturbance_n),
            theme::DISTURBANCE,
            1.5,
        )];
        focused_lines(plot, run, curves, cols);
    });
}
