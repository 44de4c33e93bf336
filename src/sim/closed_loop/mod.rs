//! The closed loop: the model built from a scenario and the right-hand side `ẋ = F(t, x)`
//! (SPEC §10.2); the state layout (SPEC §10.1) is in [`layout`], the signals of one evaluation in
//! [`Signals`].
//!
//! [`ClosedLoop::derivative`] is a pure function of `(t, x)` and the model; nothing is held between
//! calls except scratch buffers in a [`Workspace`]. It also returns the algebraic [`Signals`] of the
//! evaluation (μ, u1, η_d, τ, …), which the metrics and the history record.

pub mod layout;
mod signals;

pub use layout::{Block, StateLayout};
pub use signals::Signals;

use super::disturbance::Disturbance;
use super::inner_loop::{InnerLoop, gyroscopic_regressor};
use super::integrator::ZeroBlocks;
use super::kinematics::EulerTrig;
use super::outer_loop::OuterLoop;
use super::plant::Plant;
use super::rkhs::gram::GramError;
use super::rkhs::{ActiveCenter, RkhsTerm};
use super::scenario::{ControllerKind, Scenario, ScenarioError};
use super::thrust;
use super::trajectory::Trajectory;
use nalgebra::{Vector3, Vector6};
use std::ops::Range;

/// Scratch buffers for [`ClosedLoop::derivative`] (no allocation per call).
#[derive(Debug, Clone, Default)]
pub struct Workspace {
    /// Nonzero entries of `k(v)` of the last evaluation.
    pub active: Vec<ActiveCenter>,
    /// `K⁻¹ k(v)` of the last evaluation with the dead zone open.
    pub weights: Vec<f64>,
}

/// Everything `F(t, x)` needs, built once from a scenario (read it through the accessors).
#[derive(Debug, Clone)]
pub struct ClosedLoop {
    plant: Plant,
    trajectory: Trajectory,
    disturbance: Disturbance,
    outer: OuterLoop,
    inner: InnerLoop,
    controller: ControllerKind,
    /// Kernel term (RKHS controllers only).
    rkhs: Option<RkhsTerm>,
    /// `γ_N`, the adaptation rate of the kernel weights (6.15) (`rkhs.gamma`).
    kernel_gamma: f64,
    /// `(sin ψ_u, cos ψ_u)` of the constant yaw command.
    yaw_sin_cos: (f64, f64),
}

#[inline]
fn v3(x: &[f64], at: usize) -> Vector3<f64> {
    Vector3::new(x[at], x[at + 1], x[at + 2])
}

#[inline]
fn put3(dx: &mut [f64], at: usize, v: &Vector3<f64>) {
    dx[at..at + 3].copy_from_slice(v.as_slice());
}

/// `Mᵀ a` for a row-major `rows×3` block `m` and `a` of length `rows`.
#[inline]
fn transpose_times(m: &[f64], a: &[f64]) -> Vector3<f64> {
    let mut out = Vector3::zeros();
    for (row, &ai) in m.chunks_exact(3).zip(a) {
        out.x += row[0] * ai;
        out.y += row[1] * ai;
        out.z += row[2] * ai;
    }
    out
}

/// `dst[i][j] = scale · a[i] · b[j]` for a row-major `len(a)×3` block.
#[inline]
fn outer_into(dst: &mut [f64], a: &[f64], b: &Vector3<f64>, scale: f64) {
    for (row, &ai) in dst.chunks_exact_mut(3).zip(a) {
        let s = scale * ai;
        row[0] = s * b.x;
        row[1] = s * b.y;
        row[2] = s * b.z;
    }
}

impl ClosedLoop {
    /// Builds the model of a validated scenario: Lyapunov matrices, centre layout, Gram inverse.
    pub fn new(scenario: &Scenario) -> Result<Self, ScenarioError> {
        let plant = Plant::from_config(&scenario.plant);
        let trajectory = Trajectory::from_config(&scenario.trajectory);
        let outer = OuterLoop::from_config(&scenario.outer_loop, &scenario.plant)?;
        let inner = InnerLoop::from_config(&scenario.inner_loop)?;
        let controller = scenario.controller.kind;
        let rkhs = if controller.is_rkhs() {
            let centers = super::rkhs::layout::centers(scenario);
            let term = RkhsTerm::new(centers, scenario.rkhs.length_scale)
                .map_err(|e| ScenarioError::new(scenario.layout_path(), e.to_string()))?;
            Some(term)
        } else {
            None
        };
        Ok(Self {
            plant,
            trajectory,
            disturbance: Disturbance::from_config(&scenario.disturbance),
            outer,
            inner,
            controller,
            rkhs,
            kernel_gamma: scenario.rkhs.gamma,
            yaw_sin_cos: scenario.trajectory.yaw_rad.sin_cos(),
        })
    }

    /// The vehicle (SPEC §3).
    pub fn plant(&self) -> &Plant {
        &self.plant
    }

    /// The user trajectory (SPEC §5).
    pub fn trajectory(&self) -> &Trajectory {
        &self.trajectory
    }

    /// The disturbance (SPEC §4).
    pub fn disturbance(&self) -> &Disturbance {
        &self.disturbance
    }

    /// The translational controller (SPEC §6).
    pub fn outer(&self) -> &OuterLoop {
        &self.outer
    }

    /// The rotational controller (SPEC §9).
    pub fn inner(&self) -> &InnerLoop {
        &self.inner
    }

    /// Which controller flies.
    pub fn controller(&self) -> ControllerKind {
        self.controller
    }

    /// The kernel term `Θ̂_Nᵀ k(v)` (SPEC §7); `None` for baseline and MRAC.
    pub fn rkhs(&self) -> Option<&RkhsTerm> {
        self.rkhs.as_ref()
    }

    /// `γ_N`, the adaptation rate of the kernel weights (6.15).
    pub fn kernel_gamma(&self) -> f64 {
        self.kernel_gamma
    }

    /// Number of kernel centres `N`.
    pub fn n_centers(&self) -> usize {
        self.rkhs.as_ref().map_or(0, RkhsTerm::len)
    }

    /// The layout of this model's state (SPEC §10.1).
    pub fn layout(&self) -> StateLayout {
        StateLayout::new(self.n_centers())
    }

    /// Length of the state vector, `102 + 3N`.
    pub fn state_len(&self) -> usize {
        self.layout().state_len()
    }

    /// Moves kernel centre `index` to `position` [m/s] and rebuilds `K` and `K⁻¹` (SPEC §7.4): the
    /// layout becomes free-form (`rkhs_custom`), every other part of the model is unchanged. On an
    /// error (no such centre, a singular or ill-conditioned Gram matrix) nothing changes.
    pub fn relocate_center(
        &mut self,
        index: usize,
        position: Vector3<f64>,
    ) -> Result<(), GramError> {
        let Some(term) = self.rkhs.as_mut() else {
            return Err(GramError::NoSuchCenter {
                index,
                n_centers: 0,
            });
        };
        term.relocate_center(index, position)?;
        self.controller = ControllerKind::RkhsCustom;
        Ok(())
    }

    /// A workspace sized for this model.
    pub fn workspace(&self) -> Workspace {
        Workspace {
            active: Vec::with_capacity(self.n_centers()),
            weights: vec![0.0; self.n_centers()],
        }
    }

    /// `ẋ = F(t, x)` in the order of SPEC §10.2; writes all of `dx` and returns the signals.
    ///
    /// Inside the dead zones every adaptive derivative is exactly 0 and `K⁻¹ k(v)` is not formed.
    pub fn derivative(&self, t: f64, x: &[f64], dx: &mut [f64], ws: &mut Workspace) -> Signals {
        let s = self.derivative_nonzero_blocks(t, x, dx, ws);
        let zero = Self::zero_blocks(&s);
        let layout = self.layout();
        for block in Block::ALL {
            if zero & block.bit() != 0 {
                dx[layout.block(block)].fill(0.0);
            }
        }
        s
    }

    /// The state partition used by the block-sparse integrator, in [`Block::ALL`] order.
    pub fn blocks(&self) -> Vec<Range<usize>> {
        self.layout().blocks()
    }

    /// Blocks whose derivative is exactly zero for these signals: the outer gains and kernel
    /// weights while `‖e‖ < d` (6.11), the inner gains while `‖e_ω‖ < d_rot` (9.11).
    pub fn zero_blocks(s: &Signals) -> ZeroBlocks {
        let mut zero = 0;
        if !s.outer_adapting {
            zero |= Block::OuterGains.bit() | Block::KernelWeights.bit();
        }
        if !s.inner_adapting {
            zero |= Block::InnerGains.bit();
        }
        zero
    }

    /// [`ClosedLoop::derivative`] that writes only the blocks whose derivative is not exactly
    /// zero: the blocks named by [`ClosedLoop::zero_blocks`] of the returned signals are left
    /// as they were (the block-sparse integrator skips them).
    pub fn derivative_nonzero_blocks(
        &self,
        t: f64,
        x: &[f64],
        dx: &mut [f64],
        ws: &mut Workspace,
    ) -> Signals {
        use layout::*;
        debug_assert_eq!(x.len(), self.state_len());
        debug_assert_eq!(dx.len(), x.len());

        // 1. Unpack; user trajectory and disturbance at t.
        let r = v3(x, R);
        let v = v3(x, V);
        let eta = v3(x, ETA);
        let omega = v3(x, OMEGA);
        let r_ref = v3(x, R_REF);
        let v_ref = v3(x, V_REF);
        let xi = v3(x, XI);
        let eta_c = v3(x, ETA_C);
        let eta_c_dot = v3(x, ETA_C_DOT);
        let omega_c = v3(x, OMEGA_C);
        let omega_c_dot = v3(x, OMEGA_C_DOT);
        let omega_ref = v3(x, OMEGA_REF);
        let zeta = v3(x, ZETA);
        let user = self.trajectory.at(t);
        let (disturbance_n, f_dist, tau_dist) = self.disturbance.at(t);
        let adaptive = self.controller.is_adaptive();
        let kernel_weights = self.layout().kernel_weights();

        // 2. Command, reference acceleration, tracking error, drag regressor Φ(v) = −‖v‖ v.
        let outer = &self.outer;
        let r_cmd = outer.command(&user, &xi);
        let vdot_ref = outer.reference_acceleration(&r_ref, &v_ref, &r_cmd);
        let e = Vector6::new(
            r.x - r_ref.x,
            r.y - r_ref.y,
            r.z - r_ref.z,
            v.x - v_ref.x,
            v.y - v_ref.y,
            v.z - v_ref.z,
        );
        let e_norm = e.norm();
        let speed = v.norm();
        let phi_v = -v * speed;
        let x_t = &x[R..R + 6];

        // 3. Baseline, kernel vector, adaptive term, virtual control (6.6)–(6.8).
        let mu_bl = outer.baseline(&e, &vdot_ref, &v, speed);
        let mut mu_ad = Vector3::zeros();
        if adaptive {
            mu_ad += transpose_times(&x[KX], x_t);
            mu_ad += transpose_times(&x[KR], r_cmd.as_slice());
            mu_ad -= transpose_times(&x[THETA], phi_v.as_slice());
            if let Some(term) = &self.rkhs {
                term.kernel_vector_sparse(&v, &mut ws.active);
                for a in &ws.active {
                    let row = kernel_weights.start + 3 * a.index;
                    mu_ad.x -= x[row] * a.value;
                    mu_ad.y -= x[row + 1] * a.value;
                    mu_ad.z -= x[row + 2] * a.value;
                }
            }
        }
        let mu = mu_bl + mu_ad;

        // 4. Thrust and desired attitude (8.1)–(8.5).
        let cmd = thrust::invert_with_yaw_trig(
            &mu,
            outer.mass_estimate_kg,
            self.plant.gravity_mps2,
            self.trajectory.yaw_rad,
            self.yaw_sin_cos,
        );
        let eta_d = cmd.attitude_rad;

        // 5. Inner loop (9.2)–(9.9).
        let inner = &self.inner;
        let trig = EulerTrig::new(&eta);
        let omega_cmd = inner.rate_command(&trig, &eta, &eta_c, &eta_c_dot);
        let r_cmd_rot = inner.command(&omega_c, &omega_c_dot);
        let omegadot_ref = inner.reference_acceleration(&omega_ref, &r_cmd_rot);
        let e_rot = omega - omega_ref;
        let e_rot_norm = e_rot.norm();
        let tau_bl = inner.baseline(&omegadot_ref, &e_rot, &zeta, &omega);
        let phi_rot = gyroscopic_regressor(&omega);
        let mut tau_ad = Vector3::zeros();
        if adaptive {
            tau_ad += transpose_times(&x[KX_ROT], omega.as_slice());
            tau_ad += transpose_times(&x[KR_ROT], r_cmd_rot.as_slice());
            tau_ad -= transpose_times(&x[THETA_ROT], phi_rot.as_slice());
        }
        let tau = tau_bl + tau_ad;

        // 6. Plant (3.1)–(3.4) with the state's angles.
        let plant = self
            .plant
            .rates(&v, &trig, &omega, cmd.thrust_n, &tau, &f_dist, &tau_dist);
        put3(dx, R, &plant.position);
        put3(dx, V, &plant.velocity);
        put3(dx, ETA, &plant.euler);
        put3(dx, OMEGA, &plant.body_rates);

        // 7. Controller states: reference model, integral, filters, inner reference.
        put3(dx, R_REF, &v_ref);
        put3(dx, V_REF, &vdot_ref);
        put3(dx, XI, &(r_ref - user.position_m));
        let (d_eta_c, d_eta_c_dot) = inner.attitude_filter.rates(&eta_c, &eta_c_dot, &eta_d);
        put3(dx, ETA_C, &d_eta_c);
        put3(dx, ETA_C_DOT, &d_eta_c_dot);
        let (d_omega_c, d_omega_c_dot) =
            inner.rate_filter.rates(&omega_c, &omega_c_dot, &omega_cmd);
        put3(dx, OMEGA_C, &d_omega_c);
        put3(dx, OMEGA_C_DOT, &d_omega_c_dot);
        put3(dx, OMEGA_REF, &omegadot_ref);
        put3(dx, ZETA, &e_rot);

        // 8. Adaptive laws with dead zones (6.11)–(6.15), (9.11).
        let outer_adapting = adaptive && e_norm >= outer.dead_zone;
        if outer_adapting {
            let s_e = outer.projected_error(&e);
            outer_into(&mut dx[KX], x_t, &s_e, -outer.gamma_x);
            outer_into(&mut dx[KR], r_cmd.as_slice(), &s_e, -outer.gamma_r);
            outer_into(&mut dx[THETA], phi_v.as_slice(), &s_e, outer.gamma_theta);
            if let Some(term) = &self.rkhs {
                ws.weights.resize(term.len(), 0.0);
                term.gram_weights(&ws.active, &mut ws.weights);
                outer_into(
                    &mut dx[kernel_weights],
                    &ws.weights,
                    &s_e,
                    self.kernel_gamma,
                );
            }
        }
        let inner_adapting = adaptive && e_rot_norm >= inner.dead_zone;
        if inner_adapting {
            let s_w = inner.projected_error(&e_rot);
            outer_into(&mut dx[KX_ROT], omega.as_slice(), &s_w, -inner.gamma_x);
            outer_into(&mut dx[KR_ROT], r_cmd_rot.as_slice(), &s_w, -inner.gamma_r);
            outer_into(
                &mut dx[THETA_ROT],
                phi_rot.as_slice(),
                &s_w,
                inner.gamma_theta,
            );
        }

        Signals {
            t_s: t,
            r_user: user.position_m,
            v_user: user.velocity_mps,
            a_user: user.acceleration_mps2,
            r_cmd,
            vdot_ref,
            e,
            e_norm,
            mu_bl,
            mu_ad,
            mu,
            u1: cmd.thrust_n,
            eta_d,
            omega_cmd,
            r_cmd_rot,
            omegadot_ref,
            e_rot,
            e_rot_norm,
            tau_bl,
            tau_ad,
            tau,
            disturbance_n,
            f_dist,
            tau_dist,
            outer_adapting,
            inner_adapting,
            mg_minus_mu_z: cmd.mg_minus_mu_z,
        }
    }
}
