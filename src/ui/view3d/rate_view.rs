//! Body-rate space [rad/s], the velocity view's second face (SPEC §20): the focused run's
//! inner-loop kernel centres `ζ_i` coloured by `‖row i of Θ̂_N,rot‖`, each run's body-rate trail
//! `ω(t)`, the current `ω`, and the support (radius `ℓ_rot`) of the centre nearest to it.

use super::{f32x3, trail};
use crate::render::{Axis, Scene};
use crate::ui::theme;
use crate::workbench::Workbench;

/// Half-width of the drawn grid [rad/s] (the default cube spans ±0.25).
pub const GRID_HALF_RADPS: f32 = 0.4;

/// The grid, the axes, every run's `ω` trail, and the focused run's inner centres, the support of
/// the centre nearest to its `ω`, and its `ω`.
pub fn rate_scene(wb: &Workbench) -> Scene {
    let mut scene = Scene::new();
    scene.grid([0.0; 3], GRID_HALF_RADPS, 0.1, Axis::Z, theme::GRID);
    scene.axes([0.0; 3], 0.3, 2.0, theme::AXES);
    for run in wb.runs() {
        scene.polyline(
            trail(run).iter().map(|s| f32x3(&s.body_rates_radps)),
            theme::run_color(&run.spec),
            1.5,
        );
    }
    let Some(run) = wb.focused() else {
        return scene;
    };
    let centers = run.sim.inner_centers();
    let weights = run.sim.inner_center_weight_norms();
    let max_w = weights.iter().copied().fold(0.0, f64::max);
    for (i, c) in centers.iter().enumerate() {
        let w = weights.get(i).copied().unwrap_or(0.0);
        let fraction = if max_w > 0.0 { (w / max_w) as f32 } else { 0.0 };
        scene.point(f32x3(c), theme::weight_color(fraction), 10.0);
    }
    let omega = run.sim.body_rates_radps();
    if let (Some(ell), Some(nearest)) = (
        run.sim.inner_length_scale(),
        centers
            .iter()
            .min_by(|a, b| (*a - omega).norm().total_cmp(&(*b - omega).norm())),
    ) {
        scene.wire_sphere(
            f32x3(nearest),
            ell as f32,
            theme::SELECTED.gamma_multiply(0.25),
            1.0,
        );
    }
    let w = f32x3(&omega);
    scene.point(w, theme::run_color(&run.spec), 12.0);
    scene.ring_point(w, theme::MARKER, 14.0);
    scene
}

/// What the view's corner note says.
pub fn rate_note(wb: &Workbench) -> String {
    match wb.focused() {
        Some(run) if run.sim.n_centers_rot() > 0 => format!(
            "{} inner centres; colour = ‖Θ̂_N,rot row‖ (dark → bright)",
            run.sim.n_centers_rot()
        ),
        _ => "inner RKHS term off: ω trails only (Extensions ▸ Inner-loop RKHS)".to_owned(),
    }
}
