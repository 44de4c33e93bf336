//! Colours and visual constants of the app, in one place.

use crate::egui::{self, Color32};
use crate::sim::ControllerKind;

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

/// Human-readable controller name.
pub fn controller_label(kind: ControllerKind) -> &'static str {
    match kind {
        ControllerKind::Baseline => "Baseline",
        ControllerKind::Mrac => "MRAC",
        ControllerKind::RkhsCube => "RKHS cube",
        ControllerKind::RkhsTorus => "RKHS torus",
        ControllerKind::RkhsCustom => "RKHS custom",
    }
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

/// The fallback font: DejaVu Sans 2.37 cut down to the symbols of the UI that egui's default
/// fonts lack (‖, ℓ, ≥, ✓, combining hats …) plus a small margin — 37 kB instead of the whole
/// 760 kB font (`scripts/subset-font.sh` regenerates it; `tests/fonts.rs` checks that every
/// character of `src/` has a glyph). The browser has no system fonts to fall back on.
pub const FALLBACK_FONT_TTF: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans-subset.ttf");

/// The app's visuals: dark, set explicitly so native and browser look alike, and
/// [`FALLBACK_FONT_TTF`] after egui's default fonts in both families.
pub fn apply(ctx: &egui::Context) {
    use egui::epaint::text::{FontData, FontInsert, FontPriority, InsertFontFamily};
    ctx.set_theme(egui::Theme::Dark);
    ctx.add_font(FontInsert {
        name: "DejaVuSans-subset".to_owned(),
        data: FontData::from_static(FALLBACK_FONT_TTF),
        families: [egui::FontFamily::Proportional, egui::FontFamily::Monospace]
            .into_iter()
            .map(|family| InsertFontFamily {
                family,
                priority: FontPriority::Lowest,
            })
            .collect(),
    });
}
