//! The power function view: a heat map of `P_N(v)` (SPEC eq. 7.10) over a plane slice of velocity
//! space, with the centres near the plane and the user velocity curve overlaid, and the fill
//! distance and dead-zone bound `d0` printed. It follows the focused run's centres, so it
//! updates while a centre is dragged in the velocity view.
//!
//! Beside it, on the same plane, the force the kernel term has learned so far, `f̂_N(v) =
//! Θ̂_Nᵀ k(v)` (23.1) with the current weights — one component or the magnitude — evaluated by
//! the core's read model ([`crate::sim::Simulation::learned_force_slice`]) and refreshed every
//! [`LEARNED_REFRESH_S`] of simulated time while the weights learn.

use super::theme;
use super::view3d::USER_CURVE_SEGMENTS;
use crate::egui;
use crate::sim::StaticDiagnostics;
use crate::sim::rkhs::diagnostics::PlaneSlice;
use crate::workbench::Workbench;
use egui_plot::{Line, Plot, PlotImage, PlotPoint, Points};

/// Planes offered, as `(u, w, label)`.
pub const PLANES: [(usize, usize, &str); 3] = [
    (0, 1, "v_x – v_y"),
    (0, 2, "v_x – v_z"),
    (1, 2, "v_y – v_z"),
];

const AXIS_NAMES: [&str; 3] = ["v_x [m/s]", "v_y [m/s]", "v_z [m/s]"];

/// Half-width of the mapped square around the origin [m/s].
pub const HALF_EXTENT_MPS: f64 = 0.7;

/// Simulated time between two evaluations of the learned-force map [s]: the weights move
/// continuously, and 9 216 kernel sums a tenth of a simulated second apart follow them smoothly.
pub const LEARNED_REFRESH_S: f64 = 0.1;

/// What the learned-force map shows: a component of `f̂_N` or its magnitude.
pub const LEARNED_COMPONENTS: [&str; 4] = ["f̂_N,x", "f̂_N,y", "f̂_N,z", "‖f̂_N‖"];

/// Settings of the view and the last computed map.
#[derive(Clone)]
pub struct PowerMapState {
    /// Whether the window is open.
    pub open: bool,
    /// Index into [`PLANES`].
    pub plane: usize,
    /// Value of the third velocity component on the plane [m/s].
    pub offset_mps: f64,
    /// Cells per side.
    pub cells: usize,
    /// Whether the learned-force map is drawn beside the power function.
    pub learned: bool,
    /// Index into [`LEARNED_COMPONENTS`].
    pub component: usize,
    cache: Option<(CacheKey, Vec<f64>)>,
    /// The learned-force map, its key (the refresh bucket of simulated time in `slice[1]`) and
    /// the largest magnitude shown, with its texture.
    learned_cache: Option<(CacheKey, Vec<f64>, f64)>,
    learned_texture: Option<egui::TextureHandle>,
    /// The map as a texture, rebuilt with the cache (a texture costs one quad per frame; a plot
    /// heat map lays out a label per cell every frame).
    texture: Option<egui::TextureHandle>,
}

impl Default for PowerMapState {
    fn default() -> Self {
        Self {
            open: false,
            plane: 0,
            offset_mps: 0.0,
            cells: 96,
            learned: true,
            component: 3,
            cache: None,
            learned_cache: None,
            learned_texture: None,
            texture: None,
        }
    }
}

/// What the cached map was computed from: the focused run's model (its generation) and the slice.
#[derive(Debug, Clone, PartialEq)]
struct CacheKey {
    generation: u64,
    slice: [f64; 2],
    plane: usize,
    cells: usize,
}

impl PowerMapState {
    /// The slice of the current settings.
    pub fn slice(&self) -> PlaneSlice {
        let (u, w, _) = PLANES[self.plane.min(PLANES.len() - 1)];
        PlaneSlice {
            u,
            w,
            offset_mps: self.offset_mps,
            lo: [-HALF_EXTENT_MPS; 2],
            hi: [HALF_EXTENT_MPS; 2],
            cells: [self.cells; 2],
        }
    }

    /// The map values of the focused run (recomputed only when its model or the slice changed);
    /// `None` when the focused controller has no kernel term.
    pub fn values(&mut self, wb: &Workbench) -> Option<&[f64]> {
        let run = wb.focused()?;
        let key = CacheKey {
            generation: run.sim.generation(),
            slice: [self.offset_mps, HALF_EXTENT_MPS],
            plane: self.plane,
            cells: self.cells,
        };
        if self.cache.as_ref().map(|(k, _)| k) != Some(&key) {
            let values = run.sim.power_function_slice(&self.slice())?;
            self.cache = Some((key, values));
            self.texture = None;
        }
        self.cache.as_ref().map(|(_, v)| v.as_slice())
    }

    /// The learned-force map of the focused run (the chosen component or magnitude per cell, and
    /// the largest magnitude of them), recomputed when the model or slice changed or simulated
    /// time entered a new [`LEARNED_REFRESH_S`] bucket; `None` without a kernel term.
    pub fn learned_values(&mut self, wb: &Workbench) -> Option<(&[f64], f64)> {
        let run = wb.focused()?;
        let bucket = (run.sim.time_s() / LEARNED_REFRESH_S).floor();
        let key = CacheKey {
            generation: run.sim.generation(),
            slice: [self.offset_mps, bucket],
            plane: self.plane * LEARNED_COMPONENTS.len() + self.component,
            cells: self.cells,
        };
        if self.learned_cache.as_ref().map(|(k, _, _)| k) != Some(&key) {
            let forces = run.sim.learned_force_slice(&self.slice())?;
            let component = self.component.min(LEARNED_COMPONENTS.len() - 1);
            let values: Vec<f64> = forces
                .iter()
                .map(|f| {
                    if component < 3 {
                        f[component]
                    } else {
                        f.norm()
                    }
                })
                .collect();
            let max = values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            self.learned_cache = Some((key, values, max));
            self.learned_texture = None;
        }
        self.learned_cache
            .as_ref()
            .map(|(_, v, max)| (v.as_slice(), *max))
    }
}

/// Draws the window when open.
pub fn power_map_window(
    ctx: &egui::Context,
    state: &mut PowerMapState,
    wb: &Workbench,
    diagnostics: Option<&StaticDiagnostics>,
) {
    let mut open = state.open;
    // Over the position view by default, so the velocity view stays free for dragging centres.
    let left = ctx.content_rect().left();
    egui::Window::new("Power function P_N")
        .open(&mut open)
        .default_pos([left + 310.0, 60.0])
        .default_size([if state.learned { 820.0 } else { 430.0 }, 480.0])
        .show(ctx, |ui| power_map_ui(ui, state, wb, diagnostics));
    state.open = open;
}

fn power_map_ui(
    ui: &mut egui::Ui,
    state: &mut PowerMapState,
    wb: &Workbench,
    diagnostics: Option<&StaticDiagnostics>,
) {
    slice_controls_ui(ui, state);
    match diagnostics.and_then(|d| d.rkhs.as_ref()) {
        Some(r) => ui.label(format!(
            "fill distance h = {:.3} m/s · sup P_N = {:.3} · d0 = {:.3} (d = {:.3})",
            r.fill_distance,
            r.power_sup,
            r.dead_zone_bound_d0,
            wb.settings().scenario.outer_loop.dead_zone
        )),
        None => ui.label(egui::RichText::new("diagnostics updating…").weak()),
    };
    let (Some(texture), Some(run)) = (map_texture(ui, state, wb), wb.focused()) else {
        ui.label("The controller in detail has no kernel centres: choose an RKHS controller.");
        return;
    };
    let slice = state.slice();
    let ell = run.sim.length_scale().unwrap_or(0.0);
    let normal = slice.normal();
    let near: Vec<[f64; 2]> = run
        .sim
        .centers()
        .iter()
        .filter(|c| (c[normal] - slice.offset_mps).abs() < ell)
        .map(|c| [c[slice.u], c[slice.w]])
        .collect();
    let curve: Vec<[f64; 2]> = run
        .sim
        .user_velocity_curve(USER_CURVE_SEGMENTS)
        .iter()
        .map(|v| [v[slice.u], v[slice.w]])
        .collect();
    let learned = if state.learned {
        learned_texture(ui, state, wb)
    } else {
        None
    };
    match learned {
        Some((learned_tex, max)) => {
            ui.columns(2, |cols| {
                map_plot_ui(
                    &mut cols[0],
                    "power_map",
                    "P_N",
                    &slice,
                    &texture,
                    &near,
                    &curve,
                );
                map_plot_ui(
                    &mut cols[1],
                    "learned_map",
                    LEARNED_COMPONENTS[state.component.min(3)],
                    &slice,
                    &learned_tex,
                    &near,
                    &curve,
                );
                cols[1].label(
                    egui::RichText::new(format!(
                        "{} with the current weights (23.1); colour scale ±{max:.3} N \
                         (blue < 0 < orange; the magnitude from dark to bright).",
                        LEARNED_COMPONENTS[state.component.min(3)]
                    ))
                    .small()
                    .weak(),
                );
            });
        }
        None => map_plot_ui(ui, "power_map", "P_N", &slice, &texture, &near, &curve),
    }
    ui.label(
        egui::RichText::new(
            "P_N = 0 at a centre, 1 outside every kernel's support (dark → bright). \
             Drag centres in the velocity view; the map follows.",
        )
        .small()
        .weak(),
    );
}

/// The plane and its offset along the third velocity component.
fn slice_controls_ui(ui: &mut egui::Ui, state: &mut PowerMapState) {
    ui.horizontal(|ui| {
        let selected = PLANES.get(state.plane).map_or("", |p| p.2);
        egui::ComboBox::from_label("Plane")
            .selected_text(selected)
            .show_ui(ui, |ui| {
                for (i, (_, _, label)) in PLANES.iter().enumerate() {
                    ui.selectable_value(&mut state.plane, i, *label);
                }
            });
        let normal = state.slice().normal();
        ui.add(
            egui::Slider::new(&mut state.offset_mps, -0.5..=0.5)
                .text(format!("{} =", &AXIS_NAMES[normal][..3]))
                .suffix(" m/s"),
        );
    });
    ui.horizontal(|ui| {
        ui.checkbox(&mut state.learned, "Learned force beside")
            .on_hover_text("f̂_N(v) = Θ̂_Nᵀ k(v) over the same plane (SPEC 23.1)");
        if state.learned {
            egui::ComboBox::from_id_salt("learned_component")
                .selected_text(LEARNED_COMPONENTS[state.component.min(3)])
                .show_ui(ui, |ui| {
                    for (i, name) in LEARNED_COMPONENTS.iter().enumerate() {
                        ui.selectable_value(&mut state.component, i, *name);
                    }
                });
        }
    });
}

/// The learned-force map as a texture with the largest magnitude it shows (rebuilt with its
/// values): components on a diverging scale, the magnitude on the power map's ramp.
fn learned_texture(
    ui: &egui::Ui,
    state: &mut PowerMapState,
    wb: &Workbench,
) -> Option<(egui::TextureHandle, f64)> {
    let [nu, nw] = state.slice().cells;
    let signed = state.component < 3;
    let (values, max) = state.learned_values(wb)?;
    let (values, max) = (values.to_vec(), max);
    let scale = if max > 0.0 { 1.0 / max } else { 0.0 };
    let texture = state.learned_texture.get_or_insert_with(|| {
        let pixels = (0..nw)
            .rev()
            .flat_map(|j| (0..nu).map(move |i| (i, j)))
            .map(|(i, j)| {
                let f = (values.get(j * nu + i).copied().unwrap_or(0.0) * scale) as f32;
                if signed {
                    theme::signed_color(f)
                } else {
                    theme::weight_color(f)
                }
            })
            .collect();
        let image = egui::ColorImage::new([nu, nw], pixels);
        ui.ctx()
            .load_texture("learned_map", image, egui::TextureOptions::NEAREST)
    });
    Some((texture.clone(), max))
}

/// The map of the focused run as a texture (rebuilt only with the map's values); `None` when the
/// focused controller has no kernel term.
fn map_texture(
    ui: &egui::Ui,
    state: &mut PowerMapState,
    wb: &Workbench,
) -> Option<egui::TextureHandle> {
    let [nu, nw] = state.slice().cells;
    let values = state.values(wb)?.to_vec();
    let texture = state.texture.get_or_insert_with(|| {
        // Image rows run top to bottom; map row j = 0 is the lowest w.
        let pixels = (0..nw)
            .rev()
            .flat_map(|j| (0..nu).map(move |i| (i, j)))
            .map(|(i, j)| theme::weight_color(values.get(j * nu + i).map_or(0.0, |&v| v as f32)))
            .collect();
        let image = egui::ColorImage::new([nu, nw], pixels);
        ui.ctx()
            .load_texture("power_map", image, egui::TextureOptions::NEAREST)
    });
    Some(texture.clone())
}

/// A map (plot `id`, image `name`) with the user velocity curve and the centres within `ℓ` of the plane on top.
fn map_plot_ui(
    ui: &mut egui::Ui,
    id: &str,
    name: &str,
    slice: &PlaneSlice,
    texture: &egui::TextureHandle,
    near: &[[f64; 2]],
    curve: &[[f64; 2]],
) {
    let size = (2.0 * HALF_EXTENT_MPS) as f32;
    Plot::new(id)
        .height(380.0)
        .data_aspect(1.0)
        .x_axis_label(AXIS_NAMES[slice.u])
        .y_axis_label(AXIS_NAMES[slice.w])
        .allow_drag(false)
        .label_formatter(|pos| {
            let p = match pos {
                egui_plot::HoverPosition::NearDataPoint { position, .. }
                | egui_plot::HoverPosition::Elsewhere { position } => *position,
            };
            Some(format!("({:.3}, {:.3}) m/s", p.x, p.y))
        })
        .show(ui, |plot| {
            plot.image(PlotImage::new(
                name,
                texture.id(),
                PlotPoint::new(0.0, 0.0),
                egui::vec2(size, size),
            ));
            plot.line(
                Line::new("user velocity curve", curve.to_vec())
                    .color(theme::USER)
                    .width(1.5),
            );
            plot.points(
                Points::new(
                    format!("centres within ℓ of the plane ({})", near.len()),
                    near.to_vec(),
                )
                .radius(3.5)
                .color(theme::MARKER),
            );
        });
}
