//! The two 3D views — the bridge from the runs' state to the renderer's segments and points.
//!
//! * Position space [m] (NED, altitude up on screen): the user trajectory, each run's
//!   reference-model trajectory and trail, the vehicle with its body axes.
//! * Velocity space [m/s]: each run's velocity trail, the user velocity curve, the focused run's
//!   kernel centres coloured by their weight magnitude `‖row i of Θ̂_N‖`, and the kernel support
//!   (radius ℓ) of the hovered or selected centre. Pressing on a centre and dragging moves it in
//!   the plane through it that faces the camera ([`Command::MoveCenter`]); elsewhere a drag
//!   orbits, a right/middle drag pans, the wheel zooms.

use super::{labels, theme};
use crate::egui::{self, Color32, Pos2, Rect};
use crate::render::{self, Axis, OrbitCamera, Scene};
use crate::sim::kinematics::world_from_body;
use crate::workbench::{Command, Run, RunControl, Workbench};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Seconds of trail drawn behind each vehicle (two loop periods).
pub const TRAIL_S: f64 = 12.6;

/// Segments of the drawn user curves over one period.
pub const USER_CURVE_SEGMENTS: usize = 240;

/// Pick radius around a projected centre [points].
pub const PICK_RADIUS: f32 = 9.0;

/// Cameras of the two views (persisted).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ViewCameras {
    /// Position-space view.
    pub position: OrbitCamera,
    /// Velocity-space view.
    pub velocity: OrbitCamera,
}

impl Default for ViewCameras {
    fn default() -> Self {
        Self {
            position: OrbitCamera::ned([0.0, 0.4, -0.2], 2.0),
            velocity: OrbitCamera::ned([0.0, 0.0, 0.0], 1.9),
        }
    }
}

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
}

fn f32x3(v: &Vector3<f64>) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

/// The samples of the last [`TRAIL_S`] seconds of a run.
fn trail(run: &Run) -> &[crate::sim::sample::Sample] {
    let samples = run.sim.samples();
    let t_end = samples.last().map_or(0.0, |s| s.t_s);
    let start = samples.partition_point(|s| s.t_s < t_end - TRAIL_S);
    &samples[start..]
}

/// One period of the user trajectory: positions [m] and velocities [m/s].
fn user_curves(wb: &Workbench) -> (Vec<[f32; 3]>, Vec<[f32; 3]>) {
    let run = wb.focused().or(wb.runs().first());
    let Some(run) = run else {
        return (Vec::new(), Vec::new());
    };
    let positions = run.sim.user_curve(USER_CURVE_SEGMENTS);
    let velocities = run.sim.user_velocity_curve(USER_CURVE_SEGMENTS);
    (
        positions.iter().map(f32x3).collect(),
        velocities.iter().map(f32x3).collect(),
    )
}

/// Labels the positive end of each axis with its name.
fn axis_labels(ui: &egui::Ui, rect: Rect, camera: &OrbitCamera, length: f32, names: [&str; 3]) {
    let painter = ui.painter_at(rect);
    let font = egui::FontId::proportional(12.0);
    for (i, name) in names.iter().enumerate() {
        let mut end = [0.0f32; 3];
        end[i] = length * 1.08;
        if let Some(p) = camera.project(end, rect) {
            let color = [
                Color32::from_rgb(230, 90, 90),
                Color32::from_rgb(90, 200, 90),
                Color32::from_rgb(100, 140, 250),
            ][i];
            painter.text(p, egui::Align2::CENTER_CENTER, *name, font.clone(), color);
        }
    }
}

fn frame_rect(ui: &mut egui::Ui, size: egui::Vec2, title: &str) -> (Rect, egui::Response) {
    let (rect, response) = ui.allocate_exact_size(size, egui::Sense::click_and_drag());
    ui.painter()
        .rect_filled(rect, 4.0, Color32::from_rgb(18, 20, 24));
    ui.painter().text(
        rect.left_top() + egui::vec2(8.0, 6.0),
        egui::Align2::LEFT_TOP,
        title,
        egui::FontId::proportional(13.0),
        Color32::from_gray(200),
    );
    (rect, response)
}

/// Draws the position-space view.
pub fn position_view_ui(
    ui: &mut egui::Ui,
    size: egui::Vec2,
    wb: &Workbench,
    camera: &mut OrbitCamera,
) {
    let (rect, response) = frame_rect(ui, size, "Position [m] — NED, altitude up");
    camera.handle_input(&response, ui);
    let mut scene = Scene::new();
    scene.grid([0.0, 0.4, 0.0], 0.7, 0.1, Axis::Z, theme::GRID);
    scene.axes([0.0; 3], 0.25, 2.0);
    let (user_r, _) = user_curves(wb);
    scene.polyline(user_r, theme::USER, 2.0);
    for run in wb.runs() {
        let color = theme::run_color(&run.spec);
        let samples = trail(run);
        scene.polyline(
            samples.iter().map(|s| f32x3(&s.reference_position_m)),
            theme::REFERENCE.gamma_multiply(0.6),
            1.0,
        );
        scene.polyline(samples.iter().map(|s| f32x3(&s.position_m)), color, 2.0);
        let r = run.sim.position_m();
        let rot = world_from_body(&run.sim.euler_rad());
        let arm = 0.08;
        let axis_colors = [
            Color32::from_rgb(240, 80, 80),
            Color32::from_rgb(80, 220, 80),
            Color32::from_rgb(90, 130, 255),
        ];
        for (k, c) in axis_colors.iter().enumerate() {
            let tip = r + rot.column(k) * arm;
            scene.line(f32x3(&r), f32x3(&tip), *c, 2.5);
        }
        scene.point(f32x3(&r), color, 11.0);
    }
    render::paint(
        ui.painter(),
        rect,
        ui.scope_id().with("position_view"),
        camera,
        scene,
    );
    axis_labels(ui, rect, camera, 0.25, ["x [m] N", "y [m] E", "z [m] D"]);
    legend_ui(ui, rect, wb);
}

fn legend_ui(ui: &egui::Ui, rect: Rect, wb: &Workbench) {
    let painter = ui.painter_at(rect);
    let mut y = rect.bottom() - 8.0;
    let font = egui::FontId::proportional(11.0);
    let mut entries: Vec<(String, Color32)> = wb
        .runs()
        .iter()
        .map(|r| {
            (
                labels::run_label(&r.spec).to_owned(),
                theme::run_color(&r.spec),
            )
        })
        .collect();
    entries.push(("user".to_owned(), theme::USER));
    for (text, color) in entries.iter().rev() {
        painter.text(
            Pos2::new(rect.left() + 8.0, y),
            egui::Align2::LEFT_BOTTOM,
            text,
            font.clone(),
            *color,
        );
        y -= 14.0;
    }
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
    let (rect, response) = frame_rect(ui, size, "Velocity [m/s] — kernel centres (drag to move)");
    interaction.rect = Some(rect);
    let mut commands = Vec::new();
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
    match interaction.dragging {
        Some((index, anchor, offset)) => {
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
        }
        None => {
            camera.handle_input(&response, ui);
        }
    }

    let mut scene = Scene::new();
    scene.grid([0.0; 3], 0.6, 0.1, Axis::Z, theme::GRID);
    scene.axes([0.0; 3], 0.3, 2.0);
    let (_, user_v) = user_curves(wb);
    scene.polyline(user_v, theme::USER, 2.0);
    for run in wb.runs() {
        let color = theme::run_color(&run.spec);
        scene.polyline(
            trail(run).iter().map(|s| f32x3(&s.velocity_mps)),
            color,
            1.5,
        );
    }
    if let Some(run) = wb.focused() {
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
        for i in [
            interaction.hovered,
            interaction.selected,
            interaction.dragging.map(|d| d.0),
        ]
        .into_iter()
        .flatten()
        {
            if let Some(c) = centers.get(i) {
                scene.wire_sphere(f32x3(c), ell, theme::SELECTED.gamma_multiply(0.35), 1.0);
                scene.ring_point(f32x3(c), theme::SELECTED, 16.0);
            }
        }
        let v = f32x3(&run.sim.velocity_mps());
        scene.point(v, theme::run_color(&run.spec), 12.0);
        scene.ring_point(v, Color32::WHITE, 14.0);
    }
    render::paint(
        ui.painter(),
        rect,
        ui.scope_id().with("velocity_view"),
        camera,
        scene,
    );
    axis_labels(
        ui,
        rect,
        camera,
        0.3,
        ["v_x [m/s]", "v_y [m/s]", "v_z [m/s]"],
    );

    if let (Some(i), Some(run)) = (interaction.hovered.or(interaction.selected), wb.focused())
        && let (Some(c), Some(w)) = (run.sim.centers().get(i), run.sim.center_weights(i))
    {
        {
            let text = format!(
                "centre {i}: ξ = [{:.3}, {:.3}, {:.3}] m/s\nweights Θ̂_N[{i}] = [{:.3}, {:.3}, {:.3}]",
                c.x, c.y, c.z, w[0], w[1], w[2]
            );
            ui.painter_at(rect).text(
                rect.right_bottom() - egui::vec2(8.0, 8.0),
                egui::Align2::RIGHT_BOTTOM,
                text,
                egui::FontId::monospace(11.0),
                Color32::from_gray(220),
            );
        }
    }
    if wb.focused().is_some_and(|r| r.kind().is_rkhs()) {
        ui.painter_at(rect).text(
            rect.right_top() + egui::vec2(-8.0, 6.0),
            egui::Align2::RIGHT_TOP,
            "colour = ‖Θ̂_N row‖ (dark → bright)",
            egui::FontId::proportional(11.0),
            Color32::from_gray(170),
        );
    }
    commands
}
