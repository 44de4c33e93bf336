//! The time series of a run as CSV, one row per sample, SI units in the headers.
//!
//! `e_norm` is `‖e‖` of the 6-state error (m and m/s mixed, as in SPEC §6.5); `adapt`, `adapt_rot`
//! are 1 when the outer/inner adaptation is on; `norm_*` are Frobenius norms of the gains.

use super::closed_loop::{Signals, layout};
use super::metrics::GainNorms;
use std::fmt::Write;

/// Column names, in order.
pub const COLUMNS: &[&str] = &[
    "t_s",
    "e_norm",
    "e_rot_norm_radps",
    "r_x_m",
    "r_y_m",
    "r_z_m",
    "r_ref_x_m",
    "r_ref_y_m",
    "r_ref_z_m",
    "r_user_x_m",
    "r_user_y_m",
    "r_user_z_m",
    "v_x_mps",
    "v_y_mps",
    "v_z_mps",
    "v_ref_x_mps",
    "v_ref_y_mps",
    "v_ref_z_mps",
    "v_user_x_mps",
    "v_user_y_mps",
    "v_user_z_mps",
    "roll_rad",
    "pitch_rad",
    "yaw_rad",
    "omega_x_radps",
    "omega_y_radps",
    "omega_z_radps",
    "thrust_n",
    "mu_x_n",
    "mu_y_n",
    "mu_z_n",
    "tau_x_nm",
    "tau_y_nm",
    "tau_z_nm",
    "disturbance_n",
    "adapt",
    "adapt_rot",
    "norm_kx",
    "norm_kr",
    "norm_theta",
    "norm_theta_n",
    "norm_kx_rot",
    "norm_kr_rot",
    "norm_theta_rot",
];

/// The header line (with a trailing newline).
pub fn header() -> String {
    let mut h = COLUMNS.join(",");
    h.push('\n');
    h
}

/// Appends the row of sample `(x_k, signals of F(t_k, x_k))` to `out`.
pub fn write_row(out: &mut String, x: &[f64], s: &Signals) {
    let g = GainNorms::of_state(x);
    let mut values: Vec<f64> = Vec::with_capacity(COLUMNS.len());
    values.extend([s.t_s, s.e_norm, s.e_rot_norm]);
    values.extend_from_slice(&x[layout::R..layout::R + 3]);
    values.extend_from_slice(&x[layout::R_REF..layout::R_REF + 3]);
    values.extend(s.r_user.iter());
    values.extend_from_slice(&x[layout::V..layout::V + 3]);
    values.extend_from_slice(&x[layout::V_REF..layout::V_REF + 3]);
    values.extend(s.v_user.iter());
    values.extend_from_slice(&x[layout::ETA..layout::ETA + 3]);
    values.extend_from_slice(&x[layout::OMEGA..layout::OMEGA + 3]);
    values.push(s.u1);
    values.extend(s.mu.iter());
    values.extend(s.tau.iter());
    values.push(s.disturbance_n);
    values.push(f64::from(u8::from(s.outer_adapting)));
    values.push(f64::from(u8::from(s.inner_adapting)));
    values.extend([
        g.kx,
        g.kr,
        g.theta,
        g.theta_n,
        g.kx_rot,
        g.kr_rot,
        g.theta_rot,
    ]);
    for (i, v) in values.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        // Writing to a String cannot fail.
        let _ = write!(out, "{v}");
    }
    out.push('\n');
}
