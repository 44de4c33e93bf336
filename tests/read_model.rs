//! The read model of a run reports what the state and the signals hold — position, velocity,
//! angles, rates, references and kernel weights at their SPEC §10.1 offsets — and its generation
//! stamp changes exactly when the model or the layout does, so a cache keyed on it refreshes
//! when it must and only then. Comparisons are exact: the read model copies numbers; the only
//! values it computes (weight norms, the user curves) are checked against the same formula.

mod common;

use nalgebra::Vector3;
use rkhs_mrac::sim::history::DEFAULT_CAPACITY;
use rkhs_mrac::sim::{Applied, Prepared, Simulation};

fn learning_cube() -> Simulation {
    let mut scenario = common::scenario("sine__rkhs_cube.json");
    scenario.outer_loop.dead_zone = 0.02;
    let mut sim = Simulation::new(scenario).expect("valid");
    sim.advance_to(2.0);
    sim
}

fn v3(x: &[f64], at: usize) -> Vector3<f64> {
    Vector3::new(x[at], x[at + 1], x[at + 2])
}

#[test]
fn the_read_model_reads_the_documented_offsets() {
    let sim = learning_cube();
    let x = sim.state();
    assert_eq!(sim.position_m(), v3(x, 0));
    assert_eq!(sim.velocity_mps(), v3(x, 3));
    assert_eq!(sim.euler_rad(), v3(x, 6));
    assert_eq!(sim.body_rates_radps(), v3(x, 9));
    assert_eq!(sim.reference_position_m(), v3(x, 12));
    assert_eq!(sim.reference_velocity_mps(), v3(x, 15));
    assert_eq!(sim.user_position_m(), sim.signals().r_user);
    assert_eq!(sim.user_velocity_mps(), sim.signals().v_user);
    assert_eq!(sim.n_centers(), 27);
    let norms = sim.center_weight_norms();
    assert_eq!(norms.len(), 27);
    assert!(norms.iter().any(|&w| w > 0.0), "the weights learned");
    for (i, norm) in norms.iter().enumerate() {
        let w = sim.center_weights(i).expect("centre");
        assert_eq!(w, [x[102 + 3 * i], x[103 + 3 * i], x[104 + 3 * i]]);
        assert_eq!(*norm, (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt());
    }
    assert_eq!(sim.center_weights(27), None);
    assert_eq!(sim.length_scale(), Some(0.8));
    assert_eq!(sim.dead_zones().outer, 0.02);
    assert_eq!(sim.dead_zones().inner_radps, 0.1);
    assert_eq!(
        sim.steady_state_start_s(),
        30.0,
        "k_ss = floor(3K/4) of 40 000 steps"
    );
    let sample = sim.sample();
    assert_eq!(sample.step, sim.step_index());
    assert_eq!(sample.position_m, sim.position_m());
    assert_eq!(sample.gains, sim.gain_norms());
    assert_eq!(sample.outer_adapting, sim.signals().outer_adapting);
}

#[test]
fn user_curves_sample_one_closed_period() {
    let sim = learning_cube();
    let trajectory = sim.model().trajectory();
    let period = trajectory.period_s();
    let curve = sim.user_curve(240);
    let velocities = sim.user_velocity_curve(240);
    assert_eq!((curve.len(), velocities.len()), (241, 241));
    for (k, (r, v)) in curve.iter().zip(&velocities).enumerate() {
        let p = trajectory.at(k as f64 * period / 240.0);
        assert_eq!((*r, *v), (p.position_m, p.velocity_mps), "point {k}");
    }
    // sin(2π) is 2.4e-16, not 0: the closing point equals the first to rounding.
    assert!((curve[240] - curve[0]).norm() < 1e-12);
}

#[test]
fn the_generation_changes_with_the_model_and_only_then() {
    let mut sim = learning_cube();
    let g0 = sim.generation();
    sim.advance(10);
    assert_eq!(sim.generation(), g0, "stepping keeps the model");
    assert!(sim.set_dead_zone(-1.0).is_err());
    assert_eq!(sim.generation(), g0, "a refused change changes nothing");
    sim.set_dead_zone(0.05).expect("valid");
    let g1 = sim.generation();
    assert_ne!(g1, g0, "a live change");
    sim.relocate_center(0, Vector3::new(-0.5, -0.45, -0.4))
        .expect("free spot");
    let g2 = sim.generation();
    assert_ne!(g2, g1, "a centre move");
    let mut bigger = sim.scenario().clone();
    bigger.controller.kind = rkhs_mrac::sim::ControllerKind::RkhsCube;
    bigger.rkhs.cube.n_per_axis = 4;
    let applied = sim.apply_or_restart(Prepared::new(bigger).expect("valid"));
    assert!(matches!(applied, Applied::Restarted(_)), "{applied:?}");
    assert_ne!(sim.generation(), g2, "a restart");
    assert_eq!(
        sim.clone().generation(),
        sim.generation(),
        "a copy is the same model"
    );
    let twin = Simulation::new(sim.scenario().clone()).expect("valid");
    assert_ne!(
        twin.generation(),
        sim.generation(),
        "two runs never share a stamp"
    );
}

#[test]
fn a_history_is_recorded_only_when_asked() {
    let mut plain = Simulation::new(common::scenario("sine__mrac.json")).expect("valid");
    plain.advance(100);
    assert!(plain.history().is_none() && plain.samples().is_empty());
    let mut recording = Simulation::new(common::scenario("sine__mrac.json"))
        .expect("valid")
        .with_history(DEFAULT_CAPACITY);
    recording.advance(100);
    assert_eq!(recording.samples().len(), 101, "samples 0…100");
    assert_eq!(recording.samples()[0].step, 0);
    assert_eq!(
        plain.state(),
        recording.state(),
        "recording changes no number"
    );
    let mut longer = recording.scenario().clone();
    longer.horizon_s = 20.0;
    let applied = recording.apply_or_restart(Prepared::new(longer).expect("valid"));
    assert!(matches!(applied, Applied::Restarted(_)), "{applied:?}");
    assert_eq!(
        recording.samples().len(),
        1,
        "a restart keeps recording, from t = 0"
    );
}

#[test]
fn diagnostics_after_a_live_change_are_those_of_the_new_model() {
    let mut sim = learning_cube();
    let before = sim.static_diagnostics().clone();
    sim.set_dead_zone(0.05).expect("valid");
    assert_eq!(
        sim.static_diagnostics(),
        &before,
        "d is not an input of §7.5"
    );
    let mut wider = sim.scenario().clone();
    wider.rkhs.length_scale = 1.0;
    sim.apply(wider.clone()).expect("live");
    let fresh = Simulation::new(wider)
        .expect("valid")
        .static_diagnostics()
        .clone();
    assert_eq!(sim.static_diagnostics(), &fresh);
    assert_ne!(fresh, before);
}
