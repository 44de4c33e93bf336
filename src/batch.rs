//! Batch runner for sweeps (SPEC §15): sweep files are read from disk ([`load_sweep_file`]), the
//! points of a [`SweepSpec`] run in parallel on a rayon thread pool (one after another on WASI,
//! which has no threads), and the results are written to an output directory.
//!
//! Every point runs through [`crate::sim::run`] on its own scenario, so a point's metrics do not
//! depend on the number of threads — only `wall_time_s` and `normalized_run_time` do (and they
//! grow when the threads share cores). Results come back in point order.
//!
//! Output directory layout ([`run_sweep_to_dir`]):
//! * `sweep.json` — the sweep, self-contained (base scenario inline), written first;
//! * `<index>_<label>.json` — one SPEC §13 result per point, written as each point finishes;
//! * `summary.csv` — one row per point ([`crate::sim::sweep::summary`]), written at the end.

use crate::sim::sweep::{SweepPoint, SweepSpec, summary_csv};
use crate::sim::{Metrics, RunResult, ScenarioError, run};
use std::fmt;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::time::Instant;

/// Why a batch sweep stopped.
#[derive(Debug, Clone, PartialEq)]
pub enum BatchError {
    /// A point could not be set up; the error names the scenario field and the point.
    Sweep(ScenarioError),
    /// A file or directory could not be written.
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The operating system's message.
        message: String,
    },
    /// The thread pool could not be built.
    ThreadPool(String),
}

impl fmt::Display for BatchError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Sweep(e) => write!(f, "{e}"),
            Self::Io { path, message } => write!(f, "cannot write {}: {message}", path.display()),
            Self::ThreadPool(m) => write!(f, "cannot start the worker threads: {m}"),
        }
    }
}

impl std::error::Error for BatchError {}

impl From<ScenarioError> for BatchError {
    fn from(e: ScenarioError) -> Self {
        Self::Sweep(e)
    }
}

/// What the progress callback sees when a point finishes (points finish in any order).
#[derive(Debug, Clone, Copy)]
pub struct PointDone<'a> {
    /// The point.
    pub point: &'a SweepPoint,
    /// Its result.
    pub result: &'a RunResult,
    /// Points finished so far, this one included.
    pub points_done: usize,
    /// Points in the sweep.
    pub points_total: usize,
    /// Steps `K` of the finished points (a diverged point counts in full).
    pub steps_done: u64,
    /// Steps `K` of all points.
    pub steps_total: u64,
}

/// The files a sweep wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepOutput {
    /// The output directory.
    pub out_dir: PathBuf,
    /// The points, in order.
    pub points: Vec<SweepPoint>,
    /// `results[i]` belongs to `points[i]`.
    pub results: Vec<RunResult>,
    /// `point_files[i]` holds `results[i]`.
    pub point_files: Vec<PathBuf>,
    /// `summary.csv`.
    pub summary_file: PathBuf,
    /// `sweep.json`.
    pub spec_file: PathBuf,
    /// Files in the directory that this run did not write (left from an earlier run).
    pub other_files: Vec<PathBuf>,
    /// Wall-clock time of the whole sweep (s), set-up and writing included.
    pub wall_time_s: f64,
}

/// The number of threads the machine offers (1 if unknown).
pub fn default_jobs() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// Reads a sweep file and its base scenario, resolving a `base` path relative to the sweep file.
/// Errors name the field (`axes[0].path: unknown scenario field …`); the caller adds the file.
pub fn load_sweep_file(path: &Path) -> Result<SweepSpec, ScenarioError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| ScenarioError::new(".", format!("cannot read {}: {e}", path.display())))?;
    let dir = path.parent().unwrap_or(Path::new(""));
    SweepSpec::from_json_with(&text, |base| {
        let file = dir.join(base);
        std::fs::read_to_string(&file).map_err(|e| format!("cannot read {}: {e}", file.display()))
    })
}

/// Runs every point of `spec` on `jobs` threads (0 counts as 1); `on_point` is called from the
/// worker threads as each point finishes. Results are in point order.
pub fn run_sweep(
    spec: &SweepSpec,
    jobs: usize,
    on_point: impl Fn(&PointDone<'_>) + Sync,
) -> Result<Vec<RunResult>, BatchError> {
    let points = spec.points()?;
    run_points(&points, jobs, |done| {
        on_point(done);
        Ok(())
    })
}

/// Runs the sweep and writes `sweep.json`, one result file per point and `summary.csv` into
/// `out_dir` (created if missing; files of the same names are replaced, other files are left).
pub fn run_sweep_to_dir(
    spec: &SweepSpec,
    out_dir: &Path,
    jobs: usize,
    on_point: impl Fn(&PointDone<'_>) + Sync,
) -> Result<SweepOutput, BatchError> {
    let start = Instant::now();
    let points = spec.points()?;
    std::fs::create_dir_all(out_dir).map_err(|e| io_error(out_dir, &e))?;
    let spec_file = out_dir.join("sweep.json");
    write(&spec_file, spec.to_json_pretty() + "\n")?;
    let point_files: Vec<PathBuf> = points
        .iter()
        .map(|p| out_dir.join(format!("{}.json", p.file_stem(points.len()))))
        .collect();
    let results = run_points(&points, jobs, |done| {
        if let Some(file) = point_files.get(done.point.index) {
            write(file, done.result.to_json_pretty() + "\n")?;
        }
        on_point(done);
        Ok(())
    })?;
    let summary_file = out_dir.join("summary.csv");
    write(
        &summary_file,
        summary_csv(&spec.axis_paths(), &points, &results),
    )?;
    let ours: Vec<&PathBuf> = point_files
        .iter()
        .chain([&spec_file, &summary_file])
        .collect();
    let other_files = std::fs::read_dir(out_dir)
        .map(|entries| {
            let mut others: Vec<PathBuf> = entries
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| !ours.contains(&p))
                .collect();
            others.sort();
            others
        })
        .unwrap_or_default();
    Ok(SweepOutput {
        out_dir: out_dir.to_owned(),
        points,
        results,
        point_files,
        summary_file,
        spec_file,
        other_files,
        wall_time_s: start.elapsed().as_secs_f64(),
    })
}

/// Runs `points` on `jobs` threads; `on_point` may fail (e.g. writing a file), which stops the
/// sweep.
fn run_points(
    points: &[SweepPoint],
    jobs: usize,
    on_point: impl Fn(&PointDone<'_>) -> Result<(), BatchError> + Sync,
) -> Result<Vec<RunResult>, BatchError> {
    let steps_total = points.iter().map(|p| p.scenario.n_steps()).sum();
    let points_done = AtomicUsize::new(0);
    let steps_done = AtomicU64::new(0);
    let origin = Instant::now();
    map_points(points, jobs, |point| {
        let clock = || origin.elapsed().as_secs_f64();
        let result = run(point.scenario.clone(), &point.scenario_file, clock, |_| {})
            .map_err(|e| point.error(e))?;
        let n = point.scenario.n_steps();
        on_point(&PointDone {
            point,
            result: &result,
            points_done: points_done.fetch_add(1, Ordering::SeqCst) + 1,
            points_total: points.len(),
            steps_done: steps_done.fetch_add(n, Ordering::SeqCst) + n,
            steps_total,
        })?;
        Ok(result)
    })
}

/// `run_point` of every point on a rayon pool of `jobs` threads (0 counts as 1), in point order.
#[cfg(not(target_arch = "wasm32"))]
fn map_points(
    points: &[SweepPoint],
    jobs: usize,
    run_point: impl Fn(&SweepPoint) -> Result<RunResult, BatchError> + Send + Sync,
) -> Result<Vec<RunResult>, BatchError> {
    use rayon::prelude::*;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .thread_name(|i| format!("sweep-{i}"))
        .build()
        .map_err(|e| BatchError::ThreadPool(e.to_string()))?;
    pool.install(|| points.par_iter().map(run_point).collect())
}

/// `run_point` of every point, one after another: WASI (the only wasm32 build of this module) has
/// no threads to spawn, so `jobs` is ignored there.
#[cfg(target_arch = "wasm32")]
fn map_points(
    points: &[SweepPoint],
    _jobs: usize,
    run_point: impl Fn(&SweepPoint) -> Result<RunResult, BatchError>,
) -> Result<Vec<RunResult>, BatchError> {
    points.iter().map(run_point).collect()
}

fn write(path: &Path, contents: String) -> Result<(), BatchError> {
    std::fs::write(path, contents).map_err(|e| io_error(path, &e))
}

fn io_error(path: &Path, e: &std::io::Error) -> BatchError {
    BatchError::Io {
        path: path.to_owned(),
        message: e.to_string(),
    }
}

/// Progress on stderr: on a terminal one redrawn line with a bar, points done/total, elapsed time
/// and an estimate of the time left (from the steps done, so points with many centres — slower
/// to set up and to step — make it optimistic), plus a line for each diverged point; otherwise
/// one plain line per finished point, `[3/36] n_per_axis=4,kind=sine: finite, sse=0.01234 (0.21 s)`.
#[derive(Debug)]
pub struct StderrProgress {
    start: Instant,
    terminal: bool,
    // Serialises the writes of the worker threads.
    lock: Mutex<()>,
}

impl Default for StderrProgress {
    fn default() -> Self {
        Self::new()
    }
}

impl StderrProgress {
    /// Starts the clock; draws a bar only when stderr is a terminal.
    pub fn new() -> Self {
        Self {
            start: Instant::now(),
            terminal: std::io::stderr().is_terminal(),
            lock: Mutex::new(()),
        }
    }

    /// Reports a finished point.
    pub fn report(&self, done: &PointDone<'_>) {
        let _guard = self.lock.lock();
        let elapsed_s = self.start.elapsed().as_secs_f64();
        let line = if self.terminal {
            // A diverged point keeps a line of its own above the bar.
            let diverged = if done.result.metrics.is_finite() {
                String::new()
            } else {
                format!("\r{}\x1b[K\n", plain_line(done))
            };
            format!("{diverged}\r{}\x1b[K", bar_line(done, elapsed_s))
        } else {
            format!("{}\n", plain_line(done))
        };
        let mut err = std::io::stderr().lock();
        // Progress output is best effort: a closed stderr must not stop the sweep.
        let _ = err.write_all(line.as_bytes());
        let _ = err.flush();
    }

    /// Ends the redrawn line (call once after the sweep).
    pub fn finish(&self) {
        if self.terminal {
            eprintln!();
        }
    }
}

/// `[=====>     ]  12/36  0:12 elapsed  ETA 0:30  label`.
fn bar_line(done: &PointDone<'_>, elapsed_s: f64) -> String {
    const WIDTH: usize = 24;
    let fraction = if done.steps_total == 0 {
        1.0
    } else {
        done.steps_done as f64 / done.steps_total as f64
    };
    let filled = ((fraction * WIDTH as f64).round() as usize).min(WIDTH);
    let bar = format!("{}{}", "=".repeat(filled), " ".repeat(WIDTH - filled));
    let eta = if fraction > 0.0 {
        clock_text(elapsed_s * (1.0 - fraction) / fraction)
    } else {
        "?".to_owned()
    };
    let label: String = done.point.label.chars().take(40).collect();
    format!(
        "[{bar}] {}/{}  {} elapsed  ETA {eta}  {label}",
        done.points_done,
        done.points_total,
        clock_text(elapsed_s)
    )
}

/// `[3/36] label: finite, sse=0.01234 (0.21 s)` or `…: diverged at t = 1.234 s (0.05 s)`.
fn plain_line(done: &PointDone<'_>) -> String {
    let outcome = match &done.result.metrics {
        Metrics::Finite(m) => format!("finite, sse={}", short_number(m.steady_state_error)),
        Metrics::Diverged(m) => format!("diverged at t = {:.3} s", m.nonfinite_at_s),
    };
    let (wall, _) = timing(done.result);
    let wall = wall.map_or(String::new(), |w| format!(" ({w:.2} s)"));
    format!(
        "[{}/{}] {}: {outcome}{wall}",
        done.points_done, done.points_total, done.point.label
    )
}

/// `(wall_time_s, normalized_run_time)` of a result.
fn timing(result: &RunResult) -> (Option<f64>, Option<f64>) {
    match &result.metrics {
        Metrics::Finite(m) => (m.wall_time_s, m.normalized_run_time),
        Metrics::Diverged(m) => (m.wall_time_s, m.normalized_run_time),
    }
}

/// `m:ss` (or `h:mm:ss`).
fn clock_text(seconds: f64) -> String {
    let s = seconds.max(0.0).round() as u64;
    if s >= 3600 {
        format!("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
    } else {
        format!("{}:{:02}", s / 60, s % 60)
    }
}

/// Four significant digits, fixed-point between 1e-3 and 1e5, otherwise scientific.
pub fn short_number(x: f64) -> String {
    let a = x.abs();
    if a == 0.0 || !a.is_finite() {
        format!("{x}")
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
    }

    #[test]
    fn clock_text_formats_minutes_and_hours() {
        assert_eq!(clock_text(75.4), "1:15");
        assert_eq!(clock_text(3725.0), "1:02:05");
    }
}
