//! The interactive visualiser (eframe): placeholder until the UI lands.

use crate::egui;

/// The eframe application.
#[derive(Default)]
pub struct RkhsMracApp;

impl RkhsMracApp {
    /// Creates the app (restores persisted settings).
    pub fn new(_cc: &eframe::CreationContext<'_>) -> Self {
        Self
    }
}

impl eframe::App for RkhsMracApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        egui::CentralPanel::default().show(ui, |ui| {
            ui.label("rkhs-mrac");
        });
    }
}

/// Opens the native window; returns the process exit code.
#[cfg(not(target_arch = "wasm32"))]
pub fn run_native(_args: &[String]) -> i32 {
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("rkhs-mrac")
            .with_inner_size([1280.0, 800.0]),
        ..Default::default()
    };
    match eframe::run_native(
        "rkhs-mrac",
        options,
        Box::new(|cc| Ok(Box::new(RkhsMracApp::new(cc)))),
    ) {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("error: cannot open the window: {e}");
            1
        }
    }
}

/// Starts the app in the page's `<canvas id="the_canvas_id">`; a failure or panic is shown in the
/// page instead of a blank canvas.
#[cfg(target_arch = "wasm32")]
pub fn start_web() {
    use eframe::wasm_bindgen::JsCast as _;
    wasm_bindgen_futures::spawn_local(async {
        let document = web_sys::window().and_then(|w| w.document());
        let Some(document) = document else { return };
        let canvas = document
            .get_element_by_id("the_canvas_id")
            .and_then(|c| c.dyn_into::<web_sys::HtmlCanvasElement>().ok());
        let Some(canvas) = canvas else { return };
        let runner = eframe::WebRunner::new();
        let result = runner
            .start(
                canvas,
                eframe::WebOptions::default(),
                Box::new(|cc| Ok(Box::new(RkhsMracApp::new(cc)))),
            )
            .await;
        if let Some(loading) = document.get_element_by_id("loading_text") {
            match result {
                Ok(()) => loading.remove(),
                Err(e) => loading.set_inner_html(&format!(
                    "<p>The app failed to start:</p><pre>{e:?}</pre>"
                )),
            }
        }
    });
}
