//! Exports and imports, headless (no window, no GPU, no file dialog): what the File menu writes
//! must read back as what the app holds.
//!
//! * The time series CSV parses with a plain split-based reader: the comment line (scenario,
//!   `dt_s`, stride), the documented header (`t_s`, then `<controller>__<quantity>` with SI unit
//!   suffixes when several runs are shown), one row per history sample, and every
//!   number equal to the recorded value. Equality is exact, not within a tolerance, because the
//!   CSV writes each `f64` in its shortest round-trip form.
//! * Runs whose histories do not align (one restarted) still give one rectangular table, the
//!   missing samples as empty cells, as documented on `series_csv`.
//! * The scenario JSON re-imports to the same scenario (`==`), and a share link restores it.
//! * An invalid imported file issues no command and leaves the field-path error in the status.
//! * The PNG crop takes the pixels under a rectangle (the plots, given in points, at the screen's
//!   pixels per point), and the encoder's output decodes to those pixels.

use rkhs_mrac::egui;
use rkhs_mrac::files::png::{self as png_file, RgbaImage};
use rkhs_mrac::files::series_csv::RUN_COLUMNS;
use rkhs_mrac::files::{scenario_json, series_columns, series_csv};
use rkhs_mrac::share;
use rkhs_mrac::sim::ControllerKind;
use rkhs_mrac::sim::sample::Sample;
use rkhs_mrac::ui::file_menu::{self, FileMenu};
use rkhs_mrac::workbench::{RunControl, RunId, RunSpec, ScenarioEdit, Settings, Workbench};

/// A tiny CSV reader: the comment line, then header names and rows of cells, nothing quoted.
fn read_csv(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut lines = text.lines();
    let comment = lines.next().expect("a comment line");
    assert!(
        comment.starts_with("# rkhs-mrac series: scenario=")
            && comment.contains(", dt_s=0.001, stride="),
        "{comment}"
    );
    let header = lines
        .next()
        .expect("a header line")
        .split(',')
        .map(str::to_owned)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(str::to_owned).collect())
        .collect();
    (header, rows)
}

fn number(cell: &str, what: &str) -> f64 {
    cell.parse()
        .unwrap_or_else(|e| panic!("{what}: `{cell}` is not a number ({e})"))
}

fn stepped_workbench(seconds: f64) -> Workbench {
    let mut wb = Workbench::new(Settings::default());
    wb.apply(RunControl::SetPlaying(false));
    wb.apply(RunControl::Step(seconds));
    wb
}

#[test]
fn csv_round_trips_every_history_sample() {
    let wb = stepped_workbench(0.5);
    let runs = wb.runs();
    let kinds: Vec<_> = runs.iter().map(|r| r.kind()).collect();
    assert_eq!(
        kinds,
        [
            ControllerKind::Mrac,
            ControllerKind::RkhsCube,
            ControllerKind::RkhsTorus
        ]
    );
    let (header, rows) = read_csv(&series_csv(runs));

    assert_eq!(header, series_columns(runs));
    assert_eq!(header[0], "t_s");
    assert_eq!(header.len(), 1 + runs.len() * RUN_COLUMNS.len());
    for name in [
        "mrac__e_norm",
        "mrac__e_rot_norm_radps",
        "rkhs_cube__r_x_m",
        "rkhs_cube__r_ref_z_m",
        "rkhs_torus__r_user_y_m",
        "mrac__v_z_mps",
        "rkhs_cube__roll_rad",
        "rkhs_torus__thrust_n",
        "mrac__disturbance_n",
        "rkhs_cube__adapt",
        "rkhs_cube__adapt_rot",
        "rkhs_torus__norm_theta_n",
        "mrac__norm_theta_rot",
    ] {
        assert!(
            header.iter().any(|h| h == name),
            "{name} missing: {header:?}"
        );
    }
    // Every quantity but the dimensionless ones names its SI unit.
    let unitless = [
        "e_norm",
        "adapt",
        "adapt_rot",
        "thrust_saturated",
        "torque_saturated",
        "n_centers",
    ];
    for c in RUN_COLUMNS {
        let has_unit = ["_m", "_mps", "_rad", "_radps", "_n", "_nm"]
            .iter()
            .any(|u| c.name.ends_with(u));
        assert!(
            has_unit || unitless.contains(&c.name) || c.name.starts_with("norm_"),
            "{} has no unit suffix",
            c.name
        );
    }

    let samples: Vec<&[Sample]> = runs.iter().map(|r| r.sim.samples()).collect();
    let n = samples[0].len();
    assert!(n > 400, "0.5 s at 1 ms keeps every step: {n} samples");
    assert!(samples.iter().all(|s| s.len() == n), "aligned histories");
    assert_eq!(rows.len(), n, "one row per sample");
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row.len(), header.len(), "row {k} has {} cells", row.len());
        let t = number(&row[0], "t_s");
        assert_eq!(t, samples[0][k].t_s, "row {k}: t_s");
        for (j, run) in samples.iter().enumerate() {
            let s = &run[k];
            assert_eq!(s.t_s, t, "run {j} sampled at the same time");
            for (c, col) in RUN_COLUMNS.iter().enumerate() {
                let at = 1 + j * RUN_COLUMNS.len() + c;
                let got = number(&row[at], &header[at]);
                let want = (col.value)(s);
                assert!(
                    got == want || (got.is_nan() && want.is_nan()),
                    "row {k}, {}: CSV {got} vs history {want}",
                    header[at]
                );
            }
        }
    }
    // The values are the run's, not placeholders: the vehicle has moved and the gains adapted.
    let last = samples[1].last().expect("samples");
    assert!(last.position_m.norm() > 0.0 && last.gains.kx > 0.0);
}

#[test]
fn csv_of_misaligned_runs_leaves_the_missing_samples_empty() {
    let mut wb = stepped_workbench(0.5);
    // A new cube size restarts only the cube run at t = 0.
    wb.apply(ScenarioEdit::Cube {
        n_per_axis: 2,
        spacing: 0.8,
    });
    wb.apply(RunControl::Step(0.2));
    let runs = wb.runs();
    let lens: Vec<_> = runs.iter().map(|r| r.sim.samples().len()).collect();
    assert!(lens[1] < lens[0], "cube restarted: {lens:?}");
    let (header, rows) = read_csv(&series_csv(runs));
    assert_eq!(
        rows.len(),
        lens[0],
        "the cube's times are a subset of the others'"
    );
    let width = RUN_COLUMNS.len();
    let cube = 1 + width..1 + 2 * width;
    let mut empty_rows = 0;
    for row in &rows {
        assert_eq!(row.len(), header.len(), "rectangular table");
        let cells = &row[cube.clone()];
        if cells.iter().all(String::is_empty) {
            empty_rows += 1;
        } else {
            assert!(cells.iter().all(|c| c.parse::<f64>().is_ok()), "{cells:?}");
        }
        assert!(!row[1].is_empty(), "mrac has every row");
    }
    assert_eq!(empty_rows, lens[0] - lens[1]);
}

#[test]
fn exported_scenario_json_reimports_to_the_same_scenario() {
    let mut wb = stepped_workbench(0.1);
    wb.apply(ScenarioEdit::LengthScale(0.1 + 0.2));
    wb.apply(ScenarioEdit::DeadZone(0.05));
    let mut state = FileMenu::default();
    let commands = state.receive_import("exported.json", &scenario_json(&wb));
    assert_eq!(
        commands,
        [RunControl::LoadScenario(Box::new(wb.settings().scenario.clone())).into()]
    );
    assert!(!state.status_is_error());
    assert!(
        state
            .status()
            .is_some_and(|s| s.contains("imported exported.json"))
    );
}

#[test]
fn share_link_restores_the_scenario() {
    let mut wb = stepped_workbench(0.1);
    wb.apply(ScenarioEdit::DisturbanceAmplitude(0.45));
    wb.apply(RunControl::SetFocus(RunSpec::plain(
        ControllerKind::RkhsCube,
    )));
    wb.apply(RunControl::MoveCenter {
        index: 3,
        position: [0.1, -0.2, 0.3],
    });
    let scenario = &wb.settings().scenario;
    assert_eq!(scenario.rkhs.custom.centers.len(), 27);
    let fragment = share::encode_fragment(scenario).expect("encodes");
    assert!(fragment.starts_with("#s1="), "{fragment}");
    let url = share::share_url("https://example.org/rkhs-mrac/", scenario).expect("encodes");
    let restored =
        share::decode_fragment(url.split_once('#').expect("fragment").1).expect("decodes");
    assert_eq!(&restored, scenario);
    // A native build opens no link.
    assert!(file_menu::startup_link().is_none());
}

#[test]
fn invalid_import_changes_nothing_and_names_the_field() {
    let mut state = FileMenu::default();
    let commands = state.receive_import("bad.json", r#"{"rkhs": {"length_scale": -1}}"#);
    assert!(commands.is_empty(), "{commands:?}");
    assert!(state.status_is_error());
    let status = state.status().expect("a status");
    assert!(
        status.contains("rkhs.length_scale: must be > 0, got -1"),
        "{status}"
    );

    let commands = state.receive_import("broken.json", r#"{"rkhs": {"length_scale": "#);
    assert!(commands.is_empty());
    let status = state.status().expect("a status");
    assert!(
        status.starts_with("broken.json not imported: ") && status.contains("EOF"),
        "{status}"
    );

    let commands = state.receive_import("typo.json", r#"{"outer_loop": {"dead_zoen": 1}}"#);
    assert!(commands.is_empty());
    assert!(
        state
            .status()
            .is_some_and(|s| s.contains("outer_loop.dead_zoen: unknown field")),
        "{:?}",
        state.status()
    );
}

#[test]
fn png_crop_takes_the_pixels_under_the_rectangle() {
    // 20 × 10 pixels whose colour encodes their position.
    let (w, h) = (20usize, 10usize);
    let image = RgbaImage {
        size: [w, h],
        pixels: (0..w * h)
            .map(|i| [(i % w) as u8 * 10, (i / w) as u8 * 20, 7, 255])
            .collect(),
    };
    // Pixels (4, 6)–(14, 9.2): x 4..14, y 6..10 (rounded outwards).
    let cropped = png_file::crop(&image, [4.0, 6.0], [14.0, 9.2]).expect("inside");
    assert_eq!(cropped.size, [10, 4]);
    assert_eq!(cropped.pixels[0], image.pixels[6 * w + 4]);
    assert_eq!(cropped.pixels[10 * 4 - 1], image.pixels[9 * w + 13]);
    // Partly outside: clipped to the image; wholly outside: nothing.
    let big = png_file::crop(&image, [-5.0, -5.0], [500.0, 500.0]).expect("overlaps");
    assert_eq!(big.size, [w, h]);
    assert!(png_file::crop(&image, [50.0, 0.0], [60.0, 5.0]).is_none());

    let bytes = png_file::encode(&cropped).expect("encodes");
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = decoder.read_info().expect("a PNG");
    let mut buf = vec![0; reader.output_buffer_size().expect("size")];
    let info = reader.next_frame(&mut buf).expect("a frame");
    assert_eq!((info.width, info.height), (10, 4));
    assert_eq!(info.color_type, png::ColorType::Rgba);
    let decoded: Vec<[u8; 4]> = buf[..info.buffer_size()]
        .chunks_exact(4)
        .map(|p| [p[0], p[1], p[2], p[3]])
        .collect();
    assert_eq!(decoded, cropped.pixels);
}

#[test]
fn the_plots_picture_is_the_screenshot_under_the_plots_in_points() {
    // 20 × 10 pixels at 2 pixels per point; a half-transparent colour so the un-premultiplying
    // of egui's colours shows.
    let (w, h) = (20usize, 10usize);
    let pixels = (0..w * h)
        .map(|i| {
            egui::Color32::from_rgba_unmultiplied((i % w) as u8 * 10, (i / w) as u8 * 20, 7, 128)
        })
        .collect();
    let shot = egui::ColorImage::new([w, h], pixels);
    // Points (2, 3)–(7, 4.6) at 2 pixels per point: pixels x 4..14, y 6..10 (rounded outwards).
    let rect = egui::Rect::from_min_max(egui::pos2(2.0, 3.0), egui::pos2(7.0, 4.6));
    let (picture, what) = file_menu::plots_picture(&shot, Some(rect), 2.0);
    assert_eq!(what, "plots");
    assert_eq!(picture.size, [10, 4]);
    assert_eq!(
        picture.pixels[0],
        shot.pixels[6 * w + 4].to_srgba_unmultiplied()
    );
    // No plot area, or one off the screenshot: the whole window.
    let away = egui::Rect::from_min_max(egui::pos2(50.0, 0.0), egui::pos2(60.0, 5.0));
    for rect in [None, Some(away)] {
        let (picture, what) = file_menu::plots_picture(&shot, rect, 2.0);
        assert_eq!(picture.size, [w, h]);
        assert!(what.contains("whole window"), "{what}");
    }
}

/// The app's CSV export and `rkhs-mrac run --series` of the same run are one format written by
/// one writer: for a single run they are the same bytes — comment line, header and every number —
/// at any stride. 5 s at 1 ms is 5001 samples, more than the history keeps (4096), so the history
/// has compacted to stride 2 and the CLI is asked for `--series-every 2`; the adaptation flags of
/// the skipped steps must then be carried the same way by both (the dead zone is narrow, so the
/// flags change often).
#[test]
fn app_export_and_cli_series_of_the_same_run_are_the_same_bytes() {
    let mut scenario = rkhs_mrac::sim::Scenario {
        name: "same run, \"quoted\"".to_owned(),
        horizon_s: 5.0,
        ..Default::default()
    };
    scenario.outer_loop.dead_zone = 0.02;
    let settings = Settings {
        scenario: scenario.clone(),
        compare: vec![RunSpec::plain(ControllerKind::RkhsCube)],
        focus: RunId::of(ControllerKind::RkhsCube),
        playing: false,
        ..Settings::default()
    };
    let mut wb = Workbench::new(settings);
    assert!(wb.notice().is_none(), "{:?}", wb.notice());
    wb.apply(RunControl::Step(5.0));
    let run = &wb.runs()[0];
    let stride = run.sim.history().expect("a history").stride();
    assert_eq!(stride, 2, "the history compacted once");
    let app = series_csv(wb.runs());
    let adapt = rkhs_mrac::sim::series::column_names()
        .iter()
        .position(|n| *n == "adapt")
        .expect("an adapt column");
    let flags: std::collections::BTreeSet<&str> = app
        .lines()
        .skip(2)
        .filter_map(|l| l.split(',').nth(adapt))
        .collect();
    assert_eq!(flags.len(), 2, "adapt is both 0 and 1 in this run");

    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("export-vs-cli");
    std::fs::create_dir_all(&dir).expect("dir");
    let file = dir.join("scenario.json");
    std::fs::write(&file, scenario.to_json_pretty()).expect("write");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_rkhs-mrac"))
        .arg("run")
        .arg(&file)
        .args(["--series", "-", "--series-every", "2", "--out"])
        .arg(dir.join("result.json"))
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let cli = String::from_utf8(out.stdout).expect("UTF-8");
    assert_eq!(
        cli.lines().count(),
        2 + 2501,
        "comment, header, every 2nd of 5001 samples"
    );
    if app != cli {
        let first = app
            .lines()
            .zip(cli.lines())
            .position(|(a, c)| a != c)
            .unwrap_or(0);
        panic!(
            "line {first} differs:\n  app: {}\n  cli: {}",
            app.lines().nth(first).unwrap_or(""),
            cli.lines().nth(first).unwrap_or("")
        );
    }
}
