//! Invariants of the SPEC Part II extensions (§19–§23) that hold beyond the reference points:
//!
//! * every extension off (or present but unable to act) changes no bit of a v1 run — the state
//!   layout, the states and the metrics (SPEC Part II preamble);
//! * clamps that do not bind leave the hedge exactly 0 (21.3), (21.4);
//! * the inner kernel weights do not move inside the inner dead zone (20.4);
//! * the bordered inverse stays the inverse: after 50 additions it equals a fresh Cholesky
//!   inverse to 1e−9 (its rounding grows with each update, far slower than that);
//! * growth never exceeds `max_centers` and never adds two centres within `min_interval_s`;
//! * a run whose state grows keeps its read model, history, generation and live changes honest;
//! * a non-finite stage input stops the run at `t_{k+1}` without a panic (SPEC §11).

mod common;

use nalgebra::Vector3;
use rkhs_mrac::sim::closed_loop::{ClosedLoop, layout};
use rkhs_mrac::sim::history::DEFAULT_CAPACITY;
use rkhs_mrac::sim::rkhs::RkhsTerm;
use rkhs_mrac::sim::rkhs::diagnostics::PlaneSlice;
use rkhs_mrac::sim::rkhs::kernel::Kernel;
use rkhs_mrac::sim::{ControllerKind, Metrics, Scenario, Simulation, Status, run};
use serde_json::json;

fn lcg(seed: &mut u64) -> f64 {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    ((*seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
}

fn short(name: &str, horizon_s: f64, dead_zone: f64) -> Scenario {
    let mut s = common::scenario(name);
    s.horizon_s = horizon_s;
    s.outer_loop.dead_zone = dead_zone;
    s
}

/// States `x_0 … x_K` of a run, each with its length.
fn states(scenario: Scenario) -> Vec<Vec<f64>> {
    let mut sim = Simulation::new(scenario).expect("valid");
    let mut out = vec![sim.state().to_vec()];
    while sim.status().is_running() {
        sim.step();
        out.push(sim.state().to_vec());
    }
    out
}

fn bits(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

#[test]
fn a_v1_file_reads_as_before_and_writes_the_v2_blocks_at_their_defaults() {
    for (name, s) in common::default_scenarios() {
        let mut doc: serde_json::Value = serde_json::from_str(&s.to_json_pretty()).expect("json");
        assert_eq!(doc["rkhs"]["kernel"], "wendland_3_1", "{name}");
        assert_eq!(doc["rkhs"]["growth"]["enabled"], false, "{name}");
        assert_eq!(doc["inner_loop"]["rkhs"]["enabled"], false, "{name}");
        assert_eq!(
            doc["actuators"],
            json!({"thrust_min_n": null, "thrust_max_n": null,
                   "torque_max_nm": [null, null, null], "hedging": false}),
            "{name}"
        );
        // The same file with the v2 blocks spelled out is the same scenario.
        doc["rkhs"]["kernel"] = json!("wendland_3_1");
        assert_eq!(Scenario::from_value(doc).expect("valid"), s, "{name}");
    }
}

#[test]
fn extensions_that_cannot_act_change_no_bit() {
    // Adapting runs (d = 0.05 opens the outer dead zone) of both an MRAC and an RKHS controller.
    for name in ["sine__rkhs_cube.json", "square__mrac.json"] {
        let plain = short(name, 1.0, 0.05);
        let want = states(plain.clone());
        let n_base = want[0].len();

        let mut inert: Vec<(&str, Scenario)> = Vec::new();
        let mut s = plain.clone();
        s.rkhs.kernel = Kernel::Wendland31;
        inert.push(("explicit default kernel", s));
        let mut s = plain.clone();
        s.actuators.thrust_min_n = Some(0.0);
        s.actuators.thrust_max_n = Some(1e6);
        s.actuators.torque_max_nm = [Some(1e6); 3];
        s.actuators.hedging = true;
        inert.push(("bounds that never bind, hedging on", s));
        if plain.controller.kind.is_rkhs() {
            let mut s = plain.clone();
            s.rkhs.growth.enabled = true;
            s.rkhs.growth.max_centers = plain.n_centers() as u32;
            inert.push(("growth with no room", s));
        }
        for (what, s) in inert {
            let got = states(s);
            assert_eq!(got.len(), want.len(), "{name}, {what}");
            for (k, (g, w)) in got.iter().zip(&want).enumerate() {
                assert_eq!(bits(g), bits(w), "{name}, {what}: x_{k}");
            }
        }

        // An inner kernel term that cannot learn (γ_N,rot = 0) leaves the v1 part of every
        // state as it was and its own weights at exactly 0 — with the inner dead zone open at
        // every stage (d_rot = 0; the inner MRAC rates at 0 keep that stable, SPEC §20.5).
        let mut p = plain.clone();
        p.inner_loop.dead_zone = 0.0;
        p.inner_loop.gamma_x = 0.0;
        p.inner_loop.gamma_r = 0.0;
        p.inner_loop.gamma_theta = 0.0;
        let mut s = p.clone();
        s.inner_loop.rkhs.enabled = true;
        s.inner_loop.rkhs.gamma = 0.0;
        let want = states(p);
        let got = states(s);
        assert_eq!(got.len(), want.len(), "{name}: the whole horizon");
        for (k, (g, w)) in got.iter().zip(&want).enumerate() {
            assert_eq!(g.len(), n_base + 81, "{name}: N_rot = 27 appended");
            assert_eq!(
                bits(&g[..n_base]),
                bits(w),
                "{name}, inert inner term: x_{k}"
            );
            assert!(g[n_base..].iter().all(|&v| v == 0.0), "{name}: x_{k}");
        }
    }
}

#[test]
fn v1_metrics_gain_only_the_v2_fields_that_apply() {
    let result = run(short("sine__rkhs_cube.json", 0.5, 0.2), "x", || 0.0, |_| {}).expect("runs");
    let Metrics::Finite(m) = &result.metrics else {
        panic!("finite");
    };
    assert_eq!(m.time_thrust_saturated_s, 0.0);
    assert_eq!(m.time_torque_saturated_s, 0.0);
    let kernel = m.kernel.as_ref().expect("RKHS metrics");
    assert_eq!((kernel.n_centers_final, kernel.centers_added), (27, 0));
    assert_eq!(kernel.last_center_added_at_s, None);
    assert!(m.inner_kernel.is_none());
    let v: serde_json::Value = serde_json::from_str(&result.to_json_pretty()).expect("json");
    assert!(
        v["metrics"]["last_center_added_at_s"].is_null(),
        "written as null"
    );
    assert!(v["metrics"].get("n_centers_rot").is_none());

    let result = run(short("sine__mrac.json", 0.5, 0.2), "x", || 0.0, |_| {}).expect("runs");
    let v: serde_json::Value = serde_json::from_str(&result.to_json_pretty()).expect("json");
    assert!(
        v["metrics"].get("n_centers_final").is_none(),
        "MRAC has no kernel"
    );
    assert_eq!(v["metrics"]["time_torque_saturated_s"], 0.0);
}

#[test]
fn clamps_that_do_not_bind_leave_the_hedge_exactly_zero() {
    let s = common::scenario("sine__rkhs_cube.json");
    let mut bounded = s.clone();
    bounded.actuators.thrust_min_n = Some(1e-3);
    bounded.actuators.thrust_max_n = Some(1e9);
    bounded.actuators.torque_max_nm = [Some(1e9), None, Some(1e9)];
    bounded.actuators.hedging = true;
    let free = ClosedLoop::new(&s).expect("model");
    let hedged = ClosedLoop::new(&bounded).expect("model");
    let mut seed = 5;
    for _ in 0..200 {
        let x: Vec<f64> = (0..free.state_len())
            .map(|_| 0.3 * lcg(&mut seed))
            .collect();
        let t = 10.0 * lcg(&mut seed).abs();
        let (mut a, mut b) = (vec![0.0; x.len()], vec![0.0; x.len()]);
        let sa = free.derivative(t, &x, &mut a, &mut free.workspace());
        let sb = hedged.derivative(t, &x, &mut b, &mut hedged.workspace());
        assert!(!sb.thrust_saturated && !sb.torque_saturated);
        assert_eq!(sb.delta_mu, Vector3::zeros());
        assert_eq!(sb.delta_tau, Vector3::zeros());
        assert_eq!(
            bits(sb.vdot_ref_hedged.as_slice()),
            bits(sa.vdot_ref.as_slice())
        );
        assert_eq!(bits(&a), bits(&b), "ẋ identical at t = {t}");
        assert_eq!(sb.u1_sat.to_bits(), sb.u1.to_bits());
        assert_eq!(sb.tau_sat, sb.tau);
    }
}

#[test]
fn a_clamp_that_binds_feeds_back_exactly_what_it_took() {
    let mut s = common::scenario("sine__mrac.json");
    s.actuators.thrust_max_n = Some(5.0);
    s.actuators.torque_max_nm = [Some(1e-3), None, None];
    s.actuators.hedging = true;
    let model = ClosedLoop::new(&s).expect("model");
    let mut x = vec![0.0; model.state_len()];
    x[layout::OMEGA_C] = 0.5; // a roll-rate command, so that τ_x ≠ 0
    let mut dx = vec![0.0; x.len()];
    let sig = model.derivative(0.3, &x, &mut dx, &mut model.workspace());
    assert!(sig.thrust_saturated && sig.torque_saturated);
    assert_eq!(sig.u1_sat, 5.0);
    assert_eq!(sig.tau_sat.x, 1e-3_f64.copysign(sig.tau.x));
    assert_eq!(sig.delta_tau.x, sig.tau.x - sig.tau_sat.x);
    assert_eq!((sig.delta_tau.y, sig.delta_tau.z), (0.0, 0.0));
    // μ − μ_ach: what the clamped thrust did not deliver, along the desired body z axis.
    assert!(sig.delta_mu.norm() > 0.0);
    let ach = sig.mu - sig.delta_mu;
    let expected = rkhs_mrac::sim::thrust::invert(&ach, 1.0, 9.81, 0.0);
    assert!(
        (expected.thrust_n - 5.0).abs() < 1e-12,
        "μ_ach needs u1_sat"
    );
    for k in 0..3 {
        assert_eq!(dx[layout::V_REF + k], sig.vdot_ref_hedged[k]);
        assert_eq!(dx[layout::OMEGA_REF + k], sig.omegadot_ref_hedged[k]);
    }
}

#[test]
fn inner_kernel_weights_do_not_move_inside_the_inner_dead_zone() {
    let s = common::scenario("v2_inner_rkhs__triangle.json");
    let model = ClosedLoop::new(&s).expect("model");
    let weights = model.layout().inner_kernel_weights();
    assert_eq!(weights.len(), 81);
    let mut seed = 9;
    let mut seen = [false; 2];
    for _ in 0..300 {
        let mut x: Vec<f64> = (0..model.state_len())
            .map(|_| 0.05 * lcg(&mut seed))
            .collect();
        // ‖e_ω‖ on either side of d_rot = 0.01.
        let scale = 0.004 * (1.0 + lcg(&mut seed)) * 4.0;
        for k in 0..3 {
            x[layout::OMEGA + k] = x[layout::OMEGA_REF + k] + scale * lcg(&mut seed);
        }
        let mut dx = vec![f64::NAN; x.len()];
        let sig = model.derivative(1.0, &x, &mut dx, &mut model.workspace());
        seen[usize::from(sig.inner_adapting)] = true;
        let moving = dx[weights.clone()].iter().any(|&d| d != 0.0);
        if sig.e_rot_norm < s.inner_loop.dead_zone {
            assert!(!sig.inner_adapting && !moving, "‖e_ω‖ = {}", sig.e_rot_norm);
            assert!(dx[weights.clone()].iter().all(|&d| d == 0.0));
        } else {
            assert!(sig.inner_adapting);
        }
    }
    assert_eq!(seen, [true, true], "both sides of the dead zone were tried");
}

/// A growth run from one centre along the loop with a narrow kernel, so that it adds many.
fn growing(kernel: Kernel, max_centers: u32, min_interval_s: f64) -> Scenario {
    let mut s = common::scenario("v2_growth__sine.json");
    s.rkhs.kernel = kernel;
    s.rkhs.length_scale = 0.1;
    s.rkhs.growth.max_centers = max_centers;
    s.rkhs.growth.min_interval_s = min_interval_s;
    s.horizon_s = 20.0;
    s
}

#[test]
fn bordered_inverse_equals_a_fresh_cholesky_inverse_after_50_additions() {
    for kernel in [Kernel::Wendland31, Kernel::Wendland33, Kernel::Gaussian] {
        let mut sim = Simulation::new(growing(kernel, 51, 0.0)).expect("valid");
        while sim.status().is_running() && sim.centers_added() < 50 {
            sim.step();
        }
        assert_eq!(sim.centers_added(), 50, "{}: 50 additions", kernel.as_str());
        let term = sim.model().rkhs().expect("RKHS");
        let fresh =
            RkhsTerm::new(term.centers().to_vec(), term.length_scale(), kernel).expect("Gram");
        let gap = (&term.gram().inverse - &fresh.gram().inverse).amax();
        assert!(
            gap < 1e-9,
            "{}: |K⁻¹_bordered − K⁻¹_fresh| = {gap:e}",
            kernel.as_str()
        );
        assert_eq!(term.gram().matrix, fresh.gram().matrix, "K itself is exact");
    }
}

#[test]
fn growth_respects_max_centers_and_min_interval() {
    for (max, interval) in [(12u32, 0.05), (30, 0.013), (200, 0.0)] {
        let mut sim = Simulation::new(growing(Kernel::Wendland31, max, interval)).expect("valid");
        let mut added_at: Vec<f64> = Vec::new();
        while sim.status().is_running() {
            let n = sim.n_centers();
            sim.step();
            let grown = sim.n_centers() - n;
            assert!(grown <= 1, "at most one centre per step");
            if grown == 1 {
                added_at.push(sim.time_s());
            }
            assert!(sim.n_centers() <= max as usize);
        }
        assert_eq!(added_at.len(), sim.centers_added());
        assert_eq!(sim.last_center_added_at_s(), added_at.last().copied());
        assert!(!added_at.is_empty());
        for w in added_at.windows(2) {
            assert!(w[1] - w[0] >= interval, "{w:?} closer than {interval}");
        }
        if max < 200 {
            assert_eq!(sim.n_centers(), max as usize, "fills up to N_max");
        }
    }
}

#[test]
fn a_growing_run_keeps_its_read_model_history_and_generation_in_step() {
    let mut sim = Simulation::new(growing(Kernel::Wendland31, 60, 0.02))
        .expect("valid")
        .with_history(100_000);
    let mut generation = sim.generation();
    while sim.status().is_running() && sim.time_s() < 5.0 {
        let n = sim.n_centers();
        sim.step();
        let grew = sim.n_centers() != n;
        assert_eq!(sim.generation() != generation, grew, "t = {}", sim.time_s());
        generation = sim.generation();
        assert_eq!(sim.centers().len(), sim.n_centers());
        assert_eq!(sim.state().len(), sim.layout().state_len());
        assert_eq!(sim.center_weight_norms().len(), sim.n_centers());
        // f̂_N from the read model is the sample's, bit for bit.
        let sample = sim.sample();
        let f = sim.learned_force_at(&sim.velocity_mps()).expect("kernel");
        assert_eq!(f, sample.learned_force_n);
        assert_eq!(sample.n_centers, sim.n_centers());
    }
    assert!(sim.centers_added() > 10, "{} added", sim.centers_added());
    let history = sim.history().expect("history");
    for (i, s) in history.samples().iter().enumerate() {
        assert_eq!(history.center_weights(i).len(), s.n_centers, "sample {i}");
    }
    let first = history.samples().first().expect("samples");
    let last = history.samples().last().expect("samples");
    assert!(first.n_centers < last.n_centers);

    let slice = PlaneSlice {
        u: 0,
        w: 1,
        offset_mps: 0.0,
        lo: [-0.5, -0.5],
        hi: [0.5, 0.5],
        cells: [8, 5],
    };
    let map = sim.learned_force_slice(&slice).expect("kernel");
    assert_eq!(map.len(), 40);
    assert_eq!(Some(map[9]), sim.learned_force_at(&slice.cell_center(1, 1)));
}

#[test]
fn live_changes_and_a_drag_during_growth_keep_the_grown_centres() {
    let start = growing(Kernel::Wendland31, 200, 0.02);
    let mut sim = Simulation::new(start.clone()).expect("valid");
    sim.advance_to(3.0);
    let n = sim.n_centers();
    assert!(n > 5, "grown: N = {n}");
    let inverse = sim.model().rkhs().expect("RKHS").gram().inverse.clone();
    let state = sim.state().to_vec();

    // A dead-zone change is live: the grown centres and their bordered K⁻¹ stay, the scenario
    // still describes the layout the run started from.
    sim.set_dead_zone(0.1).expect("live");
    assert_eq!(sim.n_centers(), n);
    assert_eq!(sim.state(), state.as_slice());
    assert_eq!(sim.model().rkhs().expect("RKHS").gram().inverse, inverse);
    assert_eq!(
        sim.scenario().rkhs.custom.centers,
        start.rkhs.custom.centers
    );
    sim.set_disturbance(rkhs_mrac::sim::DisturbanceKind::Triangle)
        .expect("live");
    assert_eq!(sim.n_centers(), n);

    // A new length scale keeps the centres and rebuilds K⁻¹ for them.
    let mut wider = sim.scenario().clone();
    wider.rkhs.length_scale = 0.12;
    sim.apply(wider).expect("live");
    assert_eq!(sim.n_centers(), n);
    assert_eq!(sim.length_scale(), Some(0.12));

    // A drag: the scenario becomes the current layout, grown centres included; growth goes on.
    let target = sim.centers()[n - 1] + Vector3::new(0.0, 0.0, 0.3);
    sim.relocate_center(n - 1, target).expect("moves");
    assert_eq!(sim.scenario().controller.kind, ControllerKind::RkhsCustom);
    assert_eq!(sim.scenario().rkhs.custom.centers.len(), n);
    assert_eq!(sim.centers()[n - 1], target);
    let added = sim.centers_added();
    sim.advance_to(8.0);
    assert!(
        sim.centers_added() > added,
        "growth continues after the drag"
    );
    assert_eq!(
        sim.n_centers(),
        sim.scenario().n_centers() + sim.centers_added() - added
    );
    // Restarting with the scenario in force flies that layout from t = 0.
    let restarted = Simulation::new(sim.scenario().clone()).expect("valid");
    assert_eq!(restarted.n_centers(), n);
}

#[test]
fn the_scenario_of_a_growth_run_reproduces_it() {
    let s = short("v2_growth__sine.json", 3.0, 0.05);
    let a = run(s, "a", || 0.0, |_| {}).expect("runs");
    let b = run(a.scenario.clone(), "a", || 0.0, |_| {}).expect("runs");
    assert_eq!(a, b, "the result file's scenario flies the same run");
    let Metrics::Finite(m) = &a.metrics else {
        panic!("finite");
    };
    let kernel = m.kernel.as_ref().expect("RKHS");
    assert!(kernel.centers_added > 0);
    assert_eq!(
        a.static_diagnostics.rkhs.as_ref().map(|d| d.n_centers),
        Some(1),
        "static diagnostics of the initial layout"
    );
}

#[test]
fn nonfinite_stage_inputs_stop_the_run_at_the_next_step_without_panicking() {
    let mut names: Vec<String> = common::v2_example_scenarios()
        .into_iter()
        .map(|(n, _)| n)
        .collect();
    names.push("sine__rkhs_torus.json".to_owned());
    for name in names {
        let s = common::scenario(&name);
        let len = ClosedLoop::new(&s).expect("model").state_len();
        // Finite states whose stage arithmetic overflows: ‖v‖² (drag, kernel distance), the
        // gyroscopic regressor ω_y ω_z, the attitude filter's ω_f² term, and an angle whose
        // second stage is ±∞ (then sin, cos(±∞) = NaN inside F).
        let cases: [&[(usize, f64)]; 4] = [
            &[(layout::V, 1e200)],
            &[(layout::OMEGA + 1, -1e160), (layout::OMEGA + 2, 1e160)],
            &[(layout::ETA_C_DOT, 1e308)],
            &[(layout::ETA, 1.797e308), (layout::OMEGA, 1.5e308)],
        ];
        for case in cases {
            let mut x = vec![0.0; len];
            for &(at, value) in case {
                x[at] = value;
            }
            let mut sim = Simulation::with_state(s.clone(), 7, x).expect("valid");
            sim.step();
            match sim.status() {
                Status::Diverged { t_s, .. } => assert_eq!(*t_s, 8.0 * s.dt_s, "{name}"),
                other => panic!("{name}: {case:?} gave {other}"),
            }
            let Some(Metrics::Diverged(m)) = sim.metrics() else {
                panic!("{name}: diverged metrics");
            };
            assert_eq!(m.nonfinite_at_s, 8.0 * s.dt_s);
            assert_eq!((m.simulated_time_s, m.n_steps), (s.horizon_s, s.n_steps()));
        }
    }
}

#[test]
fn global_kernels_make_every_centre_active() {
    for kernel in [Kernel::Gaussian, Kernel::InverseMultiquadric] {
        let mut s = common::scenario("sine__rkhs_cube.json");
        s.rkhs.kernel = kernel;
        s.rkhs.cube.n_per_axis = 5;
        s.rkhs.cube.spacing = 0.2;
        s.rkhs.length_scale = 0.4;
        let mut sim = Simulation::new(s).expect("valid");
        sim.advance(100);
        assert_eq!(sim.n_active_centers(), 125, "{}", kernel.as_str());
        let term = sim.model().rkhs().expect("RKHS");
        let far = Vector3::new(5.0, -5.0, 5.0);
        assert!(term.kernel_vector(&far).iter().all(|&k| k > 0.0));
    }
    // A compactly supported kernel on the same cube: the grid finds the few within ℓ.
    let mut s = common::scenario("sine__rkhs_cube.json");
    s.rkhs.kernel = Kernel::Wendland32;
    s.rkhs.cube.n_per_axis = 5;
    s.rkhs.cube.spacing = 0.2;
    s.rkhs.length_scale = 0.4;
    let sim = Simulation::new(s).expect("valid");
    assert!(sim.n_active_centers() < 125);
}

#[test]
fn a_long_run_records_history_within_its_capacity_while_growing() {
    let mut sim = Simulation::new(growing(Kernel::Wendland31, 80, 0.05))
        .expect("valid")
        .with_history(DEFAULT_CAPACITY);
    sim.run_to_end();
    let history = sim.history().expect("history");
    assert!(history.samples().len() <= DEFAULT_CAPACITY);
    let last = history.samples().last().expect("samples");
    assert_eq!(last.n_centers, sim.n_centers());
    assert_eq!(
        history.center_weights(history.samples().len() - 1).len(),
        sim.n_centers()
    );
}
