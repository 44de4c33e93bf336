//! Resuming a sweep into an existing output directory (docs/sweeps.md, "Resume"): which points
//! already have a complete result of the same sweep.
//!
//! A point is kept when (1) the directory's `sweep.json` has the same SHA-256 as this sweep's
//! (the sweep hash, [`super::shard`]) and (2) its result file is complete: it reads (bounded by
//! [`crate::sim::limits::DOCUMENT_BYTES`]) as a SPEC §13 result whose `scenario_file` and complete `scenario`
//! are this point's, and it is byte for byte what writing that result gives. Anything else — a
//! missing, truncated or hand-edited file, a result of another sweep — is run again.

use super::shard::{sha256_hex, sweep_file_text};
use crate::input::read_document;
use crate::sim::RunResult;
use crate::sim::sweep::{SweepPoint, SweepSpec};
use std::path::Path;

/// Whether `dir/sweep.json` is the sweep `spec` (same bytes, so the same hash).
pub fn same_sweep(spec: &SweepSpec, dir: &Path) -> bool {
    let expected = sha256_hex(sweep_file_text(spec).as_bytes());
    read_document(&dir.join("sweep.json")).is_ok_and(|t| sha256_hex(t.as_bytes()) == expected)
}

/// The result in `file` if it is a complete result of `point` (module documentation).
pub fn complete_result(point: &SweepPoint, file: &Path) -> Option<RunResult> {
    let text = read_document(file).ok()?;
    let result: RunResult = serde_json::from_str(&text).ok()?;
    let ours = result.scenario_file == point.scenario_file && result.scenario == point.scenario;
    (ours && result.to_json_pretty() + "\n" == text).then_some(result)
}
