//! Batch experiments (SPEC §15): one base scenario, a few swept fields, every combination run as a
//! complete scenario of its own.
//!
//! # Sweep file (`schema_version` 1)
//!
//! ```json
//! {
//!   "schema_version": 1,
//!   "name": "cube_size",
//!   "description": "free text",
//!   "base": "../scenarios/sine__rkhs_cube.json",
//!   "overrides": { "horizon_s": 40.0, "rkhs.length_scale": 0.8 },
//!   "axes": [
//!     { "path": "rkhs.cube.n_per_axis", "values": [2, 3, 4, 5, 6, 7], "cube_extent": 0.8 },
//!     { "path": "disturbance.kind", "values": ["sine", "triangle", "square"] },
//!     { "path": "outer_loop.dead_zone", "values": [0.2, 0.05] }
//!   ]
//! }
//! ```
//!
//! * `schema_version` (must be 1), `name`, `base` and `axes` are required; `description` and
//!   `overrides` are optional; unknown fields are an error. `name` is a file-name-safe word
//!   (letters, digits, `_`, `-`, `.`): the CLI writes to `sweep-results/<name>/`.
//! * `base` is a scenario file (SPEC §12), its path relative to the sweep file, or a scenario
//!   object written inline (missing fields take their §14 defaults, as in any scenario file).
//! * `overrides` maps field paths to JSON values and is applied to the base, in the order written,
//!   before the axes.
//! * A field path is dotted, with `[k]` for list elements: `horizon_s`, `rkhs.length_scale`,
//!   `controller.kind`, `outer_loop.q_diag[2]`. It must name a field of the scenario format (see
//!   [`field_path`]). A value replaces the field; an object value naming a block (`"rkhs.cube":
//!   {"n_per_axis": 4}`) is merged into it, fields it does not mention keep their values.
//! * `axes` lists at least one axis, each with at least one value; no two axes may touch the same
//!   field. The points are the cartesian product of the axes' values, the first axis varying
//!   slowest, so `points[i]` of a sweep with axis lengths `(L0, L1, L2)` uses value
//!   `i / (L1·L2)` of axis 0, `(i / L2) mod L1` of axis 1 and `i mod L2` of axis 2.
//! * `cube_extent` (only on the `rkhs.cube.n_per_axis` axis) fixes the extent `E` of the centre
//!   cube: for each `n ≥ 2` the point also sets `rkhs.cube.spacing = E/(n − 1)` (SPEC §7.2, §15:
//!   `E = 0.8`); for `n = 1` the spacing is left as it is.
//!
//! Every point is written into the complete base document and re-parsed with
//! [`Scenario::from_json`], so it obeys every rule of SPEC §12; an invalid point is reported
//! against the axis value (`axes[1].values[2]: …`) or override (`overrides["horizon_s"]: …`) that
//! produced it, followed by the scenario field at fault. A point's scenario `name` becomes
//! `<sweep name>[<index>] <label>` unless `name` itself is an override or an axis.
//!
//! The module is pure (no clock, no threads, no file system except [`load_file`]), so the
//! single-threaded web app can expand and run sweeps with [`IncrementalSweep`]; the native batch
//! runner (`crate::batch`) runs the points in parallel. The CSV summary is in [`summary`].

pub mod field_path;
pub mod incremental;
pub mod summary;

pub use field_path::FieldPath;
pub use incremental::{IncrementalSweep, SweepProgress, SweepState};
pub use summary::{METRIC_COLUMNS, STATIC_COLUMNS, SummaryRow, summary_csv, summary_header};

use super::scenario::{Scenario, ScenarioError};
use serde::de::{MapAccess, Visitor};
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use serde_json::Value;
use std::fmt;
use std::path::Path;

/// The sweep-file format version this module reads and writes.
pub const SCHEMA_VERSION: u32 = 1;

/// Largest number of points a sweep may expand to (a guard against a typo in a value list).
pub const MAX_POINTS: usize = 100_000;

/// The only axis that may carry `cube_extent`.
pub const CUBE_N_PATH: &str = "rkhs.cube.n_per_axis";

/// The field `cube_extent` derives from `n` (SPEC §7.2).
pub const CUBE_SPACING_PATH: &str = "rkhs.cube.spacing";

/// One swept field and the values it takes (the `axes[i]` object of a sweep file).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepAxis {
    /// Dotted scenario field path, e.g. `rkhs.length_scale`.
    pub path: String,
    /// The values, in sweep order (JSON values of the field's type).
    pub values: Vec<Value>,
    /// Fixed cube extent `E` [m/s] (only on `rkhs.cube.n_per_axis`): spacing `E/(n − 1)`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cube_extent: Option<f64>,
}

impl SweepAxis {
    /// An axis over `values` of the field at `path`.
    pub fn new(path: impl Into<String>, values: Vec<Value>) -> Self {
        Self {
            path: path.into(),
            values,
            cube_extent: None,
        }
    }

    /// Ties `rkhs.cube.spacing` to `extent / (n − 1)` (SPEC §15: 0.8).
    #[must_use]
    pub fn with_cube_extent(mut self, extent: f64) -> Self {
        self.cube_extent = Some(extent);
        self
    }
}

/// Where the base scenario of a sweep came from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SweepBase {
    /// A scenario file; the path as written in the sweep file (relative to it).
    File(String),
    /// Written inside the sweep file, or supplied by a program.
    Inline,
}

/// One point of a sweep: a complete scenario and the axis values that made it.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepPoint {
    /// Position in the cartesian product (first axis slowest), from 0.
    pub index: usize,
    /// `key=value` per axis, comma-separated, e.g. `n_per_axis=3,kind=sine,dead_zone=0.2`; the key
    /// is the shortest tail of the path that tells the axes apart.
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
        ScenarioError::new(
            e.path,
            format!("{} (sweep point {}: {})", e.message, self.index, self.label),
        )
    }
}

/// A validated sweep: base scenario, overrides and axes (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSpec {
    name: String,
    description: String,
    base_source: SweepBase,
    base: Scenario,
    overrides: Vec<(String, Value)>,
    axes: Vec<SweepAxis>,
    axis_paths: Vec<FieldPath>,
    label_keys: Vec<String>,
    /// The base with the overrides applied, every field spelled out.
    prepared: Value,
    n_points: usize,
}

impl SweepSpec {
    /// Builds and validates a sweep from its parts; every point is expanded and checked once.
    pub fn from_parts(
        name: &str,
        description: &str,
        base: Scenario,
        overrides: Vec<(String, Value)>,
        axes: Vec<SweepAxis>,
    ) -> Result<Self, ScenarioError> {
        check_name(name)?;
        base.validate()
            .map_err(|e| ScenarioError::new(join_path("base", &e.path), e.message))?;
        let template = scenario_value(&Scenario::default())?;
        let mut prepared = scenario_value(&base)?;
        for (path, value) in &overrides {
            let at = || format!("overrides[{}]", quoted(path));
            let parsed = FieldPath::parse(path).map_err(|m| ScenarioError::new(at(), m))?;
            parsed
                .check_against(&template)
                .and_then(|()| parsed.set(&mut prepared, value.clone()))
                .map_err(|m| ScenarioError::new(at(), m))?;
        }
        let axis_paths = check_axes(&axes, &template)?;
        let n_points = count_points(&axes)?;
        let label_keys = label_keys(&axes);
        let spec = Self {
            name: name.to_owned(),
            description: description.to_owned(),
            base_source: SweepBase::Inline,
            base,
            overrides,
            axes,
            axis_paths,
            label_keys,
            prepared,
            n_points,
        };
        spec.points()?;
        Ok(spec)
    }

    /// Parses a sweep whose `base` is an inline scenario object. A `base` that is a file path is
    /// an error here: use [`load_file`] or [`SweepSpec::from_json_with`].
    pub fn from_json(text: &str) -> Result<Self, ScenarioError> {
        Self::from_json_with(text, |path| {
            Err(format!(
                "is the file path {}, but no file loader was given (this sweep needs its base scenario text)",
                quoted(path)
            ))
        })
    }

    /// Parses a sweep; a `base` file path is handed to `load_base`, which returns the scenario
    /// text (the web app looks it up among its embedded scenarios, [`load_file`] reads it relative
    /// to the sweep file) or says why it cannot.
    pub fn from_json_with(
        text: &str,
        load_base: impl FnOnce(&str) -> Result<String, String>,
    ) -> Result<Self, ScenarioError> {
        let file: SweepFile = parse_json(text)?;
        if file.schema_version != SCHEMA_VERSION {
            return Err(ScenarioError::new(
                "schema_version",
                format!("must be {SCHEMA_VERSION}, got {}", file.schema_version),
            ));
        }
        let (base, source) = match file.base {
            Value::String(path) => {
                let text = load_base(&path).map_err(|m| ScenarioError::new("base", m))?;
                let base = Scenario::from_json(&text)
                    .map_err(|e| ScenarioError::new("base", format!("{path}: {e}")))?;
                (base, SweepBase::File(path))
            }
            inline @ Value::Object(_) => {
                let base = Scenario::from_json(&inline.to_string()).map_err(|e| {
                    let message = without_text_position(&e.message);
                    ScenarioError::new(join_path("base", &e.path), message)
                })?;
                (base, SweepBase::Inline)
            }
            other => {
                return Err(ScenarioError::new(
                    "base",
                    format!(
                        "must be a scenario file path (string) or an inline scenario object, got {other}"
                    ),
                ));
            }
        };
        let mut spec = Self::from_parts(
            &file.name,
            &file.description,
            base,
            file.overrides.0,
            file.axes,
        )?;
        spec.base_source = source;
        Ok(spec)
    }

    /// The sweep as a self-contained file: the base scenario inline (complete), the overrides and
    /// axes as given. Re-parsing it yields the same points.
    pub fn to_json_pretty(&self) -> String {
        let base = scenario_value(&self.base).unwrap_or(Value::Null);
        let file = SweepFile {
            schema_version: SCHEMA_VERSION,
            name: self.name.clone(),
            description: self.description.clone(),
            base,
            overrides: Overrides(self.overrides.clone()),
            axes: self.axes.clone(),
        };
        serde_json::to_string_pretty(&file).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    }

    /// The sweep's name (a file-name-safe word).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The free-text description (empty if none).
    pub fn description(&self) -> &str {
        &self.description
    }

    /// Where the base scenario came from.
    pub fn base_source(&self) -> &SweepBase {
        &self.base_source
    }

    /// The base scenario, before the overrides.
    pub fn base(&self) -> &Scenario {
        &self.base
    }

    /// `(path, value)` overrides, in the order they are applied.
    pub fn overrides(&self) -> &[(String, Value)] {
        &self.overrides
    }

    /// The axes, first (slowest) first.
    pub fn axes(&self) -> &[SweepAxis] {
        &self.axes
    }

    /// The axis paths, in axis order (the swept-value columns of the summary CSV).
    pub fn axis_paths(&self) -> Vec<&str> {
        self.axes.iter().map(|a| a.path.as_str()).collect()
    }

    /// Number of points (the product of the axis lengths).
    pub fn n_points(&self) -> usize {
        self.n_points
    }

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
        let label = self
            .label_keys
            .iter()
            .zip(&values)
            .map(|(key, (_, v))| format!("{key}={}", value_text(v)))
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
        let scenario = Scenario::from_json(&doc.to_string())
            .map_err(|e| self.blame(index, &choices, &label, e))?;
        Ok(SweepPoint {
            index,
            label,
            values,
            scenario,
            scenario_file: format!("sweep:{}#{index}", self.name),
        })
    }

    /// The value index and value of every axis at point `index` (last axis fastest).
    fn choices(&self, index: usize) -> Vec<(usize, &Value)> {
        let mut rest = index;
        let mut out: Vec<(usize, &Value)> = self
            .axes
            .iter()
            .rev()
            .filter_map(|axis| {
                let len = axis.values.len();
                let j = rest % len.max(1);
                rest /= len.max(1);
                // Every axis has at least one value (checked on construction).
                axis.values.get(j).map(|v| (j, v))
            })
            .collect();
        out.reverse();
        out
    }

    fn sets_name(&self) -> bool {
        self.overrides.iter().any(|(p, _)| p == "name")
            || self.axes.iter().any(|a| a.path == "name")
    }

    /// Names the axis value or override behind a point that failed scenario validation.
    fn blame(
        &self,
        index: usize,
        choices: &[(usize, &Value)],
        label: &str,
        e: ScenarioError,
    ) -> ScenarioError {
        // The position refers to the generated point text, which the user never sees.
        let e = ScenarioError::new(e.path, without_text_position(&e.message));
        let context = format!("{e} (point {index}: {label})");
        if let Ok(at) = FieldPath::parse(&e.path) {
            let spacing = spacing_path().ok();
            let axes = self.axes.iter().zip(&self.axis_paths).zip(choices);
            for (a, ((axis, path), (j, _))) in axes.enumerate() {
                let derived =
                    axis.cube_extent.is_some() && spacing.as_ref().is_some_and(|s| s.overlaps(&at));
                if path.overlaps(&at) || derived {
                    return ScenarioError::new(format!("axes[{a}].values[{j}]"), context);
                }
            }
            for (path, _) in self.overrides.iter().rev() {
                if FieldPath::parse(path).is_ok_and(|p| p.overlaps(&at)) {
                    return ScenarioError::new(
                        format!("overrides[{}]", quoted(path)),
                        e.to_string(),
                    );
                }
            }
        }
        ScenarioError::new("axes", format!("the combination is invalid: {context}"))
    }
}

/// Reads a sweep file and its base scenario, resolving a `base` path relative to the sweep file.
/// Errors name the field (`axes[0].path: unknown scenario field …`); the caller adds the file.
pub fn load_file(path: &Path) -> Result<SweepSpec, ScenarioError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| ScenarioError::new(".", format!("cannot read {}: {e}", path.display())))?;
    let dir = path.parent().unwrap_or(Path::new(""));
    SweepSpec::from_json_with(&text, |base| {
        let file = dir.join(base);
        std::fs::read_to_string(&file).map_err(|e| format!("cannot read {}: {e}", file.display()))
    })
}

/// The JSON text of a value in a label or CSV cell: strings bare, everything else as JSON.
pub fn value_text(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// The `sweep.json` object, for serde.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SweepFile {
    schema_version: u32,
    name: String,
    #[serde(default, skip_serializing_if = "String::is_empty")]
    description: String,
    base: Value,
    #[serde(default, skip_serializing_if = "Overrides::is_empty")]
    overrides: Overrides,
    axes: Vec<SweepAxis>,
}

/// `overrides` in the order written (a JSON object; a repeated path is an error).
#[derive(Default)]
struct Overrides(Vec<(String, Value)>);

impl Overrides {
    fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

impl Serialize for Overrides {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            map.serialize_entry(k, v)?;
        }
        map.end()
    }
}

impl<'de> Deserialize<'de> for Overrides {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct OrderedVisitor;
        impl<'de> Visitor<'de> for OrderedVisitor {
            type Value = Overrides;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("an object mapping scenario field paths to values")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Overrides, A::Error> {
                let mut out: Vec<(String, Value)> = Vec::new();
                while let Some((key, value)) = map.next_entry::<String, Value>()? {
                    if out.iter().any(|(k, _)| *k == key) {
                        return Err(serde::de::Error::custom(format!(
                            "path {key} is given twice"
                        )));
                    }
                    out.push((key, value));
                }
                Ok(Overrides(out))
            }
        }
        deserializer.deserialize_map(OrderedVisitor)
    }
}

/// Parses JSON with field-path errors, like [`Scenario::from_json`].
fn parse_json<T: serde::de::DeserializeOwned>(text: &str) -> Result<T, ScenarioError> {
    let mut de = serde_json::Deserializer::from_str(text);
    let value = serde_path_to_error::deserialize(&mut de)
        .map_err(|e| ScenarioError::new(e.path().to_string(), without_location(e.inner())))?;
    de.end()
        .map_err(|e| ScenarioError::new(".", without_location(&e)))?;
    Ok(value)
}

/// serde_json's message with " at line L column C" shortened to " (line L, column C)".
fn without_location(e: &serde_json::Error) -> String {
    let message = e.to_string();
    let suffix = format!(" at line {} column {}", e.line(), e.column());
    match message.strip_suffix(&suffix) {
        Some(head) if e.line() > 0 => format!("{head} (line {}, column {})", e.line(), e.column()),
        _ => message,
    }
}

/// A message without the trailing `(line L, column C)` that [`Scenario::from_json`] appends.
fn without_text_position(message: &str) -> String {
    match message.rfind(" (line ") {
        Some(at) if message.ends_with(')') && message[at..].contains(", column ") => {
            message[..at].to_owned()
        }
        _ => message.to_owned(),
    }
}

fn scenario_value(s: &Scenario) -> Result<Value, ScenarioError> {
    serde_json::to_value(s)
        .map_err(|e| ScenarioError::new("base", format!("cannot be written as JSON: {e}")))
}

fn spacing_path() -> Result<FieldPath, String> {
    FieldPath::parse(CUBE_SPACING_PATH)
}

/// `base` + `.` + a scenario error path (`.` is the whole scenario).
fn join_path(head: &str, path: &str) -> String {
    if path == "." || path.is_empty() {
        head.to_owned()
    } else {
        format!("{head}.{path}")
    }
}

fn quoted(s: &str) -> String {
    Value::String(s.to_owned()).to_string()
}

fn check_name(name: &str) -> Result<(), ScenarioError> {
    let safe = !name.is_empty()
        && !name.starts_with('.')
        && name.len() <= 100
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "_-.".contains(c));
    if safe {
        Ok(())
    } else {
        Err(ScenarioError::new(
            "name",
            format!(
                "must be a file-name-safe word (letters, digits, _ - ., not starting with ., at most 100 characters), got {}",
                quoted(name)
            ),
        ))
    }
}

/// Checks every axis on its own and against the others; returns the parsed paths.
fn check_axes(axes: &[SweepAxis], template: &Value) -> Result<Vec<FieldPath>, ScenarioError> {
    if axes.is_empty() {
        return Err(ScenarioError::new(
            "axes",
            "must list at least one axis, got none",
        ));
    }
    let spacing = spacing_path().map_err(|m| ScenarioError::new("axes", m))?;
    let mut paths: Vec<FieldPath> = Vec::with_capacity(axes.len());
    for (a, axis) in axes.iter().enumerate() {
        let path = FieldPath::parse(&axis.path)
            .and_then(|p| p.check_against(template).map(|()| p))
            .map_err(|m| ScenarioError::new(format!("axes[{a}].path"), m))?;
        if axis.values.is_empty() {
            return Err(ScenarioError::new(
                format!("axes[{a}].values"),
                "must list at least one value, got none",
            ));
        }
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

fn count_points(axes: &[SweepAxis]) -> Result<usize, ScenarioError> {
    axes.iter()
        .try_fold(1_usize, |n, a| n.checked_mul(a.values.len()))
        .filter(|&n| n <= MAX_POINTS)
        .ok_or_else(|| {
            let lens: Vec<String> = axes.iter().map(|a| a.values.len().to_string()).collect();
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
fn label_keys(axes: &[SweepAxis]) -> Vec<String> {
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
