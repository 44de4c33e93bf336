//! Velocity space [m/s]: each run's velocity trail, the user velocity curve, the focused run's
//! kernel centres coloured by their weight magnitude `‖row i of Θ̂_N‖`, and the kernel support
//! (radius ℓ) of the hovered or selected centre.
//!
//! A toggle in the corner turns the view to body-rate space ([`super::rate_view`]: the
//! inner-loop centres and the `ω` trajectory, SPEC §20).
//!
//! Pressing on a centre and dragging moves it in the plane through it that faces the camera
//! ([`RunControl::MoveCenter`]); elsewhere a drag orbits, a right/middle drag pans, the wheel
//! zooms.

use super::{USER_CURVE_SEGMENTS, axis_labels, f32x3, frame_rect, rate_view, trail, user_run};
use crate::egui::{self, Pos2, Rect};
use crate::render::{self, Axis, OrbitCamera, Scene};
use crate::ui::theme;
use crate::workbench::{Command, RunControl, Workbench};

/// Pick radius around a projected centre [points].
pub const PICK_RADIUS: f32 = 9.0;

/// Interaction state of the velocity view (not persisted).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CenterInteraction {
    /// Centre under the pointer.
    pub hovered: Option<usize>,
    /// Centre clicked last (its support stays drawn).
    pub selected: Option<usize>,
    /// Centre being dragged, the anchor of its drag plane [m/s], and the screen offset from the
    /// pointer to the centre at the press (so the centre does not jump to the pointer).
    pub dragging: Option<(usize, [f32; 3], egui::Vec2)>,
    /// Where the view was drawn last frame [points] (for picking from outside, e.g. tests).
    pub rect: Option<Rect>,
    /// Show body-rate space (the inner-loop centres and `ω`) instead of velocity space.
    pub body_rates: bool,
}

/// Screen positions of the focused run's centres.
pub fn projected_centers(wb: &Workbench, camera: &OrbitCamera, rect: Rect) -> Vec<Option<Pos2>> {
    wb.focused().map_or_else(Vec::new, |run| {
        run.sim
            .centers()
            .iter()
            .map(|c| camera.project(f32x3(c), rect))
            .collect()
    })
}

/// The centre nearest to `pos` within [`PICK_RADIUS`].
pub fn pick_center(projected: &[Option<Pos2>], pos: Pos2) -> Option<usize> {
    projected
        .iter()
        .enumerate()
        .filter_map(|(i, p)| p.map(|p| (i, p.distance(pos))))
        .filter(|(_, d)| *d <= PICK_RADIUS)
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(i, _)| i)
}

/// Draws the velocity-space view and returns the centre moves the user made.
pub fn velocity_view_ui(
    ui: &mut egui::Ui,
    size: egui::Vec2,
    wb: &Workbench,
    camera: &mut OrbitCamera,
    interaction: &mut CenterInteraction,
) -> Vec<Command> {
    if interaction.body_rates {
        return rate_view_ui(ui, size, wb, camera, interaction);
    }
    let (rect, response) = frame_rect(ui, size, "Velocity [m/s] — kernel centres (drag to move)");
    interaction.rect = Some(rect);
    let commands = drag_centers(ui, &response, wb, camera, interaction);
    render::paint(
        ui.painter(),
        rect,
        ui.scope_id().with("velocity_view"),
        camera,
        velocity_scene(wb, interaction),
    );
    axis_labels(
        ui,
        rect,
        camera,
        0.3,
        ["v_x [m/s]", "v_y [m/s]", "v_z [m/s]"],
    );
    center_info_ui(ui, rect, wb, interaction);
    space_toggle_ui(ui, rect, interaction);
    commands
}

/// The body-rate face of the view: no centre drag, the camera moves as in velocity space.
fn rate_view_ui(
    ui: &mut egui::Ui,
    size: egui::Vec2,
    wb: &Workbench,
    camera: &mut OrbitCamera,
    interaction: &mut CenterInteraction,
) -> Vec<Command> {
    let (rect, response) = frame_rect(ui, size, "Body rates ω [rad/s]");
    interaction.rect = Some(rect);
    interaction.hovered = None;
    interaction.dragging = None;
    camera.handle_input(&response, ui);
    render::paint(
        ui.painter(),
        rect,
        ui.scope_id().with("rate_view"),
        camera,
        rate_view::rate_scene(wb),
    );
    axis_labels(ui, rect, camera, 0.3, ["ω_x", "ω_y", "ω_z"]);
    ui.painter_at(rect).text(
        rect.right_top() + egui::vec2(-8.0, 6.0),
        egui::Align2::RIGHT_TOP,
        rate_view::rate_note(wb),
        egui::FontId::proportional(11.0),
        theme::VIEW_NOTE,
    );
    space_toggle_ui(ui, rect, interaction);
    Vec::new()
}

/// The velocity / body-rate switch, under the view's title.
fn space_toggle_ui(ui: &mut egui::Ui, rect: Rect, interaction: &mut CenterInteraction) {
    let at = Rect::from_min_size(
        rect.left_top() + egui::vec2(8.0, 24.0),
        egui::vec2(150.0, 18.0),
    );
    let text = if interaction.body_rates {
        "show velocity space"
    } else {
        "show body rates ω (§20)"
    };
    if ui
        .put(at, egui::Button::new(egui::RichText::new(text).small()))
        .on_hover_text("Velocity space with the outer centres, or body-rate space with the inner-loop RKHS centres and the ω trajectory")
        .clicked()
    {
        interaction.body_rates = !interaction.body_rates;
    }
}

/// Hover, select and drag of the focused run's centres; a drag that did not start on a centre
/// moves the camera. Returns the moves.
fn drag_centers(
    ui: &egui::Ui,
    response: &egui::Response,
    wb: &Workbench,
    camera: &mut OrbitCamera,
    interaction: &mut CenterInteraction,
) -> Vec<Command> {
    let rect = response.rect;
    let projected = projected_centers(wb, camera, rect);
    let pointer = response.hover_pos();
    interaction.hovered = pointer.and_then(|p| pick_center(&projected, p));
    if response.drag_started() {
        let origin = ui.input(|i| i.pointer.press_origin()).or(pointer);
        let picked = origin.and_then(|p| pick_center(&projected, p));
        if let (Some(i), Some(o)) = (picked, origin)
            && let (Some(run), Some(Some(screen))) = (wb.focused(), projected.get(i))
            && let Some(c) = run.sim.centers().get(i)
        {
            interaction.dragging = Some((i, f32x3(c), *screen - o));
            interaction.selected = Some(i);
        }
    }
    if response.clicked() {
        interaction.selected = interaction.hovered;
    }
    let Some((index, anchor, offset)) = interaction.dragging else {
        camera.handle_input(response, ui);
        return Vec::new();
    };
    let mut commands = Vec::new();
    if let Some(p) = pointer.or_else(|| ui.input(|i| i.pointer.latest_pos()))
        && let Some(target) = camera.point_on_view_plane(anchor, p + offset, rect)
    {
        let current = wb
            .focused()
            .and_then(|r| r.sim.centers().get(index))
            .map(f32x3);
        if current != Some(target) {
            commands.push(
                RunControl::MoveCenter {
                    index,
                    position: target.map(f64::from),
                }
                .into(),
            );
        }
    }
    if response.drag_stopped() || !response.dragged() {
        interaction.dragging = None;
    }
    commands
}

/// The grid, the axes, the user velocity curve, every run's velocity trail, and the focused run's
/// centres (coloured by weight), the supports of the marked centres and its current velocity.
fn velocity_scene(wb: &Workbench, interaction: &CenterInteraction) -> Scene {
    let mut scene = Scene::new();
    scene.grid([0.0; 3], 0.6, 0.1, Axis::Z, theme::GRID);
    scene.axes([0.0; 3], 0.3, 2.0, theme::AXES);
    if let Some(run) = user_run(wb) {
        let user = run.sim.user_velocity_curve(USER_CURVE_SEGMENTS);
        scene.polyline(user.iter().map(f32x3), theme::USER, 2.0);
    }
    for run in wb.runs() {
        scene.polyline(
            trail(run).iter().map(|s| f32x3(&s.velocity_mps)),
            theme::run_color(&run.spec),
            1.5,
        );
    }
    let Some(run) = wb.focused() else {
        return scene;
    };
    let centers = run.sim.centers();
    let weights = run.sim.center_weight_norms();
    let max_w = weights.iter().copied().fold(0.0, f64::max);
    for (i, c) in centers.iter().enumerate() {
        let weight = weights.get(i).copied().unwrap_or(0.0);
        let fraction = if max_w > 0.0 {
            (weight / max_w) as f32
        } else {
            0.0
        };
        scene.point(f32x3(c), theme::weight_color(fraction), 10.0);
    }
    let ell = run.sim.length_scale().unwrap_or(0.0) as f32;
    let marked = [
        interaction.hovered,
        interaction.selected,
        interaction.dragging.map(|d| d.0),
    ];
    for c in marked.into_iter().flatten().filter_map(|i| centers.get(i)) {
        scene.wire_sphere(f32x3(c), ell, theme::SELECTED.gamma_multiply(0.35), 1.0);
        scene.ring_point(f32x3(c), theme::SELECTED, 16.0);
    }
    let v = f32x3(&run.sim.velocity_mps());
    scene.point(v, theme::run_color(&run.spec), 12.0);
    scene.ring_point(v, theme::MARKER, 14.0);
    scene
}

/// The hovered (or selected) centre's position and weights, bottom right, and what the centre
/// colours mean, top right.
fn center_info_ui(ui: &egui::Ui, rect: Rect, wb: &Workbench, interaction: &CenterInteraction) {
    let Some(run) = wb.focused() else { return };
    let painter = ui.painter_at(rect);
    if let Some(i) = interaction.hovered.or(interaction.selected)
        && let (Some(c), Some(w)) = (run.sim.centers().get(i), run.sim.center_weights(i))
    {
        let text = format!(
            "centre {i}: ξ = [{:.3}, {:.3}, {:.3}] m/s\nweights Θ̂_N[{i}] = [{:.3}, {:.3}, {:.3}]",
            c.x, c.y, c.z, w[0], w[1], w[2]
        );
        painter.text(
            rect.right_bottom() - egui::vec2(8.0, 8.0),
            egui::Align2::RIGHT_BOTTOM,
            text,
            egui::FontId::monospace(11.0),
            theme::VIEW_TEXT,
        );
    }
    if run.kind().is_rkhs() {
        painter.text(
            rect.right_top() + egui::vec2(-8.0, 6.0),
            egui::Align2::RIGHT_TOP,
            "colour = ‖Θ̂_N row‖ (dark → bright)",
            egui::FontId::proportional(11.0),
            theme::VIEW_NOTE,
        );
    }
}
