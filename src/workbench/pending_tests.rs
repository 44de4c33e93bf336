//! Runs built off the frame: a large build is pending (the old runs fly on), a newer command
//! supersedes it, a refusal keeps the runs, progress only grows and reaches 1, and the runs it
//! builds are those of the synchronous build, bit for bit — whichever driver ran it.
use super::*;
use crate::sim::Simulation;
use crate::sim::rkhs::kernel::Kernel;
use crate::sim::scenario::ControllerKind;

/// A 6×6×6 cube (216 centres): about 1.2·10⁷ units, well above [`SYNC_MAX_WORK`].
fn big_cube() -> ScenarioEdit {
    ScenarioEdit::Cube {
        n_per_axis: 6,
        spacing: 0.8 / 5.0,
    }
}

fn cube_run(wb: &Workbench) -> &Run {
    wb.runs()
        .iter()
        .find(|r| r.kind() == ControllerKind::RkhsCube)
        .expect("the default settings fly the cube")
}

fn bits(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

#[test]
fn presets_and_small_edits_build_in_their_own_frame() {
    let mut wb = Workbench::new(Settings::default());
    for preset in Preset::ALL {
        wb.apply(RunControl::ApplyPreset(preset));
        assert!(!wb.is_building(), "{preset:?} built at once");
    }
    wb.apply(ScenarioEdit::LengthScale(0.7));
    assert!(!wb.is_building());
}

#[test]
fn a_large_build_is_pending_while_the_old_runs_fly_on() {
    let mut wb = Workbench::new(Settings::default());
    let generation = cube_run(&wb).sim.generation();
    wb.apply(big_cube());
    assert!(wb.is_building());
    let p = wb.build_progress().expect("pending");
    assert_eq!(
        (p.kind, p.centers, p.fraction),
        (BuildKind::Change, 216, 0.0)
    );
    assert_eq!(
        wb.settings().scenario.rkhs.cube.n_per_axis,
        6,
        "the field shows the edit"
    );
    assert!(wb.advance_frame(0.1) > 0, "the old runs keep flying");
    assert_eq!(cube_run(&wb).sim.generation(), generation);
    assert_eq!(cube_run(&wb).sim.centers().len(), 27);
    // A drag would move a centre of a run about to be replaced.
    wb.apply(RunControl::MoveCenter {
        index: 0,
        position: [0.1, 0.2, 0.3],
    });
    let n = wb.notice().expect("refused");
    assert!(
        n.text.starts_with("move refused: runs are being built"),
        "{}",
        n.text
    );
    wb.finish_build();
    assert!(!wb.is_building());
    assert_eq!(cube_run(&wb).sim.centers().len(), 216);
    assert!(
        wb.notice()
            .expect("info")
            .text
            .contains("restarted rkhs_cube")
    );
}

#[test]
fn progress_only_grows_and_reaches_one() {
    let mut wb = Workbench::new(Settings::default());
    wb.apply(big_cube());
    let mut last = 0.0;
    let mut calls = 0;
    while let Some(p) = wb.build_progress() {
        assert!(
            p.fraction >= last && p.fraction <= 1.0,
            "{last} → {}",
            p.fraction
        );
        assert!(p.fraction > last || calls == 0);
        last = p.fraction;
        wb.advance_build(200_000);
        calls += 1;
    }
    assert!(calls > 20, "sliced: {calls} calls");
    assert!(last > 0.95, "the last slice started at {last}");
    // The worker's path: everything done, reported before the result is delivered.
    wb.apply(ScenarioEdit::Cube {
        n_per_axis: 7,
        spacing: 0.8 / 6.0,
    });
    let job = wb.take_build_job().expect("a job");
    assert!(wb.take_build_job().is_none(), "taken once");
    let done = job.run();
    assert_eq!(wb.build_progress().expect("pending").fraction, 1.0);
    wb.deliver_build(done);
    assert!(!wb.is_building());
    assert_eq!(cube_run(&wb).sim.centers().len(), 343);
}

#[test]
fn a_built_run_equals_the_synchronous_build_bit_for_bit() {
    for driver in ["slices", "worker"] {
        let mut wb = Workbench::new(Settings::default());
        wb.apply(big_cube());
        match driver {
            "slices" => {
                while wb.is_building() {
                    wb.advance_build(50_000);
                }
            }
            _ => {
                let done = wb.take_build_job().expect("a job").run();
                wb.deliver_build(done);
            }
        }
        let run = cube_run(&wb);
        let scenario = wb.scenario_for(&run.spec).expect("valid");
        let mut sync = Simulation::new(scenario).expect("valid");
        let mut built = run.sim.clone();
        let (a, b) = (
            sync.model().rkhs().expect("rkhs"),
            built.model().rkhs().expect("rkhs"),
        );
        assert_eq!(
            bits(a.gram().inverse.as_slice()),
            bits(b.gram().inverse.as_slice())
        );
        sync.advance(300);
        built.advance(300);
        assert_eq!(bits(sync.state()), bits(built.state()), "{driver}");
    }
}

#[test]
fn a_newer_command_supersedes_a_pending_build() {
    let mut wb = Workbench::new(Settings::default());
    wb.apply(big_cube());
    let stale = wb.take_build_job().expect("a job");
    // An edit on top of a pending edit: one change with both.
    wb.apply(ScenarioEdit::LengthScale(0.3));
    assert!(wb.is_building());
    let s = &wb.settings().scenario;
    assert_eq!((s.rkhs.cube.n_per_axis, s.rkhs.length_scale), (6, 0.3));
    // The superseded job sees nobody waiting and stops; were it delivered, it is ignored.
    let stale = stale.run();
    wb.deliver_build(stale);
    assert!(wb.is_building(), "the stale result was ignored");
    assert_eq!(wb.build_progress().expect("pending").fraction, 0.0);
    // Another kind of command on top: every run is rebuilt from the settings as they stand.
    wb.apply(RunControl::SetCompared(
        RunSpec::plain(ControllerKind::Baseline),
        true,
    ));
    assert_eq!(
        wb.build_progress().expect("pending").kind,
        BuildKind::AddRun
    );
    wb.finish_build();
    let kinds: Vec<_> = wb.runs().iter().map(Run::kind).collect();
    assert_eq!(kinds.len(), 4);
    assert!(kinds.contains(&ControllerKind::Baseline));
    let cube = cube_run(&wb);
    assert_eq!(cube.sim.centers().len(), 216);
    assert_eq!(cube.sim.length_scale(), Some(0.3));
    assert!(
        wb.runs().iter().all(|r| r.sim.step_index() == 0),
        "restarted"
    );
}

#[test]
fn a_refused_build_keeps_the_runs_and_names_the_field() {
    let mut wb = Workbench::new(Settings::default());
    wb.apply(RunControl::Step(0.2));
    let before = wb.settings().clone();
    let generations: Vec<_> = wb.runs().iter().map(|r| r.sim.generation()).collect();
    // A Gaussian over 216 centres with ℓ far beyond the cube: K is nearly all ones.
    wb.apply(big_cube());
    wb.apply(ScenarioEdit::Kernel(Kernel::Gaussian));
    wb.apply(ScenarioEdit::LengthScale(20.0));
    assert!(wb.is_building(), "refused only by the factor");
    wb.finish_build();
    assert!(!wb.is_building());
    let n = wb.notice().expect("a warning");
    assert_eq!(n.level, Level::Warning);
    assert!(
        n.text.starts_with("change refused: rkhs_cube: rkhs.cube: "),
        "{}",
        n.text
    );
    assert_eq!(wb.settings(), &before, "the settings of the runs on screen");
    let now: Vec<_> = wb.runs().iter().map(|r| r.sim.generation()).collect();
    assert_eq!(now, generations, "the runs are untouched");
    assert_eq!(cube_run(&wb).sim.step_index(), 200);
}
