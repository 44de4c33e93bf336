//! The §13 `static` diagnostics of a run computed in bounded slices of work
//! ([`StaticDiagnosticsBuild`], the browser's driver advances it per frame): the same numbers as
//! [`Simulation::static_diagnostics`], which runs the same recipe to the end
//! ([`crate::rkhs::diagnostics::RkhsDiagnosticsBuild`]).

use super::Simulation;
use crate::closed_loop::ClosedLoop;
use crate::metrics::StaticDiagnostics;
use crate::rkhs::diagnostics::{RkhsDiagnosticsBuild, VelocityDomain};

/// A run's static diagnostics under construction, for the model of one generation.
#[derive(Debug, Clone)]
pub struct StaticDiagnosticsBuild {
    generation: u64,
    norm_pb: f64,
    lambda_min_q: f64,
    rkhs: Option<RkhsDiagnosticsBuild>,
}

impl StaticDiagnosticsBuild {
    fn new(generation: u64, model: &ClosedLoop, sim: &Simulation) -> Self {
        let norm_pb = model.outer().norm_pb();
        let lambda_min_q = model.outer().lambda_min_q();
        let rkhs = model.rkhs().map(|term| {
            let domain = VelocityDomain::sample(model.trajectory(), &sim.scenario.diagnostics);
            RkhsDiagnosticsBuild::new(term.clone(), domain, norm_pb, lambda_min_q)
        });
        Self {
            generation,
            norm_pb,
            lambda_min_q,
            rkhs,
        }
    }

    /// The generation of the model they describe ([`Simulation::set_static_diagnostics`]).
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// Spends about `budget` work units (whole items; see
    /// [`RkhsDiagnosticsBuild::advance`]); returns the units spent.
    pub fn advance(&mut self, budget: u64) -> u64 {
        self.rkhs.as_mut().map_or(0, |b| b.advance(budget))
    }

    /// Whether complete.
    pub fn is_done(&self) -> bool {
        self.rkhs.as_ref().is_none_or(RkhsDiagnosticsBuild::is_done)
    }

    /// Fraction done, in `[0, 1]`.
    pub fn fraction(&self) -> f64 {
        self.rkhs
            .as_ref()
            .map_or(1.0, |b| b.work_done() as f64 / b.total_work().max(1) as f64)
    }

    /// The diagnostics. Panics unless [`StaticDiagnosticsBuild::is_done`] (a caller's bug).
    pub fn finish(self) -> StaticDiagnostics {
        StaticDiagnostics {
            norm_pb: self.norm_pb,
            lambda_min_q: self.lambda_min_q,
            rkhs: self.rkhs.map(RkhsDiagnosticsBuild::finish),
        }
    }
}

impl Simulation {
    /// The work of [`Simulation::static_diagnostics`] as a build a caller advances in slices and
    /// hands back with [`Simulation::set_static_diagnostics`]; `None` when they are cached. A run
    /// with grown centres describes the layout it started from (SPEC §22): that model is rebuilt
    /// here, in one go (growth keeps `N` small).
    pub fn static_diagnostics_build(&self) -> Option<StaticDiagnosticsBuild> {
        if self.diagnostics.is_some() {
            return None;
        }
        let grown = self.model.n_centers() != self.scenario.n_centers();
        let initial = grown
            .then(|| ClosedLoop::new(&self.scenario).ok())
            .flatten();
        let model = initial.as_ref().unwrap_or(&self.model);
        Some(StaticDiagnosticsBuild::new(self.generation, model, self))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{ControllerKind, Scenario};

    #[test]
    fn a_sliced_build_gives_what_static_diagnostics_gives() {
        for kind in [
            ControllerKind::Mrac,
            ControllerKind::RkhsCube,
            ControllerKind::RkhsTorus,
        ] {
            let mut scenario = Scenario::default();
            scenario.controller.kind = kind;
            let mut sim = Simulation::new(scenario).expect("valid");
            let mut b = sim.static_diagnostics_build().expect("nothing cached");
            let mut last = b.fraction();
            while !b.is_done() {
                b.advance(10_000);
                assert!(
                    b.fraction() > last && b.fraction() <= 1.0,
                    "{kind:?} {last} {}",
                    b.fraction()
                );
                last = b.fraction();
            }
            assert_eq!(b.fraction(), 1.0);
            let generation = b.generation();
            let got = b.finish();
            let mut other = sim.clone();
            assert_eq!(&got, other.static_diagnostics(), "{kind:?}");
            assert!(sim.set_static_diagnostics(generation, got));
            assert!(sim.static_diagnostics_build().is_none(), "cached");
        }
    }
}
