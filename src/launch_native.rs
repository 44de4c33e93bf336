//! Opens the app in a native window (the binary's `app` subcommand, and no arguments at all).

use rkhs_mrac::app::{AppOptions, RkhsMracApp};
use rkhs_mrac::cli::AppArgs;
use rkhs_mrac::egui;

/// Opens the window with the options `rkhs-mrac app` parsed (clap checked their ranges, see
/// [`rkhs_mrac::cli::AppArgs`]); returns the process exit code (1 if no window opens).
pub fn run(args: &AppArgs) -> i32 {
    let app_options = AppOptions {
        fresh: args.fresh,
        speed: args.speed,
        frame_report_after_s: args.frame_report,
    };
    let mut options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("rkhs-mrac — MRAC + RKHS quadcopter control")
            .with_inner_size([1280.0, 800.0])
            .with_min_inner_size([800.0, 560.0]),
        persist_window: !app_options.fresh,
        ..Default::default()
    };
    if app_options.fresh {
        // A throw-away storage: nothing saved is read (window positions and egui memory included)
        // and the user's real settings are not overwritten.
        options.persistence_path =
            Some(std::env::temp_dir().join(format!("rkhs-mrac-fresh-{}", std::process::id())));
    }
    if args.no_vsync {
        // Presents as fast as frames are made: measures what the app costs, not the display's
        // refresh (Xvfb's fake vertical blank paces presentation at 10 Hz).
        options.wgpu_options.surface.present_mode =
            eframe::egui_wgpu::wgpu::PresentMode::AutoNoVsync;
    }
    let result = eframe::run_native(
        "rkhs-mrac",
        options,
        Box::new(move |cc| Ok(Box::new(RkhsMracApp::new(cc, &app_options)))),
    );
    match result {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("error: cannot open the window: {e}");
            1
        }
    }
}
