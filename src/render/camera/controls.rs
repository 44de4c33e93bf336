//! The pointer interactions that move an [`OrbitCamera`]: orbit, pan, zoom, and framing a box.

use super::{
    FIT_MARGIN, ORBIT_RAD_PER_POINT, OrbitCamera, PITCH_LIMIT_RAD, ZOOM_PER_SCROLL_POINT, has_area,
};
use eframe::egui::{self, PointerButton, Rect, Vec2};
use nalgebra::Vector3;

impl OrbitCamera {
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
}
