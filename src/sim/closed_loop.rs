//! The closed loop: state layout (SPEC §10.1) and the right-hand side `ẋ = F(t, x)` (SPEC §10.2).
//!
//! [`ClosedLoop::derivative`] is a pure function of `(t, x)` and the model; nothing is held between
//! calls except scratch buffers in a [`Workspace`]. It also returns the algebraic [`Signals`] of the
//! evaluation (μ, u1, η_d, τ, …), which the metrics and the history record.

use super::disturbance::Disturbance;
use super::inner_loop::{InnerLoop, gyroscopic_regressor};
use super::integrator::ZeroBlocks;
use super::kinematics::EulerTrig;
use super::outer_loop::OuterLoop;
use super::plant::Plant;
use super::rkhs::{ActiveCenter, RkhsTerm};
use super::scenario::{ControllerKind, Scenario, ScenarioError};
use super::thrust;
use super::trajectory::Trajectory;
use nalgebra::{Vector3, Vector6};
use std::ops::Range;

/// Offsets of the closed-loop state vector (SPEC §10.1); the length is `102 + 3N`.
pub mod layout {
    use std::ops::Range;

    /// Position `r` [m] (NED).
    pub const R: usize = 0;
    /// Velocity `v` [m/s] (NED).
    pub const V: usize = 3;
    /// Euler angles `η = [φ, θ, ψ]` [rad].
    pub const ETA: usize = 6;
    /// Body rates `ω` [rad/s].
    pub const OMEGA: usize = 9;
    /// Outer reference position `r_ref` [m].
    pub const R_REF: usize = 12;
    /// Outer reference velocity `v_ref` [m/s].
    pub const V_REF: usize = 15;
    /// Integral state `ξ = ∫(r_ref − r_u)` [m·s].
    pub const XI: usize = 18;
    /// Attitude filter output `η_c` [rad].
    pub const ETA_C: usize = 21;
    /// Attitude filter derivative `η̇_c` [rad/s].
    pub const ETA_C_DOT: usize = 24;
    /// Rate filter output `ω_c` [rad/s].
    pub const OMEGA_C: usize = 27;
    /// Rate filter derivative `ω̇_c` [rad/s²].
    pub const OMEGA_C_DOT: usize = 30;
    /// Inner reference `ω_ref` [rad/s].
    pub const OMEGA_REF: usize = 33;
    /// Integral state `ζ = ∫(ω − ω_ref)` [rad].
    pub const ZETA: usize = 36;
    /// `K̂_x`, 6×3 row-major.
    pub const KX: Range<usize> = 39..57;
    /// `K̂_r`, 3×3.
    pub const KR: Range<usize> = 57..66;
    /// `Θ̂`, 3×3.
    pub const THETA: Range<usize> = 66..75;
    /// `K̂_x,rot`, 3×3.
    pub const KX_ROT: Range<usize> = 75..84;
    /// `K̂_r,rot`, 3×3.
    pub const KR_ROT: Range<usize> = 84..93;
    /// `Θ̂_rot`, 3×3.
    pub const THETA_ROT: Range<usize> = 93..102;
    /// Start of `Θ̂_N` (N×3 row-major, row i = centre i).
    pub const THETA_N: usize = 102;
    /// First adaptive state.
    pub const ADAPTIVE: usize = 39;
    /// Length without the kernel weights.
    pub const BASE_LEN: usize = 102;

    /// Length of the state for `n_centers` kernel centres.
    pub const fn state_len(n_centers: usize) -> usize {
        BASE_LEN + 3 * n_centers
    }

    /// Human-readable name of the state component at `offset` (for divergence reports).
    pub fn component_name(offset: usize) -> String {
        const BLOCKS: [(&str, usize, usize); 20] = [
            ("r", 0, 3),
            ("v", 3, 3),
            ("eta", 6, 3),
            ("omega", 9, 3),
            ("r_ref", 12, 3),
            ("v_ref", 15, 3),
            ("xi", 18, 3),
            ("eta_c", 21, 3),
            ("eta_c_dot", 24, 3),
            ("omega_c", 27, 3),
            ("omega_c_dot", 30, 3),
            ("omega_ref", 33, 3),
            ("zeta", 36, 3),
            ("Kx", 39, 18),
            ("Kr", 57, 9),
            ("Theta", 66, 9),
            ("Kx_rot", 75, 9),
            ("Kr_rot", 84, 9),
            ("Theta_rot", 93, 9),
            ("Theta_N", 102, usize::MAX),
        ];
        for (name, start, len) in BLOCKS {
            if offset >= start && offset - start < len {
                return format!("{name}[{}]", offset - start);
            }
        }
        format!("x[{offset}]")
    }
}

/// Algebraic signals of one evaluation of `F(t, x)` (the §16 "intermediates").
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Signals {
    /// `t` [s].
    pub t_s: f64,
    /// `r_u(t)` [m].
    pub r_user: Vector3<f64>,
    /// `v_u(t)` [m/s].
    pub v_user: Vector3<f64>,
    /// `a_u(t)` [m/s²].
    pub a_user: Vector3<f64>,
    /// `r_cmd` (6.2) [N].
    pub r_cmd: Vector3<f64>,
    /// `v̇_ref` (6.3) [m/s²].
    pub vdot_ref: Vector3<f64>,
    /// `e = [r − r_ref; v − v_ref]` (6.5).
    pub e: Vector6<f64>,
    /// `‖e‖`.
    pub e_norm: f64,
    /// `μ_bl` (6.6) [N].
    pub mu_bl: Vector3<f64>,
    /// `μ_ad` (6.7) [N].
    pub mu_ad: Vector3<f64>,
    /// `μ` (6.8) [N].
    pub mu: Vector3<f64>,
    /// `u1` (8.1) [N].
    pub u1: f64,
    /// `η_d` (8.5) [rad].
    pub eta_d: Vector3<f64>,
    /// `ω_cmd` (9.2) [rad/s].
    pub omega_cmd: Vector3<f64>,
    /// `r_cmd,rot` (9.3) [rad/s²].
    pub r_cmd_rot: Vector3<f64>,
    /// `ω̇_ref` (9.4) [rad/s²].
    pub omegadot_ref: Vector3<f64>,
    /// `e_ω = ω − ω_ref` (9.5) [rad/s].
    pub e_rot: Vector3<f64>,
    /// `‖e_ω‖` [rad/s].
    pub e_rot_norm: f64,
    /// `τ_bl` (9.6) [N·m].
    pub tau_bl: Vector3<f64>,
    /// `τ_ad` (9.8) [N·m].
    pub tau_ad: Vector3<f64>,
    /// `τ` (9.9) [N·m].
    pub tau: Vector3<f64>,
    /// Scalar waveform `f(t)` [N].
    pub f_n: f64,
    /// `F_dist` (4.1) [N].
    pub f_dist: Vector3<f64>,
    /// `τ_dist` (4.2) [N·m].
    pub tau_dist: Vector3<f64>,
    /// Outer adaptation on: the controller adapts and `‖e‖ ≥ d`.
    pub adapt: bool,
    /// Inner adaptation on: the controller adapts and `‖e_ω‖ ≥ d_rot`.
    pub adapt_rot: bool,
    /// `m_est g − μ_z` [N] (must stay > 0).
    pub mg_minus_mu_z: f64,
}

/// Scratch buffers for [`ClosedLoop::derivative`] (no allocation per call).
#[derive(Debug, Clone, Default)]
pub struct Workspace {
    /// Nonzero entries of `k(v)` of the last evaluation.
    pub active: Vec<ActiveCenter>,
    /// `K⁻¹ k(v)` of the last evaluation with the dead zone open.
    pub weights: Vec<f64>,
}

/// Everything `F(t, x)` needs, built once from a scenario.
#[derive(Debug, Clone)]
pub struct ClosedLoop {
    /// Vehicle.
    pub plant: Plant,
    /// User trajectory.
    pub trajectory: Trajectory,
    /// Disturbance.
    pub disturbance: Disturbance,
    /// Translational controller.
    pub outer: OuterLoop,
    /// Rotational controller.
    pub inner: InnerLoop,
    /// Which controller.
    pub controller: ControllerKind,
    /// Kernel term (RKHS controllers only).
    pub rkhs: Option<RkhsTerm>,
    /// `γ_N`.
    pub gamma_n: f64,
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
            gamma_n: scenario.rkhs.gamma,
            yaw_sin_cos: scenario.trajectory.yaw_rad.sin_cos(),
        })
    }

    /// Number of kernel centres `N`.
    pub fn n_centers(&self) -> usize {
        self.rkhs.as_ref().map_or(0, RkhsTerm::len)
    }

    /// Length of the state vector, `102 + 3N`.
    pub fn state_len(&self) -> usize {
        layout::state_len(self.n_centers())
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
        let s = self.derivative_sparse(t, x, dx, ws);
        let zero = Self::zero_blocks(&s);
        for (b, range) in self.blocks().into_iter().enumerate() {
            if zero & (1 << b) != 0 {
                dx[range].fill(0.0);
            }
        }
        s
    }

    /// The state partition used by the block-sparse integrator: plant and controller states
    /// (always moving), outer gains `K̂_x, K̂_r, Θ̂`, inner gains, kernel weights `Θ̂_N`.
    pub fn blocks(&self) -> Vec<Range<usize>> {
        use layout::*;
        vec![
            0..ADAPTIVE,
            KX.start..THETA.end,
            KX_ROT.start..THETA_ROT.end,
            THETA_N..self.state_len(),
        ]
    }

    /// Blocks whose derivative is exactly zero for these signals: the outer gains and kernel
    /// weights while `‖e‖ < d` (6.11), the inner gains while `‖e_ω‖ < d_rot` (9.11).
    pub fn zero_blocks(s: &Signals) -> ZeroBlocks {
        let outer = if s.adapt { 0 } else { 0b1010 };
        let inner = if s.adapt_rot { 0 } else { 0b0100 };
        outer | inner
    }

    /// [`ClosedLoop::derivative`] that leaves the blocks named by [`ClosedLoop::zero_blocks`]
    /// unwritten (their derivative is exactly zero).
    pub fn derivative_sparse(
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
        let (f_n, f_dist, tau_dist) = self.disturbance.at(t);
        let adapts = self.controller.is_adaptive();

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
        if adapts {
            mu_ad += transpose_times(&x[KX], x_t);
            mu_ad += transpose_times(&x[KR], r_cmd.as_slice());
            mu_ad -= transpose_times(&x[THETA], phi_v.as_slice());
            if let Some(term) = &self.rkhs {
                term.kernel_vector_sparse(&v, &mut ws.active);
                for a in &ws.active {
                    let row = THETA_N + 3 * a.index;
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
        if adapts {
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
        let adapt = adapts && e_norm >= outer.dead_zone;
        if adapt {
            let s_e = outer.projected_error(&e);
            outer_into(&mut dx[KX], x_t, &s_e, -outer.gamma_x);
            outer_into(&mut dx[KR], r_cmd.as_slice(), &s_e, -outer.gamma_r);
            outer_into(&mut dx[THETA], phi_v.as_slice(), &s_e, outer.gamma_theta);
            if let Some(term) = &self.rkhs {
                ws.weights.resize(term.len(), 0.0);
                term.gram_weights(&ws.active, &mut ws.weights);
                outer_into(&mut dx[THETA_N..], &ws.weights, &s_e, self.gamma_n);
            }
        }
        let adapt_rot = adapts && e_rot_norm >= inner.dead_zone;
        if adapt_rot {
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
            f_n,
            f_dist,
            tau_dist,
            adapt,
            adapt_rot,
            mg_minus_mu_z: cmd.mg_minus_mu_z,
        }
    }
}
