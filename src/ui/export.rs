//! Exports and imports: time series CSV, plots PNG, scenario JSON (export and import), and in the
//! browser a shareable link that encodes the scenario in the URL fragment.
//!
//! (Being implemented; the app already calls these entry points.)

use crate::egui;
use crate::sim::Scenario;
use crate::workbench::{Command, Workbench};

/// State of pending exports/imports (file dialogs, screenshots, uploads) across frames.
#[derive(Default)]
pub struct ExportState {}

impl ExportState {
    /// Called once per frame after drawing: finishes pending work (a screenshot arrived, a file
    /// was picked or uploaded) and returns the commands that result (e.g. a loaded scenario).
    /// `plots_rect` is where the plots were drawn this frame [points].
    pub fn poll(
        &mut self,
        _ctx: &egui::Context,
        _plots_rect: Option<egui::Rect>,
        _wb: &Workbench,
    ) -> Vec<Command> {
        Vec::new()
    }
}

/// The export/import buttons (in the top bar's "File" menu).
pub fn export_menu_ui(_ui: &mut egui::Ui, _state: &mut ExportState, _wb: &Workbench) -> Vec<Command> {
    Vec::new()
}

/// The scenario a shared link carries (web: the URL fragment at start-up; native: none).
pub fn startup_scenario() -> Option<Result<Scenario, String>> {
    None
}
