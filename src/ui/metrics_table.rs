//! The comparison table: the §13 error metrics of every run, live while it flies (the same running
//! sums the CLI reports, so a finished run shows exactly `rkhs-mrac run`'s numbers), with the
//! extensions' metrics (SPEC §20–§23): the rotational steady-state error, the time an actuator
//! clamp was active, the RMS of `F_dist − f̂_N` and `τ_dist − f̂_N,rot` over the steady-state
//! window, and the number of centres `N` (with those added online).

use super::{labels, theme};
use crate::egui;
use crate::sim::Status;
use crate::workbench::{Run, Workbench};

/// Draws the table.
pub fn metrics_table_ui(ui: &mut egui::Ui, wb: &Workbench) {
    egui::ScrollArea::horizontal()
        .id_salt("metrics_table_scroll")
        .show(ui, |ui| grid_ui(ui, wb));
}

fn grid_ui(ui: &mut egui::Ui, wb: &Workbench) {
    egui::Grid::new("metrics_table")
        .striped(true)
        .num_columns(12)
        .spacing([14.0, 3.0])
        .show(ui, |ui| {
            for h in [
                "Controller",
                "status",
                "steady-state ‖e‖",
                "mean ‖e‖",
                "max ‖e‖",
                "time in dead zone",
                "‖Θ̂_N‖_F",
                "steady ‖e_ω‖",
                "clamped u1 / τ",
                "RMS F − f̂_N",
                "RMS τ − f̂_rot",
                "N (added)",
            ] {
                ui.label(egui::RichText::new(h).strong())
                    .on_hover_text(column_hint(h));
            }
            ui.end_row();
            for run in wb.runs() {
                let m = run.sim.metrics_so_far();
                let sim = &run.sim;
                ui.label(
                    egui::RichText::new(labels::run_label(&run.spec))
                        .color(theme::run_color(&run.spec))
                        .strong(),
                );
                match sim.status() {
                    Status::Running => ui.label(format!("t = {:.1} s", sim.time_s())),
                    Status::Finished => ui.label("finished"),
                    Status::Diverged { t_s, reason } => ui
                        .label(
                            egui::RichText::new(format!("diverged at {t_s:.3} s"))
                                .color(theme::WARNING),
                        )
                        .on_hover_text(reason.as_str()),
                };
                let k_ss = sim.steady_state_start_s();
                match m.steady_state_error() {
                    Some(sse) => ui.label(format!("{sse:.4}")),
                    None => ui.label(egui::RichText::new(format!("after {k_ss:.0} s")).weak()),
                }
                .on_hover_text("Mean ‖e‖ over the last quarter of the horizon (SPEC §13).");
                ui.label(format!("{:.4}", m.mean_error()));
                ui.label(format!("{:.4}", m.max_error()));
                let share = m.time_in_dead_zone_s() / sim.time_s().max(sim.dt_s());
                ui.label(format!(
                    "{:.1} s ({:.0} %)",
                    m.time_in_dead_zone_s(),
                    100.0 * share.min(1.0)
                ));
                let theta_n = sim.gain_norms().theta_n;
                if run.kind().is_rkhs() {
                    ui.label(format!("{theta_n:.3}"));
                } else {
                    ui.label("—");
                }
                extension_cells(ui, run);
                ui.end_row();
            }
        });
}

/// What a column header's tooltip says (SPEC references).
fn column_hint(header: &str) -> &'static str {
    match header {
        "steady ‖e_ω‖" => "Mean ‖e_ω‖ over the last quarter of the horizon (SPEC §13).",
        "clamped u1 / τ" => {
            "Time the thrust and the torque clamp were active (SPEC §21: time_*_saturated_s)."
        }
        "RMS F − f̂_N" => {
            "RMS of the injected force minus the learned one over the steady-state window \
             (SPEC §23: rms_estimate_error_n)."
        }
        "RMS τ − f̂_rot" => {
            "RMS of the injected torque minus the inner term's (SPEC §23: \
             rms_estimate_error_rot_nm)."
        }
        "N (added)" => "Kernel centres now, and how many growth added (SPEC §22).",
        _ => "SPEC §13 metric, live.",
    }
}

/// The extensions' columns of one run; "—" where the run has no such term, "after k_ss" for the
/// steady-state means before their window opens.
fn extension_cells(ui: &mut egui::Ui, run: &Run) {
    let sim = &run.sim;
    let m = sim.metrics_so_far_finished();
    let in_window = sim.metrics_so_far().steady_state_error().is_some();
    let k_ss = sim.steady_state_start_s();
    let steady = |ui: &mut egui::Ui, text: String| {
        if in_window {
            ui.label(text);
        } else {
            ui.label(egui::RichText::new(format!("after {k_ss:.0} s")).weak());
        }
    };
    steady(ui, format!("{:.4}", m.steady_state_error_rot));
    ui.label(format!(
        "{:.1} / {:.1} s",
        m.time_thrust_saturated_s, m.time_torque_saturated_s
    ));
    match &m.kernel {
        Some(k) => steady(ui, format!("{:.3} N", k.rms_estimate_error_n)),
        None => {
            ui.label("—");
        }
    }
    match &m.inner_kernel {
        Some(k) => steady(ui, format!("{:.4} N·m", k.rms_estimate_error_rot_nm)),
        None => {
            ui.label("—");
        }
    }
    match &m.kernel {
        Some(k) => ui.label(format!("{} ({})", k.n_centers_final, k.centers_added)),
        None => ui.label("—"),
    };
}
