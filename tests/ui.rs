//! The real UI driven headless with egui_kittest (no GPU: the 3D views draw nothing, everything
//! else is the app as users see it). Each test performs what a user does — pick a disturbance,
//! move the dead-zone slider, pause, reset, choose a preset, drag a kernel centre — and checks that
//! the simulations changed accordingly, not only the widgets.

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use rkhs_mrac::app::{Persisted, RkhsMracApp, persistence};
use rkhs_mrac::egui;
use rkhs_mrac::egui::accesskit::Role;
use rkhs_mrac::sim::{ControllerKind, DisturbanceKind};
use rkhs_mrac::workbench::{RunId, RunSpec};

fn app() -> Harness<'static, RkhsMracApp> {
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .build_eframe(|_cc| RkhsMracApp::with_persisted(Persisted::default()));
    h.run_steps(2);
    h
}

fn pause(h: &mut Harness<'static, RkhsMracApp>) {
    h.get_by_label("Pause").click();
    h.run_steps(2);
    assert!(!h.state().workbench().settings().playing);
}

#[test]
fn the_app_opens_flying_the_comparison() {
    let mut h = app();
    let t0 = h.state().workbench().time_s();
    h.run_steps(10);
    let wb = h.state().workbench();
    assert!(wb.settings().playing);
    assert!(wb.time_s() > t0, "time advances while playing");
    let kinds: Vec<_> = wb.runs().iter().map(|r| r.kind()).collect();
    assert_eq!(
        kinds,
        [
            ControllerKind::Mrac,
            ControllerKind::RkhsCube,
            ControllerKind::RkhsTorus
        ]
    );
    assert_eq!(
        wb.settings().scenario.outer_loop.dead_zone,
        0.02,
        "learning-visible preset"
    );
    assert!(
        h.query_by_label("Thesis table (d = 0.2)").is_some(),
        "table preset one click away"
    );
}

#[test]
fn choosing_a_disturbance_switches_every_run_live() {
    let mut h = app();
    pause(&mut h);
    let t = h.state().workbench().time_s();
    h.get_by_role_and_label(Role::ComboBox, "Disturbance")
        .click();
    h.run_steps(2);
    h.get_by_label("Square (discontinuous)").click();
    h.run_steps(2);
    let wb = h.state().workbench();
    assert_eq!(
        wb.settings().scenario.disturbance.kind,
        DisturbanceKind::Square
    );
    for run in wb.runs() {
        assert_eq!(
            run.sim.scenario().disturbance.kind,
            DisturbanceKind::Square,
            "{:?}",
            run.kind()
        );
        assert_eq!(run.sim.time_s(), t, "live change, no restart");
    }
}

#[test]
fn dead_zone_slider_changes_the_width_in_every_run() {
    let mut h = app();
    pause(&mut h);
    h.get_by_role_and_label(Role::Slider, "Dead zone d")
        .set_value_accesskit(0.1);
    h.run_steps(2);
    let wb = h.state().workbench();
    assert!((wb.settings().scenario.outer_loop.dead_zone - 0.1).abs() < 1e-9);
    for run in wb.runs() {
        assert!(
            (run.sim.dead_zones().outer - 0.1).abs() < 1e-9,
            "{:?}",
            run.kind()
        );
    }
}

#[test]
fn pause_stops_time_and_reset_restarts() {
    let mut h = app();
    h.run_steps(20);
    pause(&mut h);
    let t = h.state().workbench().time_s();
    assert!(t > 0.0);
    h.run_steps(10);
    assert_eq!(h.state().workbench().time_s(), t, "paused");
    h.get_by_label("Step").click();
    h.run_steps(1);
    assert!((h.state().workbench().time_s() - (t + 0.01)).abs() < 1e-9);
    h.get_by_label("Reset").click();
    h.run_steps(1);
    let wb = h.state().workbench();
    assert_eq!(wb.time_s(), 0.0);
    assert!(wb.runs().iter().all(|r| r.sim.step_index() == 0));
    h.get_by_label("Play").click();
    h.run_steps(5);
    assert!(h.state().workbench().time_s() > 0.0);
}

#[test]
fn thesis_preset_sets_the_table_dead_zone_and_restarts() {
    let mut h = app();
    h.run_steps(10);
    h.get_by_label("Thesis table (d = 0.2)").click();
    h.run_steps(1);
    let wb = h.state().workbench();
    assert_eq!(wb.settings().scenario.outer_loop.dead_zone, 0.2);
    assert!(wb.runs().iter().all(|r| r.sim.dead_zones().outer == 0.2));
    assert!(wb.time_s() < 0.1, "restarted, t = {}", wb.time_s());
}

#[test]
fn dragging_a_centre_moves_it_and_rebuilds_the_gram_matrix() {
    let mut h = app();
    pause(&mut h);
    let wb = h.state().workbench();
    assert_eq!(wb.settings().focus, RunId::of(ControllerKind::RkhsCube));
    let before = wb.focused().expect("focus").sim.centers().to_vec();
    let k_before = wb
        .focused()
        .expect("focus")
        .sim
        .model()
        .rkhs()
        .expect("rkhs")
        .gram()
        .matrix
        .clone();
    // Centre 13 is the lattice centre (the origin); pick a corner one that is not hidden.
    let index = 26;
    let start = h.state().center_screen_pos(index).expect("centre visible");
    let end = start + egui::vec2(-60.0, 30.0);
    h.hover_at(start);
    h.run_steps(1);
    h.drag_at(start);
    h.run_steps(1);
    for k in 1..=10 {
        h.hover_at(start + (end - start) * (k as f32 / 10.0));
        h.run_steps(1);
    }
    h.drop_at(end);
    h.run_steps(2);
    let wb = h.state().workbench();
    let run = wb.focused().expect("focus");
    assert_eq!(
        run.kind(),
        ControllerKind::RkhsCustom,
        "a dragged cube becomes a custom layout"
    );
    let after = run.sim.centers();
    assert_eq!(after.len(), before.len());
    let moved = (after[index] - before[index]).norm();
    assert!(moved > 0.05, "centre moved by {moved} m/s");
    for i in (0..before.len()).filter(|&i| i != index) {
        assert_eq!(after[i], before[i], "centre {i} stays");
    }
    let k_after = &run.sim.model().rkhs().expect("rkhs").gram().matrix;
    assert!(
        k_after[(index, 25)] != k_before[(index, 25)],
        "Gram row of the moved centre rebuilt"
    );
    // The centre follows the pointer: it is drawn where the drag ended.
    let drawn = h.state().center_screen_pos(index).expect("visible");
    assert!(
        drawn.distance(end) < 3.0,
        "drawn at {drawn:?}, pointer released at {end:?}"
    );
}

#[test]
fn dragging_elsewhere_orbits_the_camera_without_moving_centres() {
    let mut h = app();
    pause(&mut h);
    let rect = h.state().velocity_view_rect().expect("drawn");
    let camera_before = h.state().cameras().velocity.clone();
    let centers_before = h
        .state()
        .workbench()
        .focused()
        .expect("focus")
        .sim
        .centers()
        .to_vec();
    let start = rect.left_top() + egui::vec2(20.0, rect.height() - 20.0);
    h.drag_at(start);
    h.run_steps(1);
    for k in 1..=5 {
        h.hover_at(start + egui::vec2(15.0 * k as f32, 0.0));
        h.run_steps(1);
    }
    h.drop_at(start + egui::vec2(75.0, 0.0));
    h.run_steps(1);
    assert_ne!(
        h.state().cameras().velocity,
        camera_before,
        "the camera orbited"
    );
    assert_eq!(
        h.state()
            .workbench()
            .focused()
            .expect("focus")
            .sim
            .centers(),
        &centers_before[..]
    );
}

#[test]
fn edited_settings_survive_a_restart() {
    let mut h = app();
    pause(&mut h);
    h.get_by_role_and_label(Role::Slider, "Dead zone d")
        .set_value_accesskit(0.05);
    h.run_steps(2);
    let saved = serde_json::to_string(&h.state().persisted()).expect("serialises");
    let restored: Persisted = serde_json::from_str(&saved).expect("parses");
    let h2 = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .build_eframe(move |_cc| RkhsMracApp::with_persisted(restored));
    let wb = h2.state().workbench();
    assert!((wb.settings().scenario.outer_loop.dead_zone - 0.05).abs() < 1e-9);
    assert!(
        wb.runs()
            .iter()
            .all(|r| (r.sim.dead_zones().outer - 0.05).abs() < 1e-9)
    );
    assert_eq!(h2.state().cameras(), h.state().cameras());
}

/// The tab opens with the shipped results plotted (assets/analysis/); a live run replaces them
/// and "Show shipped results" goes back.
#[test]
fn analysis_panel_opens_with_the_shipped_results() {
    let mut h = app();
    pause(&mut h);
    h.get_by_label("Analysis (sweeps)").click();
    h.run_steps(2);
    h.get_by_label_contains("Shipped results: computed by rkhs-mrac sweep, 40 s horizon");
    let shipped = h.state().analysis().curves();
    let finite = h
        .state()
        .analysis()
        .shipped(h.state().analysis().experiment)
        .expect("shipped results")
        .outcomes
        .iter()
        .filter(|o| o.diverged_at_s.is_none())
        .count();
    assert!(finite >= 30, "{finite} finite shipped points");
    assert_eq!(
        shipped.iter().map(|(_, _, p)| p.len()).sum::<usize>(),
        finite,
        "every finite shipped point of the cube-size sweep is plotted"
    );
    h.get_by_label("Run sweep").click();
    h.run_steps(2);
    assert!(h.state().analysis().show_live);
    h.get_by_label("Cancel sweep").click();
    h.run_steps(1);
    h.get_by_label("Show shipped results").click();
    h.run_steps(2);
    assert_eq!(h.state().analysis().curves(), shipped);
    h.get_by_label("Show live results");
}

#[test]
fn analysis_panel_runs_advances_and_cancels_a_sweep() {
    let mut h = app();
    pause(&mut h);
    h.get_by_label("Analysis (sweeps)").click();
    h.run_steps(2);
    h.get_by_role_and_label(Role::ComboBox, "Experiment")
        .click();
    h.run_steps(2);
    h.get_by_label("Steady-state error vs dead-zone width")
        .click();
    h.run_steps(2);
    if !h.state().analysis().quick {
        h.get_by_label_contains("Quick (").click();
        h.run_steps(1);
    }
    h.get_by_label("Run sweep").click();
    h.run_steps(1);
    assert!(h.state().analysis().is_running());
    // Each frame steps the sweep for a bounded time; run frames until a few points are done.
    let mut frames = 0;
    while h
        .state()
        .analysis()
        .run
        .as_ref()
        .expect("started")
        .sweep
        .results()
        .len()
        < 4
        && frames < 3000
    {
        h.run_steps(1);
        frames += 1;
    }
    let done = h
        .state()
        .analysis()
        .run
        .as_ref()
        .expect("started")
        .sweep
        .results()
        .len();
    assert!(done >= 4, "{done} points after {frames} frames");
    let curves = h.state().analysis().curves();
    assert!(!curves.is_empty(), "the plot receives points");
    assert!(
        curves
            .iter()
            .all(|(_, _, pts)| pts.iter().all(|p| p[0] >= 0.0 && p[1] >= 0.0))
    );
    h.get_by_label("Cancel sweep").click();
    h.run_steps(3);
    let a = h.state().analysis();
    assert!(!a.is_running());
    let after = a.run.as_ref().expect("kept").sweep.results().len();
    assert!(
        after >= done && after < 45,
        "cancelled with {after} of 45 points"
    );
    h.run_steps(5);
    assert_eq!(
        h.state()
            .analysis()
            .run
            .as_ref()
            .expect("kept")
            .sweep
            .results()
            .len(),
        after
    );
}

#[test]
fn power_function_view_follows_the_centres() {
    let mut h = app();
    pause(&mut h);
    h.get_by_label("Power function P_N").click();
    h.run_steps(2);
    assert!(h.state().power_map().open);
    let before = {
        let app = h.state_mut();
        let wb = app.workbench().clone();
        let mut map = app.power_map().clone();
        map.values(&wb).expect("RKHS focus").to_vec()
    };
    let (lo, hi) = before
        .iter()
        .fold((1.0_f64, 0.0_f64), |(lo, hi), &p| (lo.min(p), hi.max(p)));
    assert!(
        lo < 0.1 && hi > 0.5,
        "P_N spans {lo}..{hi} over the slice through the lattice"
    );
    h.state_mut()
        .apply(rkhs_mrac::workbench::RunControl::MoveCenter {
            index: 13,
            position: [0.3, 0.3, 0.0],
        });
    h.run_steps(2);
    let wb = h.state().workbench().clone();
    let mut map = h.state().power_map().clone();
    let after = map.values(&wb).expect("RKHS focus").to_vec();
    assert_eq!(before.len(), after.len());
    assert!(before != after, "the map changed with the centre");
}

/// eframe's storage in memory.
#[derive(Default)]
struct MemoryStorage(std::collections::HashMap<String, String>);

impl eframe::Storage for MemoryStorage {
    fn get_string(&self, key: &str) -> Option<String> {
        self.0.get(key).cloned()
    }
    fn set_string(&mut self, key: &str, value: String) {
        self.0.insert(key.to_owned(), value);
    }
    fn remove_string(&mut self, key: &str) {
        self.0.remove(key);
    }
    fn flush(&mut self) {}
}

#[test]
fn settings_saved_before_run_specs_load_unchanged() {
    // Written by the app when runs were bare controllers (RON, as eframe stored it before the
    // settings were saved as JSON), then edited to a non-default comparison so a silent fall-back
    // to the defaults would show.
    let saved = include_str!("data/app-settings-before-run-specs.ron").trim();
    let mut storage = MemoryStorage::default();
    eframe::Storage::set_string(&mut storage, eframe::APP_KEY, saved.to_owned());
    let persisted: Persisted = persistence::load(&storage)
        .expect("a save")
        .expect("the old settings parse");
    let s = &persisted.settings;
    assert_eq!(
        s.compare,
        [
            RunSpec::plain(ControllerKind::Mrac),
            RunSpec::plain(ControllerKind::RkhsTorus)
        ]
    );
    assert_eq!(s.focus, RunId::of(ControllerKind::RkhsTorus));
    assert_eq!(s.speed, 3.0);
    // Saved again, they are JSON under the new key (plain runs keep their old spelling, bare
    // controller names), the old RON entry is left as it was, and the JSON wins when both exist.
    persistence::store(&mut storage, &persisted);
    let text = eframe::Storage::get_string(&storage, persistence::SETTINGS_KEY).expect("written");
    assert!(
        text.contains(r#""compare":["mrac","rkhs_torus"]"#),
        "{text}"
    );
    assert_eq!(
        eframe::Storage::get_string(&storage, eframe::APP_KEY).as_deref(),
        Some(saved)
    );
    let again = persistence::load(&storage)
        .expect("a save")
        .expect("reads back");
    assert_eq!(again, persisted);
}

#[test]
fn settings_that_cannot_be_read_say_why() {
    let mut storage = MemoryStorage::default();
    eframe::Storage::set_string(
        &mut storage,
        persistence::SETTINGS_KEY,
        "{\"tab\": 7}".into(),
    );
    let why = persistence::load(&storage)
        .expect("a save")
        .expect_err("refused");
    assert!(why.starts_with("tab: "), "{why}");
    let empty = MemoryStorage::default();
    assert!(persistence::load(&empty).is_none());
}

#[test]
fn an_unusable_share_link_is_a_notice_on_screen() {
    let mut h = app();
    let payload = rkhs_mrac::share::base64url_encode(br#"{"diagnostics":{"grid_per_axis":5000}}"#);
    h.state_mut()
        .apply(rkhs_mrac::workbench::RunControl::LoadLink(format!(
            "#s1={payload}"
        )));
    h.run_steps(2);
    // The notice names the field and its limit.
    h.get_by_label_contains("the shared link was not used: diagnostics.grid_per_axis");
    // Dismissed with its button, it is gone.
    h.get_by_label("✕").click();
    h.run_steps(2);
    assert!(
        h.query_by_label_contains("the shared link was not used")
            .is_none()
    );
}
