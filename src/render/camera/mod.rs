//! An orbit camera: a perspective eye on a sphere around a target point, the screen ↔ world
//! mappings the app needs to pick and drag points, and (in `controls`) the pointer interactions
//! that move it (orbit, pan, zoom).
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

mod controls;

use eframe::egui::{self, Pos2, Rect};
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
mod tests;
