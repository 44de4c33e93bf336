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
        let off_plane = (Vector3::from(moved) - Vector3::from(anchor)).dot(&forward.normalize());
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
