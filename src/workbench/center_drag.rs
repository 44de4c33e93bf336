//! A kernel centre moved by hand: the app's policy on top of the core's mechanism
//! ([`crate::sim::Simulation::relocate_center`]). A drag may not bring a centre closer to another
//! than [`MOVE_MIN_SEPARATION_FRACTION`]` · ℓ`, and it turns the run's layout into a custom one.

use super::Workbench;
use super::notice::Notice;
use crate::sim::scenario::ControllerKind;
use crate::sim::simulation::too_close;
use nalgebra::Vector3;

/// A dragged centre may come no closer than this fraction of `ℓ` to another centre: the Gram
/// matrix would be singular to working precision long before the centres meet exactly (the core
/// itself refuses only `1e-9 ℓ`, or an ill-conditioned matrix).
pub const MOVE_MIN_SEPARATION_FRACTION: f64 = 1e-3;

impl Workbench {
    /// Moves a centre of the focused run; the run becomes `rkhs_custom` with its other centres
    /// unchanged and its learned weights kept, and the edited scenario takes its centres (so
    /// `rkhs_custom` can be flown again later). Another `rkhs_custom` run, now a duplicate, leaves.
    pub(super) fn move_center(&mut self, index: usize, position: [f64; 3]) {
        if self.is_building() {
            let why = "runs are being built; move the centre again when they are ready";
            self.notice = Some(Notice::warning(format!("move refused: {why}")));
            return;
        }
        let focus = self.settings.focus.clone();
        let Some(i) = self.runs.iter().position(|r| r.has_id(&focus)) else {
            return;
        };
        let run = &mut self.runs[i];
        let Some(length_scale) = run.sim.length_scale().filter(|_| run.kind().is_rkhs()) else {
            self.notice = Some(Notice::warning(format!("{focus} has no kernel centres")));
            return;
        };
        let position = Vector3::from(position);
        let min_separation = MOVE_MIN_SEPARATION_FRACTION * length_scale;
        if index < run.sim.n_centers()
            && let Some((other, distance)) = run.sim.nearest_center(&position, index)
            && distance <= min_separation
        {
            let e = too_close(index, other, distance, min_separation);
            self.notice = Some(Notice::warning(format!("move refused: {e}")));
            return;
        }
        if let Err(e) = run.sim.relocate_center(index, position) {
            self.notice = Some(Notice::warning(format!("move refused: {e}")));
            return;
        }
        let custom = ControllerKind::RkhsCustom;
        self.settings.scenario.rkhs.custom.centers = run.sim.scenario().rkhs.custom.centers.clone();
        if run.kind() == custom {
            return;
        }
        run.spec.controller = custom;
        let moved = run.id();
        let mut j = 0;
        self.runs.retain(|r| {
            let keep = j == i || !r.has_id(&moved);
            j += 1;
            keep
        });
        self.settings.compare = self.runs.iter().map(|r| r.spec.clone()).collect();
        self.settings.focus = moved;
        self.notice = Some(Notice::info(format!(
            "{focus} centres are now a custom layout (the others stay where they were)"
        )));
    }
}
