//! The egui-wgpu paint callback: uploads one view's snapshot in `prepare` and draws it in `paint`.
//!
//! GPU objects live in [`SceneResources`] inside the renderer's `callback_resources`: the
//! pipelines (created once by [`super::install`]) and, per view id, a uniform buffer with its bind
//! group and two instance buffers that grow by powers of two. Without the resources (no wgpu, or
//! `install` never called) both steps return quietly.

use std::collections::HashMap;

use eframe::egui::{self, epaint::ViewportInPixels};
use eframe::egui_wgpu::{self, wgpu};

use super::pipeline::{Pipelines, PointInstance, SegmentInstance, Uniforms};

/// A view unused for this many frames has its buffers freed (they are recreated on demand).
const EVICT_AFTER_FRAMES: u64 = 600;
/// Smallest instance buffer allocated [bytes].
const MIN_INSTANCE_BUFFER_BYTES: u64 = 4096;

/// Everything the renderer keeps between frames.
pub(crate) struct SceneResources {
    pipelines: Pipelines,
    views: HashMap<egui::Id, ViewBuffers>,
}

impl SceneResources {
    pub fn new(pipelines: Pipelines) -> Self {
        Self {
            pipelines,
            views: HashMap::new(),
        }
    }
}

/// The GPU buffers of one view.
struct ViewBuffers {
    uniforms: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    segments: InstanceBuffer,
    points: InstanceBuffer,
    /// egui frame number of the last `prepare` for this view.
    last_used_frame: u64,
}

impl ViewBuffers {
    fn new(device: &wgpu::Device, layout: &wgpu::BindGroupLayout) -> Self {
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("rkhs_mrac_scene_locals"),
            size: size_of::<Uniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("rkhs_mrac_scene_locals"),
            layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: uniforms.as_entire_binding(),
            }],
        });
        Self {
            uniforms,
            bind_group,
            segments: InstanceBuffer::new("rkhs_mrac_scene_segments", size_of::<SegmentInstance>()),
            points: InstanceBuffer::new("rkhs_mrac_scene_points", size_of::<PointInstance>()),
            last_used_frame: 0,
        }
    }
}

/// A vertex buffer of fixed-size instances that grows to the next power of two when needed.
struct InstanceBuffer {
    label: &'static str,
    stride: u64,
    buffer: Option<wgpu::Buffer>,
    /// Instances written by the last upload (what `paint` draws).
    count: u32,
}

impl InstanceBuffer {
    fn new(label: &'static str, stride: usize) -> Self {
        Self {
            label,
            stride: stride as u64,
            buffer: None,
            count: 0,
        }
    }

    /// Uploads `instances`, growing the buffer if needed. If the device cannot hold them all,
    /// uploads as many as fit.
    fn upload<T: bytemuck::Pod>(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        instances: &[T],
    ) {
        let max_bytes = device.limits().max_buffer_size;
        let max_count = (max_bytes / self.stride).min(u64::from(u32::MAX));
        let count = (instances.len() as u64).min(max_count);
        self.count = 0;
        if count == 0 {
            return;
        }
        let needed = count * self.stride;
        let capacity = self.buffer.as_ref().map_or(0, wgpu::Buffer::size);
        if needed > capacity {
            let size = needed
                .next_power_of_two()
                .max(MIN_INSTANCE_BUFFER_BYTES)
                .min(max_count * self.stride);
            self.buffer = Some(device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(self.label),
                size,
                usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }));
        }
        // `count` is at most `instances.len()` and `u32::MAX`, by construction of `max_count`.
        let (Some(buffer), Some(written)) = (&self.buffer, instances.get(..count as usize)) else {
            return;
        };
        queue.write_buffer(buffer, 0, bytemuck::cast_slice(written));
        self.count = count as u32;
    }

    /// Binds the uploaded instances to vertex slot 0 and draws 6 vertices for each.
    fn draw(&self, render_pass: &mut wgpu::RenderPass<'static>, pipeline: &wgpu::RenderPipeline) {
        let Some(buffer) = &self.buffer else {
            return;
        };
        if self.count == 0 {
            return;
        }
        render_pass.set_pipeline(pipeline);
        render_pass.set_vertex_buffer(0, buffer.slice(..u64::from(self.count) * self.stride));
        render_pass.draw(0..6, 0..self.count);
    }
}

/// One view's frame: an owned snapshot of everything the GPU needs.
pub(crate) struct SceneCallback {
    /// Which view's buffers to use.
    pub view_id: egui::Id,
    /// The callback rect [points]; equals `PaintCallbackInfo::viewport`.
    pub rect: egui::Rect,
    /// World → clip for the rect's aspect ratio, column-major.
    pub view_proj: [[f32; 4]; 4],
    /// Segment instances, drawn first.
    pub segments: Vec<SegmentInstance>,
    /// Point instances, drawn over the segments.
    pub points: Vec<PointInstance>,
    /// egui's frame counter when the callback was made, for evicting unused views.
    pub frame_nr: u64,
}

impl SceneCallback {
    /// The uniforms for drawing `self.rect` on a screen described by `screen`.
    ///
    /// egui clamps the callback's viewport to the screen; when the rect sticks out, the shader
    /// maps rect NDC into the clamped viewport's NDC so the image is cropped, not squeezed.
    fn uniforms(&self, screen: &egui_wgpu::ScreenDescriptor) -> Uniforms {
        let ppp = screen.pixels_per_point;
        // The same rounding egui uses for the viewport, without the clamping.
        let left = (ppp * self.rect.min.x).round();
        let top = (ppp * self.rect.min.y).round();
        let width = ((ppp * self.rect.max.x).round() - left).max(1.0);
        let height = ((ppp * self.rect.max.y).round() - top).max(1.0);
        let viewport = ViewportInPixels::from_points(&self.rect, ppp, screen.size_in_pixels);
        let vp_width = (viewport.width_px as f32).max(1.0);
        let vp_height = (viewport.height_px as f32).max(1.0);
        Uniforms {
            view_proj: self.view_proj,
            rect_size_px: [width, height],
            ndc_scale: [width / vp_width, height / vp_height],
            ndc_offset: [
                (2.0 * (left - viewport.left_px as f32) + width) / vp_width - 1.0,
                1.0 - (2.0 * (top - viewport.top_px as f32) + height) / vp_height,
            ],
            pixels_per_point: ppp,
            padding: 0.0,
        }
    }
}

impl egui_wgpu::CallbackTrait for SceneCallback {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        screen_descriptor: &egui_wgpu::ScreenDescriptor,
        _egui_encoder: &mut wgpu::CommandEncoder,
        callback_resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        let Some(resources) = callback_resources.get_mut::<SceneResources>() else {
            return Vec::new();
        };
        let frame_nr = self.frame_nr;
        resources
            .views
            .retain(|_, view| view.last_used_frame.saturating_add(EVICT_AFTER_FRAMES) >= frame_nr);
        let layout = &resources.pipelines.bind_group_layout;
        let view = resources
            .views
            .entry(self.view_id)
            .or_insert_with(|| ViewBuffers::new(device, layout));
        view.last_used_frame = frame_nr;
        queue.write_buffer(
            &view.uniforms,
            0,
            bytemuck::bytes_of(&self.uniforms(screen_descriptor)),
        );
        view.segments.upload(device, queue, &self.segments);
        view.points.upload(device, queue, &self.points);
        Vec::new()
    }

    fn paint(
        &self,
        info: egui::PaintCallbackInfo,
        render_pass: &mut wgpu::RenderPass<'static>,
        callback_resources: &egui_wgpu::CallbackResources,
    ) {
        let Some(resources) = callback_resources.get::<SceneResources>() else {
            return;
        };
        let Some(view) = resources.views.get(&self.view_id) else {
            return;
        };
        let viewport = info.viewport_in_pixels();
        let clip = info.clip_rect_in_pixels();
        if viewport.width_px <= 0
            || viewport.height_px <= 0
            || clip.width_px <= 0
            || clip.height_px <= 0
        {
            return;
        }
        render_pass.set_viewport(
            viewport.left_px as f32,
            viewport.top_px as f32,
            viewport.width_px as f32,
            viewport.height_px as f32,
            0.0,
            1.0,
        );
        // Both rects are clamped to the screen by egui, so the casts cannot wrap.
        render_pass.set_scissor_rect(
            clip.left_px as u32,
            clip.top_px as u32,
            clip.width_px as u32,
            clip.height_px as u32,
        );
        render_pass.set_bind_group(0, &view.bind_group, &[]);
        view.segments
            .draw(render_pass, &resources.pipelines.segments);
        view.points.draw(render_pass, &resources.pipelines.points);
    }
}

#[cfg(test)]
mod tests {
    //! Uniform set-up: the rect → viewport mapping is affine and exact up to `f32` rounding
    //! (tolerance 1e-5 in NDC, i.e. far below a pixel).

    use super::*;

    fn callback(rect: egui::Rect) -> SceneCallback {
        SceneCallback {
            view_id: egui::Id::unique("test_view"),
            rect,
            view_proj: [[0.0; 4]; 4],
            segments: Vec::new(),
            points: Vec::new(),
            frame_nr: 0,
        }
    }

    /// Viewport NDC of rect NDC `ndc` under `u`.
    fn viewport_ndc(u: &Uniforms, ndc: [f32; 2]) -> [f32; 2] {
        [
            ndc[0] * u.ndc_scale[0] + u.ndc_offset[0],
            ndc[1] * u.ndc_scale[1] + u.ndc_offset[1],
        ]
    }

    #[test]
    fn a_rect_inside_the_screen_maps_to_its_viewport_unchanged() {
        let rect = egui::Rect::from_min_max(egui::pos2(10.0, 20.0), egui::pos2(110.0, 70.0));
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [800, 600],
            pixels_per_point: 2.0,
        };
        let u = callback(rect).uniforms(&screen);
        assert_eq!(u.rect_size_px, [200.0, 100.0]);
        assert_eq!(u.ndc_scale, [1.0, 1.0]);
        assert_eq!(u.ndc_offset, [0.0, 0.0]);
        assert_eq!(u.pixels_per_point, 2.0);
    }

    #[test]
    fn a_rect_sticking_out_of_the_screen_is_cropped_not_squeezed() {
        // 200 × 100 px rect whose left 50 px and bottom 20 px are off a 400 × 300 px screen.
        let rect = egui::Rect::from_min_max(egui::pos2(-50.0, 220.0), egui::pos2(150.0, 320.0));
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [400, 300],
            pixels_per_point: 1.0,
        };
        let u = callback(rect).uniforms(&screen);
        // The clamped viewport is x ∈ [0, 150], y ∈ [220, 300] (80 px tall).
        let expect = |ndc: [f32; 2], want: [f32; 2]| {
            let got = viewport_ndc(&u, ndc);
            let error = (got[0] - want[0]).abs().max((got[1] - want[1]).abs());
            assert!(error < 1e-5, "rect NDC {ndc:?} → {got:?}, want {want:?}");
        };
        // Rect's right edge is the viewport's right edge; its left edge lies 50 px beyond the
        // viewport's left edge: 2·(−50)/150 − 1.
        expect([1.0, 1.0], [1.0, 1.0]);
        expect([-1.0, 1.0], [-1.0 - 100.0 / 150.0, 1.0]);
        // Rect's bottom edge lies 20 px below the viewport's: −1 − 2·20/80.
        expect([1.0, -1.0], [1.0, -1.5]);
    }
}
