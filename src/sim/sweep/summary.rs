//! `summary.csv` of a sweep: one row per point with its swept values, the §13 metrics and the
//! static diagnostics (SPEC §13, §15).
//!
//! Columns, in order: `index`, `label`, one column per axis (named by its path, e.g.
//! `rkhs.cube.n_per_axis`), then [`METRIC_COLUMNS`], then [`STATIC_COLUMNS`]. The names are the
//! §13 JSON names; 3-vectors are split into `_x`, `_y`, `_z` columns. A cell is empty when the
//! field does not apply: the metrics of a diverged run other than `finite`, `nonfinite_at_s`,
//! `simulated_time_s`, `n_steps`, `nonfinite_reason`, `wall_time_s` and `normalized_run_time`; the `nonfinite_*` cells of a
//! finite run; the RKHS diagnostics and kernel-term metrics of `baseline` and `mrac`; the inner
//! kernel term's metrics without it (SPEC §20); `last_center_added_at_s` when no centre was added;
//! `min_center_separation` when `N = 1`. Numbers are written with Rust's `{}` (shortest text that
//! parses back to the same `f64`), booleans as `true`/`false`; a cell holding a comma, quote or
//! line break is quoted as in RFC 4180.

use super::{SweepPoint, value_text};
use crate::RunResult;
use serde_json::{Map, Value};
use std::borrow::Cow;

/// The §13 `metrics` columns.
pub const METRIC_COLUMNS: &[&str] = &[
    "finite",
    "nonfinite_at_s",
    "nonfinite_reason",
    "mean_error",
    "max_error",
    "steady_state_error",
    "rms_position_error_user",
    "rms_position_error_user_ss",
    "mean_error_rot",
    "max_error_rot",
    "steady_state_error_rot",
    "time_in_dead_zone_s",
    "time_in_dead_zone_rot_s",
    "min_thrust_n",
    "max_thrust_n",
    "min_mg_minus_mu_z",
    "max_abs_roll_rad",
    "max_abs_pitch_rad",
    "max_abs_state",
    "final_norm_kx",
    "final_norm_kr",
    "final_norm_theta",
    "final_norm_theta_n",
    "final_norm_kx_rot",
    "final_norm_kr_rot",
    "final_norm_theta_rot",
    "final_position_x",
    "final_position_y",
    "final_position_z",
    "time_thrust_saturated_s",
    "time_torque_saturated_s",
    "n_centers_final",
    "centers_added",
    "last_center_added_at_s",
    "rms_estimate_error_n",
    "n_centers_rot",
    "final_norm_theta_n_rot",
    "rms_estimate_error_rot_nm",
    "simulated_time_s",
    "n_steps",
    "wall_time_s",
    "normalized_run_time",
];

/// The §13 `static` columns.
pub const STATIC_COLUMNS: &[&str] = &[
    "norm_PB",
    "lambda_min_Q",
    "n_centers",
    "gram_condition_number",
    "gram_lambda_min",
    "gram_lambda_max",
    "min_center_separation",
    "fill_distance",
    "fill_distance_curve",
    "power_sup",
    "power_sup_curve",
    "dead_zone_bound_d0",
    "domain_box_lo_x",
    "domain_box_lo_y",
    "domain_box_lo_z",
    "domain_box_hi_x",
    "domain_box_hi_y",
    "domain_box_hi_z",
];

/// The header: `index`, `label`, the axis paths, the metric and static columns.
pub fn summary_header(axis_paths: &[&str]) -> Vec<String> {
    ["index", "label"]
        .iter()
        .chain(axis_paths)
        .chain(METRIC_COLUMNS)
        .chain(STATIC_COLUMNS)
        .map(|s| (*s).to_owned())
        .collect()
}

/// One line of the summary: a point and its result.
#[derive(Debug, Clone, Copy)]
pub struct SummaryRow<'a> {
    /// The point (index, label, swept values).
    pub point: &'a SweepPoint,
    /// Its result.
    pub result: &'a RunResult,
}

impl SummaryRow<'_> {
    /// The cells, unquoted, in [`summary_header`] order.
    pub fn cells(&self) -> Vec<String> {
        let metrics = object(serde_json::to_value(&self.result.metrics));
        let statics = object(serde_json::to_value(&self.result.static_diagnostics));
        let mut cells = vec![self.point.index.to_string(), self.point.label.clone()];
        cells.extend(self.point.values.iter().map(|(_, v)| value_text(v)));
        cells.extend(METRIC_COLUMNS.iter().map(|c| cell(&metrics, c)));
        cells.extend(STATIC_COLUMNS.iter().map(|c| cell(&statics, c)));
        cells
    }

    /// The CSV line (quoted where needed), without the line break.
    pub fn to_csv_line(&self) -> String {
        csv_line(&self.cells())
    }
}

/// The whole file: the header and one row per finished point (`results[i]` belongs to
/// `points[i]`; rows stop at the shorter list, so a cancelled sweep gives its finished points).
pub fn summary_csv(axis_paths: &[&str], points: &[SweepPoint], results: &[RunResult]) -> String {
    let mut out = csv_line(&summary_header(axis_paths));
    out.push('\n');
    for (point, result) in points.iter().zip(results) {
        out.push_str(&SummaryRow { point, result }.to_csv_line());
        out.push('\n');
    }
    out
}

fn object(v: Result<Value, serde_json::Error>) -> Map<String, Value> {
    match v {
        Ok(Value::Object(map)) => map,
        _ => Map::new(),
    }
}

/// The cell of `column`: the field of that name, or element x/y/z of a 3-vector field.
fn cell(fields: &Map<String, Value>, column: &str) -> String {
    let value = fields.get(column).or_else(|| {
        let (field, axis) = column.rsplit_once('_')?;
        let i = ["x", "y", "z"].iter().position(|a| *a == axis)?;
        fields.get(field)?.as_array()?.get(i)
    });
    match value {
        None | Some(Value::Null) => String::new(),
        Some(Value::Number(n)) => number_text(n),
        Some(v) => value_text(v),
    }
}

/// Integers as integers, other numbers with `{}` of `f64` (round-trips exactly).
fn number_text(n: &serde_json::Number) -> String {
    if let Some(u) = n.as_u64() {
        u.to_string()
    } else if let Some(i) = n.as_i64() {
        i.to_string()
    } else {
        n.as_f64().map(|x| format!("{x}")).unwrap_or_default()
    }
}

fn csv_line(cells: &[String]) -> String {
    cells
        .iter()
        .map(|c| csv_field(c))
        .collect::<Vec<_>>()
        .join(",")
}

/// RFC 4180 quoting: only cells with a comma, quote or line break are quoted.
fn csv_field(cell: &str) -> Cow<'_, str> {
    if cell.contains([',', '"', '\n', '\r']) {
        Cow::Owned(format!("\"{}\"", cell.replace('"', "\"\"")))
    } else {
        Cow::Borrowed(cell)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn vector_columns_split_and_missing_fields_are_empty() {
        let fields = object(Ok(
            json!({"final_position": [1.5, -2.0, 3.0], "n_steps": 40000, "gone": null}),
        ));
        assert_eq!(cell(&fields, "final_position_y"), "-2");
        assert_eq!(cell(&fields, "n_steps"), "40000");
        assert_eq!(cell(&fields, "gone"), "");
        assert_eq!(cell(&fields, "steady_state_error"), "");
    }

    #[test]
    fn quoting_follows_rfc_4180() {
        assert_eq!(
            csv_line(&["a".into(), "b,c".into(), "say \"hi\"".into()]),
            "a,\"b,c\",\"say \"\"hi\"\"\""
        );
    }
}
