//! The comparison table: the §13 error metrics of every run, live while it flies (the same running
//! sums the CLI reports, so a finished run shows exactly `rkhs-mrac run`'s numbers).

use super::{labels, theme};
use crate::egui;
use crate::sim::Status;
use crate::workbench::Workbench;

/// Draws the table.
pub fn metrics_table_ui(ui: &mut egui::Ui, wb: &Workbench) {
    egui::Grid::new("metrics_table")
        .striped(true)
        .num_columns(7)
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
            ] {
                ui.label(egui::RichText::new(h).strong());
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
                ui.end_row();
            }
        });
}
