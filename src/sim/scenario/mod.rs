//! Scenario file (SPEC §12) with the parameter defaults of SPEC §14.
//!
//! Every field is optional: a missing field takes its §14 default, an unknown field is an error. The
//! structs mirror the JSON one to one (snake_case names, SI units in the names), one block per
//! module, each with its own `validate`; a scenario serialises back to a complete file. Parsing
//! never panics: [`Scenario::from_json`] returns a [`ScenarioError`] that names the field path,
//! e.g. `rkhs.length_scale: must be > 0, got -1`.
//!
//! Where SPEC.md is silent the choices are:
//! * `disturbance.kind` defaults to `sine` and `controller.kind` to `rkhs_cube` (the §12 example);
//!   `name` defaults to `"default"`.
//! * Physical parameters that divide (masses, inertias, filter frequencies, `kp`, `kd`, `ki`,
//!   `kp_rate`, `q_diag`) must be > 0; rates γ, gains `kp_attitude`, `ki_rate`, dead zones,
//!   damping ratios must be ≥ 0; `horizon_s` must be > 0 and at most [`MAX_STEPS`] steps.
//! * The outer reference model must be Hurwitz (`kd·kp > ki`), otherwise the Lyapunov matrix of
//!   (6.9) is not positive definite and the adaptive laws have no meaning.
//! * The SPEC v2 blocks (`rkhs.kernel`, `rkhs.growth`, `inner_loop.rkhs`, `actuators`) are
//!   validated even when disabled, as every layout is; the rules that concern the controller
//!   (`baseline` with the inner RKHS term, growth without an RKHS controller or below the initial
//!   `N`) only when enabled.

mod actuators;
mod checks;
mod controller;
mod diagnostics;
mod disturbance;
mod error;
mod growth;
mod inner_loop;
mod inner_rkhs;
mod outer_loop;
pub mod parse;
mod plant;
mod rkhs;
mod trajectory;

pub use actuators::ActuatorsConfig;
pub use controller::{ControllerConfig, ControllerKind};
pub use diagnostics::DiagnosticsConfig;
pub use disturbance::{
    DisturbanceConfig, DisturbanceKind, SineConfig, SquareConfig, TriangleConfig,
};
pub use error::{ScenarioError, TextPosition};
pub use growth::GrowthConfig;
pub use inner_loop::{FilterConfig, InnerLoopConfig};
pub use inner_rkhs::{InnerRkhsConfig, RateCubeConfig};
pub use outer_loop::OuterLoopConfig;
pub use plant::PlantConfig;
pub use rkhs::{CubeConfig, CustomConfig, RkhsConfig, TorusConfig};
pub use trajectory::{TrajectoryConfig, TrajectoryKind};

use super::limits;
use checks::positive;
use serde::{Deserialize, Serialize};

/// Largest number of integration steps a scenario may ask for (`horizon_s / dt_s`; the bound is
/// [`limits::STEPS`]).
pub const MAX_STEPS: u64 = limits::STEPS.max;

/// The default scenario as a document: which fields are blocks (objects). Computed once per
/// process; it depends on nothing but the format.
fn block_template() -> &'static serde_json::Value {
    static TEMPLATE: std::sync::OnceLock<serde_json::Value> = std::sync::OnceLock::new();
    TEMPLATE.get_or_init(|| serde_json::to_value(Scenario::default()).unwrap_or_default())
}

/// One complete experiment: plant, reference trajectory, disturbance, controller and run length.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Scenario {
    /// File format version; must be 1.
    pub schema_version: u32,
    /// Free-form name, e.g. `sine__rkhs_cube`.
    pub name: String,
    /// Simulated time [s] (default 40).
    pub horizon_s: f64,
    /// Fixed RK4 step [s] (default 1e-3).
    pub dt_s: f64,
    /// The vehicle (SPEC §3).
    pub plant: PlantConfig,
    /// The user trajectory (SPEC §5).
    pub trajectory: TrajectoryConfig,
    /// The unknown disturbance (SPEC §4).
    pub disturbance: DisturbanceConfig,
    /// Translational controller (SPEC §6).
    pub outer_loop: OuterLoopConfig,
    /// Rotational controller (SPEC §9).
    pub inner_loop: InnerLoopConfig,
    /// Which controller runs.
    pub controller: ControllerConfig,
    /// Kernel term parameters (SPEC §7, §19, §22).
    pub rkhs: RkhsConfig,
    /// Control-output bounds and hedging (SPEC §21).
    pub actuators: ActuatorsConfig,
    /// Sampling of the velocity domain for the §7.5 diagnostics.
    pub diagnostics: DiagnosticsConfig,
}

impl Default for Scenario {
    fn default() -> Self {
        Self {
            schema_version: 1,
            name: "default".to_owned(),
            horizon_s: 40.0,
            dt_s: 1e-3,
            plant: PlantConfig::default(),
            trajectory: TrajectoryConfig::default(),
            disturbance: DisturbanceConfig::default(),
            outer_loop: OuterLoopConfig::default(),
            inner_loop: InnerLoopConfig::default(),
            controller: ControllerConfig::default(),
            rkhs: RkhsConfig::default(),
            actuators: ActuatorsConfig::default(),
            diagnostics: DiagnosticsConfig::default(),
        }
    }
}

impl Scenario {
    /// Parses and validates a scenario file (SPEC §12); an error names the field and, for a
    /// malformed text, its line and column.
    pub fn from_json(text: &str) -> Result<Self, ScenarioError> {
        let scenario: Self = parse::from_text(text)?;
        // The text parsed as a scenario, so it parses as a document.
        let doc: serde_json::Value =
            serde_json::from_str(text).map_err(|e| ScenarioError::new(".", e.to_string()))?;
        parse::blocks_are_objects(&doc, block_template(), "")?;
        scenario.validate()?;
        Ok(scenario)
    }

    /// Reads and validates a scenario document built in memory (a merged share link, a sweep
    /// point); an error names the field (there is no text position to give).
    pub fn from_value(value: serde_json::Value) -> Result<Self, ScenarioError> {
        parse::blocks_are_objects(&value, block_template(), "")?;
        let scenario: Self = parse::from_value(value)?;
        scenario.validate()?;
        Ok(scenario)
    }

    /// Pretty JSON with every field spelled out.
    pub fn to_json_pretty(&self) -> String {
        // Serialising plain data with finite floats cannot fail; fall back to the compact form anyway.
        serde_json::to_string_pretty(self).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    }

    /// Number of integration steps `K = round(horizon_s / dt_s)` (SPEC §11).
    pub fn n_steps(&self) -> u64 {
        (self.horizon_s / self.dt_s).round() as u64
    }

    /// Checks the §12 rules (and the documented extras), block by block; the error names the field.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        self.validate_time_grid()?;
        self.plant.validate("plant")?;
        self.trajectory.validate("trajectory")?;
        self.disturbance.validate("disturbance")?;
        self.outer_loop.validate("outer_loop")?;
        let controller = self.controller.kind;
        self.inner_loop.validate("inner_loop", controller)?;
        self.rkhs.validate("rkhs", controller, self.n_centers())?;
        self.validate_layout()?;
        self.actuators.validate("actuators")?;
        self.diagnostics.validate("diagnostics")?;
        self.validate_diagnostics_cost()
    }

    /// Format version, a positive step and horizon, a whole number of at most [`MAX_STEPS`] steps.
    fn validate_time_grid(&self) -> Result<(), ScenarioError> {
        if self.schema_version != 1 {
            return Err(ScenarioError::new(
                "schema_version",
                format!("must be 1, got {}", self.schema_version),
            ));
        }
        positive("dt_s", self.dt_s)?;
        positive("horizon_s", self.horizon_s)?;
        let ratio = self.horizon_s / self.dt_s;
        if (ratio - ratio.round()).abs() > 1e-9 * ratio.abs().max(1.0) {
            return Err(ScenarioError::new(
                "horizon_s",
                format!(
                    "must be an integer multiple of dt_s = {}, got {} ({} steps)",
                    self.dt_s, self.horizon_s, ratio
                ),
            ));
        }
        if ratio.round() > MAX_STEPS as f64 {
            return Err(ScenarioError::new(
                "horizon_s",
                format!(
                    "asks for {} steps, more than the supported {MAX_STEPS}",
                    ratio.round()
                ),
            ));
        }
        Ok(())
    }

    /// The selected controller's layout has centres, and not more than the supported number.
    fn validate_layout(&self) -> Result<(), ScenarioError> {
        if self.controller.kind == ControllerKind::RkhsCustom && self.rkhs.custom.centers.is_empty()
        {
            return Err(ScenarioError::new(
                "rkhs.custom.centers",
                "controller rkhs_custom needs at least one centre, got an empty list",
            ));
        }
        let n = self.n_centers();
        if n as u64 > limits::CENTERS.max {
            return Err(ScenarioError::new(
                self.layout_path(),
                format!(
                    "{n} centres requested; at most {} are supported ({})",
                    limits::CENTERS.max,
                    limits::CENTERS.why
                ),
            ));
        }
        Ok(())
    }

    /// The §7.5 diagnostics pair every centre with every domain point: `N · (G³ + M)` is bounded
    /// by [`limits::DIAGNOSTIC_PAIRS`] (each factor is bounded on its own first).
    fn validate_diagnostics_cost(&self) -> Result<(), ScenarioError> {
        let n = self.n_centers() as u64;
        let g = u64::from(self.diagnostics.grid_per_axis);
        let m = u64::from(self.diagnostics.curve_samples);
        let points = g.saturating_pow(3).saturating_add(m);
        let pairs = n.saturating_mul(points);
        if pairs <= limits::DIAGNOSTIC_PAIRS.max {
            return Ok(());
        }
        Err(ScenarioError::new(
            "diagnostics",
            format!(
                "{n} centres × {points} domain points (grid_per_axis³ + curve_samples) = {pairs} pairs; {}",
                limits::DIAGNOSTIC_PAIRS.refusal(pairs)
            ),
        ))
    }

    /// Number of kernel centres `N` of the selected controller (0 for baseline and MRAC).
    pub fn n_centers(&self) -> usize {
        let r = &self.rkhs;
        match self.controller.kind {
            ControllerKind::Baseline | ControllerKind::Mrac => 0,
            ControllerKind::RkhsCube => (r.cube.n_per_axis as usize).saturating_pow(3),
            ControllerKind::RkhsTorus => {
                (r.torus.n_rings as usize).saturating_mul(r.torus.n_per_ring as usize)
            }
            ControllerKind::RkhsCustom => r.custom.centers.len(),
        }
    }

    /// Number of inner-loop kernel centres `N_rot` (0 unless the §20 term is enabled).
    pub fn n_centers_rot(&self) -> usize {
        self.inner_loop.rkhs.n_centers()
    }

    /// The field path of the block that defines the centres of the selected controller.
    pub fn layout_path(&self) -> &'static str {
        match self.controller.kind {
            ControllerKind::RkhsTorus => "rkhs.torus",
            ControllerKind::RkhsCustom => "rkhs.custom.centers",
            _ => "rkhs.cube",
        }
    }
}
