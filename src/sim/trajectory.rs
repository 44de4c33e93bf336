//! User trajectory `r_u(t)`, `v_u(t)`, `a_u(t)` and yaw `ψ_u` (SPEC §5), all analytic.

use super::scenario::{TrajectoryConfig, TrajectoryKind};
use super::trig::sin_cos;
use nalgebra::Vector3;
use std::f64::consts::TAU;

/// Position [m], velocity [m/s] and acceleration [m/s²] of the user trajectory at one time (NED).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrajectoryPoint {
    /// `r_u` [m].
    pub position_m: Vector3<f64>,
    /// `v_u = ṙ_u` [m/s].
    pub velocity_mps: Vector3<f64>,
    /// `a_u = r̈_u` [m/s²].
    pub acceleration_mps2: Vector3<f64>,
}

/// The user trajectory (SPEC eqs. 5.1–5.3).
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// Shape.
    pub kind: TrajectoryKind,
    /// `R_t` [m].
    pub radius_m: f64,
    /// `H` [m].
    pub height_m: f64,
    /// `w` [rad/s].
    pub omega_radps: f64,
    /// Point of `hover` [m].
    pub hover_point_m: Vector3<f64>,
    /// Constant yaw `ψ_u` [rad].
    pub yaw_rad: f64,
}

impl Trajectory {
    /// From the scenario block.
    pub fn from_config(c: &TrajectoryConfig) -> Self {
        Self {
            kind: c.kind,
            radius_m: c.radius_m,
            height_m: c.height_m,
            omega_radps: c.omega_radps,
            hover_point_m: c.hover_point_m.into(),
            yaw_rad: c.yaw_rad,
        }
    }

    /// Trajectory period `T_p = 2π / w` [s] (also used for `hover`, where it only sets the sampling).
    pub fn period_s(&self) -> f64 {
        TAU / self.omega_radps
    }

    /// One period sampled at `t = k T_p / segments`, `k = 0…segments` (`segments + 1` points;
    /// the last closes the curve). `segments` of 0 counts as 1.
    pub fn over_one_period(&self, segments: usize) -> impl Iterator<Item = TrajectoryPoint> + '_ {
        let period = self.period_s();
        let n = segments.max(1);
        (0..=n).map(move |k| self.at(k as f64 * period / n as f64))
    }

    /// `r_u, v_u, a_u` at `t` (SPEC eqs. 5.1–5.3).
    pub fn at(&self, t: f64) -> TrajectoryPoint {
        let (rt, h, w) = (self.radius_m, self.height_m, self.omega_radps);
        let (s, c) = sin_cos(w * t);
        match self.kind {
            TrajectoryKind::Loop => TrajectoryPoint {
                position_m: Vector3::new(rt * s, rt * (1.0 - c), -h * (1.0 - c) / 2.0),
                velocity_mps: Vector3::new(rt * w * c, rt * w * s, -h * w * s / 2.0),
                acceleration_mps2: Vector3::new(
                    -rt * w * w * s,
                    rt * w * w * c,
                    -h * w * w * c / 2.0,
                ),
            },
            TrajectoryKind::FigureEight => {
                let (s2, c2) = sin_cos(2.0 * w * t);
                TrajectoryPoint {
                    position_m: Vector3::new(rt * s, (rt / 2.0) * s2, -h * (1.0 - c) / 2.0),
                    velocity_mps: Vector3::new(rt * w * c, rt * w * c2, -h * w * s / 2.0),
                    acceleration_mps2: Vector3::new(
                        -rt * w * w * s,
                        -2.0 * rt * w * w * s2,
                        -h * w * w * c / 2.0,
                    ),
                }
            }
            TrajectoryKind::Hover => TrajectoryPoint {
                position_m: self.hover_point_m,
                velocity_mps: Vector3::zeros(),
                acceleration_mps2: Vector3::zeros(),
            },
        }
    }
}
