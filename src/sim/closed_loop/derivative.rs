//! `ẋ = F(t, x)` in the order of SPEC §10.2, with the v2 insertions where §19–§23 place them:
//! the inner kernel term in steps 5 and 8 (§20), the clamps after steps 4 and 5 and the hedged
//! reference derivatives in step 7 (§21), and the learned-disturbance signals (§23).

use super::layout::{self, Block};
use super::{ClosedLoop, Signals, Workspace};
use crate::inner_loop::gyroscopic_regressor;
use crate::kinematics::EulerTrig;
use crate::rkhs::RkhsTerm;
use crate::thrust;
use nalgebra::{Vector3, Vector6};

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

/// What the actuators did to the commands and what hedging feeds back (SPEC §21).
struct Delivered {
    u1_sat: f64,
    thrust_saturated: bool,
    delta_mu: Vector3<f64>,
}

impl ClosedLoop {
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

    /// `−Θ̂_Nᵀ k(v)` subtracted from `μ_ad` term by term, as in (6.7), and `f̂_N = Θ̂_Nᵀ k(v)`
    /// (23.1) summed from the same products; fills `ws.active` with `k(v)`.
    #[inline]
    fn subtract_kernel_term(
        term: &RkhsTerm,
        theta_n: &[f64],
        v: &Vector3<f64>,
        mu_ad: &mut Vector3<f64>,
        ws: &mut Workspace,
    ) -> Vector3<f64> {
        term.kernel_vector_sparse(v, &mut ws.active);
        let mut f_hat = Vector3::zeros();
        for a in &ws.active {
            let row = &theta_n[3 * a.index..3 * a.index + 3];
            let p = Vector3::new(row[0] * a.value, row[1] * a.value, row[2] * a.value);
            mu_ad.x -= p.x;
            mu_ad.y -= p.y;
            mu_ad.z -= p.z;
            f_hat += p;
        }
        f_hat
    }

    /// (21.1) and (21.3): the delivered thrust and, with hedging and an active clamp, the part of
    /// `μ` it did not deliver, `Δμ = (u1_sat − u1) R(η_d) e3` (exactly 0 otherwise).
    #[inline]
    fn deliver_thrust(&self, u1: f64, eta_d: &Vector3<f64>) -> Delivered {
        let (u1_sat, thrust_saturated) = self.actuators.clamp_thrust(u1);
        let delta_mu = if self.actuators.hedging && thrust_saturated {
            EulerTrig::new(eta_d).body_z_in_world() * (u1_sat - u1)
        } else {
            Vector3::zeros()
        };
        Delivered {
            u1_sat,
            thrust_saturated,
            delta_mu,
        }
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
        let state_layout: StateLayout = self.layout();
        debug_assert_eq!(x.len(), state_layout.state_len());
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
        let kernel_weights = state_layout.kernel_weights();
        let inner_kernel_weights = state_layout.inner_kernel_weights();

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

        // 3. Baseline, kernel vector, adaptive term, virtual control (6.6)–(6.8); f̂_N (23.1).
        let mu_bl = outer.baseline(&e, &vdot_ref, &v, speed);
        let mut mu_ad = Vector3::zeros();
        let mut f_hat_n = Vector3::zeros();
        if adaptive {
            mu_ad += transpose_times(&x[KX], x_t);
            mu_ad += transpose_times(&x[KR], r_cmd.as_slice());
            mu_ad -= transpose_times(&x[THETA], phi_v.as_slice());
            if let Some(term) = &self.rkhs {
                let theta_n = &x[kernel_weights.clone()];
                f_hat_n = Self::subtract_kernel_term(term, theta_n, &v, &mut mu_ad, ws);
            }
        }
        let mu = mu_bl + mu_ad;

        // 4. Thrust and desired attitude (8.1)–(8.5); thrust clamp and outer hedge (21.1), (21.3).
        let cmd = thrust::invert_with_yaw_trig(
            &mu,
            outer.mass_estimate_kg,
            self.plant.gravity_mps2,
            self.trajectory.yaw_rad,
            self.yaw_sin_cos,
        );
        let eta_d = cmd.attitude_rad;
        let thrust = self.deliver_thrust(cmd.thrust_n, &eta_d);

        // 5. Inner loop (9.2)–(9.9) with the inner kernel term (20.3); torque clamp and inner
        //    hedge (21.2), (21.4).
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
        let mut f_hat_n_rot = Vector3::zeros();
        if adaptive {
            tau_ad += transpose_times(&x[KX_ROT], omega.as_slice());
            tau_ad += transpose_times(&x[KR_ROT], r_cmd_rot.as_slice());
            tau_ad -= transpose_times(&x[THETA_ROT], phi_rot.as_slice());
            if let Some(term) = &self.inner_rkhs {
                term.kernel_vector_sparse(&omega, &mut ws.active_rot);
                f_hat_n_rot =
                    RkhsTerm::weighted_sum(&x[inner_kernel_weights.clone()], &ws.active_rot);
                tau_ad -= f_hat_n_rot;
            }
        }
        let tau = tau_bl + tau_ad;
        let (tau_sat, torque_saturated) = self.actuators.clamp_torque(&tau);
        let delta_tau = if self.actuators.hedging && torque_saturated {
            tau - tau_sat
        } else {
            Vector3::zeros()
        };

        // 6. Plant (3.1)–(3.4) with the state's angles and the delivered thrust and torque.
        let plant = self.plant.rates(
            &v,
            &trig,
            &omega,
            thrust.u1_sat,
            &tau_sat,
            &f_dist,
            &tau_dist,
        );
        put3(dx, R, &plant.position);
        put3(dx, V, &plant.velocity);
        put3(dx, ETA, &plant.euler);
        put3(dx, OMEGA, &plant.body_rates);

        // 7. Controller states: reference model, integral, filters, inner reference — the
        //    reference derivatives hedged (21.5), (21.6) when a clamp took something away.
        let hedging = self.actuators.hedging;
        let vdot_ref_hedged = if hedging && thrust.thrust_saturated {
            vdot_ref - thrust.delta_mu / outer.mass_estimate_kg
        } else {
            vdot_ref
        };
        let omegadot_ref_hedged = if hedging && torque_saturated {
            omegadot_ref - delta_tau.component_div(&inner.inertia_estimate_kgm2)
        } else {
            omegadot_ref
        };
        put3(dx, R_REF, &v_ref);
        put3(dx, V_REF, &vdot_ref_hedged);
        put3(dx, XI, &(r_ref - user.position_m));
        let (d_eta_c, d_eta_c_dot) = inner.attitude_filter.rates(&eta_c, &eta_c_dot, &eta_d);
        put3(dx, ETA_C, &d_eta_c);
        put3(dx, ETA_C_DOT, &d_eta_c_dot);
        let (d_omega_c, d_omega_c_dot) =
            inner.rate_filter.rates(&omega_c, &omega_c_dot, &omega_cmd);
        put3(dx, OMEGA_C, &d_omega_c);
        put3(dx, OMEGA_C_DOT, &d_omega_c_dot);
        put3(dx, OMEGA_REF, &omegadot_ref_hedged);
        put3(dx, ZETA, &e_rot);

        // 8. Adaptive laws with dead zones (6.11)–(6.15), (9.11), (20.4).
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
            if let Some(term) = &self.inner_rkhs {
                ws.weights_rot.resize(term.len(), 0.0);
                term.gram_weights(&ws.active_rot, &mut ws.weights_rot);
                outer_into(
                    &mut dx[inner_kernel_weights],
                    &ws.weights_rot,
                    &s_w,
                    self.inner_kernel_gamma,
                );
            }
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
            u1_sat: thrust.u1_sat,
            thrust_saturated: thrust.thrust_saturated,
            tau_sat,
            torque_saturated,
            delta_mu: thrust.delta_mu,
            delta_tau,
            vdot_ref_hedged,
            omegadot_ref_hedged,
            f_hat_n,
            f_hat_n_rot,
        }
    }
}
