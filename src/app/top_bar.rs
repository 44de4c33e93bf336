//! The top bar: the File menu, play/pause, reset, step, speed, loop, the time, each run's status
//! and the frame time.

use super::FrameStats;
use crate::egui;
use crate::sim::Status;
use crate::ui::file_menu::{FileMenu, file_menu_ui};
use crate::ui::{field, labels, theme};
use crate::workbench::{Command, RunControl, SPEED_RANGE, Workbench};

/// Draws the bar and returns the commands the user issued.
pub fn top_bar_ui(
    ui: &mut egui::Ui,
    wb: &Workbench,
    file_menu: &mut FileMenu,
    stats: &FrameStats,
) -> Vec<Command> {
    let mut commands = Vec::new();
    ui.horizontal_wrapped(|ui| {
        ui.strong("rkhs-mrac");
        ui.separator();
        commands.extend(file_menu_ui(ui, file_menu, wb));
        ui.separator();
        time_controls_ui(ui, wb, &mut commands);
        ui.separator();
        let horizon = wb.settings().scenario.horizon_s;
        ui.monospace(format!("t = {:6.2} s / {horizon:.0} s", wb.time_s()));
        ui.separator();
        status_summary_ui(ui, wb);
        ui.separator();
        frame_time_ui(ui, stats);
    });
    commands
}

fn time_controls_ui(ui: &mut egui::Ui, wb: &Workbench, commands: &mut Vec<Command>) {
    let settings = wb.settings();
    let playing = settings.playing;
    if ui
        .button(if playing { "Pause" } else { "Play" })
        .on_hover_text("Space (? lists the keyboard shortcuts)")
        .clicked()
    {
        commands.push(RunControl::SetPlaying(!playing).into());
    }
    if ui.button("Reset").on_hover_text("R").clicked() {
        commands.push(RunControl::Reset.into());
    }
    if ui
        .button("Step")
        .on_hover_text("Advance every run by 10 simulated milliseconds (.)")
        .clicked()
    {
        commands.push(RunControl::Step(super::shortcuts::STEP_S).into());
    }
    let mut speed = settings.speed;
    if field::slider(
        ui,
        "speed",
        egui::Slider::new(&mut speed, SPEED_RANGE)
            .logarithmic(true)
            .text("× real time"),
    )
    .changed()
    {
        commands.push(RunControl::SetSpeed(speed).into());
    }
    let mut loop_runs = settings.loop_runs;
    if ui
        .checkbox(&mut loop_runs, "Loop")
        .on_hover_text("Restart every run when the horizon is reached")
        .changed()
    {
        commands.push(RunControl::SetLoop(loop_runs).into());
    }
}

fn status_summary_ui(ui: &mut egui::Ui, wb: &Workbench) {
    for run in wb.runs() {
        let color = theme::run_color(&run.spec);
        let name = labels::run_label(&run.spec);
        match run.sim.status() {
            Status::Running => ui
                .label(egui::RichText::new(format!("● {name}")).color(color))
                .on_hover_text("running"),
            Status::Finished => ui
                .label(egui::RichText::new(format!("✓ {name}")).color(color))
                .on_hover_text("finished: reached the horizon"),
            Status::Diverged { t_s, reason } => ui
                .label(
                    egui::RichText::new(format!("{name}: diverged at t = {t_s:.3} s"))
                        .color(theme::WARNING),
                )
                .on_hover_text(format!("because {reason}")),
        };
    }
}

fn frame_time_ui(ui: &mut egui::Ui, stats: &FrameStats) {
    let ms = |x: Option<f32>| x.map_or("–".to_owned(), |f| format!("{f:.1}"));
    ui.label(egui::RichText::new(format!("{} ms/frame", ms(stats.frame_ms()))).weak())
        .on_hover_text(format!(
            "Median CPU time per frame; {} ms of it stepping the simulations \
             ({} fixed steps per run last frame).",
            ms(stats.sim_ms()),
            stats.last_steps
        ));
}
