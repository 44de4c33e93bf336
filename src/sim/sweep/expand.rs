//! The points of a sweep: the cartesian product of the axes (first axis slowest), each written
//! into the prepared base document and read back as a complete, validated scenario.

use super::monte_carlo::ResolvedAxes;
use super::{
    CUBE_N_PATH, CUBE_SPACING_PATH, FieldPath, MAX_POINTS, SweepAxis, SweepSpec, spacing_path,
    value_text,
};
use crate::limits;
use crate::scenario::{Scenario, ScenarioError};
use serde_json::Value;

/// One point of a sweep: a complete scenario and the axis values that made it.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepPoint {
    /// Position in the cartesian product (first axis slowest), from 0.
    pub index: usize,
    /// `key=value` per axis, comma-separated, e.g. `n_per_axis=3,kind=sine,dead_zone=0.2`; the key
    /// is the shortest tail of the path that tells the axes apart. The Monte Carlo axes together
    /// are `draw=<k>` (`kind=sine,draw=17`).
    pub label: String,
    /// `(axis path, value)` per axis, in axis order.
    pub values: Vec<(String, Value)>,
    /// The validated scenario of this point.
    pub scenario: Scenario,
    /// The `scenario_file` of its result (SPEC §13): `sweep:<name>#<index>`.
    pub scenario_file: String,
}

impl SweepPoint {
    /// `<index>_<label>` with the index zero-padded to the width of the last index and every
    /// character outside `[A-Za-z0-9._,=-]` replaced by `_` (for per-point result files).
    pub fn file_stem(&self, points_total: usize) -> String {
        let width = points_total.saturating_sub(1).max(1).to_string().len();
        let label: String = self
            .label
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || "._,=-".contains(c) {
                    c
                } else {
                    '_'
                }
            })
            .take(150)
            .collect();
        format!("{:0width$}_{label}", self.index)
    }

    /// Tags an error of this point's run with the point, keeping the scenario field path first.
    pub fn error(&self, e: ScenarioError) -> ScenarioError {
        let message = format!("{} (sweep point {}: {})", e.message, self.index, self.label);
        ScenarioError::new(e.path, message)
    }
}

impl SweepSpec {
    /// All points, in order; each scenario is complete and validated.
    pub fn points(&self) -> Result<Vec<SweepPoint>, ScenarioError> {
        (0..self.n_points).map(|i| self.point(i)).collect()
    }

    /// Point `index` of the cartesian product (first axis slowest).
    pub fn point(&self, index: usize) -> Result<SweepPoint, ScenarioError> {
        if index >= self.n_points {
            return Err(ScenarioError::new(
                "axes",
                format!("no point {index}: the sweep has {}", self.n_points),
            ));
        }
        let choices = self.choices(index);
        let values: Vec<(String, Value)> = self
            .axes
            .iter()
            .zip(&choices)
            .map(|(axis, &(_, v))| (axis.path.clone(), v.clone()))
            .collect();
        // Per dimension: `key=value` of a listed axis, `draw=<k>` for the Monte Carlo axes (their
        // values are in the scenario and in the summary's axis columns).
        let label = self
            .dims
            .iter()
            .filter_map(|dim| {
                let &a = dim.first()?;
                let (j, value) = choices.get(a)?;
                Some(if self.monte_carlo.get(a).copied().unwrap_or(false) {
                    format!("draw={j}")
                } else {
                    format!("{}={}", self.label_keys.get(a)?, value_text(value))
                })
            })
            .collect::<Vec<_>>()
            .join(",");

        let mut doc = self.prepared.clone();
        if !self.sets_name()
            && let Value::Object(map) = &mut doc
        {
            let name = format!("{}[{index}] {label}", self.name);
            map.insert("name".to_owned(), Value::String(name));
        }
        for (a, ((axis, path), &(j, value))) in self
            .axes
            .iter()
            .zip(&self.axis_paths)
            .zip(&choices)
            .enumerate()
        {
            let at = || format!("axes[{a}].values[{j}]");
            path.set(&mut doc, value.clone())
                .map_err(|m| ScenarioError::new(at(), m))?;
            if let Some(extent) = axis.cube_extent {
                let n = value.as_u64().filter(|&n| n >= 1).ok_or_else(|| {
                    ScenarioError::new(
                        at(),
                        format!("cube_extent needs an integer n_per_axis ≥ 1, got {value}"),
                    )
                })?;
                if n >= 2 {
                    let spacing = Value::from(extent / (n - 1) as f64);
                    spacing_path()
                        .and_then(|p| p.set(&mut doc, spacing))
                        .map_err(|m| ScenarioError::new(at(), m))?;
                }
            }
        }
        let scenario =
            Scenario::from_value(doc).map_err(|e| self.blame(index, &choices, &label, e))?;
        Ok(SweepPoint {
            index,
            label,
            values,
            scenario,
            scenario_file: format!("sweep:{}#{index}", self.name),
        })
    }

    /// The value index and value of every axis at point `index` (last dimension fastest; the
    /// Monte Carlo axes share one dimension, so they share the draw index).
    fn choices(&self, index: usize) -> Vec<(usize, &Value)> {
        let mut picks = vec![0_usize; self.axes.len()];
        let mut rest = index;
        for dim in self.dims.iter().rev() {
            let len = dim
                .first()
                .and_then(|&a| self.axis_values.get(a))
                .map_or(1, |v| v.len().max(1));
            for &a in dim {
                if let Some(pick) = picks.get_mut(a) {
                    *pick = rest % len;
                }
            }
            rest /= len;
        }
        // Every axis has at least one value (checked on construction).
        picks
            .iter()
            .zip(&self.axis_values)
            .filter_map(|(&j, values)| values.get(j).map(|v| (j, v)))
            .collect()
    }

    fn sets_name(&self) -> bool {
        self.overrides.iter().any(|(p, _)| p == "name")
            || self.axes.iter().any(|a| a.path == "name")
    }
}

/// Checks every axis on its own and against the others; returns the parsed paths.
pub(super) fn check_axes(
    axes: &[SweepAxis],
    template: &Value,
) -> Result<Vec<FieldPath>, ScenarioError> {
    if axes.is_empty() {
        return Err(ScenarioError::new(
            "axes",
            "must list at least one axis, got none",
        ));
    }
    // Before the pairwise checks below.
    limits::SWEEP_AXES.check("axes", axes.len() as u64)?;
    let spacing = spacing_path().map_err(|m| ScenarioError::new("axes", m))?;
    let mut paths: Vec<FieldPath> = Vec::with_capacity(axes.len());
    for (a, axis) in axes.iter().enumerate() {
        let path = FieldPath::parse(&axis.path)
            .and_then(|p| p.check_against(template).map(|()| p))
            .map_err(|m| ScenarioError::new(format!("axes[{a}].path"), m))?;
        if let Some(extent) = axis.cube_extent {
            if axis.path != CUBE_N_PATH {
                return Err(ScenarioError::new(
                    format!("axes[{a}].cube_extent"),
                    format!(
                        "only allowed on the {CUBE_N_PATH} axis, not on {}",
                        axis.path
                    ),
                ));
            }
            if !(extent.is_finite() && extent > 0.0) {
                return Err(ScenarioError::new(
                    format!("axes[{a}].cube_extent"),
                    format!("must be > 0, got {extent}"),
                ));
            }
        }
        for (b, other) in paths.iter().enumerate() {
            if other.overlaps(&path) {
                return Err(ScenarioError::new(
                    format!("axes[{a}].path"),
                    format!(
                        "{path} overlaps axes[{b}].path {other}: each field can be swept by one axis only"
                    ),
                ));
            }
            let derived =
                |i: usize, p: &FieldPath| axes[i].cube_extent.is_some() && p.overlaps(&spacing);
            if derived(b, &path) || derived(a, other) {
                return Err(ScenarioError::new(
                    format!("axes[{a}].path"),
                    format!(
                        "{path} conflicts with axes[{b}].path {other}: cube_extent sets {CUBE_SPACING_PATH}"
                    ),
                ));
            }
        }
        paths.push(path);
    }
    Ok(paths)
}

/// The product of the dimension lengths (the Monte Carlo axes count once, with their samples).
pub(super) fn count_points(axes: &ResolvedAxes) -> Result<usize, ScenarioError> {
    let lens: Vec<usize> = axes
        .dims
        .iter()
        .map(|dim| {
            dim.first()
                .and_then(|&a| axes.values.get(a))
                .map_or(0, Vec::len)
        })
        .collect();
    lens.iter()
        .try_fold(1_usize, |n, &len| n.checked_mul(len))
        .filter(|&n| n <= MAX_POINTS)
        .ok_or_else(|| {
            let lens: Vec<String> = lens.iter().map(ToString::to_string).collect();
            ScenarioError::new(
                "axes",
                format!(
                    "{} values make more than the supported {MAX_POINTS} points",
                    lens.join(" × ")
                ),
            )
        })
}

/// For each axis the shortest dotted tail of its path that no other axis shares.
pub(super) fn label_keys(axes: &[SweepAxis]) -> Vec<String> {
    let parts: Vec<Vec<&str>> = axes.iter().map(|a| a.path.split('.').collect()).collect();
    let tail = |p: &[&str], k: usize| p[p.len().saturating_sub(k)..].join(".");
    parts
        .iter()
        .enumerate()
        .map(|(a, p)| {
            (1..=p.len())
                .map(|k| tail(p, k))
                .find(|key| {
                    parts
                        .iter()
                        .enumerate()
                        .all(|(b, q)| b == a || tail(q, key.split('.').count()) != *key)
                })
                .unwrap_or_else(|| p.join("."))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn spec(axes: Value) -> Result<SweepSpec, ScenarioError> {
        let text =
            json!({"schema_version": 1, "name": "t", "base": {"horizon_s": 1.0}, "axes": axes});
        SweepSpec::from_json(&text.to_string())
    }

    #[test]
    fn first_axis_varies_slowest() {
        let s = spec(json!([
            {"path": "disturbance.kind", "values": ["sine", "square"]},
            {"path": "outer_loop.dead_zone", "values": [0.2, 0.1, 0.0]}
        ]))
        .unwrap();
        let labels: Vec<String> = s.points().unwrap().into_iter().map(|p| p.label).collect();
        assert_eq!(
            labels,
            [
                "kind=sine,dead_zone=0.2",
                "kind=sine,dead_zone=0.1",
                "kind=sine,dead_zone=0.0",
                "kind=square,dead_zone=0.2",
                "kind=square,dead_zone=0.1",
                "kind=square,dead_zone=0.0"
            ]
        );
    }

    #[test]
    fn label_keys_grow_until_unique() {
        let s = spec(json!([
            {"path": "outer_loop.dead_zone", "values": [0.2]},
            {"path": "inner_loop.dead_zone", "values": [0.1]},
            {"path": "rkhs.length_scale", "values": [0.8]}
        ]))
        .unwrap();
        assert_eq!(
            s.point(0).unwrap().label,
            "outer_loop.dead_zone=0.2,inner_loop.dead_zone=0.1,length_scale=0.8"
        );
    }

    #[test]
    fn cube_extent_ties_the_spacing() {
        let s = spec(json!([{"path": CUBE_N_PATH, "values": [1, 2, 3, 5], "cube_extent": 0.8}]))
            .unwrap();
        let spacing: Vec<f64> = s
            .points()
            .unwrap()
            .iter()
            .map(|p| p.scenario.rkhs.cube.spacing)
            .collect();
        assert_eq!(spacing, [0.4, 0.8, 0.4, 0.2]);
    }

    #[test]
    fn point_names_and_files() {
        let s = spec(json!([{"path": "disturbance.kind", "values": ["sine", "square"]}])).unwrap();
        let p = s.point(1).unwrap();
        assert_eq!(p.scenario.name, "t[1] kind=square");
        assert_eq!(p.scenario_file, "sweep:t#1");
        assert_eq!(p.file_stem(2), "1_kind=square");
        assert!(s.point(2).is_err());
    }

    #[test]
    fn overrides_apply_in_order_before_the_axes() {
        // Raw text: `json!` would sort the object's keys.
        let text = |overrides: &str| {
            format!(
                r#"{{"schema_version": 1, "name": "t", "base": {{}}, "overrides": {{{overrides}}},
                    "axes": [{{"path": "rkhs.length_scale", "values": [0.5]}}]}}"#
            )
        };
        let later_block = r#""rkhs.cube.spacing": 0.3, "rkhs.cube": {"n_per_axis": 2, "spacing": 0.5}, "horizon_s": 2.0"#;
        let s = SweepSpec::from_json(&text(later_block)).unwrap();
        let p = s.point(0).unwrap();
        assert_eq!(p.scenario.rkhs.cube.n_per_axis, 2);
        assert_eq!(p.scenario.rkhs.cube.spacing, 0.5);
        assert_eq!(p.scenario.rkhs.length_scale, 0.5);
        assert_eq!(p.scenario.horizon_s, 2.0);
        assert_eq!(s.overrides()[0].0, "rkhs.cube.spacing");
        let later_field = r#""rkhs.cube": {"spacing": 0.5}, "rkhs.cube.spacing": 0.3"#;
        let s = SweepSpec::from_json(&text(later_field)).unwrap();
        assert_eq!(s.point(0).unwrap().scenario.rkhs.cube.spacing, 0.3);
        let twice =
            SweepSpec::from_json(&text(r#""horizon_s": 1.0, "horizon_s": 2.0"#)).unwrap_err();
        assert!(
            twice
                .to_string()
                .starts_with("overrides: path horizon_s is given twice"),
            "{twice}"
        );
    }
}
