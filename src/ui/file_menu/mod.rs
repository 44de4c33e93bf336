//! The File menu: time series CSV, plots PNG, scenario JSON (export and import), and a
//! shareable link that carries the scenario in the URL fragment ([`crate::share`]).
//!
//! What is written is decided without a window in [`crate::files`]; this module runs the menu,
//! the status line, the screenshot of the plots and the import, and the `platform` module knows
//! where the bytes go — a native file dialog, a browser download, the page address.
//! [`FileMenu::receive_import`] needs no window either.
//!
//! The menu's actions finish at once natively (the dialogs block on click). Two finish frames
//! later: the PNG, because the screenshot of a frame arrives after it was painted, and the
//! browser's upload, whose file is read asynchronously. [`FileMenu::poll`] completes them.

pub(crate) mod platform;

use self::platform::{FileKind, HAS_PAGE_ADDRESS, Opened, Outcome, Platform};
use crate::egui;
use crate::egui::containers::menu::{MenuButton, MenuConfig};
use crate::files::png::{self, RgbaImage};
use crate::files::{self, PLOTS_FILE_NAME, SERIES_FILE_NAME};
use crate::share;
use crate::sim::Scenario;
use crate::workbench::{Command, RunControl, Workbench};
use std::sync::{Arc, Mutex, PoisonError};

/// The time series table.
pub const CSV: FileKind = FileKind {
    label: "CSV table",
    extension: "csv",
    mime: "text/csv",
};

/// The plots picture.
pub const PNG: FileKind = FileKind {
    label: "PNG image",
    extension: "png",
    mime: "image/png",
};

/// A scenario file (SPEC §12).
pub const JSON: FileKind = FileKind {
    label: "Scenario (JSON)",
    extension: "json",
    mime: "application/json",
};

/// How long the screenshot of the plots may take before the backend is taken not to support
/// screenshots [s].
pub const SCREENSHOT_TIMEOUT_S: f64 = 5.0;

/// How long the last action's status stays next to the File button [s] (it stays in the menu).
const STATUS_IN_BAR_S: f64 = 10.0;

/// Longest status shown in the top bar [characters]; the menu and the tooltip have all of it.
const BRIEF_CHARS: usize = 44;

/// The last action's result, for the status line.
#[derive(Debug, Clone)]
struct StatusLine {
    text: String,
    /// A few words for the top bar.
    brief: String,
    error: bool,
    /// When it was set (wall clock: a native dialog may have blocked the frame clock meanwhile).
    since: web_time::Instant,
}

type ImageSlot = Arc<Mutex<Option<Arc<egui::ColorImage>>>>;

/// Where the PNG export stands.
#[derive(Debug, Default)]
enum Shot {
    #[default]
    Idle,
    /// Ask for the screenshot at this frame, once the menu that asked has closed.
    Scheduled { frame: u64 },
    /// Asked; the backend fills the slot when the frame is painted.
    Waiting { slot: ImageSlot, since_s: f64 },
}

/// The File menu's state: pending exports, imports and share links (file dialogs, screenshots,
/// uploads) across frames, and the last action's status.
#[derive(Debug, Default)]
pub struct FileMenu {
    platform: Platform,
    status: Option<StatusLine>,
    share_text: Option<String>,
    shot: Shot,
}

impl FileMenu {
    /// Called once per frame after drawing: finishes pending work (a screenshot arrived, a file
    /// was picked or uploaded) and returns the commands that result (e.g. a loaded scenario).
    /// `plots_rect` is where the plots were drawn this frame [points].
    pub fn poll(
        &mut self,
        ctx: &egui::Context,
        plots_rect: Option<egui::Rect>,
        _wb: &Workbench,
    ) -> Vec<Command> {
        let mut commands = Vec::new();
        match self.platform.poll_opened() {
            Some(Ok(picked)) => commands.extend(self.receive_import(&picked.source, &picked.text)),
            Some(Err(e)) => self.set_status(format!("import failed: {e}"), true),
            None => {}
        }
        self.poll_screenshot(ctx, plots_rect);
        commands
    }

    /// The last action's result (what was written where, or the error).
    pub fn status(&self) -> Option<&str> {
        self.status.as_ref().map(|s| s.text.as_str())
    }

    /// Whether the last action failed.
    pub fn status_is_error(&self) -> bool {
        self.status.as_ref().is_some_and(|s| s.error)
    }

    /// The last share link (web: the full address; native: the `#s1=…` fragment).
    pub fn share_text(&self) -> Option<&str> {
        self.share_text.as_deref()
    }

    /// Takes the text of an imported scenario file: a valid scenario becomes
    /// [`RunControl::LoadScenario`]; an invalid one changes nothing and leaves its field-path error
    /// (`rkhs.length_scale: must be > 0, got -1`) in the status line.
    pub fn receive_import(&mut self, source: &str, text: &str) -> Vec<Command> {
        match Scenario::from_json(text) {
            Ok(scenario) => {
                self.set_status_brief(
                    format!("imported {source} (scenario `{}`)", scenario.name),
                    shorten(&format!("imported `{}`", scenario.name), BRIEF_CHARS),
                    false,
                );
                vec![RunControl::LoadScenario(Box::new(scenario)).into()]
            }
            Err(e) => {
                self.set_status_brief(
                    format!("{source} not imported: {e}"),
                    shorten(&format!("not imported: {e}"), BRIEF_CHARS),
                    true,
                );
                Vec::new()
            }
        }
    }

    fn set_status(&mut self, text: String, error: bool) {
        let brief = shorten(&text, BRIEF_CHARS);
        self.set_status_brief(text, brief, error);
    }

    fn set_status_brief(&mut self, text: String, brief: String, error: bool) {
        if error {
            log::warn!("{text}");
        } else {
            log::info!("{text}");
        }
        self.status = Some(StatusLine {
            text,
            brief,
            error,
            since: web_time::Instant::now(),
        });
    }

    fn report_save(&mut self, what: &str, result: Result<Outcome, String>) {
        match result {
            Ok(Outcome::Done { full, brief }) => {
                self.set_status_brief(format!("{what}: {full}"), brief, false);
            }
            Ok(Outcome::Cancelled) => self.set_status(format!("{what}: cancelled"), false),
            Err(e) => self.set_status(format!("{what} failed: {e}"), true),
        }
    }

    fn export_series(&mut self, wb: &Workbench) {
        let csv = files::series_csv(wb.runs());
        let result = self.platform.save(CSV, SERIES_FILE_NAME, csv.as_bytes());
        self.report_save("time series", result);
    }

    fn export_scenario(&mut self, wb: &Workbench) {
        let name = files::scenario_file_name(&wb.settings().scenario);
        let result = self
            .platform
            .save(JSON, &name, files::scenario_json(wb).as_bytes());
        self.report_save("scenario", result);
    }

    fn import(&mut self, ctx: &egui::Context) -> Vec<Command> {
        match self.platform.open(JSON, ctx) {
            Ok(Opened::Now(picked)) => self.receive_import(&picked.source, &picked.text),
            Ok(Opened::Later) => {
                self.set_status("choose a scenario file…".to_owned(), false);
                Vec::new()
            }
            Ok(Opened::Cancelled) => {
                self.set_status("import: cancelled".to_owned(), false);
                Vec::new()
            }
            Err(e) => {
                self.set_status(format!("import failed: {e}"), true);
                Vec::new()
            }
        }
    }

    fn share(&mut self, ctx: &egui::Context, wb: &Workbench) {
        let fragment = match share::encode_fragment(&wb.settings().scenario) {
            Ok(f) => f,
            Err(e) => return self.set_status(format!("share link failed: {e}"), true),
        };
        match self.platform.publish_fragment(&fragment) {
            Ok(Some(url)) => {
                ctx.copy_text(url.clone());
                self.set_status(
                    format!(
                        "share link copied ({} characters); the address bar shows it too",
                        url.len()
                    ),
                    false,
                );
                self.share_text = Some(url);
            }
            Ok(None) => {
                ctx.copy_text(fragment.clone());
                self.set_status(
                    "copied the link fragment: append it to the web app's address".to_owned(),
                    false,
                );
                self.share_text = Some(fragment);
            }
            Err(e) => self.set_status(format!("share link failed: {e}"), true),
        }
    }

    fn schedule_screenshot(&mut self, ctx: &egui::Context) {
        // Two frames: the one that closes the menu, then the one that is captured.
        self.shot = Shot::Scheduled {
            frame: ctx.cumulative_frame_nr() + 2,
        };
        self.set_status("taking a screenshot of the plots…".to_owned(), false);
        ctx.request_repaint();
    }

    fn poll_screenshot(&mut self, ctx: &egui::Context, plots_rect: Option<egui::Rect>) {
        let now = ctx.input(|i| i.time);
        match &self.shot {
            Shot::Idle => {}
            Shot::Scheduled { frame } => {
                if ctx.cumulative_frame_nr() >= *frame {
                    let slot = ImageSlot::default();
                    let filled = Arc::clone(&slot);
                    let repaint = ctx.clone();
                    ctx.request_screenshot(move |image| {
                        *filled.lock().unwrap_or_else(PoisonError::into_inner) = Some(image);
                        repaint.request_repaint();
                    });
                    self.shot = Shot::Waiting { slot, since_s: now };
                } else {
                    ctx.request_repaint();
                }
            }
            Shot::Waiting { slot, since_s } => {
                let image = slot.lock().unwrap_or_else(PoisonError::into_inner).take();
                if let Some(image) = image {
                    self.shot = Shot::Idle;
                    self.save_plots(&image, plots_rect, ctx.pixels_per_point());
                } else if now - since_s > SCREENSHOT_TIMEOUT_S {
                    self.shot = Shot::Idle;
                    self.set_status(
                        format!(
                            "plots not exported: no screenshot arrived within {SCREENSHOT_TIMEOUT_S} s \
                             (this display backend does not support screenshots)"
                        ),
                        true,
                    );
                } else {
                    ctx.request_repaint_after_secs(0.1);
                }
            }
        }
    }

    fn save_plots(
        &mut self,
        image: &egui::ColorImage,
        plots_rect: Option<egui::Rect>,
        pixels_per_point: f32,
    ) {
        let (picture, what) = plots_picture(image, plots_rect, pixels_per_point);
        let result = png::encode(&picture)
            .and_then(|bytes| self.platform.save(PNG, PLOTS_FILE_NAME, &bytes));
        self.report_save(what, result);
    }
}

/// The pixels of a screenshot under `rect` [points], and what they show: the plots, or the whole
/// window when no plot area was reported or it misses the screenshot.
pub fn plots_picture(
    image: &egui::ColorImage,
    rect: Option<egui::Rect>,
    pixels_per_point: f32,
) -> (RgbaImage, &'static str) {
    let whole = RgbaImage {
        size: image.size,
        pixels: image
            .pixels
            .iter()
            .map(|p| p.to_srgba_unmultiplied())
            .collect(),
    };
    let to_px = |p: egui::Pos2| [p.x * pixels_per_point, p.y * pixels_per_point];
    match rect.and_then(|r| png::crop(&whole, to_px(r.min), to_px(r.max))) {
        Some(cropped) => (cropped, "plots"),
        None => (
            whole,
            "plots (whole window: no plot area was reported this frame)",
        ),
    }
}

/// The "File" menu button of the top bar with the export, import and share actions, followed by a
/// short status of the last action for a few seconds.
pub fn file_menu_ui(ui: &mut egui::Ui, state: &mut FileMenu, wb: &Workbench) -> Vec<Command> {
    let mut commands = Vec::new();
    // Clicks inside stay in the menu, so the share link can be selected; actions close it.
    let config = MenuConfig::new().close_behavior(egui::PopupCloseBehavior::CloseOnClickOutside);
    MenuButton::new("File").config(config).ui(ui, |ui| {
        ui.set_min_width(300.0);
        if ui
            .button("Export time series (CSV)…")
            .on_hover_text(
                "Every run's recorded samples, one row per time, SI units in the column names",
            )
            .clicked()
        {
            ui.close();
            state.export_series(wb);
        }
        if ui
            .button("Export plots (PNG)…")
            .on_hover_text("A screenshot of the time plots as they are drawn now")
            .clicked()
        {
            ui.close();
            state.schedule_screenshot(ui.ctx());
        }
        if ui
            .button("Export scenario (JSON)…")
            .on_hover_text("The edited scenario as a complete scenario file")
            .clicked()
        {
            ui.close();
            state.export_scenario(wb);
        }
        if ui
            .button("Import scenario (JSON)…")
            .on_hover_text("Load a scenario file; every run restarts with it")
            .clicked()
        {
            ui.close();
            commands.extend(state.import(ui.ctx()));
        }
        ui.separator();
        share_ui(ui, state, wb);
        if let Some(status) = &state.status {
            ui.separator();
            ui.label(status_text(ui, &status.text, status.error));
        }
    });
    // Nothing next to the button while the plots are captured: it would be in the picture.
    let capturing = !matches!(state.shot, Shot::Idle);
    if let Some(status) = state.status.as_ref().filter(|_| !capturing) {
        let left = STATUS_IN_BAR_S - status.since.elapsed().as_secs_f64();
        if left > 0.0 {
            ui.label(status_text(ui, &status.brief, status.error))
                .on_hover_text(&status.text);
            ui.ctx().request_repaint_after_secs(left as f32);
        }
    }
    commands
}

/// The share button and, once pressed, the link to select and copy.
fn share_ui(ui: &mut egui::Ui, state: &mut FileMenu, wb: &Workbench) {
    let hover = if HAS_PAGE_ADDRESS {
        "Put the scenario into this page's address and copy it: opening the link restores it"
    } else {
        "Copy the `#s1=…` fragment that encodes the scenario: appended to the web app's \
         address it opens this scenario (a native window has no address of its own)"
    };
    let label = if HAS_PAGE_ADDRESS {
        "Copy share link"
    } else {
        "Copy share link (fragment for the web app)"
    };
    if ui.button(label).on_hover_text(hover).clicked() {
        state.share(ui.ctx(), wb);
    }
    if let Some(text) = state.share_text.as_deref() {
        let mut shown = text;
        ui.add(
            egui::TextEdit::singleline(&mut shown)
                .desired_width(f32::INFINITY)
                .font(egui::TextStyle::Monospace),
        );
    }
}

fn status_text(ui: &egui::Ui, text: &str, error: bool) -> egui::RichText {
    let text = egui::RichText::new(text).small();
    if error {
        text.color(crate::ui::theme::WARNING)
    } else {
        text.color(ui.visuals().weak_text_color())
    }
}

/// `text` cut to at most `max_chars` characters, with an ellipsis when cut.
fn shorten(text: &str, max_chars: usize) -> String {
    if text.chars().count() <= max_chars {
        text.to_owned()
    } else {
        let mut s: String = text.chars().take(max_chars.saturating_sub(1)).collect();
        s.push('…');
        s
    }
}

/// The fragment of a shared link the app was opened with (web: the URL fragment at start-up;
/// native: none), for [`Command::LoadLink`].
pub fn startup_link() -> Option<String> {
    platform::startup_fragment()
}

/// Removes the shared link from the page address once it has been applied (or refused), so a
/// reload starts from the user's saved state; natively a no-op.
pub fn clear_startup_link() -> Result<(), String> {
    platform::clear_fragment()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shorten_counts_characters_not_bytes() {
        assert_eq!(shorten("‖e‖ ok", 10), "‖e‖ ok");
        assert_eq!(shorten("‖e‖‖e‖‖e‖", 4), "‖e‖…");
    }
}
