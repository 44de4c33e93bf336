//! Opens the app in a native window (the binary's `app` subcommand, and no arguments at all).

use rkhs_mrac::app::{AppOptions, RkhsMracApp};
use rkhs_mrac::egui;
use rkhs_mrac::workbench::SPEED_RANGE;

/// What the `app` options ask for: the app's own and the window's.
struct Launch {
    app: AppOptions,
    /// Present frames when the display is ready (off: as fast as they are made).
    vsync: bool,
}

/// Reads the `app` options: `--frame-report SECONDS` prints frame-time statistics after that
/// long and exits; `--speed X` sets the simulation speed [× real time]; `--fresh` ignores the
/// saved settings; `--no-vsync` presents without waiting for the display (for frame-time
/// measurements).
fn parse(args: &[String]) -> Result<Launch, String> {
    let mut launch = Launch {
        app: AppOptions::default(),
        vsync: true,
    };
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--frame-report" => match it.next().and_then(|v| v.parse::<f64>().ok()) {
                Some(s) if s > 0.0 => launch.app.frame_report_after_s = Some(s),
                _ => return Err("--frame-report needs a number of seconds > 0".to_owned()),
            },
            "--speed" => match it.next().and_then(|v| v.parse::<f64>().ok()) {
                Some(x) if SPEED_RANGE.contains(&x) => launch.app.speed = Some(x),
                _ => {
                    return Err(format!(
                        "--speed needs a factor in {}..={}",
                        SPEED_RANGE.start(),
                        SPEED_RANGE.end()
                    ));
                }
            },
            "--fresh" => launch.app.fresh = true,
            "--no-vsync" => launch.vsync = false,
            other => {
                return Err(format!(
                    "unknown app option `{other}` (see `rkhs-mrac --help`)"
                ));
            }
        }
    }
    Ok(launch)
}

/// Opens the window; returns the process exit code (2 for a bad option, 1 if no window opens).
pub fn run(args: &[String]) -> i32 {
    let launch = match parse(args) {
        Ok(launch) => launch,
        Err(e) => {
            eprintln!("error: {e}");
            return 2;
        }
    };
    let mut options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("rkhs-mrac — MRAC + RKHS quadcopter control")
            .with_inner_size([1280.0, 800.0])
            .with_min_inner_size([800.0, 560.0]),
        persist_window: !launch.app.fresh,
        ..Default::default()
    };
    if launch.app.fresh {
        // A throw-away storage: nothing saved is read (window positions and egui memory included)
        // and the user's real settings are not overwritten.
        options.persistence_path =
            Some(std::env::temp_dir().join(format!("rkhs-mrac-fresh-{}", std::process::id())));
    }
    if !launch.vsync {
        // Presents as fast as frames are made: measures what the app costs, not the display's
        // refresh (Xvfb's fake vertical blank paces presentation at 10 Hz).
        options.wgpu_options.surface.present_mode =
            eframe::egui_wgpu::wgpu::PresentMode::AutoNoVsync;
    }
    let app_options = launch.app;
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
