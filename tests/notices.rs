//! What the app cannot use becomes a notice that says why — never a panic, never silence (issue 8):
//! a crafted or damaged share link given to the workbench's link command, saved settings that
//! cannot be read, a scenario that no longer validates. The runs keep flying what they flew.
//! No window is needed: the workbench is the app's model, and the link decoder is pure.

#![expect(
    clippy::expect_used,
    reason = "a test fails by panicking, with the message"
)]

use rkhs_mrac::share;
use rkhs_mrac::workbench::{Level, RunControl, Settings, Workbench};

fn warning(wb: &Workbench) -> String {
    let notice = wb.notice().expect("a notice");
    assert_eq!(notice.level, Level::Warning, "{notice:?}");
    notice.text.clone()
}

#[test]
fn the_crafted_link_of_issue_8_is_a_notice_and_changes_nothing() {
    // `#s1=` + base64url of {"diagnostics":{"grid_per_axis":5000}}: 1.25e11 grid points.
    let payload = share::base64url_encode(br#"{"diagnostics":{"grid_per_axis":5000}}"#);
    let fragment = format!("#s1={payload}");
    assert_eq!(
        fragment,
        "#s1=eyJkaWFnbm9zdGljcyI6eyJncmlkX3Blcl9heGlzIjo1MDAwfX0"
    );
    let mut wb = Workbench::new(Settings::default());
    let before = wb.settings().clone();
    wb.apply(RunControl::LoadLink(fragment));
    let text = warning(&wb);
    assert!(
        text.starts_with(
            "the shared link was not used: diagnostics.grid_per_axis: must be ≤ 101, got 5000"
        ),
        "{text}"
    );
    assert_eq!(wb.settings(), &before, "nothing changed");
    assert_eq!(wb.runs().len(), 3);
    wb.apply(RunControl::Step(0.01));
    assert!(wb.time_s() > 0.0, "the runs still fly");
}

#[test]
fn a_damaged_or_overlong_link_says_why() {
    let mut wb = Workbench::new(Settings::default());
    wb.apply(RunControl::LoadLink("#s1=%%%".to_owned()));
    assert_eq!(
        warning(&wb),
        "the shared link was not used: the link is damaged: character '%' at position 0 is not base64url"
    );
    wb.apply(RunControl::LoadLink(format!("#s1={}", "A".repeat(300_000))));
    assert!(
        warning(&wb).starts_with("the shared link was not used: the link is too long: must be ≤ "),
        "{}",
        warning(&wb)
    );
    wb.apply(RunControl::LoadLink("#s9=e30".to_owned()));
    assert!(warning(&wb).contains("version `s9` is not supported"));
}

#[test]
fn a_usable_link_loads_its_scenario_and_says_so() {
    let mut scenario = rkhs_mrac::sim::Scenario::default();
    scenario.rkhs.length_scale = 0.5;
    scenario.outer_loop.dead_zone = 0.05;
    let fragment = share::encode_fragment(&scenario).expect("encodes");
    let mut wb = Workbench::new(Settings::default());
    wb.apply(RunControl::LoadLink(fragment));
    let notice = wb.notice().expect("a notice");
    assert_eq!(notice.level, Level::Info);
    assert_eq!(notice.text, "shared link loaded; runs restarted");
    assert_eq!(wb.settings().scenario, scenario);
}

#[test]
fn saved_settings_that_cannot_be_read_are_reported_with_the_reason() {
    let mut wb = Workbench::new(Settings::default());
    wb.note_unreadable_settings("1:20: Unexpected missing field");
    assert_eq!(
        warning(&wb),
        "the saved settings could not be read (1:20: Unexpected missing field); defaults restored"
    );
    assert_eq!(wb.settings(), &Settings::default());

    // Saved settings that read but no longer validate fall back too, and say which field.
    let mut saved = Settings::default();
    saved.scenario.diagnostics.grid_per_axis = 5000;
    let wb = Workbench::new(saved);
    let text = warning(&wb);
    assert!(
        text.contains("diagnostics.grid_per_axis: must be ≤ 101"),
        "{text}"
    );
    assert_eq!(wb.settings(), &Settings::default());
}
