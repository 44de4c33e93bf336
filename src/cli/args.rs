//! The command line's grammar, defined once with clap: every subcommand, option, default, range
//! and help text. The app's options are here too, so `rkhs-mrac app --help` documents them and
//! the app launcher receives them typed ([`AppArgs`]).

use crate::batch::shard::Shard;
use crate::sim::limits;
use crate::workbench::SPEED_RANGE;
use clap::{Args, Parser, Subcommand, value_parser};
use std::path::PathBuf;

const ABOUT: &str =
    "rkhs-mrac — quadcopter robust MRAC with an RKHS (Wendland-kernel) adaptive term";

const EXIT_STATUS: &str = "\
Exit status:
  0  the command completed; for run also when the run diverged (metrics.finite = false, with
     nonfinite_at_s), for sweep when every point ran (diverged points are results); also when
     standard output was closed early (e.g. by `| head`)
  1  invalid input: the scenario or sweep is invalid (the message names the field, e.g.
     `rkhs.length_scale: must be > 0, got -1`), too large, or a file cannot be read or written
  2  the command line is malformed";

/// `rkhs-mrac --help`: the overview.
const TOP_INTRO: &str = "\
Without a command, rkhs-mrac opens the visualiser (the same as `rkhs-mrac app`).
`-` as a file reads standard input (scenario, sweep) or writes standard output (--out, --series).

Examples:
  rkhs-mrac run scenarios/sine__rkhs_cube.json
  rkhs-mrac sweep sweeps/smoke.json --jobs 2
  rkhs-mrac completions bash > rkhs-mrac.bash";

/// `rkhs-mrac -h`: the overview with a one-line exit status.
const TOP_AFTER_HELP: &str = concat!(
    "Without a command, rkhs-mrac opens the visualiser (the same as `rkhs-mrac app`).\n",
    "`-` as a file reads standard input (scenario, sweep) or writes standard output (--out, --series).\n\n",
    "Exit status: 0 done, 1 invalid input or file error, 2 malformed command line (details: --help)."
);

const RUN_AFTER_HELP: &str = "\
Examples:
  rkhs-mrac run scenarios/sine__rkhs_cube.json
  rkhs-mrac run scenarios/square__mrac.json --out result.json --series series.csv
  rkhs-mrac run scenarios/sine__mrac.json --out=result.json --series - | head -3
  cat scenarios/sine__rkhs_torus.json | rkhs-mrac run - --out result.json
  rkhs-mrac run --series series.csv --series-every 100 --out result.json

The series CSV: a comment line `# rkhs-mrac series: scenario=\"…\", dt_s=…, stride=…,
controller=…`, the header (t_s, e_norm, r_x_m, v_x_mps, thrust_n, … — SI units in the names),
then one row per kept sample. pandas: pd.read_csv(path, comment=\"#\"); MATLAB:
readtable(path, \"CommentStyle\", \"#\").
";

const SWEEP_AFTER_HELP: &str = "\
Examples:
  rkhs-mrac sweep sweeps/smoke.json
  rkhs-mrac sweep sweeps/smoke.json --jobs 2 --out results/smoke
  for k in 0 1 2; do rkhs-mrac sweep sweeps/smoke.json --shard $k/3 --out results/shards; done
  rkhs-mrac sweep merge results/shards --out results/merged
  SLURM_ARRAY_TASK_ID=1 rkhs-mrac sweep sweeps/smoke.json --shard auto/3 --out results/shards

A re-run into the same --out keeps the points whose result is complete (--force reruns them).
Cluster schedulers (Slurm arrays, Kubernetes Indexed Jobs, GNU parallel): docs/cluster.md.
";

const MERGE_AFTER_HELP: &str = "\
Examples:
  rkhs-mrac sweep merge results/smoke --out results/smoke
  rkhs-mrac sweep merge shard-0 shard-1 shard-2 --out results/smoke
";

const COMPLETIONS_AFTER_HELP: &str = "\
Examples:
  rkhs-mrac completions bash > rkhs-mrac.bash

Install: bash — ~/.local/share/bash-completion/completions/rkhs-mrac; zsh — a file `_rkhs-mrac`
in a directory of $fpath; fish — ~/.config/fish/completions/rkhs-mrac.fish.
";

/// The command line.
#[derive(Debug, Clone, PartialEq, Parser)]
#[command(
    name = "rkhs-mrac",
    version,
    about = ABOUT,
    after_help = TOP_AFTER_HELP,
    after_long_help = format!("{TOP_INTRO}\n\n{EXIT_STATUS}"),
)]
pub struct Cli {
    /// What to do; without one, the visualiser opens.
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// The subcommands.
#[derive(Debug, Clone, PartialEq, Subcommand)]
pub enum Command {
    /// Simulate a scenario headless and print its result JSON (SPEC §12, §13)
    ///
    /// Runs the scenario to the end of its horizon and writes the result — scenario_file, the
    /// complete scenario, the static diagnostics and the metrics — as JSON. Without a scenario
    /// file: the built-in default (loop trajectory, sine disturbance, RKHS cube controller, 40 s
    /// at dt = 1 ms). A run that diverges is a result too ("finite": false, with nonfinite_at_s
    /// and the reason).
    #[command(after_help = RUN_AFTER_HELP, after_long_help = format!("{RUN_AFTER_HELP}\n{EXIT_STATUS}"))]
    Run(RunArgs),
    /// Run every point of a sweep in parallel (SPEC §15)
    ///
    /// A sweep (format: docs/sweeps.md; examples: sweeps/) is a base scenario, overrides, and axes
    /// whose cartesian product gives the points. Writes one result JSON per point, summary.csv and
    /// a self-contained copy of the sweep (sweep.json) to the output directory. Progress goes to
    /// stderr (a bar on a terminal, one line per point otherwise); at the end a table (label,
    /// finite, steady_state_error, fill_distance, normalized_run_time) goes to stdout. The metrics
    /// do not depend on --jobs; the wall times do.
    #[command(after_help = SWEEP_AFTER_HELP, after_long_help = format!("{SWEEP_AFTER_HELP}\n{EXIT_STATUS}"))]
    Sweep(SweepArgs),
    /// Open the visualiser (the default when no command is given)
    ///
    /// A native window with the built-in experiment — MRAC vs RKHS cube vs RKHS torus on the sine
    /// disturbance — already flying. Settings and cameras are saved between runs.
    App(AppArgs),
    /// Print a shell completion script to stdout
    #[command(after_help = COMPLETIONS_AFTER_HELP)]
    Completions(CompletionsArgs),
}

/// Options of `run`.
#[derive(Debug, Clone, PartialEq, Args)]
pub struct RunArgs {
    /// Scenario file (SPEC §12 JSON; `-`: standard input). Without it, the built-in default
    #[arg(value_name = "SCENARIO.json")]
    pub scenario: Option<PathBuf>,
    /// Write the result JSON to FILE instead of stdout (`-`: stdout)
    #[arg(short, long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Also write the time series as CSV to FILE (`-`: stdout, then --out must name a file)
    #[arg(long, value_name = "FILE")]
    pub series: Option<PathBuf>,
    /// Keep every N-th sample in the series (1: all K + 1 samples); an adaptation flag says
    /// whether adaptation ran at any step since the previous row
    #[arg(long, value_name = "N", default_value_t = 1,
          value_parser = value_parser!(u64).range(1..=limits::STEPS.max))]
    pub series_every: u64,
}

/// Options of `sweep` (or its `merge` subcommand).
#[derive(Debug, Clone, PartialEq, Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct SweepArgs {
    /// `merge`: join shards instead of running a sweep
    #[command(subcommand)]
    pub action: Option<SweepAction>,
    /// Sweep file (JSON, see docs/sweeps.md; `-`: standard input, a `base` path then relative to
    /// the current directory; a file named `merge`: `./merge`)
    #[arg(value_name = "SWEEP.json", required = true)]
    pub sweep: Option<PathBuf>,
    /// Output directory [default: sweep-results/<sweep name>]
    #[arg(short, long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Worker threads [default: the available parallelism]
    #[arg(short, long, value_name = "N",
          value_parser = value_parser!(u64).range(1..=limits::JOBS.max))]
    pub jobs: Option<u64>,
    /// Run only shard K of M: the points i ≡ K (mod M), plus a manifest shard-K-of-M.json for
    /// `sweep merge`. `auto/M` takes K from SLURM_ARRAY_TASK_ID or JOB_COMPLETION_INDEX
    #[arg(long, value_name = "K/M", value_parser = shard_arg)]
    pub shard: Option<ShardArg>,
    /// Run every point again, even those whose result in the output directory is complete and
    /// of the same sweep (which are otherwise kept: a re-run resumes)
    #[arg(long)]
    pub force: bool,
}

/// The subcommands of `sweep`.
#[derive(Debug, Clone, PartialEq, Subcommand)]
pub enum SweepAction {
    /// Join the shards of a sweep into the output of a single run
    ///
    /// Reads the shard manifests (shard-K-of-M.json) and point files in each DIR — one directory
    /// holding every shard, or one per shard — checks that they come from the same sweep (the
    /// SHA-256 of sweep.json), that every shard is there once and every point has its result,
    /// and writes sweep.json, the point files, summary.csv (as a single run writes it, wall times
    /// apart) and summary_stats.csv to --out.
    #[command(after_help = MERGE_AFTER_HELP)]
    Merge(MergeArgs),
}

/// Options of `sweep merge`.
#[derive(Debug, Clone, PartialEq, Args)]
pub struct MergeArgs {
    /// Shard output directories (each with sweep.json and shard-K-of-M.json manifests)
    #[arg(value_name = "DIR", required = true)]
    pub dirs: Vec<PathBuf>,
    /// Output directory (may be one of the DIRs)
    #[arg(short, long, value_name = "DIR", required = true)]
    pub out: PathBuf,
}

/// `--shard K/M` or `--shard auto/M`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShardArg {
    /// `K/M`, checked: `K < M`.
    Fixed(Shard),
    /// `auto/M`: `K` from the environment when the sweep starts.
    Auto {
        /// `M`.
        count: u64,
    },
}

/// Parses `K/M` or `auto/M`.
fn shard_arg(text: &str) -> Result<ShardArg, String> {
    let (k, m) = text
        .split_once('/')
        .ok_or_else(|| format!("`{text}` is not K/M (e.g. 0/4) or auto/M"))?;
    let count: u64 = m
        .parse()
        .map_err(|_| format!("M in `{text}` is not a whole number"))?;
    if k == "auto" {
        Shard::new(0, count)?;
        return Ok(ShardArg::Auto { count });
    }
    let index: u64 = k
        .parse()
        .map_err(|_| format!("K in `{text}` is not a whole number or `auto`"))?;
    Shard::new(index, count).map(ShardArg::Fixed)
}

/// Options of `app`, handed to the app launcher as they are.
#[derive(Debug, Clone, PartialEq, Default, Args)]
pub struct AppArgs {
    /// Start from the defaults: ignore the saved settings, and do not overwrite them
    #[arg(long)]
    pub fresh: bool,
    /// Simulation speed [× real time], from 0.05 to 50
    #[arg(long, value_name = "X", value_parser = speed)]
    pub speed: Option<f64>,
    /// Print frame-time statistics after SECONDS of flying (runs playing and looping), then exit
    #[arg(long, value_name = "SECONDS", value_parser = positive_seconds)]
    pub frame_report: Option<f64>,
    /// Present frames without waiting for the display's refresh (for frame-time measurements)
    #[arg(long)]
    pub no_vsync: bool,
}

/// Options of `completions`.
#[derive(Debug, Clone, PartialEq, Args)]
pub struct CompletionsArgs {
    /// The shell to complete for
    #[arg(value_enum)]
    pub shell: clap_complete::Shell,
}

/// `--speed`: a finite factor in [`SPEED_RANGE`].
fn speed(text: &str) -> Result<f64, String> {
    let x: f64 = text
        .parse()
        .map_err(|_| format!("`{text}` is not a number"))?;
    if SPEED_RANGE.contains(&x) {
        Ok(x)
    } else {
        Err(format!(
            "must be from {} to {}, got {text}",
            SPEED_RANGE.start(),
            SPEED_RANGE.end()
        ))
    }
}

/// `--frame-report`: a finite number of seconds > 0.
fn positive_seconds(text: &str) -> Result<f64, String> {
    let x: f64 = text
        .parse()
        .map_err(|_| format!("`{text}` is not a number of seconds"))?;
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(format!("must be a number of seconds > 0, got {text}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    fn parse(args: &[&str]) -> Result<Cli, clap::Error> {
        Cli::try_parse_from(std::iter::once("rkhs-mrac").chain(args.iter().copied()))
    }

    #[test]
    fn the_grammar_is_consistent() {
        Cli::command().debug_assert();
    }

    #[test]
    fn run_options_take_both_spellings_and_dash() {
        let cli = parse(&[
            "run",
            "-",
            "--out=r.json",
            "--series",
            "s.csv",
            "--series-every",
            "10",
        ])
        .expect("parses");
        assert_eq!(
            cli.command,
            Some(Command::Run(RunArgs {
                scenario: Some("-".into()),
                out: Some("r.json".into()),
                series: Some("s.csv".into()),
                series_every: 10,
            }))
        );
        assert!(parse(&["run", "--series"]).is_err());
        assert!(parse(&["run", "--series-every", "0"]).is_err());
        assert!(parse(&["run", "a.json", "b.json"]).is_err());
    }

    #[test]
    fn sweep_and_app_options_are_bounded() {
        let cli = parse(&["sweep", "s.json", "-j", "2", "-o", "dir"]).expect("parses");
        assert_eq!(
            cli.command,
            Some(Command::Sweep(SweepArgs {
                action: None,
                sweep: Some("s.json".into()),
                out: Some("dir".into()),
                jobs: Some(2),
                shard: None,
                force: false,
            }))
        );
        let shard = |s: &str| match parse(&["sweep", "s.json", "--shard", s]) {
            Ok(Cli {
                command: Some(Command::Sweep(a)),
            }) => a.shard,
            _ => None,
        };
        assert_eq!(
            shard("1/3"),
            Some(ShardArg::Fixed(Shard::new(1, 3).unwrap()))
        );
        assert_eq!(shard("auto/4"), Some(ShardArg::Auto { count: 4 }));
        for bad in ["3/3", "1/0", "x/3", "1", "auto/x", "-1/3"] {
            assert_eq!(shard(bad), None, "{bad}");
        }
        let merge = parse(&["sweep", "merge", "a", "b", "--out", "c"]).expect("merge");
        assert_eq!(
            merge.command,
            Some(Command::Sweep(SweepArgs {
                action: Some(SweepAction::Merge(MergeArgs {
                    dirs: vec!["a".into(), "b".into()],
                    out: "c".into(),
                })),
                sweep: None,
                out: None,
                jobs: None,
                shard: None,
                force: false,
            }))
        );
        assert!(
            parse(&["sweep", "merge", "a"]).is_err(),
            "merge needs --out"
        );
        assert!(
            parse(&["sweep", "merge", "--out", "c"]).is_err(),
            "merge needs a DIR"
        );
        assert!(parse(&["sweep"]).is_err());
        assert!(parse(&["sweep", "s.json", "--jobs", "0"]).is_err());
        assert!(parse(&["sweep", "s.json", "--jobs", "100000"]).is_err());
        let app = parse(&["app", "--speed", "10", "--frame-report=20", "--fresh"]).expect("app");
        assert_eq!(
            app.command,
            Some(Command::App(AppArgs {
                fresh: true,
                speed: Some(10.0),
                frame_report: Some(20.0),
                no_vsync: false,
            }))
        );
        assert!(parse(&["app", "--speed", "1000"]).is_err());
        assert!(parse(&["app", "--frame-report", "-1"]).is_err());
        assert!(parse(&["app", "--speed", "NaN"]).is_err());
        assert_eq!(parse(&[]).expect("no command").command, None);
    }
}
