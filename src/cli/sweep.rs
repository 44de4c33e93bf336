//! `rkhs-mrac sweep`: every point of a sweep on a thread pool, the output directory, the progress
//! on stderr and the end-of-sweep table on stdout (SPEC §15; docs/sweeps.md).

use super::output::{Output, note};
use super::progress::{Progress, timing};
use super::{Failure, SweepArgs};
use crate::batch::{default_jobs, load_sweep_file, run_sweep_to_dir};
use crate::input::source_name;
use crate::sim::RunResult;
use crate::sim::sweep::SweepPoint;
use std::path::Path;

/// Runs the sweep of `a.sweep` and reports it.
pub(super) fn sweep(a: &SweepArgs) -> Result<(), Failure> {
    let name = source_name(&a.sweep);
    let spec = load_sweep_file(&a.sweep).map_err(|e| Failure::Invalid(format!("{name}: {e}")))?;
    let out_dir = a
        .out
        .clone()
        .unwrap_or_else(|| Path::new("sweep-results").join(spec.name()));
    let jobs = a
        .jobs
        .and_then(|j| usize::try_from(j).ok())
        .unwrap_or_else(default_jobs);
    note(&format!(
        "sweep {}: {} on {} -> {}",
        spec.name(),
        counted(spec.n_points(), "point"),
        counted(jobs, "thread"),
        out_dir.display()
    ));
    let progress = Progress::new();
    let result = run_sweep_to_dir(&spec, &out_dir, jobs, |event| progress.event(event));
    progress.finish();
    let output = result.map_err(|e| Failure::Invalid(format!("{name}: {e}")))?;
    let diverged = output
        .results
        .iter()
        .filter(|r| !r.metrics.is_finite())
        .count();
    let mut text = summary_table(&output.points, &output.results);
    text.push_str(&format!(
        "\n{} ({diverged} diverged) in {:.2} s wall time on {}.\n",
        counted(output.points.len(), "point"),
        output.wall_time_s,
        counted(jobs, "thread"),
    ));
    text.push_str(&format!(
        "Results: {} (one <index>_<label>.json per point, summary.csv, sweep.json)\n",
        output.out_dir.display()
    ));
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

/// `1 point`, `3 points`.
fn counted(n: usize, noun: &str) -> String {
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
    let widths: Vec<usize> = (0..header.len())
        .map(|c| {
            let width = |r: &Vec<String>| r.get(c).map_or(0, |cell| cell.chars().count());
            rows.iter().map(width).max().unwrap_or(0)
        })
        .collect();
    rows.iter()
        .map(|r| {
            let cells: Vec<String> = r
                .iter()
                .zip(&widths)
                .map(|(cell, w)| format!("{cell:<w$}"))
                .collect();
            cells.join("  ").trim_end().to_owned() + "\n"
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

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
