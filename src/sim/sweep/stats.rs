//! `summary_stats.csv`: statistics of each metric over the points of a sweep (docs/sweeps.md,
//! "Statistics").
//!
//! Computed from the summary's cells ([`super::SummaryRow::cells`]), so a merged sweep and a
//! single run give the same file. The choices, where the issue is silent:
//!
//! * **Groups.** A sweep with Monte Carlo axes gets one group per combination of its grid axes
//!   (the draws are the sample; `group` is the grid axes' `key=value` label, `all` without grid
//!   axes). A sweep without Monte Carlo axes is one group, `all`.
//! * **Metrics.** Every numeric metric and static column of the summary except the wall-time
//!   columns (`wall_time_s`, `normalized_run_time_1`: they depend on the machine, and the file
//!   should not), and only where at least one point has a value. Values are the points' non-empty
//!   cells: a diverged point has no `steady_state_error`, so its statistics are over the finite
//!   points, and `fraction_diverged` says how many were left out.
//! * **Estimators.** `mean`; `std` the sample standard deviation (divisor `n − 1`, empty for
//!   `n < 2`); quantiles `q05`, `q25`, `median`, `q75`, `q95` by linear interpolation between
//!   order statistics at rank `(n − 1)·p` (Hyndman & Fan type 7, the default of numpy, pandas
//!   and R), `min`, `max`.
//! * `fraction_diverged`: points of the group with `finite = false` over the group's points.

use super::summary::{METRIC_COLUMNS, STATIC_COLUMNS, SummaryColumn, SummaryRow, summary_header};
use super::{SweepPoint, SweepSpec, value_text};
use crate::RunResult;
use crate::csv_text::{Number, quoted};
use std::collections::BTreeMap;

impl SweepSpec {
    /// The statistics group of a point: its grid axes' `key=value` label in a sweep with Monte
    /// Carlo axes, `all` otherwise (module documentation).
    pub fn stats_group(&self, point: &SweepPoint) -> String {
        if !self.monte_carlo.iter().any(|&m| m) {
            return "all".to_owned();
        }
        let parts: Vec<String> = self
            .label_keys
            .iter()
            .zip(&point.values)
            .zip(&self.monte_carlo)
            .filter(|(_, mc)| !**mc)
            .map(|((key, (_, v)), _)| format!("{key}={}", value_text(v)))
            .collect();
        if parts.is_empty() {
            "all".to_owned()
        } else {
            parts.join(",")
        }
    }

    /// The statistics of the finished points (`results[i]` belongs to `points[i]`).
    pub fn stats(&self, points: &[SweepPoint], results: &[RunResult]) -> Vec<MetricStats> {
        let header = summary_header(&self.axis_paths());
        let rows: Vec<Vec<String>> = points
            .iter()
            .zip(results)
            .map(|(point, result)| SummaryRow { point, result }.cells())
            .collect();
        let groups: BTreeMap<String, String> = points
            .iter()
            .map(|p| (p.index.to_string(), self.stats_group(p)))
            .collect();
        stats_from_rows(&header, &rows, |row| {
            row.first()
                .and_then(|i| groups.get(i))
                .cloned()
                .unwrap_or_default()
        })
    }
}

/// The columns of `summary_stats.csv`.
pub const STATS_HEADER: &[&str] = &[
    "group",
    "metric",
    "n_points",
    "n_values",
    "fraction_diverged",
    "mean",
    "std",
    "min",
    "q05",
    "q25",
    "median",
    "q75",
    "q95",
    "max",
];

/// Columns left out of the statistics: they measure the machine, not the controller.
const TIMING_COLUMNS: &[&str] = &["wall_time_s", "normalized_run_time"];

/// The statistics of one metric over one group of points.
#[derive(Debug, Clone, PartialEq)]
pub struct MetricStats {
    /// The group's label (`all`, or the grid axes' `key=value` label).
    pub group: String,
    /// The summary column (e.g. `steady_state_error_si`).
    pub metric: String,
    /// Points in the group.
    pub n_points: usize,
    /// Points with a value of this metric.
    pub n_values: usize,
    /// Points of the group with `finite = false`, over `n_points`.
    pub fraction_diverged: f64,
    /// Mean of the values.
    pub mean: f64,
    /// Sample standard deviation (`None` for fewer than two values).
    pub std: Option<f64>,
    /// Smallest value.
    pub min: f64,
    /// 5 %, 25 %, 50 %, 75 %, 95 % quantiles (type 7).
    pub quantiles: [f64; 5],
    /// Largest value.
    pub max: f64,
}

/// The quantile levels of [`MetricStats::quantiles`].
pub const QUANTILES: [f64; 5] = [0.05, 0.25, 0.5, 0.75, 0.95];

/// Statistics from the summary's `header` and `rows` (cells unquoted); `group_of(row)` names the
/// group of a row (see the module documentation). Groups in order of first appearance, metrics in
/// column order.
pub fn stats_from_rows(
    header: &[String],
    rows: &[Vec<String>],
    group_of: impl Fn(&[String]) -> String,
) -> Vec<MetricStats> {
    let finite_col = header.iter().position(|h| h == "finite");
    let mut groups: Vec<(String, Vec<&Vec<String>>)> = Vec::new();
    let mut where_is: BTreeMap<String, usize> = BTreeMap::new();
    for row in rows {
        let g = group_of(row);
        let i = *where_is.entry(g.clone()).or_insert_with(|| {
            groups.push((g, Vec::new()));
            groups.len() - 1
        });
        groups[i].1.push(row);
    }
    let metric_cols: Vec<(usize, &String)> = header
        .iter()
        .enumerate()
        .filter(|(_, h)| is_stats_column(h))
        .collect();
    let mut out = Vec::new();
    for (group, members) in &groups {
        let diverged = members
            .iter()
            .filter(|r| {
                finite_col
                    .and_then(|c| r.get(c))
                    .is_some_and(|v| v == "false")
            })
            .count();
        let fraction_diverged = diverged as f64 / members.len().max(1) as f64;
        for &(c, name) in &metric_cols {
            let values: Vec<f64> = members
                .iter()
                .filter_map(|r| r.get(c))
                .filter_map(|v| v.parse::<f64>().ok())
                .filter(|x| x.is_finite())
                .collect();
            if let Some(s) = describe(&values) {
                out.push(MetricStats {
                    group: group.clone(),
                    metric: name.clone(),
                    n_points: members.len(),
                    n_values: values.len(),
                    fraction_diverged,
                    mean: s.0,
                    std: s.1,
                    min: s.2,
                    quantiles: s.3,
                    max: s.4,
                });
            }
        }
    }
    out
}

/// Whether a summary column takes part: a numeric metric or static column, not a timing one.
fn is_stats_column(name: &str) -> bool {
    let numeric = |c: &&SummaryColumn| !c.unit.is_empty() && c.name() == name;
    let timing = TIMING_COLUMNS.iter().any(|t| {
        name.strip_prefix(t)
            .is_some_and(|rest| rest.is_empty() || rest == "_1")
    });
    !timing
        && METRIC_COLUMNS
            .iter()
            .chain(STATIC_COLUMNS)
            .any(|c| numeric(&c))
}

type Description = (f64, Option<f64>, f64, [f64; 5], f64);

/// Mean, sample std, min, the [`QUANTILES`], max; `None` for no values.
fn describe(values: &[f64]) -> Option<Description> {
    if values.is_empty() {
        return None;
    }
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let std = (values.len() > 1).then(|| {
        let ss: f64 = values.iter().map(|x| (x - mean) * (x - mean)).sum();
        (ss / (n - 1.0)).sqrt()
    });
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let q = QUANTILES.map(|p| quantile_sorted(&sorted, p));
    Some((mean, std, sorted[0], q, sorted[sorted.len() - 1]))
}

/// Type-7 quantile of sorted values: linear between order statistics at rank `(n − 1)·p`.
pub fn quantile_sorted(sorted: &[f64], p: f64) -> f64 {
    let Some(&last) = sorted.last() else {
        return f64::NAN;
    };
    let h = (sorted.len() - 1) as f64 * p.clamp(0.0, 1.0);
    let lo = h.floor() as usize;
    match sorted.get(lo + 1) {
        Some(&above) => sorted[lo] + (h - lo as f64) * (above - sorted[lo]),
        None => last,
    }
}

/// The whole `summary_stats.csv` (header and one line per [`MetricStats`]).
pub fn stats_csv(stats: &[MetricStats]) -> String {
    let mut text = STATS_HEADER.join(",");
    text.push('\n');
    for s in stats {
        let num = |x: f64| Number(x).to_string();
        let mut cells = vec![
            quoted(&s.group).into_owned(),
            s.metric.clone(),
            s.n_points.to_string(),
            s.n_values.to_string(),
            num(s.fraction_diverged),
            num(s.mean),
            s.std.map(num).unwrap_or_default(),
            num(s.min),
        ];
        cells.extend(s.quantiles.iter().map(|&x| num(x)));
        cells.push(num(s.max));
        text.push_str(&cells.join(","));
        text.push('\n');
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn type_7_quantiles() {
        let v = [1.0, 2.0, 3.0, 4.0];
        assert_eq!(quantile_sorted(&v, 0.5), 2.5);
        assert_eq!(quantile_sorted(&v, 0.25), 1.75);
        assert_eq!(quantile_sorted(&v, 1.0), 4.0);
        assert_eq!(quantile_sorted(&v, 0.0), 1.0);
        assert_eq!(quantile_sorted(&[7.0], 0.95), 7.0);
    }

    #[test]
    fn timing_and_text_columns_stay_out() {
        assert!(is_stats_column("steady_state_error_si"));
        assert!(is_stats_column("fill_distance_mps"));
        assert!(!is_stats_column("wall_time_s"));
        assert!(!is_stats_column("normalized_run_time_1"));
        assert!(!is_stats_column("finite"));
        assert!(!is_stats_column("nonfinite_reason"));
        assert!(!is_stats_column("label"));
    }

    #[test]
    fn diverged_points_are_counted_not_averaged() {
        let header: Vec<String> = ["index", "finite", "steady_state_error_si"]
            .map(String::from)
            .to_vec();
        let row = |i: &str, f: &str, e: &str| vec![i.to_owned(), f.to_owned(), e.to_owned()];
        let rows = [
            row("0", "true", "1"),
            row("1", "false", ""),
            row("2", "true", "3"),
        ];
        let s = stats_from_rows(&header, &rows, |_| "all".to_owned());
        assert_eq!(s.len(), 1);
        assert_eq!((s[0].n_points, s[0].n_values), (3, 2));
        assert_eq!(s[0].fraction_diverged, 1.0 / 3.0);
        assert_eq!(s[0].mean, 2.0);
        assert_eq!(s[0].std, Some(2f64.sqrt()));
    }
}
