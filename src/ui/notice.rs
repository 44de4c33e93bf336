//! The workbench's last notice, at the top of the controls, with a button that dismisses it.

use super::theme;
use crate::egui;
use crate::workbench::{Level, Notice};

/// Draws `notice` if there is one; returns whether the user dismissed it.
pub fn notice_ui(ui: &mut egui::Ui, notice: Option<&Notice>) -> bool {
    let Some(n) = notice else { return false };
    let color = match n.level {
        Level::Info => ui.visuals().text_color(),
        Level::Warning => theme::WARNING,
    };
    let mut dismiss = false;
    egui::Frame::group(ui.style()).show(ui, |ui| {
        ui.horizontal_wrapped(|ui| {
            ui.label(egui::RichText::new(&n.text).color(color));
            dismiss = ui.small_button("✕").clicked();
        });
    });
    dismiss
}
