//! The extensions' controls and views (SPEC §19–§23) driven headless with egui_kittest, as a user
//! would: pick a kernel, switch hedging and growth on, apply the "thesis future work" presets,
//! hide a plot group — and check that the simulations (not only the widgets) changed.

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use rkhs_mrac::app::{Persisted, RkhsMracApp};
use rkhs_mrac::egui;
use rkhs_mrac::egui::accesskit::Role;
use rkhs_mrac::sim::ControllerKind;
use rkhs_mrac::sim::rkhs::kernel::Kernel;
use rkhs_mrac::workbench::{Level, Preset, RunControl};

fn app() -> Harness<'static, RkhsMracApp> {
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .build_eframe(|_cc| RkhsMracApp::with_persisted(Persisted::default()));
    h.run_steps(2);
    h.get_by_label("Pause").click();
    h.run_steps(2);
    assert!(!h.state().workbench().settings().playing);
    h
}

/// Advances every run by `seconds` of simulated time, as the Step button does.
fn fly(h: &mut Harness<'static, RkhsMracApp>, seconds: f64) {
    h.state_mut().apply(RunControl::Step(seconds));
    h.run_steps(2);
}

fn no_warning(h: &Harness<'static, RkhsMracApp>) {
    if let Some(n) = h.state().workbench().notice() {
        assert_ne!(n.level, Level::Warning, "{}", n.text);
    }
}

#[test]
fn kernel_picker_changes_the_kernel_of_every_kernel_run_live() {
    let mut h = app();
    fly(&mut h, 0.5);
    let t = h.state().workbench().time_s();
    h.get_by_role_and_label(Role::ComboBox, "Kernel W")
        .click_accesskit();
    h.run_steps(2);
    h.get_by_label("Gaussian (global)").click_accesskit();
    h.run_steps(2);
    no_warning(&h);
    let wb = h.state().workbench();
    assert_eq!(wb.settings().scenario.rkhs.kernel, Kernel::Gaussian);
    for run in wb.runs() {
        let expected = run.kind().is_rkhs().then_some(Kernel::Gaussian);
        assert_eq!(run.sim.kernel(), expected, "{}", run.id());
        assert_eq!(run.sim.time_s(), t, "a kernel change is live");
    }
}

#[test]
fn hedging_toggle_reaches_every_run() {
    let mut h = app();
    h.get_by_label("Actuator bounds + hedging (§21)")
        .click_accesskit();
    h.run_steps(2);
    h.get_by_label("thrust ≤ [N]").click_accesskit();
    h.run_steps(2);
    h.get_by_label("Pseudo-control hedging").click_accesskit();
    h.run_steps(2);
    no_warning(&h);
    let wb = h.state().workbench();
    let a = &wb.settings().scenario.actuators;
    assert!(a.hedging);
    assert_eq!(a.thrust_max_n, Some(10.4), "the documented starting bound");
    for run in wb.runs() {
        assert!(run.sim.actuators().hedging, "{}", run.id());
        assert_eq!(run.sim.actuators().thrust_max_n, Some(10.4));
    }
    // The bound binds in the transient (the commanded thrust peaks at 10.64 N in the first
    // second): restarted with it, the focused run's history shows the clamp.
    h.get_by_label("Reset").click();
    h.run_steps(2);
    fly(&mut h, 1.0);
    let focused = h.state().workbench().focused().expect("focus");
    assert!(focused.sim.samples().iter().any(|s| s.thrust_saturated));
    assert!(
        focused
            .sim
            .samples()
            .iter()
            .all(|s| s.thrust_applied_n <= 10.4),
        "the delivered thrust respects the bound"
    );
}

#[test]
fn growth_switch_grows_the_kernel_runs_and_mrac_flies_on() {
    let mut h = app();
    h.get_by_label("Online centre growth (§22)")
        .click_accesskit();
    h.run_steps(2);
    h.get_by_label("Grow centres online").click_accesskit();
    h.run_steps(2);
    no_warning(&h);
    assert!(
        h.state()
            .workbench()
            .settings()
            .scenario
            .rkhs
            .growth
            .enabled
    );
    let before: Vec<usize> = h
        .state()
        .workbench()
        .runs()
        .iter()
        .map(|r| r.sim.n_centers())
        .collect();
    fly(&mut h, 3.0);
    let wb = h.state().workbench();
    for (run, n0) in wb.runs().iter().zip(before) {
        match run.kind() {
            ControllerKind::Mrac => {
                assert!(!run.sim.is_growing());
                assert_eq!(run.sim.n_centers(), 0);
            }
            _ => {
                assert!(run.sim.is_growing(), "{}", run.id());
                assert!(run.sim.n_centers() >= n0, "{}", run.id());
                assert_eq!(run.sim.centers().len(), run.sim.n_centers());
                let last = run.sim.samples().last().expect("samples");
                assert_eq!(last.n_centers, run.sim.n_centers(), "N over time follows");
            }
        }
    }
    // The cube's flown velocities leave its lattice: centres are added there (the torus is
    // laid along the velocity curve and may need none).
    let cube = wb
        .runs()
        .iter()
        .find(|r| r.kind() == ControllerKind::RkhsCube)
        .expect("cube");
    assert!(cube.sim.n_centers() > 27, "the cube grew");
}

#[test]
fn learned_force_plot_is_shown_and_follows_the_run() {
    let mut h = app();
    assert!(h.state().plot_groups().learning, "the learning group is on");
    assert!(
        h.query_by_label_contains("Learned force f̂_N (solid)")
            .is_some(),
        "the f̂_N plot is drawn"
    );
    fly(&mut h, 2.0);
    let learned = |h: &Harness<'static, RkhsMracApp>| {
        let run = h.state().workbench().focused().expect("focus");
        let s = run.sim.samples().last().expect("samples");
        (s.t_s, s.learned_force_n)
    };
    let (t0, f0) = learned(&h);
    assert!(
        f0.norm() > 0.0,
        "the kernel term has learned something by 2 s"
    );
    fly(&mut h, 1.0);
    let (t1, f1) = learned(&h);
    assert!(t1 > t0 && f1 != f0, "the plotted f̂_N follows the run");
    // The same force over the power map's plane, from the core's read model.
    let app = h.state();
    let mut map = app.power_map().clone();
    let (values, max) = map
        .learned_values(app.workbench())
        .expect("the focused run has a kernel term");
    assert_eq!(values.len(), map.cells * map.cells);
    assert!(max > 0.0);
}

#[test]
fn every_future_work_preset_builds_and_flies_without_a_warning() {
    let mut h = app();
    for preset in Preset::ALL.into_iter().filter(|p| p.is_future_work()) {
        let label = rkhs_mrac::ui::labels::preset_label(preset);
        h.get_by_label(label).click();
        h.run_steps(2);
        no_warning(&h);
        let compared = h.state().workbench().settings().compare.len();
        assert_eq!(compared, 2, "{label}: two runs side by side");
        fly(&mut h, 0.2);
        let wb = h.state().workbench();
        assert_eq!(wb.runs().len(), 2, "{label}");
        for run in wb.runs() {
            assert!(run.sim.status().is_running(), "{label}: {}", run.id());
            assert!(run.sim.time_s() > 0.19, "{label}: {}", run.id());
        }
        assert_eq!(
            *h.state().plot_groups(),
            rkhs_mrac::ui::plot_groups::PlotGroups::for_preset(preset),
            "{label}: the preset's plot groups"
        );
        no_warning(&h);
    }
}

#[test]
fn the_growth_preset_adds_centres_along_the_flight() {
    let mut h = app();
    h.get_by_label("Growth from one centre (§22)").click();
    h.run_steps(2);
    let n0 = h
        .state()
        .workbench()
        .focused()
        .expect("focus")
        .sim
        .n_centers();
    assert_eq!(n0, 1, "one centre at the origin");
    fly(&mut h, 2.0);
    let wb = h.state().workbench();
    let grown = wb.focused().expect("focus");
    assert!(grown.sim.n_centers() > 1, "centres appear as it flies");
    let cube = wb
        .runs()
        .iter()
        .find(|r| r.kind() == ControllerKind::RkhsCube)
        .expect("the fixed cube flies beside it");
    assert_eq!(cube.sim.n_centers(), 27, "the cube stays fixed");
}

#[test]
fn inner_rkhs_preset_shows_the_body_rate_centres() {
    let mut h = app();
    h.get_by_label("Inner RKHS, torque disturbance (§20)")
        .click();
    h.run_steps(2);
    let wb = h.state().workbench();
    let focused = wb.focused().expect("focus");
    assert_eq!(focused.sim.n_centers_rot(), 27, "the §20.5 cube");
    assert!(
        wb.runs().iter().any(|r| r.sim.n_centers_rot() == 0),
        "the run without the inner term flies beside it"
    );
    h.get_by_label("show body rates ω (§20)").click();
    h.run_steps(2);
    assert!(
        h.query_by_label("show velocity space").is_some(),
        "the velocity view turned to body rates"
    );
}

#[test]
fn hidden_plot_groups_are_remembered() {
    let mut h = app();
    h.get_by_label("gains").click();
    h.run_steps(2);
    assert!(!h.state().plot_groups().gains);
    let text = ron::to_string(&h.state().persisted()).expect("writes");
    let back: Persisted = ron::from_str(&text).expect("reads back");
    assert!(!back.plots.gains);
    assert_eq!(back, h.state().persisted());
}
