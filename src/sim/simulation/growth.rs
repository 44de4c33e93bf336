//! Online centre growth in a run (SPEC §22.1): between two steps, on the new state `x_{k+1}` and
//! before its first RK stage, the current velocity becomes a kernel centre where the power
//! function exceeds the threshold. The state gains a zero row of `Θ̂_N`, everything sized by the
//! state follows, and the generation changes so that views redraw the centres.

use super::{Simulation, fresh_generation};
use crate::closed_loop::layout;
use nalgebra::Vector3;

impl Simulation {
    /// The check (22.1)–(22.2) at `t_{k+1}` on the current (finite) state, and the addition
    /// (22.3)–(22.5) it may make: at most one centre per step. Allocates only when it adds.
    pub(super) fn grow(&mut self) {
        let Some(rule) = self.model.growth().copied() else {
            return;
        };
        let t = self.time_s();
        let state_layout = self.model.layout();
        if !rule.is_due(state_layout.n_centers(), t, &self.growth) {
            return;
        }
        let x = &self.state;
        let v = Vector3::new(x[layout::V], x[layout::V + 1], x[layout::V + 2]);
        let Some(term) = self.model.rkhs_mut() else {
            return;
        };
        let s = term.schur_complement(&v, &mut self.workspace.active);
        if !rule.admits(s) {
            return;
        }
        let border = term.border(&v);
        if term.append_center(v, &border).is_err() {
            // Unreachable: the test bounds s ≥ P̄² > 0. Nothing was changed.
            return;
        }
        // The new centre's weights: a zero row after the last row of Θ̂_N (Θ̂_N,rot shifts).
        let at = state_layout.inner_kernel_weights().start;
        self.state.splice(at..at, [0.0; 3]);
        self.rk4.relayout(self.model.blocks());
        self.growth.record(t);
        self.generation = fresh_generation();
    }

    /// Centres added online since the run started (SPEC §22).
    pub fn centers_added(&self) -> usize {
        self.growth.centers_added
    }

    /// When the last centre was added [s]; `None` if none was (SPEC §22).
    pub fn last_center_added_at_s(&self) -> Option<f64> {
        self.growth.last_added_at_s()
    }
}
