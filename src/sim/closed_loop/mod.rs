//! The closed loop: the model built from a scenario and the right-hand side `ẋ = F(t, x)`
//! (SPEC §10.2, in `derivative.rs`); the state layout (SPEC §10.1) is in [`layout`], the signals of
//! one evaluation in [`Signals`].
//!
//! [`ClosedLoop::derivative`] is a pure function of `(t, x)` and the model; nothing is held between
//! calls except scratch buffers in a [`Workspace`]. It also returns the algebraic [`Signals`] of the
//! evaluation (μ, u1, η_d, τ, …), which the metrics and the history record.
//!
//! The v2 parts (SPEC §19–§23) are all off by default and then cost one branch each: the kernel is
//! a field of the [`RkhsTerm`]s, the inner-loop kernel term is `None`, the [`Actuators`] are
//! unbounded, the [`GrowthRule`] is `None`.

mod derivative;
pub mod layout;
mod signals;

pub use layout::{Block, StateLayout};
pub use signals::Signals;

use super::actuators::Actuators;
use super::disturbance::Disturbance;
use super::growth::GrowthRule;
use super::inner_loop::InnerLoop;
use super::integrator::ZeroBlocks;
use super::outer_loop::OuterLoop;
use super::plant::Plant;
use super::rkhs::gram::{Gram, GramError};
use super::rkhs::layout::cube_centers;
use super::rkhs::{ActiveCenter, RkhsTerm};
use super::scenario::{ControllerKind, Scenario, ScenarioError};
use super::trajectory::Trajectory;
use nalgebra::Vector3;
use std::ops::Range;

/// Scratch buffers for [`ClosedLoop::derivative`] (no allocation per call).
#[derive(Debug, Clone, Default)]
pub struct Workspace {
    /// Nonzero entries of `k(v)` of the last evaluation.
    pub active: Vec<ActiveCenter>,
    /// `K⁻¹ k(v)` of the last evaluation with the dead zone open.
    pub weights: Vec<f64>,
    /// Nonzero entries of `k_rot(ω)` of the last evaluation (SPEC §20).
    pub active_rot: Vec<ActiveCenter>,
    /// `K_rot⁻¹ k_rot(ω)` of the last evaluation with the inner dead zone open.
    pub weights_rot: Vec<f64>,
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
    /// Kernel term over the velocity (RKHS controllers only).
    rkhs: Option<RkhsTerm>,
    /// `γ_N`, the adaptation rate of the kernel weights (6.15) (`rkhs.gamma`).
    kernel_gamma: f64,
    /// Kernel term over the body rates (SPEC §20), when enabled.
    inner_rkhs: Option<RkhsTerm>,
    /// `γ_N,rot` (20.4) (`inner_loop.rkhs.gamma`).
    inner_kernel_gamma: f64,
    /// Thrust and torque bounds, hedging (SPEC §21).
    actuators: Actuators,
    /// Online growth of the centres of `rkhs` (SPEC §22), when enabled.
    growth: Option<GrowthRule>,
    /// `(sin ψ_u, cos ψ_u)` of the constant yaw command.
    yaw_sin_cos: (f64, f64),
}

impl ClosedLoop {
    /// Builds the model of a validated scenario: Lyapunov matrices, centre layouts, Gram inverses.
    pub fn new(scenario: &Scenario) -> Result<Self, ScenarioError> {
        Self::with_grams(scenario, None, None)
    }

    /// [`ClosedLoop::new`] with the Gram matrices of the outer and inner kernel terms already
    /// built for the scenario's centres (by a [`crate::rkhs::staged::GramBuild`] run elsewhere or
    /// over several frames); a `None` is built here. The same model as `new` for the same `K⁻¹`.
    pub fn with_grams(
        scenario: &Scenario,
        outer_gram: Option<Gram>,
        inner_gram: Option<Gram>,
    ) -> Result<Self, ScenarioError> {
        let plant = Plant::from_config(&scenario.plant);
        let trajectory = Trajectory::from_config(&scenario.trajectory);
        let outer = OuterLoop::from_config(&scenario.outer_loop, &scenario.plant)?;
        let inner = InnerLoop::from_config(&scenario.inner_loop)?;
        let controller = scenario.controller.kind;
        let growth = GrowthRule::from_config(&scenario.rkhs.growth);
        let rkhs = if controller.is_rkhs() {
            let centers = super::rkhs::layout::centers(scenario);
            let r = &scenario.rkhs;
            let mut term = match outer_gram {
                Some(gram) => Ok(RkhsTerm::from_gram(centers, r.length_scale, r.kernel, gram)),
                None => RkhsTerm::new(centers, r.length_scale, r.kernel),
            }
            .map_err(|e| ScenarioError::new(scenario.layout_path(), e.to_string()))?;
            if let Some(rule) = &growth {
                term.reserve(rule.max_centers.saturating_sub(term.len()));
            }
            Some(term)
        } else {
            None
        };
        let ir = &scenario.inner_loop.rkhs;
        let inner_rkhs = if ir.enabled {
            let centers = cube_centers(&ir.cube.lattice());
            let term = match inner_gram {
                Some(gram) => Ok(RkhsTerm::from_gram(
                    centers,
                    ir.length_scale,
                    ir.kernel,
                    gram,
                )),
                None => RkhsTerm::new(centers, ir.length_scale, ir.kernel),
            }
            .map_err(|e| ScenarioError::new("inner_loop.rkhs.cube", e.to_string()))?;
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
            inner_rkhs,
            inner_kernel_gamma: ir.gamma,
            actuators: Actuators::from_config(&scenario.actuators),
            growth,
            yaw_sin_cos: crate::trig::sin_cos(scenario.trajectory.yaw_rad),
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

    /// The inner-loop kernel term `Θ̂_N,rotᵀ k_rot(ω)` (SPEC §20); `None` unless enabled.
    pub fn inner_rkhs(&self) -> Option<&RkhsTerm> {
        self.inner_rkhs.as_ref()
    }

    /// `γ_N,rot`, the adaptation rate of the inner kernel weights (20.4).
    pub fn inner_kernel_gamma(&self) -> f64 {
        self.inner_kernel_gamma
    }

    /// Thrust and torque bounds and hedging (SPEC §21).
    pub fn actuators(&self) -> &Actuators {
        &self.actuators
    }

    /// The rule of online centre growth (SPEC §22); `None` when growth is off.
    pub fn growth(&self) -> Option<&GrowthRule> {
        self.growth.as_ref()
    }

    /// Number of kernel centres `N`.
    pub fn n_centers(&self) -> usize {
        self.rkhs.as_ref().map_or(0, RkhsTerm::len)
    }

    /// Number of inner-loop kernel centres `N_rot`.
    pub fn n_centers_rot(&self) -> usize {
        self.inner_rkhs.as_ref().map_or(0, RkhsTerm::len)
    }

    /// The layout of this model's state (SPEC §10.1).
    pub fn layout(&self) -> StateLayout {
        StateLayout::new(self.n_centers(), self.n_centers_rot())
    }

    /// Length of the state, `102 + 3N + 3N_rot`.
    pub fn state_len(&self) -> usize {
        self.layout().state_len()
    }

    /// Largest state length this model can reach: `N` may grow to `N_max` (SPEC §22).
    pub fn max_state_len(&self) -> usize {
        let n_max = match (&self.growth, &self.rkhs) {
            (Some(rule), Some(term)) => rule.max_centers.max(term.len()),
            _ => self.n_centers(),
        };
        StateLayout::new(n_max, self.n_centers_rot()).state_len()
    }

    /// Moves kernel centre `index` to `position` [m/s] with `K` and `K⁻¹` for the moved set (SPEC
    /// §7.4; `O(N²)` from [`crate::rkhs::moved::UPDATE_MIN_CENTERS`] centres on): the layout
    /// becomes free-form (`rkhs_custom`), every other part of the model is unchanged. On an error
    /// (no such centre, a singular or ill-conditioned Gram matrix) nothing changes.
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

    /// The kernel term, for a change between steps (centre growth, SPEC §22).
    pub(crate) fn rkhs_mut(&mut self) -> Option<&mut RkhsTerm> {
        self.rkhs.as_mut()
    }

    /// Replaces the kernel term by `term` (a run's grown centres carried into a new model).
    pub(crate) fn set_rkhs(&mut self, term: RkhsTerm) {
        if self.rkhs.is_some() {
            self.rkhs = Some(term);
        }
    }

    /// A workspace sized for this model (and for every centre growth may add).
    pub fn workspace(&self) -> Workspace {
        let n = self
            .growth
            .map_or(0, |g| g.max_centers)
            .max(self.n_centers());
        let n_rot = self.n_centers_rot();
        Workspace {
            active: Vec::with_capacity(n),
            weights: Vec::with_capacity(n),
            active_rot: Vec::with_capacity(n_rot),
            weights_rot: Vec::with_capacity(n_rot),
        }
    }

    /// The state partition used by the block-sparse integrator, in [`Block::ALL`] order.
    pub fn blocks(&self) -> Vec<Range<usize>> {
        self.layout().blocks()
    }

    /// Blocks whose derivative is exactly zero for these signals: the outer gains and kernel
    /// weights while `‖e‖ < d` (6.11), the inner gains and inner kernel weights while
    /// `‖e_ω‖ < d_rot` (9.11), (20.4).
    pub fn zero_blocks(s: &Signals) -> ZeroBlocks {
        let mut zero = 0;
        if !s.outer_adapting {
            zero |= Block::OuterGains.bit() | Block::KernelWeights.bit();
        }
        if !s.inner_adapting {
            zero |= Block::InnerGains.bit() | Block::InnerKernelWeights.bit();
        }
        zero
    }
}
