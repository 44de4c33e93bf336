//! Changes to a running simulation: a new scenario applied live (or, where the state layout or
//! the time grid changes, by a restart) and a kernel centre relocated. Every change renews the
//! run's [`Simulation::generation`], so a cache keyed on it knows to refresh.
//!
//! The mechanism only refuses what its own rules make invalid: an invalid scenario, a Gram matrix
//! that would be singular or ill-conditioned (SPEC §7.4). Interaction rules (a wider minimum
//! distance for a dragged centre, what a drag does to the comparison) are the caller's.
//!
//! Centres added online (SPEC §22) are part of the run, like the weights: the scenario in force
//! keeps describing the layout the run started from (so a result file reproduces the run), and a
//! live change that leaves that layout as it is keeps the grown centres — with their bordered
//! `K⁻¹` when the kernel and length scale are unchanged, rebuilt for the new ones otherwise. A
//! centre move makes the scenario `rkhs_custom` with every current centre, grown ones included;
//! growth then continues from there.

use super::status::{Applied, ChangeError};
use super::{History, Simulation};
use crate::closed_loop::ClosedLoop;
use crate::metrics::StaticDiagnostics;
use crate::rkhs::RkhsTerm;
use crate::rkhs::gram::COINCIDENT_FRACTION;
use crate::rkhs::layout::centers;
use crate::scenario::{ControllerKind, DisturbanceKind, Scenario, ScenarioError};
use nalgebra::Vector3;

/// A validated scenario with its model built: what a run starts from or a change applies. Built
/// before touching any run, so a change refused by one of several runs leaves all of them as
/// they were, and no model is built twice.
#[derive(Debug, Clone)]
pub struct Prepared {
    scenario: Scenario,
    model: ClosedLoop,
}

impl Prepared {
    /// Validates `scenario` and builds its model (Lyapunov matrices, centres, Gram inverse).
    pub fn new(scenario: Scenario) -> Result<Self, ScenarioError> {
        scenario.validate()?;
        let model = ClosedLoop::new(&scenario)?;
        Ok(Self { scenario, model })
    }

    /// A validated scenario and the model built from it (by [`super::build::PreparedBuild`]).
    pub(super) fn from_parts(scenario: Scenario, model: ClosedLoop) -> Self {
        Self { scenario, model }
    }

    /// The validated scenario.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// Its model.
    pub fn model(&self) -> &ClosedLoop {
        &self.model
    }

    pub(super) fn into_parts(self) -> (Scenario, ClosedLoop) {
        (self.scenario, self.model)
    }

    /// The same scenario with the kernel term of a run whose centres have grown beyond the
    /// layout both scenarios describe (see the module doc), when it can then be applied live
    /// (same time grid, same inner-loop layout); unchanged otherwise, or if the grown centres
    /// do not give a usable Gram matrix under the new kernel or length scale.
    fn with_grown_centers_of(mut self, run: &Simulation) -> Self {
        let (Some(current), Some(fresh)) = (run.model.rkhs(), self.model.rkhs()) else {
            return self;
        };
        let grown = run.model.n_centers() != run.scenario.n_centers();
        let live = self.scenario.dt_s == run.scenario.dt_s
            && self.scenario.n_steps() == run.n_steps
            && self.model.n_centers_rot() == run.model.n_centers_rot();
        if !grown || !live || centers(&run.scenario) != centers(&self.scenario) {
            return self;
        }
        let term = if (current.kernel(), current.length_scale())
            == (fresh.kernel(), fresh.length_scale())
        {
            current.clone()
        } else {
            match RkhsTerm::new(
                current.centers().to_vec(),
                fresh.length_scale(),
                fresh.kernel(),
            ) {
                Ok(term) => term,
                Err(_) => return self,
            }
        };
        self.model.set_rkhs(term);
        self
    }
}

/// The error for a centre `index` that would lie within `min_separation_mps` of centre `other`
/// (`distance_mps` apart): the Gram matrix would be singular to working precision.
pub fn too_close(
    index: usize,
    other: usize,
    distance_mps: f64,
    min_separation_mps: f64,
) -> ChangeError {
    ChangeError::Invalid(ScenarioError::new(
        format!("rkhs.custom.centers[{index}]"),
        format!(
            "would coincide with centre {other} (distance {distance_mps:.2e} m/s < {min_separation_mps:.2e} m/s): the Gram matrix would be singular"
        ),
    ))
}

impl Simulation {
    /// Applies a new scenario without restarting when the state layout and time grid are
    /// unchanged: the model (Lyapunov matrices, centres, Gram inverse) is rebuilt, the state —
    /// including every centre's weights — is kept. Otherwise nothing changes.
    pub fn apply(&mut self, scenario: Scenario) -> Result<(), ChangeError> {
        let prepared = Prepared::new(scenario)?.with_grown_centers_of(self);
        if let Some(why) = self.restart_reason(&prepared) {
            return Err(ChangeError::NeedsRestart(why));
        }
        self.apply_live(prepared);
        Ok(())
    }

    /// Applies a prepared scenario live when the state layout and time grid allow it, and
    /// otherwise restarts the run from `t = 0` with it (keeping whether it records a history).
    pub fn apply_or_restart(&mut self, prepared: Prepared) -> Applied {
        let prepared = prepared.with_grown_centers_of(self);
        match self.restart_reason(&prepared) {
            None => {
                self.apply_live(prepared);
                Applied::Live
            }
            Some(why) => {
                let capacity = self.history.as_ref().map(History::capacity);
                let restarted = Self::from_prepared(prepared);
                *self = match capacity {
                    Some(c) => restarted.with_history(c),
                    None => restarted,
                };
                Applied::Restarted(why)
            }
        }
    }

    /// Why `prepared` cannot replace the current model without a restart (another time grid or
    /// state layout), or `None` if it can.
    fn restart_reason(&self, prepared: &Prepared) -> Option<String> {
        let scenario = prepared.scenario();
        if scenario.dt_s != self.scenario.dt_s || scenario.n_steps() != self.n_steps {
            return Some("the time step or the horizon changed".to_owned());
        }
        let (now, next) = (self.model.layout(), prepared.model().layout());
        if now.n_centers() != next.n_centers() {
            return Some(format!(
                "the number of centres changes from {} to {}",
                now.n_centers(),
                next.n_centers()
            ));
        }
        (now.n_centers_rot() != next.n_centers_rot()).then(|| {
            format!(
                "the number of inner-loop centres changes from {} to {}",
                now.n_centers_rot(),
                next.n_centers_rot()
            )
        })
    }

    /// Replaces scenario and model (same layout and time grid), keeping the state.
    fn apply_live(&mut self, prepared: Prepared) {
        let (scenario, model) = prepared.into_parts();
        let keep = StaticDiagnostics::same_inputs(
            (&self.model, &self.scenario.diagnostics),
            (&model, &scenario.diagnostics),
        );
        if !keep {
            self.diagnostics = None;
        }
        self.workspace = model.workspace();
        self.model = model;
        self.scenario = scenario;
        self.model_changed();
    }

    /// Sets the outer dead-zone width `d` (≥ 0) live.
    pub fn set_dead_zone(&mut self, dead_zone: f64) -> Result<(), ChangeError> {
        let mut s = self.scenario.clone();
        s.outer_loop.dead_zone = dead_zone;
        self.apply(s)
    }

    /// Switches the disturbance waveform live.
    pub fn set_disturbance(&mut self, kind: DisturbanceKind) -> Result<(), ChangeError> {
        let mut s = self.scenario.clone();
        s.disturbance.kind = kind;
        self.apply(s)
    }

    /// Moves centre `index` to `position` [m/s] live: `K` and `K⁻¹` follow (a fresh inverse below
    /// [`crate::rkhs::moved::UPDATE_MIN_CENTERS`] centres, the checked `O(N²)` update of
    /// [`crate::rkhs::moved`] from there on), every
    /// centre keeps its weights, and the scenario in force becomes `rkhs_custom` with the centres
    /// where they now are (the only layout that describes them). Refused, with nothing changed,
    /// for a centre that does not exist, a position that is not finite or lies within
    /// `1e-9 ℓ` of another centre, or a Gram matrix the core would refuse (SPEC §7.4).
    pub fn relocate_center(
        &mut self,
        index: usize,
        position: Vector3<f64>,
    ) -> Result<(), ChangeError> {
        let n = self.n_centers();
        let Some(length_scale) = self.length_scale().filter(|_| index < n) else {
            return Err(ChangeError::Invalid(ScenarioError::new(
                "rkhs.custom.centers",
                format!("no centre {index}: the controller has {n}"),
            )));
        };
        if let Some((k, x)) = position.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            return Err(ChangeError::Invalid(ScenarioError::new(
                format!("rkhs.custom.centers[{index}][{k}]"),
                format!("must be finite, got {x}"),
            )));
        }
        let tolerance = COINCIDENT_FRACTION * length_scale;
        if let Some((other, distance)) = self.nearest_center(&position, index)
            && distance <= tolerance
        {
            return Err(too_close(index, other, distance, tolerance));
        }
        self.model
            .relocate_center(index, position)
            .map_err(|e| ScenarioError::new("rkhs.custom.centers", e.to_string()))?;
        let s = &mut self.scenario;
        s.controller.kind = ControllerKind::RkhsCustom;
        s.rkhs.custom.centers = self.model.rkhs().map_or_else(Vec::new, |term| {
            term.centers().iter().map(|c| [c.x, c.y, c.z]).collect()
        });
        self.diagnostics = None;
        self.model_changed();
        Ok(())
    }
}
