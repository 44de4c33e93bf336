//! Sweeps that outgrow one machine (issue 10; docs/cluster.md), checked on the built binary:
//!
//! * shards 0/3, 1/3, 2/3 run as separate processes — into one shared directory and into one
//!   directory each — and merged give the single run's `summary.csv` (byte for byte once the two
//!   wall-time columns are blanked) and the same `summary_stats.csv`;
//! * a missing shard, a duplicated shard and a shard of another sweep are refused by name;
//! * GNU parallel runs the shards (skipped, with the reason printed, when it is not installed);
//! * `--shard auto/M` reads `SLURM_ARRAY_TASK_ID` / `JOB_COMPLETION_INDEX` and refuses without;
//! * a resumed run (point files deleted, one truncated) equals an uninterrupted one, keeps the
//!   complete files untouched and reruns everything for another sweep or with `--force`;
//! * a Monte Carlo sweep gives the same draws twice, writes them into each point's scenario and
//!   into `summary.csv`, and its statistics equal a direct computation from `summary.csv`.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn cli() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_rkhs-mrac"));
    c.current_dir(common::root());
    c.env_remove("SLURM_ARRAY_TASK_ID")
        .env_remove("JOB_COMPLETION_INDEX");
    c
}

fn scratch_dir(tag: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("cluster-{tag}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn ok(out: Output, what: &str) -> Output {
    assert!(
        out.status.success(),
        "{what}: {:?}\nstdout: {}\nstderr: {}",
        out.status,
        text(&out.stdout),
        text(&out.stderr)
    );
    out
}

fn refused(out: &Output, what: &str) -> String {
    assert_eq!(out.status.code(), Some(1), "{what}: {}", text(&out.stderr));
    text(&out.stderr)
}

/// A 6-point sweep of 1 s runs (two controllers × three disturbances), written into `dir`.
fn small_sweep(dir: &Path, horizon_s: f64) -> PathBuf {
    let file = dir.join(format!("small-{horizon_s}.json"));
    let sweep = serde_json::json!({
        "schema_version": 1,
        "name": "small",
        "base": {"horizon_s": horizon_s, "diagnostics": {"grid_per_axis": 5, "curve_samples": 36}},
        "axes": [
            {"path": "controller.kind", "values": ["mrac", "rkhs_cube"]},
            {"path": "disturbance.kind", "values": ["sine", "triangle", "square"]}
        ]
    });
    std::fs::write(&file, sweep.to_string()).expect("sweep file");
    file
}

fn run_sweep(sweep: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut c = cli();
    c.arg("sweep")
        .arg(sweep)
        .arg("--out")
        .arg(out)
        .args(["--jobs", "2"])
        .args(extra);
    ok(c.output().expect("runs"), &format!("sweep {extra:?}"))
}

fn merge(dirs: &[&Path], out: &Path) -> Output {
    let mut c = cli();
    c.args(["sweep", "merge"]).args(dirs).arg("--out").arg(out);
    c.output().expect("runs")
}

/// `summary.csv`'s bytes with the two wall-time cells of every row blanked (the only ones that
/// may differ between runs). The cells are found with the `csv` crate; they are adjacent plain
/// numbers, so `,<wall>,<normalized>,` is replaced by `,,,` in the raw line.
fn without_wall_times(file: &Path) -> String {
    let mut reader = csv::Reader::from_path(file).expect("summary.csv");
    let header = reader.headers().expect("header").clone();
    let wall = header
        .iter()
        .position(|h| h == "wall_time_s")
        .expect("wall_time_s");
    assert_eq!(header.get(wall + 1), Some("normalized_run_time_1"));
    let raw = read(file);
    let mut lines = raw.lines();
    let mut out = lines.next().expect("header line").to_owned() + "\n";
    for (line, record) in lines.zip(reader.records()) {
        let record = record.expect("a row");
        let cells = format!(",{},{},", &record[wall], &record[wall + 1]);
        assert_eq!(line.matches(&cells).count(), 1, "{line}");
        out.push_str(&line.replacen(&cells, ",,,", 1));
        out.push('\n');
    }
    out
}

fn read(file: &Path) -> String {
    std::fs::read_to_string(file).unwrap_or_else(|e| panic!("{}: {e}", file.display()))
}

#[test]
fn shards_run_apart_merge_into_the_single_run() {
    let dir = scratch_dir("shards");
    let sweep = small_sweep(&dir, 1.0);
    let full = dir.join("full");
    run_sweep(&sweep, &full, &[]);

    // One directory shared by the three shards (a cluster's shared file system).
    let shared = dir.join("shared");
    for k in 0..3 {
        let out = run_sweep(&sweep, &shared, &["--shard", &format!("{k}/3")]);
        assert!(text(&out.stdout).contains(&format!("shard-{k}-of-3.json")));
    }
    let merged = dir.join("merged");
    let out = ok(merge(&[&shared], &merged), "merge shared");
    println!("{}", text(&out.stdout));
    assert!(text(&out.stdout).contains("Merged 3 shards of sweep small (6 point(s)"));
    let expected = without_wall_times(&full.join("summary.csv"));
    assert_eq!(without_wall_times(&merged.join("summary.csv")), expected);
    assert_eq!(
        read(&merged.join("summary_stats.csv")),
        read(&full.join("summary_stats.csv"))
    );
    assert_eq!(
        read(&merged.join("sweep.json")),
        read(&full.join("sweep.json"))
    );

    // One directory per shard, merged into the first of them.
    let apart: Vec<PathBuf> = (0..3).map(|k| dir.join(format!("apart-{k}"))).collect();
    for (k, d) in apart.iter().enumerate() {
        run_sweep(&sweep, d, &["--shard", &format!("{k}/3")]);
    }
    let refs: Vec<&Path> = apart.iter().map(PathBuf::as_path).collect();
    ok(merge(&refs, &apart[0]), "merge apart");
    assert_eq!(without_wall_times(&apart[0].join("summary.csv")), expected);
    let files = |d: &Path| {
        let mut names: Vec<String> = std::fs::read_dir(d)
            .expect("dir")
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".json") && !n.starts_with("shard-"))
            .collect();
        names.sort();
        names
    };
    assert_eq!(
        files(&apart[0]),
        files(&full),
        "every point file is in the output"
    );

    // Refusals, each naming what is wrong.
    let missing = refused(&merge(&refs[..2], &dir.join("m1")), "missing shard");
    assert!(
        missing.contains("1 of 3 shards missing: 2/3 (points 2, 5 …)"),
        "{missing}"
    );
    let twice = dir.join("twice");
    std::fs::create_dir_all(&twice).expect("dir");
    for name in ["sweep.json", "shard-1-of-3.json"] {
        std::fs::copy(apart[1].join(name), twice.join(name)).expect("copy");
    }
    let dup = refused(
        &merge(&[refs[0], refs[1], refs[2], &twice], &dir.join("m2")),
        "duplicated shard",
    );
    assert!(dup.contains("shard 1/3 is given twice:"), "{dup}");
    let same_dir = refused(&merge(&[refs[0], refs[0]], &dir.join("m3")), "dir twice");
    assert!(same_dir.contains("is given twice"), "{same_dir}");
    let other = dir.join("other");
    run_sweep(&small_sweep(&dir, 2.0), &other, &["--shard", "2/3"]);
    let foreign = refused(
        &merge(&[refs[0], refs[1], &other], &dir.join("m4")),
        "other sweep",
    );
    assert!(foreign.contains("is a shard of another sweep"), "{foreign}");
    // A point file gone after its shard finished.
    std::fs::remove_file(point_file(&apart[2], "5_")).expect("point 5's file");
    let gone = refused(&merge(&refs, &dir.join("m5")), "missing point file");
    assert!(gone.contains("point 5 ("), "{gone}");
}

#[test]
fn gnu_parallel_runs_the_shards() {
    let has_parallel = Command::new("parallel")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !has_parallel {
        println!("skipped: GNU parallel is not installed (scripts/install-tools.sh installs it)");
        return;
    }
    let dir = scratch_dir("parallel");
    let sweep = small_sweep(&dir, 1.0);
    let full = dir.join("full");
    run_sweep(&sweep, &full, &[]);
    let shards = dir.join("shards");
    // As in docs/cluster.md.
    let out = Command::new("parallel")
        .current_dir(common::root())
        .args(["--will-cite", "--halt", "now,fail=1", "-j", "2"])
        .arg(env!("CARGO_BIN_EXE_rkhs-mrac"))
        .arg("sweep")
        .arg(&sweep)
        .args(["--shard", "{}/3", "--jobs", "1", "--out"])
        .arg(&shards)
        .args([":::", "0", "1", "2"])
        .output()
        .expect("parallel runs");
    ok(out, "parallel");
    ok(merge(&[&shards], &shards), "merge");
    assert_eq!(
        without_wall_times(&shards.join("summary.csv")),
        without_wall_times(&full.join("summary.csv"))
    );
}

#[test]
fn auto_shards_take_k_from_the_scheduler() {
    let dir = scratch_dir("auto");
    let sweep = small_sweep(&dir, 1.0);
    let out_dir = dir.join("out");
    let mut c = cli();
    c.arg("sweep")
        .arg(&sweep)
        .args(["--shard", "auto/3", "--out"])
        .arg(&out_dir);
    let none = c.output().expect("runs");
    assert_eq!(none.status.code(), Some(2));
    assert!(
        text(&none.stderr).contains("neither is set"),
        "{}",
        text(&none.stderr)
    );
    for (var, k) in [
        ("SLURM_ARRAY_TASK_ID", "0"),
        ("JOB_COMPLETION_INDEX", "1"),
        ("SLURM_ARRAY_TASK_ID", "2"),
    ] {
        let mut c = cli();
        c.env(var, k)
            .arg("sweep")
            .arg(&sweep)
            .args(["--shard", "auto/3", "--out"])
            .arg(&out_dir);
        ok(c.output().expect("runs"), var);
        assert!(out_dir.join(format!("shard-{k}-of-3.json")).exists());
    }
    let mut c = cli();
    c.env("SLURM_ARRAY_TASK_ID", "3")
        .arg("sweep")
        .arg(&sweep)
        .args(["--shard", "auto/3"]);
    let big = c.output().expect("runs");
    assert_eq!(big.status.code(), Some(2));
    assert!(
        text(&big.stderr).contains("SLURM_ARRAY_TASK_ID=3"),
        "{}",
        text(&big.stderr)
    );
    ok(merge(&[&out_dir], &out_dir), "merge");
}

#[test]
fn a_resumed_run_equals_an_uninterrupted_one() {
    let dir = scratch_dir("resume");
    let sweep = small_sweep(&dir, 1.0);
    let full = dir.join("full");
    run_sweep(&sweep, &full, &[]);
    let expected = without_wall_times(&full.join("summary.csv"));
    let point_files = |d: &Path| {
        let mut f: Vec<PathBuf> = std::fs::read_dir(d)
            .expect("dir")
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| {
                p.file_name()
                    .is_some_and(|n| n.to_string_lossy().as_bytes()[0].is_ascii_digit())
            })
            .collect();
        f.sort();
        f
    };
    let files = point_files(&full);
    assert_eq!(files.len(), 6);
    let before: Vec<String> = files.iter().map(|f| read(f)).collect();
    // A killed run: two results never written, one cut off mid-file.
    std::fs::remove_file(&files[1]).expect("rm");
    std::fs::remove_file(&files[4]).expect("rm");
    let cut = before[2].len() / 2;
    std::fs::write(&files[2], &before[2][..cut]).expect("truncate");
    let out = run_sweep(&sweep, &full, &[]);
    let stdout = text(&out.stdout);
    println!("{stdout}");
    assert!(
        stdout.contains("Resumed: 3 points kept from an earlier run of the same sweep (complete result files), 3 run now"),
        "{stdout}"
    );
    assert_eq!(without_wall_times(&full.join("summary.csv")), expected);
    for i in [0, 3, 5] {
        assert_eq!(read(&files[i]), before[i], "point {i} was kept as it was");
    }
    let rerun: RunResultLite = serde_json::from_str(&read(&files[2])).expect("complete again");
    assert_eq!(rerun.scenario_file, "sweep:small#2");

    // --force and another sweep in the same directory rerun everything.
    let forced = run_sweep(&sweep, &full, &["--force"]);
    assert!(!text(&forced.stdout).contains("Resumed"));
    let again = run_sweep(&sweep, &full, &[]);
    assert!(text(&again.stdout).contains("Resumed: 6 points kept"));
    let other = run_sweep(&small_sweep(&dir, 2.0), &full, &[]);
    assert!(!text(&other.stdout).contains("Resumed"));
    // No temporary file is left behind.
    let temps = std::fs::read_dir(&full)
        .expect("dir")
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains(".tmp-"))
        .count();
    assert_eq!(temps, 0);
}

#[derive(serde::Deserialize)]
struct RunResultLite {
    scenario_file: String,
}

/// A Monte Carlo sweep: 2 disturbances × 12 draws of (mass estimate, drag estimate).
fn mc_sweep(dir: &Path) -> PathBuf {
    let file = dir.join("mc.json");
    let sweep = serde_json::json!({
        "schema_version": 1,
        "name": "mc",
        "base": {"horizon_s": 1.0, "controller": {"kind": "mrac"}},
        "axes": [
            {"path": "disturbance.kind", "values": ["sine", "square"]},
            {"path": "outer_loop.mass_estimate_kg", "uniform": [0.8, 1.2], "samples": 12, "seed": 7},
            {"path": "outer_loop.drag_coefficients_estimate[0]", "log_uniform": [0.0005, 0.005], "samples": 12, "seed": 8}
        ]
    });
    std::fs::write(&file, sweep.to_string()).expect("sweep file");
    file
}

#[test]
fn monte_carlo_draws_repeat_and_their_statistics_are_direct() {
    use rkhs_mrac::sim::sweep::Distribution;
    let dir = scratch_dir("mc");
    let sweep = mc_sweep(&dir);
    let (a, b) = (dir.join("a"), dir.join("b"));
    let out = run_sweep(&sweep, &a, &[]);
    println!("{}", text(&out.stdout));
    assert!(text(&out.stdout).contains("steady_state_error_si"));
    run_sweep(&sweep, &b, &[]);
    assert_eq!(
        without_wall_times(&a.join("summary.csv")),
        without_wall_times(&b.join("summary.csv"))
    );
    assert_eq!(
        read(&a.join("summary_stats.csv")),
        read(&b.join("summary_stats.csv"))
    );

    // The drawn values: in summary.csv and in each point's scenario, exactly the documented draws.
    let mass = Distribution::Uniform { lo: 0.8, hi: 1.2 }.sample(7, 12);
    let mut reader = csv::Reader::from_path(a.join("summary.csv")).expect("summary");
    let header = reader.headers().expect("header").clone();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("{name}"))
    };
    let rows: Vec<csv::StringRecord> = reader.records().map(|r| r.expect("row")).collect();
    assert_eq!(rows.len(), 24);
    for (i, row) in rows.iter().enumerate() {
        let m: f64 = row[col("outer_loop.mass_estimate_kg")]
            .parse()
            .expect("mass");
        assert_eq!(m, mass[i % 12], "row {i}");
    }
    let point: serde_json::Value =
        serde_json::from_str(&read(&point_file(&a, "13_"))).expect("point 13");
    assert_eq!(
        point["scenario"]["outer_loop"]["mass_estimate_kg"].as_f64(),
        Some(mass[1])
    );

    // Statistics of steady_state_error_si per disturbance, computed here from summary.csv.
    let mut stats = csv::Reader::from_path(a.join("summary_stats.csv")).expect("stats");
    let sh = stats.headers().expect("header").clone();
    let scol = |name: &str| {
        sh.iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("{name}"))
    };
    let stat_rows: Vec<csv::StringRecord> = stats.records().map(|r| r.expect("row")).collect();
    for (g, group) in ["kind=sine", "kind=square"].iter().enumerate() {
        let mut values: Vec<f64> = rows[g * 12..(g + 1) * 12]
            .iter()
            .filter_map(|r| r[col("steady_state_error_si")].parse().ok())
            .collect();
        let diverged = rows[g * 12..(g + 1) * 12]
            .iter()
            .filter(|r| &r[col("finite")] == "false")
            .count();
        let n = values.len() as f64;
        let mean = values.iter().sum::<f64>() / n;
        let std = (values.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
        values.sort_by(f64::total_cmp);
        let q = |p: f64| {
            let h = (values.len() - 1) as f64 * p;
            let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
            values[lo] + (h - lo as f64) * (values[hi] - values[lo])
        };
        let row = stat_rows
            .iter()
            .find(|r| &r[scol("group")] == *group && &r[scol("metric")] == "steady_state_error_si")
            .unwrap_or_else(|| panic!("no row for {group}"));
        let get = |name: &str| -> f64 { row[scol(name)].parse().expect(name) };
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1e-300);
        assert_eq!(get("n_values") as usize, values.len());
        assert_eq!(get("fraction_diverged"), diverged as f64 / 12.0);
        for (name, want) in [
            ("mean", mean),
            ("std", std),
            ("min", values[0]),
            ("q05", q(0.05)),
            ("median", q(0.5)),
            ("q95", q(0.95)),
            ("max", values[values.len() - 1]),
        ] {
            assert!(
                close(get(name), want),
                "{group} {name}: {} vs {want}",
                get(name)
            );
        }
    }
}

/// The point file whose name starts with `prefix` (`5_`, `13_`).
fn point_file(dir: &Path, prefix: &str) -> PathBuf {
    std::fs::read_dir(dir)
        .expect("dir")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .find(|p| {
            p.file_name()
                .is_some_and(|n| n.to_string_lossy().starts_with(prefix))
        })
        .unwrap_or_else(|| panic!("no file {prefix}… in {}", dir.display()))
}
