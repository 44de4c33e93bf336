//! Physical and numerical invariants of the core that hold for any parameters, not only at the
//! reference points: the Lyapunov solution, the Gram matrix, the kernel's compact support, the dead
//! zones, the result file, and how a divergent run is reported.

mod common;

use nalgebra::{DMatrix, Vector3};
use rkhs_mrac::sim::closed_loop::{ClosedLoop, layout};
use rkhs_mrac::sim::lyapunov;
use rkhs_mrac::sim::outer_loop::reference_matrix;
use rkhs_mrac::sim::rkhs::RkhsTerm;
use rkhs_mrac::sim::rkhs::gram::symmetric_spectrum;
use rkhs_mrac::sim::rkhs::kernel::{Kernel, kernel, wendland};
use rkhs_mrac::sim::{Metrics, RunResult, Scenario, Simulation, Status, run};

/// A deterministic pseudo-random sequence in [−1, 1) (no dependency, reproducible).
fn lcg(seed: &mut u64) -> f64 {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    ((*seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
}

#[test]
fn lyapunov_residual_vanishes_and_p_is_positive_definite() {
    // Residual relative to ‖Q‖ at rounding level: the 36×36 LU solve is backward stable.
    for (kp, kd, q) in [
        (8.0, 8.0, 4e-3),
        (2.0, 5.0, 1.0),
        (30.0, 3.0, 0.5),
        (1.0, 1.5, 1e-2),
    ] {
        let a = reference_matrix(kp, kd);
        let qm = DMatrix::from_diagonal_element(6, 6, q);
        let p = lyapunov::solve(&a, &qm).expect("solvable");
        let residual = a.transpose() * &p + &p * &a + &qm;
        assert!(
            residual.norm() < 1e-12 * q.max(1.0),
            "kp={kp} kd={kd}: ‖res‖ = {:e}",
            residual.norm()
        );
        assert!(
            lyapunov::is_positive_definite(&p),
            "P not positive definite for kp={kp} kd={kd}"
        );
        assert_eq!(p, p.transpose());
    }
}

#[test]
fn gram_matrix_is_symmetric_positive_definite() {
    let mut seed = 7;
    for n in [1, 5, 27, 60] {
        let centers: Vec<Vector3<f64>> = (0..n)
            .map(|_| Vector3::new(lcg(&mut seed), lcg(&mut seed), lcg(&mut seed)) * 0.5)
            .collect();
        let term = RkhsTerm::new(centers, 0.8, Kernel::default()).expect("distinct centres");
        let k = &term.gram().matrix;
        assert_eq!(k, &k.transpose(), "N={n}: K symmetric");
        let (lo, _) = symmetric_spectrum(k);
        assert!(lo > 0.0, "N={n}: λ_min(K) = {lo:e}");
        let identity = k * &term.gram().inverse;
        let err = (identity - DMatrix::identity(n, n)).norm();
        let (lo, hi) = symmetric_spectrum(k);
        assert!(
            err < 1e-13 * hi / lo * n as f64,
            "N={n}: ‖K K⁻¹ − I‖ = {err:e}"
        );
    }
}

#[test]
fn kernel_is_zero_outside_its_support() {
    for sigma in [1.0, 1.0 + 1e-15, 1.2, 3.0, 1e9] {
        assert_eq!(wendland(sigma), 0.0, "W({sigma})");
    }
    assert_eq!(wendland(0.0), 1.0);
    assert!(wendland(1.0 - 1e-6) > 0.0);
    let ell = 0.8;
    let term = RkhsTerm::new(
        vec![
            Vector3::zeros(),
            Vector3::new(0.5, 0.0, 0.0),
            Vector3::new(0.0, 0.9, 0.0),
        ],
        ell,
        Kernel::default(),
    )
    .expect("distinct");
    let mut seed = 11;
    for _ in 0..2000 {
        let v = Vector3::new(lcg(&mut seed), lcg(&mut seed), lcg(&mut seed)) * 1.5;
        let k = term.kernel_vector(&v);
        for (i, c) in term.centers().iter().enumerate() {
            let d = (v - c).norm();
            if d >= ell {
                assert_eq!(k[i], 0.0, "k_{i}({v:?}) at distance {d}");
            } else {
                assert_eq!(k[i], kernel(&v, c, ell));
            }
        }
    }
    // Far from every centre the kernel term contributes nothing, and K⁻¹k(v) = 0.
    let far = Vector3::new(5.0, 5.0, 5.0);
    assert!(term.gram_weights_dense(&far).iter().all(|&w| w == 0.0));
}

/// A state with nonzero gains everywhere but small tracking errors: both dead zones closed.
fn state_inside_dead_zones(model: &ClosedLoop, t: f64) -> Vec<f64> {
    let mut x = vec![0.0; model.state_len()];
    for (i, xi) in x.iter_mut().enumerate().skip(layout::ADAPTIVE) {
        *xi = 0.01 * ((i as f64) * 0.37).sin();
    }
    let user = model.trajectory().at(t);
    for k in 0..3 {
        x[layout::R + k] = user.position_m[k] + 0.01;
        x[layout::R_REF + k] = user.position_m[k];
        x[layout::V + k] = user.velocity_mps[k] - 0.02;
        x[layout::V_REF + k] = user.velocity_mps[k];
        x[layout::OMEGA + k] = 0.01;
        x[layout::OMEGA_REF + k] = 0.0;
    }
    x
}

#[test]
fn inside_the_dead_zones_every_adaptive_derivative_is_exactly_zero() {
    for (name, s) in common::default_scenarios() {
        let model = ClosedLoop::new(&s).expect("model");
        let t = 2.7;
        let x = state_inside_dead_zones(&model, t);
        let mut dx = vec![f64::NAN; x.len()];
        let sig = model.derivative(t, &x, &mut dx, &mut model.workspace());
        assert!(sig.e_norm < s.outer_loop.dead_zone && sig.e_rot_norm < s.inner_loop.dead_zone);
        assert!(!sig.outer_adapting && !sig.inner_adapting, "{name}");
        for (i, d) in dx.iter().enumerate().skip(layout::ADAPTIVE) {
            assert!(
                *d == 0.0,
                "{name}: ẋ[{i}] ({}) = {d}",
                model.layout().component_name(i)
            );
        }
        // The gains still act on the control: μ_ad ≠ 0 unless the controller is the baseline.
        assert_eq!(
            sig.mu_ad == Vector3::zeros(),
            name.contains("baseline"),
            "{name}"
        );
    }
}

#[test]
fn opening_the_dead_zone_turns_adaptation_on() {
    let s = common::scenario("sine__rkhs_cube.json");
    let model = ClosedLoop::new(&s).expect("model");
    let mut x = state_inside_dead_zones(&model, 1.0);
    x[layout::R] += 0.5; // ‖e‖ ≈ 0.5 ≥ d = 0.2
    let mut dx = vec![0.0; x.len()];
    let sig = model.derivative(1.0, &x, &mut dx, &mut model.workspace());
    assert!(sig.outer_adapting);
    assert!(dx[layout::KX].iter().any(|&d| d != 0.0));
    assert!(dx[layout::THETA_N..].iter().any(|&d| d != 0.0));
}

fn short(name: &str, horizon_s: f64) -> Scenario {
    let mut s = common::scenario(name);
    s.horizon_s = horizon_s;
    s
}

#[test]
fn result_json_round_trips() {
    for name in ["sine__rkhs_torus.json", "square__mrac.json"] {
        let result = run(short(name, 0.5), name, || 0.0, |_| {}).expect("runs");
        let text = result.to_json_pretty();
        let back: RunResult = serde_json::from_str(&text).expect("parses back");
        assert_eq!(back, result, "{name}");
        let v: serde_json::Value = serde_json::from_str(&text).expect("json");
        for key in ["scenario_file", "scenario", "static", "metrics"] {
            assert!(v.get(key).is_some(), "{name}: missing {key}");
        }
        assert_eq!(v["metrics"]["n_steps"], 500);
        assert_eq!(v["metrics"]["finite"], true);
    }
}

#[test]
fn zero_inner_dead_zone_diverges_and_is_reported_with_its_time() {
    // SPEC §18: with d_rot = 0 the stiff inner adaptation leaves RK4's stability region at
    // dt = 1e-3 within 0.06 s (square, mrac).
    let mut s = common::scenario("square__mrac.json");
    s.inner_loop.dead_zone = 0.0;
    let result = run(s, "square__mrac.json", || 0.0, |_| {}).expect("valid scenario");
    let Metrics::Diverged(m) = &result.metrics else {
        panic!("expected a divergent run, got {:?}", result.metrics);
    };
    assert!(!m.finite);
    assert!(
        m.nonfinite_at_s > 0.0 && m.nonfinite_at_s < 0.1,
        "t = {}",
        m.nonfinite_at_s
    );
    assert!(
        m.nonfinite_reason.contains("became"),
        "{}",
        m.nonfinite_reason
    );
    // serde_json writes a non-finite number as null: none may leak into the metrics.
    let v: serde_json::Value = serde_json::from_str(&result.to_json_pretty()).expect("valid JSON");
    let metrics = v["metrics"].as_object().expect("metrics object");
    assert!(metrics.values().all(|x| !x.is_null()), "{metrics:?}");
    assert!(
        metrics.get("mean_error").is_none(),
        "only the divergence fields follow"
    );
}

#[test]
fn divergence_stops_the_stepping_api_with_time_and_reason() {
    let mut s = common::scenario("sine__mrac.json");
    s.inner_loop.dead_zone = 0.0;
    let mut sim = Simulation::new(s).expect("valid");
    sim.run_to_end();
    let Status::Diverged { t_s, reason } = sim.status().clone() else {
        panic!("expected divergence, got {}", sim.status());
    };
    assert!(t_s < 0.1, "t = {t_s}");
    assert_eq!(t_s, sim.time_s());
    assert!(!reason.is_empty());
    let k = sim.step_index();
    sim.step();
    assert_eq!(sim.step_index(), k, "a diverged run does not advance");
}

#[test]
fn runs_are_deterministic() {
    let a = run(short("triangle__rkhs_cube.json", 2.0), "a", || 0.0, |_| {}).expect("runs");
    let b = run(short("triangle__rkhs_cube.json", 2.0), "a", || 0.0, |_| {}).expect("runs");
    assert_eq!(a, b);
}

#[test]
fn stepping_api_matches_the_batch_run() {
    let s = short("sine__rkhs_cube.json", 1.0);
    let batch = run(s.clone(), "x", || 0.0, |_| {}).expect("runs");
    let mut sim = Simulation::new(s).expect("valid");
    sim.advance(300);
    sim.advance_to(0.75);
    assert_eq!(sim.step_index(), 750);
    sim.run_to_end();
    let stepped = sim.metrics().expect("finished").with_wall_time(0.0, 1.0);
    assert_eq!(stepped, batch.metrics);
}

#[test]
fn power_function_slice_vanishes_at_centres_and_is_one_far_away() {
    use rkhs_mrac::sim::rkhs::diagnostics::PlaneSlice;
    // P_N(ξ_i) = 0 (interpolation at a centre) and P_N = 1 outside every support.
    let term = RkhsTerm::new(
        vec![Vector3::new(0.05, 0.05, 0.0), Vector3::new(1.0, 1.0, 0.0)],
        0.5,
        Kernel::default(),
    )
    .expect("distinct");
    let slice = PlaneSlice {
        u: 0,
        w: 1,
        offset_mps: 0.0,
        lo: [0.0, 0.0],
        hi: [2.0, 2.0],
        cells: [20, 20],
    };
    let p = term.power_function_slice(&slice);
    assert_eq!(p.len(), 400);
    // Cell (0, 0) is centred on the first centre; cell (19, 0) is 1.9 m/s away from both… far.
    assert!(p[0] < 1e-6, "P_N at a centre = {}", p[0]);
    assert_eq!(p[19], 1.0, "P_N outside every support");
    assert!(p.iter().all(|x| (0.0..=1.0).contains(x)));
}

#[test]
fn grid_lookup_and_dense_diagnostics_agree_with_the_direct_formulas() {
    // N = 216 ≥ 64 uses the centre grid for k(v) and, with ℓ = 0.8 over a 0.8 extent (all centres
    // active), the dense block product for sup P_N; both must match the definitions.
    use rkhs_mrac::sim::rkhs::layout::cube_centers;
    use rkhs_mrac::sim::scenario::CubeConfig;
    let centers = cube_centers(&CubeConfig {
        n_per_axis: 6,
        spacing: 0.16,
        center: [0.0; 3],
    });
    for ell in [0.8, 0.32] {
        let term = RkhsTerm::new(centers.clone(), ell, Kernel::default()).expect("distinct");
        let mut seed = 5;
        let mut worst: f64 = 0.0;
        let mut probes = Vec::new();
        for _ in 0..300 {
            let v = Vector3::new(lcg(&mut seed), lcg(&mut seed), lcg(&mut seed)) * 0.6;
            let k = term.kernel_vector(&v);
            for (i, c) in term.centers().iter().enumerate() {
                assert_eq!(k[i], kernel(&v, c, ell), "k_{i}({v:?}), ℓ = {ell}");
            }
            let direct = 1.0 - k.dot(&(&term.gram().inverse * &k));
            worst = worst.max(direct.max(0.0));
            probes.push(v);
        }
        let sup = term.power_sup(probes.iter());
        let (lo, hi) = symmetric_spectrum(&term.gram().matrix);
        assert!(
            (sup * sup - worst).abs() <= 1e-12 * hi / lo,
            "ℓ = {ell}: sup P_N² = {:e}, direct {worst:e}",
            sup * sup
        );
    }
}
