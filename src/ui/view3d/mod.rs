//! The two 3D views — the bridge from the runs' read model to the renderer's segments and points.
//!
//! * [`position_view`] — position space [m] (NED, altitude up on screen): the user trajectory,
//!   each run's reference-model trajectory and trail, the vehicle with its body axes.
//! * [`velocity_view`] — velocity space [m/s]: each run's velocity trail, the user velocity
//!   curve, the focused run's kernel centres coloured by their weight magnitude, and the kernel
//!   support (radius ℓ) of the hovered or selected centre; the centres can be dragged. Its
//!   toggle turns it to [`rate_view`]: body-rate space with the inner-loop centres and `ω`.
//!
//! Both read a run only through [`crate::sim::Simulation`]'s read model (positions, velocities,
//! attitude, centres, weights, the user curves, the recorded samples).

pub mod position_view;
pub mod rate_view;
pub mod velocity_view;

pub use position_view::position_view_ui;
pub use velocity_view::{CenterInteraction, PICK_RADIUS, pick_center, velocity_view_ui};

use super::theme;
use crate::egui::{self, Rect};
use crate::render::OrbitCamera;
use crate::sim::sample::Sample;
use crate::workbench::{Run, Workbench};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Seconds of trail drawn behind each vehicle (two loop periods).
pub const TRAIL_S: f64 = 12.6;

/// Segments of the drawn user curves over one period (also the power map's).
pub const USER_CURVE_SEGMENTS: usize = 240;

/// Cameras of the two views (persisted).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ViewCameras {
    /// Position-space view.
    pub position: OrbitCamera,
    /// Velocity-space view.
    pub velocity: OrbitCamera,
    /// The position view's deviation magnifier `k` (in [`MAGNIFIER_RANGE`]): each trajectory is
    /// drawn as `r_u + k·(r − r_u)`, so errors of centimetres on the 0.4 m loop become visible.
    pub magnifier: f64,
}

/// Range of the deviation magnifier `k` (1 = true positions).
pub const MAGNIFIER_RANGE: std::ops::RangeInclusive<f64> = 1.0..=100.0;

impl Default for ViewCameras {
    fn default() -> Self {
        Self {
            position: OrbitCamera::ned([0.0, 0.4, -0.2], 2.0),
            velocity: OrbitCamera::ned([0.0, 0.0, 0.0], 1.9),
            magnifier: 1.0,
        }
    }
}

/// A core vector as a renderer point.
fn f32x3(v: &Vector3<f64>) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

/// The samples of the last [`TRAIL_S`] seconds of a run.
fn trail(run: &Run) -> &[Sample] {
    let samples = run.sim.samples();
    let t_end = samples.last().map_or(0.0, |s| s.t_s);
    let start = samples.partition_point(|s| s.t_s < t_end - TRAIL_S);
    &samples[start..]
}

/// The run whose user trajectory is drawn: the focused one, else the first.
fn user_run(wb: &Workbench) -> Option<&Run> {
    wb.focused().or(wb.runs().first())
}

/// Labels the positive end of each axis with its name, in the axis colours.
fn axis_labels(ui: &egui::Ui, rect: Rect, camera: &OrbitCamera, length: f32, names: [&str; 3]) {
    let painter = ui.painter_at(rect);
    let font = egui::FontId::proportional(12.0);
    for (i, (name, color)) in names.iter().zip(theme::AXES).enumerate() {
        let mut end = [0.0f32; 3];
        end[i] = length * 1.08;
        if let Some(p) = camera.project(end, rect) {
            painter.text(p, egui::Align2::CENTER_CENTER, *name, font.clone(), color);
        }
    }
}

/// Allocates a view of `size` with its background and `title`; the response senses clicks and
/// drags.
fn frame_rect(ui: &mut egui::Ui, size: egui::Vec2, title: &str) -> (Rect, egui::Response) {
    let (rect, response) = ui.allocate_exact_size(size, egui::Sense::click_and_drag());
    ui.painter().rect_filled(rect, 4.0, theme::VIEW_BACKGROUND);
    ui.painter().text(
        rect.left_top() + egui::vec2(8.0, 6.0),
        egui::Align2::LEFT_TOP,
        title,
        egui::FontId::proportional(13.0),
        theme::VIEW_TITLE,
    );
    (rect, response)
}
