//! Every file of `tests/data/reference-vectors/` (computed independently from SPEC.md) reproduced to
//! the SPEC §16 tolerance: `|Δ| ≤ 1e−12 · max(1, |ref|)`, times `cond₂(K)` for quantities formed
//! through `K⁻¹` (equally valid ways of forming the inverse differ by that much), and the power
//! function through `P_N²` with absolute 1e−12 (at a centre the exact value is 0).

mod common;

use common::*;
use nalgebra::{DMatrix, Vector3};
use rkhs_mrac::sim::closed_loop::{ClosedLoop, Signals, layout};
use rkhs_mrac::sim::disturbance::Waveform;
use rkhs_mrac::sim::outer_loop::reference_matrix;
use rkhs_mrac::sim::rkhs::kernel::wendland;
use rkhs_mrac::sim::rkhs::layout::{cube_centers, torus_centers, torus_rings};
use rkhs_mrac::sim::rkhs::{RkhsTerm, gram::symmetric_spectrum};
use rkhs_mrac::sim::scenario::{DisturbanceKind, TrajectoryKind};
use rkhs_mrac::sim::trajectory::Trajectory;
use rkhs_mrac::sim::{Scenario, Simulation, thrust};
use serde_json::Value;

fn v3(v: &Value) -> Vector3<f64> {
    let x = vec_of(v);
    Vector3::new(x[0], x[1], x[2])
}

#[test]
fn wendland_kernel_values() {
    let r = reference("wendland.json");
    for (s, w) in vec_of(&r["r"]).into_iter().zip(vec_of(&r["W"])) {
        assert_close(&format!("W({s})"), wendland(s), w, TOL);
    }
}

#[test]
fn cube_centres_default() {
    let r = reference("centers_cube_default.json");
    let got = cube_centers(&scenario_of(&r).rkhs.cube);
    let want = mat_of(&r["centers"]);
    assert_eq!(got.len(), want.len());
    for (i, (g, w)) in got.iter().zip(&want).enumerate() {
        assert_all_close(&format!("cube centre {i}"), g.as_slice(), w, TOL);
    }
}

fn check_torus(r: &Value, scenario: &Scenario) {
    let trajectory = Trajectory::from_config(&scenario.trajectory);
    let rings = torus_rings(&scenario.rkhs.torus, &trajectory);
    let want = r["rings"].as_array().expect("rings");
    assert_eq!(rings.len(), want.len());
    for (j, (g, w)) in rings.iter().zip(want).enumerate() {
        assert_close(&format!("ring {j} tau"), g.tau_s, num(&w["tau"]), TOL);
        for (name, got) in [
            ("v_user", g.center_mps),
            ("tangent", g.tangent),
            ("e1", g.e1),
            ("e2", g.e2),
        ] {
            assert_all_close(
                &format!("ring {j} {name}"),
                got.as_slice(),
                &vec_of(&w[name]),
                TOL,
            );
        }
    }
    let centers = torus_centers(&scenario.rkhs.torus, &trajectory);
    let want = mat_of(&r["centers"]);
    assert_eq!(centers.len(), want.len());
    for (i, (g, w)) in centers.iter().zip(&want).enumerate() {
        assert_all_close(&format!("torus centre {i}"), g.as_slice(), w, TOL);
    }
}

#[test]
fn torus_centres_default() {
    let r = reference("centers_torus_default.json");
    check_torus(&r, &scenario_of(&r));
}

fn check_gram(file: &str, scenario_name: &str) {
    let r = reference(file);
    let s = scenario(scenario_name);
    let model = ClosedLoop::new(&s).expect("model");
    let term = model.rkhs().expect("RKHS controller");
    assert_close(
        "length scale",
        term.length_scale(),
        num(&r["length_scale"]),
        TOL,
    );
    let k = &term.gram().matrix;
    let want = mat_of(&r["K"]);
    for (i, row) in want.iter().enumerate() {
        let got: Vec<f64> = k.row(i).iter().copied().collect();
        assert_all_close(&format!("{file} K row {i}"), &got, row, TOL);
    }
    let (lo, hi) = symmetric_spectrum(k);
    let cond = num(&r["condition_number_2norm"]);
    assert_close("λ_min(K)", lo, num(&r["lambda_min"]), TOL);
    assert_close("λ_max(K)", hi, num(&r["lambda_max"]), TOL);
    assert_close("cond₂(K)", hi / lo, cond, TOL * cond);
    let inv = &term.gram().inverse;
    let first_row: Vec<f64> = inv.row(0).iter().copied().collect();
    assert_all_close(
        "K⁻¹ first row",
        &first_row,
        &vec_of(&r["K_inv_first_row"]),
        TOL * cond,
    );
    let diag: Vec<f64> = inv.diagonal().iter().copied().collect();
    assert_all_close("K⁻¹ diagonal", &diag, &vec_of(&r["K_inv_diag"]), TOL * cond);
}

#[test]
fn gram_cube_default() {
    check_gram("gram_cube_default.json", "sine__rkhs_cube.json");
}

#[test]
fn gram_torus_default() {
    check_gram("gram_torus_default.json", "sine__rkhs_torus.json");
}

#[test]
fn lyapunov_solutions() {
    let r = reference("lyapunov.json");
    let model = ClosedLoop::new(&Scenario::default()).expect("model");
    let a = reference_matrix(model.outer().kp, model.outer().kd);
    for (i, row) in mat_of(&r["A_ref_tran"]).iter().enumerate() {
        let got: Vec<f64> = a.row(i).iter().copied().collect();
        assert_all_close(&format!("A_ref row {i}"), &got, row, TOL);
    }
    for (i, row) in mat_of(&r["Q_tran"]).iter().enumerate() {
        let got: Vec<f64> = model.outer().q.row(i).iter().copied().collect();
        assert_all_close(&format!("Q row {i}"), &got, row, TOL);
    }
    for (i, row) in mat_of(&r["P_tran"]).iter().enumerate() {
        let got: Vec<f64> = model.outer().p.row(i).iter().copied().collect();
        assert_all_close(&format!("P row {i}"), &got, row, TOL);
    }
    let pb = model.outer().pb();
    for (i, row) in mat_of(&r["PB_tran"]).iter().enumerate() {
        let got: Vec<f64> = pb.row(i).iter().copied().collect();
        assert_all_close(&format!("PB row {i}"), &got, row, TOL);
    }
    assert_close(
        "‖PB‖₂",
        model.outer().norm_pb(),
        num(&r["norm2_PB_tran"]),
        TOL,
    );
    assert_close(
        "λ_min(Q)",
        model.outer().lambda_min_q(),
        num(&r["lambda_min_Q_tran"]),
        TOL,
    );
    for (i, row) in mat_of(&r["P_rot"]).iter().enumerate() {
        let got: Vec<f64> = model.inner().p_rot.row(i).iter().copied().collect();
        assert_all_close(&format!("P_rot row {i}"), &got, row, TOL);
    }
}

#[test]
fn thrust_and_attitude_inversion() {
    let r = reference("thrust_attitude.json");
    for (n, case) in r["cases"].as_array().expect("cases").iter().enumerate() {
        let mu = v3(&case["mu"]);
        let psi = num(&case["psi"]);
        let cmd = thrust::invert(&mu, num(&case["m_est"]), num(&case["g"]), psi);
        assert_close(&format!("case {n} u1"), cmd.thrust_n, num(&case["u1"]), TOL);
        assert_close(
            &format!("case {n} φ_d"),
            cmd.attitude_rad.x,
            num(&case["phi_d"]),
            TOL,
        );
        assert_close(
            &format!("case {n} θ_d"),
            cmd.attitude_rad.y,
            num(&case["theta_d"]),
            TOL,
        );
        assert_eq!(cmd.attitude_rad.z, psi);
    }
}

#[test]
fn disturbance_and_trajectory_signals() {
    let r = reference("signals.json");
    let times = vec_of(&r["t"]);
    let mut s = Scenario::default();
    for kind in [
        DisturbanceKind::Sine,
        DisturbanceKind::Triangle,
        DisturbanceKind::Square,
    ] {
        s.disturbance.kind = kind;
        let w = rkhs_mrac::sim::disturbance::Disturbance::from_config(&s.disturbance).waveform;
        assert!(!matches!(w, Waveform::None));
        for (&t, want) in times.iter().zip(vec_of(&r[kind.as_str()])) {
            assert_close(&format!("{} f({t})", kind.as_str()), w.value(t), want, TOL);
        }
    }
    for (kind, name) in [
        (TrajectoryKind::Loop, "loop"),
        (TrajectoryKind::FigureEight, "figure_eight"),
        (TrajectoryKind::Hover, "hover"),
    ] {
        s.trajectory.kind = kind;
        let traj = Trajectory::from_config(&s.trajectory);
        for (&t, want) in times.iter().zip(r[name].as_array().expect(name)) {
            let p = traj.at(t);
            let what = format!("{name}({t})");
            assert_all_close(
                &format!("{what} r"),
                p.position_m.as_slice(),
                &vec_of(&want["r"]),
                TOL,
            );
            assert_all_close(
                &format!("{what} v"),
                p.velocity_mps.as_slice(),
                &vec_of(&want["v"]),
                TOL,
            );
            assert_all_close(
                &format!("{what} a"),
                p.acceleration_mps2.as_slice(),
                &vec_of(&want["a"]),
                TOL,
            );
        }
    }
}

#[test]
fn rkhs_diagnostics_and_probes() {
    let r = reference("rkhs_diagnostics_default.json");
    for (layout_name, file) in [
        ("cube", "sine__rkhs_cube.json"),
        ("torus", "sine__rkhs_torus.json"),
    ] {
        let block = &r[layout_name];
        let mut sim = Simulation::new(scenario(file)).expect("simulation");
        let d = sim.static_diagnostics().clone();
        let got = serde_json::to_value(&d).expect("serialises");
        let want = &block["static"];
        let cond = num(&want["gram_condition_number"]);
        for (key, w) in want.as_object().expect("static object") {
            let g = &got[key];
            let what = format!("{layout_name} static.{key}");
            match w {
                Value::Array(_) => assert_all_close(&what, &vec_of(g), &vec_of(w), TOL),
                // Quantities through K⁻¹ and the spectrum get the cond-scaled tolerance.
                _ if key.starts_with("power_sup") || key == "dead_zone_bound_d0" => {
                    assert_close(&what, num(g), num(w), TOL * cond)
                }
                _ if key == "gram_condition_number" => {
                    assert_close(&what, num(g), num(w), TOL * cond)
                }
                _ => assert_close(&what, num(g), num(w), TOL),
            }
        }
        let term: &RkhsTerm = sim.model().rkhs().expect("RKHS");
        let probes = mat_of(&block["probe_velocities"]);
        let mut active = Vec::new();
        for (p, probe) in probes.iter().enumerate() {
            let v = Vector3::new(probe[0], probe[1], probe[2]);
            let k = term.kernel_vector(&v);
            assert_all_close(
                &format!("{layout_name} probe {p} k"),
                k.as_slice(),
                &vec_of(&block["k"][p]),
                TOL,
            );
            let w = term.gram_weights_dense(&v);
            assert_all_close(
                &format!("{layout_name} probe {p} K⁻¹k"),
                w.as_slice(),
                &vec_of(&block["K_inv_k"][p]),
                TOL * cond,
            );
            let p2 = term.power_function_squared(&v, &mut active);
            let want_p = num(&block["power_function"][p]);
            assert!(
                (p2 - want_p * want_p).abs() <= 1e-12,
                "{layout_name} probe {p}: P_N² = {p2:e}, reference {:e}",
                want_p * want_p
            );
        }
    }
}

/// Compares the signals of one evaluation with the reference `intermediates`.
fn check_intermediates(
    what: &str,
    s: &Signals,
    want: &Value,
    model: &ClosedLoop,
    v: &Vector3<f64>,
) {
    let vectors: [(&str, &[f64]); 21] = [
        ("r_user", s.r_user.as_slice()),
        ("v_user", s.v_user.as_slice()),
        ("a_user", s.a_user.as_slice()),
        ("r_cmd", s.r_cmd.as_slice()),
        ("vdot_ref", s.vdot_ref.as_slice()),
        ("e", s.e.as_slice()),
        ("mu_bl", s.mu_bl.as_slice()),
        ("mu_ad", s.mu_ad.as_slice()),
        ("mu", s.mu.as_slice()),
        ("eta_d", s.eta_d.as_slice()),
        ("omega_cmd", s.omega_cmd.as_slice()),
        ("r_cmd_rot", s.r_cmd_rot.as_slice()),
        ("omegadot_ref", s.omegadot_ref.as_slice()),
        ("e_rot", s.e_rot.as_slice()),
        ("tau_bl", s.tau_bl.as_slice()),
        ("tau_ad", s.tau_ad.as_slice()),
        ("tau", s.tau.as_slice()),
        ("F_dist", s.f_dist.as_slice()),
        ("tau_dist", s.tau_dist.as_slice()),
        ("eta_d", s.eta_d.as_slice()),
        ("e", s.e.as_slice()),
    ];
    for (name, got) in vectors {
        assert_all_close(&format!("{what} {name}"), got, &vec_of(&want[name]), TOL);
    }
    for (name, got) in [
        ("e_norm", s.e_norm),
        ("u1", s.u1),
        ("e_rot_norm", s.e_rot_norm),
        ("mg_minus_mu_z", s.mg_minus_mu_z),
    ] {
        assert_close(&format!("{what} {name}"), got, num(&want[name]), TOL);
    }
    assert_eq!(
        Some(s.outer_adapting),
        want["adapt"].as_bool(),
        "{what} adapt"
    );
    assert_eq!(
        Some(s.inner_adapting),
        want["adapt_rot"].as_bool(),
        "{what} adapt_rot"
    );
    if let Some(k_want) = want.get("k") {
        let term = model.rkhs().expect("RKHS");
        assert_all_close(
            &format!("{what} k(v)"),
            term.kernel_vector(v).as_slice(),
            &vec_of(k_want),
            TOL,
        );
    }
}

/// Checks one `derivative_*` file: `F(t, s)`, intermediates, layout.
fn check_derivative(file: &str) {
    let r = reference(file);
    let scenario = scenario_of(&r);
    let model = ClosedLoop::new(&scenario).expect("model");
    let x = vec_of(&r["state"]);
    assert_eq!(x.len(), model.state_len(), "{file}: state length");
    if let Some(map) = r.get("layout").and_then(Value::as_object) {
        let offsets = [
            ("r", layout::R),
            ("v", layout::V),
            ("eta", layout::ETA),
            ("omega", layout::OMEGA),
            ("r_ref", layout::R_REF),
            ("v_ref", layout::V_REF),
            ("xi", layout::XI),
            ("eta_f", layout::ETA_C),
            ("eta_f_dot", layout::ETA_C_DOT),
            ("om_f", layout::OMEGA_C),
            ("om_f_dot", layout::OMEGA_C_DOT),
            ("omega_ref", layout::OMEGA_REF),
            ("zeta", layout::ZETA),
            ("Kx", layout::KX.start),
            ("Kr", layout::KR.start),
            ("Theta", layout::THETA.start),
            ("Kx_rot", layout::KX_ROT.start),
            ("Kr_rot", layout::KR_ROT.start),
            ("Theta_rot", layout::THETA_ROT.start),
            ("Theta_N", layout::THETA_N),
        ];
        assert_eq!(map.len(), offsets.len(), "{file}: layout blocks");
        for (name, start) in offsets {
            let bounds = vec_of(&map[name]);
            assert_eq!(bounds[0] as usize, start, "{file}: layout {name}");
        }
        assert_eq!(
            vec_of(&map["Theta_N"])[1] as usize,
            x.len(),
            "{file}: state length"
        );
    }
    let cond = model.rkhs().map_or(1.0, |term| {
        let (lo, hi) = symmetric_spectrum(&term.gram().matrix);
        hi / lo
    });
    if let Some(c) = r.get("gram_condition_number") {
        assert_close("cond₂(K)", cond, num(c), TOL * cond);
    }
    if let Some(t) = r.get("torus_layout") {
        check_torus(t, &scenario);
    }
    let mut dx = vec![0.0; x.len()];
    let mut ws = model.workspace();
    let s = model.derivative(num(&r["t"]), &x, &mut dx, &mut ws);
    let want = vec_of(&r["derivative"]);
    for (i, (&g, &w)) in dx.iter().zip(&want).enumerate() {
        let tol = if i >= layout::THETA_N {
            TOL * cond
        } else {
            TOL
        };
        assert_close(
            &format!("{file} ẋ[{i}] ({})", model.layout().component_name(i)),
            g,
            w,
            tol,
        );
    }
    let v = Vector3::new(x[3], x[4], x[5]);
    check_intermediates(file, &s, &r["intermediates"], &model, &v);
}

#[test]
fn derivative_at_zero_state() {
    check_derivative("derivative_t0__sine__rkhs_cube.json");
}

#[test]
fn derivative_at_test_state_sine_rkhs_cube() {
    check_derivative("derivative_test_state__sine__rkhs_cube.json");
}

#[test]
fn derivative_at_test_state_sine_rkhs_torus() {
    check_derivative("derivative_test_state__sine__rkhs_torus.json");
}

#[test]
fn derivative_at_test_state_triangle_rkhs_cube() {
    check_derivative("derivative_test_state__triangle__rkhs_cube.json");
}

#[test]
fn derivative_at_test_state_square_mrac() {
    check_derivative("derivative_test_state__square__mrac.json");
}

#[test]
fn derivative_at_test_state_fig8_yaw_torque_triangle_rkhs_torus() {
    check_derivative("derivative_test_state__fig8_yaw_torque__triangle__rkhs_torus.json");
}

#[test]
fn derivative_at_test_state_baseline_has_no_adaptation() {
    check_derivative("derivative_test_state__sine__baseline.json");
    let r = reference("derivative_test_state__sine__baseline.json");
    let model = ClosedLoop::new(&scenario_of(&r)).expect("model");
    let x = vec_of(&r["state"]);
    let mut dx = vec![1.0; x.len()];
    let s = model.derivative(num(&r["t"]), &x, &mut dx, &mut model.workspace());
    assert!(dx[layout::ADAPTIVE..].iter().all(|&d| d == 0.0));
    assert_eq!(s.mu_ad, Vector3::zeros());
    assert_eq!(s.tau_ad, Vector3::zeros());
}

/// Checks an `rk4_*` file: the states after each of 10 steps from `states[0]`.
fn check_rk4(file: &str) {
    let r = reference(file);
    let scenario = scenario_of(&r);
    assert_eq!(scenario.dt_s, num(&r["dt"]));
    let states = mat_of(&r["states"]);
    let times = vec_of(&r["t"]);
    let start = num(&r["step_index_start"]) as u64;
    let mut sim = Simulation::with_state(scenario, start, states[0].clone()).expect("simulation");
    let cond = sim.model().rkhs().map_or(1.0, |term| {
        let (lo, hi) = symmetric_spectrum(&term.gram().matrix);
        hi / lo
    });
    for (k, want) in states.iter().enumerate().skip(1) {
        sim.step();
        assert_close(&format!("{file} t_{k}"), sim.time_s(), times[k], TOL);
        for (i, (&g, &w)) in sim.state().iter().zip(want).enumerate() {
            let tol = if i >= layout::THETA_N {
                TOL * cond
            } else {
                TOL
            };
            assert_close(
                &format!("{file} x_{k}[{i}] ({})", sim.layout().component_name(i)),
                g,
                w,
                tol,
            );
        }
    }
}

#[test]
fn rk4_first_steps_sine_rkhs_cube() {
    check_rk4("rk4_first10__sine__rkhs_cube.json");
}

#[test]
fn rk4_first_steps_square_rkhs_torus() {
    check_rk4("rk4_first10__square__rkhs_torus.json");
}

#[test]
fn rk4_first_steps_triangle_mrac() {
    check_rk4("rk4_first10__triangle__mrac.json");
}

#[test]
fn rk4_steps_from_test_state_sine_rkhs_cube() {
    check_rk4("rk4_10_from_test_state__sine__rkhs_cube.json");
}

#[test]
fn gram_matrix_is_exactly_what_the_kernel_gives() {
    // Guard against a Gram built from a different kernel than k(v): K[i][j] = k(ξ_j)[i].
    let model = ClosedLoop::new(&scenario("sine__rkhs_torus.json")).expect("model");
    let term = model.rkhs().expect("RKHS");
    let k: &DMatrix<f64> = &term.gram().matrix;
    for (j, c) in term.centers().iter().enumerate() {
        let col = term.kernel_vector(c);
        for i in 0..term.len() {
            assert_eq!(k[(i, j)], col[i]);
        }
    }
}
