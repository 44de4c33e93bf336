//! `rkhs-mrac sweep`: every point of a sweep on a thread pool, the output directory, the progress
//! on stderr and the end-of-sweep table on stdout (SPEC §15; docs/sweeps.md).

use super::output::{Output, aligned_columns, note};
use super::progress::{Progress, timing};
use super::stats_table::stats_table;
use super::{Failure, ShardArg, SweepArgs};
use crate::batch::shard::Shard;
use crate::batch::{DirOptions, default_jobs, load_sweep_file, run_sweep_into};
use crate::input::source_name;
use crate::sim::RunResult;
use crate::sim::sweep::SweepPoint;
use std::path::Path;

/// The environment variables `--shard auto/M` reads `K` from, in order: a Slurm job array's task
/// id, a Kubernetes Indexed Job's completion index.
pub const SHARD_INDEX_VARS: [&str; 2] = ["SLURM_ARRAY_TASK_ID", "JOB_COMPLETION_INDEX"];

/// Runs the sweep of `a.sweep` and reports it.
pub(super) fn sweep(a: &SweepArgs) -> Result<(), Failure> {
    let Some(file) = a.sweep.as_deref() else {
        return Err(usage(
            "a sweep file is required (or `sweep merge`)".to_owned(),
        ));
    };
    let shard = resolve_shard(a.shard, |var| std::env::var(var).ok())?;
    let name = source_name(file);
    let spec = load_sweep_file(file).map_err(|e| Failure::Invalid(format!("{name}: {e}")))?;
    let out_dir = a
        .out
        .clone()
        .unwrap_or_else(|| Path::new("sweep-results").join(spec.name()));
    let jobs = a
        .jobs
        .and_then(|j| usize::try_from(j).ok())
        .unwrap_or_else(default_jobs);
    let which = shard.map(|s| format!(" (shard {s})")).unwrap_or_default();
    note(&format!(
        "sweep {}{which}: {} on {} -> {}",
        spec.name(),
        counted(spec.n_points(), "point"),
        counted(jobs, "thread"),
        out_dir.display()
    ));
    let progress = Progress::new();
    let options = DirOptions {
        shard,
        force: a.force,
    };
    let result = run_sweep_into(&spec, &out_dir, jobs, options, |event| {
        progress.event(event);
    });
    progress.finish();
    let output = result.map_err(|e| Failure::Invalid(format!("{name}: {e}")))?;
    let diverged = output
        .results
        .iter()
        .filter(|r| !r.metrics.is_finite())
        .count();
    let has_mc = (0..spec.axes().len()).any(|i| spec.is_monte_carlo(i));
    let mut text = if has_mc && shard.is_none() {
        stats_table(&spec.stats(&output.points, &output.results))
    } else {
        summary_table(&output.points, &output.results)
    };
    text.push_str(&format!(
        "\n{} ({diverged} diverged) in {:.2} s wall time on {}.\n",
        counted(output.points.len(), "point"),
        output.wall_time_s,
        counted(jobs, "thread"),
    ));
    if !output.resumed.is_empty() {
        text.push_str(&format!(
            "Resumed: {} kept from an earlier run of the same sweep (complete result files), {} run now; --force reruns all.\n",
            counted(output.resumed.len(), "point"),
            output.points.len() - output.resumed.len()
        ));
    }
    match &output.manifest_file {
        Some(manifest) => text.push_str(&format!(
            "Results: {} (one <index>_<label>.json per point of the shard, {}); when every shard is done: rkhs-mrac sweep merge {} --out DIR\n",
            output.out_dir.display(),
            manifest.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default(),
            output.out_dir.display()
        )),
        None => text.push_str(&format!(
            "Results: {} (one <index>_<label>.json per point, summary.csv, summary_stats.csv, sweep.json)\n",
            output.out_dir.display()
        )),
    }
    if !output.other_files.is_empty() {
        text.push_str(&format!(
            "Note: {} other file(s) in {} were not written by this run (left from an earlier one?).\n",
            output.other_files.len(),
            output.out_dir.display()
        ));
    }
    let mut out = Output::stdout();
    out.put(text.as_bytes())?;
    out.finish()
}

/// The shard to run: `K/M` as given, or `auto/M` with `K` from the first of
/// [`SHARD_INDEX_VARS`] that `env` has; refused when neither is set, or `K` is not a whole number
/// below `M`.
pub fn resolve_shard(
    arg: Option<ShardArg>,
    env: impl Fn(&str) -> Option<String>,
) -> Result<Option<Shard>, Failure> {
    let count = match arg {
        None => return Ok(None),
        Some(ShardArg::Fixed(shard)) => return Ok(Some(shard)),
        Some(ShardArg::Auto { count }) => count,
    };
    let Some((var, value)) = SHARD_INDEX_VARS
        .iter()
        .find_map(|var| env(var).map(|v| (*var, v)))
    else {
        return Err(usage(format!(
            "--shard auto/{count} takes K from SLURM_ARRAY_TASK_ID (a Slurm job array) or JOB_COMPLETION_INDEX (a Kubernetes Indexed Job), and neither is set; give --shard K/{count}"
        )));
    };
    let index: u64 = value.trim().parse().map_err(|_| {
        usage(format!(
            "--shard auto/{count}: {var}={value:?} is not a whole number"
        ))
    })?;
    Shard::new(index, count).map(Some).map_err(|e| {
        usage(format!(
            "--shard auto/{count}: {var}={value}: {e} (a Slurm array for M shards is --array=0-{})",
            count - 1
        ))
    })
}

fn usage(message: String) -> Failure {
    Failure::Usage {
        message,
        command: "sweep",
    }
}

/// `1 point`, `3 points`.
pub(super) fn counted(n: usize, noun: &str) -> String {
    if n == 1 {
        format!("1 {noun}")
    } else {
        format!("{n} {noun}s")
    }
}

/// Four significant digits, fixed-point between 1e-3 and 1e5, otherwise scientific.
pub fn short_number(x: f64) -> String {
    let a = x.abs();
    if a == 0.0 || !a.is_finite() {
        format!("{}", if x == 0.0 { 0.0 } else { x })
    } else if (1e-3..1e5).contains(&a) {
        let decimals = (3 - a.log10().floor() as i32).max(0) as usize;
        format!("{x:.decimals$}")
    } else {
        format!("{x:.3e}")
    }
}

/// The end-of-sweep table: label, finite, steady_state_error, fill_distance,
/// normalized_run_time (empty where a value does not apply).
pub fn summary_table(points: &[SweepPoint], results: &[RunResult]) -> String {
    let header = [
        "index",
        "label",
        "finite",
        "steady_state_error",
        "fill_distance",
        "normalized_run_time",
    ];
    let mut rows: Vec<Vec<String>> = vec![header.iter().map(|h| (*h).to_owned()).collect()];
    for (p, r) in points.iter().zip(results) {
        let finite = r.metrics.finite();
        let opt = |x: Option<f64>| x.map(short_number).unwrap_or_default();
        rows.push(vec![
            p.index.to_string(),
            p.label.clone(),
            r.metrics.is_finite().to_string(),
            opt(finite.map(|m| m.steady_state_error)),
            opt(r.static_diagnostics.rkhs.as_ref().map(|d| d.fill_distance)),
            opt(timing(r).1),
        ]);
    }
    aligned_columns(&rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn auto_shards_read_slurm_then_kubernetes() {
        let auto = Some(ShardArg::Auto { count: 4 });
        let env = |pairs: &'static [(&'static str, &'static str)]| {
            move |var: &str| {
                pairs
                    .iter()
                    .find(|(k, _)| *k == var)
                    .map(|(_, v)| (*v).to_owned())
            }
        };
        let shard = |k| Some(Shard::new(k, 4).unwrap());
        assert_eq!(
            resolve_shard(auto, env(&[("SLURM_ARRAY_TASK_ID", "2")])),
            Ok(shard(2))
        );
        assert_eq!(
            resolve_shard(auto, env(&[("JOB_COMPLETION_INDEX", "3")])),
            Ok(shard(3))
        );
        let both = env(&[("JOB_COMPLETION_INDEX", "3"), ("SLURM_ARRAY_TASK_ID", "1")]);
        assert_eq!(resolve_shard(auto, both), Ok(shard(1)));
        let message = |r: Result<Option<Shard>, Failure>| match r {
            Err(Failure::Usage { message, .. }) => message,
            other => panic!("{other:?}"),
        };
        assert!(message(resolve_shard(auto, env(&[]))).contains("neither is set"));
        let too_big = message(resolve_shard(auto, env(&[("SLURM_ARRAY_TASK_ID", "4")])));
        assert!(
            too_big.contains("SLURM_ARRAY_TASK_ID=4: shard K must be from 0 to M − 1 = 3"),
            "{too_big}"
        );
        assert!(
            message(resolve_shard(auto, env(&[("SLURM_ARRAY_TASK_ID", "x")])))
                .contains("not a whole number")
        );
        assert_eq!(
            resolve_shard(None, env(&[("SLURM_ARRAY_TASK_ID", "2")])),
            Ok(None)
        );
    }

    #[test]
    fn short_numbers_keep_four_digits() {
        assert_eq!(short_number(0.012345), "0.01235");
        assert_eq!(short_number(2.5), "2.500");
        assert_eq!(short_number(12345.0), "12345");
        assert_eq!(short_number(2.5e-5), "2.500e-5");
        assert_eq!(short_number(0.0), "0");
        assert_eq!(short_number(-0.0), "0");
    }
}
