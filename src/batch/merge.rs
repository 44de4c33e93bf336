//! `rkhs-mrac sweep merge DIR… --out DIR`: the shards of one sweep joined into the output of a
//! single run (docs/cluster.md).
//!
//! The shards may share one directory (a shared file system: every manifest is found there) or
//! sit in one directory each. The merge refuses, naming the files:
//! * a directory without a manifest, or given twice;
//! * a manifest whose sweep hash is not that of its directory's `sweep.json`, or not that of the
//!   first manifest (a shard of another sweep), or of another number of shards `M`;
//! * a shard given twice (two `shard-K-of-M.json` for the same `K`) or missing;
//! * a point whose result file is missing, unreadable or not the result of that point.
//!
//! It then writes `sweep.json`, the point files (copied when the output is not where they are),
//! and the `summary.csv` and `summary_stats.csv` a single run writes: the rows come from the
//! results read back, which are the exact `f64`s written, so `summary.csv` is byte-identical to
//! a single run's apart from the two wall-time columns.

use super::BatchError;
use super::files::{io_error, write_atomic, write_atomic_with};
use super::shard::{Manifest, Shard, parse_manifest_name, sha256_hex};
use crate::input::read_document;
use crate::sim::RunResult;
use crate::sim::limits;
use crate::sim::sweep::stats::stats_csv;
use crate::sim::sweep::{SweepPoint, SweepSpec, write_summary_csv};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// What a merge wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct MergeOutput {
    /// The output directory.
    pub out_dir: PathBuf,
    /// The merged sweep (from the shards' `sweep.json`).
    pub spec: SweepSpec,
    /// Its points, in order.
    pub points: Vec<SweepPoint>,
    /// `results[i]` belongs to `points[i]`.
    pub results: Vec<RunResult>,
    /// The manifests merged, by shard.
    pub manifests: Vec<PathBuf>,
    /// Point files copied into the output directory (0 when it holds them already).
    pub copied: usize,
    /// `summary.csv`.
    pub summary_file: PathBuf,
    /// `summary_stats.csv`.
    pub stats_file: PathBuf,
}

/// A manifest found, and where.
struct Found {
    manifest: Manifest,
    file: PathBuf,
    dir: PathBuf,
}

fn refuse(message: String) -> BatchError {
    BatchError::Merge(message)
}

/// Merges the shards found in `dirs` into `out_dir` (module documentation).
pub fn merge_shards(dirs: &[PathBuf], out_dir: &Path) -> Result<MergeOutput, BatchError> {
    if dirs.is_empty() {
        return Err(refuse("no shard directory given".to_owned()));
    }
    let mut sweep_text: Option<(String, PathBuf)> = None;
    let mut found: Vec<Found> = Vec::new();
    let mut seen_dirs: BTreeMap<PathBuf, &PathBuf> = BTreeMap::new();
    for dir in dirs {
        let canonical = std::fs::canonicalize(dir).map_err(|e| io_error(dir, &e))?;
        if let Some(first) = seen_dirs.insert(canonical, dir) {
            return Err(refuse(format!(
                "{} is given twice (also as {})",
                dir.display(),
                first.display()
            )));
        }
        let text = read_document(&dir.join("sweep.json")).map_err(refuse)?;
        let hash = sha256_hex(text.as_bytes());
        let manifests = manifests_in(dir)?;
        if manifests.is_empty() {
            return Err(refuse(format!(
                "{}: no shard manifest (shard-K-of-M.json); run `rkhs-mrac sweep SWEEP.json --shard K/M --out {}` first",
                dir.display(),
                dir.display()
            )));
        }
        for file in manifests {
            let manifest = read_manifest(&file)?;
            if manifest.sweep_sha256 != hash {
                return Err(refuse(format!(
                    "{}: records sweep sha256 {} but {} beside it has sha256 {hash} (a later run replaced it?)",
                    file.display(),
                    manifest.sweep_sha256,
                    dir.join("sweep.json").display()
                )));
            }
            found.push(Found {
                manifest,
                file,
                dir: dir.clone(),
            });
        }
        sweep_text.get_or_insert((text, dir.clone()));
    }
    let by_shard = check_shards(&found)?;
    let (text, first_dir) = sweep_text.ok_or_else(|| refuse("no sweep.json".to_owned()))?;
    let spec = SweepSpec::from_json(&text)
        .map_err(|e| refuse(format!("{}: {e}", first_dir.join("sweep.json").display())))?;
    let points = spec.points()?;
    let m = &by_shard[0].manifest;
    if points.len() as u64 != m.points_total {
        return Err(refuse(format!(
            "{}: lists {} points, but its sweep.json has {}",
            by_shard[0].file.display(),
            m.points_total,
            points.len()
        )));
    }
    write_merged(spec, &text, points, &by_shard, out_dir)
}

/// The manifests in `dir`, by name (`shard-K-of-M.json`), sorted.
fn manifests_in(dir: &Path) -> Result<Vec<PathBuf>, BatchError> {
    let entries = std::fs::read_dir(dir).map_err(|e| io_error(dir, &e))?;
    let mut files: Vec<PathBuf> = entries
        .filter_map(|e| e.ok())
        .filter(|e| parse_manifest_name(&e.file_name().to_string_lossy()).is_some())
        .map(|e| e.path())
        .collect();
    files.sort();
    limits::SWEEP_POINTS
        .check("shard manifests", files.len() as u64)
        .map_err(|e| refuse(format!("{}: {e}", dir.display())))?;
    Ok(files)
}

fn read_manifest(file: &Path) -> Result<Manifest, BatchError> {
    let text = read_document(file).map_err(refuse)?;
    let manifest =
        Manifest::from_json(&text).map_err(|e| refuse(format!("{}: {e}", file.display())))?;
    let name = file.file_name().map(|n| n.to_string_lossy().into_owned());
    if name.as_deref().and_then(parse_manifest_name) != Some((manifest.shard, manifest.shards)) {
        return Err(refuse(format!(
            "{}: describes shard {}, not the one its name says",
            file.display(),
            manifest.shard()
        )));
    }
    Ok(manifest)
}

/// One sweep, one `M`, every `K` once: the manifests in shard order.
fn check_shards(found: &[Found]) -> Result<Vec<&Found>, BatchError> {
    let first = found
        .first()
        .ok_or_else(|| refuse("no shard manifest".to_owned()))?;
    let mut by_k: BTreeMap<u64, &Found> = BTreeMap::new();
    for f in found {
        let (m, m0) = (&f.manifest, &first.manifest);
        if m.sweep_sha256 != m0.sweep_sha256 {
            return Err(refuse(format!(
                "{} is a shard of another sweep: {:?} with sha256 {}, but {} is of {:?} with sha256 {}",
                f.file.display(),
                m.sweep,
                m.sweep_sha256,
                first.file.display(),
                m0.sweep,
                m0.sweep_sha256
            )));
        }
        if m.shards != m0.shards {
            return Err(refuse(format!(
                "{} is shard {} but {} is shard {}: all shards must split the sweep the same way",
                f.file.display(),
                m.shard(),
                first.file.display(),
                m0.shard()
            )));
        }
        if let Some(other) = by_k.insert(m.shard, f) {
            return Err(refuse(format!(
                "shard {} is given twice: {} and {}",
                m.shard(),
                other.file.display(),
                f.file.display()
            )));
        }
    }
    let count = first.manifest.shards;
    let missing: Vec<String> = (0..count)
        .filter(|k| !by_k.contains_key(k))
        .take(20)
        .map(|k| Shard { index: k, count }.to_string())
        .collect();
    if !missing.is_empty() {
        let total = (0..count).filter(|k| !by_k.contains_key(k)).count();
        let first_points: Vec<String> = missing_points(first, &by_k);
        return Err(refuse(format!(
            "{total} of {count} shards missing: {}{} (points {} …); found {} in {}",
            missing.join(", "),
            if total > missing.len() { ", …" } else { "" },
            first_points.join(", "),
            by_k.len(),
            found
                .iter()
                .map(|f| f.dir.display().to_string())
                .collect::<std::collections::BTreeSet<_>>()
                .into_iter()
                .collect::<Vec<_>>()
                .join(", ")
        )));
    }
    Ok(by_k.into_values().collect())
}

/// The first few points of the missing shards.
fn missing_points(first: &Found, by_k: &BTreeMap<u64, &Found>) -> Vec<String> {
    let count = first.manifest.shards;
    (0..first.manifest.points_total)
        .filter(|i| !by_k.contains_key(&(i % count)))
        .take(5)
        .map(|i| i.to_string())
        .collect()
}

/// Reads every point's result from its shard and writes the output directory.
fn write_merged(
    spec: SweepSpec,
    sweep_text: &str,
    points: Vec<SweepPoint>,
    by_shard: &[&Found],
    out_dir: &Path,
) -> Result<MergeOutput, BatchError> {
    std::fs::create_dir_all(out_dir).map_err(|e| io_error(out_dir, &e))?;
    let out_canonical = std::fs::canonicalize(out_dir).map_err(|e| io_error(out_dir, &e))?;
    let n = points.len();
    let count = by_shard.len();
    let mut results = Vec::with_capacity(n);
    let mut copied = 0;
    for p in &points {
        let shard = by_shard[p.index % count];
        let name = format!("{}.json", p.file_stem(n));
        let file = shard.dir.join(&name);
        let text = read_document(&file).map_err(|e| {
            refuse(format!(
                "point {} ({}): {e} — {} lists it; run that shard again",
                p.index,
                p.label,
                shard.file.display()
            ))
        })?;
        let result: RunResult = serde_json::from_str(&text)
            .ok()
            .filter(|r: &RunResult| r.scenario_file == p.scenario_file && r.scenario == p.scenario)
            .ok_or_else(|| {
                refuse(format!(
                    "{}: not a complete result of point {} ({}) of this sweep; run shard {} again",
                    file.display(),
                    p.index,
                    p.label,
                    shard.manifest.shard()
                ))
            })?;
        if std::fs::canonicalize(&shard.dir).map_err(|e| io_error(&shard.dir, &e))? != out_canonical
        {
            write_atomic(&out_dir.join(&name), text.as_bytes())?;
            copied += 1;
        }
        results.push(result);
    }
    write_atomic(&out_dir.join("sweep.json"), sweep_text.as_bytes())?;
    let summary_file = out_dir.join("summary.csv");
    let axis_paths = spec.axis_paths();
    write_atomic_with(&summary_file, |out| {
        write_summary_csv(out, &axis_paths, &points, &results)
    })?;
    let stats_file = out_dir.join("summary_stats.csv");
    write_atomic(
        &stats_file,
        stats_csv(&spec.stats(&points, &results)).as_bytes(),
    )?;
    Ok(MergeOutput {
        out_dir: out_dir.to_owned(),
        manifests: by_shard.iter().map(|f| f.file.clone()).collect(),
        spec,
        points,
        results,
        copied,
        summary_file,
        stats_file,
    })
}
