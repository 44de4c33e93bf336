//! `rkhs-mrac sweep merge DIR… --out DIR`: the shards of a sweep joined (docs/cluster.md).

use super::output::Output;
use super::stats_table::stats_table;
use super::sweep::{counted, summary_table};
use super::{Failure, MergeArgs};
use crate::batch::merge::merge_shards;

/// Merges the shards in `a.dirs` into `a.out` and prints the table a single run prints.
pub(super) fn merge(a: &MergeArgs) -> Result<(), Failure> {
    let merged =
        merge_shards(&a.dirs, &a.out).map_err(|e| Failure::Invalid(format!("merge: {e}")))?;
    let diverged = merged
        .results
        .iter()
        .filter(|r| !r.metrics.is_finite())
        .count();
    let has_mc = (0..merged.spec.axes().len()).any(|i| merged.spec.is_monte_carlo(i));
    let mut text = if has_mc {
        stats_table(&merged.spec.stats(&merged.points, &merged.results))
    } else {
        summary_table(&merged.points, &merged.results)
    };
    text.push_str(&format!(
        "\nMerged {} of sweep {} ({} point(s), {diverged} diverged; {} point file(s) copied).\n",
        counted(merged.manifests.len(), "shard"),
        merged.spec.name(),
        merged.points.len(),
        merged.copied,
    ));
    text.push_str(&format!(
        "Results: {} (summary.csv, summary_stats.csv, sweep.json, one <index>_<label>.json per point)\n",
        merged.out_dir.display()
    ));
    let mut out = Output::stdout();
    out.put(text.as_bytes())?;
    out.finish()
}
