//! The command line behaves as its users expect (issue 8), checked on the built binary:
//!
//! * `run` prints the SPEC §13 result; `--out FILE` and `--out=FILE` both work; `-` reads the
//!   scenario (or sweep) from stdin and writes to stdout; an invalid scenario is exit 1 with the
//!   field path; a diverged run is a result (exit 0).
//! * A closed stdout (`| head -1`, a real pipe closed after one line) ends the program with exit 0
//!   and nothing on stderr — no "panicked".
//! * A usage error is exactly one line and a hint, exit 2; `--help` on every subcommand documents
//!   its options (the app's too); `completions bash` prints a script.
//! * Every command printed in the help's examples and in README's "Command line" block works as
//!   written (run from a scratch directory that sees the repository's scenarios and sweeps).
//! * Inputs too large are refused before anything is allocated: a series that would exceed
//!   `SERIES_CELLS`, a document longer than `DOCUMENT_BYTES` on stdin.
//! * The series CSV read back with the `csv` crate gives the exact `f64`s of the run, never `-0`.

mod common;

use rkhs_mrac::sim::{Scenario, Simulation, limits, series};
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn cli() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_rkhs-mrac"));
    c.current_dir(common::root());
    c
}

/// A fresh directory for one test's files (per test tag, emptied first).
fn scratch_dir(tag: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("cli-{tag}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir
}

/// A scratch directory where `scenarios/` and `sweeps/` are the repository's (symlinks), for
/// commands written relative to the repository root.
fn repo_like_dir(tag: &str) -> PathBuf {
    let dir = scratch_dir(tag);
    for sub in ["scenarios", "sweeps"] {
        std::os::unix::fs::symlink(common::root().join(sub), dir.join(sub)).expect("symlink");
    }
    dir
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn assert_ok(out: &Output, what: &str) {
    assert!(
        out.status.success(),
        "{what}: {:?}\nstderr: {}",
        out.status,
        text(&out.stderr)
    );
}

fn with_stdin(mut command: Command, input: &[u8]) -> Output {
    let mut child = command
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawns");
    let mut stdin = child.stdin.take().expect("stdin");
    // The program may stop reading early (a refused document); a broken pipe here is fine.
    let _ = stdin.write_all(input);
    drop(stdin);
    child.wait_with_output().expect("runs")
}

#[test]
fn run_prints_the_result_json() {
    let out = cli()
        .args(["run", "scenarios/sine__rkhs_cube.json"])
        .output()
        .expect("runs");
    assert_ok(&out, "run");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    assert_eq!(v["scenario_file"], "scenarios/sine__rkhs_cube.json");
    assert_eq!(v["scenario"]["controller"]["kind"], "rkhs_cube");
    assert_eq!(v["static"]["n_centers"], 27);
    assert_eq!(v["metrics"]["finite"], true);
    assert!(v["metrics"]["wall_time_s"].as_f64().expect("timed") > 0.0);
    assert!(
        out.stderr.is_empty(),
        "nothing on stderr: {}",
        text(&out.stderr)
    );
}

#[test]
fn out_takes_both_spellings_and_dash_is_stdin_and_stdout() {
    let dir = scratch_dir("out");
    let (a, b) = (dir.join("a.json"), dir.join("b.json"));
    let spaced = cli()
        .args(["run", "scenarios/sine__mrac.json", "--out"])
        .arg(&a)
        .output()
        .expect("runs");
    assert_ok(&spaced, "--out FILE");
    let joined = cli()
        .args(["run", "scenarios/sine__mrac.json"])
        .arg(format!("--out={}", b.display()))
        .output()
        .expect("runs");
    assert_ok(&joined, "--out=FILE");
    assert!(spaced.stdout.is_empty() && joined.stdout.is_empty());
    let read = |p: &Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(p).expect("written")).expect("JSON")
    };
    let (ra, rb) = (read(&a), read(&b));
    assert_eq!(
        ra["metrics"]["steady_state_error"],
        rb["metrics"]["steady_state_error"]
    );

    let scenario = std::fs::read(common::root().join("scenarios/sine__mrac.json")).expect("file");
    let mut piped = cli();
    piped.args(["run", "-", "--out", "-"]);
    let out = with_stdin(piped, &scenario);
    assert_ok(&out, "run - --out -");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    assert_eq!(v["scenario_file"], "stdin");
    assert_eq!(untimed(&v["metrics"]), untimed(&ra["metrics"]));

    let sweep = br#"{"schema_version": 1, "name": "piped", "base": {"horizon_s": 0.5},
        "axes": [{"path": "controller.kind", "values": ["mrac", "rkhs_cube"]}]}"#;
    let mut piped = cli();
    piped
        .arg("sweep")
        .arg("-")
        .arg("--out")
        .arg(dir.join("sweep"));
    let out = with_stdin(piped, sweep);
    assert_ok(&out, "sweep -");
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains("[2/2] "),
        "plain progress lines off a terminal:\n{stderr}"
    );
    assert!(
        text(&out.stdout).contains("2 points (0 diverged)"),
        "{}",
        text(&out.stdout)
    );
    assert!(dir.join("sweep/summary.csv").is_file());
}

/// The metrics without the wall times (which differ between two runs of one scenario).
fn untimed(metrics: &serde_json::Value) -> serde_json::Value {
    let mut m = metrics.clone();
    if let Some(map) = m.as_object_mut() {
        map.remove("wall_time_s");
        map.remove("normalized_run_time");
    }
    m
}

#[test]
fn a_closed_stdout_ends_the_program_quietly() {
    let dir = scratch_dir("pipe");
    // The series (≈10 MB) goes to a pipe whose reader leaves after the first line.
    let cases: [(&str, Vec<String>); 4] = [
        (
            "--series -",
            vec![
                "run".into(),
                "scenarios/sine__mrac.json".into(),
                "--out".into(),
                dir.join("r.json").display().to_string(),
                "--series".into(),
                "-".into(),
            ],
        ),
        (
            "result JSON",
            vec!["run".into(), "scenarios/sine__rkhs_torus.json".into()],
        ),
        ("completions", vec!["completions".into(), "bash".into()]),
        (
            // Issue 8's command: a path that is the pipe.
            "--series /dev/stdout",
            vec![
                "run".into(),
                "scenarios/sine__mrac.json".into(),
                "--series".into(),
                "/dev/stdout".into(),
            ],
        ),
    ];
    for (what, args) in cases {
        let mut child = cli()
            .args(&args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("spawns");
        let stdout = child.stdout.take().expect("stdout");
        let mut first = String::new();
        BufReader::new(stdout)
            .read_line(&mut first)
            .expect("a line");
        // The reader is dropped here: the pipe is closed after one line.
        let out = child.wait_with_output().expect("exits");
        let stderr = text(&out.stderr);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{what}: {:?}\n{stderr}",
            out.status
        );
        assert!(!stderr.contains("panicked"), "{what}: {stderr}");
        assert!(stderr.is_empty(), "{what}: quiet, got {stderr}");
        assert!(!first.is_empty(), "{what}: the line was written");
    }
}

#[test]
fn a_usage_error_is_one_line_and_a_hint() {
    let out = cli().args(["run", "--foo"]).output().expect("runs");
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        text(&out.stderr),
        "error: unknown option '--foo'\nsee 'rkhs-mrac run --help'\n"
    );
    assert!(out.stdout.is_empty());
    for args in [
        &["sweep"][..],
        &["frobnicate"],
        &["run", "--series-every", "0"],
        &["sweep", "sweeps/smoke.json", "--jobs", "many"],
        &["app", "--speed", "1000"],
    ] {
        let out = cli().args(args).output().expect("runs");
        let stderr = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        let lines: Vec<&str> = stderr.lines().collect();
        assert_eq!(lines.len(), 2, "{args:?}: {stderr}");
        assert!(lines[0].starts_with("error: "), "{args:?}: {stderr}");
        assert!(
            lines[1].starts_with("see 'rkhs-mrac "),
            "{args:?}: {stderr}"
        );
    }
    // Both outputs on stdout cannot be told apart: refused before running.
    let out = cli().args(["run", "--series", "-"]).output().expect("runs");
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
    assert!(text(&out.stderr).contains("give --out FILE"));
}

#[test]
fn invalid_input_is_exit_1_with_the_field_path_and_a_divergence_is_a_result() {
    let dir = scratch_dir("bad");
    let bad = dir.join("bad.json");
    std::fs::write(&bad, r#"{"rkhs": {"length_scale": -1}}"#).expect("write");
    let out = cli().arg("run").arg(&bad).output().expect("runs");
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    assert!(
        err.contains("rkhs.length_scale: must be > 0, got -1"),
        "{err}"
    );

    let diverge = dir.join("diverge.json");
    std::fs::write(
        &diverge,
        r#"{"controller": {"kind": "mrac"}, "disturbance": {"kind": "square"},
            "inner_loop": {"dead_zone": 0.0}, "horizon_s": 1.0}"#,
    )
    .expect("write");
    let out = cli().arg("run").arg(&diverge).output().expect("runs");
    assert_ok(&out, "diverging run");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(v["metrics"]["finite"], false);
    assert!(v["metrics"]["nonfinite_at_s"].as_f64().expect("time") < 0.1);
}

#[test]
fn sizes_from_input_are_refused_before_anything_is_allocated() {
    // 1e8 steps × 44 columns would be ≈80 GB of CSV: refused at once, naming the option.
    let dir = scratch_dir("big");
    let long = dir.join("long.json");
    std::fs::write(
        &long,
        r#"{"horizon_s": 100000.0, "controller": {"kind": "baseline"}}"#,
    )
    .expect("write");
    let out = cli()
        .arg("run")
        .arg(&long)
        .args(["--series", "-", "--out"])
        .arg(dir.join("r.json"))
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    assert!(
        err.starts_with("error: --series-every: 100000001 rows × 64 columns"),
        "{err}"
    );
    assert!(out.stdout.is_empty(), "nothing was written");

    // A document over DOCUMENT_BYTES on stdin: refused after reading one byte more than that.
    let huge = vec![b' '; (limits::DOCUMENT_BYTES.max + 1000) as usize];
    let mut piped = cli();
    piped.args(["run", "-"]);
    let out = with_stdin(piped, &huge);
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    assert!(err.contains("stdin: must be ≤ 16777216"), "{err}");

    // The crafted diagnostics of issue 8 (5000³ grid points, 4e9 curve samples).
    for (field, value) in [("grid_per_axis", "5000"), ("curve_samples", "4000000000")] {
        let file = dir.join(format!("{field}.json"));
        std::fs::write(
            &file,
            format!(r#"{{"diagnostics": {{"{field}": {value}}}}}"#),
        )
        .expect("write");
        let out = cli().arg("run").arg(&file).output().expect("runs");
        assert_eq!(out.status.code(), Some(1), "{field}");
        let err = text(&out.stderr);
        assert!(
            err.contains(&format!("diagnostics.{field}: must be ≤ ")),
            "{err}"
        );
    }
}

#[test]
fn help_documents_every_subcommand() {
    let help = |args: &[&str]| {
        let out = cli().args(args).output().expect("runs");
        assert_ok(&out, &format!("{args:?}"));
        text(&out.stdout)
    };
    let top = help(&["--help"]);
    for needle in ["run", "sweep", "app", "completions", "Exit status"] {
        assert!(top.contains(needle), "--help lacks {needle}:\n{top}");
    }
    let run = help(&["run", "--help"]);
    for needle in [
        "[SCENARIO.json]",
        "--out <FILE>",
        "--series <FILE>",
        "--series-every <N>",
        "Examples:",
        "comment=\"#\"",
        "Exit status",
    ] {
        assert!(run.contains(needle), "run --help lacks {needle}:\n{run}");
    }
    let sweep = help(&["sweep", "--help"]);
    for needle in [
        "<SWEEP.json>",
        "--out <DIR>",
        "--jobs <N>",
        "docs/sweeps.md",
    ] {
        assert!(
            sweep.contains(needle),
            "sweep --help lacks {needle}:\n{sweep}"
        );
    }
    let app = help(&["app", "--help"]);
    for needle in [
        "--fresh",
        "--speed <X>",
        "--frame-report <SECONDS>",
        "--no-vsync",
    ] {
        assert!(app.contains(needle), "app --help lacks {needle}:\n{app}");
    }
    let version = help(&["--version"]);
    assert_eq!(
        version.trim(),
        format!("rkhs-mrac {}", env!("CARGO_PKG_VERSION"))
    );
}

#[test]
fn completions_bash_prints_a_script() {
    let out = cli().args(["completions", "bash"]).output().expect("runs");
    assert_ok(&out, "completions bash");
    let script = text(&out.stdout);
    assert!(script.contains("_rkhs__mrac()"), "{script}");
    assert!(script.contains("complete -F _rkhs__mrac"), "{script}");
    for word in ["run", "sweep", "--series-every", "--frame-report"] {
        assert!(script.contains(word), "the script completes {word}");
    }
    // bash accepts it and registers the completion.
    let dir = scratch_dir("completions");
    let file = dir.join("rkhs-mrac.bash");
    std::fs::write(&file, &script).expect("write");
    let out = Command::new("bash")
        .arg("-c")
        .arg(format!(
            "source {} && complete -p rkhs-mrac",
            file.display()
        ))
        .output()
        .expect("bash runs");
    assert_ok(&out, "source the script");
    assert!(
        text(&out.stdout).contains("_rkhs__mrac"),
        "{}",
        text(&out.stdout)
    );
}

/// Runs a documented command line in bash (pipes and redirections as written), with the built
/// binary first on `PATH`.
fn run_documented(line: &str, dir: &Path) -> Output {
    let bin_dir = Path::new(env!("CARGO_BIN_EXE_rkhs-mrac"))
        .parent()
        .expect("binary directory");
    let path = format!(
        "{}:{}",
        bin_dir.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    Command::new("bash")
        .args(["-o", "pipefail", "-c", line])
        .env("PATH", path)
        .current_dir(dir)
        .output()
        .expect("bash runs")
}

#[test]
fn the_help_examples_work_as_written() {
    let dir = repo_like_dir("examples");
    let mut examples = Vec::new();
    for args in [
        &["--help"][..],
        &["run", "--help"],
        &["sweep", "--help"],
        &["completions", "--help"],
    ] {
        let out = cli().args(args).output().expect("runs");
        let help = text(&out.stdout);
        let section = help
            .split("Examples:\n")
            .nth(1)
            .unwrap_or_else(|| panic!("{args:?} has no examples:\n{help}"));
        examples.extend(
            section
                .lines()
                .take_while(|l| l.starts_with("  "))
                .map(|l| l.trim().to_owned()),
        );
    }
    assert!(examples.len() >= 8, "{examples:?}");
    for line in &examples {
        let out = run_documented(line, &dir);
        assert_ok(&out, line);
    }
}

#[test]
fn the_readme_commands_work_as_written() {
    let readme = std::fs::read_to_string(common::root().join("README.md")).expect("README");
    let block = readme
        .split("## Command line")
        .nth(1)
        .and_then(|s| s.split("```sh\n").nth(1))
        .and_then(|s| s.split("```").next())
        .expect("a sh block under ## Command line");
    let dir = repo_like_dir("readme");
    let mut n = 0;
    for line in block.lines().filter(|l| !l.trim().is_empty()) {
        let command = line.split(" #").next().unwrap_or(line).trim();
        let args = command
            .strip_prefix("cargo run --release -- ")
            .unwrap_or_else(|| panic!("README command not of the documented form: {line}"));
        let out = run_documented(&format!("rkhs-mrac {args}"), &dir);
        assert_ok(&out, line);
        n += 1;
    }
    assert!(n >= 5, "{n} commands");
}

#[test]
fn the_series_reads_back_exactly_with_a_csv_reader() {
    let scenario_path = common::root().join("scenarios/square__rkhs_torus.json");
    let mut scenario = Scenario::from_json(&std::fs::read_to_string(&scenario_path).expect("file"))
        .expect("valid");
    scenario.horizon_s = 2.0;
    let dir = scratch_dir("csv");
    let file = dir.join("short.json");
    std::fs::write(&file, scenario.to_json_pretty()).expect("write");
    let out = cli()
        .arg("run")
        .arg(&file)
        .args(["--series", "-", "--out"])
        .arg(dir.join("r.json"))
        .output()
        .expect("runs");
    assert_ok(&out, "run --series -");

    // The same run in process: every sample, in order.
    let mut sim = Simulation::new(scenario.clone()).expect("valid");
    let mut samples = vec![sim.sample()];
    while sim.status().is_running() {
        sim.step();
        samples.push(sim.sample());
    }
    let mut reader = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_reader(&out.stdout[..]);
    let header: Vec<String> = reader
        .headers()
        .expect("a header")
        .iter()
        .map(str::to_owned)
        .collect();
    assert_eq!(header, series::column_names());
    let first_line = text(&out.stdout)
        .lines()
        .next()
        .unwrap_or_default()
        .to_owned();
    assert_eq!(
        first_line,
        format!(
            "# rkhs-mrac series: scenario=\"{}\", dt_s=0.001, stride=1, controller=rkhs_torus",
            scenario.name
        )
    );
    let mut rows = 0;
    for (k, record) in reader.records().enumerate() {
        let record = record.expect("a record");
        let sample = &samples[k];
        for (cell, column) in record.iter().zip(series::columns()) {
            assert_ne!(cell, "-0", "row {k} {}: no negative zero", column.name);
            assert!(
                cell.len() <= 24,
                "row {k} {}: {cell} is not short",
                column.name
            );
            let got: f64 = cell.parse().expect("a number");
            let want = (column.value)(sample);
            let want = if want == 0.0 { 0.0 } else { want };
            assert_eq!(
                got.to_bits(),
                want.to_bits(),
                "row {k} {}: {cell}",
                column.name
            );
        }
        rows += 1;
    }
    assert_eq!(rows, samples.len(), "one row per sample (K + 1)");
}

#[test]
fn readme_lists_every_limit() {
    let readme = std::fs::read_to_string(common::root().join("README.md")).expect("README");
    let table = readme.split("## Limits").nth(1).expect("a Limits section");
    for limit in limits::ALL {
        assert!(
            table.contains(&format!("| `{}` |", limit.name)),
            "README's Limits table lacks {}",
            limit.name
        );
    }
}

/// The fuzz test's regression corpus through the binary: a refused file is exit 1 with its field
/// path first on stderr (after the file name), a valid one exit 0 — nothing aborts.
#[test]
fn the_regression_corpus_through_the_binary() {
    let dir = common::root().join("tests/data/fuzz-corpus");
    let manifest = std::fs::read_to_string(dir.join("expected.txt")).expect("expected.txt");
    let out_dir = scratch_dir("corpus");
    let mut n = 0;
    for line in manifest
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
    {
        let parts: Vec<&str> = line.split_whitespace().collect();
        let (file, kind, outcome) = (parts[0], parts[1], parts[2]);
        let mut command = cli();
        match kind {
            "scenario" => command.arg("run").arg(dir.join(file)).arg("--out"),
            "sweep" => command.arg("sweep").arg(dir.join(file)).arg("--out"),
            _ => continue,
        };
        let out = command.arg(out_dir.join(file)).output().expect("runs");
        let stderr = text(&out.stderr);
        assert!(!stderr.contains("panicked"), "{file}: {stderr}");
        if outcome == "runs" {
            assert_ok(&out, file);
        } else {
            assert_eq!(out.status.code(), Some(1), "{file}: {stderr}");
            // `.` (the whole document) may also be a read error, which names the file alone.
            let path = parts[3].trim_end_matches('*');
            assert!(
                stderr.contains(&format!(": {path}")) || (path == "." && stderr.contains(file)),
                "{file}: {stderr}"
            );
        }
        n += 1;
    }
    assert!(n >= 25, "{n} files");
}

#[test]
fn run_prints_the_v2_metrics_and_writes_the_learned_disturbance() {
    let dir = scratch_dir("v2");
    let series = dir.join("series.csv");
    let out = cli()
        .args(["run", "scenarios/v2_growth__sine.json", "--series"])
        .arg(&series)
        .args(["--series-every", "1000"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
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
    let mut lines = csv.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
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
