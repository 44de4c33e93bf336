//! The side panel: presets, controllers, disturbance, dead zone, kernel and layout parameters.
//!
//! Widgets edit copies of the settings and return [`Command`]s; nothing here changes the
//! simulation directly. Every numeric field is drawn through [`field`]: its id comes from its
//! scenario field path (focus stays where the user types), a typed value applies on Enter or focus
//! loss, and a value that restarts a run (a number of centres) applies once, when committed. Ranges are those a user can sensibly explore; a value outside the
//! scenario's rules (typed into a drag value) is refused by the workbench with a visible notice.

use super::{extensions_panel, field, labels, theme};
use crate::egui;
use crate::sim::StaticDiagnostics;
use crate::sim::scenario::{ControllerKind, DisturbanceKind, RkhsConfig};
use crate::workbench::{Command, Preset, RunControl, RunSpec, ScenarioEdit, Settings};

/// Largest cube lattice offered in the UI (`n³` centres); the core accepts up to 12³.
pub const MAX_CUBE_N: u32 = 10;

/// What the panel needs besides the settings.
pub struct ControlsContext<'a> {
    /// Static diagnostics of the focused controller (`None` while being recomputed).
    pub diagnostics: Option<&'a StaticDiagnostics>,
}

/// Draws the side panel and returns the commands the user issued.
pub fn controls_ui(
    ui: &mut egui::Ui,
    settings: &Settings,
    cx: &ControlsContext<'_>,
) -> Vec<Command> {
    let mut commands = Vec::new();
    presets_ui(ui, &mut commands);
    ui.separator();
    controllers_ui(ui, settings, &mut commands);
    ui.separator();
    disturbance_ui(ui, settings, &mut commands);
    ui.separator();
    dead_zone_ui(ui, settings, cx, &mut commands);
    ui.separator();
    kernel_ui(ui, settings, &mut commands);
    ui.separator();
    extensions_panel::extensions_ui(ui, &settings.scenario, &mut commands);
    commands
}

fn presets_ui(ui: &mut egui::Ui, commands: &mut Vec<Command>) {
    ui.heading("Presets");
    ui.horizontal_wrapped(|ui| {
        for p in Preset::ALL.into_iter().filter(|p| !p.is_future_work()) {
            if ui
                .button(labels::preset_label(p))
                .on_hover_text(labels::preset_description(p))
                .clicked()
            {
                commands.push(RunControl::ApplyPreset(p).into());
            }
        }
    });
    extensions_panel::future_work_presets_ui(ui, commands);
}

/// The runs offered for the comparison and the focus: the plain run of every controller that can
/// fly the edited scenario, then the other runs of the comparison (labelled, with overrides).
fn offered_runs(settings: &Settings) -> impl Iterator<Item = RunSpec> + '_ {
    let plain = ControllerKind::ALL
        .into_iter()
        .filter(|&kind| settings.offers(kind))
        .map(RunSpec::plain);
    let others = settings.compare.iter().filter(|s| !s.is_plain()).cloned();
    plain.chain(others)
}

fn controllers_ui(ui: &mut egui::Ui, settings: &Settings, commands: &mut Vec<Command>) {
    ui.heading("Controllers");
    ui.label("Fly side by side:");
    ui.horizontal_wrapped(|ui| {
        for spec in offered_runs(settings) {
            let mut on = settings.compare.iter().any(|s| s.has_id(&spec.id()));
            let text = egui::RichText::new(labels::run_label(&spec)).color(theme::run_color(&spec));
            if ui.checkbox(&mut on, text).changed() {
                commands.push(RunControl::SetCompared(spec, on).into());
            }
        }
    });
    let mut chosen = None;
    egui::ComboBox::from_label("Controller in detail")
        .selected_text(settings.focused_spec().map_or("", labels::run_label))
        .show_ui(ui, |ui| {
            for spec in offered_runs(settings) {
                let selected = spec.has_id(&settings.focus);
                if ui
                    .selectable_label(selected, labels::run_label(&spec))
                    .clicked()
                    && !selected
                {
                    chosen = Some(spec);
                }
            }
        });
    if let Some(spec) = chosen {
        commands.push(RunControl::SetFocus(spec).into());
    }
}

fn disturbance_ui(ui: &mut egui::Ui, settings: &Settings, commands: &mut Vec<Command>) {
    ui.heading("Disturbance");
    let d = &settings.scenario.disturbance;
    let mut kind = d.kind;
    egui::ComboBox::from_label("Disturbance")
        .selected_text(labels::disturbance_label(kind))
        .show_ui(ui, |ui| {
            for k in DisturbanceKind::ALL {
                ui.selectable_value(&mut kind, k, labels::disturbance_label(k));
            }
        });
    if kind != d.kind {
        commands.push(ScenarioEdit::Disturbance(kind).into());
    }
    if let Some(mut a) = d.amplitude_n() {
        let r = field::slider(
            ui,
            "disturbance.amplitude",
            egui::Slider::new(&mut a, 0.0..=2.0)
                .text("Amplitude A")
                .suffix(" N"),
        );
        if r.changed() {
            commands.push(ScenarioEdit::DisturbanceAmplitude(a).into());
        }
    }
    ui.label(
        egui::RichText::new("f(t) acts on x, y and z (force axes [1, 1, 1]).")
            .small()
            .weak(),
    );
}

fn dead_zone_ui(
    ui: &mut egui::Ui,
    settings: &Settings,
    cx: &ControlsContext<'_>,
    commands: &mut Vec<Command>,
) {
    ui.heading("Outer dead zone");
    let mut d = settings.scenario.outer_loop.dead_zone;
    let r = field::slider(
        ui,
        "outer_loop.dead_zone",
        egui::Slider::new(&mut d, 0.0..=0.5)
            .logarithmic(true)
            .smallest_positive(1e-3)
            .text("Dead zone d"),
    );
    if r.changed() {
        commands.push(ScenarioEdit::DeadZone(d).into());
    }
    let rkhs = cx.diagnostics.and_then(|s| s.rkhs.as_ref());
    match rkhs {
        Some(r) => {
            let text = format!("theory bound d0 = {:.3}", r.dead_zone_bound_d0);
            let label = if d >= r.dead_zone_bound_d0 {
                egui::RichText::new(format!("{text}  (d ≥ d0)"))
            } else {
                egui::RichText::new(format!("{text}  (d < d0: not guaranteed)"))
                    .color(theme::WARNING)
            };
            ui.label(label).on_hover_text(
                "d0 = 2‖PB‖₂ · sup P_N / λ_min(Q) (SPEC 7.11): the width above which robustness is \
                 proven for this centre set. The thesis values do not satisfy it.",
            );
            ui.label(
                egui::RichText::new(format!(
                    "fill distance h = {:.3} m/s, sup P_N = {:.3}, cond(K) = {:.1}",
                    r.fill_distance, r.power_sup, r.gram_condition_number
                ))
                .small()
                .weak(),
            );
        }
        None => {
            let text = if cx.diagnostics.is_some() {
                "d0 applies to the RKHS controllers"
            } else {
                "d0 = … (updating)"
            };
            ui.label(egui::RichText::new(text).weak());
        }
    }
    ui.label(
        egui::RichText::new("Adaptation runs while ‖e‖ ≥ d (SPEC 6.11).")
            .small()
            .weak(),
    );
}

/// The kernel's length scale and rate, then the two layouts.
fn kernel_ui(ui: &mut egui::Ui, settings: &Settings, commands: &mut Vec<Command>) {
    ui.heading("Kernel (RKHS)");
    let r = &settings.scenario.rkhs;
    let mut ell = r.length_scale;
    if field::slider(
        ui,
        "rkhs.length_scale",
        egui::Slider::new(&mut ell, 0.1..=2.0)
            .text("Length scale ℓ")
            .suffix(" m/s"),
    )
    .changed()
    {
        commands.push(ScenarioEdit::LengthScale(ell).into());
    }
    extensions_panel::kernel_picker_ui(ui, r, commands);
    let mut gamma = r.gamma;
    if field::slider(
        ui,
        "rkhs.gamma",
        egui::Slider::new(&mut gamma, 1.0..=1e7)
            .logarithmic(true)
            .text("Rate γ_N"),
    )
    .changed()
    {
        commands.push(ScenarioEdit::KernelGamma(gamma).into());
    }

    cube_ui(ui, r, commands);
    torus_ui(ui, r, commands);
}

/// The cube lattice: centres per axis, and the spacing, tied to the extent 0.8 m/s of SPEC §15
/// unless the user unties it. A new `n` restarts the cube run: it applies once, when committed.
fn cube_ui(ui: &mut egui::Ui, r: &RkhsConfig, commands: &mut Vec<Command>) {
    ui.label(egui::RichText::new("Cube lattice").strong());
    let mut spacing = r.cube.spacing;
    let n = field::restart_slider(
        ui,
        "rkhs.cube.n_per_axis",
        r.cube.n_per_axis,
        "Changing n changes the number of centres: the cube run restarts (on release or Enter).",
        |n| egui::Slider::new(n, 1..=MAX_CUBE_N).text("Centres per axis n"),
    );
    let tie_id = field::field_id("rkhs.cube.tie_spacing");
    let mut tie = ui.ctx().data(|d| d.get_temp(tie_id).unwrap_or(true));
    let tie_changed = field::stable(ui, "rkhs.cube.tie_spacing", |ui| {
        ui.checkbox(
            &mut tie,
            "Keep the extent 0.8 m/s (spacing = 0.8/(n−1), SPEC §15)",
        )
        .changed()
    });
    if tie_changed {
        ui.ctx().data_mut(|d| d.insert_temp(tie_id, tie));
    }
    let n_per_axis = n.committed.unwrap_or(r.cube.n_per_axis);
    if n.committed.is_some() && tie && n_per_axis > 1 {
        spacing = 0.8 / f64::from(n_per_axis - 1);
    }
    let s_changed = field::stable(ui, "rkhs.cube.spacing", |ui| {
        ui.add_enabled(
            !tie || n.shown == 1,
            egui::Slider::new(&mut spacing, 0.02..=1.0)
                .text("Spacing s")
                .suffix(" m/s")
                .update_while_editing(false),
        )
        .changed()
    });
    if n.committed.is_some() || s_changed {
        commands.push(
            ScenarioEdit::Cube {
                n_per_axis,
                spacing,
            }
            .into(),
        );
    }
    ui.label(
        egui::RichText::new(format!("N = {} centres", n.shown.pow(3)))
            .small()
            .weak(),
    );
}

/// The torus around the user velocity curve: rings, centres per ring (each restarts the torus
/// run, so each applies once, when committed), and the ring radius (live).
fn torus_ui(ui: &mut egui::Ui, r: &RkhsConfig, commands: &mut Vec<Command>) {
    ui.label(egui::RichText::new("Torus around the velocity curve").strong());
    let t = &r.torus;
    let restarts = "Changing it changes the number of centres: the torus run restarts (on release \
                    or Enter).";
    let rings = field::restart_slider(ui, "rkhs.torus.n_rings", t.n_rings, restarts, |v| {
        egui::Slider::new(v, 1..=40).text("Rings")
    });
    let per_ring =
        field::restart_slider(ui, "rkhs.torus.n_per_ring", t.n_per_ring, restarts, |v| {
            egui::Slider::new(v, 1..=12).text("Centres per ring")
        });
    let mut radius = t.radius;
    let radius_changed = field::slider(
        ui,
        "rkhs.torus.radius",
        egui::Slider::new(&mut radius, 0.0..=0.4)
            .text("Ring radius")
            .suffix(" m/s"),
    )
    .changed();
    if rings.committed.is_some() || per_ring.committed.is_some() || radius_changed {
        commands.push(
            ScenarioEdit::Torus {
                n_rings: rings.committed.unwrap_or(t.n_rings),
                n_per_ring: per_ring.committed.unwrap_or(t.n_per_ring),
                radius,
            }
            .into(),
        );
    }
    ui.label(
        egui::RichText::new(format!(
            "N = {} centres. Drag a centre in the velocity view to move it (the layout becomes custom).",
            rings.shown * per_ring.shown
        ))
        .small()
        .weak(),
    );
}
