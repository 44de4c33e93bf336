//! The interactive visualiser: one eframe app, native and in the browser.
//!
//! Layout: a top bar (play/pause, reset, step, speed, time, status, frame time), the controls on
//! the left, the two 3D views above the linked time plots in the centre, and the comparison table
//! at the bottom. The app owns a [`Workbench`]; widgets return [`Command`]s that are applied once
//! per frame, after drawing. The user's settings and cameras persist through eframe storage
//! (a file natively, `localStorage` in the browser); simulations are rebuilt, never persisted.

use crate::egui;
use crate::sim::{StaticDiagnostics, Status};
use crate::ui::analysis::{AnalysisState, FRAME_BUDGET_S, analysis_ui};
use crate::ui::controls::{ControlsContext, controls_ui};
use crate::ui::export::{ExportState, export_menu_ui, startup_scenario};
use crate::ui::power_map::{PowerMapState, power_map_window};
use crate::ui::view3d::{CenterInteraction, ViewCameras, position_view_ui, velocity_view_ui};
use crate::ui::{labels, metrics_table, plots, theme};
use crate::workbench::{Command, Level, RunControl, SPEED_RANGE, Settings, Workbench};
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
}

/// Frame-time statistics (medians over the last frames).
#[derive(Debug, Clone, Default)]
pub struct FrameStats {
    frame_ms: Vec<f32>,
    sim_ms: Vec<f32>,
    interval_ms: Vec<f32>,
    steps: Vec<f32>,
    /// Steps each run took in the last frame.
    pub last_steps: u64,
}

impl FrameStats {
    const WINDOW: usize = 120;

    fn push(&mut self, frame_ms: Option<f32>, sim_ms: f32, interval_ms: f32, steps: u64) {
        if let Some(f) = frame_ms {
            self.frame_ms.push(f);
        }
        self.sim_ms.push(sim_ms);
        self.interval_ms.push(interval_ms);
        self.steps.push(steps as f32);
        for v in [
            &mut self.frame_ms,
            &mut self.sim_ms,
            &mut self.interval_ms,
            &mut self.steps,
        ] {
            if v.len() > Self::WINDOW {
                v.remove(0);
            }
        }
        self.last_steps = steps;
    }

    fn median(v: &[f32]) -> Option<f32> {
        let mut s = v.to_vec();
        s.sort_by(f32::total_cmp);
        s.get(s.len() / 2).copied()
    }

    /// Median CPU time of a whole frame [ms] (eframe's measurement).
    pub fn frame_ms(&self) -> Option<f32> {
        Self::median(&self.frame_ms)
    }

    /// Median time spent stepping the simulations per frame [ms].
    pub fn sim_ms(&self) -> Option<f32> {
        Self::median(&self.sim_ms)
    }

    /// Median wall time between frames [ms] (1000 / fps).
    pub fn interval_ms(&self) -> Option<f32> {
        Self::median(&self.interval_ms)
    }

    /// Median fixed steps per run per frame.
    pub fn steps(&self) -> Option<f32> {
        Self::median(&self.steps)
    }

    /// One line for logs and the `--frame-report` output.
    pub fn summary(&self, runs: usize, speed: f64) -> String {
        let f = |x: Option<f32>| x.map_or("–".to_owned(), |v| format!("{v:.2}"));
        format!(
            "median frame CPU {} ms, frame interval {} ms, simulation {} ms/frame, {} steps/run/frame, {runs} runs at {speed}× real time",
            f(self.frame_ms()),
            f(self.interval_ms()),
            f(self.sim_ms()),
            f(self.steps()),
        )
    }
}

/// The eframe application.
pub struct RkhsMracApp {
    workbench: Workbench,
    cameras: ViewCameras,
    centers: CenterInteraction,
    /// The focused run's static diagnostics and the generation of the model they describe.
    diagnostics: Option<(u64, StaticDiagnostics)>,
    io: ExportState,
    tab: Tab,
    analysis: AnalysisState,
    power_map: PowerMapState,
    plots_rect: Option<egui::Rect>,
    stats: FrameStats,
    /// Native `--frame-report S`: print frame statistics after `S` seconds and quit.
    report_after_s: Option<f64>,
    started: Instant,
    last_log: f64,
    styled: bool,
}

impl RkhsMracApp {
    /// Creates the app, restoring the persisted settings and cameras, and installs the 3D
    /// renderer when eframe runs on wgpu.
    pub fn new(cc: &eframe::CreationContext<'_>) -> Self {
        if let Some(rs) = cc.wgpu_render_state.as_ref() {
            crate::render::install(rs);
        }
        let persisted: Persisted = cc
            .storage
            .and_then(|s| eframe::get_value(s, eframe::APP_KEY))
            .unwrap_or_default();
        let mut app = Self::with_persisted(persisted);
        // A shared link's scenario takes precedence over the saved one.
        match startup_scenario() {
            Some(Ok(scenario)) => app.apply(RunControl::LoadScenario(Box::new(scenario))),
            Some(Err(e)) => log::warn!("the shared link's scenario is unusable: {e}"),
            None => {}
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
            io: ExportState::default(),
            tab: persisted.tab,
            analysis: AnalysisState::default(),
            power_map: PowerMapState::default(),
            plots_rect: None,
            stats: FrameStats::default(),
            report_after_s: None,
            started: Instant::now(),
            last_log: 0.0,
            styled: false,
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

    /// Frame statistics.
    pub fn stats(&self) -> &FrameStats {
        &self.stats
    }

    /// Applies a command as if a widget had issued it.
    pub fn apply(&mut self, command: impl Into<Command>) {
        self.workbench.apply(command);
    }

    /// What is persisted now.
    pub fn persisted(&self) -> Persisted {
        Persisted {
            settings: self.workbench.settings().clone(),
            cameras: self.cameras.clone(),
            tab: self.tab,
        }
    }

    /// Recomputes the focused run's static diagnostics when its model changed (a new generation),
    /// except while a centre is being dragged (each move would recompute the power function over
    /// 9 621 points).
    fn refresh_diagnostics(&mut self) {
        if self.current_diagnostics().is_some() || self.centers.dragging.is_some() {
            return;
        }
        if let Some(run) = self.workbench.focused_mut() {
            let generation = run.sim.generation();
            self.diagnostics = Some((generation, run.sim.static_diagnostics().clone()));
        }
    }

    /// The focused run's static diagnostics, if they describe its current model.
    fn current_diagnostics(&self) -> Option<&StaticDiagnostics> {
        current_diagnostics(&self.workbench, &self.diagnostics)
    }

    fn top_bar_ui(&mut self, ui: &mut egui::Ui, commands: &mut Vec<Command>) {
        ui.horizontal_wrapped(|ui| {
            ui.strong("rkhs-mrac");
            ui.separator();
            commands.extend(export_menu_ui(ui, &mut self.io, &self.workbench));
            ui.separator();
            let playing = self.workbench.settings().playing;
            if ui.button(if playing { "Pause" } else { "Play" }).clicked() {
                commands.push(RunControl::SetPlaying(!playing).into());
            }
            if ui.button("Reset").clicked() {
                commands.push(RunControl::Reset.into());
            }
            if ui
                .button("Step")
                .on_hover_text("Advance every run by 10 simulated milliseconds")
                .clicked()
            {
                commands.push(RunControl::Step(0.01).into());
            }
            let mut speed = self.workbench.settings().speed;
            if ui
                .add(
                    egui::Slider::new(&mut speed, SPEED_RANGE)
                        .logarithmic(true)
                        .text("× real time"),
                )
                .changed()
            {
                commands.push(RunControl::SetSpeed(speed).into());
            }
            let mut loop_runs = self.workbench.settings().loop_runs;
            if ui
                .checkbox(&mut loop_runs, "Loop")
                .on_hover_text("Restart every run when the horizon is reached")
                .changed()
            {
                commands.push(RunControl::SetLoop(loop_runs).into());
            }
            ui.separator();
            let horizon = self.workbench.settings().scenario.horizon_s;
            ui.monospace(format!(
                "t = {:6.2} s / {horizon:.0} s",
                self.workbench.time_s()
            ));
            ui.separator();
            status_summary_ui(ui, &self.workbench);
            ui.separator();
            let frame = self
                .stats
                .frame_ms()
                .map_or("–".to_owned(), |f| format!("{f:.1}"));
            let sim = self
                .stats
                .sim_ms()
                .map_or("–".to_owned(), |f| format!("{f:.1}"));
            ui.label(egui::RichText::new(format!("{frame} ms/frame")).weak())
                .on_hover_text(format!(
                    "Median CPU time per frame; {sim} ms of it stepping the simulations \
                     ({} fixed steps per run last frame).",
                    self.stats.last_steps
                ));
        });
    }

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
        if elapsed - self.last_log >= 10.0 {
            self.last_log = elapsed;
            let s = &self.workbench.settings();
            log::info!(
                "frame stats: {}",
                self.stats.summary(self.workbench.runs().len(), s.speed)
            );
        }
        if let Some(after) = self.report_after_s
            && elapsed >= after
        {
            {
                let s = self.workbench.settings();
                println!(
                    "frame report after {elapsed:.1} s: {}",
                    self.stats.summary(self.workbench.runs().len(), s.speed)
                );
                self.report_after_s = None;
                ui.ctx().send_viewport_cmd(egui::ViewportCommand::Close);
            }
        }
    }
}

/// The cached diagnostics if they were computed for the focused run's current model.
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

fn notice_ui(ui: &mut egui::Ui, wb: &Workbench) -> bool {
    let Some(n) = wb.notice() else { return false };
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

impl eframe::App for RkhsMracApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        if !self.styled {
            // Here rather than in `new` so every way of creating the app (tests too) gets it.
            theme::apply(ui.ctx());
            self.styled = true;
        }
        self.advance(ui, frame);
        self.refresh_diagnostics();
        let mut commands = Vec::new();

        egui::Panel::top("top_bar").show(ui, |ui| self.top_bar_ui(ui, &mut commands));

        let mut dismiss = false;
        egui::Panel::left("controls")
            .resizable(true)
            .default_size(300.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    dismiss = notice_ui(ui, &self.workbench);
                    let cx = ControlsContext {
                        diagnostics: self.current_diagnostics(),
                    };
                    commands.extend(controls_ui(ui, self.workbench.settings(), &cx));
                });
            });

        egui::Panel::bottom("comparison")
            .resizable(true)
            .default_size(120.0)
            .show(ui, |ui| {
                ui.label(egui::RichText::new("Comparison (SPEC §13 metrics, live)").strong());
                metrics_table::metrics_table_ui(ui, &self.workbench);
            });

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
            if self.tab == Tab::Analysis {
                analysis_ui(ui, &mut self.analysis);
                self.plots_rect = Some(ui.min_rect());
                return;
            }
            let avail = ui.available_size();
            let view_h = (avail.y * 0.5).max(160.0);
            let view_w = ((avail.x - ui.spacing().item_spacing.x) / 2.0).max(120.0);
            ui.horizontal(|ui| {
                position_view_ui(
                    ui,
                    egui::vec2(view_w, view_h),
                    &self.workbench,
                    &mut self.cameras.position,
                );
                commands.extend(velocity_view_ui(
                    ui,
                    egui::vec2(view_w, view_h),
                    &self.workbench,
                    &mut self.cameras.velocity,
                    &mut self.centers,
                ));
            });
            let plots = egui::ScrollArea::vertical()
                .id_salt("plots")
                .show(ui, |ui| {
                    let plot_h = ((ui.available_height() - 16.0) / 3.0).clamp(90.0, 220.0);
                    let wb = &self.workbench;
                    ui.columns(2, |cols| {
                        plots::error_plot(&mut cols[0], wb, plot_h);
                        plots::gains_plot(&mut cols[1], wb, plot_h);
                        plots::rate_error_plot(&mut cols[0], wb, plot_h);
                        plots::disturbance_plot(&mut cols[1], wb, plot_h);
                        plots::position_plot(&mut cols[0], wb, 0, plot_h / 1.5);
                        plots::position_plot(&mut cols[1], wb, 1, plot_h / 1.5);
                        plots::position_plot(&mut cols[0], wb, 2, plot_h / 1.5);
                    });
                });
            // The PNG export crops the window screenshot to this rectangle.
            self.plots_rect = Some(plots.inner_rect);
        });

        power_map_window(
            ui.ctx(),
            &mut self.power_map,
            &self.workbench,
            current_diagnostics(&self.workbench, &self.diagnostics),
        );
        if self.analysis.advance(FRAME_BUDGET_S) {
            ui.ctx().request_repaint();
        }
        if dismiss {
            self.workbench.dismiss_notice();
        }
        commands.extend(self.io.poll(ui.ctx(), self.plots_rect, &self.workbench));
        for c in commands {
            self.apply(c);
        }
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, eframe::APP_KEY, &self.persisted());
    }

    fn auto_save_interval(&self) -> std::time::Duration {
        std::time::Duration::from_secs(5)
    }
}

/// Opens the native window; returns the process exit code.
///
/// Options: `--frame-report SECONDS` prints frame-time statistics after that long and exits;
/// `--speed X` sets the simulation speed [× real time]; `--fresh` ignores the saved settings;
/// `--no-vsync` presents without waiting for the display (for frame-time measurements).
#[cfg(not(target_arch = "wasm32"))]
pub fn run_native(args: &[String]) -> i32 {
    let mut report_after_s = None;
    let mut speed = None;
    let mut fresh = false;
    let mut vsync = true;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--frame-report" => match it.next().and_then(|v| v.parse::<f64>().ok()) {
                Some(s) if s > 0.0 => report_after_s = Some(s),
                _ => {
                    eprintln!("error: --frame-report needs a number of seconds > 0");
                    return 2;
                }
            },
            "--speed" => match it.next().and_then(|v| v.parse::<f64>().ok()) {
                Some(x) if SPEED_RANGE.contains(&x) => speed = Some(x),
                _ => {
                    eprintln!(
                        "error: --speed needs a factor in {}..={}",
                        SPEED_RANGE.start(),
                        SPEED_RANGE.end()
                    );
                    return 2;
                }
            },
            "--fresh" => fresh = true,
            "--no-vsync" => vsync = false,
            other => {
                eprintln!("error: unknown app option `{other}` (see `rkhs-mrac --help`)");
                return 2;
            }
        }
    }
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("rkhs-mrac — MRAC + RKHS quadcopter control")
            .with_inner_size([1280.0, 800.0])
            .with_min_inner_size([800.0, 560.0]),
        persist_window: !fresh,
        ..Default::default()
    };
    let mut options = options;
    if fresh {
        // A throw-away storage: nothing saved is read (window positions and egui memory included)
        // and the user's real settings are not overwritten.
        options.persistence_path =
            Some(std::env::temp_dir().join(format!("rkhs-mrac-fresh-{}", std::process::id())));
    }
    if !vsync {
        // Presents as fast as frames are made: measures what the app costs, not the display's
        // refresh (Xvfb's fake vertical blank paces presentation at 10 Hz).
        options.wgpu_options.surface.present_mode =
            eframe::egui_wgpu::wgpu::PresentMode::AutoNoVsync;
    }
    let result = eframe::run_native(
        "rkhs-mrac",
        options,
        Box::new(move |cc| {
            let mut app = if fresh {
                if let Some(rs) = cc.wgpu_render_state.as_ref() {
                    crate::render::install(rs);
                }
                RkhsMracApp::with_persisted(Persisted::default())
            } else {
                RkhsMracApp::new(cc)
            };
            app.report_after_s = report_after_s;
            if let Some(x) = speed {
                app.apply(RunControl::SetSpeed(x));
            }
            if report_after_s.is_some() {
                // Measure a steady state: keep the runs flying for the whole report window.
                app.apply(RunControl::SetLoop(true));
                app.apply(RunControl::SetPlaying(true));
            }
            Ok(Box::new(app))
        }),
    );
    match result {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("error: cannot open the window: {e}");
            1
        }
    }
}

/// Starts the app in the page's `<canvas id="the_canvas_id">`; a failure is shown in the page
/// (`#loading_text`) instead of a blank canvas.
#[cfg(target_arch = "wasm32")]
pub fn start_web() {
    use eframe::wasm_bindgen::JsCast as _;
    eframe::WebLogger::init(log::LevelFilter::Info).ok();
    wasm_bindgen_futures::spawn_local(async {
        let document = web_sys::window().and_then(|w| w.document());
        let Some(document) = document else { return };
        let canvas = document
            .get_element_by_id("the_canvas_id")
            .and_then(|c| c.dyn_into::<web_sys::HtmlCanvasElement>().ok());
        let say = |text: &str| {
            if let Some(loading) = document.get_element_by_id("loading_text") {
                loading.set_text_content(Some(text));
            }
        };
        let Some(canvas) = canvas else {
            say("The app failed to start: the page has no <canvas id=\"the_canvas_id\">.");
            return;
        };
        let runner = eframe::WebRunner::new();
        let result = runner
            .start(
                canvas,
                eframe::WebOptions::default(),
                Box::new(|cc| Ok(Box::new(RkhsMracApp::new(cc)))),
            )
            .await;
        match result {
            Ok(()) => {
                if let Some(loading) = document.get_element_by_id("loading_text") {
                    loading.remove();
                }
            }
            Err(e) => say(&format!("The app failed to start: {e:?}")),
        }
    });
}
