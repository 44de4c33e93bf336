// Scene shader for the 3D views: instanced screen-space line segments and point markers.
//
// Two pipelines share this module and one uniform block:
// * segments: `vs_segment` + `fs_segment_{gamma,linear}`; one instance per segment, 6 vertices;
// * points:   `vs_point`   + `fs_point_{gamma,linear}`;   one instance per point,   6 vertices.
// The `_gamma` fragment entry points are for non-sRGB targets (what egui-wgpu prefers: blend in
// gamma space, like egui), `_linear` for sRGB targets (decode to linear, like egui-wgpu does).
//
// Constraints kept for WebGL2 (wgpu's GL backend): uniform buffer only, no storage buffers, no
// arrays indexed at run time, vertex and instance attributes only.
//
// Coordinate spaces:
// * world → clip with `u.view_proj` (wgpu clip space, depth z/w in [0, 1]);
// * "rect pixels": physical pixels relative to the centre of the callback's rect, y up;
// * "rect NDC" = rect pixels / (rect_size_px / 2), in [-1, 1] over the rect;
// * viewport NDC = rect NDC * ndc_scale + ndc_offset. The two differ only when the rect is
//   partly outside the window and egui clamps the viewport to the screen.

struct Locals {
    view_proj: mat4x4<f32>,
    // Size of the callback rect [physical pixels].
    rect_size_px: vec2<f32>,
    // Rect NDC → viewport NDC.
    ndc_scale: vec2<f32>,
    ndc_offset: vec2<f32>,
    // Physical pixels per egui point; instance sizes are in points.
    pixels_per_point: f32,
    _padding: f32,
};

@group(0) @binding(0) var<uniform> u: Locals;

// Segments are clipped to |x|, |y| <= GUARD_NDC * w before the perspective division, so a segment
// passing close to the eye cannot produce huge screen coordinates. 2 leaves half a viewport of
// margin for wide lines and round caps.
const GUARD_NDC: f32 = 2.0;
// Anti-aliasing margin added around every quad [physical pixels].
const FEATHER_PX: f32 = 1.0;

// Corner `vertex_index` of the two triangles (0,0) (1,0) (0,1) | (0,1) (1,0) (1,1) of a unit quad.
fn quad_corner(vertex_index: u32) -> vec2<f32> {
    let i = vertex_index % 6u;
    return vec2<f32>(f32((0x32u >> i) & 1u), f32((0x2Cu >> i) & 1u));
}

// Rect pixels → clip position of the viewport (no depth test, so depth is a constant 0).
fn clip_from_rect_px(p: vec2<f32>) -> vec4<f32> {
    let ndc = p / (0.5 * u.rect_size_px) * u.ndc_scale + u.ndc_offset;
    return vec4<f32>(ndc, 0.0, 1.0);
}

// Clip-space point → rect pixels (requires c.w > 0).
fn rect_px_from_clip(c: vec4<f32>) -> vec2<f32> {
    return c.xy / c.w * (0.5 * u.rect_size_px);
}

// A position outside the clip volume: all six vertices there make empty triangles.
const CULLED: vec4<f32> = vec4<f32>(2.0, 2.0, 2.0, 1.0);

// One Liang–Barsky step: narrows the parameter interval `t` of the segment whose end points
// have signed distances `a`, `b` (inside >= 0) to a clip plane. An empty result has t.x > t.y.
fn clip_plane(t: vec2<f32>, a: f32, b: f32) -> vec2<f32> {
    if a < 0.0 && b < 0.0 {
        return vec2<f32>(1.0, 0.0);
    }
    if a < 0.0 {
        return vec2<f32>(max(t.x, a / (a - b)), t.y);
    }
    if b < 0.0 {
        return vec2<f32>(t.x, min(t.y, a / (a - b)));
    }
    return t;
}

// The part of the clip-space segment c0–c1 in front of the near plane (z >= 0) and inside the
// guard band, as an interval of the segment parameter.
fn clip_segment(c0: vec4<f32>, c1: vec4<f32>) -> vec2<f32> {
    var t = vec2<f32>(0.0, 1.0);
    t = clip_plane(t, c0.z, c1.z);
    t = clip_plane(t, GUARD_NDC * c0.w - c0.x, GUARD_NDC * c1.w - c1.x);
    t = clip_plane(t, GUARD_NDC * c0.w + c0.x, GUARD_NDC * c1.w + c1.x);
    t = clip_plane(t, GUARD_NDC * c0.w - c0.y, GUARD_NDC * c1.w - c1.y);
    t = clip_plane(t, GUARD_NDC * c0.w + c0.y, GUARD_NDC * c1.w + c1.y);
    return t;
}

// 0-1 linear from 0-1 sRGB gamma (as in egui-wgpu's egui.wgsl).
fn linear_from_gamma_rgb(srgb: vec3<f32>) -> vec3<f32> {
    let cutoff = srgb < vec3<f32>(0.04045);
    let lower = srgb / vec3<f32>(12.92);
    let higher = pow((srgb + vec3<f32>(0.055)) / vec3<f32>(1.055), vec3<f32>(2.4));
    return select(higher, lower, cutoff);
}

// Premultiplied gamma colour for an sRGB target, converted like egui-wgpu's
// `fs_main_linear_framebuffer` does.
fn to_linear_target(color_gamma: vec4<f32>) -> vec4<f32> {
    return vec4<f32>(linear_from_gamma_rgb(color_gamma.rgb), color_gamma.a);
}

// ---------------------------------------------------------------------------------------------
// Segments

struct SegmentInstance {
    @builtin(vertex_index) vertex_index: u32,
    // End points [world units].
    @location(0) p0: vec3<f32>,
    @location(1) p1: vec3<f32>,
    // Premultiplied sRGB-gamma colour (egui Color32 as Unorm8x4).
    @location(2) color: vec4<f32>,
    // Width [points].
    @location(3) width_pt: f32,
    // Bit 0: round cap at p0, bit 1: round cap at p1; a clear bit is a butt end, used where the
    // segment continues a polyline so translucent joints are not covered twice.
    @location(4) caps: u32,
};

struct SegmentVarying {
    @builtin(position) position: vec4<f32>,
    @location(0) color: vec4<f32>,
    // Fragment position relative to the first end point [physical pixels]: x along the
    // segment, y across it.
    @location(1) local_px: vec2<f32>,
    // x: segment length on screen, y: half width [physical pixels], z: coverage factor for lines
    // thinner than one pixel. Constant over the instance.
    @location(2) shape: vec3<f32>,
    // 1 for a round cap at the start (x) and end (y), 0 for a butt end. Constant over the instance.
    @location(3) round_caps: vec2<f32>,
};

@vertex
fn vs_segment(in: SegmentInstance) -> SegmentVarying {
    var out: SegmentVarying;
    out.color = in.color;
    out.local_px = vec2<f32>(0.0);
    out.shape = vec3<f32>(0.0);
    out.round_caps = vec2<f32>(0.0);
    out.position = CULLED;

    let c0 = u.view_proj * vec4<f32>(in.p0, 1.0);
    let c1 = u.view_proj * vec4<f32>(in.p1, 1.0);
    let t = clip_segment(c0, c1);
    if t.x > t.y {
        return out;
    }
    let s0 = rect_px_from_clip(mix(c0, c1, t.x));
    let s1 = rect_px_from_clip(mix(c0, c1, t.y));

    let delta = s1 - s0;
    let length_px = length(delta);
    var along = vec2<f32>(1.0, 0.0);
    if length_px > 1e-4 {
        along = delta / length_px;
    }
    let across = vec2<f32>(-along.y, along.x);

    // Lines thinner than a pixel are drawn one pixel wide and faded, as egui's feathering does.
    let width_px = max(in.width_pt * u.pixels_per_point, 0.0);
    let coverage = min(width_px, 1.0);
    let half_width = 0.5 * max(width_px, 1.0);
    let extent = half_width + FEATHER_PX;
    let round_caps = vec2<f32>(f32(in.caps & 1u), f32((in.caps >> 1u) & 1u));
    // A round cap needs the half width beyond the end point, a butt end only the feather.
    let start_extent = FEATHER_PX + half_width * round_caps.x;
    let end_extent = FEATHER_PX + half_width * round_caps.y;

    let corner = quad_corner(in.vertex_index);
    let local = vec2<f32>(
        mix(-start_extent, length_px + end_extent, corner.x),
        mix(-extent, extent, corner.y),
    );
    out.position = clip_from_rect_px(s0 + along * local.x + across * local.y);
    out.local_px = local;
    out.shape = vec3<f32>(length_px, half_width, coverage);
    out.round_caps = round_caps;
    return out;
}

// Coverage of the segment at the fragment: a band of the half width around the segment, closed
// by half discs at round ends and by one-pixel ramps centred on butt ends (so two butt ends that
// meet add up to full coverage).
fn segment_alpha(in: SegmentVarying) -> f32 {
    let length_px = in.shape.x;
    let half_width = in.shape.y;
    let x = in.local_px.x;
    let beyond = x - clamp(x, 0.0, length_px);
    let round_start = in.round_caps.x > 0.5;
    let round_end = in.round_caps.y > 0.5;
    let in_round_cap = (beyond < 0.0 && round_start) || (beyond > 0.0 && round_end);
    var distance_px = abs(in.local_px.y);
    if in_round_cap {
        distance_px = length(vec2<f32>(beyond, in.local_px.y));
    }
    var along = 1.0;
    if !round_start {
        along = along * clamp(x + 0.5, 0.0, 1.0);
    }
    if !round_end {
        along = along * clamp(length_px - x + 0.5, 0.0, 1.0);
    }
    return clamp(half_width + 0.5 - distance_px, 0.0, 1.0) * along * in.shape.z;
}

@fragment
fn fs_segment_gamma(in: SegmentVarying) -> @location(0) vec4<f32> {
    return in.color * segment_alpha(in);
}

@fragment
fn fs_segment_linear(in: SegmentVarying) -> @location(0) vec4<f32> {
    return to_linear_target(in.color * segment_alpha(in));
}

// ---------------------------------------------------------------------------------------------
// Points

struct PointInstance {
    @builtin(vertex_index) vertex_index: u32,
    // Centre [world units].
    @location(0) center: vec3<f32>,
    // Premultiplied sRGB-gamma colour (egui Color32 as Unorm8x4).
    @location(1) color: vec4<f32>,
    // Outer diameter [points].
    @location(2) diameter_pt: f32,
    // Outline width of a ring [points]; 0 for a filled disc.
    @location(3) ring_width_pt: f32,
};

struct PointVarying {
    @builtin(position) position: vec4<f32>,
    @location(0) color: vec4<f32>,
    // Fragment position relative to the centre [physical pixels].
    @location(1) local_px: vec2<f32>,
    // x: outer radius, y: ring width (0 = disc) [physical pixels], z: coverage factor for points
    // smaller than one pixel. Constant over the instance.
    @location(2) shape: vec3<f32>,
};

@vertex
fn vs_point(in: PointInstance) -> PointVarying {
    var out: PointVarying;
    out.color = in.color;
    out.local_px = vec2<f32>(0.0);
    out.shape = vec3<f32>(0.0);
    out.position = CULLED;

    let c = u.view_proj * vec4<f32>(in.center, 1.0);
    // Behind the near plane, or far outside the view.
    if c.z < 0.0 || abs(c.x) > GUARD_NDC * c.w || abs(c.y) > GUARD_NDC * c.w {
        return out;
    }
    let center_px = rect_px_from_clip(c);
    let diameter_px = max(in.diameter_pt * u.pixels_per_point, 0.0);
    let radius = 0.5 * max(diameter_px, 1.0);
    let extent = radius + FEATHER_PX;
    let corner = quad_corner(in.vertex_index) * 2.0 - vec2<f32>(1.0);
    let local = corner * extent;
    out.position = clip_from_rect_px(center_px + local);
    out.local_px = local;
    out.shape = vec3<f32>(radius, max(in.ring_width_pt * u.pixels_per_point, 0.0), min(diameter_px, 1.0));
    return out;
}

// Coverage of the disc, or of the ring between radius - ring width and radius.
fn point_alpha(in: PointVarying) -> f32 {
    let radius = in.shape.x;
    let ring_width = in.shape.y;
    let r = length(in.local_px);
    var alpha = clamp(radius + 0.5 - r, 0.0, 1.0);
    if ring_width > 0.0 {
        let inner = max(radius - max(ring_width, 1.0), 0.0);
        alpha = alpha * clamp(r - inner + 0.5, 0.0, 1.0);
    }
    return alpha * in.shape.z;
}

@fragment
fn fs_point_gamma(in: PointVarying) -> @location(0) vec4<f32> {
    return in.color * point_alpha(in);
}

@fragment
fn fs_point_linear(in: PointVarying) -> @location(0) vec4<f32> {
    return to_linear_target(in.color * point_alpha(in));
}
