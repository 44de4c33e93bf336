//! What a 3D view draws: line segments and points in world coordinates, as plain CPU data.
//!
//! A [`Scene`] knows nothing about the simulation; the app fills one per view and per frame with
//! the builder methods and hands it to [`crate::render::paint`]. Coordinates are `f32` world
//! coordinates in whatever frame and unit the view uses (the app passes NED metres or NED metres
//! per second directly); sizes are in egui points (logical pixels), so a 1-point line here is as
//! thick as a 1-point egui stroke at any display scale.
//!
//! Colours are egui's [`Color32`] (sRGB-encoded 8-bit channels, premultiplied alpha). The shaders
//! decode them exactly the way egui-wgpu decodes its own vertex colours (and convert to linear
//! only when the target format is sRGB, as egui-wgpu does), so a colour looks the same in a 3D
//! view as in any egui widget, natively and on the web. The renderer chooses no colour itself:
//! the app's come from its theme.
//!
//! Entries with a non-finite coordinate or size are kept here but skipped when drawn, so a NaN in
//! a simulated trajectory breaks a polyline instead of corrupting the frame.

use std::f32::consts::{FRAC_PI_3, FRAC_PI_6, TAU};

use eframe::egui::Color32;

/// Line width of [`Scene::grid`] lines [points].
pub const GRID_WIDTH_PT: f32 = 1.0;
/// Width of the outline of a [`Scene::ring_point`] [points].
pub const RING_WIDTH_PT: f32 = 2.0;
/// Number of straight segments approximating one circle of [`Scene::circle`] and
/// [`Scene::wire_sphere`]; 48 keeps the chord error below half a pixel for a 400-pixel circle.
pub const CIRCLE_SEGMENTS: usize = 48;
/// Upper bound on the lines [`Scene::grid`] draws in each direction, whatever the step.
pub const MAX_GRID_LINES: usize = 501;

/// A world axis, used to name the normal of a plane.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Axis {
    /// The first coordinate (north in NED).
    X,
    /// The second coordinate (east in NED).
    Y,
    /// The third coordinate (down in NED).
    Z,
}

impl Axis {
    /// Index of this axis in a `[f32; 3]`.
    #[must_use]
    pub const fn index(self) -> usize {
        match self {
            Self::X => 0,
            Self::Y => 1,
            Self::Z => 2,
        }
    }

    /// The two other axes, in cyclic order (`X → (Y, Z)`, `Y → (Z, X)`, `Z → (X, Y)`).
    #[must_use]
    pub const fn others(self) -> (Self, Self) {
        match self {
            Self::X => (Self::Y, Self::Z),
            Self::Y => (Self::Z, Self::X),
            Self::Z => (Self::X, Self::Y),
        }
    }

    fn unit(self) -> [f32; 3] {
        let mut v = [0.0; 3];
        v[self.index()] = 1.0;
        v
    }
}

/// A straight 3D line segment drawn with a constant screen-space width and round caps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// First end point [world units].
    pub a: [f32; 3],
    /// Second end point [world units].
    pub b: [f32; 3],
    /// Colour.
    pub color: Color32,
    /// Width on screen [points]; lines thinner than one physical pixel fade instead of thinning.
    pub width_pt: f32,
}

/// How a [`Point`] is filled.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PointStyle {
    /// A filled anti-aliased disc.
    Disc,
    /// A hollow circle whose outline is `width_pt` points wide, inside the point's diameter.
    Ring {
        /// Outline width [points].
        width_pt: f32,
    },
}

/// A 3D point drawn as a round screen-space marker of constant size.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point {
    /// Centre [world units].
    pub position: [f32; 3],
    /// Colour.
    pub color: Color32,
    /// Outer diameter on screen [points].
    pub size_pt: f32,
    /// Filled disc or hollow ring.
    pub style: PointStyle,
}

/// Everything one 3D view draws in one frame: segments first, then points on top, each in the
/// order given (there is no depth buffer, so later entries cover earlier ones).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Scene {
    /// Line segments, drawn first.
    pub segments: Vec<Segment>,
    /// Point markers, drawn after all segments.
    pub points: Vec<Point>,
}

impl Scene {
    /// An empty scene.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Whether the scene draws nothing.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.segments.is_empty() && self.points.is_empty()
    }

    /// Removes everything, keeping the allocations.
    pub fn clear(&mut self) {
        self.segments.clear();
        self.points.clear();
    }

    /// Appends everything from `other` (drawn after what is already here).
    pub fn extend(&mut self, other: Self) -> &mut Self {
        self.segments.extend(other.segments);
        self.points.extend(other.points);
        self
    }

    /// A line segment from `a` to `b` [world units], `width_pt` points wide.
    pub fn line(&mut self, a: [f32; 3], b: [f32; 3], color: Color32, width_pt: f32) -> &mut Self {
        self.segments.push(Segment {
            a,
            b,
            color,
            width_pt,
        });
        self
    }

    /// Segments joining consecutive points of `points` [world units]. A non-finite point breaks
    /// the line (the segments touching it are not drawn).
    pub fn polyline(
        &mut self,
        points: impl IntoIterator<Item = [f32; 3]>,
        color: Color32,
        width_pt: f32,
    ) -> &mut Self {
        let mut previous: Option<[f32; 3]> = None;
        for p in points {
            if let Some(a) = previous {
                self.line(a, p, color, width_pt);
            }
            previous = Some(p);
        }
        self
    }

    /// A filled disc at `p` [world units], `size_pt` points in diameter.
    pub fn point(&mut self, p: [f32; 3], color: Color32, size_pt: f32) -> &mut Self {
        self.points.push(Point {
            position: p,
            color,
            size_pt,
            style: PointStyle::Disc,
        });
        self
    }

    /// A hollow ring at `p` [world units], `size_pt` points in outer diameter with a
    /// [`RING_WIDTH_PT`] outline; drawn around a [`Self::point`] it marks the point as selected.
    pub fn ring_point(&mut self, p: [f32; 3], color: Color32, size_pt: f32) -> &mut Self {
        self.points.push(Point {
            position: p,
            color,
            size_pt,
            style: PointStyle::Ring {
                width_pt: RING_WIDTH_PT,
            },
        });
        self
    }

    /// A circle of `radius` [world units] around `center` in the plane normal to `normal`,
    /// approximated by [`CIRCLE_SEGMENTS`] segments.
    pub fn circle(
        &mut self,
        center: [f32; 3],
        normal: Axis,
        radius: f32,
        color: Color32,
        width_pt: f32,
    ) -> &mut Self {
        let (u, v) = normal.others();
        self.ellipse(
            center,
            scale(u.unit(), radius),
            scale(v.unit(), radius),
            color,
            width_pt,
        )
    }

    /// A wireframe sphere of `radius` [world units] around `center`: the three great circles in
    /// the coordinate planes plus latitude circles at ±30° and ±60° about the z axis (the vertical
    /// in NED). Used to show the compact support of a kernel.
    pub fn wire_sphere(
        &mut self,
        center: [f32; 3],
        radius: f32,
        color: Color32,
        width_pt: f32,
    ) -> &mut Self {
        for normal in [Axis::X, Axis::Y, Axis::Z] {
            self.circle(center, normal, radius, color, width_pt);
        }
        for latitude_rad in [-FRAC_PI_3, -FRAC_PI_6, FRAC_PI_6, FRAC_PI_3] {
            let ring_radius = radius * latitude_rad.cos();
            let ring_center = [
                center[0],
                center[1],
                center[2] + radius * latitude_rad.sin(),
            ];
            self.circle(ring_center, Axis::Z, ring_radius, color, width_pt);
        }
        self
    }

    /// The 12 edges of the axis-aligned box with opposite corners `lo` and `hi` [world units].
    pub fn wire_box(
        &mut self,
        lo: [f32; 3],
        hi: [f32; 3],
        color: Color32,
        width_pt: f32,
    ) -> &mut Self {
        let corner = |i: usize| {
            [
                if i & 1 == 0 { lo[0] } else { hi[0] },
                if i & 2 == 0 { lo[1] } else { hi[1] },
                if i & 4 == 0 { lo[2] } else { hi[2] },
            ]
        };
        // Each edge joins two corners whose indices differ in exactly one bit.
        for i in 0..8_usize {
            for bit in [1_usize, 2, 4] {
                if i & bit == 0 {
                    self.line(corner(i), corner(i | bit), color, width_pt);
                }
            }
        }
        self
    }

    /// Coordinate axes from `origin`, each `length` [world units] long, `width_pt` points wide,
    /// coloured `colors` = `[x, y, z]`.
    pub fn axes(
        &mut self,
        origin: [f32; 3],
        length: f32,
        width_pt: f32,
        colors: [Color32; 3],
    ) -> &mut Self {
        for (axis, color) in [Axis::X, Axis::Y, Axis::Z].into_iter().zip(colors) {
            let tip = add(origin, scale(axis.unit(), length));
            self.line(origin, tip, color, width_pt);
        }
        self
    }

    /// A square grid in the plane through `center` normal to `normal`, covering
    /// `±half_extent` [world units] in both in-plane directions with lines every `step`
    /// [world units], measured from `center`, [`GRID_WIDTH_PT`] wide. Draws nothing for a
    /// non-positive or non-finite step or extent; at most [`MAX_GRID_LINES`] lines per direction.
    pub fn grid(
        &mut self,
        center: [f32; 3],
        half_extent: f32,
        step: f32,
        normal: Axis,
        color: Color32,
    ) -> &mut Self {
        let valid = |x: f32| x.is_finite() && x > 0.0;
        if !valid(half_extent) || !valid(step) {
            return self;
        }
        let max_half_count = (MAX_GRID_LINES - 1) / 2;
        // The float-to-int cast saturates, and the ratio is positive and finite here.
        let half_count = ((half_extent / step).floor() as usize).min(max_half_count);
        let (u, v) = normal.others();
        let (u, v) = (u.unit(), v.unit());
        for (across, along) in [(u, v), (v, u)] {
            let start = add(center, scale(along, -half_extent));
            let end = add(center, scale(along, half_extent));
            for k in 0..=2 * half_count {
                let offset = scale(across, (k as f32 - half_count as f32) * step);
                self.line(add(start, offset), add(end, offset), color, GRID_WIDTH_PT);
            }
        }
        self
    }

    /// The axis-aligned bounding box `(lo, hi)` of all finite segment end points and point
    /// centres [world units], or `None` for a scene with none; feed it to
    /// [`crate::render::OrbitCamera::fit`].
    #[must_use]
    pub fn bounds(&self) -> Option<([f32; 3], [f32; 3])> {
        let positions = self
            .segments
            .iter()
            .flat_map(|s| [s.a, s.b])
            .chain(self.points.iter().map(|p| p.position))
            .filter(|p| p.iter().all(|c| c.is_finite()));
        positions.fold(None, |bounds, p| {
            let (lo, hi) = bounds.unwrap_or((p, p));
            Some((
                std::array::from_fn(|i| lo[i].min(p[i])),
                std::array::from_fn(|i| hi[i].max(p[i])),
            ))
        })
    }

    /// The closed curve `center + cos θ · u + sin θ · v`, θ ∈ [0, 2π).
    fn ellipse(
        &mut self,
        center: [f32; 3],
        u: [f32; 3],
        v: [f32; 3],
        color: Color32,
        width_pt: f32,
    ) -> &mut Self {
        let at = |k: usize| {
            let theta = TAU * k as f32 / CIRCLE_SEGMENTS as f32;
            add(center, add(scale(u, theta.cos()), scale(v, theta.sin())))
        };
        self.polyline((0..=CIRCLE_SEGMENTS).map(at), color, width_pt)
    }
}

fn add(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn scale(a: [f32; 3], s: f32) -> [f32; 3] {
    [a[0] * s, a[1] * s, a[2] * s]
}

#[cfg(test)]
mod tests {
    //! Builder geometry: counts and positions follow from the definitions, so exact up to `f32`
    //! rounding of sines and cosines (tolerance 1e-5 relative to unit radius).

    use super::*;

    const WHITE: Color32 = Color32::WHITE;

    fn distance(a: [f32; 3], b: [f32; 3]) -> f32 {
        let d = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
        (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
    }

    #[test]
    fn wire_box_has_twelve_unit_edges_on_a_unit_cube() {
        let mut scene = Scene::new();
        scene.wire_box([0.0; 3], [1.0; 3], WHITE, 1.0);
        assert_eq!(scene.segments.len(), 12);
        for s in &scene.segments {
            assert!(
                (distance(s.a, s.b) - 1.0).abs() < 1e-6,
                "edge {s:?} is not axis aligned"
            );
        }
        assert_eq!(scene.bounds(), Some(([0.0; 3], [1.0; 3])));
    }

    #[test]
    fn wire_sphere_stays_on_the_sphere() {
        let center = [1.0, -2.0, 3.0];
        let mut scene = Scene::new();
        scene.wire_sphere(center, 2.0, WHITE, 1.0);
        assert_eq!(scene.segments.len(), 7 * CIRCLE_SEGMENTS);
        for s in &scene.segments {
            let r = distance(s.a, center);
            assert!((r - 2.0).abs() < 2e-5, "vertex {:?} at radius {r}", s.a);
        }
    }

    #[test]
    fn grid_counts_lines_and_caps_them() {
        let mut scene = Scene::new();
        scene.grid([0.0; 3], 2.0, 1.0, Axis::Z, WHITE);
        assert_eq!(scene.segments.len(), 2 * 5);
        assert!(
            scene
                .segments
                .iter()
                .all(|s| s.a[2] == 0.0 && s.b[2] == 0.0)
        );

        let mut dense = Scene::new();
        dense.grid([0.0; 3], 1.0e6, 1.0e-6, Axis::Y, WHITE);
        assert_eq!(dense.segments.len(), 2 * MAX_GRID_LINES);

        let mut invalid = Scene::new();
        invalid.grid([0.0; 3], 1.0, 0.0, Axis::X, WHITE);
        invalid.grid([0.0; 3], f32::NAN, 1.0, Axis::X, WHITE);
        assert!(invalid.is_empty());
    }

    #[test]
    fn polyline_joins_consecutive_points_and_bounds_skip_nan() {
        let mut scene = Scene::new();
        scene.polyline(
            [
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [f32::NAN, 0.0, 0.0],
                [1.0, 2.0, 0.0],
            ],
            WHITE,
            2.0,
        );
        assert_eq!(scene.segments.len(), 3);
        assert_eq!(scene.segments[0].b, [1.0, 0.0, 0.0]);
        assert_eq!(scene.bounds(), Some(([0.0; 3], [1.0, 2.0, 0.0])));
        assert_eq!(Scene::new().bounds(), None);
    }

    #[test]
    fn axes_take_their_colours_in_x_y_z_order() {
        let mut scene = Scene::new();
        let rgb = [Color32::RED, Color32::GREEN, Color32::BLUE];
        scene.axes([0.0; 3], 2.0, 1.0, rgb);
        let colors: Vec<_> = scene.segments.iter().map(|s| s.color).collect();
        assert_eq!(colors, rgb);
        assert_eq!(scene.segments[0].b, [2.0, 0.0, 0.0]);
        assert_eq!(scene.segments[2].b, [0.0, 0.0, 2.0]);
    }
}
