//! 3D rendering for the visualiser's views (position space [m], velocity space [m/s]).
//!
//! The renderer knows vertices, not domain types: the app describes each view as a [`Scene`]
//! (segments and points in world coordinates) seen by an [`OrbitCamera`], and [`paint`] turns it
//! into an egui-wgpu paint callback. GPU state is created once by [`install`] and kept in the
//! egui-wgpu renderer's `callback_resources`; each frame's callback carries an owned snapshot of
//! the instance data. Without installed resources (egui_kittest without a GPU, or the glow
//! backend) views draw nothing and nothing panics.
//!
//! ```no_run
//! # use rkhs_mrac::render::{self, OrbitCamera, Scene};
//! # use eframe::egui;
//! # fn view_ui(ui: &mut egui::Ui, camera: &mut OrbitCamera) {
//! let (rect, response) = ui.allocate_exact_size(ui.available_size(), egui::Sense::drag());
//! camera.handle_input(&response, ui);
//! let mut scene = Scene::new();
//! let rgb = [egui::Color32::RED, egui::Color32::GREEN, egui::Color32::BLUE];
//! scene.axes([0.0; 3], 1.0, 2.0, rgb).point([1.0, 0.0, -1.0], egui::Color32::YELLOW, 8.0);
//! render::paint(ui.painter(), rect, egui::Id::unique("position_view"), camera, scene);
//! # }
//! ```

mod callback;
pub mod camera;
mod pipeline;
pub mod scene;

pub use camera::{OrbitCamera, UpAxis};
pub use pipeline::PassConfig;
pub use scene::{Axis, Point, PointStyle, Scene, Segment};

use eframe::egui;
use eframe::egui_wgpu;

use callback::{SceneCallback, SceneResources};
use pipeline::{Pipelines, PointInstance, SegmentInstance};

/// Largest accepted line width or point diameter [points]; larger values are clamped.
pub const MAX_SIZE_PT: f32 = 256.0;

/// Creates the GPU pipelines once and stores them in the renderer's `callback_resources`, for
/// eframe's default render pass (no MSAA, no depth buffer). Call it from the app's constructor
/// when `cc.wgpu_render_state` is `Some`; calling it again replaces the resources.
pub fn install(render_state: &egui_wgpu::RenderState) {
    install_with(render_state, PassConfig::default());
}

/// Like [`install`], for an app that configured eframe's pass differently (see [`PassConfig`]).
pub fn install_with(render_state: &egui_wgpu::RenderState, pass: PassConfig) {
    let pipelines = Pipelines::new(&render_state.device, render_state.target_format, pass);
    render_state
        .renderer
        .write()
        .callback_resources
        .insert(SceneResources::new(pipelines));
}

/// Adds a paint callback drawing `scene` with `camera` into `rect` [points], clipped to `rect`
/// and to the painter's clip rect.
///
/// `view_id` names the view's GPU buffers: use one id per view and frame (two views drawn in the
/// same frame need two ids; reusing one makes both show the last scene uploaded). Buffers of a
/// view not drawn for a while are freed. Without installed resources this draws nothing.
pub fn paint(
    painter: &egui::Painter,
    rect: egui::Rect,
    view_id: egui::Id,
    camera: &OrbitCamera,
    scene: Scene,
) {
    let drawable = rect.is_finite() && rect.width() > 0.0 && rect.height() > 0.0;
    if !drawable || scene.is_empty() {
        return;
    }
    let callback = SceneCallback {
        view_id,
        rect,
        view_proj: camera.view_proj(rect.width() / rect.height()),
        segments: segment_instances(&scene),
        points: point_instances(&scene),
        frame_nr: painter.ctx().cumulative_frame_nr(),
    };
    painter
        .with_clip_rect(rect)
        .add(egui_wgpu::Callback::new_paint_callback(rect, callback));
}

/// The GPU instances of the drawable segments (finite end points and width).
///
/// A segment that continues the previous one (it starts where that one ends, with the same colour
/// and width, as [`Scene::polyline`] produces) gets butt ends at the joint instead of round caps,
/// so translucent polylines are not darker at every vertex.
fn segment_instances(scene: &Scene) -> Vec<SegmentInstance> {
    let drawable = |s: &Segment| {
        is_finite3(s.a) && is_finite3(s.b) && s.width_pt.is_finite() && s.width_pt > 0.0
    };
    let joined = |first: &Segment, second: &Segment| {
        drawable(first)
            && first.b == second.a
            && first.color == second.color
            && first.width_pt == second.width_pt
    };
    let segments = &scene.segments;
    segments
        .iter()
        .enumerate()
        .filter(|(_, s)| drawable(s))
        .map(|(i, s)| {
            let previous = i.checked_sub(1).and_then(|j| segments.get(j));
            let next = segments.get(i + 1);
            let mut caps = 0;
            if !previous.is_some_and(|p| joined(p, s)) {
                caps |= pipeline::ROUND_START;
            }
            if !next.is_some_and(|n| joined(s, n)) {
                caps |= pipeline::ROUND_END;
            }
            SegmentInstance {
                p0: s.a,
                p1: s.b,
                color: s.color.to_array(),
                width_pt: s.width_pt.min(MAX_SIZE_PT),
                caps,
            }
        })
        .collect()
}

/// The GPU instances of the drawable points (finite centre and sizes).
fn point_instances(scene: &Scene) -> Vec<PointInstance> {
    scene
        .points
        .iter()
        .filter(|p| is_finite3(p.position) && p.size_pt.is_finite() && p.size_pt > 0.0)
        .filter_map(|p| {
            let ring_width_pt = match p.style {
                PointStyle::Disc => 0.0,
                PointStyle::Ring { width_pt } if width_pt.is_finite() && width_pt > 0.0 => {
                    width_pt.min(MAX_SIZE_PT)
                }
                PointStyle::Ring { .. } => return None,
            };
            Some(PointInstance {
                center: p.position,
                color: p.color.to_array(),
                diameter_pt: p.size_pt.min(MAX_SIZE_PT),
                ring_width_pt,
            })
        })
        .collect()
}

fn is_finite3(p: [f32; 3]) -> bool {
    p.iter().all(|c| c.is_finite())
}

#[cfg(test)]
mod tests {
    //! The domain → GPU bridge: what is dropped, clamped and passed through unchanged.

    use super::*;

    #[test]
    fn invalid_entries_are_dropped_and_sizes_clamped() {
        let mut scene = Scene::new();
        let red = egui::Color32::RED;
        scene
            .line([0.0; 3], [1.0; 3], red, 2.0)
            .line([f32::NAN, 0.0, 0.0], [1.0; 3], red, 2.0)
            .line([0.0; 3], [1.0; 3], red, 0.0)
            .line([0.0; 3], [1.0; 3], red, 1.0e9)
            .point([0.0; 3], red, 6.0)
            .ring_point([0.0; 3], red, 10.0)
            .point([0.0, f32::INFINITY, 0.0], red, 6.0);
        let segments = segment_instances(&scene);
        assert_eq!(segments.len(), 2);
        assert_eq!(segments[0].color, red.to_array());
        assert_eq!(segments[1].width_pt, MAX_SIZE_PT);
        assert_eq!(
            segments[0].caps,
            pipeline::ROUND_START | pipeline::ROUND_END
        );
        let points = point_instances(&scene);
        assert_eq!(points.len(), 2);
        assert_eq!(points[0].ring_width_pt, 0.0);
        assert_eq!(points[1].ring_width_pt, scene::RING_WIDTH_PT);
    }

    #[test]
    fn polyline_joints_have_butt_ends_and_its_ends_round_caps() {
        let mut scene = Scene::new();
        let white = egui::Color32::WHITE;
        scene.polyline(
            [[0.0; 3], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]],
            white,
            2.0,
        );
        // A new line starting where the last ended but thinner is not part of the polyline.
        scene.line([0.0, 1.0, 0.0], [0.0, 2.0, 0.0], white, 1.0);
        let caps: Vec<_> = segment_instances(&scene).iter().map(|s| s.caps).collect();
        let (start, end) = (pipeline::ROUND_START, pipeline::ROUND_END);
        assert_eq!(caps, [start, 0, end, start | end]);
    }

    #[test]
    fn paint_without_resources_does_not_panic() {
        let ctx = egui::Context::default();
        let mut output = ctx.run_ui(egui::RawInput::default(), |ui| {
            let rect = egui::Rect::from_min_size(egui::pos2(0.0, 0.0), egui::vec2(100.0, 80.0));
            let mut scene = Scene::new();
            scene.axes([0.0; 3], 1.0, 1.0, [egui::Color32::WHITE; 3]);
            paint(
                ui.painter(),
                rect,
                egui::Id::unique("view"),
                &OrbitCamera::default(),
                scene,
            );
        });
        let callbacks = output
            .shapes
            .iter()
            .filter(|s| matches!(s.shape, egui::Shape::Callback(_)))
            .count();
        assert_eq!(callbacks, 1, "one paint callback per view");
        // No renderer consumes the font atlas here.
        output.textures_delta.clear();
    }
}
