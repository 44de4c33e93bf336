//! Colours and visual constants of the app, in one place.

use crate::egui::{self, Color32};
use crate::sim::{ControllerKind, DisturbanceKind};
use crate::workbench::RunSpec;

/// Colour of a controller's curves, trails and table row.
pub fn controller_color(kind: ControllerKind) -> Color32 {
    match kind {
        ControllerKind::Baseline => Color32::from_rgb(150, 150, 150),
        ControllerKind::Mrac => Color32::from_rgb(230, 120, 40),
        ControllerKind::RkhsCube => Color32::from_rgb(60, 150, 240),
        ControllerKind::RkhsTorus => Color32::from_rgb(80, 200, 120),
        ControllerKind::RkhsCustom => Color32::from_rgb(200, 100, 220),
    }
}

/// Colour of a run's curves, trails and table row: its controller's.
pub fn run_color(spec: &RunSpec) -> Color32 {
    controller_color(spec.controller)
}

/// The user's (commanded) trajectory.
pub const USER: Color32 = Color32::from_rgb(235, 200, 60);
/// The reference model's trajectory.
pub const REFERENCE: Color32 = Color32::from_rgb(200, 200, 200);
/// Dead-zone band and line.
pub const DEAD_ZONE: Color32 = Color32::from_rgba_premultiplied(120, 120, 120, 40);
/// Shading of intervals where adaptation is on.
pub const ADAPTING: Color32 = Color32::from_rgba_premultiplied(40, 120, 40, 40);
/// The disturbance force.
pub const DISTURBANCE: Color32 = Color32::from_rgb(220, 80, 80);
/// Grid lines of the 3D views.
pub const GRID: Color32 = Color32::from_rgba_premultiplied(90, 90, 90, 120);
/// Selected or hovered centre and its kernel support.
pub const SELECTED: Color32 = Color32::from_rgb(255, 255, 255);
/// Warning text.
pub const WARNING: Color32 = Color32::from_rgb(240, 170, 60);

/// The x, y and z axes (red, green, blue) of the 3D views: the world axes, their labels and the
/// vehicle's body axes.
pub const AXES: [Color32; 3] = [
    Color32::from_rgb(230, 75, 75),
    Color32::from_rgb(80, 200, 90),
    Color32::from_rgb(80, 140, 240),
];
/// Background of a 3D view.
pub const VIEW_BACKGROUND: Color32 = Color32::from_rgb(18, 20, 24);
/// A 3D view's title.
pub const VIEW_TITLE: Color32 = Color32::from_gray(200);
/// Text over a 3D view: the hovered centre's position and weights.
pub const VIEW_TEXT: Color32 = Color32::from_gray(220);
/// A note in a corner of a 3D view (what the colours mean).
pub const VIEW_NOTE: Color32 = Color32::from_gray(170);
/// The ring around the focused run's current velocity, and the centres on the power map.
pub const MARKER: Color32 = Color32::WHITE;
/// A threshold line in a time plot (the dead-zone widths `d`, `d_rot`).
pub const THRESHOLD: Color32 = Color32::GRAY;

/// The adaptive gains' curves: `K̂x`, `K̂r`, `Θ̂`, `Θ̂_N`, then the inner loop's `K̂x,rot`, `K̂r,rot`,
/// `Θ̂_rot`.
pub mod gains {
    use super::Color32;

    /// `K̂x`.
    pub const KX: Color32 = Color32::from_rgb(230, 120, 40);
    /// `K̂r`.
    pub const KR: Color32 = Color32::from_rgb(240, 200, 60);
    /// `Θ̂`.
    pub const THETA: Color32 = Color32::from_rgb(200, 80, 80);
    /// `Θ̂_N`.
    pub const THETA_N: Color32 = Color32::from_rgb(60, 150, 240);
    /// `K̂x,rot`.
    pub const KX_ROT: Color32 = Color32::from_rgb(150, 220, 150);
    /// `K̂r,rot`.
    pub const KR_ROT: Color32 = Color32::from_rgb(80, 200, 200);
    /// `Θ̂_rot`.
    pub const THETA_ROT: Color32 = Color32::from_rgb(200, 120, 220);
}

/// Colour of a disturbance waveform's curves in the analysis plots.
pub fn disturbance_color(kind: DisturbanceKind) -> Color32 {
    match kind {
        DisturbanceKind::None => Color32::GRAY,
        DisturbanceKind::Sine => Color32::from_rgb(60, 150, 240),
        DisturbanceKind::Triangle => Color32::from_rgb(80, 200, 120),
        DisturbanceKind::Square => Color32::from_rgb(230, 120, 40),
    }
}

/// Colour of a centre whose weight magnitude is `fraction` of the largest (viridis-like ramp from
/// dark blue through teal to yellow).
pub fn weight_color(fraction: f32) -> Color32 {
    const STOPS: [(f32, [u8; 3]); 5] = [
        (0.0, [68, 1, 84]),
        (0.25, [59, 82, 139]),
        (0.5, [33, 145, 140]),
        (0.75, [94, 201, 98]),
        (1.0, [253, 231, 37]),
    ];
    let f = if fraction.is_finite() {
        fraction.clamp(0.0, 1.0)
    } else {
        0.0
    };
    for pair in STOPS.windows(2) {
        let ((a, ca), (b, cb)) = (pair[0], pair[1]);
        if f <= b {
            let t = (f - a) / (b - a);
            let mix = |i: usize| (ca[i] as f32 + t * (cb[i] as f32 - ca[i] as f32)).round() as u8;
            return Color32::from_rgb(mix(0), mix(1), mix(2));
        }
    }
    Color32::from_rgb(253, 231, 37)
}

/// The app's visuals: dark, set explicitly so native and browser look alike, and DejaVu Sans as
/// the fallback font for the symbols egui's default fonts lack (‖, ℓ, ≥, combining hats …) — the
/// browser has no system fonts to fall back on.
pub fn apply(ctx: &egui::Context) {
    use egui::epaint::text::{FontData, FontInsert, FontPriority, InsertFontFamily};
    ctx.set_theme(egui::Theme::Dark);
    ctx.add_font(FontInsert {
        name: "DejaVuSans".to_owned(),
        data: FontData::from_static(dejavu::sans::regular()),
        families: [egui::FontFamily::Proportional, egui::FontFamily::Monospace]
            .into_iter()
            .map(|family| InsertFontFamily {
                family,
                priority: FontPriority::Lowest,
            })
            .collect(),
    });
}
