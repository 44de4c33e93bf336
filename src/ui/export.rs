//! Exports and imports: time series CSV, plots PNG, scenario JSON (export and import), and a
//! shareable link that carries the scenario in the URL fragment ([`crate::share`]).
//!
//! Everything that decides *what* is written is a plain function of the workbench
//! ([`series_csv`], [`scenario_json`], [`crop`], [`encode_png`]) or a method of [`ExportState`]
//! that needs no window ([`ExportState::receive_import`]); where the bytes go — a native file
//! dialog, a browser download, the page address — is the `platform` module's business.
//!
//! The menu's actions finish at once natively (the dialogs block on click). Two finish frames
//! later: the PNG, because the screenshot of a frame arrives after it was painted, and the
//! browser's upload, whose file is read asynchronously. [`ExportState::poll`] completes them.

mod platform;

use self::platform::{FileKind, HAS_PAGE_ADDRESS, Opened, Outcome, Platform};
use crate::egui;
use crate::egui::containers::menu::{MenuButton, MenuConfig};
use crate::share;
use crate::sim::Scenario;
use crate::sim::sample::Sample;
use crate::sim::series;
use crate::workbench::{Command, Run, RunControl, RunId, Workbench};
use std::fmt::Write as _;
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

/// Suggested name of the time series file.
pub const SERIES_FILE_NAME: &str = "rkhs-mrac-series.csv";

/// Suggested name of the plots picture.
pub const PLOTS_FILE_NAME: &str = "rkhs-mrac-plots.png";

/// How long the screenshot of the plots may take before the backend is taken not to support
/// screenshots [s].
pub const SCREENSHOT_TIMEOUT_S: f64 = 5.0;

/// How long the last action's status stays next to the File button [s] (it stays in the menu).
const STATUS_IN_BAR_S: f64 = 10.0;

/// Longest status shown in the top bar [characters]; the menu and the tooltip have all of it.
const BRIEF_CHARS: usize = 44;

/// The quantities written for each run, defined once in the core ([`crate::sim::series`]).
pub use crate::sim::series::{Column, RUN_COLUMNS};

/// The header of [`series_csv`]: `t_s`, then `<controller>__<column>` for every run and
/// [`RUN_COLUMNS`] entry (`mrac__e_norm`, `rkhs_cube__r_x_m`, …).
pub fn series_columns(runs: &[Run]) -> Vec<String> {
    let mut names = vec!["t_s".to_owned()];
    for run in runs {
        let prefix = column_prefix(&run.id());
        names.extend(RUN_COLUMNS.iter().map(|c| format!("{prefix}__{}", c.name)));
    }
    names
}

/// A run's id as a column-name prefix: letters, digits and `_` (a label's other characters become
/// `_`), so the header needs no quoting. A plain run's id is its controller's JSON name.
fn column_prefix(id: &RunId) -> String {
    id.as_str()
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect()
}

/// The downsampled histories of `runs` as one CSV table: the header line first, then one row
/// per sample time, oldest first; comma separated, nothing quoted (names and numbers only).
///
/// Design: the runs are joined on the exact sample time `t_s`. Every run of a workbench
/// integrates the same `dt_s` grid from its own `t = 0` and its history keeps the same steps, so
/// in the usual case every row is complete and there is one row per sample. When the histories
/// do not align — a run diverged earlier, or was restarted and has a finer stride than the others
/// — the table has a row for every time any run sampled, and a run without a sample at that time
/// leaves its cells empty (a plain reader sees empty fields, a dataframe reader missing values).
/// One shape for every case keeps the columns the same for every reader.
///
/// Numbers are written in Rust's shortest round-trip form, so they parse back to the identical
/// `f64`.
pub fn series_csv(runs: &[Run]) -> String {
    let histories: Vec<&[Sample]> = runs.iter().map(|r| r.sim.samples()).collect();
    let rows: usize = histories.iter().map(|h| h.len()).max().unwrap_or(0);
    let mut out = String::with_capacity((rows + 1) * (1 + runs.len() * RUN_COLUMNS.len()) * 12);
    out.push_str(&series_columns(runs).join(","));
    out.push('\n');
    let mut next = vec![0usize; histories.len()];
    loop {
        let t = histories
            .iter()
            .zip(&next)
            .filter_map(|(h, &i)| h.get(i).map(|s| s.t_s))
            .min_by(f64::total_cmp);
        let Some(t) = t else { break };
        // Writing to a String cannot fail.
        let _ = write!(out, "{t}");
        for (h, i) in histories.iter().zip(next.iter_mut()) {
            match h.get(*i) {
                Some(s) if s.t_s.total_cmp(&t).is_eq() => {
                    series::write_run_cells(&mut out, s);
                    *i += 1;
                }
                _ => out.extend(std::iter::repeat_n(',', RUN_COLUMNS.len())),
            }
        }
        out.push('\n');
    }
    out
}

/// The edited scenario as a complete, pretty scenario file.
pub fn scenario_json(wb: &Workbench) -> String {
    let mut text = wb.settings().scenario.to_json_pretty();
    text.push('\n');
    text
}

/// A file name for a scenario: its `name` with characters that file systems dislike replaced by
/// `_`, and `.json`.
pub fn scenario_file_name(scenario: &Scenario) -> String {
    let stem: String = scenario
        .name
        .trim()
        .chars()
        .map(|c| {
            if c.is_alphanumeric() || matches!(c, '-' | '_' | '.' | ' ') {
                c
            } else {
                '_'
            }
        })
        .take(100)
        .collect();
    let stem = stem.trim_matches(|c: char| c == '.' || c == ' ');
    if stem.is_empty() {
        "scenario.json".to_owned()
    } else {
        format!("{stem}.json")
    }
}

/// The part of `image` under `rect` [points], at `pixels_per_point`; `None` if the rectangle
/// misses the image or is empty. Edges are rounded outwards to whole pixels.
pub fn crop(
    image: &egui::ColorImage,
    rect: egui::Rect,
    pixels_per_point: f32,
) -> Option<egui::ColorImage> {
    let [w, h] = image.size;
    let to_px = |v: f32, max: usize| -> usize {
        if v.is_finite() {
            (v.max(0.0) as usize).min(max)
        } else {
            0
        }
    };
    let x0 = to_px((rect.min.x * pixels_per_point).floor(), w);
    let y0 = to_px((rect.min.y * pixels_per_point).floor(), h);
    let x1 = to_px((rect.max.x * pixels_per_point).ceil(), w);
    let y1 = to_px((rect.max.y * pixels_per_point).ceil(), h);
    if x1 <= x0 || y1 <= y0 {
        return None;
    }
    let mut pixels = Vec::with_capacity((x1 - x0) * (y1 - y0));
    for y in y0..y1 {
        pixels.extend_from_slice(image.pixels.get(y * w + x0..y * w + x1)?);
    }
    Some(egui::ColorImage::new([x1 - x0, y1 - y0], pixels))
}

/// `image` as an 8-bit RGBA PNG.
pub fn encode_png(image: &egui::ColorImage) -> Result<Vec<u8>, String> {
    let [w, h] = image.size;
    let (Ok(width), Ok(height)) = (u32::try_from(w), u32::try_from(h)) else {
        return Err(format!("image of {w}×{h} pixels is too large for PNG"));
    };
    if image.pixels.len() != w * h {
        return Err(format!(
            "image of {w}×{h} pixels has {} pixels",
            image.pixels.len()
        ));
    }
    let rgba: Vec<u8> = image
        .pixels
        .iter()
        .flat_map(|p| p.to_srgba_unmultiplied())
        .collect();
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, width, height);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder
        .write_header()
        .map_err(|e| format!("PNG encoding failed: {e}"))?;
    writer
        .write_image_data(&rgba)
        .map_err(|e| format!("PNG encoding failed: {e}"))?;
    writer
        .finish()
        .map_err(|e| format!("PNG encoding failed: {e}"))?;
    Ok(bytes)
}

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

/// State of pending exports/imports (file dialogs, screenshots, uploads) across frames.
#[derive(Debug, Default)]
pub struct ExportState {
    platform: Platform,
    status: Option<StatusLine>,
    share_text: Option<String>,
    shot: Shot,
}

impl ExportState {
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
    /// [`Command::LoadScenario`]; an invalid one changes nothing and leaves its field-path error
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
        let csv = series_csv(wb.runs());
        let result = self.platform.save(CSV, SERIES_FILE_NAME, csv.as_bytes());
        self.report_save("time series", result);
    }

    fn export_scenario(&mut self, wb: &Workbench) {
        let name = scenario_file_name(&wb.settings().scenario);
        let result = self
            .platform
            .save(JSON, &name, scenario_json(wb).as_bytes());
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
        let (picture, what) = match plots_rect.and_then(|r| crop(image, r, pixels_per_point)) {
            Some(cropped) => (cropped, "plots"),
            None => (
                image.clone(),
                "plots (whole window: no plot area was reported this frame)",
            ),
        };
        let result =
            encode_png(&picture).and_then(|bytes| self.platform.save(PNG, PLOTS_FILE_NAME, &bytes));
        self.report_save(what, result);
    }
}

/// The export/import buttons (in the top bar's "File" menu), followed by a short status of the
/// last action for a few seconds.
pub fn export_menu_ui(ui: &mut egui::Ui, state: &mut ExportState, wb: &Workbench) -> Vec<Command> {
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

/// The scenario a shared link carries (web: the URL fragment at start-up; native: none).
pub fn startup_scenario() -> Option<Result<Scenario, String>> {
    let fragment = platform::startup_fragment()?;
    Some(share::decode_fragment(&fragment).map_err(|e| e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scenario_file_names_are_safe() {
        let mut s = Scenario::default();
        assert_eq!(scenario_file_name(&s), "default.json");
        s.name = "sine__rkhs_cube".to_owned();
        assert_eq!(scenario_file_name(&s), "sine__rkhs_cube.json");
        s.name = "../../etc/passwd".to_owned();
        assert_eq!(scenario_file_name(&s), "_.._etc_passwd.json");
        s.name = " .. ".to_owned();
        assert_eq!(scenario_file_name(&s), "scenario.json");
        s.name = "a\0b:c".to_owned();
        assert_eq!(scenario_file_name(&s), "a_b_c.json");
    }

    #[test]
    fn shorten_counts_characters_not_bytes() {
        assert_eq!(shorten("‖e‖ ok", 10), "‖e‖ ok");
        assert_eq!(shorten("‖e‖‖e‖‖e‖", 4), "‖e‖…");
    }
}
