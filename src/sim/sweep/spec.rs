//! A validated sweep: base scenario, overrides and axes (the format is in [`super::file`], the
//! points in [`super::expand`]).

use super::expand::{check_axes, count_points, label_keys};
use super::monte_carlo::{Distribution, resolve};
use super::{FieldPath, quoted};
use crate::limits;
use crate::scenario::{Scenario, ScenarioError};
use serde::{Deserialize, Serialize};
use serde_json::Value;

/// One swept field and the values it takes (the `axes[i]` object of a sweep file).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepAxis {
    /// Dotted scenario field path, e.g. `rkhs.length_scale`.
    pub path: String,
    /// The values, in sweep order (JSON values of the field's type); empty on a Monte Carlo axis.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub values: Vec<Value>,
    /// Fixed cube extent `E` [m/s] (only on `rkhs.cube.n_per_axis`): spacing `E/(n − 1)`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cube_extent: Option<f64>,
    /// Monte Carlo: uniform on `[lo, hi)` ([`super::monte_carlo`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub uniform: Option<[f64; 2]>,
    /// Monte Carlo: normal `[mean, sd]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub normal: Option<[f64; 2]>,
    /// Monte Carlo: log-uniform on `[lo, hi)`, `0 < lo`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub log_uniform: Option<[f64; 2]>,
    /// Monte Carlo: the number of draws (the same on every Monte Carlo axis of a sweep).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub samples: Option<u64>,
    /// Monte Carlo: the seed of this axis's SplitMix64 stream.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
}

impl SweepAxis {
    /// An axis over `values` of the field at `path`.
    pub fn new(path: impl Into<String>, values: Vec<Value>) -> Self {
        Self {
            path: path.into(),
            values,
            cube_extent: None,
            uniform: None,
            normal: None,
            log_uniform: None,
            samples: None,
            seed: None,
        }
    }

    /// A Monte Carlo axis: `samples` draws of `distribution` from the stream of `seed`.
    pub fn monte_carlo(
        path: impl Into<String>,
        distribution: Distribution,
        samples: u64,
        seed: u64,
    ) -> Self {
        let mut axis = Self::new(path, Vec::new());
        match distribution {
            Distribution::Uniform { lo, hi } => axis.uniform = Some([lo, hi]),
            Distribution::Normal { mean, sd } => axis.normal = Some([mean, sd]),
            Distribution::LogUniform { lo, hi } => axis.log_uniform = Some([lo, hi]),
        }
        axis.samples = Some(samples);
        axis.seed = Some(seed);
        axis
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

/// A validated sweep: base scenario, overrides and axes (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSpec {
    pub(super) name: String,
    pub(super) description: String,
    pub(super) base_source: SweepBase,
    pub(super) base: Scenario,
    pub(super) overrides: Vec<(String, Value)>,
    pub(super) axes: Vec<SweepAxis>,
    /// `axis_values[a]`: the values of axis `a`, listed or drawn.
    pub(super) axis_values: Vec<Vec<Value>>,
    /// The dimensions of the product, slowest first, each listing its axes (the Monte Carlo axes
    /// share one).
    pub(super) dims: Vec<Vec<usize>>,
    pub(super) monte_carlo: Vec<bool>,
    pub(super) axis_paths: Vec<FieldPath>,
    pub(super) label_keys: Vec<String>,
    /// The base with the overrides applied, every field spelled out.
    pub(super) prepared: Value,
    pub(super) n_points: usize,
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
        base.validate().map_err(|e| e.within("base"))?;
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
        let resolved = resolve(&axes)?;
        let n_points = count_points(&resolved)?;
        check_expanded_size(&prepared, &resolved.values, n_points)?;
        let label_keys = label_keys(&axes);
        let spec = Self {
            name: name.to_owned(),
            description: description.to_owned(),
            base_source: SweepBase::Inline,
            base,
            overrides,
            axes,
            axis_values: resolved.values,
            dims: resolved.dims,
            monte_carlo: resolved.monte_carlo,
            axis_paths,
            label_keys,
            prepared,
            n_points,
        };
        // Every point is checked once, one at a time (the points are not all held here).
        for index in 0..n_points {
            spec.point(index)?;
        }
        Ok(spec)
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

    /// The values of axis `a` (listed, or drawn for a Monte Carlo axis); empty past the last axis.
    pub fn axis_values(&self, a: usize) -> &[Value] {
        self.axis_values.get(a).map_or(&[], Vec::as_slice)
    }

    /// Whether axis `a` is a Monte Carlo axis (drawn, not listed).
    pub fn is_monte_carlo(&self, a: usize) -> bool {
        self.monte_carlo.get(a).copied().unwrap_or(false)
    }

    /// Number of points (the product of the dimension lengths; the Monte Carlo axes share one).
    pub fn n_points(&self) -> usize {
        self.n_points
    }
}

/// A scenario as a JSON document with every field spelled out.
pub(super) fn scenario_value(s: &Scenario) -> Result<Value, ScenarioError> {
    serde_json::to_value(s)
        .map_err(|e| ScenarioError::new("base", format!("cannot be written as JSON: {e}")))
}

/// All points together hold `n_points` complete scenarios (and their results do too): bounded by
/// [`limits::SWEEP_EXPANDED_BYTES`], one point counted as the compact JSON of the prepared base
/// plus the largest value of every axis.
fn check_expanded_size(
    prepared: &Value,
    axis_values: &[Vec<Value>],
    n_points: usize,
) -> Result<(), ScenarioError> {
    let text_len = |v: &Value| serde_json::to_string(v).map_or(0, |t| t.len()) as u64;
    let largest_values: u64 = axis_values
        .iter()
        .map(|values| values.iter().map(text_len).max().unwrap_or(0))
        .sum();
    let point_bytes = text_len(prepared).saturating_add(largest_values);
    let total = (n_points as u64).saturating_mul(point_bytes);
    limits::SWEEP_EXPANDED_BYTES
        .check("axes", total)
        .map_err(|e| {
            ScenarioError::new(
                e.path,
                format!(
                    "{n_points} points × {point_bytes} bytes of scenario each = {total} bytes; {}",
                    e.message
                ),
            )
        })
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
