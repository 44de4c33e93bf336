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

/// Colours of labelled runs (a controller flown with overrides, e.g. hedging on beside off),
/// apart from the controllers' own so that two runs of one controller can be told apart.
pub const LABELLED_RUN_COLORS: [Color32; 4] = [
    Color32::from_rgb(240, 90, 150),
    Color32::from_rgb(0, 210, 210),
    Color32::from_rgb(190, 230, 70),
    Color32::from_rgb(170, 150, 255),
];

/// Colour of a run's curves, trails and table row: its controller's for a plain run; for a
/// labelled one, one of [`LABELLED_RUN_COLORS`] chosen by its label (stable across frames and
/// restarts).
pub fn run_color(spec: &RunSpec) -> Color32 {
    if spec.is_plain() {
        return controller_color(spec.controller);
    }
    let pick = spec.label.bytes().fold(0usize, |h, b| {
        h.wrapping_mul(31).wrapping_add(usize::from(b))
    });
    LABELLED_RUN_COLORS[pick % LABELLED_RUN_COLORS.len()]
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

/// Shading of the intervals where an actuator clamp was active (SPEC §21).
pub const SATURATED: Color32 = Color32::from_rgba_premultiplied(130, 40, 40, 50);

/// Colour of a signed value `fraction ∈ [−1, 1]` of the largest magnitude (a diverging ramp:
/// blue for negative, near black at 0, orange for positive), for the learned-force map.
pub fn signed_color(fraction: f32) -> Color32 {
    let f = if fraction.is_finite() {
        fraction.clamp(-1.0, 1.0)
    } else {
        0.0
    };
    let (zero, neg, pos) = (
        [24.0f32, 24.0, 28.0],
        [70.0f32, 150.0, 250.0],
        [250.0f32, 150.0, 50.0],
    );
    let end = if f < 0.0 { neg } else { pos };
    let t = f.abs();
    let mix = |i: usize| (zero[i] + t * (end[i] - zero[i])).round() as u8;
    Color32::from_rgb(mix(0), mix(1), mix(2))
}

/// egui's monospace font, Hack, cut down to Latin-1, Greek and the UI's characters (69 kB instead
/// of 309 kB). `assets/fonts/` has the licences; `scripts/subset-font.sh` regenerates the three
/// subsets and `tests/fonts.rs` checks them against `src/`.
pub const HACK_TTF: &[u8] = include_bytes!("../../assets/fonts/Hack-subset.ttf");
/// egui's proportional font, Ubuntu Light, cut down likewise (126 kB instead of 362 kB).
pub const UBUNTU_LIGHT_TTF: &[u8] = include_bytes!("../../assets/fonts/UbuntuLight-subset.ttf");
/// The fallback for the symbols of the UI that egui's fonts lack (‖, ℓ, ≥, ✓, combining hats …):
/// DejaVu Sans cut down to them plus a small margin (37 kB instead of 760 kB). The browser has no
/// system fonts to fall back on.
pub const FALLBACK_FONT_TTF: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans-subset.ttf");

/// The app's fonts: egui 0.37's default families and fonts — monospace Hack, Ubuntu Light, egui's
/// icons; proportional Ubuntu Light, egui's icons — with the subsets in place of the whole fonts
/// and [`FALLBACK_FONT_TTF`] last in both families. Every character of the UI comes from the same
/// font as with egui's whole default fonts (`tests/fonts.rs`), so it renders exactly as before;
/// the web build (where the subsets matter) does not embed egui's whole fonts at all.
pub fn font_definitions() -> egui::FontDefinitions {
    use egui::{FontData, FontFamily, FontTweak};
    use std::sync::Arc;
    let mut fonts = egui::FontDefinitions::empty();
    for (name, data) in [
        ("Hack", FontData::from_static(HACK_TTF)),
        ("Ubuntu-Light", FontData::from_static(UBUNTU_LIGHT_TTF)),
        (
            "egui-icons",
            // egui's own scale for its icon font.
            FontData::from_static(epaint_default_fonts::EGUI_ICONS).tweak(FontTweak {
                scale: 0.90,
                ..FontTweak::default()
            }),
        ),
        (
            "DejaVuSans-subset",
            FontData::from_static(FALLBACK_FONT_TTF),
        ),
    ] {
        fonts.font_data.insert(name.to_owned(), Arc::new(data));
    }
    let family = |names: &[&str]| names.iter().map(|&n| n.to_owned()).collect();
    fonts.families.insert(
        FontFamily::Monospace,
        family(&["Hack", "Ubuntu-Light", "egui-icons", "DejaVuSans-subset"]),
    );
    fonts.families.insert(
        FontFamily::Proportional,
        family(&["Ubuntu-Light", "egui-icons", "DejaVuSans-subset"]),
    );
    fonts
}

/// The app's visuals: dark, set explicitly so native and browser look alike, and the app's
/// [`font_definitions`].
pub fn apply(ctx: &egui::Context) {
    ctx.set_theme(egui::Theme::Dark);
    ctx.set_fonts(font_definitions());
}

/// The fill of the progress bar of runs being built.
pub const BUILD_PROGRESS: Color32 = Color32::from_rgb(60, 150, 240);
