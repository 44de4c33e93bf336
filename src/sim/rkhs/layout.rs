//! Centre layouts of the kernel term: cube lattice (7.4), torus around the user velocity curve
//! (7.5)–(7.6) and free-form centres (§7.3b).

use crate::scenario::{ControllerKind, CubeConfig, Scenario, TorusConfig};
use crate::trajectory::Trajectory;
use nalgebra::Vector3;
use std::f64::consts::TAU;

/// Cube lattice: `ξ_{(i·n + j)·n + k} = c + s·[i − o, j − o, k − o]`, `o = (n − 1)/2`
/// (SPEC eq. 7.4); x slowest, z fastest.
pub fn cube_centers(c: &CubeConfig) -> Vec<Vector3<f64>> {
    let n = c.n_per_axis as usize;
    let o = (n as f64 - 1.0) / 2.0;
    let centre = Vector3::from(c.center);
    let mut out = Vec::with_capacity(n * n * n);
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                let offset = Vector3::new(i as f64 - o, j as f64 - o, k as f64 - o);
                out.push(centre + offset * c.spacing);
            }
        }
    }
    out
}

/// One ring of the torus layout (SPEC §7.3).
#[derive(Debug, Clone, PartialEq)]
pub struct TorusRing {
    /// `τ_j = j T_p / n_r` [s].
    pub tau_s: f64,
    /// Ring centre `v_u(τ_j)` [m/s].
    pub center_mps: Vector3<f64>,
    /// Tangent of the velocity curve, `a_u(τ_j)` (not normalised) [m/s²].
    pub tangent: Vector3<f64>,
    /// First unit vector of the normal plane (7.5).
    pub e1: Vector3<f64>,
    /// Second unit vector of the normal plane, `t̂ × e1` (7.5).
    pub e2: Vector3<f64>,
}

/// Normal-plane basis of (7.5): x–y plane if `‖a‖ < 1e−9`, otherwise the unit axis where `|t̂|` is
/// smallest (lowest index on ties) made orthogonal to `t̂`, and `t̂ × e1`.
pub fn normal_plane(tangent: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let norm = tangent.norm();
    if norm < 1e-9 {
        return (Vector3::x(), Vector3::y());
    }
    let t = tangent / norm;
    let mut i_star = 0;
    for i in 1..3 {
        if t[i].abs() < t[i_star].abs() {
            i_star = i;
        }
    }
    let mut u = Vector3::zeros();
    u[i_star] = 1.0;
    let d = u - t * t[i_star];
    let e1 = d / d.norm();
    let e2 = t.cross(&e1);
    (e1, e2)
}

/// Rings of the torus layout on the user velocity curve (SPEC §7.3).
pub fn torus_rings(c: &TorusConfig, trajectory: &Trajectory) -> Vec<TorusRing> {
    let n_r = c.n_rings as usize;
    let period = trajectory.period_s();
    (0..n_r)
        .map(|j| {
            let tau_s = j as f64 * period / n_r as f64;
            let p = trajectory.at(tau_s);
            let (e1, e2) = normal_plane(&p.acceleration_mps2);
            TorusRing {
                tau_s,
                center_mps: p.velocity_mps,
                tangent: p.acceleration_mps2,
                e1,
                e2,
            }
        })
        .collect()
}

/// Torus centres `ξ_{j·n_c + q} = v_u(τ_j) + r_t (cos β_q e1 + sin β_q e2)`, `β_q = 2πq/n_c`
/// (SPEC eq. 7.6).
pub fn torus_centers(c: &TorusConfig, trajectory: &Trajectory) -> Vec<Vector3<f64>> {
    let n_c = c.n_per_ring as usize;
    torus_rings(c, trajectory)
        .iter()
        .flat_map(|ring| {
            (0..n_c).map(move |q| {
                let beta = TAU * q as f64 / n_c as f64;
                let (s, co) = beta.sin_cos();
                ring.center_mps + (ring.e1 * co + ring.e2 * s) * c.radius
            })
        })
        .collect()
}

/// The centres `ξ_1 … ξ_N` of the scenario's controller (empty for baseline and MRAC).
pub fn centers(scenario: &Scenario) -> Vec<Vector3<f64>> {
    let r = &scenario.rkhs;
    match scenario.controller.kind {
        ControllerKind::Baseline | ControllerKind::Mrac => Vec::new(),
        ControllerKind::RkhsCube => cube_centers(&r.cube),
        ControllerKind::RkhsTorus => {
            torus_centers(&r.torus, &Trajectory::from_config(&scenario.trajectory))
        }
        ControllerKind::RkhsCustom => r.custom.centers.iter().map(|&c| c.into()).collect(),
    }
}
