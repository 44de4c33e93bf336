//! The 12 default scenarios (3 disturbances × baseline/MRAC/RKHS-cube/RKHS-torus) fly their 40 s:
//! every state finite, thrust positive and near m·g, the thrust inversion well posed
//! (m_est g − μ_z > 0) and the attitude small (SPEC §18: |φ|, |θ| below ≈0.35 rad). Also the CLI
//! that runs them.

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
fn cli_help_documents_run() {
    let out = cli().arg("--help").output().expect("runs");
    let help = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success());
    for needle in ["run [SCENARIO.json]", "--out", "--series", "EXIT STATUS"] {
        assert!(help.contains(needle), "help lacks {needle}");
    }
}
