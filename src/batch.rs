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
//! * `summary.csv` — one row per point ([`crate::sim::sweep::summary`]), streamed at the end.
//!
//! How the progress is shown is the caller's business ([`SweepEvent`]; the CLI draws a bar).

use crate::input::read_document;
use crate::sim::limits;
use crate::sim::sweep::{SweepPoint, SweepSpec, write_summary_csv};
use crate::sim::{RunResult, ScenarioError, run};
use std::fmt;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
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

/// What a running sweep reports, from its worker threads (points start and finish in any order).
#[derive(Debug, Clone, Copy)]
pub enum SweepEvent<'a> {
    /// A worker takes up a point (its model is about to be built).
    Started {
        /// The point.
        point: &'a SweepPoint,
        /// Points in the sweep.
        points_total: usize,
        /// Steps `K` of all points.
        steps_total: u64,
    },
    /// A point finished.
    Finished(PointDone<'a>),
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

/// The number of threads the machine offers (1 if unknown), at most [`limits::JOBS`].
pub fn default_jobs() -> usize {
    std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(limits::JOBS.max_usize())
}

/// Reads a sweep file (`-`: standard input) and its base scenario, resolving a `base` path
/// relative to the sweep file (to the current directory for standard input); both are bounded by
/// [`limits::DOCUMENT_BYTES`]. Errors name the field (`axes[0].path: unknown scenario field …`);
/// the caller adds the file.
pub fn load_sweep_file(path: &Path) -> Result<SweepSpec, ScenarioError> {
    let text = read_document(path).map_err(|e| ScenarioError::new(".", e))?;
    let dir = match path.parent() {
        Some(dir) if !crate::input::is_stdio(path) => dir,
        _ => Path::new(""),
    };
    SweepSpec::from_json_with(&text, |base| read_document(&dir.join(base)))
}

/// Runs every point of `spec` on `jobs` threads (0 counts as 1); `on_event` is called from the
/// worker threads as points start and finish. Results are in point order.
pub fn run_sweep(
    spec: &SweepSpec,
    jobs: usize,
    on_event: impl Fn(&SweepEvent<'_>) + Sync,
) -> Result<Vec<RunResult>, BatchError> {
    let points = spec.points()?;
    run_points(&points, jobs, |event| {
        on_event(event);
        Ok(())
    })
}

/// Runs the sweep and writes `sweep.json`, one result file per point and `summary.csv` into
/// `out_dir` (created if missing; files of the same names are replaced, other files are left).
pub fn run_sweep_to_dir(
    spec: &SweepSpec,
    out_dir: &Path,
    jobs: usize,
    on_event: impl Fn(&SweepEvent<'_>) + Sync,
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
    let results = run_points(&points, jobs, |event| {
        if let SweepEvent::Finished(done) = event
            && let Some(file) = point_files.get(done.point.index)
        {
            write(file, done.result.to_json_pretty() + "\n")?;
        }
        on_event(event);
        Ok(())
    })?;
    let summary_file = out_dir.join("summary.csv");
    write_summary(&summary_file, &spec.axis_paths(), &points, &results)?;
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

/// Runs `points` on `jobs` threads; `on_event` may fail (e.g. writing a file), which stops the
/// sweep.
fn run_points(
    points: &[SweepPoint],
    jobs: usize,
    on_event: impl Fn(&SweepEvent<'_>) -> Result<(), BatchError> + Sync,
) -> Result<Vec<RunResult>, BatchError> {
    let steps_total = points.iter().map(|p| p.scenario.n_steps()).sum();
    let points_done = AtomicUsize::new(0);
    let steps_done = AtomicU64::new(0);
    let origin = Instant::now();
    map_points(points, jobs, |point| {
        on_event(&SweepEvent::Started {
            point,
            points_total: points.len(),
            steps_total,
        })?;
        let clock = || origin.elapsed().as_secs_f64();
        let result = run(point.scenario.clone(), &point.scenario_file, clock, |_| {})
            .map_err(|e| point.error(e))?;
        let n = point.scenario.n_steps();
        on_event(&SweepEvent::Finished(PointDone {
            point,
            result: &result,
            points_done: points_done.fetch_add(1, Ordering::SeqCst) + 1,
            points_total: points.len(),
            steps_done: steps_done.fetch_add(n, Ordering::SeqCst) + n,
            steps_total,
        }))?;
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
        .num_threads(jobs.clamp(1, limits::JOBS.max_usize()))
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

/// `summary.csv`, streamed row by row.
fn write_summary(
    path: &Path,
    axis_paths: &[&str],
    points: &[SweepPoint],
    results: &[RunResult],
) -> Result<(), BatchError> {
    let file = std::fs::File::create(path).map_err(|e| io_error(path, &e))?;
    let mut out = BufWriter::new(file);
    write_summary_csv(&mut out, axis_paths, points, results)
        .and_then(|()| out.flush())
        .map_err(|e| io_error(path, &e))
}

fn io_error(path: &Path, e: &std::io::Error) -> BatchError {
    BatchError::Io {
        path: path.to_owned(),
        message: e.to_string(),
    }
}
