//! Edits go where the user typed (issue 8, item 9), driven through the real UI with egui_kittest:
//! a multi-digit number typed into a field that restarts a run changes nothing until Enter, keeps
//! the keyboard focus in that field, and then changes that field only and restarts the affected
//! run once.

#![cfg(feature = "app")]

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use rkhs_mrac::app::{Persisted, RkhsMracApp};
use rkhs_mrac::egui;
use rkhs_mrac::egui::accesskit::Role;
use rkhs_mrac::sim::{ControllerKind, Scenario};

/// The app, tall enough that the whole side panel is on screen, paused after a few steps.
fn paused_app() -> Harness<'static, RkhsMracApp> {
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 1500.0))
        .build_eframe(|_cc| RkhsMracApp::with_persisted(Persisted::default()));
    h.run_steps(2);
    h.get_by_label("Pause").click();
    h.run_steps(2);
    for _ in 0..3 {
        h.get_by_label("Step").click();
        h.run_steps(1);
    }
    assert!(h.state().workbench().time_s() > 0.0);
    h
}

fn step_indices(h: &Harness<'static, RkhsMracApp>) -> Vec<(ControllerKind, u64)> {
    h.state()
        .workbench()
        .runs()
        .iter()
        .map(|r| (r.kind(), r.sim.step_index()))
        .collect()
}

/// Types `10` into the number box of the slider `label`, checking after each keystroke that
/// nothing was applied and the focus stayed; then presses Enter. Returns the scenario before.
fn type_ten(h: &mut Harness<'static, RkhsMracApp>, label: &str) -> Scenario {
    let before = h.state().workbench().settings().clone();
    let steps = step_indices(h);
    h.get_by_role_and_label(Role::SpinButton, label).click();
    h.run_steps(2);
    for key in ["1", "0"] {
        h.event(egui::Event::Text(key.to_owned()));
        h.run_steps(3);
        assert_eq!(
            h.state().workbench().settings(),
            &before,
            "{label}: nothing applied while typing"
        );
        assert_eq!(
            step_indices(h),
            steps,
            "{label}: no run restarted while typing"
        );
        assert!(
            h.query_all_by_label(label).any(|n| n.is_focused()),
            "{label}: the focus stayed in the field"
        );
    }
    h.key_press(egui::Key::Enter);
    h.run_steps(3);
    // A large layout (10³ centres) is built off the frame, on a worker natively: wait for it.
    let t0 = std::time::Instant::now();
    while h.state().workbench().is_building() {
        assert!(
            t0.elapsed().as_secs() < 120,
            "{label}: the build never completed"
        );
        std::thread::sleep(std::time::Duration::from_millis(10));
        h.run_steps(1);
    }
    before.scenario
}

/// After the edit: the scenario equals `before` with `edit` applied, and exactly the runs of
/// `restarted` were rebuilt (their step index is back to 0; the others kept theirs).
fn check(
    h: &Harness<'static, RkhsMracApp>,
    steps_before: &[(ControllerKind, u64)],
    mut expected: Scenario,
    edit: impl FnOnce(&mut Scenario),
    restarted: ControllerKind,
) {
    edit(&mut expected);
    assert_eq!(h.state().workbench().settings().scenario, expected);
    for ((kind, before), (kind_after, after)) in steps_before.iter().zip(step_indices(h)) {
        assert_eq!(*kind, kind_after);
        if *kind == restarted {
            assert_eq!(after, 0, "{kind:?} restarted");
        } else {
            assert_eq!(after, *before, "{kind:?} flies on");
        }
    }
}

#[test]
fn typing_ten_centres_per_axis_applies_once_on_enter() {
    let mut h = paused_app();
    let steps = step_indices(&h);
    let before = type_ten(&mut h, "Centres per axis n");
    check(
        &h,
        &steps,
        before,
        |s| {
            s.rkhs.cube.n_per_axis = 10;
            s.rkhs.cube.spacing = 0.8 / 9.0;
        },
        ControllerKind::RkhsCube,
    );
    let cube = h.state().workbench().runs()[1].sim.centers().len();
    assert_eq!(cube, 1000, "the cube run flies 10³ centres");
}

#[test]
fn typing_ten_rings_applies_once_on_enter() {
    let mut h = paused_app();
    let steps = step_indices(&h);
    let before = type_ten(&mut h, "Rings");
    check(
        &h,
        &steps,
        before,
        |s| s.rkhs.torus.n_rings = 10,
        ControllerKind::RkhsTorus,
    );
}

#[test]
fn typing_ten_centres_per_ring_applies_once_on_enter() {
    let mut h = paused_app();
    let steps = step_indices(&h);
    let before = type_ten(&mut h, "Centres per ring");
    check(
        &h,
        &steps,
        before,
        |s| s.rkhs.torus.n_per_ring = 10,
        ControllerKind::RkhsTorus,
    );
}
