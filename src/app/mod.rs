//! The interactive visualiser: one eframe app, native and in the browser (started by the
//! launchers beside `main.rs`).
//!
//! Layout: a top bar (`top_bar`: File menu, play/pause, reset, step, speed, time, status, frame
//! time), the controls on the left, the two 3D views above the linked time plots in the centre,
//! and the comparison table at the bottom. The app owns a [`Workbench`]; widgets return
//! [`Command`]s that are applied once per frame, after drawing. The user's settings and cameras
//! persist as JSON in eframe storage (`persistence`: a file natively, `localStorage` in the
//! browser); simulations are rebuilt, never persisted.

pub mod building;
mod frame_stats;
pub mod persistence;
pub mod shortcuts;
mod top_bar;

pub use frame_stats::FrameStats;

use crate::egui;
use crate::sim::StaticDiagnostics;
use crate::ui::analysis::{AnalysisState, FRAME_BUDGET_S, analysis_ui};
use crate::ui::build_progress::build_progress_ui;
use crate::ui::controls::{ControlsContext, controls_ui};
use crate::ui::file_menu::{FileMenu, clear_startup_link, startup_link};
use crate::ui::notice::notice_ui;
use crate::ui::plot_groups::{PlotGroups, grouped_plots_ui};
use crate::ui::power_map::{PowerMapState, power_map_window};
use crate::ui::view3d::{CenterInteraction, ViewCameras, position_view_ui, velocity_view_ui};
use crate::ui::{metrics_table, theme};
use crate::workbench::{Command, RunControl, Settings, Workbench};
use serde::{Deserialize, Serialize};
use web_time::Instant;

/// The central area's content.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Tab {
    /// 3D views and time plots of the runs.
    #[default]
    Flight,
    /// Sweeps of the thesis's experiments.
    Analysis,
}

/// What survives a restart or a page reload.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct Persisted {
    /// The experiment the user set up.
    pub settings: Settings,
    /// Camera of each 3D view.
    pub cameras: ViewCameras,
    /// The central tab shown.
    pub tab: Tab,
    /// The time-plot groups shown.
    pub plots: PlotGroups,
}

/// How the app is asked to start (the native command line; the browser starts with the defaults).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct AppOptions {
    /// Start from the defaults instead of the saved settings.
    pub fresh: bool,
    /// Simulation speed [× real time] instead of the saved one.
    pub speed: Option<f64>,
    /// Keep the runs flying, print frame statistics after this many seconds and close the window.
    pub frame_report_after_s: Option<f64>,
}

/// The eframe application.
pub struct RkhsMracApp {
    workbench: Workbench,
    cameras: ViewCameras,
    centers: CenterInteraction,
    /// The focused run's static diagnostics and the generation of the model they describe.
    diagnostics: Option<(u64, StaticDiagnostics)>,
    /// Natively, the diagnostics being computed on a worker thread, for that generation.
    #[cfg(not(target_arch = "wasm32"))]
    diagnostics_worker: Option<(u64, std::sync::mpsc::Receiver<StaticDiagnostics>)>,
    /// Drives the runs being built (a worker natively, slices per frame in the browser).
    builder: building::BuildDriver,
    /// In the browser, the diagnostics being computed in slices per frame.
    #[cfg(target_arch = "wasm32")]
    diagnostics_slices: building::DiagnosticsSlices,
    file_menu: FileMenu,
    tab: Tab,
    analysis: AnalysisState,
    power_map: PowerMapState,
    plot_groups: PlotGroups,
    plots_rect: Option<egui::Rect>,
    stats: FrameStats,
    /// `--frame-report S`: print frame statistics after `S` seconds and quit.
    report_after_s: Option<f64>,
    started: Instant,
    last_log: f64,
    styled: bool,
    /// The keyboard shortcut list is shown.
    shortcuts_open: bool,
}

impl RkhsMracApp {
    /// Creates the app: installs the 3D renderer when eframe runs on wgpu, restores the persisted
    /// settings and cameras (unless `options.fresh`), and opens a shared link's scenario.
    pub fn new(cc: &eframe::CreationContext<'_>, options: &AppOptions) -> Self {
        if let Some(rs) = cc.wgpu_render_state.as_ref() {
            crate::render::install(rs);
        }
        // A save that cannot be read is reported with the reason in a notice.
        let saved = cc
            .storage
            .filter(|_| !options.fresh)
            .and_then(persistence::load);
        let (persisted, unreadable) = match saved {
            Some(Ok(persisted)) => (persisted, None),
            Some(Err(why)) => (Persisted::default(), Some(why)),
            None => (Persisted::default(), None),
        };
        let mut app = Self::with_persisted(persisted);
        if let Some(why) = unreadable {
            app.workbench.note_unreadable_settings(&why);
        }
        // A shared link's scenario takes precedence over the saved one; an unusable link leaves
        // a notice that says why. Either way the link is then removed from the address bar, so
        // a reload shows the user's state (saved from here on), not the link's again.
        if let Some(fragment) = startup_link() {
            app.apply(RunControl::LoadLink(fragment));
            if let Some(notice) = app.workbench.notice() {
                // Also in the console (the browser test reads it there; the screen shows it).
                log::info!("start-up notice: {}", notice.text);
            }
            if let Err(why) = clear_startup_link() {
                log::warn!("the shared link stays in the address bar: {why}");
            }
        }
        if let Some(x) = options.speed {
            app.apply(RunControl::SetSpeed(x));
        }
        if let Some(after_s) = options.frame_report_after_s {
            // Measure a steady state: keep the runs flying for the whole report window.
            app.report_after_s = Some(after_s);
            app.apply(RunControl::SetLoop(true));
            app.apply(RunControl::SetPlaying(true));
        }
        app
    }

    /// The app from explicit persisted state (tests; a fresh start uses `Persisted::default()`).
    pub fn with_persisted(persisted: Persisted) -> Self {
        Self {
            workbench: Workbench::new(persisted.settings),
            cameras: persisted.cameras,
            centers: CenterInteraction::default(),
            diagnostics: None,
            #[cfg(not(target_arch = "wasm32"))]
            diagnostics_worker: None,
            builder: building::BuildDriver::default(),
            #[cfg(target_arch = "wasm32")]
            diagnostics_slices: building::DiagnosticsSlices::default(),
            file_menu: FileMenu::default(),
            tab: persisted.tab,
            analysis: AnalysisState::default(),
            power_map: PowerMapState::default(),
            plot_groups: persisted.plots,
            plots_rect: None,
            stats: FrameStats::default(),
            report_after_s: None,
            started: Instant::now(),
            last_log: 0.0,
            styled: false,
            shortcuts_open: false,
        }
    }

    /// The experiment (read-only; change it with [`RkhsMracApp::apply`]).
    pub fn workbench(&self) -> &Workbench {
        &self.workbench
    }

    /// The 3D cameras.
    pub fn cameras(&self) -> &ViewCameras {
        &self.cameras
    }

    /// Screen position [points] of centre `index` of the focused run in the velocity view, as
    /// drawn in the last frame.
    pub fn center_screen_pos(&self, index: usize) -> Option<egui::Pos2> {
        let rect = self.centers.rect?;
        let c = self.workbench.focused()?.sim.centers().get(index)?;
        self.cameras
            .velocity
            .project([c.x as f32, c.y as f32, c.z as f32], rect)
    }

    /// The velocity view's rectangle in the last frame [points].
    pub fn velocity_view_rect(&self) -> Option<egui::Rect> {
        self.centers.rect
    }

    /// The analysis panel's state.
    pub fn analysis(&self) -> &AnalysisState {
        &self.analysis
    }

    /// The central tab shown.
    pub fn tab(&self) -> Tab {
        self.tab
    }

    /// The power-function view's state.
    pub fn power_map(&self) -> &PowerMapState {
        &self.power_map
    }

    /// The time-plot groups shown.
    pub fn plot_groups(&self) -> &PlotGroups {
        &self.plot_groups
    }

    /// Whether the keyboard shortcut list is shown.
    pub fn shortcuts_open(&self) -> bool {
        self.shortcuts_open
    }

    /// Frame statistics.
    pub fn stats(&self) -> &FrameStats {
        &self.stats
    }

    /// Applies a command as if a widget had issued it.
    pub fn apply(&mut self, command: impl Into<Command>) {
        let command = command.into();
        if let Command::Control(RunControl::ApplyPreset(preset)) = &command {
            self.plot_groups = PlotGroups::for_preset(*preset);
        }
        self.workbench.apply(command);
    }

    /// What is persisted now.
    pub fn persisted(&self) -> Persisted {
        Persisted {
            settings: self.workbench.settings().clone(),
            cameras: self.cameras.clone(),
            tab: self.tab,
            plots: self.plot_groups,
        }
    }

    /// Recomputes the focused run's static diagnostics when its model changed (a new generation),
    /// except while a centre is being dragged (each move would recompute the power function over
    /// 9 621 points) or runs are being built (they are about to be replaced). Natively on a worker
    /// thread (the Gram spectrum is `O(N³)`: ≈ 1 s at N = 1000), picked up by a later frame; in
    /// the browser in slices of [`building::frame_budget_s`] per frame.
    fn refresh_diagnostics(&mut self, ctx: &egui::Context, interval_s: f64) {
        if self.current_diagnostics().is_some()
            || self.centers.dragging.is_some()
            || self.workbench.is_building()
        {
            return;
        }
        let Some(run) = self.workbench.focused_mut() else {
            return;
        };
        let generation = run.sim.generation();
        #[cfg(not(target_arch = "wasm32"))]
        let _ = interval_s;
        #[cfg(target_arch = "wasm32")]
        if !self
            .diagnostics_slices
            .drive(&mut run.sim, building::frame_budget_s(interval_s))
        {
            ctx.request_repaint();
            return;
        }
        #[cfg(not(target_arch = "wasm32"))]
        {
            if let Some((g, rx)) = &self.diagnostics_worker
                && *g == generation
            {
                match rx.try_recv() {
                    Ok(d) => {
                        run.sim.set_static_diagnostics(generation, d);
                    }
                    Err(std::sync::mpsc::TryRecvError::Empty) => return,
                    // The worker died (it cannot panic short of a bug): compute them here.
                    Err(std::sync::mpsc::TryRecvError::Disconnected) => {}
                }
                self.diagnostics_worker = None;
            } else if let Some(job) = run.sim.static_diagnostics_job() {
                let (tx, rx) = std::sync::mpsc::channel();
                let ctx = ctx.clone();
                std::thread::spawn(move || {
                    // The app may have moved on (a new model, or closed): nobody waits then.
                    let _ = tx.send(job());
                    ctx.request_repaint();
                });
                self.diagnostics_worker = Some((generation, rx));
                return;
            }
        }
        self.diagnostics = Some((generation, run.sim.static_diagnostics().clone()));
    }

    /// The focused run's static diagnostics, if they describe its current model.
    fn current_diagnostics(&self) -> Option<&StaticDiagnostics> {
        current_diagnostics(&self.workbench, &self.diagnostics)
    }

    /// Steps the runs for the time since the last frame and keeps the frame statistics.
    fn advance(&mut self, ui: &egui::Ui, frame: &eframe::Frame) {
        let (dt, interval) = ui.input(|i| (f64::from(i.stable_dt), i.unstable_dt));
        let t0 = Instant::now();
        let steps = self.workbench.advance_frame(dt);
        let sim_ms = t0.elapsed().as_secs_f32() * 1e3;
        let cpu_ms = frame.info().cpu_usage.map(|s| s * 1e3);
        self.stats.push(cpu_ms, sim_ms, interval * 1e3, steps);
        let s = self.workbench.settings();
        if (s.playing && (self.workbench.any_running() || s.loop_runs))
            || self.report_after_s.is_some()
        {
            ui.ctx().request_repaint();
        }
        let elapsed = self.started.elapsed().as_secs_f64();
        let summary = || self.stats.summary(self.workbench.runs().len(), s.speed);
        if elapsed - self.last_log >= 10.0 {
            self.last_log = elapsed;
            log::info!("frame stats: {}", summary());
        }
        if self.report_after_s.is_some_and(|after| elapsed >= after) {
            println!("frame report after {elapsed:.1} s: {}", summary());
            self.report_after_s = None;
            ui.ctx().send_viewport_cmd(egui::ViewportCommand::Close);
        }
    }

    /// The left panel: the last notice and the controls. Returns whether the notice was dismissed.
    fn controls_panel(&self, ui: &mut egui::Ui, commands: &mut Vec<Command>) -> bool {
        let mut dismiss = false;
        egui::Panel::left("controls")
            .resizable(true)
            .default_size(300.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    build_progress_ui(ui, self.workbench.build_progress());
                    dismiss = notice_ui(ui, self.workbench.notice());
                    let cx = ControlsContext {
                        diagnostics: self.current_diagnostics(),
                    };
                    commands.extend(controls_ui(ui, self.workbench.settings(), &cx));
                });
            });
        dismiss
    }

    /// The bottom panel: the comparison table.
    fn comparison_panel(&self, ui: &mut egui::Ui) {
        egui::Panel::bottom("comparison")
            .resizable(true)
            .default_size(120.0)
            .show(ui, |ui| {
                ui.label(egui::RichText::new("Comparison (SPEC §13 metrics, live)").strong());
                metrics_table::metrics_table_ui(ui, &self.workbench);
            });
    }

    /// The central panel: the tabs and the power-function toggle, then the flight view or the
    /// analysis.
    fn central_panel(&mut self, ui: &mut egui::Ui, commands: &mut Vec<Command>) {
        egui::CentralPanel::default().show(ui, |ui| {
            ui.horizontal(|ui| {
                ui.selectable_value(&mut self.tab, Tab::Flight, "Flight");
                ui.selectable_value(&mut self.tab, Tab::Analysis, "Analysis (sweeps)");
                ui.separator();
                let label = if self.power_map.open {
                    "Hide power function"
                } else {
                    "Power function P_N"
                };
                if ui
                    .button(label)
                    .on_hover_text("Heat map of the power function over a plane of velocity space")
                    .clicked()
                {
                    self.power_map.open = !self.power_map.open;
                }
            });
            match self.tab {
                Tab::Analysis => {
                    analysis_ui(ui, &mut self.analysis);
                    self.plots_rect = Some(ui.min_rect());
                }
                Tab::Flight => self.flight_ui(ui, commands),
            }
        });
    }

    /// The two 3D views side by side above the time plots.
    fn flight_ui(&mut self, ui: &mut egui::Ui, commands: &mut Vec<Command>) {
        let avail = ui.available_size();
        let view_size = egui::vec2(
            ((avail.x - ui.spacing().item_spacing.x) / 2.0).max(120.0),
            (avail.y * 0.5).max(160.0),
        );
        ui.horizontal(|ui| {
            let wb = &self.workbench;
            let cameras = &mut self.cameras;
            position_view_ui(
                ui,
                view_size,
                wb,
                &mut cameras.position,
                &mut cameras.magnifier,
            );
            commands.extend(velocity_view_ui(
                ui,
                view_size,
                wb,
                &mut cameras.velocity,
                &mut self.centers,
            ));
        });
        // The PNG export crops the window screenshot to this rectangle.
        self.plots_rect = Some(grouped_plots_ui(ui, &self.workbench, &mut self.plot_groups));
    }
}

/// The cached diagnostics if they were computed for the focused run's current model (a function
/// of two fields, so a caller can borrow the others mutably meanwhile).
fn current_diagnostics<'a>(
    wb: &Workbench,
    cached: &'a Option<(u64, StaticDiagnostics)>,
) -> Option<&'a StaticDiagnostics> {
    let generation = wb.focused()?.sim.generation();
    cached
        .as_ref()
        .filter(|(g, _)| *g == generation)
        .map(|(_, d)| d)
}

impl eframe::App for RkhsMracApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let t0 = Instant::now();
        if !self.styled {
            // Here rather than in `new` so every way of creating the app (tests too) gets it.
            theme::apply(ui.ctx());
            self.styled = true;
        }
        let keys = shortcuts::read_keys(ui.ctx(), &self.workbench);
        if keys.fit_views {
            self.cameras = ViewCameras::default();
        }
        self.shortcuts_open ^= keys.toggle_overlay;
        let interval_s = ui.input(|i| f64::from(i.unstable_dt));
        self.builder
            .drive(&mut self.workbench, ui.ctx(), interval_s);
        self.advance(ui, frame);
        self.refresh_diagnostics(ui.ctx(), interval_s);
        let mut commands = keys.commands;
        egui::Panel::top("top_bar").show(ui, |ui| {
            commands.extend(top_bar::top_bar_ui(
                ui,
                &self.workbench,
                &mut self.file_menu,
                &self.stats,
            ));
        });
        let dismiss = self.controls_panel(ui, &mut commands);
        self.comparison_panel(ui);
        self.central_panel(ui, &mut commands);
        power_map_window(
            ui.ctx(),
            &mut self.power_map,
            &self.workbench,
            current_diagnostics(&self.workbench, &self.diagnostics),
        );
        shortcuts::overlay_ui(ui.ctx(), &mut self.shortcuts_open);
        if self.analysis.advance(FRAME_BUDGET_S) {
            ui.ctx().request_repaint();
        }
        if dismiss {
            self.workbench.dismiss_notice();
        }
        commands.extend(
            self.file_menu
                .poll(ui.ctx(), self.plots_rect, &self.workbench),
        );
        for c in commands {
            self.apply(c);
        }
        if self.centers.dragging.is_some() {
            self.stats.push_drag(t0.elapsed().as_secs_f32() * 1e3);
        }
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        persistence::store(storage, &self.persisted());
    }

    fn auto_save_interval(&self) -> std::time::Duration {
        std::time::Duration::from_secs(5)
    }
}
