//! Batch runner for sweeps (SPEC §15): sweep files are read from disk ([`load_sweep_file`]), the
//! points of a [`SweepSpec`] run in parallel on a rayon thread pool (one after another on WASI,
//! which has no threads), and the results are written to an output directory.
//!
//! Every point runs through [`crate::sim::run`] on its own scenario, so a point's metrics do not
//! depend on the number of threads — only `wall_time_s` and `normalized_run_time` do (and they
//! grow when the threads share cores). Results come back in point order.
//!
//! Output directory layout ([`run_sweep_to_dir`], [`run_sweep_into`]):
//! * `sweep.json` — the sweep, self-contained (base scenario inline), written first;
//! * `<index>_<label>.json` — one SPEC §13 result per point, written as each point finishes;
//! * `summary.csv` — one row per point ([`crate::sim::sweep::summary`]), written at the end, and
//!   `summary_stats.csv` ([`crate::sim::sweep::stats`]);
//! * a shard ([`shard`]) writes `summary-shard-K-of-M.csv` (its rows) instead of the two, and its
//!   manifest `shard-K-of-M.json`; [`merge`] joins shards into the files of a single run.
//!
//! Every file is written atomically ([`files::write_atomic`]). A run into a directory that holds
//! results of the same sweep keeps the complete ones ([`resume`]) unless told to rerun all.
//!
//! How the progress is shown is the caller's business ([`SweepEvent`]; the CLI draws a bar).

pub mod files;
pub mod merge;
pub mod resume;
pub mod shard;

use crate::input::read_document;
use crate::sim::limits;
use crate::sim::sweep::stats::stats_csv;
use crate::sim::sweep::{SweepPoint, SweepSpec, write_summary_csv};
use crate::sim::{RunResult, ScenarioError, run};
use files::{io_error, is_temp_name, write_atomic, write_atomic_with};
use shard::{Manifest, Shard, parse_manifest_name, sweep_file_text};
use std::fmt;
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
    /// Shards cannot be merged (another sweep, a missing or duplicated shard, a missing point).
    Merge(String),
}

impl fmt::Display for BatchError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Sweep(e) => write!(f, "{e}"),
            Self::Io { path, message } => write!(f, "cannot write {}: {message}", path.display()),
            Self::ThreadPool(m) => write!(f, "cannot start the worker threads: {m}"),
            Self::Merge(m) => write!(f, "{m}"),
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

/// How [`run_sweep_into`] treats the output directory.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct DirOptions {
    /// Run only this shard's points, and write its manifest instead of the summaries.
    pub shard: Option<Shard>,
    /// Run every point again, even those with a complete result of the same sweep.
    pub force: bool,
}

/// The files a sweep wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepOutput {
    /// The output directory.
    pub out_dir: PathBuf,
    /// The points run or kept (a shard's only), in order.
    pub points: Vec<SweepPoint>,
    /// Indices of the points whose complete result was kept from an earlier run (not run again).
    pub resumed: Vec<usize>,
    /// The shard's manifest, for a shard run.
    pub manifest_file: Option<PathBuf>,
    /// `summary_stats.csv` (not for a shard).
    pub stats_file: Option<PathBuf>,
    /// `results[i]` belongs to `points[i]`.
    pub results: Vec<RunResult>,
    /// `point_files[i]` holds `results[i]`.
    pub point_files: Vec<PathBuf>,
    /// `summary.csv` (`summary-shard-K-of-M.csv` for a shard).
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

/// Runs the sweep and writes `sweep.json`, one result file per point, `summary.csv` and
/// `summary_stats.csv` into `out_dir` (created if missing; files of the same names are replaced,
/// other files are left; complete results of the same sweep are kept: [`run_sweep_into`]).
pub fn run_sweep_to_dir(
    spec: &SweepSpec,
    out_dir: &Path,
    jobs: usize,
    on_event: impl Fn(&SweepEvent<'_>) + Sync,
) -> Result<SweepOutput, BatchError> {
    run_sweep_into(spec, out_dir, jobs, DirOptions::default(), on_event)
}

/// [`run_sweep_to_dir`] with a shard and `--force` (see [`DirOptions`] and the module
/// documentation). The points of the shard whose result file is complete and of the same sweep
/// are kept, not run ([`resume`]), unless `options.force`.
pub fn run_sweep_into(
    spec: &SweepSpec,
    out_dir: &Path,
    jobs: usize,
    options: DirOptions,
    on_event: impl Fn(&SweepEvent<'_>) + Sync,
) -> Result<SweepOutput, BatchError> {
    let start = Instant::now();
    let mut points = spec.points()?;
    if let Some(shard) = options.shard {
        points.retain(|p| shard.has(p.index));
    }
    std::fs::create_dir_all(out_dir).map_err(|e| io_error(out_dir, &e))?;
    // Before sweep.json is replaced: is what is there this sweep?
    let resumable = !options.force && resume::same_sweep(spec, out_dir);
    let spec_file = out_dir.join("sweep.json");
    write_atomic(&spec_file, sweep_file_text(spec).as_bytes())?;
    let n = spec.n_points();
    let point_files: Vec<PathBuf> = points
        .iter()
        .map(|p| out_dir.join(format!("{}.json", p.file_stem(n))))
        .collect();
    let kept: Vec<Option<RunResult>> = points
        .iter()
        .zip(&point_files)
        .map(|(p, f)| resumable.then(|| resume::complete_result(p, f)).flatten())
        .collect();
    let to_run: Vec<SweepPoint> = points
        .iter()
        .zip(&kept)
        .filter(|(_, k)| k.is_none())
        .map(|(p, _)| p.clone())
        .collect();
    let mut ran = run_points(&to_run, jobs, |event| {
        if let SweepEvent::Finished(done) = event
            && let Ok(at) = points.binary_search_by_key(&done.point.index, |p| p.index)
        {
            let text = done.result.to_json_pretty() + "\n";
            write_atomic(&point_files[at], text.as_bytes())?;
        }
        on_event(event);
        Ok(())
    })?
    .into_iter();
    let resumed: Vec<usize> = points
        .iter()
        .zip(&kept)
        .filter(|(_, k)| k.is_some())
        .map(|(p, _)| p.index)
        .collect();
    let results: Vec<RunResult> = kept
        .into_iter()
        .map(|k| k.or_else(|| ran.next()))
        .collect::<Option<_>>()
        .ok_or_else(|| BatchError::Merge("a point's result went missing".to_owned()))?;
    let axis_paths = spec.axis_paths();
    let summary = |path: &Path| {
        write_atomic_with(path, |out| {
            write_summary_csv(out, &axis_paths, &points, &results)
        })
    };
    let (summary_file, stats_file, manifest_file) = match options.shard {
        Some(shard) => {
            let summary_file = out_dir.join(format!("summary-{}", shard.manifest_name()));
            let summary_file = summary_file.with_extension("csv");
            summary(&summary_file)?;
            let manifest = out_dir.join(shard.manifest_name());
            let text = Manifest::new(spec, shard).to_json_pretty();
            write_atomic(&manifest, text.as_bytes())?;
            (summary_file, None, Some(manifest))
        }
        None => {
            let summary_file = out_dir.join("summary.csv");
            summary(&summary_file)?;
            let stats_file = out_dir.join("summary_stats.csv");
            let stats = stats_csv(&spec.stats(&points, &results));
            write_atomic(&stats_file, stats.as_bytes())?;
            (summary_file, Some(stats_file), None)
        }
    };
    Ok(SweepOutput {
        out_dir: out_dir.to_owned(),
        other_files: other_files(out_dir, spec),
        points,
        resumed,
        manifest_file,
        stats_file,
        results,
        point_files,
        summary_file,
        spec_file,
        wall_time_s: start.elapsed().as_secs_f64(),
    })
}

/// Files in `dir` that no run of this sweep writes (left from an earlier, other run): not the
/// point files of any of its points, `sweep.json`, the summaries, shard manifests and summaries,
/// nor temporary files.
fn other_files(dir: &Path, spec: &SweepSpec) -> Vec<PathBuf> {
    let n = spec.n_points();
    // As in `SweepPoint::file_stem`: the index zero-padded to the width of the last one.
    let index_width = n.saturating_sub(1).max(1).to_string().len();
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let is_ours = |name: &str| {
        ["sweep.json", "summary.csv", "summary_stats.csv"].contains(&name)
            || is_temp_name(name)
            || parse_manifest_name(name).is_some()
            || name
                .strip_prefix("summary-")
                .and_then(|r| r.strip_suffix(".csv"))
                .is_some_and(|r| parse_manifest_name(&format!("{r}.json")).is_some())
            || point_index(name).is_some_and(|(i, width)| i < n && width == index_width)
    };
    let mut others: Vec<PathBuf> = entries
        .filter_map(|e| e.ok())
        .filter(|e| !is_ours(&e.file_name().to_string_lossy()))
        .map(|e| e.path())
        .collect();
    others.sort();
    others
}

/// The index of a point file name `<index>_<label>.json`, and the width it is written in.
fn point_index(name: &str) -> Option<(usize, usize)> {
    let digits = name.strip_suffix(".json")?.split_once('_')?.0;
    Some((digits.parse().ok()?, digits.len()))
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
