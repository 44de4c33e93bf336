//! Keyboard shortcuts (issue 8, item 10) through the real UI with egui_kittest: space, `.`, `R`,
//! `F` and `?` do what the shortcut list says — and nothing while a text field has the keyboard.

#![cfg(feature = "app")]

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use rkhs_mrac::app::{Persisted, RkhsMracApp};
use rkhs_mrac::egui::{self, Key, accesskit::Role};
use rkhs_mrac::ui::view3d::ViewCameras;

fn app() -> Harness<'static, RkhsMracApp> {
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .build_eframe(|_cc| RkhsMracApp::with_persisted(Persisted::default()));
    h.run_steps(2);
    h
}

fn playing(h: &Harness<'static, RkhsMracApp>) -> bool {
    h.state().workbench().settings().playing
}

/// Presses `key` as a keyboard does: the key, and for a printable key the text it types.
fn press(h: &mut Harness<'static, RkhsMracApp>, key: Key, text: Option<&str>) {
    h.key_press(key);
    if let Some(t) = text {
        h.event(egui::Event::Text(t.to_owned()));
    }
    h.run_steps(2);
}

#[test]
fn space_plays_and_pauses() {
    let mut h = app();
    assert!(playing(&h));
    press(&mut h, Key::Space, Some(" "));
    assert!(!playing(&h), "space pauses");
    let t = h.state().workbench().time_s();
    h.run_steps(5);
    assert_eq!(h.state().workbench().time_s(), t, "paused");
    press(&mut h, Key::Space, Some(" "));
    assert!(playing(&h), "space plays again");
}

#[test]
fn period_steps_once_and_r_resets() {
    let mut h = app();
    press(&mut h, Key::Space, Some(" "));
    let t = h.state().workbench().time_s();
    press(&mut h, Key::Period, Some("."));
    let stepped = h.state().workbench().time_s();
    assert!((stepped - (t + 0.01)).abs() < 1e-9, "{t} → {stepped}");
    press(&mut h, Key::R, Some("r"));
    let wb = h.state().workbench();
    assert_eq!(wb.time_s(), 0.0);
    assert!(wb.runs().iter().all(|r| r.sim.step_index() == 0));
}

#[test]
fn f_fits_the_3d_views() {
    let mut h = app();
    let rect = h.state().velocity_view_rect().expect("drawn");
    let start = rect.left_top() + egui::vec2(20.0, rect.height() - 20.0);
    h.drag_at(start);
    h.run_steps(1);
    for k in 1..=5 {
        h.hover_at(start + egui::vec2(15.0 * k as f32, 0.0));
        h.run_steps(1);
    }
    h.drop_at(start + egui::vec2(75.0, 0.0));
    h.run_steps(1);
    assert_ne!(h.state().cameras(), &ViewCameras::default(), "orbited");
    press(&mut h, Key::F, Some("f"));
    assert_eq!(h.state().cameras(), &ViewCameras::default());
}

#[test]
fn question_mark_shows_and_hides_the_shortcut_list() {
    let mut h = app();
    assert!(h.query_by_label("Keyboard shortcuts").is_none());
    h.key_press_modifiers(egui::Modifiers::SHIFT, Key::Questionmark);
    h.run_steps(2);
    assert!(h.state().shortcuts_open());
    assert!(h.query_by_label("Keyboard shortcuts").is_some());
    assert!(h.query_by_label("Play / pause").is_some());
    h.key_press_modifiers(egui::Modifiers::SHIFT, Key::Questionmark);
    h.run_steps(2);
    assert!(!h.state().shortcuts_open());
}

#[test]
fn keys_typed_into_a_text_field_are_text_not_shortcuts() {
    let mut h = app();
    press(&mut h, Key::Space, Some(" "));
    assert!(!playing(&h));
    h.get_by_role_and_label(Role::SpinButton, "Dead zone d")
        .click();
    h.run_steps(2);
    let t = h.state().workbench().time_s();
    let cameras = h.state().cameras().clone();
    for (key, text) in [
        (Key::Space, " "),
        (Key::Period, "."),
        (Key::R, "r"),
        (Key::F, "f"),
    ] {
        press(&mut h, key, Some(text));
    }
    assert!(!playing(&h), "space typed into the field does not play");
    assert_eq!(h.state().workbench().time_s(), t, "no step, no reset");
    assert_eq!(h.state().cameras(), &cameras);
    assert!(
        h.query_all_by_label("Dead zone d").any(|n| n.is_focused()),
        "the field still has the keyboard"
    );
}
