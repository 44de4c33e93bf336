//! `summary.csv` of a sweep: one row per point with its swept values, the §13 metrics and the
//! static diagnostics (SPEC §13, §15).
//!
//! Columns, in order: `index`, `label`, one column per axis (named by its path, e.g.
//! `rkhs.cube.n_per_axis`), then [`METRIC_COLUMNS`], then [`STATIC_COLUMNS`]. Each of those reads
//! the §13 JSON field of its [`SummaryColumn::field`] (3-vectors split into `_x`, `_y`, `_z`) and
//! is named with its unit ([`SummaryColumn::name`]): `_s`, `_m`, `_mps`, `_rad`, `_radps`, `_n`;
//! `_1` for a dimensionless number; `_si` for a norm or maximum over quantities of different SI
//! units (`‖e‖` of `[m; m/s]`, a gain matrix, the state). A name that already ends in its unit
//! keeps it (`min_thrust_n`); the text and flag columns (`finite`, `nonfinite_reason`) have none.
//!
//! A cell is empty when the field does not apply: the metrics of a diverged run other than
//! `finite`, `nonfinite_at_s`, `nonfinite_reason`, `simulated_time_s`, `n_steps`, `wall_time_s`
//! and `normalized_run_time`; the `nonfinite_*` cells of a finite run; the RKHS diagnostics and
//! kernel-term metrics of `baseline` and `mrac`; the inner kernel term's metrics without it
//! (SPEC §20); `last_center_added_at_s` when no centre was added; `min_center_separation` when
//! `N = 1`. Numbers are written as
//! [`csv_text::Number`](crate::csv_text::Number) (shortest round trip, exponent form for
//! tiny and huge magnitudes, never `-0`), integers as integers, booleans as `true`/`false`; a cell
//! holding a comma, quote or line break is quoted as in RFC 4180. The file is written row by row
//! ([`write_summary_csv`]).

use super::{SweepPoint, value_text};
use crate::RunResult;
use crate::csv_text::{Number, quoted};
use serde_json::{Map, Value};
use std::borrow::Cow;
use std::io::{self, Write};

/// One metric or diagnostic column of the summary.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SummaryColumn {
    /// The §13 JSON field it reads; a 3-vector element as `<field>_x` / `_y` / `_z`.
    pub field: &'static str,
    /// The unit suffix of its name (see the module documentation); empty for text and flags.
    pub unit: &'static str,
}

impl SummaryColumn {
    /// The CSV name: the field with `_<unit>` appended, unless it already ends with it.
    pub fn name(&self) -> Cow<'static, str> {
        let has_unit = self.unit.is_empty()
            || self
                .field
                .strip_suffix(self.unit)
                .is_some_and(|rest| rest.ends_with('_'));
        if has_unit {
            Cow::Borrowed(self.field)
        } else {
            Cow::Owned(format!("{}_{}", self.field, self.unit))
        }
    }
}

const fn col(field: &'static str, unit: &'static str) -> SummaryColumn {
    SummaryColumn { field, unit }
}

/// The §13 `metrics` columns.
pub const METRIC_COLUMNS: &[SummaryColumn] = &[
    col("finite", ""),
    col("nonfinite_at_s", "s"),
    col("nonfinite_reason", ""),
    col("mean_error", "si"),
    col("max_error", "si"),
    col("steady_state_error", "si"),
    col("rms_position_error_user", "m"),
    col("rms_position_error_user_ss", "m"),
    col("mean_error_rot", "radps"),
    col("max_error_rot", "radps"),
    col("steady_state_error_rot", "radps"),
    col("time_in_dead_zone_s", "s"),
    col("time_in_dead_zone_rot_s", "s"),
    col("min_thrust_n", "n"),
    col("max_thrust_n", "n"),
    col("min_mg_minus_mu_z", "n"),
    col("max_abs_roll_rad", "rad"),
    col("max_abs_pitch_rad", "rad"),
    col("max_abs_state", "si"),
    col("final_norm_kx", "si"),
    col("final_norm_kr", "si"),
    col("final_norm_theta", "si"),
    col("final_norm_theta_n", "si"),
    col("final_norm_kx_rot", "si"),
    col("final_norm_kr_rot", "si"),
    col("final_norm_theta_rot", "si"),
    col("final_position_x", "m"),
    col("final_position_y", "m"),
    col("final_position_z", "m"),
    col("time_thrust_saturated_s", "s"),
    col("time_torque_saturated_s", "s"),
    col("n_centers_final", "1"),
    col("centers_added", "1"),
    col("last_center_added_at_s", "s"),
    col("rms_estimate_error_n", "n"),
    col("n_centers_rot", "1"),
    col("final_norm_theta_n_rot", "si"),
    col("rms_estimate_error_rot_nm", "nm"),
    col("simulated_time_s", "s"),
    col("n_steps", "1"),
    col("wall_time_s", "s"),
    col("normalized_run_time", "1"),
];

/// The §13 `static` columns.
pub const STATIC_COLUMNS: &[SummaryColumn] = &[
    col("norm_PB", "si"),
    col("lambda_min_Q", "si"),
    col("n_centers", "1"),
    col("gram_condition_number", "1"),
    col("gram_lambda_min", "1"),
    col("gram_lambda_max", "1"),
    col("min_center_separation", "mps"),
    col("fill_distance", "mps"),
    col("fill_distance_curve", "mps"),
    col("power_sup", "1"),
    col("power_sup_curve", "1"),
    col("dead_zone_bound_d0", "si"),
    col("domain_box_lo_x", "mps"),
    col("domain_box_lo_y", "mps"),
    col("domain_box_lo_z", "mps"),
    col("domain_box_hi_x", "mps"),
    col("domain_box_hi_y", "mps"),
    col("domain_box_hi_z", "mps"),
];

/// The header: `index`, `label`, the axis paths, the metric and static column names.
pub fn summary_header(axis_paths: &[&str]) -> Vec<String> {
    ["index", "label"]
        .iter()
        .chain(axis_paths)
        .map(|s| (*s).to_owned())
        .chain(
            METRIC_COLUMNS
                .iter()
                .chain(STATIC_COLUMNS)
                .map(|c| c.name().into_owned()),
        )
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
        cells.extend(METRIC_COLUMNS.iter().map(|c| cell(&metrics, c.field)));
        cells.extend(STATIC_COLUMNS.iter().map(|c| cell(&statics, c.field)));
        cells
    }

    /// The CSV line (quoted where needed), without the line break.
    pub fn to_csv_line(&self) -> String {
        csv_line(&self.cells())
    }
}

/// Writes the whole file, row by row: the header and one row per finished point (`results[i]`
/// belongs to `points[i]`; rows stop at the shorter list, so a cancelled sweep gives its finished
/// points).
pub fn write_summary_csv<W: Write>(
    out: &mut W,
    axis_paths: &[&str],
    points: &[SweepPoint],
    results: &[RunResult],
) -> io::Result<()> {
    out.write_all(csv_line(&summary_header(axis_paths)).as_bytes())?;
    out.write_all(b"\n")?;
    for (point, result) in points.iter().zip(results) {
        out.write_all(SummaryRow { point, result }.to_csv_line().as_bytes())?;
        out.write_all(b"\n")?;
    }
    out.flush()
}

/// [`write_summary_csv`] into a string (for the app, whose sweeps are small).
pub fn summary_csv(axis_paths: &[&str], points: &[SweepPoint], results: &[RunResult]) -> String {
    let mut bytes = Vec::new();
    // Writing to a Vec cannot fail.
    let _ = write_summary_csv(&mut bytes, axis_paths, points, results);
    String::from_utf8_lossy(&bytes).into_owned()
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

/// Integers as integers, other numbers as [`Number`] (round-trips exactly, never `-0`).
fn number_text(n: &serde_json::Number) -> String {
    if let Some(u) = n.as_u64() {
        u.to_string()
    } else if let Some(i) = n.as_i64() {
        i.to_string()
    } else {
        n.as_f64()
            .map(|x| Number(x).to_string())
            .unwrap_or_default()
    }
}

fn csv_line(cells: &[String]) -> String {
    cells
        .iter()
        .map(|c| quoted(c))
        .collect::<Vec<_>>()
        .join(",")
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
    fn column_names_carry_their_unit_once() {
        assert_eq!(col("min_thrust_n", "n").name(), "min_thrust_n");
        assert_eq!(col("final_position_x", "m").name(), "final_position_x_m");
        assert_eq!(col("n_steps", "1").name(), "n_steps_1");
        assert_eq!(col("finite", "").name(), "finite");
        assert_eq!(col("mean_error", "si").name(), "mean_error_si");
        // A name ending in the unit's letters without the underscore still gets the suffix.
        assert_eq!(col("max_abs_pos", "s").name(), "max_abs_pos_s");
    }

    #[test]
    fn quoting_follows_rfc_4180() {
        assert_eq!(
            csv_line(&["a".into(), "b,c".into(), "say \"hi\"".into()]),
            "a,\"b,c\",\"say \"\"hi\"\"\""
        );
    }
}
