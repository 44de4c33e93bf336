//! A tiny eframe app showing the 3D renderer (`rkhs_mrac::render`) at work: two orbitable views
//! side by side, one in "position space" and one in "velocity space", each with a helix-derived
//! curve, a ground grid, axes, a bounding box, 30 coloured points and a wire sphere. The yellow
//! point in the left view can be dragged in its view plane; dragging elsewhere orbits (primary),
//! pans (secondary, middle or shift + primary); the wheel zooms.
//!
//! `cargo run --example render_demo`. `RENDER_DEMO_EXTRA_SEGMENTS=N` starts with N extra random
//! segments per view (a load test; also adjustable in the side panel); `RENDER_DEMO_MSAA=4` turns
//! on 4× multisampling, which the renderer must be told about (`render::install_with`).

#[cfg(feature = "app")]
fn main() -> eframe::Result {
    let options = eframe::NativeOptions {
        viewport: eframe::egui::ViewportBuilder::default().with_inner_size([1200.0, 720.0]),
        multisampling: demo::env_or("RENDER_DEMO_MSAA", 0),
        ..Default::default()
    };
    eframe::run_native(
        "render_demo",
        options,
        Box::new(|cc| Ok(Box::new(demo::Demo::new(cc)))),
    )
}

#[cfg(not(feature = "app"))]
fn main() {
    eprintln!("render_demo needs the `app` feature");
}

#[cfg(feature = "app")]
mod demo {
    use std::f32::consts::TAU;

    use eframe::egui::{self, Color32};
    use rkhs_mrac::render::{self, Axis, OrbitCamera, Scene};

    /// Helix radius [m], climb per radian [m/rad] and angular rate [rad/s].
    const RADIUS_M: f32 = 2.0;
    const CLIMB_M_PER_RAD: f32 = 0.25;
    const RATE_RAD_S: f32 = 0.8;
    const TURNS: f32 = 2.0;

    pub struct Demo {
        position_camera: OrbitCamera,
        velocity_camera: OrbitCamera,
        /// The draggable point of the left view [m, NED].
        handle_m: [f32; 3],
        extra_segments: usize,
        continuous: bool,
        gpu: bool,
        /// CPU time of the last frame's scene building and paint calls [ms].
        scene_cpu_ms: f32,
    }

    impl Demo {
        pub fn new(cc: &eframe::CreationContext<'_>) -> Self {
            let gpu = cc.wgpu_render_state.is_some();
            if let Some(render_state) = &cc.wgpu_render_state {
                // The pass must match eframe's: `multisampling` as set in `main`.
                let msaa_samples = u32::from(env_or::<u16>("RENDER_DEMO_MSAA", 0));
                render::install_with(
                    render_state,
                    render::PassConfig {
                        msaa_samples,
                        ..Default::default()
                    },
                );
            }
            let extra_segments = env_or("RENDER_DEMO_EXTRA_SEGMENTS", 0);
            Self {
                position_camera: OrbitCamera::ned([0.0, 0.0, -1.5], 9.0),
                velocity_camera: OrbitCamera::ned([0.0, 0.0, 0.0], 6.0),
                handle_m: [1.0, 1.5, -2.5],
                extra_segments,
                continuous: false,
                gpu,
                scene_cpu_ms: 0.0,
            }
        }
    }

    /// The environment variable `name` parsed, or `default`.
    pub fn env_or<T: std::str::FromStr>(name: &str, default: T) -> T {
        std::env::var(name)
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(default)
    }

    /// Helix angle of sample `i` of `n` [rad].
    fn angle(i: usize, n: usize) -> f32 {
        TURNS * TAU * i as f32 / (n - 1) as f32
    }

    /// Position on the helix [m, NED]: a circle north/east, climbing (z decreasing).
    fn position(theta: f32) -> [f32; 3] {
        [
            RADIUS_M * theta.cos(),
            RADIUS_M * theta.sin(),
            -CLIMB_M_PER_RAD * theta,
        ]
    }

    /// Velocity along the helix at rate [`RATE_RAD_S`] [m/s, NED].
    fn velocity(theta: f32) -> [f32; 3] {
        let w = RATE_RAD_S;
        [
            -RADIUS_M * w * theta.sin(),
            RADIUS_M * w * theta.cos(),
            -CLIMB_M_PER_RAD * w,
        ]
    }

    /// Deterministic pseudo-random numbers in [0, 1) (xorshift), for the load test.
    fn noise(state: &mut u32) -> f32 {
        *state ^= *state << 13;
        *state ^= *state >> 17;
        *state ^= *state << 5;
        (*state >> 8) as f32 / (1u32 << 24) as f32
    }

    fn scene(curve: impl Fn(f32) -> [f32; 3], half_extent: f32, extra_segments: usize) -> Scene {
        let mut scene = Scene::new();
        let grid_color = Color32::from_rgba_unmultiplied(160, 160, 160, 60);
        scene.grid(
            [0.0; 3],
            half_extent,
            half_extent / 8.0,
            Axis::Z,
            grid_color,
        );
        scene.axes([0.0; 3], 1.0, 2.0, rkhs_mrac::ui::theme::AXES);
        let mut seed = 0x9E37_79B9_u32;
        let gray = Color32::from_rgba_unmultiplied(120, 200, 255, 40);
        for _ in 0..extra_segments {
            let mut p = || (noise(&mut seed) * 2.0 - 1.0) * half_extent;
            let a = [p(), p(), p()];
            let b = [a[0] + 0.1 * p(), a[1] + 0.1 * p(), a[2] + 0.1 * p()];
            scene.line(a, b, gray, 1.0);
        }
        let n = 400;
        let curve_points: Vec<_> = (0..n).map(|i| curve(angle(i, n))).collect();
        scene.polyline(
            curve_points.iter().copied(),
            Color32::from_rgb(250, 250, 250),
            2.0,
        );
        if let Some((lo, hi)) = Scene::new()
            .polyline(curve_points.iter().copied(), Color32::WHITE, 1.0)
            .bounds()
        {
            scene.wire_box(lo, hi, Color32::from_rgb(150, 110, 230), 1.0);
        }
        let sphere_center = curve(angle(n / 3, n));
        scene.wire_sphere(
            sphere_center,
            0.8,
            Color32::from_rgba_unmultiplied(255, 160, 60, 140),
            1.0,
        );
        for k in 0..30 {
            let color: Color32 = egui::ecolor::Hsva::new(k as f32 / 30.0, 0.8, 1.0, 1.0).into();
            scene.point(curve(angle(k * (n - 1) / 29, n)), color, 9.0);
        }
        scene
    }

    /// A view filling `ui`: camera input, an optional draggable point, then the scene.
    fn view_ui(
        ui: &mut egui::Ui,
        title: &str,
        camera: &mut OrbitCamera,
        mut scene: Scene,
        handle: Option<&mut [f32; 3]>,
    ) {
        ui.label(title);
        let (rect, response) =
            ui.allocate_exact_size(ui.available_size(), egui::Sense::click_and_drag());
        let view_id = egui::Id::unique("render_demo").with(title);
        if let Some(handle) = handle
            && let Some(pos) = camera.project(*handle, rect)
        {
            // Like egui's paint_bezier: one interact rect per draggable point, on top of the view.
            let handle_rect = egui::Rect::from_center_size(pos, egui::Vec2::splat(18.0));
            let handle_response =
                ui.interact(handle_rect, view_id.with("handle"), egui::Sense::drag());
            if handle_response.dragged()
                && let Some(pointer) = handle_response.interact_pointer_pos()
                && let Some(moved) = camera.point_on_view_plane(*handle, pointer, rect)
            {
                *handle = moved;
            }
            scene.point(*handle, Color32::YELLOW, 12.0);
            if handle_response.hovered() || handle_response.dragged() {
                scene.ring_point(*handle, Color32::WHITE, 20.0);
            }
        }
        if response.double_clicked()
            && let Some((lo, hi)) = scene.bounds()
        {
            camera.fit_with_aspect(lo, hi, rect.aspect_ratio());
        }
        camera.handle_input(&response, ui);
        ui.painter().rect_filled(rect, 4.0, Color32::from_gray(18));
        render::paint(ui.painter(), rect, view_id, camera, scene);
    }

    impl eframe::App for Demo {
        fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
            egui::Panel::left("controls").show(ui, |ui| {
                ui.heading("render_demo");
                ui.label(if self.gpu {
                    "wgpu: on"
                } else {
                    "wgpu: off (nothing drawn)"
                });
                ui.add(
                    egui::Slider::new(&mut self.extra_segments, 0..=200_000)
                        .logarithmic(true)
                        .text("extra segments"),
                );
                ui.checkbox(&mut self.continuous, "repaint continuously");
                let dt_s = ui.input(|i| i.stable_dt);
                ui.label(format!("frame interval {:.1} ms", 1000.0 * dt_s));
                ui.label(format!("scenes (CPU) {:.1} ms", self.scene_cpu_ms));
                if ui.button("reset cameras").clicked() {
                    self.position_camera = OrbitCamera::ned([0.0, 0.0, -1.5], 9.0);
                    self.velocity_camera = OrbitCamera::ned([0.0; 3], 6.0);
                }
                ui.separator();
                ui.label(
                    "drag: orbit\nright/middle/shift-drag: pan\nwheel: zoom\ndouble-click: fit",
                );
                ui.label(format!(
                    "handle at [{:.2}, {:.2}, {:.2}] m",
                    self.handle_m[0], self.handle_m[1], self.handle_m[2]
                ));
            });
            egui::CentralPanel::default().show(ui, |ui| {
                let started = std::time::Instant::now();
                let position_scene = scene(position, 4.0, self.extra_segments);
                let velocity_scene = scene(velocity, 2.5, self.extra_segments);
                ui.columns(2, |columns| {
                    if let [left, right] = columns {
                        view_ui(
                            left,
                            "position [m]",
                            &mut self.position_camera,
                            position_scene,
                            Some(&mut self.handle_m),
                        );
                        view_ui(
                            right,
                            "velocity [m/s]",
                            &mut self.velocity_camera,
                            velocity_scene,
                            None,
                        );
                    }
                });
                self.scene_cpu_ms = 1000.0 * started.elapsed().as_secs_f32();
            });
            if self.continuous {
                ui.ctx().request_repaint();
            }
        }
    }
}
