//! The workbench's rules: frames advance at the set speed, a refused change changes nothing,
//! restarts happen exactly where the state layout changes, a drag makes a custom layout under the
//! app's separation policy, and settings survive a round trip — also those saved before run specs.
use super::*;
use crate::sim::scenario::ControllerKind;
use nalgebra::Vector3;

#[test]
fn default_settings_fly_three_controllers() {
    let wb = Workbench::new(Settings::default());
    let kinds: Vec<_> = wb.runs().iter().map(Run::kind).collect();
    assert_eq!(
        kinds,
        [
            ControllerKind::Mrac,
            ControllerKind::RkhsCube,
            ControllerKind::RkhsTorus
        ]
    );
    assert!(wb.settings().playing);
    assert_eq!(wb.settings().scenario.outer_loop.dead_zone, 0.02);
    assert!(wb.notice().is_none());
}

#[test]
fn frames_advance_at_the_set_speed() {
    let mut wb = Workbench::new(Settings::default());
    wb.apply(RunControl::SetSpeed(10.0));
    let mut total = 0;
    for _ in 0..60 {
        total += wb.advance_frame(1.0 / 60.0);
    }
    // 1 s of real time at 10× = 10 s of simulated time = 10 000 steps.
    assert!((9_999..=10_000).contains(&total), "{total}");
    assert!((wb.time_s() - 10.0).abs() <= 1e-3);
}

#[test]
fn invalid_change_is_refused_and_nothing_changes() {
    let mut wb = Workbench::new(Settings::default());
    wb.apply(ScenarioEdit::LengthScale(-1.0));
    assert_eq!(wb.settings().scenario.rkhs.length_scale, 0.8);
    let n = wb.notice().expect("a warning");
    assert_eq!(n.level, Level::Warning);
    assert!(
        n.text.contains("rkhs.length_scale: must be > 0"),
        "{}",
        n.text
    );
}

#[test]
fn more_cube_centres_restart_only_the_cube_run() {
    let mut wb = Workbench::new(Settings::default());
    wb.apply(RunControl::Step(1.0));
    wb.apply(ScenarioEdit::Cube {
        n_per_axis: 4,
        spacing: 0.8 / 3.0,
    });
    let steps: Vec<_> = wb
        .runs()
        .iter()
        .map(|r| (r.kind(), r.sim.step_index()))
        .collect();
    assert_eq!(steps[0], (ControllerKind::Mrac, 1000));
    assert_eq!(steps[1], (ControllerKind::RkhsCube, 0));
    assert_eq!(steps[2], (ControllerKind::RkhsTorus, 1000));
    assert_eq!(wb.runs()[1].sim.centers().len(), 64);
    assert!(
        wb.notice()
            .expect("info")
            .text
            .contains("restarted rkhs_cube")
    );
}

#[test]
fn dragging_a_cube_centre_makes_the_focused_run_custom() {
    let mut wb = Workbench::new(Settings::default());
    wb.apply(RunControl::SetFocus(RunSpec::plain(
        ControllerKind::RkhsCube,
    )));
    wb.apply(RunControl::Step(0.5));
    wb.apply(RunControl::MoveCenter {
        index: 0,
        position: [-0.5, -0.45, -0.4],
    });
    let focused = wb.focused().expect("focus");
    assert_eq!(focused.kind(), ControllerKind::RkhsCustom);
    assert_eq!(focused.sim.step_index(), 500, "live, not restarted");
    assert_eq!(wb.settings().scenario.rkhs.custom.centers.len(), 27);
    assert_eq!(
        wb.settings().scenario.rkhs.custom.centers[0],
        [-0.5, -0.45, -0.4]
    );
    assert!(
        wb.settings()
            .compare
            .contains(&RunSpec::plain(ControllerKind::RkhsCustom))
    );
    assert!(
        !wb.settings()
            .compare
            .contains(&RunSpec::plain(ControllerKind::RkhsCube))
    );
}

#[test]
fn a_drag_closer_than_the_minimum_separation_is_refused() {
    let mut wb = Workbench::new(Settings::default());
    wb.apply(RunControl::SetFocus(RunSpec::plain(
        ControllerKind::RkhsCube,
    )));
    let run = wb.focused().expect("focus");
    let ell = run.sim.length_scale().expect("RKHS");
    // Half the workbench's minimum distance from centre 1: the core alone accepts it.
    let near =
        run.sim.centers()[1] + Vector3::new(0.5 * MOVE_MIN_SEPARATION_FRACTION * ell, 0.0, 0.0);
    let mut core_only = run.sim.clone();
    core_only
        .relocate_center(0, near)
        .expect("the core's own rules allow it");
    wb.apply(RunControl::MoveCenter {
        index: 0,
        position: near.into(),
    });
    let n = wb.notice().expect("a warning");
    assert_eq!(n.level, Level::Warning);
    assert!(
        n.text
            .starts_with("move refused: rkhs.custom.centers[0]: would coincide with centre 1"),
        "{}",
        n.text
    );
    let focused = wb.focused().expect("focus");
    assert_eq!(focused.kind(), ControllerKind::RkhsCube, "nothing changed");
    assert_ne!(focused.sim.centers()[0], near);
}

#[test]
fn settings_round_trip_through_json() {
    let s = Settings::default();
    let text = serde_json::to_string(&s).expect("serialises");
    let back: Settings = serde_json::from_str(&text).expect("parses");
    assert_eq!(back, s);
}

#[test]
fn unusable_saved_settings_fall_back_to_defaults() {
    let mut s = Settings::default();
    s.scenario.rkhs.length_scale = -3.0;
    let wb = Workbench::new(s);
    assert_eq!(wb.settings().scenario.rkhs.length_scale, 0.8);
    assert!(wb.notice().is_some());
}

#[test]
fn settings_saved_before_run_specs_still_load() {
    // The shape of a settings file written when runs were bare controllers.
    let mut old = serde_json::to_value(Settings::default()).expect("serialises");
    old["compare"] = serde_json::json!(["mrac", "rkhs_torus"]);
    old["focus"] = serde_json::json!("rkhs_torus");
    let s: Settings = serde_json::from_value(old).expect("old settings parse");
    assert_eq!(
        s.compare,
        [
            RunSpec::plain(ControllerKind::Mrac),
            RunSpec::plain(ControllerKind::RkhsTorus)
        ]
    );
    assert_eq!(s.focus, RunId::of(ControllerKind::RkhsTorus));
    let wb = Workbench::new(s);
    assert!(wb.notice().is_none(), "{:?}", wb.notice());
    assert_eq!(wb.focused().map(Run::kind), Some(ControllerKind::RkhsTorus));
}

#[test]
fn plain_runs_are_written_as_bare_controllers() {
    // So settings written now read in a build from before run specs.
    let text = serde_json::to_value(Settings::default()).expect("serialises");
    assert_eq!(
        text["compare"],
        serde_json::json!(["mrac", "rkhs_cube", "rkhs_torus"])
    );
    assert_eq!(text["focus"], serde_json::json!("rkhs_cube"));
}

fn hedged_dead_zone(label: &str, dead_zone: f64) -> RunSpec {
    let mut overrides = serde_json::Map::new();
    overrides.insert(
        "outer_loop".to_owned(),
        serde_json::json!({ "dead_zone": dead_zone }),
    );
    RunSpec {
        controller: ControllerKind::RkhsCube,
        overrides,
        label: label.to_owned(),
    }
}

#[test]
fn one_controller_flies_twice_with_different_settings() {
    let mut wb = Workbench::new(Settings::default());
    let wide = hedged_dead_zone("cube, d = 0.2", 0.2);
    wb.apply(RunControl::SetCompared(wide.clone(), true));
    let cubes: Vec<_> = wb
        .runs()
        .iter()
        .filter(|r| r.kind() == ControllerKind::RkhsCube)
        .collect();
    assert_eq!(cubes.len(), 2, "two cube runs side by side");
    assert_eq!(cubes[0].sim.dead_zones().outer, 0.02);
    assert_eq!(cubes[1].sim.dead_zones().outer, 0.2);
    assert_eq!(cubes[1].id().as_str(), "cube, d = 0.2");
    // An edit of another field reaches both; the override keeps its own dead zone.
    wb.apply(ScenarioEdit::LengthScale(0.6));
    let cubes: Vec<_> = wb
        .runs()
        .iter()
        .filter(|r| r.kind() == ControllerKind::RkhsCube)
        .collect();
    assert!(cubes.iter().all(|r| r.sim.length_scale() == Some(0.6)));
    assert_eq!(cubes[1].sim.dead_zones().outer, 0.2);
    // And it persists: the labelled run is written in full and reads back equal.
    let text = serde_json::to_string(wb.settings()).expect("serialises");
    let back: Settings = serde_json::from_str(&text).expect("parses");
    assert_eq!(back.compare.last(), Some(&wide));
}

#[test]
fn an_override_that_breaks_the_scenario_is_refused_with_its_path() {
    let mut wb = Workbench::new(Settings::default());
    wb.apply(RunControl::SetCompared(hedged_dead_zone("bad", -1.0), true));
    assert_eq!(wb.runs().len(), 3, "nothing joined");
    let n = wb.notice().expect("a warning");
    assert_eq!(n.level, Level::Warning);
    assert!(n.text.contains("bad: outer_loop.dead_zone"), "{}", n.text);
}

#[test]
fn each_scenario_edit_writes_its_field() {
    let edits = [
        ScenarioEdit::DeadZone(0.05),
        ScenarioEdit::Disturbance(crate::sim::DisturbanceKind::Square),
        ScenarioEdit::DisturbanceAmplitude(0.4),
        ScenarioEdit::LengthScale(0.5),
        ScenarioEdit::KernelGamma(10.0),
        ScenarioEdit::Cube {
            n_per_axis: 4,
            spacing: 0.25,
        },
        ScenarioEdit::Torus {
            n_rings: 5,
            n_per_ring: 2,
            radius: 0.1,
        },
    ];
    let mut s = Scenario::default();
    for edit in &edits {
        edit.apply_to(&mut s);
    }
    assert_eq!(s.outer_loop.dead_zone, 0.05);
    assert_eq!(s.disturbance.kind, crate::sim::DisturbanceKind::Square);
    assert_eq!(s.disturbance.amplitude_n(), Some(0.4));
    assert_eq!(s.rkhs.length_scale, 0.5);
    assert_eq!(s.rkhs.gamma, 10.0);
    assert_eq!((s.rkhs.cube.n_per_axis, s.rkhs.cube.spacing), (4, 0.25));
    let t = &s.rkhs.torus;
    assert_eq!((t.n_rings, t.n_per_ring, t.radius), (5, 2, 0.1));
}

#[test]
fn a_preset_keeps_speed_play_and_loop() {
    let mut wb = Workbench::new(Settings::default());
    wb.apply(RunControl::SetSpeed(7.0));
    wb.apply(RunControl::SetPlaying(false));
    wb.apply(RunControl::SetLoop(true));
    wb.apply(RunControl::ApplyPreset(Preset::ThesisTable));
    let s = wb.settings();
    assert_eq!((s.speed, s.playing, s.loop_runs), (7.0, false, true));
    assert_eq!(s.scenario.outer_loop.dead_zone, presets::TABLE_DEAD_ZONE);
}

#[test]
fn a_run_has_the_id_it_builds() {
    let plain = RunSpec::plain(ControllerKind::Mrac);
    let labelled = hedged_dead_zone("wide", 0.2);
    for spec in [&plain, &labelled] {
        assert!(spec.has_id(&spec.id()), "{spec:?}");
    }
    assert!(!plain.has_id(&labelled.id()));
    assert!(
        !labelled.has_id(&RunId::of(ControllerKind::RkhsCube)),
        "a label hides the controller"
    );
    assert_eq!(
        RunId::of(ControllerKind::RkhsTorus).controller(),
        Some(ControllerKind::RkhsTorus)
    );
    assert_eq!(labelled.id().controller(), None);
}

#[test]
fn growth_and_the_inner_term_leave_out_the_runs_that_cannot_carry_them() {
    let mut wb = Workbench::new(Settings::default());
    let mut growth = wb.settings().scenario.rkhs.growth.clone();
    growth.enabled = true;
    wb.apply(ScenarioEdit::Growth(growth));
    assert!(wb.notice().is_none_or(|n| n.level != Level::Warning));
    for run in wb.runs() {
        assert_eq!(run.sim.is_growing(), run.kind().is_rkhs(), "{}", run.id());
    }
    // The baseline cannot carry the inner kernel term; it flies without it.
    let baseline = RunSpec::plain(ControllerKind::Baseline);
    let mut scenario = wb.settings().scenario.clone();
    scenario.inner_loop.rkhs.enabled = true;
    let flown = baseline.scenario(&scenario).expect("valid");
    assert!(!flown.inner_loop.rkhs.enabled && !flown.rkhs.growth.enabled);
    let mrac = RunSpec::plain(ControllerKind::Mrac)
        .scenario(&scenario)
        .expect("valid");
    assert!(mrac.inner_loop.rkhs.enabled, "MRAC carries the inner term");
}

#[test]
fn future_work_presets_fly_one_controller_twice_or_beside_its_baseline() {
    for preset in Preset::ALL.into_iter().filter(|p| p.is_future_work()) {
        let mut wb = Workbench::new(Settings::default());
        wb.apply(RunControl::ApplyPreset(preset));
        assert_eq!(
            wb.notice().map(|n| n.level),
            Some(Level::Info),
            "{preset:?}"
        );
        assert_eq!(wb.runs().len(), 2, "{preset:?}");
        let ids: Vec<_> = wb.runs().iter().map(Run::id).collect();
        assert_ne!(ids[0], ids[1], "{preset:?}");
        assert!(wb.focused().is_some(), "{preset:?}");
        // The two runs differ in the setting the preset is about.
        let [a, b] = [&wb.runs()[0].sim, &wb.runs()[1].sim];
        let differs = match preset {
            Preset::Hedging => a.actuators().hedging != b.actuators().hedging,
            Preset::InnerRkhs => a.n_centers_rot() != b.n_centers_rot(),
            Preset::Growth => a.is_growing() != b.is_growing(),
            Preset::Kernels => a.kernel() != b.kernel(),
            _ => unreachable!(),
        };
        assert!(differs, "{preset:?}");
    }
}
