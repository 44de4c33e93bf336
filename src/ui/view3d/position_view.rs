//! Position space [m] (NED, altitude up on screen): the user trajectory, each run's
//! reference-model trajectory and trail, and the vehicle with its body axes. A magnifier draws
//! every trajectory as `r_u + k·(r − r_u)` (k = 1…100, labelled in the title) so that runs whose
//! errors are centimetres can be told apart by eye; the user trajectory itself is unchanged.

use super::{
    MAGNIFIER_RANGE, USER_CURVE_SEGMENTS, axis_labels, f32x3, frame_rect, trail, user_run,
};
use crate::egui::{self, Color32, Pos2, Rect};
use crate::render::{self, Axis, OrbitCamera, Scene};
use crate::sim::kinematics::world_from_body;
use crate::ui::{labels, theme};
use crate::workbench::Workbench;
use nalgebra::Vector3;

/// Length of the drawn body axes [m].
const BODY_AXIS_M: f64 = 0.08;

/// Draws the position-space view.
pub fn position_view_ui(
    ui: &mut egui::Ui,
    size: egui::Vec2,
    wb: &Workbench,
    camera: &mut OrbitCamera,
    magnifier: &mut f64,
) {
    let k = magnifier.clamp(*MAGNIFIER_RANGE.start(), *MAGNIFIER_RANGE.end());
    let title = if k > 1.0 {
        format!("Position [m] — NED, altitude up; deviation from r_u magnified ×{k:.0}")
    } else {
        "Position [m] — NED, altitude up".to_owned()
    };
    let (rect, response) = frame_rect(ui, size, &title);
    camera.handle_input(&response, ui);
    render::paint(
        ui.painter(),
        rect,
        ui.scope_id().with("position_view"),
        camera,
        position_scene(wb, k),
    );
    axis_labels(ui, rect, camera, 0.25, ["x [m] N", "y [m] E", "z [m] D"]);
    legend_ui(ui, rect, wb);
    let at = Rect::from_min_size(
        rect.right_bottom() - egui::vec2(230.0, 26.0),
        egui::vec2(222.0, 20.0),
    );
    ui.put(
        at,
        egui::Slider::new(magnifier, MAGNIFIER_RANGE)
            .logarithmic(true)
            .text("deviation ×k"),
    )
    .on_hover_text("Draw r_u + k·(r − r_u): the trajectories' distance from the user path times k");
}

/// `r_u + k·(p − r_u)`.
fn magnified(user: &Vector3<f64>, p: &Vector3<f64>, k: f64) -> [f32; 3] {
    f32x3(&(user + (p - user) * k))
}

/// The ground grid, the axes, the user trajectory, and per run the reference and vehicle trails
/// and the vehicle with its body axes.
fn position_scene(wb: &Workbench, k: f64) -> Scene {
    let mut scene = Scene::new();
    scene.grid([0.0, 0.4, 0.0], 0.7, 0.1, Axis::Z, theme::GRID);
    scene.axes([0.0; 3], 0.25, 2.0, theme::AXES);
    if let Some(run) = user_run(wb) {
        let user = run.sim.user_curve(USER_CURVE_SEGMENTS);
        scene.polyline(user.iter().map(f32x3), theme::USER, 2.0);
    }
    for run in wb.runs() {
        let color = theme::run_color(&run.spec);
        let samples = trail(run);
        scene.polyline(
            samples
                .iter()
                .map(|s| magnified(&s.user_position_m, &s.reference_position_m, k)),
            theme::REFERENCE.gamma_multiply(0.6),
            1.0,
        );
        scene.polyline(
            samples
                .iter()
                .map(|s| magnified(&s.user_position_m, &s.position_m, k)),
            color,
            2.0,
        );
        let user = run.sim.user_position_m();
        let r = user + (run.sim.position_m() - user) * k;
        let rot = world_from_body(&run.sim.euler_rad());
        for (k, axis_color) in theme::AXES.into_iter().enumerate() {
            let tip = r + rot.column(k) * BODY_AXIS_M;
            scene.line(f32x3(&r), f32x3(&tip), axis_color, 2.5);
        }
        scene.point(f32x3(&r), color, 11.0);
    }
    scene
}

/// The runs' names in their colours, and the user trajectory's, bottom left.
fn legend_ui(ui: &egui::Ui, rect: Rect, wb: &Workbench) {
    let painter = ui.painter_at(rect);
    let mut y = rect.bottom() - 8.0;
    let font = egui::FontId::proportional(11.0);
    let mut entries: Vec<(&str, Color32)> = wb
        .runs()
        .iter()
        .map(|r| (labels::run_label(&r.spec), theme::run_color(&r.spec)))
        .collect();
    entries.push(("user", theme::USER));
    for (text, color) in entries.iter().rev() {
        painter.text(
            Pos2::new(rect.left() + 8.0, y),
            egui::Align2::LEFT_BOTTOM,
            *text,
            font.clone(),
            *color,
        );
        y -= 14.0;
    }
}
