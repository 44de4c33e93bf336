//! The 12 default scenarios (3 disturbances × baseline/MRAC/RKHS-cube/RKHS-torus) fly their 40 s:
//! every state finite, thrust positive and near m·g, the thrust inversion well posed
//! (m_est g − μ_z > 0) and the attitude small (SPEC §18: |φ|, |θ| below ≈0.35 rad). The five
//! SPEC v2 examples run to the end (finite, or a reported divergence — never a panic) with the
//! metrics of their extensions. Also the CLI that runs them.

mod common;

use rkhs_mrac::sim::{Metrics, run};
use std::process::Command;

#[test]
fn default_scenarios_fly_the_whole_horizon() {
    for (name, s) in common::default_scenarios() {
        let result = run(s, &name, || 0.0, |_| {}).expect("valid scenario");
        let Metrics::Finite(m) = &result.metrics else {
            panic!("{name} diverged: {:?}", result.metrics);
        };
        assert_eq!(m.n_steps, 40_000, "{name}");
        assert!(
            m.min_thrust_n > 0.8 * 9.81 && m.max_thrust_n < 1.2 * 9.81,
            "{name}: thrust {}..{} N",
            m.min_thrust_n,
            m.max_thrust_n
        );
        assert!(
            m.min_mg_minus_mu_z > 0.0,
            "{name}: m g − μ_z = {}",
            m.min_mg_minus_mu_z
        );
        assert!(
            m.max_abs_roll_rad < 0.4 && m.max_abs_pitch_rad < 0.4,
            "{name}: |φ| {} |θ| {}",
            m.max_abs_roll_rad,
            m.max_abs_pitch_rad
        );
        assert!(m.max_error < 1.0, "{name}: max ‖e‖ = {}", m.max_error);
        assert!(
            m.rms_position_error_user_ss < 0.2,
            "{name}: rms position error {}",
            m.rms_position_error_user_ss
        );
    }
}

#[test]
fn v2_examples_run_to_the_end_with_the_metrics_of_their_extensions() {
    for (name, s) in common::v2_example_scenarios() {
        let (rkhs, inner) = (s.controller.kind.is_rkhs(), s.inner_loop.rkhs.enabled);
        let result = run(s, &name, || 0.0, |_| {}).expect("valid scenario");
        let m = match &result.metrics {
            Metrics::Finite(m) => m,
            Metrics::Diverged(d) => {
                assert!(d.nonfinite_at_s > 0.0 && d.nonfinite_at_s <= 40.0, "{name}");
                assert_eq!(d.n_steps, 40_000, "{name}");
                continue;
            }
        };
        assert_eq!(m.n_steps, 40_000, "{name}");
        assert_eq!(m.kernel.is_some(), rkhs, "{name}: kernel-term metrics");
        assert_eq!(
            m.inner_kernel.is_some(),
            inner,
            "{name}: inner kernel-term metrics"
        );
        if let Some(k) = &m.kernel {
            assert!(k.rms_estimate_error_n.is_finite(), "{name}");
        }
    }
}

/// A fresh directory for one test's files (per process and tag, so parallel tests do not clash).
fn scratch_dir(tag: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("rkhs-mrac-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

fn cli() -> Command {
    Command::new(env!("CARGO_BIN_EXE_rkhs-mrac"))
}

#[test]
fn cli_run_prints_the_result_json() {
    let out = cli()
        .args(["run", "scenarios/sine__rkhs_cube.json"])
        .current_dir(common::root())
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    assert_eq!(v["scenario_file"], "scenarios/sine__rkhs_cube.json");
    assert_eq!(v["scenario"]["controller"]["kind"], "rkhs_cube");
    assert_eq!(v["static"]["n_centers"], 27);
    assert_eq!(v["metrics"]["finite"], true);
    assert!(v["metrics"]["wall_time_s"].as_f64().expect("timed") > 0.0);
}

#[test]
fn cli_run_without_a_file_runs_the_builtin_default() {
    let dir = scratch_dir("cli");
    let result = dir.join("result.json");
    let series = dir.join("series.csv");
    let out = cli()
        .arg("run")
        .arg("--out")
        .arg(&result)
        .arg("--series")
        .arg(&series)
        .arg("--series-every")
        .arg("100")
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&result).expect("result written"))
            .expect("JSON");
    assert_eq!(v["scenario_file"], "builtin:default");
    assert_eq!(v["metrics"]["n_steps"], 40_000);
    let csv = std::fs::read_to_string(&series).expect("series written");
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    assert_eq!(header, rkhs_mrac::sim::series::column_names());
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().expect("number")).collect())
        .collect();
    assert_eq!(rows.len(), 401, "every 100th of 40 001 samples");
    assert_eq!(rows[1][0], 0.1);
    assert!(rows.iter().all(|r| r.len() == header.len()));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn cli_rejects_an_invalid_scenario_with_the_field_path() {
    let dir = scratch_dir("bad");
    let bad = dir.join("bad.json");
    std::fs::write(&bad, r#"{"rkhs": {"length_scale": -1}}"#).expect("write");
    let out = cli().arg("run").arg(&bad).output().expect("runs");
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("rkhs.length_scale: must be > 0, got -1"),
        "{err}"
    );
    let out = cli().args(["run", "--frobnicate"]).output().expect("runs");
    assert_eq!(out.status.code(), Some(2));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn cli_reports_a_divergent_run_as_a_result() {
    let dir = scratch_dir("div");
    let file = dir.join("diverge.json");
    std::fs::write(
        &file,
        r#"{"controller": {"kind": "mrac"}, "disturbance": {"kind": "square"},
            "inner_loop": {"dead_zone": 0.0}, "horizon_s": 1.0}"#,
    )
    .expect("write");
    let out = cli().arg("run").arg(&file).output().expect("runs");
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(v["metrics"]["finite"], false);
    assert!(v["metrics"]["nonfinite_at_s"].as_f64().expect("time") < 0.1);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn cli_run_prints_the_v2_metrics_and_writes_the_learned_disturbance() {
    let dir = scratch_dir("v2");
    let series = dir.join("series.csv");
    let out = cli()
        .args(["run", "scenarios/v2_growth__sine.json", "--series"])
        .arg(&series)
        .args(["--series-every", "1000"])
        .current_dir(common::root())
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    let m = &v["metrics"];
    // SPEC §22.6: from one centre at d = 0.05, N = 25 by 5.92 s.
    assert_eq!(m["n_centers_final"], 25);
    assert_eq!(m["centers_added"], 24);
    assert!((m["last_center_added_at_s"].as_f64().expect("a time") - 5.917).abs() < 1e-9);
    for key in [
        "time_thrust_saturated_s",
        "time_torque_saturated_s",
        "rms_estimate_error_n",
    ] {
        assert!(m[key].is_number(), "{key}: {}", m[key]);
    }
    assert_eq!(v["static"]["n_centers"], 1, "static: the initial layout");
    let csv = std::fs::read_to_string(&series).expect("series written");
    let header: Vec<&str> = csv.lines().next().expect("header").split(',').collect();
    for column in [
        "fhat_n_x_n",
        "fhat_rot_z_nm",
        "f_dist_y_n",
        "n_centers",
        "thrust_saturated",
    ] {
        assert!(header.contains(&column), "{column} missing");
    }
    let n_centers = header
        .iter()
        .position(|h| *h == "n_centers")
        .expect("column");
    let last: Vec<&str> = csv.lines().last().expect("rows").split(',').collect();
    assert_eq!(last[n_centers], "25");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn cli_help_documents_run() {
    let out = cli().arg("--help").output().expect("runs");
    let help = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success());
    for needle in ["run [SCENARIO.json]", "--out", "--series", "EXIT STATUS"] {
        assert!(help.contains(needle), "help lacks {needle}");
    }
}
