//! A scenario's model built in bounded slices of work ([`PreparedBuild`]): the same
//! [`Prepared`] as [`Prepared::new`], bit for bit, but the expensive part — the Gram matrices and
//! their inverses of the outer and inner kernel terms (SPEC §7.4, §20) — advanced by whoever drives
//! it: run to the end on a worker thread, or a few work units per frame where there is no thread
//! (the browser). The core has no clock: a driver turns its time budget into units.
//!
//! Order of the recipe, so that a refusal names the field [`Prepared::new`] names: the scenario is
//! validated and the outer and inner loops' gains are checked at once (cheap), then the outer
//! term's Gram matrix, then the inner term's, then the rest of the model (cheap).

use super::Prepared;
use crate::closed_loop::ClosedLoop;
use crate::inner_loop::InnerLoop;
use crate::outer_loop::OuterLoop;
use crate::rkhs::gram::GramError;
use crate::rkhs::layout::{centers, cube_centers};
use crate::rkhs::staged::GramBuild;
use crate::scenario::{Scenario, ScenarioError};

/// Field path of the inner-loop kernel term's centres (as [`ClosedLoop::new`] names it).
const INNER_PATH: &str = "inner_loop.rkhs.cube";

/// A [`Prepared`] under construction.
#[derive(Debug, Clone)]
pub struct PreparedBuild {
    scenario: Scenario,
    outer: Option<GramBuild>,
    inner: Option<GramBuild>,
}

impl PreparedBuild {
    /// Validates `scenario` and checks the loops' gains; the Gram matrices are left to
    /// [`PreparedBuild::advance`]. Refused as [`Prepared::new`] refuses.
    pub fn new(scenario: Scenario) -> Result<Self, ScenarioError> {
        scenario.validate()?;
        OuterLoop::from_config(&scenario.outer_loop, &scenario.plant)?;
        InnerLoop::from_config(&scenario.inner_loop)?;
        let outer = if scenario.controller.kind.is_rkhs() {
            let r = &scenario.rkhs;
            let path = scenario.layout_path();
            Some(GramBuild::new(&centers(&scenario), r.length_scale, r.kernel).map_err(at(path))?)
        } else {
            None
        };
        let ir = &scenario.inner_loop.rkhs;
        let inner = if ir.enabled {
            let c = cube_centers(&ir.cube.lattice());
            Some(GramBuild::new(&c, ir.length_scale, ir.kernel).map_err(at(INNER_PATH))?)
        } else {
            None
        };
        Ok(Self {
            scenario,
            outer,
            inner,
        })
    }

    /// The scenario being built.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// Total work, in the units of [`GramBuild::advance`] (about one multiply-add each).
    pub fn total_work(&self) -> u64 {
        self.builds().map(GramBuild::total_work).sum()
    }

    /// Work done so far; equals [`PreparedBuild::total_work`] exactly when done.
    pub fn work_done(&self) -> u64 {
        self.builds().map(GramBuild::work_done).sum()
    }

    /// Fraction done, in `[0, 1]` (1 for a build without kernel terms).
    pub fn fraction(&self) -> f64 {
        let total = self.total_work();
        if total == 0 {
            1.0
        } else {
            self.work_done() as f64 / total as f64
        }
    }

    /// Whether every Gram matrix is built ([`PreparedBuild::finish`] may be called).
    pub fn is_done(&self) -> bool {
        self.builds().all(GramBuild::is_done)
    }

    fn builds(&self) -> impl Iterator<Item = &GramBuild> {
        self.outer.iter().chain(self.inner.iter())
    }

    /// Spends about `budget` units (whole items: at most one item, `≤ N²` units, over); returns
    /// the units spent. A refusal names the layout's field, as [`Prepared::new`] does.
    pub fn advance(&mut self, budget: u64) -> Result<u64, ScenarioError> {
        let mut spent = 0;
        let path = self.scenario.layout_path();
        if let Some(b) = self.outer.as_mut().filter(|b| !b.is_done()) {
            spent += b.advance(budget).map_err(at(path))?;
        }
        if let Some(b) = self.inner.as_mut().filter(|b| !b.is_done())
            && spent < budget
        {
            spent += b.advance(budget - spent).map_err(at(INNER_PATH))?;
        }
        Ok(spent)
    }

    /// Runs to the end and finishes.
    pub fn run(mut self) -> Result<Prepared, ScenarioError> {
        while !self.is_done() {
            self.advance(u64::MAX)?;
        }
        self.finish()
    }

    /// The model, from the built Gram matrices. Panics unless [`PreparedBuild::is_done`].
    pub fn finish(self) -> Result<Prepared, ScenarioError> {
        assert!(
            self.is_done(),
            "PreparedBuild::finish before the build is done"
        );
        let model = ClosedLoop::with_grams(
            &self.scenario,
            self.outer.map(GramBuild::finish),
            self.inner.map(GramBuild::finish),
        )?;
        Ok(Prepared::from_parts(self.scenario, model))
    }
}

fn at(path: &'static str) -> impl Fn(GramError) -> ScenarioError {
    move |e| ScenarioError::new(path, e.to_string())
}

#[cfg(test)]
mod tests {
    use super::super::Simulation;
    use super::*;
    use crate::rkhs::kernel::Kernel;
    use crate::scenario::ControllerKind;

    fn bits(x: &[f64]) -> Vec<u64> {
        x.iter().map(|v| v.to_bits()).collect()
    }

    fn cube_scenario(n: u32, kernel: Kernel, inner: bool) -> Scenario {
        let mut s = Scenario::default();
        s.controller.kind = ControllerKind::RkhsCube;
        s.rkhs.cube.n_per_axis = n;
        s.rkhs.cube.spacing = 0.2;
        s.rkhs.length_scale = 0.4;
        s.rkhs.kernel = kernel;
        s.inner_loop.rkhs.enabled = inner;
        s.horizon_s = 0.05;
        s
    }

    /// Builds in slices, checking that the fraction only grows and reaches 1.
    fn sliced(s: Scenario, budget: u64) -> Result<Prepared, ScenarioError> {
        let mut b = PreparedBuild::new(s)?;
        let mut last = b.fraction();
        assert!(last == 0.0 || b.total_work() == 0);
        while !b.is_done() {
            b.advance(budget)?;
            let f = b.fraction();
            assert!(f > last && f <= 1.0, "{last} → {f}");
            last = f;
        }
        assert_eq!(b.fraction(), 1.0);
        b.finish()
    }

    fn assert_same_run(s: Scenario, budget: u64) {
        let mut want = Simulation::new(s.clone()).expect("valid");
        let mut got = Simulation::from_prepared(sliced(s, budget).expect("valid"));
        let (w, g) = (want.model().rkhs(), got.model().rkhs());
        if let (Some(w), Some(g)) = (w, g) {
            assert_eq!(
                bits(w.gram().inverse.as_slice()),
                bits(g.gram().inverse.as_slice())
            );
            assert_eq!(
                bits(w.gram().matrix.as_slice()),
                bits(g.gram().matrix.as_slice())
            );
        }
        want.run_to_end();
        got.run_to_end();
        assert_eq!(bits(want.state()), bits(got.state()), "the flown state");
    }

    #[test]
    fn a_sliced_build_flies_what_simulation_new_flies_bit_for_bit() {
        for kernel in Kernel::ALL {
            assert_same_run(cube_scenario(4, kernel, true), 5_000);
        }
        assert_same_run(Scenario::default(), 1);
        let mut torus = cube_scenario(3, Kernel::Wendland31, false);
        torus.controller.kind = ControllerKind::RkhsTorus;
        assert_same_run(torus, 777);
    }

    #[test]
    fn a_large_cube_built_in_slices_equals_the_synchronous_build() {
        for kernel in [Kernel::Wendland31, Kernel::Gaussian] {
            assert_same_run(cube_scenario(7, kernel, false), 3_000_000);
        }
        assert_same_run(cube_scenario(10, Kernel::Wendland32, false), 20_000_000);
    }

    #[test]
    fn a_refusal_names_the_field_simulation_new_names() {
        let mut s = cube_scenario(3, Kernel::Gaussian, false);
        s.rkhs.length_scale = 50.0; // K nearly all ones: ill-conditioned
        let want = Simulation::new(s.clone()).expect_err("ill-conditioned");
        let got = sliced(s, 10).expect_err("ill-conditioned");
        assert_eq!(want.to_string(), got.to_string());
        assert!(got.to_string().starts_with("rkhs.cube"), "{got}");
        let mut s = cube_scenario(3, Kernel::Wendland31, false);
        s.rkhs.length_scale = -1.0;
        assert_eq!(
            Simulation::new(s.clone()).expect_err("invalid").to_string(),
            PreparedBuild::new(s).expect_err("invalid").to_string()
        );
    }
}
