//! A large layout is built off the frame (issue 11, item 5), driven through the real app with
//! egui_kittest: while the N = 1000 cube is built the progress bar names what is built and how far,
//! the old runs stay on screen, and the frame is not blocked; then the new runs replace them.

#![cfg(feature = "app")]

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use rkhs_mrac::app::{Persisted, RkhsMracApp};
use rkhs_mrac::egui;
use rkhs_mrac::sim::ControllerKind;
use rkhs_mrac::workbench::{RunControl, ScenarioEdit};
use std::time::{Duration, Instant};

fn cube_centres(h: &Harness<'static, RkhsMracApp>) -> usize {
    let wb = h.state().workbench();
    let run = wb
        .runs()
        .iter()
        .find(|r| r.kind() == ControllerKind::RkhsCube);
    run.expect("the cube flies").sim.n_centers()
}

#[test]
fn a_thousand_centres_build_behind_a_progress_bar() {
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .build_eframe(|_cc| RkhsMracApp::with_persisted(Persisted::default()));
    h.run_steps(2);
    h.state_mut().apply(RunControl::SetPlaying(false));
    h.state_mut().apply(ScenarioEdit::Cube {
        n_per_axis: 10,
        spacing: 0.8 / 9.0,
    });
    let t = Instant::now();
    h.run_steps(1);
    let frame = t.elapsed();
    assert!(
        h.state().workbench().is_building(),
        "N = 1000 is built off the frame"
    );
    assert!(frame < Duration::from_millis(400), "a frame took {frame:?}");
    assert_eq!(cube_centres(&h), 27, "the old runs stay meanwhile");
    h.get_by_label("Rebuilding the runs' models");
    h.get_by_label_contains("Gram inverse, N = 1000: ");
    let p = h.state().workbench().build_progress().expect("pending");
    assert!((0.0..1.0).contains(&p.fraction), "{p:?}");
    let t0 = Instant::now();
    while h.state().workbench().is_building() {
        assert!(t0.elapsed().as_secs() < 120, "the build never completed");
        std::thread::sleep(Duration::from_millis(10));
        h.run_steps(1);
    }
    h.run_steps(1);
    assert_eq!(cube_centres(&h), 1000);
    assert!(
        h.query_by_label_contains("Gram inverse, N =").is_none(),
        "the progress bar is gone"
    );
    assert!(
        h.query_by_label("Rebuilding the runs' models").is_none(),
        "and so is its label"
    );
}
