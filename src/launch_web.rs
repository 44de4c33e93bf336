//! Starts the app in the page's `<canvas id="the_canvas_id">` (the wasm32 build, via trunk); a
//! failure is shown in the page (`#loading_text`) instead of a blank canvas, and the panic page's
//! "Clear saved settings and reload" button (`#reset_button`) is told which storage keys to clear.

use eframe::wasm_bindgen::JsCast as _;
use rkhs_mrac::app::{AppOptions, RkhsMracApp};

/// Starts the app; returns at once, the app runs in the browser's event loop.
pub fn start() {
    eframe::WebLogger::init(log::LevelFilter::Info).ok();
    wasm_bindgen_futures::spawn_local(async {
        let document = web_sys::window().and_then(|w| w.document());
        let Some(document) = document else { return };
        if let Some(button) = document.get_element_by_id("reset_button") {
            // The app's settings (JSON, `persistence::SETTINGS_KEY`), an earlier version's RON
            // settings under eframe's `APP_KEY`, and egui's memory, which eframe keeps under
            // "egui_memory_ron" when its persistence feature is on (not exported).
            let keys = format!(
                "{} {} egui_memory_ron",
                rkhs_mrac::app::persistence::SETTINGS_KEY,
                eframe::APP_KEY
            );
            button.set_attribute("data-storage-keys", &keys).ok();
        }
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
                Box::new(|cc| Ok(Box::new(RkhsMracApp::new(cc, &AppOptions::default())))),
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
