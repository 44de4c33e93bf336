//! The `disturbance` block (SPEC §4): the active waveform and the parameters of every waveform.

use super::ScenarioError;
use super::checks::{each_finite, field, finite, non_negative, positive};
use serde::{Deserialize, Serialize};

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
    /// All kinds, in the order of SPEC §4.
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

impl DisturbanceConfig {
    /// Amplitude `A` [N] of the active waveform; `None` for `none`, which has no amplitude.
    pub fn amplitude_n(&self) -> Option<f64> {
        match self.kind {
            DisturbanceKind::None => None,
            DisturbanceKind::Sine => Some(self.sine.amplitude_n),
            DisturbanceKind::Triangle => Some(self.triangle.amplitude_n),
            DisturbanceKind::Square => Some(self.square.amplitude_n),
        }
    }

    /// Sets the amplitude `A` [N] of the active waveform (nothing for `none`).
    pub fn set_amplitude_n(&mut self, amplitude_n: f64) {
        match self.kind {
            DisturbanceKind::None => {}
            DisturbanceKind::Sine => self.sine.amplitude_n = amplitude_n,
            DisturbanceKind::Triangle => self.triangle.amplitude_n = amplitude_n,
            DisturbanceKind::Square => self.square.amplitude_n = amplitude_n,
        }
    }

    /// Every number finite, periods > 0, the triangle exponent ≥ 0; `at` is the block's path.
    pub fn validate(&self, at: &str) -> Result<(), ScenarioError> {
        each_finite(&field(at, "force_axes"), &self.force_axes)?;
        each_finite(&field(at, "torque_arm_m"), &self.torque_arm_m)?;
        let sine = field(at, "sine");
        finite(&field(&sine, "amplitude_n"), self.sine.amplitude_n)?;
        finite(&field(&sine, "offset_n"), self.sine.offset_n)?;
        finite(&field(&sine, "omega_radps"), self.sine.omega_radps)?;
        let triangle = field(at, "triangle");
        finite(&field(&triangle, "amplitude_n"), self.triangle.amplitude_n)?;
        positive(&field(&triangle, "period_s"), self.triangle.period_s)?;
        non_negative(&field(&triangle, "exponent"), self.triangle.exponent)?;
        let square = field(at, "square");
        finite(&field(&square, "amplitude_n"), self.square.amplitude_n)?;
        positive(&field(&square, "half_period_s"), self.square.half_period_s)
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
