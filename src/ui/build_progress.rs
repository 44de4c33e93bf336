//! The progress indicator of runs being built off the frame (large Gram matrices,
//! [`crate::workbench::pending`]), at the top of the controls while a build is pending.

use super::{labels, theme};
use crate::egui;
use crate::workbench::BuildProgress;

/// Draws the progress of the pending build, if there is one: what is built on a line of its own
/// (it wraps in a narrow panel), then the bar with the size and the fraction, which must stay
/// readable at the panel's narrowest.
pub fn build_progress_ui(ui: &mut egui::Ui, progress: Option<BuildProgress>) {
    let Some(p) = progress else { return };
    ui.label(labels::build_label(p.kind))
        .on_hover_text(labels::BUILD_HINT);
    ui.add(
        egui::ProgressBar::new(p.fraction as f32)
            .text(labels::build_progress_text(&p))
            .fill(theme::BUILD_PROGRESS),
    )
    .on_hover_text(labels::BUILD_HINT);
}
