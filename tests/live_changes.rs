//! The stepping API the app drives: parameters change mid-run without a restart (dead zone,
//! disturbance, centre positions), each centre keeps its learned weights, refused changes leave the
//! run untouched, and the plotted history stays bounded over long runs.

mod common;

use nalgebra::Vector3;
use rkhs_mrac::sim::history::DEFAULT_CAPACITY;
use rkhs_mrac::sim::{ChangeError, ControllerKind, DisturbanceKind, Simulation, Status};

fn sim(name: &str) -> Simulation {
    Simulation::new(common::scenario(name))
        .expect("valid scenario")
        .with_history(DEFAULT_CAPACITY)
}

#[test]
fn dead_zone_changes_live() {
    let mut s = sim("sine__rkhs_cube.json");
    s.advance_to(5.0);
    let state_before = s.state().to_vec();
    s.set_dead_zone(0.02).expect("valid width");
    assert_eq!(s.state(), &state_before[..], "the state is kept");
    assert_eq!(s.scenario().outer_loop.dead_zone, 0.02);
    assert_eq!(s.model().outer().dead_zone, 0.02);
    let theta_n_before: f64 = s.samples().last().expect("samples").gains.theta_n;
    s.advance_to(10.0);
    // With d = 0.02 < ‖e‖ ≈ 0.07 adaptation runs and the kernel weights move (until the learned
    // term brings ‖e‖ below d).
    assert!(s.samples().iter().any(|x| x.t_s > 5.0 && x.outer_adapting));
    let theta_n_after = s.samples().last().expect("samples").gains.theta_n;
    assert!(theta_n_after != theta_n_before);
    let err = s.set_dead_zone(-1.0).expect_err("negative width");
    assert!(matches!(err, ChangeError::Invalid(_)), "{err}");
    assert_eq!(
        s.scenario().outer_loop.dead_zone,
        0.02,
        "refused change leaves d as it was"
    );
}

#[test]
fn disturbance_switches_live() {
    let mut s = sim("sine__mrac.json");
    s.advance_to(2.0);
    assert!(s.signals().disturbance_n > 0.0);
    s.set_disturbance(DisturbanceKind::None).expect("valid");
    assert_eq!(
        s.signals().disturbance_n,
        0.0,
        "the current signals reflect the change"
    );
    s.advance(10);
    assert_eq!(s.signals().disturbance_n, 0.0);
    assert_eq!(s.scenario().disturbance.kind, DisturbanceKind::None);
    // Square wave: 0 on [0, π/2), A on [π/2, π), 0 on [π, 3π/2), …
    s.set_disturbance(DisturbanceKind::Square).expect("valid");
    assert_eq!(
        s.signals().disturbance_n,
        0.6,
        "t ≈ 2.01 s lies in [π/2, π)"
    );
    s.advance_to(3.3);
    assert_eq!(
        s.signals().disturbance_n,
        0.0,
        "t = 3.3 s lies in [π, 3π/2)"
    );
}

#[test]
fn moving_a_centre_rebuilds_the_gram_matrix_and_keeps_the_weights() {
    let mut s = sim("sine__rkhs_cube.json");
    s.set_dead_zone(0.02).expect("valid");
    s.advance_to(3.0);
    let weights: Vec<[f64; 3]> = (0..27)
        .map(|i| s.center_weights(i).expect("centre"))
        .collect();
    assert!(
        weights.iter().any(|w| w.iter().any(|&x| x != 0.0)),
        "weights learned"
    );
    let k_before = s.model().rkhs().expect("RKHS").gram().matrix.clone();
    let target = Vector3::new(0.1, 0.05, 0.0);
    s.relocate_center(13, target).expect("free spot");
    assert_eq!(s.centers()[13], target);
    assert_eq!(s.scenario().controller.kind, ControllerKind::RkhsCustom);
    assert_eq!(s.scenario().rkhs.custom.centers.len(), 27);
    let term = s.model().rkhs().expect("RKHS");
    let k_after = &term.gram().matrix;
    assert!(
        k_after[(13, 14)] != k_before[(13, 14)],
        "K row of the moved centre changed"
    );
    assert_eq!(
        k_after[(0, 1)],
        k_before[(0, 1)],
        "K entries of other centres unchanged"
    );
    let identity = k_after * &term.gram().inverse;
    assert!(
        (identity - nalgebra::DMatrix::identity(27, 27)).norm() < 1e-12,
        "K⁻¹ rebuilt"
    );
    for (i, w) in weights.iter().enumerate() {
        assert_eq!(
            s.center_weights(i).expect("centre"),
            *w,
            "centre {i} keeps its weights"
        );
    }
    s.advance_to(4.0);
    assert_eq!(*s.status(), Status::Running);
}

#[test]
fn moving_a_centre_onto_another_is_refused() {
    let mut s = sim("sine__rkhs_torus.json");
    s.advance(100);
    let centres = s.centers().to_vec();
    let err = s.relocate_center(4, centres[7]).expect_err("coincident");
    let msg = err.to_string();
    assert!(
        msg.contains("rkhs.custom.centers[4]") && msg.contains("coincide with centre 7"),
        "{msg}"
    );
    assert_eq!(s.centers(), &centres[..], "nothing moved");
    assert_eq!(s.scenario().controller.kind, ControllerKind::RkhsTorus);
    assert!(
        s.relocate_center(99, Vector3::zeros()).is_err(),
        "no such centre"
    );
}

#[test]
fn changing_the_number_of_centres_needs_a_restart() {
    let mut s = sim("sine__rkhs_cube.json");
    s.advance(10);
    let mut bigger = s.scenario().clone();
    bigger.rkhs.cube.n_per_axis = 4;
    let err = s.apply(bigger).expect_err("N changes");
    assert!(matches!(err, ChangeError::NeedsRestart(_)), "{err}");
    assert_eq!(s.centers().len(), 27);
    let mut longer = s.scenario().clone();
    longer.dt_s = 5e-4;
    assert!(matches!(s.apply(longer), Err(ChangeError::NeedsRestart(_))));
    // Same N, different length scale: live.
    let mut wider = s.scenario().clone();
    wider.rkhs.length_scale = 1.0;
    s.apply(wider).expect("live change");
    assert_eq!(s.model().rkhs().expect("RKHS").length_scale(), 1.0);
}

#[test]
fn history_stays_bounded_and_keeps_short_adaptation_bursts() {
    let mut s = sim("sine__rkhs_cube.json");
    s.run_to_end();
    let h = s.history().expect("recording");
    let samples = h.samples();
    assert!(
        samples.len() <= DEFAULT_CAPACITY,
        "{} samples",
        samples.len()
    );
    assert!(samples.len() > DEFAULT_CAPACITY / 4);
    assert!(h.stride() > 1);
    assert_eq!(samples[0].t_s, 0.0);
    assert!(samples.last().expect("samples").t_s > 39.9);
    assert!(
        samples
            .windows(2)
            .all(|w| w[1].step - w[0].step == h.stride())
    );
    // With the table values the outer law is on for 95 steps only, between t ≈ 0.24 s and 0.33 s
    // (SPEC §18); the downsampled flags must still show that burst.
    assert!(
        samples
            .iter()
            .take_while(|x| x.t_s < 0.5)
            .any(|x| x.outer_adapting)
    );
    assert!(
        samples
            .iter()
            .filter(|x| x.t_s > 1.0)
            .all(|x| !x.outer_adapting)
    );
    assert_eq!(h.center_weights(samples.len() - 1).len(), 27);
}

#[test]
fn relocating_a_centre_equals_flying_the_custom_layout_it_makes() {
    // The move's mechanism rebuilds only the kernel term; applying the custom scenario rebuilds
    // the whole model. Both must give the same Gram inverse and the same states, bit for bit.
    let mut moved = sim("sine__rkhs_torus.json");
    moved.set_dead_zone(0.02).expect("valid");
    moved.advance_to(2.0);
    let mut applied = moved.clone();
    let target = Vector3::new(0.2, -0.1, 0.05);
    moved.relocate_center(5, target).expect("free spot");
    let mut custom = applied.scenario().clone();
    custom.controller.kind = ControllerKind::RkhsCustom;
    custom.rkhs.custom.centers = applied.centers().iter().map(|c| [c.x, c.y, c.z]).collect();
    custom.rkhs.custom.centers[5] = [target.x, target.y, target.z];
    applied.apply(custom).expect("live");
    assert_eq!(moved.scenario(), applied.scenario());
    let gram = |s: &Simulation| s.model().rkhs().expect("RKHS").gram().inverse.clone();
    assert_eq!(gram(&moved), gram(&applied));
    moved.advance(500);
    applied.advance(500);
    assert_eq!(moved.state(), applied.state());
}
