//! The time series of a run: its columns, defined once — name (SI unit suffix), unit, meaning and
//! how the value is read from a [`Sample`] — and written as CSV, one row per sample. The CLI's
//! `--series` file and the app's CSV export both use these columns.
//!
//! `e_norm` is `‖e‖` of the 6-state error (m and m/s mixed, as in SPEC §6.5); `adapt`, `adapt_rot`
//! are 1 when the outer/inner adaptation is on; `norm_*` are Frobenius norms of the gains. The
//! SPEC v2 columns follow: the learned disturbance `fhat_n_*` and `fhat_rot_*` of SPEC §23 (with
//! the unit suffix of this table: `fhat_n_x_n`, `fhat_rot_x_nm`) beside the injected one, the
//! delivered thrust and torque and the clamp flags of §21, and `n_centers` (§22).
//! Numbers are written in Rust's shortest round-trip form (they parse back to the same `f64`).

use super::sample::Sample;
use std::fmt::Write;

/// The unit of a column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unit {
    /// Seconds.
    Second,
    /// Metres.
    Meter,
    /// Metres per second.
    MeterPerSecond,
    /// Radians.
    Radian,
    /// Radians per second.
    RadianPerSecond,
    /// Newtons.
    Newton,
    /// Newton metres.
    NewtonMeter,
    /// `‖e‖`, which mixes metres and metres per second (SPEC §6.5).
    MixedError,
    /// 0 or 1.
    Flag,
    /// The Frobenius norm of an adaptive gain (its entries carry different units).
    GainNorm,
    /// A number of things.
    Count,
}

impl Unit {
    /// The unit's symbol (empty for flags and gain norms).
    pub fn symbol(self) -> &'static str {
        match self {
            Self::Second => "s",
            Self::Meter => "m",
            Self::MeterPerSecond => "m/s",
            Self::Radian => "rad",
            Self::RadianPerSecond => "rad/s",
            Self::Newton => "N",
            Self::NewtonMeter => "N·m",
            Self::MixedError => "m, m/s",
            Self::Flag | Self::GainNorm | Self::Count => "",
        }
    }
}

/// One column of the series.
#[derive(Debug, Clone, Copy)]
pub struct Column {
    /// Header name, with the SI unit as a suffix where it has one (`r_x_m`).
    pub name: &'static str,
    /// Unit of the values.
    pub unit: Unit,
    /// What the value is, in words.
    pub meaning: &'static str,
    /// The value of a sample (flags as 0/1).
    pub value: fn(&Sample) -> f64,
}

/// The time column `t_s`, first in every table.
pub const TIME: Column = Column {
    name: "t_s",
    unit: Unit::Second,
    meaning: "time t_k",
    value: |s| s.t_s,
};

const fn col(
    name: &'static str,
    unit: Unit,
    meaning: &'static str,
    value: fn(&Sample) -> f64,
) -> Column {
    Column {
        name,
        unit,
        meaning,
        value,
    }
}

use Unit::*;

/// The columns of one run after the time, in order.
pub const RUN_COLUMNS: &[Column] = &[
    col("e_norm", MixedError, "tracking error ‖e‖", |s| s.e_norm),
    col(
        "e_rot_norm_radps",
        RadianPerSecond,
        "rate error ‖e_ω‖",
        |s| s.e_rot_norm,
    ),
    col("r_x_m", Meter, "position r, x", |s| s.position_m.x),
    col("r_y_m", Meter, "position r, y", |s| s.position_m.y),
    col("r_z_m", Meter, "position r, z", |s| s.position_m.z),
    col("r_ref_x_m", Meter, "reference position r_ref, x", |s| {
        s.reference_position_m.x
    }),
    col("r_ref_y_m", Meter, "reference position r_ref, y", |s| {
        s.reference_position_m.y
    }),
    col("r_ref_z_m", Meter, "reference position r_ref, z", |s| {
        s.reference_position_m.z
    }),
    col("r_user_x_m", Meter, "user position r_u, x", |s| {
        s.user_position_m.x
    }),
    col("r_user_y_m", Meter, "user position r_u, y", |s| {
        s.user_position_m.y
    }),
    col("r_user_z_m", Meter, "user position r_u, z", |s| {
        s.user_position_m.z
    }),
    col("v_x_mps", MeterPerSecond, "velocity v, x", |s| {
        s.velocity_mps.x
    }),
    col("v_y_mps", MeterPerSecond, "velocity v, y", |s| {
        s.velocity_mps.y
    }),
    col("v_z_mps", MeterPerSecond, "velocity v, z", |s| {
        s.velocity_mps.z
    }),
    col(
        "v_ref_x_mps",
        MeterPerSecond,
        "reference velocity v_ref, x",
        |s| s.reference_velocity_mps.x,
    ),
    col(
        "v_ref_y_mps",
        MeterPerSecond,
        "reference velocity v_ref, y",
        |s| s.reference_velocity_mps.y,
    ),
    col(
        "v_ref_z_mps",
        MeterPerSecond,
        "reference velocity v_ref, z",
        |s| s.reference_velocity_mps.z,
    ),
    col(
        "v_user_x_mps",
        MeterPerSecond,
        "user velocity v_u, x",
        |s| s.user_velocity_mps.x,
    ),
    col(
        "v_user_y_mps",
        MeterPerSecond,
        "user velocity v_u, y",
        |s| s.user_velocity_mps.y,
    ),
    col(
        "v_user_z_mps",
        MeterPerSecond,
        "user velocity v_u, z",
        |s| s.user_velocity_mps.z,
    ),
    col("roll_rad", Radian, "roll angle φ", |s| s.euler_rad.x),
    col("pitch_rad", Radian, "pitch angle θ", |s| s.euler_rad.y),
    col("yaw_rad", Radian, "yaw angle ψ", |s| s.euler_rad.z),
    col("omega_x_radps", RadianPerSecond, "body rate ω, x", |s| {
        s.body_rates_radps.x
    }),
    col("omega_y_radps", RadianPerSecond, "body rate ω, y", |s| {
        s.body_rates_radps.y
    }),
    col("omega_z_radps", RadianPerSecond, "body rate ω, z", |s| {
        s.body_rates_radps.z
    }),
    col("thrust_n", Newton, "thrust u1", |s| s.thrust_n),
    col("mu_x_n", Newton, "virtual control μ, x", |s| {
        s.virtual_control_n.x
    }),
    col("mu_y_n", Newton, "virtual control μ, y", |s| {
        s.virtual_control_n.y
    }),
    col("mu_z_n", Newton, "virtual control μ, z", |s| {
        s.virtual_control_n.z
    }),
    col("tau_x_nm", NewtonMeter, "torque τ, x", |s| s.torque_nm.x),
    col("tau_y_nm", NewtonMeter, "torque τ, y", |s| s.torque_nm.y),
    col("tau_z_nm", NewtonMeter, "torque τ, z", |s| s.torque_nm.z),
    col("disturbance_n", Newton, "disturbance waveform f(t)", |s| {
        s.disturbance_n
    }),
    col("adapt", Flag, "outer adaptation on", |s| {
        f64::from(u8::from(s.outer_adapting))
    }),
    col("adapt_rot", Flag, "inner adaptation on", |s| {
        f64::from(u8::from(s.inner_adapting))
    }),
    col("norm_kx", GainNorm, "‖K̂_x‖_F", |s| s.gains.kx),
    col("norm_kr", GainNorm, "‖K̂_r‖_F", |s| s.gains.kr),
    col("norm_theta", GainNorm, "‖Θ̂‖_F", |s| s.gains.theta),
    col("norm_theta_n", GainNorm, "‖Θ̂_N‖_F", |s| {
        s.gains.theta_n
    }),
    col("norm_kx_rot", GainNorm, "‖K̂_x,rot‖_F", |s| {
        s.gains.kx_rot
    }),
    col("norm_kr_rot", GainNorm, "‖K̂_r,rot‖_F", |s| {
        s.gains.kr_rot
    }),
    col("norm_theta_rot", GainNorm, "‖Θ̂_rot‖_F", |s| {
        s.gains.theta_rot
    }),
    col("fhat_n_x_n", Newton, "learned force f̂_N, x", |s| {
        s.learned_force_n.x
    }),
    col("fhat_n_y_n", Newton, "learned force f̂_N, y", |s| {
        s.learned_force_n.y
    }),
    col("fhat_n_z_n", Newton, "learned force f̂_N, z", |s| {
        s.learned_force_n.z
    }),
    col(
        "fhat_rot_x_nm",
        NewtonMeter,
        "learned torque f̂_N,rot, x",
        |s| s.learned_torque_nm.x,
    ),
    col(
        "fhat_rot_y_nm",
        NewtonMeter,
        "learned torque f̂_N,rot, y",
        |s| s.learned_torque_nm.y,
    ),
    col(
        "fhat_rot_z_nm",
        NewtonMeter,
        "learned torque f̂_N,rot, z",
        |s| s.learned_torque_nm.z,
    ),
    col("f_dist_x_n", Newton, "disturbance force F_dist, x", |s| {
        s.disturbance_force_n.x
    }),
    col("f_dist_y_n", Newton, "disturbance force F_dist, y", |s| {
        s.disturbance_force_n.y
    }),
    col("f_dist_z_n", Newton, "disturbance force F_dist, z", |s| {
        s.disturbance_force_n.z
    }),
    col(
        "tau_dist_x_nm",
        NewtonMeter,
        "disturbance torque τ_dist, x",
        |s| s.disturbance_torque_nm.x,
    ),
    col(
        "tau_dist_y_nm",
        NewtonMeter,
        "disturbance torque τ_dist, y",
        |s| s.disturbance_torque_nm.y,
    ),
    col(
        "tau_dist_z_nm",
        NewtonMeter,
        "disturbance torque τ_dist, z",
        |s| s.disturbance_torque_nm.z,
    ),
    col("thrust_applied_n", Newton, "delivered thrust u1_sat", |s| {
        s.thrust_applied_n
    }),
    col(
        "tau_applied_x_nm",
        NewtonMeter,
        "delivered torque τ_sat, x",
        |s| s.torque_applied_nm.x,
    ),
    col(
        "tau_applied_y_nm",
        NewtonMeter,
        "delivered torque τ_sat, y",
        |s| s.torque_applied_nm.y,
    ),
    col(
        "tau_applied_z_nm",
        NewtonMeter,
        "delivered torque τ_sat, z",
        |s| s.torque_applied_nm.z,
    ),
    col("thrust_saturated", Flag, "thrust clamp active", |s| {
        f64::from(u8::from(s.thrust_saturated))
    }),
    col("torque_saturated", Flag, "torque clamp active", |s| {
        f64::from(u8::from(s.torque_saturated))
    }),
    col("n_centers", Count, "kernel centres N", |s| {
        s.n_centers as f64
    }),
    col("norm_theta_n_rot", GainNorm, "‖Θ̂_N,rot‖_F", |s| {
        s.gains.theta_n_rot
    }),
];

/// The columns of a single-run table: [`TIME`], then [`RUN_COLUMNS`].
pub fn columns() -> impl Iterator<Item = &'static Column> {
    std::iter::once(&TIME).chain(RUN_COLUMNS)
}

/// The header names of a single-run table, in order.
pub fn column_names() -> Vec<&'static str> {
    columns().map(|c| c.name).collect()
}

/// The header line of a single-run table (with a trailing newline).
pub fn header() -> String {
    let mut h = column_names().join(",");
    h.push('\n');
    h
}

/// Appends the row of `sample` to a single-run table.
pub fn write_row(out: &mut String, sample: &Sample) {
    // Writing to a String cannot fail.
    let _ = write!(out, "{}", (TIME.value)(sample));
    write_run_cells(out, sample);
    out.push('\n');
}

/// Appends `,value` for every [`RUN_COLUMNS`] entry of `sample` (a run's part of a row).
pub fn write_run_cells(out: &mut String, sample: &Sample) {
    for c in RUN_COLUMNS {
        // Writing to a String cannot fail.
        let _ = write!(out, ",{}", (c.value)(sample));
    }
}
