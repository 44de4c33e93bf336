//! The end-of-sweep statistics table (`summary_stats.csv`'s headline rows) for a sweep with Monte
//! Carlo axes, where a row per point would be hundreds of lines.

use super::output::aligned_columns;
use super::sweep::short_number;
use crate::sim::sweep::stats::MetricStats;

/// The metrics the table shows (all of them are in `summary_stats.csv`).
pub const TABLE_METRICS: &[&str] = &[
    "steady_state_error_si",
    "max_error_si",
    "rms_position_error_user_m",
    "max_abs_roll_rad",
    "min_thrust_n",
    "max_thrust_n",
];

/// One line per group and table metric: n, fraction diverged, mean, std, q05, median, q95.
pub fn stats_table(stats: &[MetricStats]) -> String {
    let header = [
        "group", "metric", "n", "diverged", "mean", "std", "q05", "median", "q95",
    ];
    let mut rows: Vec<Vec<String>> = vec![header.iter().map(|h| (*h).to_owned()).collect()];
    for s in stats
        .iter()
        .filter(|s| TABLE_METRICS.contains(&s.metric.as_str()))
    {
        rows.push(vec![
            s.group.clone(),
            s.metric.clone(),
            format!("{}/{}", s.n_values, s.n_points),
            format!("{:.1} %", 100.0 * s.fraction_diverged),
            short_number(s.mean),
            s.std.map(short_number).unwrap_or_default(),
            short_number(s.quantiles[0]),
            short_number(s.quantiles[2]),
            short_number(s.quantiles[4]),
        ]);
    }
    aligned_columns(&rows)
}
