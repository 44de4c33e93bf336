//! The SPEC Part II reference vectors (`tests/data/reference-vectors/v2_*.json`, computed
//! independently from SPEC §19–§23) reproduced to the SPEC §16 tolerances:
//!
//! * `|Δ| ≤ 1e−12 · max(1, |ref|)` on every number;
//! * times `cond₂(K)` for what is formed through `K⁻¹` (the `Θ̂_N` block, `K⁻¹` itself, the growth
//!   quantities `u`, `s`, `P_N(ξ_new)`) and times `cond₂(K_rot)` for the `Θ̂_N,rot` block — equally
//!   valid ways of forming an inverse differ by that much;
//! * the 2-s run summaries to `max(1e−9 · |ref|, 1e−12)` per metric (their metrics are insensitive
//!   to rounding, §16), except the chaotic run without hedging, of which only `finite` and
//!   `nonfinite_at_s` are reproducible.

mod common;

use common::*;
use nalgebra::{DMatrix, Vector3};
use rkhs_mrac::sim::closed_loop::{ClosedLoop, Signals, layout};
use rkhs_mrac::sim::rkhs::RkhsTerm;
use rkhs_mrac::sim::rkhs::gram::symmetric_spectrum;
use rkhs_mrac::sim::rkhs::kernel::Kernel;
use rkhs_mrac::sim::{Simulation, run};
use serde_json::Value;

fn v3(v: &Value) -> Vector3<f64> {
    let x = vec_of(v);
    Vector3::new(x[0], x[1], x[2])
}

fn centers_of(v: &Value) -> Vec<Vector3<f64>> {
    mat_of(v)
        .iter()
        .map(|c| Vector3::new(c[0], c[1], c[2]))
        .collect()
}

fn kernel_named(name: &str) -> Kernel {
    serde_json::from_value(Value::String(name.to_owned()))
        .unwrap_or_else(|e| panic!("kernel {name}: {e}"))
}

fn condition_number(k: &DMatrix<f64>) -> f64 {
    let (lo, hi) = symmetric_spectrum(k);
    hi / lo
}

fn assert_matrix_close(what: &str, got: &DMatrix<f64>, want: &[Vec<f64>], tol: f64) {
    assert_eq!(got.nrows(), want.len(), "{what}: rows");
    for (i, row) in want.iter().enumerate() {
        let g: Vec<f64> = got.row(i).iter().copied().collect();
        assert_all_close(&format!("{what} row {i}"), &g, row, tol);
    }
}

#[test]
fn the_five_kernels_at_the_reference_distances() {
    let r = reference("v2_kernels.json");
    let sigmas = vec_of(&r["sigma"]);
    let table = r["W"].as_object().expect("W");
    assert_eq!(table.len(), Kernel::ALL.len(), "one row per kernel");
    for kernel in Kernel::ALL {
        let name = kernel.as_str();
        assert_eq!(kernel_named(name), kernel, "{name} parses to itself");
        for (&s, w) in sigmas.iter().zip(vec_of(&table[name])) {
            assert_close(&format!("{name} W({s})"), kernel.value(s), w, TOL);
        }
        assert_eq!(
            Some(kernel.is_compactly_supported()),
            r["compact_support"][name].as_bool(),
            "{name}: compact support"
        );
    }
}

#[test]
fn wendland_3_1_is_evaluated_left_to_right_as_in_19_1() {
    // (19.1) fixes the order t·t·t·t·(4σ + 1); (t·t)·(t·t) differs in the last bit for about a
    // third of all σ. The reference's Gram matrix of the default cube is reproduced bit for bit,
    // which only that order (and σ = sqrt(d_x² + d_y² + d_z²)/ℓ summed in x, y, z order) gives.
    let r = reference("gram_cube_default.json");
    let model = ClosedLoop::new(&scenario("sine__rkhs_cube.json")).expect("model");
    let k = &model.rkhs().expect("RKHS").gram().matrix;
    let mut differing = 0;
    for (i, row) in mat_of(&r["K"]).iter().enumerate() {
        for (j, &want) in row.iter().enumerate() {
            differing += usize::from(k[(i, j)].to_bits() != want.to_bits());
        }
    }
    assert_eq!(differing, 0, "K entries not bit-identical to the reference");
}

#[test]
fn bordered_inverse_of_one_growth_step() {
    let r = reference("v2_growth_bordered_inverse.json");
    for case in r["cases"].as_array().expect("cases") {
        let kernel = kernel_named(case["kernel"].as_str().expect("kernel"));
        let what = kernel.as_str();
        let before = centers_of(&case["centers_before"]);
        let mut term =
            RkhsTerm::new(before.clone(), num(&case["length_scale"]), kernel).expect("Gram");
        let cond_before = condition_number(&term.gram().matrix);
        assert_matrix_close(
            &format!("{what} K⁻¹ before"),
            &term.gram().inverse,
            &mat_of(&case["K_inv_before"]),
            TOL * cond_before,
        );

        let xi = v3(&case["xi_new"]);
        let border = term.border(&xi);
        assert_all_close(&format!("{what} b"), &border.b, &vec_of(&case["b"]), TOL);
        assert_all_close(
            &format!("{what} u"),
            &border.u,
            &vec_of(&case["u"]),
            TOL * cond_before,
        );
        assert_close(
            &format!("{what} s"),
            border.s,
            num(&case["s"]),
            TOL * cond_before,
        );
        assert_close(
            &format!("{what} P_N(ξ_new)"),
            border.power_function(),
            num(&case["power_function_at_xi"]),
            TOL * cond_before,
        );

        term.append_center(xi, &border).expect("appended");
        assert_eq!(term.len(), before.len() + 1, "{what}: one centre more");
        assert_eq!(term.centers().last(), Some(&xi), "{what}: the new centre");
        assert_matrix_close(
            &format!("{what} K after"),
            &term.gram().matrix,
            &mat_of(&case["K_after"]),
            TOL,
        );
        let cond_after = num(&case["condition_number_after"]);
        assert_close(
            &format!("{what} cond₂(K) after"),
            condition_number(&term.gram().matrix),
            cond_after,
            TOL * cond_after,
        );
        assert_matrix_close(
            &format!("{what} K⁻¹ after"),
            &term.gram().inverse,
            &mat_of(&case["K_inv_after"]),
            TOL * cond_after,
        );

        // A fresh Cholesky inverse of the grown set, as (7.7) forms it, and how far the bordered
        // one lies from it (the reference: 8.9e-16 Wendland, 2.3e-9 Gaussian).
        let mut all = before;
        all.push(xi);
        let fresh = RkhsTerm::new(all, num(&case["length_scale"]), kernel).expect("Gram");
        assert_matrix_close(
            &format!("{what} fresh K⁻¹"),
            &fresh.gram().inverse,
            &mat_of(&case["K_inv_fresh_cholesky"]),
            TOL * cond_after,
        );
        let scale = fresh.gram().inverse.amax().max(1.0);
        let gap = (&term.gram().inverse - &fresh.gram().inverse).amax();
        assert!(
            gap <= TOL * cond_after * scale,
            "{what}: bordered vs fresh K⁻¹ differ by {gap:e} (reference {:e})",
            num(&case["max_abs_after_minus_fresh"])
        );
    }
}

/// Compares the v2 intermediates of one evaluation (SPEC §16 names).
fn check_v2_intermediates(what: &str, s: &Signals, want: &Value) {
    let vectors: [(&str, &[f64]); 7] = [
        ("tau_sat", s.tau_sat.as_slice()),
        ("delta_mu", s.delta_mu.as_slice()),
        ("delta_tau", s.delta_tau.as_slice()),
        ("vdot_ref_hedged", s.vdot_ref_hedged.as_slice()),
        ("omegadot_ref_hedged", s.omegadot_ref_hedged.as_slice()),
        ("f_hat_n", s.f_hat_n.as_slice()),
        ("f_hat_n_rot", s.f_hat_n_rot.as_slice()),
    ];
    for (name, got) in vectors {
        assert_all_close(&format!("{what} {name}"), got, &vec_of(&want[name]), TOL);
    }
    assert_close(
        &format!("{what} u1_sat"),
        s.u1_sat,
        num(&want["u1_sat"]),
        TOL,
    );
    assert_eq!(
        Some(s.thrust_saturated),
        want["thrust_saturated"].as_bool(),
        "{what} thrust_saturated"
    );
    assert_eq!(
        Some(s.torque_saturated),
        want["torque_saturated"].as_bool(),
        "{what} torque_saturated"
    );
}

/// The v1 intermediates (as in tests/reference_vectors.rs), which hedging must leave unhedged.
fn check_v1_intermediates(what: &str, s: &Signals, want: &Value) {
    let vectors: [(&str, &[f64]); 19] = [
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
    assert_eq!(Some(s.outer_adapting), want["adapt"].as_bool(), "{what}");
    assert_eq!(
        Some(s.inner_adapting),
        want["adapt_rot"].as_bool(),
        "{what}"
    );
}

#[test]
fn derivative_with_inner_rkhs_clamps_and_hedging() {
    let file = "v2_derivative_test_state__inner_rkhs_clamps_hedging__sine_torque__rkhs_cube.json";
    let r = reference(file);
    let scenario = scenario_of(&r);
    let model = ClosedLoop::new(&scenario).expect("model");
    let x = vec_of(&r["state"]);
    let state_layout = model.layout();
    assert_eq!(x.len(), state_layout.state_len(), "state length");

    let blocks = r["layout"].as_object().expect("layout");
    let theta_n = vec_of(&blocks["Theta_N"]);
    let theta_n_rot = vec_of(&blocks["Theta_N_rot"]);
    let kw = state_layout.kernel_weights();
    let ikw = state_layout.inner_kernel_weights();
    assert_eq!(
        (kw.start, kw.end),
        (theta_n[0] as usize, theta_n[1] as usize)
    );
    assert_eq!(
        (ikw.start, ikw.end),
        (theta_n_rot[0] as usize, theta_n_rot[1] as usize)
    );
    assert_eq!(kw.start, layout::THETA_N);

    let outer = model.rkhs().expect("outer RKHS");
    let inner = model.inner_rkhs().expect("inner RKHS");
    assert_eq!(outer.kernel(), Kernel::Wendland32);
    assert_eq!(inner.kernel(), Kernel::Wendland31);
    let cond = condition_number(&outer.gram().matrix);
    let cond_rot = condition_number(&inner.gram().matrix);
    assert_close(
        "cond₂(K)",
        cond,
        num(&r["gram_condition_number"]),
        TOL * cond,
    );
    assert_close(
        "cond₂(K_rot)",
        cond_rot,
        num(&r["gram_rot_condition_number"]),
        TOL * cond_rot,
    );
    let centers_rot = centers_of(&r["centers_rot"]);
    assert_eq!(
        inner.centers(),
        centers_rot.as_slice(),
        "inner centres (20.1)"
    );

    let mut dx = vec![f64::NAN; x.len()];
    let s = model.derivative(num(&r["t"]), &x, &mut dx, &mut model.workspace());
    for (i, (&g, &w)) in dx.iter().zip(&vec_of(&r["derivative"])).enumerate() {
        let tol = if kw.contains(&i) {
            TOL * cond
        } else if ikw.contains(&i) {
            TOL * cond_rot
        } else {
            TOL
        };
        assert_close(
            &format!("ẋ[{i}] ({})", state_layout.component_name(i)),
            g,
            w,
            tol,
        );
    }

    let want = &r["intermediates"];
    check_v1_intermediates(file, &s, want);
    check_v2_intermediates(file, &s, want);
    let v = Vector3::new(x[3], x[4], x[5]);
    let omega = Vector3::new(x[9], x[10], x[11]);
    assert_all_close(
        "k(v)",
        outer.kernel_vector(&v).as_slice(),
        &vec_of(&want["k"]),
        TOL,
    );
    assert_all_close(
        "k_rot(ω)",
        inner.kernel_vector(&omega).as_slice(),
        &vec_of(&want["k_rot"]),
        TOL,
    );
}

#[test]
fn rk4_first_steps_of_a_growth_run() {
    let r = reference("v2_rk4_growth_first10__sine__rkhs_custom.json");
    let scenario = scenario_of(&r);
    assert_eq!(scenario.dt_s, num(&r["dt"]));
    let states = mat_of(&r["states"]);
    let times = vec_of(&r["t"]);
    let n_centers = vec_of(&r["n_centers"]);
    let mut sim = Simulation::new(scenario).expect("simulation");
    assert_eq!(sim.state(), states[0].as_slice(), "x_0 = 0");
    assert_eq!(sim.n_centers() as f64, n_centers[0]);
    let mut additions = Vec::new();
    for (k, want) in states.iter().enumerate().skip(1) {
        let before = sim.n_centers();
        sim.step();
        if sim.n_centers() > before {
            additions.push((k - 1, sim.time_s(), sim.centers()[before]));
        }
        assert_eq!(sim.time_s(), times[k], "t_{k}");
        assert_eq!(sim.n_centers() as f64, n_centers[k], "N after step {k}");
        assert_eq!(sim.state().len(), want.len(), "state length after step {k}");
        let cond = condition_number(&sim.model().rkhs().expect("RKHS").gram().matrix);
        let kw = sim.layout().kernel_weights();
        for (i, (&g, &w)) in sim.state().iter().zip(want).enumerate() {
            let tol = if kw.contains(&i) { TOL * cond } else { TOL };
            assert_close(
                &format!("x_{k}[{i}] ({})", sim.layout().component_name(i)),
                g,
                w,
                tol,
            );
        }
    }
    let want_additions = r["additions"].as_array().expect("additions");
    assert_eq!(additions.len(), want_additions.len(), "number of additions");
    for ((step, t, xi), want) in additions.iter().zip(want_additions) {
        assert_eq!(*step as f64, num(&want["after_step"]));
        assert_close("addition time", *t, num(&want["t"]), TOL);
        assert_all_close("ξ_new", xi.as_slice(), &vec_of(&want["xi_new"]), TOL);
    }
    let term = sim.model().rkhs().expect("RKHS");
    let want_centers = centers_of(&r["centers_final"]);
    assert_eq!(term.len(), want_centers.len(), "final N");
    for (i, (g, w)) in term.centers().iter().zip(&want_centers).enumerate() {
        assert_all_close(&format!("centre {i}"), g.as_slice(), w.as_slice(), TOL);
    }
    let cond = condition_number(&term.gram().matrix);
    assert_matrix_close(
        "K⁻¹ final",
        &term.gram().inverse,
        &mat_of(&r["K_inv_final"]),
        TOL * cond,
    );
    assert_eq!(sim.centers_added(), want_additions.len());
}

/// `|Δ| ≤ max(1e−9·|ref|, 1e−12)` (SPEC §16, full runs).
fn assert_metric(what: &str, got: f64, want: f64) {
    let bound = (1e-9 * want.abs()).max(1e-12);
    assert!(
        (got - want).abs() <= bound,
        "{what}: got {got:e}, reference {want:e}, |Δ| = {:e} > {bound:e}",
        (got - want).abs()
    );
}

/// The `static` object: every field the reference writes, `power_sup*` and `d0` compared through
/// `P_N²` with absolute `1e−12 · cond₂(K)` (SPEC §16), the Gram spectrum with the cond-scaled
/// tolerance.
fn check_statics(file: &str, got: &Value, want: &Value) {
    let keys = |v: &Value| {
        let mut k: Vec<String> = v.as_object().expect("static").keys().cloned().collect();
        k.sort();
        k
    };
    assert_eq!(keys(got), keys(want), "{file}: static fields");
    let cond = want
        .get("gram_condition_number")
        .map_or(1.0, |c| num(c).max(1.0));
    // d0 = 2‖PB‖ power_sup / λ_min(Q) (7.11): back to the power function it was formed from.
    let power_of_d0 = |s: &Value| {
        num(&s["dead_zone_bound_d0"]) * num(&s["lambda_min_Q"]) / (2.0 * num(&s["norm_PB"]))
    };
    let close_squared = |what: &str, g: f64, w: f64| {
        assert!(
            (g * g - w * w).abs() <= TOL * cond,
            "{what}: P_N² {:e} vs {:e}",
            g * g,
            w * w
        );
    };
    for (key, w) in want.as_object().expect("static") {
        let g = &got[key];
        let what = format!("{file} static.{key}");
        match w {
            Value::Null => assert!(g.is_null(), "{what}: {g}"),
            Value::Array(_) => assert_all_close(&what, &vec_of(g), &vec_of(w), TOL),
            _ if key.starts_with("power_sup") => close_squared(&what, num(g), num(w)),
            _ if key == "dead_zone_bound_d0" => {
                close_squared(&what, power_of_d0(got), power_of_d0(want))
            }
            _ if key.starts_with("gram_") => assert_close(&what, num(g), num(w), TOL * cond),
            _ => assert_close(&what, num(g), num(w), TOL),
        }
    }
}

/// Runs one `v2_run2s__*` file and compares every metric it stores.
fn check_run2s(file: &str, chaotic: bool) {
    let r = reference(file);
    let result = run(scenario_of(&r), file, || 0.0, |_| {}).expect("valid scenario");
    let got = serde_json::to_value(&result).expect("serialises");
    check_statics(file, &got["static"], &r["static"]);

    let metrics = &got["metrics"];
    let want = r["metrics"].as_object().expect("metrics");
    let timing = ["wall_time_s", "normalized_run_time", "nonfinite_reason"];
    let mut got_keys: Vec<&String> = metrics
        .as_object()
        .expect("metrics")
        .keys()
        .filter(|k| !timing.contains(&k.as_str()))
        .collect();
    let mut want_keys: Vec<&String> = want.keys().collect();
    got_keys.sort();
    want_keys.sort();
    assert_eq!(
        got_keys, want_keys,
        "{file}: the metrics written for this run kind"
    );

    assert_eq!(metrics["finite"], want["finite"], "{file}: finite");
    if let Some(t) = want.get("nonfinite_at_s") {
        assert_metric("nonfinite_at_s", num(&metrics["nonfinite_at_s"]), num(t));
    }
    if chaotic {
        return;
    }
    for (key, w) in want {
        let g = &metrics[key];
        let what = format!("{file} metrics.{key}");
        match w {
            Value::Bool(_) | Value::Null => assert_eq!(g, w, "{what}"),
            Value::Array(items) => {
                let g = vec_of(g);
                assert_eq!(g.len(), items.len(), "{what}");
                for (i, (&gi, wi)) in g.iter().zip(items).enumerate() {
                    assert_metric(&format!("{what}[{i}]"), gi, num(wi));
                }
            }
            _ => assert_metric(&what, num(g), num(w)),
        }
    }
}

#[test]
fn run2s_gaussian_kernel() {
    check_run2s(
        "v2_run2s__kernel_gaussian__sine__rkhs_cube_dz0p05.json",
        false,
    );
}

#[test]
fn run2s_inner_rkhs_with_the_torque_disturbance() {
    check_run2s("v2_run2s__inner_rkhs__sine_torque__mrac.json", false);
}

#[test]
fn run2s_actuator_bounds_with_hedging() {
    check_run2s("v2_run2s__actuators_hedging__sine__mrac.json", false);
}

#[test]
fn run2s_actuator_bounds_without_hedging_is_chaotic_but_finite() {
    check_run2s("v2_run2s__actuators_nohedging__sine__mrac.json", true);
}

#[test]
fn run2s_growth_from_one_centre() {
    check_run2s("v2_run2s__growth__triangle__rkhs_custom_dz0p05.json", false);
}
