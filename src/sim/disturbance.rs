//! Disturbance force and torque (SPEC §4).
//!
//! A scalar waveform `f(t)` [N] is applied along the force axes `a_F` (4.1) and, through the torque
//! arm `a_τ` [m], as a body torque (4.2).

use super::scenario::{DisturbanceConfig, DisturbanceKind};
use nalgebra::Vector3;

/// The scalar waveform `f(t)` [N] (SPEC eqs. 4.3–4.6), typed from [`DisturbanceConfig`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Waveform {
    /// `f = 0` (4.3).
    None,
    /// `f = A sin(Ω t) + f0` (4.4).
    Sine {
        /// `A` [N].
        amplitude_n: f64,
        /// `Ω` [rad/s].
        omega_radps: f64,
        /// `f0` [N].
        offset_n: f64,
    },
    /// `f = A w(t,T)^p`, `w(t,T) = 2 |t/T − floor(t/T + 0.5)|` (4.5); `0^p = 0`.
    Triangle {
        /// `A` [N].
        amplitude_n: f64,
        /// `T` [s].
        period_s: f64,
        /// `p` [–].
        exponent: f64,
    },
    /// `f = A (floor(t/h) mod 2)` (4.6): 0 on `[0,h)`, `A` on `[h,2h)`, …
    Square {
        /// `A` [N].
        amplitude_n: f64,
        /// `h` [s].
        half_period_s: f64,
    },
}

impl Waveform {
    /// `f(t)` [N].
    pub fn value(&self, t: f64) -> f64 {
        match *self {
            Self::None => 0.0,
            Self::Sine {
                amplitude_n,
                omega_radps,
                offset_n,
            } => amplitude_n * (omega_radps * t).sin() + offset_n,
            Self::Triangle {
                amplitude_n,
                period_s,
                exponent,
            } => {
                let phase = t / period_s;
                let w = 2.0 * (phase - (phase + 0.5).floor()).abs();
                if w == 0.0 {
                    0.0
                } else {
                    amplitude_n * w.powf(exponent)
                }
            }
            Self::Square {
                amplitude_n,
                half_period_s,
            } => amplitude_n * (t / half_period_s).floor().rem_euclid(2.0),
        }
    }
}

/// Disturbance model: waveform and its force/torque directions (SPEC §4).
#[derive(Debug, Clone, PartialEq)]
pub struct Disturbance {
    /// `f(t)`.
    pub waveform: Waveform,
    /// `a_F` [–]: `F_dist = f a_F` (4.1).
    pub force_axes: Vector3<f64>,
    /// `a_τ` [m]: `τ_dist = f a_τ` (4.2).
    pub torque_arm_m: Vector3<f64>,
}

impl Disturbance {
    /// The active waveform of the scenario block.
    pub fn from_config(c: &DisturbanceConfig) -> Self {
        let waveform = match c.kind {
            DisturbanceKind::None => Waveform::None,
            DisturbanceKind::Sine => Waveform::Sine {
                amplitude_n: c.sine.amplitude_n,
                omega_radps: c.sine.omega_radps,
                offset_n: c.sine.offset_n,
            },
            DisturbanceKind::Triangle => Waveform::Triangle {
                amplitude_n: c.triangle.amplitude_n,
                period_s: c.triangle.period_s,
                exponent: c.triangle.exponent,
            },
            DisturbanceKind::Square => Waveform::Square {
                amplitude_n: c.square.amplitude_n,
                half_period_s: c.square.half_period_s,
            },
        };
        Self {
            waveform,
            force_axes: c.force_axes.into(),
            torque_arm_m: c.torque_arm_m.into(),
        }
    }

    /// `(f, F_dist, τ_dist)` at `t`: scalar [N], force [N] (inertial), torque [N·m] (body).
    pub fn at(&self, t: f64) -> (f64, Vector3<f64>, Vector3<f64>) {
        let f = self.waveform.value(t);
        (f, self.force_axes * f, self.torque_arm_m * f)
    }
}
