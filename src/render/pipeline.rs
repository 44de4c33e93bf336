//! GPU-side data layouts and the two render pipelines of `scene.wgsl`.
//!
//! Everything here is vertices and matrices; the mapping from [`super::Scene`] lives in
//! `mod.rs`. The `#[repr(C)]` structs must match the WGSL declarations byte for byte: sizes are
//! asserted at compile time, and `tests/shaders.rs` checks the WGSL side.

use eframe::egui_wgpu::wgpu;

/// The shader source (validated by naga in `tests/shaders.rs`).
pub(crate) const SHADER_SOURCE: &str = include_str!("scene.wgsl");

/// Uniform block `Locals` of `scene.wgsl` (96 bytes, a multiple of 16 as WebGL2 requires).
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub(crate) struct Uniforms {
    /// World → wgpu clip space, column-major.
    pub view_proj: [[f32; 4]; 4],
    /// Size of the callback rect [physical pixels].
    pub rect_size_px: [f32; 2],
    /// Rect NDC → viewport NDC scale (1 unless the rect is partly off screen).
    pub ndc_scale: [f32; 2],
    /// Rect NDC → viewport NDC offset (0 unless the rect is partly off screen).
    pub ndc_offset: [f32; 2],
    /// Physical pixels per egui point.
    pub pixels_per_point: f32,
    /// Pads the block to 96 bytes.
    pub padding: f32,
}

/// One segment instance of `vs_segment` (36 bytes).
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub(crate) struct SegmentInstance {
    /// First end point [world units].
    pub p0: [f32; 3],
    /// Second end point [world units].
    pub p1: [f32; 3],
    /// Premultiplied sRGB colour bytes (egui `Color32::to_array`).
    pub color: [u8; 4],
    /// Width [points].
    pub width_pt: f32,
    /// [`ROUND_START`] | [`ROUND_END`], or neither for butt ends.
    pub caps: u32,
}

/// [`SegmentInstance::caps`] bit: round cap at `p0`.
pub(crate) const ROUND_START: u32 = 1;
/// [`SegmentInstance::caps`] bit: round cap at `p1`.
pub(crate) const ROUND_END: u32 = 2;

/// One point instance of `vs_point` (24 bytes).
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub(crate) struct PointInstance {
    /// Centre [world units].
    pub center: [f32; 3],
    /// Premultiplied sRGB colour bytes (egui `Color32::to_array`).
    pub color: [u8; 4],
    /// Outer diameter [points].
    pub diameter_pt: f32,
    /// Ring outline width [points]; 0 for a filled disc.
    pub ring_width_pt: f32,
}

const _: () = assert!(size_of::<Uniforms>() == 96);
const _: () = assert!(size_of::<SegmentInstance>() == 36);
const _: () = assert!(size_of::<PointInstance>() == 24);

const SEGMENT_ATTRIBUTES: [wgpu::VertexAttribute; 5] = wgpu::vertex_attr_array![
    0 => Float32x3, 1 => Float32x3, 2 => Unorm8x4, 3 => Float32, 4 => Uint32
];
const POINT_ATTRIBUTES: [wgpu::VertexAttribute; 4] =
    wgpu::vertex_attr_array![0 => Float32x3, 1 => Unorm8x4, 2 => Float32, 3 => Float32];

/// How egui-wgpu's render pass is set up, which every pipeline drawing into it must match.
///
/// egui-wgpu 0.37 does not expose this on its `RenderState`, so the app states it:
/// `msaa_samples` is eframe's `NativeOptions::multisampling` (always 1 on the web) and
/// `depth_stencil_format` is `egui_wgpu::depth_format_from_bits(depth_buffer, stencil_buffer)`.
/// The default matches eframe's defaults: no multisampling, no depth buffer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PassConfig {
    /// Samples per pixel of the render target (0 and 1 both mean no MSAA, as in egui-wgpu).
    pub msaa_samples: u32,
    /// Depth/stencil attachment format of the pass, if it has one. The scene neither tests nor
    /// writes depth.
    pub depth_stencil_format: Option<wgpu::TextureFormat>,
}

impl Default for PassConfig {
    fn default() -> Self {
        Self {
            msaa_samples: 1,
            depth_stencil_format: None,
        }
    }
}

/// The compiled pipelines and the layout of the per-view bind group.
pub(crate) struct Pipelines {
    pub segments: wgpu::RenderPipeline,
    pub points: wgpu::RenderPipeline,
    pub bind_group_layout: wgpu::BindGroupLayout,
}

/// Premultiplied alpha, exactly egui-wgpu's blend state.
const PREMULTIPLIED_BLEND: wgpu::BlendState = wgpu::BlendState {
    color: wgpu::BlendComponent {
        src_factor: wgpu::BlendFactor::One,
        dst_factor: wgpu::BlendFactor::OneMinusSrcAlpha,
        operation: wgpu::BlendOperation::Add,
    },
    alpha: wgpu::BlendComponent {
        src_factor: wgpu::BlendFactor::OneMinusDstAlpha,
        dst_factor: wgpu::BlendFactor::One,
        operation: wgpu::BlendOperation::Add,
    },
};

impl Pipelines {
    /// Compiles the shader and builds both pipelines for `target_format` and `pass`.
    pub fn new(
        device: &wgpu::Device,
        target_format: wgpu::TextureFormat,
        pass: PassConfig,
    ) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("rkhs_mrac_scene"),
            source: wgpu::ShaderSource::Wgsl(SHADER_SOURCE.into()),
        });
        let bind_group_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("rkhs_mrac_scene_locals"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: wgpu::BufferSize::new(size_of::<Uniforms>() as u64),
                },
                count: None,
            }],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("rkhs_mrac_scene"),
            bind_group_layouts: &[Some(&bind_group_layout)],
            immediate_size: 0,
        });
        let stages = Stages {
            device,
            module: &module,
            layout: &layout,
            target_format,
            pass,
        };
        Self {
            segments: stages.pipeline(
                "rkhs_mrac_scene_segments",
                "segment",
                size_of::<SegmentInstance>(),
                &SEGMENT_ATTRIBUTES,
            ),
            points: stages.pipeline(
                "rkhs_mrac_scene_points",
                "point",
                size_of::<PointInstance>(),
                &POINT_ATTRIBUTES,
            ),
            bind_group_layout,
        }
    }
}

/// What both pipelines share: the shader module, the layout, the target and the pass.
struct Stages<'a> {
    device: &'a wgpu::Device,
    module: &'a wgpu::ShaderModule,
    layout: &'a wgpu::PipelineLayout,
    target_format: wgpu::TextureFormat,
    pass: PassConfig,
}

impl Stages<'_> {
    /// The pipeline of the shader's `vs_{stage}` / `fs_{stage}_*` entry points, one instance of
    /// `stride` bytes per primitive.
    fn pipeline(
        &self,
        label: &str,
        stage: &str,
        stride: usize,
        attributes: &[wgpu::VertexAttribute],
    ) -> wgpu::RenderPipeline {
        // Mirror egui-wgpu: decode to linear in the shader only for an sRGB target.
        let decode = if self.target_format.is_srgb() {
            "linear"
        } else {
            "gamma"
        };
        let vs_entry = format!("vs_{stage}");
        let fs_entry = format!("fs_{stage}_{decode}");
        self.device
            .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(self.layout),
                vertex: wgpu::VertexState {
                    module: self.module,
                    entry_point: Some(&vs_entry),
                    buffers: &[Some(wgpu::VertexBufferLayout {
                        array_stride: stride as wgpu::BufferAddress,
                        step_mode: wgpu::VertexStepMode::Instance,
                        attributes,
                    })],
                    compilation_options: wgpu::PipelineCompilationOptions::default(),
                },
                primitive: wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::TriangleList,
                    cull_mode: None,
                    ..wgpu::PrimitiveState::default()
                },
                depth_stencil: self.pass.depth_stencil_format.map(|format| {
                    wgpu::DepthStencilState {
                        format,
                        depth_write_enabled: Some(false),
                        depth_compare: Some(wgpu::CompareFunction::Always),
                        stencil: wgpu::StencilState::default(),
                        bias: wgpu::DepthBiasState::default(),
                    }
                }),
                multisample: wgpu::MultisampleState {
                    count: self.pass.msaa_samples.max(1),
                    mask: !0,
                    alpha_to_coverage_enabled: false,
                },
                fragment: Some(wgpu::FragmentState {
                    module: self.module,
                    entry_point: Some(&fs_entry),
                    targets: &[Some(wgpu::ColorTargetState {
                        format: self.target_format,
                        blend: Some(PREMULTIPLIED_BLEND),
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                    compilation_options: wgpu::PipelineCompilationOptions::default(),
                }),
                multiview_mask: None,
                cache: None,
            })
    }
}
