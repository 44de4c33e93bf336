//! Command line: `rkhs-mrac run SCENARIO.json [--out RESULT.json] [--series SERIES.csv]` and
//! `rkhs-mrac sweep SWEEP.json [--out DIR] [--jobs N]` (SPEC §15).

use crate::batch::{
    StderrProgress, default_jobs, load_sweep_file, run_sweep_to_dir, summary_table,
};
use crate::sim::{Scenario, run, series};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Usage text of `rkhs-mrac --help`.
pub const HELP: &str = "\
rkhs-mrac — quadcopter robust MRAC with an RKHS (Wendland-kernel) adaptive term

USAGE:
    rkhs-mrac run [SCENARIO.json] [--out RESULT.json] [--series SERIES.csv] [--series-every N]
    rkhs-mrac sweep SWEEP.json [--out DIR] [--jobs N]
    rkhs-mrac --help | --version

COMMANDS:
    run     Simulate a scenario headless (SPEC §12 JSON; without a file, the built-in default
            scenario: loop trajectory, sine disturbance, RKHS cube controller, 40 s at dt = 1 ms).
            Prints the result JSON (scenario_file, complete scenario, static diagnostics, metrics;
            SPEC §13) to stdout, or writes it to --out.
    sweep   Run every point of a sweep (SPEC §15; format in docs/sweeps.md, examples in sweeps/:
            a base scenario, overrides, and axes whose cartesian product gives the points) in
            parallel. Writes one result JSON per point, summary.csv and a self-contained copy of
            the sweep (sweep.json) to DIR; progress goes to stderr, and at the end a table
            (label, finite, steady_state_error, fill_distance, normalized_run_time) to stdout.

OPTIONS (run):
    --out FILE          Write the result JSON to FILE instead of stdout.
    --series FILE       Also write the time series as CSV (one row per sample; SI units in the
                        header names: t_s, r_x_m, v_x_mps, thrust_n, …).
    --series-every N    Keep every N-th sample in the CSV (default 1: all K + 1 samples).

OPTIONS (sweep):
    --out DIR           Output directory (default sweep-results/<sweep name>).
    --jobs N            Worker threads (default: the available parallelism). Metrics do not
                        depend on N; wall times do.

EXIT STATUS:
    0  the run completed — also when it diverged (metrics.finite = false, with nonfinite_at_s);
       for sweep: every point ran (diverged points are results, not errors)
    1  the scenario or sweep is invalid (the message names the field, e.g.
       `rkhs.length_scale: must be > 0, got -1`, `axes[0].path: unknown scenario field …`)
       or a file could not be read or written
    2  the command line is malformed
";

/// Runs the command line; returns the process exit code.
pub fn main(args: Vec<String>) -> i32 {
    match args.first().map(String::as_str) {
        None | Some("-h" | "--help" | "help") => {
            print!("{HELP}");
            0
        }
        Some("-V" | "--version") => {
            println!("rkhs-mrac {}", env!("CARGO_PKG_VERSION"));
            0
        }
        Some("run") => execute(RunArgs::parse(&args[1..]), run_command),
        Some("sweep") => execute(SweepArgs::parse(&args[1..]), sweep_command),
        Some(other) => usage_error(&format!("unknown command `{other}`")),
    }
}

/// Exit code of a subcommand: 2 for malformed arguments, 1 for a failed command, 0 otherwise.
fn execute<A>(parsed: Result<A, String>, command: impl FnOnce(&A) -> Result<(), String>) -> i32 {
    match parsed {
        Ok(args) => match command(&args) {
            Ok(()) => 0,
            Err(e) => {
                eprintln!("error: {e}");
                1
            }
        },
        Err(e) => usage_error(&e),
    }
}

fn usage_error(message: &str) -> i32 {
    eprintln!("error: {message}\n\n{HELP}");
    2
}

/// The value after option `name`, or an error naming the option.
fn option_value(it: &mut std::slice::Iter<'_, String>, name: &str) -> Result<String, String> {
    it.next()
        .cloned()
        .ok_or_else(|| format!("{name} needs a value"))
}

/// Arguments of `run`.
#[derive(Debug, Default, PartialEq)]
struct RunArgs {
    scenario: Option<String>,
    out: Option<String>,
    series: Option<String>,
    series_every: u64,
}

impl RunArgs {
    fn parse(args: &[String]) -> Result<Self, String> {
        let mut a = Self {
            series_every: 1,
            ..Self::default()
        };
        let mut it = args.iter();
        while let Some(arg) = it.next() {
            let mut value = |name: &str| option_value(&mut it, name);
            match arg.as_str() {
                "--out" | "-o" => a.out = Some(value("--out")?),
                "--series" => a.series = Some(value("--series")?),
                "--series-every" => {
                    let v = value("--series-every")?;
                    a.series_every =
                        v.parse().ok().filter(|&n| n >= 1).ok_or_else(|| {
                            format!("--series-every must be an integer ≥ 1, got {v}")
                        })?;
                }
                s if s.starts_with('-') => return Err(format!("unknown option `{s}`")),
                s if a.scenario.is_none() => a.scenario = Some(s.to_owned()),
                s => return Err(format!("unexpected argument `{s}`")),
            }
        }
        Ok(a)
    }
}

/// Arguments of `sweep`.
#[derive(Debug, Default, PartialEq)]
struct SweepArgs {
    sweep: String,
    out: Option<String>,
    jobs: Option<usize>,
}

impl SweepArgs {
    fn parse(args: &[String]) -> Result<Self, String> {
        let mut sweep = None;
        let mut a = Self::default();
        let mut it = args.iter();
        while let Some(arg) = it.next() {
            let mut value = |name: &str| option_value(&mut it, name);
            match arg.as_str() {
                "--out" | "-o" => a.out = Some(value("--out")?),
                "--jobs" | "-j" => {
                    let v = value("--jobs")?;
                    a.jobs = Some(
                        v.parse()
                            .ok()
                            .filter(|&n| n >= 1)
                            .ok_or_else(|| format!("--jobs must be an integer ≥ 1, got {v}"))?,
                    );
                }
                s if s.starts_with('-') => return Err(format!("unknown option `{s}`")),
                s if sweep.is_none() => sweep = Some(s.to_owned()),
                s => return Err(format!("unexpected argument `{s}`")),
            }
        }
        a.sweep =
            sweep.ok_or("sweep needs a sweep file, e.g. `rkhs-mrac sweep sweeps/smoke.json`")?;
        Ok(a)
    }
}

fn sweep_command(a: &SweepArgs) -> Result<(), String> {
    let spec = load_sweep_file(Path::new(&a.sweep)).map_err(|e| format!("{}: {e}", a.sweep))?;
    let out_dir = a.out.as_ref().map_or_else(
        || Path::new("sweep-results").join(spec.name()),
        PathBuf::from,
    );
    let jobs = a.jobs.unwrap_or_else(default_jobs);
    eprintln!(
        "sweep {}: {} on {} -> {}",
        spec.name(),
        counted(spec.n_points(), "point"),
        counted(jobs, "thread"),
        out_dir.display()
    );
    let progress = StderrProgress::new();
    let result = run_sweep_to_dir(&spec, &out_dir, jobs, |done| progress.report(done));
    progress.finish();
    let output = result.map_err(|e| format!("{}: {e}", a.sweep))?;
    print!("{}", summary_table(&output.points, &output.results));
    let diverged = output
        .results
        .iter()
        .filter(|r| !r.metrics.is_finite())
        .count();
    println!(
        "\n{} ({diverged} diverged) in {:.2} s wall time on {}.",
        counted(output.points.len(), "point"),
        output.wall_time_s,
        counted(jobs, "thread"),
    );
    println!(
        "Results: {} (one <index>_<label>.json per point, summary.csv, sweep.json)",
        output.out_dir.display()
    );
    if !output.other_files.is_empty() {
        println!(
            "Note: {} other file(s) in {} were not written by this run (left from an earlier one?).",
            output.other_files.len(),
            output.out_dir.display()
        );
    }
    Ok(())
}

/// `1 point`, `3 points`.
fn counted(n: usize, noun: &str) -> String {
    if n == 1 {
        format!("1 {noun}")
    } else {
        format!("{n} {noun}s")
    }
}

/// Reads and validates a scenario file; errors name the file and the field.
pub fn load_scenario(path: &str) -> Result<Scenario, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {path}: {e}"))?;
    Scenario::from_json(&text).map_err(|e| format!("{path}: {e}"))
}

/// The `scenario_file` field: the path as given, without a leading `./`.
fn display_path(path: &str) -> String {
    let p = Path::new(path);
    p.strip_prefix("./").unwrap_or(p).display().to_string()
}

fn run_command(a: &RunArgs) -> Result<(), String> {
    let (scenario, file) = match &a.scenario {
        Some(path) => (load_scenario(path)?, display_path(path)),
        None => (Scenario::default(), "builtin:default".to_owned()),
    };
    let origin = Instant::now();
    let clock = || origin.elapsed().as_secs_f64();
    let mut csv = a.series.as_ref().map(|_| series::header());
    let mut sample = 0_u64;
    let result = run(scenario, &file, clock, |sim| {
        if let Some(csv) = csv.as_mut() {
            if sample.is_multiple_of(a.series_every) {
                series::write_row(csv, &sim.sample());
            }
            sample += 1;
        }
    })
    .map_err(|e| format!("{file}: {e}"))?;
    if let (Some(path), Some(csv)) = (&a.series, &csv) {
        std::fs::write(path, csv).map_err(|e| format!("cannot write {path}: {e}"))?;
    }
    let json = result.to_json_pretty();
    match &a.out {
        Some(path) => {
            std::fs::write(path, json + "\n").map_err(|e| format!("cannot write {path}: {e}"))?
        }
        None => println!("{json}"),
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(s: &[&str]) -> Vec<String> {
        s.iter().map(|x| (*x).to_owned()).collect()
    }

    #[test]
    fn run_arguments_parse() {
        let a = RunArgs::parse(&args(&[
            "s.json",
            "--out",
            "r.json",
            "--series-every",
            "10",
        ]));
        assert_eq!(
            a,
            Ok(RunArgs {
                scenario: Some("s.json".into()),
                out: Some("r.json".into()),
                series: None,
                series_every: 10,
            })
        );
        assert!(RunArgs::parse(&args(&["--series"])).is_err());
        assert!(RunArgs::parse(&args(&["--bogus"])).is_err());
        assert!(RunArgs::parse(&args(&["--series-every", "0"])).is_err());
    }

    #[test]
    fn sweep_arguments_parse() {
        let a = SweepArgs::parse(&args(&["sweeps/smoke.json", "--out", "o", "--jobs", "2"]));
        assert_eq!(
            a,
            Ok(SweepArgs {
                sweep: "sweeps/smoke.json".into(),
                out: Some("o".into()),
                jobs: Some(2),
            })
        );
        assert!(SweepArgs::parse(&args(&[])).is_err());
        assert!(SweepArgs::parse(&args(&["s.json", "--jobs", "0"])).is_err());
        assert!(SweepArgs::parse(&args(&["s.json", "--jobs"])).is_err());
        assert!(SweepArgs::parse(&args(&["s.json", "t.json"])).is_err());
        assert_eq!(main(args(&["sweep"])), 2);
        assert_eq!(main(args(&["sweep", "--bogus", "s.json"])), 2);
    }
}
