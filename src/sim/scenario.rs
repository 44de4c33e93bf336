//! Scenario file (SPEC §12) with the parameter defaults of SPEC §14.
//!
//! Every field is optional: a missing field takes its §14 default, an unknown field is an error. The
//! structs mirror the JSON one to one (snake_case names, SI units in the names), so a scenario
//! serialises back to a complete file. Parsing never panics: [`Scenario::from_json`] returns a
//! [`ScenarioError`] whose message starts with the field path, e.g.
//! `rkhs.length_scale: must be > 0, got -1`.
//!
//! Where SPEC.md is silent the choices are:
//! * `disturbance.kind` defaults to `sine` and `controller.kind` to `rkhs_cube` (the §12 example);
//!   `name` defaults to `"default"`.
//! * Physical parameters that divide (masses, inertias, filter frequencies, `kp`, `kd`, `ki`,
//!   `kp_rate`, `q_diag`) must be > 0; rates γ, gains `kp_attitude`, `ki_rate`, dead zones,
//!   damping ratios must be ≥ 0; `horizon_s` must be > 0 and at most [`MAX_STEPS`] steps.
//! * The outer reference model must be Hurwitz (`kd·kp > ki`), otherwise the Lyapunov matrix of
//!   (6.9) is not positive definite and the adaptive laws have no meaning.

use serde::{Deserialize, Serialize};
use std::fmt;

/// Largest number of integration steps a scenario may ask for (`horizon_s / dt_s`).
pub const MAX_STEPS: u64 = 100_000_000;

/// A scenario that failed to parse or validate: the field path and what is wrong with it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ScenarioError {
    /// Dotted field path (`rkhs.cube.spacing`, `rkhs.custom.centers[2]`); `.` for the whole file.
    pub path: String,
    /// What is wrong, in words (`must be > 0, got -1`).
    pub message: String,
}

impl ScenarioError {
    /// An error at `path`.
    pub fn new(path: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            path: path.into(),
            message: message.into(),
        }
    }
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.path, self.message)
    }
}

impl std::error::Error for ScenarioError {}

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
    /// Kernel term parameters (SPEC §7).
    pub rkhs: RkhsConfig,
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
            diagnostics: DiagnosticsConfig::default(),
        }
    }
}

/// Plant parameters (SPEC §3, §14).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlantConfig {
    /// Mass `m` [kg] (1.0).
    pub mass_kg: f64,
    /// Gravity `g` [m/s²] (9.81), along +z (NED).
    pub gravity_mps2: f64,
    /// Air density `ρ` [kg/m³] (1.225).
    pub air_density_kgpm3: f64,
    /// Reference area `S` [m²] (0.07).
    pub reference_area_m2: f64,
    /// Drag coefficients `c_D` per inertial axis [–] (0.001 each).
    pub drag_coefficients: [f64; 3],
    /// Principal inertias `I_x, I_y, I_z` [kg·m²].
    pub inertia_kgm2: [f64; 3],
}

impl Default for PlantConfig {
    fn default() -> Self {
        Self {
            mass_kg: 1.0,
            gravity_mps2: 9.81,
            air_density_kgpm3: 1.225,
            reference_area_m2: 0.07,
            drag_coefficients: [0.001; 3],
            inertia_kgm2: [2.27199e-2, 2.20204e-2, 1.61469e-2],
        }
    }
}

/// Shape of the user trajectory (SPEC §5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum TrajectoryKind {
    /// Tilted circle (5.1).
    #[default]
    Loop,
    /// Lemniscate (5.2).
    FigureEight,
    /// Fixed point (5.3).
    Hover,
}

/// User trajectory parameters (SPEC §5).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TrajectoryConfig {
    /// Shape (`loop`).
    pub kind: TrajectoryKind,
    /// Radius `R_t` [m] (0.4).
    pub radius_m: f64,
    /// Height `H` [m] (0.4).
    pub height_m: f64,
    /// Angular rate `w` [rad/s] (1); the period is `2π/w`.
    pub omega_radps: f64,
    /// Hover point [m] (origin), for `hover`.
    pub hover_point_m: [f64; 3],
    /// Constant yaw command `ψ_u` [rad] (0).
    pub yaw_rad: f64,
}

impl Default for TrajectoryConfig {
    fn default() -> Self {
        Self {
            kind: TrajectoryKind::Loop,
            radius_m: 0.4,
            height_m: 0.4,
            omega_radps: 1.0,
            hover_point_m: [0.0; 3],
            yaw_rad: 0.0,
        }
    }
}

/// Disturbance waveform (SPEC §4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum DisturbanceKind {
    /// `f = 0` (4.3).
    None,
    /// Smooth: `A sin(Ωt) + f0` (4.4).
    #[default]
    Sine,
    /// Continuous, not differentiable (4.5).
    Triangle,
    /// Discontinuous (4.6).
    Square,
}

impl DisturbanceKind {
    /// All kinds, in menu order.
    pub const ALL: [Self; 4] = [Self::None, Self::Sine, Self::Triangle, Self::Square];

    /// The JSON spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::None => "none",
            Self::Sine => "sine",
            Self::Triangle => "triangle",
            Self::Square => "square",
        }
    }
}

/// Disturbance parameters (SPEC §4). All waveform blocks are kept so the kind can be switched.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DisturbanceConfig {
    /// Active waveform (`sine`).
    pub kind: DisturbanceKind,
    /// Force direction `a_F` (4.1) [–] (`[1,1,1]`).
    pub force_axes: [f64; 3],
    /// Torque arm `a_τ` (4.2) [m] (`[0,0,0]`).
    pub torque_arm_m: [f64; 3],
    /// Parameters of `sine`.
    pub sine: SineConfig,
    /// Parameters of `triangle`.
    pub triangle: TriangleConfig,
    /// Parameters of `square`.
    pub square: SquareConfig,
}

impl Default for DisturbanceConfig {
    fn default() -> Self {
        Self {
            kind: DisturbanceKind::Sine,
            force_axes: [1.0; 3],
            torque_arm_m: [0.0; 3],
            sine: SineConfig::default(),
            triangle: TriangleConfig::default(),
            square: SquareConfig::default(),
        }
    }
}

/// `f = A sin(Ωt) + f0` (4.4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SineConfig {
    /// `A` [N] (0.3).
    pub amplitude_n: f64,
    /// `f0` [N] (0.3).
    pub offset_n: f64,
    /// `Ω` [rad/s] (1).
    pub omega_radps: f64,
}

impl Default for SineConfig {
    fn default() -> Self {
        Self {
            amplitude_n: 0.3,
            offset_n: 0.3,
            omega_radps: 1.0,
        }
    }
}

/// `f = A w(t,T)^p` (4.5).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TriangleConfig {
    /// `A` [N] (0.6).
    pub amplitude_n: f64,
    /// `T` [s] (8π/5).
    pub period_s: f64,
    /// `p` [–] (0.2).
    pub exponent: f64,
}

impl Default for TriangleConfig {
    fn default() -> Self {
        Self {
            amplitude_n: 0.6,
            period_s: 8.0 * std::f64::consts::PI / 5.0,
            exponent: 0.2,
        }
    }
}

/// `f = A (floor(t/h) mod 2)` (4.6).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SquareConfig {
    /// `A` [N] (0.6).
    pub amplitude_n: f64,
    /// `h` [s] (π/2).
    pub half_period_s: f64,
}

impl Default for SquareConfig {
    fn default() -> Self {
        Self {
            amplitude_n: 0.6,
            half_period_s: std::f64::consts::FRAC_PI_2,
        }
    }
}

/// Outer-loop parameters (SPEC §6, §14).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct OuterLoopConfig {
    /// `m_est` [kg] (1.0).
    pub mass_estimate_kg: f64,
    /// `ρ_est` [kg/m³] (1.23).
    pub air_density_estimate_kgpm3: f64,
    /// `c_D,est` [–].
    pub drag_coefficients_estimate: [f64; 3],
    /// `k_p` [1/s²] (8).
    pub kp: f64,
    /// `k_d` [1/s] (8).
    pub kd: f64,
    /// `k_i` [1/s³] (8).
    pub ki: f64,
    /// Diagonal of `Q` in (6.9), order `r, v` (`4e-3·[1,1,20,1,1,20]`).
    pub q_diag: [f64; 6],
    /// `γ_x` (1e3).
    pub gamma_x: f64,
    /// `γ_r` (3e2).
    pub gamma_r: f64,
    /// `γ_θ` (1e3).
    pub gamma_theta: f64,
    /// Dead-zone width `d` on `‖e‖` (0.2; mixed m and m/s).
    pub dead_zone: f64,
}

impl Default for OuterLoopConfig {
    fn default() -> Self {
        Self {
            mass_estimate_kg: 1.0,
            air_density_estimate_kgpm3: 1.23,
            drag_coefficients_estimate: [0.0013, 0.0008, 0.0011],
            kp: 8.0,
            kd: 8.0,
            ki: 8.0,
            q_diag: [4e-3, 4e-3, 8e-2, 4e-3, 4e-3, 8e-2],
            gamma_x: 1e3,
            gamma_r: 3e2,
            gamma_theta: 1e3,
            dead_zone: 0.2,
        }
    }
}

/// Second-order command filter (9.1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FilterConfig {
    /// Natural frequency `ω_f` [rad/s] (40).
    pub omega_radps: f64,
    /// Damping ratio `ζ_f` [–] (1).
    pub zeta: f64,
}

impl Default for FilterConfig {
    fn default() -> Self {
        Self {
            omega_radps: 40.0,
            zeta: 1.0,
        }
    }
}

/// Inner-loop parameters (SPEC §9, §14).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct InnerLoopConfig {
    /// `I_est` [kg·m²].
    pub inertia_estimate_kgm2: [f64; 3],
    /// `k_η` [1/s] (10).
    pub kp_attitude: f64,
    /// `k_ω` [1/s] (10).
    pub kp_rate: f64,
    /// `k_iω` [1/s²] (10).
    pub ki_rate: f64,
    /// Diagonal of `Q_rot` (`[1,1,1]`).
    pub q_diag: [f64; 3],
    /// `γ_x,rot` (5e2).
    pub gamma_x: f64,
    /// `γ_r,rot` (1e3).
    pub gamma_r: f64,
    /// `γ_θ,rot` (5e2).
    pub gamma_theta: f64,
    /// Dead-zone width `d_rot` on `‖e_ω‖` [rad/s] (0.1).
    pub dead_zone: f64,
    /// Filter of `η_d`.
    pub attitude_filter: FilterConfig,
    /// Filter of `ω_cmd`.
    pub rate_filter: FilterConfig,
}

impl Default for InnerLoopConfig {
    fn default() -> Self {
        Self {
            inertia_estimate_kgm2: [2.33e-2, 2.25e-2, 1.60e-2],
            kp_attitude: 10.0,
            kp_rate: 10.0,
            ki_rate: 10.0,
            q_diag: [1.0; 3],
            gamma_x: 5e2,
            gamma_r: 1e3,
            gamma_theta: 5e2,
            dead_zone: 0.1,
            attitude_filter: FilterConfig::default(),
            rate_filter: FilterConfig::default(),
        }
    }
}

/// Which controller flies the vehicle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ControllerKind {
    /// Fixed-gain baseline only, no adaptation.
    Baseline,
    /// Robust MRAC (6.7) without the kernel term.
    Mrac,
    /// MRAC + RKHS term with the cube lattice (7.4).
    #[default]
    RkhsCube,
    /// MRAC + RKHS term with the torus around the velocity curve (7.6).
    RkhsTorus,
    /// MRAC + RKHS term with free-form centres (§7.3b).
    RkhsCustom,
}

impl ControllerKind {
    /// All kinds, in menu order.
    pub const ALL: [Self; 5] = [
        Self::Baseline,
        Self::Mrac,
        Self::RkhsCube,
        Self::RkhsTorus,
        Self::RkhsCustom,
    ];

    /// The JSON spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Baseline => "baseline",
            Self::Mrac => "mrac",
            Self::RkhsCube => "rkhs_cube",
            Self::RkhsTorus => "rkhs_torus",
            Self::RkhsCustom => "rkhs_custom",
        }
    }

    /// Whether the controller has the kernel term `Θ̂_N^T k(v)`.
    pub fn is_rkhs(self) -> bool {
        matches!(self, Self::RkhsCube | Self::RkhsTorus | Self::RkhsCustom)
    }

    /// Whether any adaptive law runs.
    pub fn adapts(self) -> bool {
        self != Self::Baseline
    }
}

/// Controller selection.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct ControllerConfig {
    /// `rkhs_cube` unless given.
    pub kind: ControllerKind,
}

/// Kernel term parameters (SPEC §7, §14).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RkhsConfig {
    /// Adaptation rate `γ_N` (1e5).
    pub gamma: f64,
    /// Kernel length scale `ℓ` [m/s] (0.8).
    pub length_scale: f64,
    /// Cube lattice (7.4).
    pub cube: CubeConfig,
    /// Torus around the velocity curve (7.5)-(7.6).
    pub torus: TorusConfig,
    /// Free-form centres (§7.3b).
    pub custom: CustomConfig,
}

impl Default for RkhsConfig {
    fn default() -> Self {
        Self {
            gamma: 1e5,
            length_scale: 0.8,
            cube: CubeConfig::default(),
            torus: TorusConfig::default(),
            custom: CustomConfig::default(),
        }
    }
}

/// Cube lattice of `n³` centres (7.4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CubeConfig {
    /// Centres per axis `n` (3).
    pub n_per_axis: u32,
    /// Lattice spacing `s` [m/s] (0.4).
    pub spacing: f64,
    /// Lattice centre `c` [m/s] (origin).
    pub center: [f64; 3],
}

impl Default for CubeConfig {
    fn default() -> Self {
        Self {
            n_per_axis: 3,
            spacing: 0.4,
            center: [0.0; 3],
        }
    }
}

/// Rings of centres around the user velocity curve (7.5)-(7.6).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TorusConfig {
    /// Rings `n_r` (9), equally spaced in time over one period.
    pub n_rings: u32,
    /// Centres per ring `n_c` (3).
    pub n_per_ring: u32,
    /// Ring radius `r_t` [m/s] (0.05).
    pub radius: f64,
}

impl Default for TorusConfig {
    fn default() -> Self {
        Self {
            n_rings: 9,
            n_per_ring: 3,
            radius: 0.05,
        }
    }
}

/// Free-form centre list (§7.3b).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct CustomConfig {
    /// Centres `ξ_i` [m/s].
    pub centers: Vec<[f64; 3]>,
}

/// Domain sampling for the §7.5 diagnostics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DiagnosticsConfig {
    /// Grid points per axis `G` (21).
    pub grid_per_axis: u32,
    /// Samples of the velocity curve `M` (360).
    pub curve_samples: u32,
}

impl Default for DiagnosticsConfig {
    fn default() -> Self {
        Self {
            grid_per_axis: 21,
            curve_samples: 360,
        }
    }
}

impl Scenario {
    /// Parses and validates a scenario file (SPEC §12).
    pub fn from_json(text: &str) -> Result<Self, ScenarioError> {
        let mut de = serde_json::Deserializer::from_str(text);
        let scenario: Scenario = serde_path_to_error::deserialize(&mut de).map_err(|e| {
            // serde_path_to_error writes "?" where no field is known (syntax errors).
            let path = match e.path().to_string() {
                p if p == "?" => ".".to_owned(),
                p => p,
            };
            let mut message = strip_location(&e.inner().to_string());
            // A fixed-length array given too many elements surfaces as "trailing characters".
            if path != "." && message.starts_with("trailing characters") {
                message = message.replacen(
                    "trailing characters",
                    "invalid length: too many elements for a fixed-length array",
                    1,
                );
            }
            ScenarioError::new(path, message)
        })?;
        de.end()
            .map_err(|e| ScenarioError::new(".", strip_location(&e.to_string())))?;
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

    /// Checks the §12 rules (and the documented extras); the error names the field.
    pub fn validate(&self) -> Result<(), ScenarioError> {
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

        let p = &self.plant;
        positive("plant.mass_kg", p.mass_kg)?;
        finite("plant.gravity_mps2", p.gravity_mps2)?;
        non_negative("plant.air_density_kgpm3", p.air_density_kgpm3)?;
        non_negative("plant.reference_area_m2", p.reference_area_m2)?;
        each_non_negative("plant.drag_coefficients", &p.drag_coefficients)?;
        each_positive("plant.inertia_kgm2", &p.inertia_kgm2)?;

        let t = &self.trajectory;
        finite("trajectory.radius_m", t.radius_m)?;
        finite("trajectory.height_m", t.height_m)?;
        positive("trajectory.omega_radps", t.omega_radps)?;
        each_finite("trajectory.hover_point_m", &t.hover_point_m)?;
        finite("trajectory.yaw_rad", t.yaw_rad)?;

        let d = &self.disturbance;
        each_finite("disturbance.force_axes", &d.force_axes)?;
        each_finite("disturbance.torque_arm_m", &d.torque_arm_m)?;
        finite("disturbance.sine.amplitude_n", d.sine.amplitude_n)?;
        finite("disturbance.sine.offset_n", d.sine.offset_n)?;
        finite("disturbance.sine.omega_radps", d.sine.omega_radps)?;
        finite("disturbance.triangle.amplitude_n", d.triangle.amplitude_n)?;
        positive("disturbance.triangle.period_s", d.triangle.period_s)?;
        non_negative("disturbance.triangle.exponent", d.triangle.exponent)?;
        finite("disturbance.square.amplitude_n", d.square.amplitude_n)?;
        positive("disturbance.square.half_period_s", d.square.half_period_s)?;

        let o = &self.outer_loop;
        positive("outer_loop.mass_estimate_kg", o.mass_estimate_kg)?;
        non_negative(
            "outer_loop.air_density_estimate_kgpm3",
            o.air_density_estimate_kgpm3,
        )?;
        each_non_negative(
            "outer_loop.drag_coefficients_estimate",
            &o.drag_coefficients_estimate,
        )?;
        positive("outer_loop.kp", o.kp)?;
        positive("outer_loop.kd", o.kd)?;
        positive("outer_loop.ki", o.ki)?;
        if o.kd * o.kp <= o.ki {
            return Err(ScenarioError::new(
                "outer_loop.ki",
                format!(
                    "the reference model s³ + kd s² + kp s + ki is not Hurwitz: need kd·kp > ki, got {}·{} ≤ {}",
                    o.kd, o.kp, o.ki
                ),
            ));
        }
        each_positive("outer_loop.q_diag", &o.q_diag)?;
        non_negative("outer_loop.gamma_x", o.gamma_x)?;
        non_negative("outer_loop.gamma_r", o.gamma_r)?;
        non_negative("outer_loop.gamma_theta", o.gamma_theta)?;
        non_negative("outer_loop.dead_zone", o.dead_zone)?;

        let i = &self.inner_loop;
        each_positive("inner_loop.inertia_estimate_kgm2", &i.inertia_estimate_kgm2)?;
        non_negative("inner_loop.kp_attitude", i.kp_attitude)?;
        positive("inner_loop.kp_rate", i.kp_rate)?;
        non_negative("inner_loop.ki_rate", i.ki_rate)?;
        each_positive("inner_loop.q_diag", &i.q_diag)?;
        non_negative("inner_loop.gamma_x", i.gamma_x)?;
        non_negative("inner_loop.gamma_r", i.gamma_r)?;
        non_negative("inner_loop.gamma_theta", i.gamma_theta)?;
        non_negative("inner_loop.dead_zone", i.dead_zone)?;
        positive(
            "inner_loop.attitude_filter.omega_radps",
            i.attitude_filter.omega_radps,
        )?;
        non_negative("inner_loop.attitude_filter.zeta", i.attitude_filter.zeta)?;
        positive(
            "inner_loop.rate_filter.omega_radps",
            i.rate_filter.omega_radps,
        )?;
        non_negative("inner_loop.rate_filter.zeta", i.rate_filter.zeta)?;

        let r = &self.rkhs;
        non_negative("rkhs.gamma", r.gamma)?;
        positive("rkhs.length_scale", r.length_scale)?;
        positive("rkhs.cube.spacing", r.cube.spacing)?;
        at_least_one("rkhs.cube.n_per_axis", r.cube.n_per_axis)?;
        each_finite("rkhs.cube.center", &r.cube.center)?;
        at_least_one("rkhs.torus.n_rings", r.torus.n_rings)?;
        at_least_one("rkhs.torus.n_per_ring", r.torus.n_per_ring)?;
        non_negative("rkhs.torus.radius", r.torus.radius)?;
        for (k, centre) in r.custom.centers.iter().enumerate() {
            each_finite(&format!("rkhs.custom.centers[{k}]"), centre)?;
        }
        if self.controller.kind == ControllerKind::RkhsCustom && r.custom.centers.is_empty() {
            return Err(ScenarioError::new(
                "rkhs.custom.centers",
                "controller rkhs_custom needs at least one centre, got an empty list",
            ));
        }
        let n = self.n_centers();
        if n > super::rkhs::MAX_CENTERS {
            return Err(ScenarioError::new(
                self.layout_path(),
                format!(
                    "{n} centres requested; at most {} are supported (the Gram inverse is dense)",
                    super::rkhs::MAX_CENTERS
                ),
            ));
        }

        at_least_one("diagnostics.grid_per_axis", self.diagnostics.grid_per_axis)?;
        at_least_one("diagnostics.curve_samples", self.diagnostics.curve_samples)?;
        Ok(())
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

    /// The field path of the block that defines the centres of the selected controller.
    pub fn layout_path(&self) -> &'static str {
        match self.controller.kind {
            ControllerKind::RkhsTorus => "rkhs.torus",
            ControllerKind::RkhsCustom => "rkhs.custom.centers",
            _ => "rkhs.cube",
        }
    }
}

/// Writes a partial scenario document `delta` over `base`: objects merge field by field
/// (recursively), anything else replaces. A field `base` lacks is kept, so that re-parsing with
/// [`Scenario::from_json`] reports it by path instead of dropping it silently.
pub fn merge_json(base: &mut serde_json::Value, delta: serde_json::Value) {
    use serde_json::Value;
    match (base, delta) {
        (Value::Object(b), Value::Object(d)) => {
            for (k, v) in d {
                match b.get_mut(&k) {
                    Some(slot) => merge_json(slot, v),
                    None => {
                        b.insert(k, v);
                    }
                }
            }
        }
        (slot, d) => *slot = d,
    }
}

/// serde_json appends " at line L column C"; the field path says more, so keep the location short.
fn strip_location(message: &str) -> String {
    match message.rfind(" at line ") {
        Some(pos) => format!(
            "{} ({})",
            &message[..pos],
            message[pos + 4..].replace(" column", ", column")
        ),
        None => message.to_owned(),
    }
}

// Helpers that turn a failed bound into a field-path error.
fn finite(path: &str, x: f64) -> Result<(), ScenarioError> {
    if x.is_finite() {
        Ok(())
    } else {
        Err(ScenarioError::new(path, format!("must be finite, got {x}")))
    }
}

fn positive(path: &str, x: f64) -> Result<(), ScenarioError> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(ScenarioError::new(path, format!("must be > 0, got {x}")))
    }
}

fn non_negative(path: &str, x: f64) -> Result<(), ScenarioError> {
    if x.is_finite() && x >= 0.0 {
        Ok(())
    } else {
        Err(ScenarioError::new(path, format!("must be ≥ 0, got {x}")))
    }
}

fn at_least_one(path: &str, n: u32) -> Result<(), ScenarioError> {
    if n >= 1 {
        Ok(())
    } else {
        Err(ScenarioError::new(path, format!("must be ≥ 1, got {n}")))
    }
}

fn each_finite(path: &str, xs: &[f64]) -> Result<(), ScenarioError> {
    xs.iter()
        .enumerate()
        .try_for_each(|(k, &x)| finite(&format!("{path}[{k}]"), x))
}

fn each_positive(path: &str, xs: &[f64]) -> Result<(), ScenarioError> {
    xs.iter()
        .enumerate()
        .try_for_each(|(k, &x)| positive(&format!("{path}[{k}]"), x))
}

fn each_non_negative(path: &str, xs: &[f64]) -> Result<(), ScenarioError> {
    xs.iter()
        .enumerate()
        .try_for_each(|(k, &x)| non_negative(&format!("{path}[{k}]"), x))
}
