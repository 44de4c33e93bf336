//! An orbit camera: a perspective eye on a sphere around a target point, plus the pointer
//! interactions that move it (orbit, pan, zoom) and the screen ↔ world mappings the app needs to
//! pick and drag points.
//!
//! # Conventions
//! * World coordinates are right-handed; the unit is whatever the view shows (m or m/s).
//! * The eye sits at `target + distance · d`, where the unit offset
//!   `d = cos(pitch)·(cos(yaw)·h₁ + sin(yaw)·h₂) + sin(pitch)·u`, `u` is the screen-up world
//!   direction and `(h₁, h₂)` the horizontal reference axes of [`UpAxis`]. For NED
//!   (`UpAxis::NegZ`): `u = −z`, `h₁ = north`, `h₂ = east`, so `yaw` is the compass bearing of the
//!   eye seen from the target and `pitch > 0` looks down from above.
//! * View space is right-handed with the camera looking along −z; clip space is wgpu's
//!   (`x, y ∈ [−w, w]`, `z ∈ [0, w]`).
//! * Screen positions are egui points inside the view's `rect`, y down.

use eframe::egui::{self, PointerButton, Pos2, Rect, Vec2};
use nalgebra::{Matrix4, Point3, Vector3};
use serde::{Deserialize, Serialize};

/// Largest |pitch| [rad] (89°): keeps the view direction away from the up axis, where yaw would
/// be undefined.
pub const PITCH_LIMIT_RAD: f32 = 89.0 * std::f32::consts::PI / 180.0;
/// Orbit rate [rad per point of pointer motion]: a 400-point drag turns the view ≈ 180°.
pub const ORBIT_RAD_PER_POINT: f32 = 0.008;
/// Zoom rate for scroll wheels: one point of scroll scales the distance by `exp(−0.002)`, so a
/// typical 50-point wheel notch zooms by ≈ 10 %.
pub const ZOOM_PER_SCROLL_POINT: f32 = 0.002;
/// Near clip plane as a fraction of the eye–target distance; geometry closer to the eye than this
/// is not drawn. There is no depth buffer, so the ratio costs no precision.
pub const NEAR_FRACTION: f32 = 0.01;
/// Far plane as a multiple of the eye–target distance. Only the depth value depends on it: the
/// renderer does not clip at the far plane.
pub const FAR_FACTOR: f32 = 1000.0;
/// Margin [-] by which [`OrbitCamera::fit`] backs off beyond the bounding sphere.
const FIT_MARGIN: f32 = 1.1;
/// Smallest denominator accepted when intersecting a ray with a plane.
const PARALLEL_EPS: f32 = 1e-6;

/// Which world direction points up on the screen, with the horizontal axes yaw is measured in.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum UpAxis {
    /// World −z is up (NED: altitude up); yaw is measured from +x (north) toward +y (east).
    #[default]
    NegZ,
    /// World +z is up (ENU, most CAD tools); yaw is measured from +x toward +y.
    PosZ,
    /// World +y is up (most graphics tools); yaw is measured from +z toward +x.
    PosY,
}

impl UpAxis {
    /// `(u, h₁, h₂)`: the up direction and the horizontal axes at yaw 0 and yaw 90°.
    fn frame(self) -> (Vector3<f32>, Vector3<f32>, Vector3<f32>) {
        match self {
            Self::NegZ => (-Vector3::z(), Vector3::x(), Vector3::y()),
            Self::PosZ => (Vector3::z(), Vector3::x(), Vector3::y()),
            Self::PosY => (Vector3::y(), Vector3::z(), Vector3::x()),
        }
    }

    /// +1 if increasing yaw turns the eye counter-clockwise seen from above, −1 otherwise:
    /// `sign((h₁ × h₂) · u)`. Used to keep the drag direction the same for every convention.
    fn yaw_handedness(self) -> f32 {
        let (u, h1, h2) = self.frame();
        h1.cross(&h2).dot(&u).signum()
    }
}

/// A perspective camera orbiting a target point; persisted by the app (plain data, `serde`).
///
/// Out-of-range values (from an edited settings file, say) are tolerated: every method works on
/// a sanitised copy, with pitch clamped to ±[`PITCH_LIMIT_RAD`], distance clamped to
/// `[min_distance, max_distance]` and a non-finite value replaced by its default.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct OrbitCamera {
    /// Point looked at and orbited around [world units].
    pub target: [f32; 3],
    /// Azimuth of the eye about the up axis, from `h₁` toward `h₂` (see [`UpAxis`]) [rad].
    pub yaw_rad: f32,
    /// Elevation of the eye above the horizontal plane through the target [rad], in
    /// ±[`PITCH_LIMIT_RAD`].
    pub pitch_rad: f32,
    /// Eye–target distance [world units].
    pub distance: f32,
    /// Vertical field of view [rad]; default 45°, sensible range 10°–120°.
    pub fov_y_rad: f32,
    /// Which world direction is up on screen.
    pub up: UpAxis,
    /// Smallest distance [`Self::zoom`] allows [world units]; default 0.01.
    pub min_distance: f32,
    /// Largest distance [`Self::zoom`] allows [world units]; default 10⁵.
    pub max_distance: f32,
}

impl Default for OrbitCamera {
    /// An NED camera 10 units from the origin (see [`OrbitCamera::ned`]).
    fn default() -> Self {
        Self::ned([0.0; 3], 10.0)
    }
}

/// The camera's derived frame: eye position and orthonormal right / up / forward directions.
#[derive(Clone, Copy, Debug)]
struct Basis {
    eye: Vector3<f32>,
    right: Vector3<f32>,
    up: Vector3<f32>,
    forward: Vector3<f32>,
    distance: f32,
    tan_half_fov: f32,
}

impl OrbitCamera {
    /// A camera for an NED world (z down): screen-up is world −z (altitude up), looking at
    /// `target` from `distance` [world units] away at a 3/4 angle: from the south-west
    /// (yaw −135°) and 30° above the horizon, so north recedes to the left and east to the right.
    #[must_use]
    pub fn ned(target: [f32; 3], distance: f32) -> Self {
        Self {
            target,
            yaw_rad: (-135.0_f32).to_radians(),
            pitch_rad: 30.0_f32.to_radians(),
            distance,
            fov_y_rad: 45.0_f32.to_radians(),
            up: UpAxis::NegZ,
            min_distance: 0.01,
            max_distance: 1.0e5,
        }
    }

    /// The eye position [world units].
    #[must_use]
    pub fn eye(&self) -> [f32; 3] {
        self.basis().eye.into()
    }

    /// Distance from the eye to the near plane [world units]; nearer geometry is not drawn.
    #[must_use]
    pub fn near(&self) -> f32 {
        self.basis().distance * NEAR_FRACTION
    }

    /// Distance from the eye to the far plane [world units] (sets depth 1; nothing is clipped).
    #[must_use]
    pub fn far(&self) -> f32 {
        self.basis().distance * FAR_FACTOR
    }

    /// The view matrix (world → right-handed view space, camera looking along −z).
    #[must_use]
    pub fn view_matrix(&self) -> Matrix4<f32> {
        let b = self.basis();
        let (r, u, f) = (b.right, b.up, b.forward);
        #[rustfmt::skip]
        let view = Matrix4::new(
            r.x, r.y, r.z, -r.dot(&b.eye),
            u.x, u.y, u.z, -u.dot(&b.eye),
            -f.x, -f.y, -f.z, f.dot(&b.eye),
            0.0, 0.0, 0.0, 1.0,
        );
        view
    }

    /// The perspective projection for `aspect` = width / height, into wgpu clip space
    /// (depth `z/w` = 0 at the near plane and 1 at the far plane).
    ///
    /// nalgebra's `Perspective3` maps depth to GL's [−1, 1]; this is its matrix premultiplied by
    /// `z ← (z + w)/2`, i.e. with rows 3–4 `[0, 0, f/(n−f), n·f/(n−f)]` and `[0, 0, −1, 0]`.
    #[must_use]
    pub fn projection_matrix(&self, aspect: f32) -> Matrix4<f32> {
        let b = self.basis();
        let aspect = if aspect.is_finite() && aspect > 0.0 {
            aspect
        } else {
            1.0
        };
        let (n, f) = (self.near(), self.far());
        let sy = 1.0 / b.tan_half_fov;
        let sx = sy / aspect;
        #[rustfmt::skip]
        let projection = Matrix4::new(
            sx, 0.0, 0.0, 0.0,
            0.0, sy, 0.0, 0.0,
            0.0, 0.0, f / (n - f), n * f / (n - f),
            0.0, 0.0, -1.0, 0.0,
        );
        projection
    }

    /// World → wgpu clip space for a view of the given `aspect` (width / height), as the four
    /// columns of the matrix (the memory layout of WGSL's `mat4x4<f32>`).
    #[must_use]
    pub fn view_proj(&self, aspect: f32) -> [[f32; 4]; 4] {
        (self.projection_matrix(aspect) * self.view_matrix()).into()
    }

    /// Where the world point `p` appears in `rect` [points], or `None` if it is not in front of
    /// the near plane (behind the camera, or too close to be drawn). Points outside the field of
    /// view project outside `rect`.
    #[must_use]
    pub fn project(&self, p: [f32; 3], rect: Rect) -> Option<Pos2> {
        if !has_area(rect) {
            return None;
        }
        let clip = self.projection_matrix(aspect_of(rect))
            * self.view_matrix()
            * Vector3::from(p).push(1.0);
        if !(clip.z >= 0.0 && clip.w > 0.0) {
            return None;
        }
        let (ndc_x, ndc_y) = (clip.x / clip.w, clip.y / clip.w);
        let pos = egui::pos2(
            rect.left() + 0.5 * (ndc_x + 1.0) * rect.width(),
            rect.top() + 0.5 * (1.0 - ndc_y) * rect.height(),
        );
        (pos.x.is_finite() && pos.y.is_finite()).then_some(pos)
    }

    /// The ray through screen position `pos` in `rect` [points]: `(origin, direction)`, with the
    /// origin at the eye and a unit direction [world units]. For a degenerate `rect` it is the
    /// view axis.
    #[must_use]
    pub fn screen_ray(&self, pos: Pos2, rect: Rect) -> ([f32; 3], [f32; 3]) {
        let b = self.basis();
        (b.eye.into(), ray_direction(&b, pos, rect).into())
    }

    /// The point under screen position `pos` on the plane through `anchor` [world units] that
    /// faces the camera (normal = view direction), or `None` if that plane is not in front of
    /// the eye. Dragging a point: keep its depth and call this with the pointer position.
    #[must_use]
    pub fn point_on_view_plane(&self, anchor: [f32; 3], pos: Pos2, rect: Rect) -> Option<[f32; 3]> {
        let b = self.basis();
        let dir = ray_direction(&b, pos, rect);
        let anchor = Vector3::from(anchor);
        let denominator = dir.dot(&b.forward);
        let t = (anchor - b.eye).dot(&b.forward) / denominator;
        if !(denominator > PARALLEL_EPS && t > 0.0 && t.is_finite()) {
            return None;
        }
        let hit = b.eye + dir * t;
        hit.iter().all(|c| c.is_finite()).then(|| hit.into())
    }

    /// Turns the eye around the target for a pointer drag of `delta_pt` [points]: the scene
    /// follows the pointer (drag right → scene turns right; drag down → view from higher up).
    pub fn orbit(&mut self, delta_pt: Vec2) {
        if !(delta_pt.x.is_finite() && delta_pt.y.is_finite()) {
            return;
        }
        self.sanitize();
        let yaw = self.yaw_rad - self.up.yaw_handedness() * delta_pt.x * ORBIT_RAD_PER_POINT;
        self.yaw_rad = yaw.rem_euclid(std::f32::consts::TAU);
        self.pitch_rad = (self.pitch_rad + delta_pt.y * ORBIT_RAD_PER_POINT)
            .clamp(-PITCH_LIMIT_RAD, PITCH_LIMIT_RAD);
    }

    /// Moves the target (and with it the eye) for a pointer drag of `delta_pt` [points] in `rect`,
    /// so that points at the target's depth stay under the pointer.
    pub fn pan(&mut self, delta_pt: Vec2, rect: Rect) {
        if !(has_area(rect) && delta_pt.x.is_finite() && delta_pt.y.is_finite()) {
            return;
        }
        self.sanitize();
        let b = self.basis();
        // World units per point at the target's depth: the view's height spans 2·d·tan(fov/2).
        let units_per_point = 2.0 * b.distance * b.tan_half_fov / rect.height();
        let shift = (-b.right * delta_pt.x + b.up * delta_pt.y) * units_per_point;
        self.target = (Vector3::from(self.target) + shift).into();
    }

    /// Divides the distance by `factor` (> 1 moves closer), clamped to
    /// `[min_distance, max_distance]`; ignores a non-positive or non-finite factor.
    pub fn zoom(&mut self, factor: f32) {
        if !(factor.is_finite() && factor > 0.0) {
            return;
        }
        self.sanitize();
        self.distance = self.clamp_distance(self.distance / factor);
    }

    /// Frames the axis-aligned box with corners `lo` and `hi` [world units]: targets its centre
    /// and backs off until its bounding sphere fits the vertical field of view (so it fits views
    /// at least as wide as tall; see [`Self::fit_with_aspect`]). Keeps the viewing direction;
    /// ignores a non-finite box.
    pub fn fit(&mut self, lo: [f32; 3], hi: [f32; 3]) {
        self.fit_with_aspect(lo, hi, 1.0);
    }

    /// Like [`Self::fit`] for a view of the given `aspect` (width / height): the bounding sphere
    /// fits both the vertical and the horizontal field of view.
    pub fn fit_with_aspect(&mut self, lo: [f32; 3], hi: [f32; 3], aspect: f32) {
        let (lo, hi) = (Vector3::from(lo), Vector3::from(hi));
        if !(lo.iter().chain(hi.iter()).all(|c| c.is_finite())) {
            return;
        }
        self.sanitize();
        let aspect = if aspect.is_finite() && aspect > 0.0 {
            aspect.min(1.0)
        } else {
            1.0
        };
        let tan_half_fov_y = (0.5 * self.fov_y_rad).tan();
        // The narrower of the two half-angles: atan(aspect · tan(fov_y / 2)) for tall views.
        let half_fov = (tan_half_fov_y * aspect).atan();
        let radius = 0.5 * (hi - lo).norm();
        self.target = ((lo + hi) * 0.5).into();
        self.distance = self.clamp_distance(FIT_MARGIN * radius / half_fov.sin());
    }

    /// Applies the pointer input on `response` (a view that senses drags) and returns whether the
    /// camera changed: primary drag orbits, secondary / middle drag or shift + primary drag pans,
    /// and while the pointer is over the view the scroll wheel, ctrl + scroll and trackpad pinch
    /// zoom. Call it only for drags that did not start on one of the app's draggable points.
    pub fn handle_input(&mut self, response: &egui::Response, ui: &egui::Ui) -> bool {
        let before = self.clone();
        let delta = response.drag_delta();
        if delta != Vec2::ZERO {
            let shift = ui.input(|i| i.modifiers.shift);
            let primary = response.dragged_by(PointerButton::Primary);
            let panning = response.dragged_by(PointerButton::Secondary)
                || response.dragged_by(PointerButton::Middle)
                || (primary && shift);
            if panning {
                self.pan(delta, response.rect);
            } else if primary {
                self.orbit(delta);
            }
        }
        if ui.rect_contains_pointer(response.rect) {
            let (pinch, scroll_y) = ui.input(|i| (i.zoom_delta(), i.smooth_scroll_delta.y));
            let factor = pinch * (scroll_y * ZOOM_PER_SCROLL_POINT).exp();
            if factor != 1.0 {
                self.zoom(factor);
            }
        }
        *self != before
    }

    /// Replaces out-of-range and non-finite fields by valid values (see the type's docs).
    fn sanitize(&mut self) {
        let default = Self::ned(self.target, self.distance);
        let finite_or = |x: f32, fallback: f32| if x.is_finite() { x } else { fallback };
        if !self.target.iter().all(|c| c.is_finite()) {
            self.target = [0.0; 3];
        }
        self.yaw_rad = finite_or(self.yaw_rad, default.yaw_rad);
        self.pitch_rad =
            finite_or(self.pitch_rad, default.pitch_rad).clamp(-PITCH_LIMIT_RAD, PITCH_LIMIT_RAD);
        self.fov_y_rad = finite_or(self.fov_y_rad, default.fov_y_rad).clamp(0.01, 3.0);
        if !(self.min_distance.is_finite() && self.min_distance > 0.0) {
            self.min_distance = default.min_distance;
        }
        if !(self.max_distance.is_finite() && self.max_distance >= self.min_distance) {
            self.max_distance = default.max_distance.max(self.min_distance);
        }
        self.distance = self.clamp_distance(self.distance);
    }

    /// `distance` clamped to the allowed range (NaN becomes the minimum).
    fn clamp_distance(&self, distance: f32) -> f32 {
        let lo = if self.min_distance.is_finite() && self.min_distance > 0.0 {
            self.min_distance
        } else {
            0.01
        };
        let hi = if self.max_distance.is_finite() {
            self.max_distance.max(lo)
        } else {
            lo.max(1.0e5)
        };
        if distance.is_nan() {
            lo
        } else {
            distance.clamp(lo, hi)
        }
    }

    /// The eye frame of the sanitised camera.
    fn basis(&self) -> Basis {
        let mut cam = self.clone();
        cam.sanitize();
        let (u, h1, h2) = cam.up.frame();
        let (sin_yaw, cos_yaw) = cam.yaw_rad.sin_cos();
        let (sin_pitch, cos_pitch) = cam.pitch_rad.sin_cos();
        let offset = (h1 * cos_yaw + h2 * sin_yaw) * cos_pitch + u * sin_pitch;
        let target = Point3::from(cam.target).coords;
        let forward = -offset;
        // |pitch| < 90°, so forward is never parallel to u and the cross product is non-zero.
        let right = forward.cross(&u).normalize();
        let up = right.cross(&forward);
        Basis {
            eye: target + offset * cam.distance,
            right,
            up,
            forward,
            distance: cam.distance,
            tan_half_fov: (0.5 * cam.fov_y_rad).tan(),
        }
    }
}

/// Whether `rect` has a positive, finite width and height.
fn has_area(rect: Rect) -> bool {
    rect.width() > 0.0
        && rect.height() > 0.0
        && rect.width().is_finite()
        && rect.height().is_finite()
}

/// Width / height of `rect`, or 1 for a degenerate rect.
fn aspect_of(rect: Rect) -> f32 {
    if has_area(rect) {
        rect.width() / rect.height()
    } else {
        1.0
    }
}

/// Unit direction of the ray from the eye through `pos` in `rect`.
fn ray_direction(b: &Basis, pos: Pos2, rect: Rect) -> Vector3<f32> {
    if !(has_area(rect) && pos.x.is_finite() && pos.y.is_finite()) {
        return b.forward;
    }
    let ndc_x = 2.0 * (pos.x - rect.left()) / rect.width() - 1.0;
    let ndc_y = 1.0 - 2.0 * (pos.y - rect.top()) / rect.height();
    let dir = b.forward
        + b.right * (ndc_x * b.tan_half_fov * aspect_of(rect))
        + b.up * (ndc_y * b.tan_half_fov);
    dir.normalize()
}

#[cfg(test)]
mod tests {
    //! Camera geometry without a GPU. The mappings are exact in real arithmetic; the tolerances
    //! (1e-3 points on screen, 1e-4 relative in world space) cover `f32` rounding through a 4×4
    //! product and a division for scenes of unit size at distance ~10.

    use super::*;

    fn rect() -> Rect {
        Rect::from_min_size(egui::pos2(20.0, 40.0), egui::vec2(640.0, 400.0))
    }

    /// `cam.project`, failing the test for a point that is not in front of the camera.
    fn projected(cam: &OrbitCamera, p: [f32; 3], rect: Rect) -> Pos2 {
        match cam.project(p, rect) {
            Some(pos) => pos,
            None => panic!("{p:?} is not in front of {cam:?}"),
        }
    }

    /// `cam.point_on_view_plane` in [`rect`], failing the test if the plane is behind the eye.
    fn on_view_plane(cam: &OrbitCamera, anchor: [f32; 3], pos: Pos2) -> [f32; 3] {
        match cam.point_on_view_plane(anchor, pos, rect()) {
            Some(p) => p,
            None => panic!("no view plane through {anchor:?} at {pos:?}"),
        }
    }

    fn close(a: [f32; 3], b: [f32; 3], tol: f32) -> bool {
        a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol)
    }

    #[test]
    fn project_and_screen_ray_round_trip() {
        let cam = OrbitCamera::ned([1.0, 2.0, -3.0], 12.0);
        for p in [[1.0, 2.0, -3.0], [4.0, -1.0, 0.5], [-2.0, 3.0, -6.0]] {
            let pos = projected(&cam, p, rect());
            let (origin, dir) = cam.screen_ray(pos, rect());
            let to_p = Vector3::from(p) - Vector3::from(origin);
            let along = Vector3::from(dir) * to_p.dot(&Vector3::from(dir));
            let miss = (to_p - along).norm();
            assert!(miss < 1e-4 * to_p.norm(), "ray misses {p:?} by {miss}");
        }
        let (origin, dir) = cam.screen_ray(egui::pos2(100.0, 300.0), rect());
        let p: [f32; 3] = (Vector3::from(origin) + Vector3::from(dir) * 7.0).into();
        let back = projected(&cam, p, rect());
        assert!(
            (back - egui::pos2(100.0, 300.0)).length() < 1e-3,
            "got {back:?}"
        );
    }

    #[test]
    fn target_projects_to_the_rect_centre_and_points_behind_are_none() {
        let cam = OrbitCamera::ned([0.0; 3], 5.0);
        let centre = projected(&cam, [0.0; 3], rect());
        assert!(
            (centre - rect().center()).length() < 1e-3,
            "target at {centre:?}"
        );
        let eye = Vector3::from(cam.eye());
        let behind: [f32; 3] = (eye * 2.0).into();
        assert_eq!(cam.project(behind, rect()), None);
        assert_eq!(cam.project(cam.eye(), rect()), None);
    }

    #[test]
    fn point_on_view_plane_returns_the_anchor_and_stays_in_the_plane() {
        let cam = OrbitCamera::ned([0.5, -0.5, -1.0], 8.0);
        let anchor = [1.0, 1.0, -2.0];
        let pos = projected(&cam, anchor, rect());
        let same = on_view_plane(&cam, anchor, pos);
        assert!(close(same, anchor, 1e-4), "got {same:?}, want {anchor:?}");

        let forward = Vector3::from(cam.target) - Vector3::from(cam.eye());
        for offset in [egui::vec2(50.0, -20.0), egui::vec2(-300.0, 150.0)] {
            let moved = on_view_plane(&cam, anchor, pos + offset);
            let off_plane =
                (Vector3::from(moved) - Vector3::from(anchor)).dot(&forward.normalize());
            assert!(off_plane.abs() < 1e-4, "left the plane by {off_plane}");
            let seen = projected(&cam, moved, rect());
            assert!((seen - (pos + offset)).length() < 1e-2, "lands at {seen:?}");
        }
        let behind: [f32; 3] = (Vector3::from(cam.eye()) * 3.0).into();
        assert_eq!(cam.point_on_view_plane(behind, pos, rect()), None);
    }

    #[test]
    fn orbit_keeps_the_distance_and_clamps_pitch() {
        let mut cam = OrbitCamera::ned([1.0, 0.0, -2.0], 6.0);
        cam.orbit(egui::vec2(123.0, -45.0));
        let d = (Vector3::from(cam.eye()) - Vector3::from(cam.target)).norm();
        assert!((d - 6.0).abs() < 1e-4, "distance became {d}");
        cam.orbit(egui::vec2(0.0, 1.0e6));
        assert!((cam.pitch_rad - PITCH_LIMIT_RAD).abs() < 1e-6);
        cam.orbit(egui::vec2(0.0, -1.0e6));
        assert!((cam.pitch_rad + PITCH_LIMIT_RAD).abs() < 1e-6);
    }

    #[test]
    fn dragging_right_moves_the_near_side_of_the_scene_right() {
        for up in [UpAxis::NegZ, UpAxis::PosZ, UpAxis::PosY] {
            let mut cam = OrbitCamera {
                up,
                ..OrbitCamera::ned([0.0; 3], 10.0)
            };
            // A point between the target and the eye, slightly off-centre so it has a screen x.
            let near_side: [f32; 3] = (Vector3::from(cam.eye()) * 0.5).into();
            let x_before = projected(&cam, near_side, rect()).x;
            cam.orbit(egui::vec2(20.0, 0.0));
            let x_after = projected(&cam, near_side, rect()).x;
            assert!(x_after > x_before + 1.0, "{up:?}: x {x_before} → {x_after}");
        }
    }

    #[test]
    fn pan_keeps_the_target_depth_point_under_the_pointer() {
        let mut cam = OrbitCamera::ned([0.0; 3], 10.0);
        let grabbed = [0.0; 3];
        let before = projected(&cam, grabbed, rect());
        let delta = egui::vec2(37.0, -12.0);
        cam.pan(delta, rect());
        let after = projected(&cam, grabbed, rect());
        assert!(
            (after - (before + delta)).length() < 1e-2,
            "moved to {after:?}"
        );
    }

    #[test]
    fn zoom_divides_the_distance_and_clamps() {
        let mut cam = OrbitCamera::ned([0.0; 3], 10.0);
        cam.zoom(2.0);
        assert!((cam.distance - 5.0).abs() < 1e-5);
        cam.zoom(1.0e9);
        assert_eq!(cam.distance, cam.min_distance);
        cam.zoom(1.0e-12);
        assert_eq!(cam.distance, cam.max_distance);
        cam.zoom(f32::NAN);
        cam.zoom(-1.0);
        assert_eq!(cam.distance, cam.max_distance);
    }

    #[test]
    fn ned_camera_shows_altitude_upward() {
        let cam = OrbitCamera::ned([0.0; 3], 10.0);
        let ground = projected(&cam, [0.0, 0.0, 0.0], rect());
        let above = projected(&cam, [0.0, 0.0, -1.0], rect());
        assert!(
            above.y < ground.y - 1.0,
            "z = −1 at {above:?}, z = 0 at {ground:?}"
        );
        assert!((above.x - ground.x).abs() < 1e-3, "vertical stays vertical");
    }

    #[test]
    fn ned_camera_is_not_mirrored() {
        // Seen from above (pitch → 90°) with north up on screen, east must be to the right.
        let mut cam = OrbitCamera::ned([0.0; 3], 10.0);
        cam.yaw_rad = std::f32::consts::PI; // Eye to the south of the target.
        cam.pitch_rad = PITCH_LIMIT_RAD;
        let origin = projected(&cam, [0.0; 3], rect());
        let north = projected(&cam, [1.0, 0.0, 0.0], rect());
        let east = projected(&cam, [0.0, 1.0, 0.0], rect());
        assert!(north.y < origin.y - 1.0, "north at {north:?}");
        assert!(east.x > origin.x + 1.0, "east at {east:?}");
    }

    #[test]
    fn view_proj_depth_is_in_unit_range_between_near_and_far() {
        let cam = OrbitCamera::ned([0.0, 0.0, -1.0], 4.0);
        let m = Matrix4::from(cam.view_proj(1.6));
        let eye = Vector3::from(cam.eye());
        let forward = (Vector3::from(cam.target) - eye).normalize();
        let depth_at = |s: f32| {
            let clip = m * (eye + forward * s).push(1.0);
            clip.z / clip.w
        };
        // Depth at the near plane is a difference of two O(1) terms: f32 leaves ~1e-5 of it.
        assert!(
            depth_at(cam.near()).abs() < 1e-4,
            "near → {}",
            depth_at(cam.near())
        );
        assert!(
            (depth_at(cam.far()) - 1.0).abs() < 1e-4,
            "far → {}",
            depth_at(cam.far())
        );
        let mut previous = -1.0;
        for k in 0..=20 {
            let s = cam.near() * (cam.far() / cam.near()).powf(k as f32 / 20.0);
            let depth = depth_at(s);
            assert!(
                (-1e-4..=1.0 + 1e-4).contains(&depth),
                "depth {depth} at {s}"
            );
            assert!(depth > previous, "depth must increase with distance");
            previous = depth;
        }
    }

    #[test]
    fn fit_frames_the_box() {
        let mut cam = OrbitCamera::ned([9.0; 3], 1.0);
        cam.fit([-1.0, -2.0, -3.0], [1.0, 2.0, 3.0]);
        assert!(close(cam.target, [0.0; 3], 1e-6));
        for corner in [[-1.0, -2.0, -3.0], [1.0, 2.0, 3.0], [1.0, -2.0, 3.0]] {
            let pos = projected(&cam, corner, rect());
            assert!(rect().contains(pos), "corner {corner:?} at {pos:?}");
        }
    }

    #[test]
    fn fit_with_aspect_frames_the_box_in_a_tall_view() {
        let tall = Rect::from_min_size(egui::pos2(0.0, 0.0), egui::vec2(200.0, 600.0));
        let mut cam = OrbitCamera::ned([0.0; 3], 1.0);
        cam.fit_with_aspect([-1.0; 3], [1.0; 3], tall.width() / tall.height());
        for i in 0..8 {
            let corner = std::array::from_fn(|k| if i & (1 << k) == 0 { -1.0 } else { 1.0 });
            let pos = projected(&cam, corner, tall);
            assert!(tall.contains(pos), "corner {corner:?} at {pos:?}");
        }
    }

    #[test]
    fn corrupt_values_are_sanitised() {
        let cam = OrbitCamera {
            target: [f32::NAN, 0.0, 0.0],
            distance: f32::INFINITY,
            pitch_rad: f32::NAN,
            fov_y_rad: -1.0,
            ..OrbitCamera::default()
        };
        let m = cam.view_proj(f32::NAN);
        assert!(m.iter().flatten().all(|x| x.is_finite()), "{m:?}");
        assert!(cam.project([0.0; 3], rect()).is_some());
    }

    #[test]
    fn serde_round_trip() {
        let mut cam = OrbitCamera::ned([1.0, 2.0, 3.0], 4.0);
        cam.orbit(egui::vec2(5.0, 6.0));
        let from_json = |json: &str| match serde_json::from_str::<OrbitCamera>(json) {
            Ok(cam) => cam,
            Err(e) => panic!("{json} does not deserialise: {e}"),
        };
        let json = match serde_json::to_string(&cam) {
            Ok(json) => json,
            Err(e) => panic!("does not serialise: {e}"),
        };
        assert_eq!(from_json(&json), cam);
        let partial = from_json(r#"{"distance": 3.0}"#);
        assert_eq!(partial.distance, 3.0);
        assert_eq!(partial.up, UpAxis::NegZ);
    }
}
