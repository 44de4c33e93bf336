//! The knobs of the thesis's future work (SPEC §19–§22): the kernel picker beside `ℓ`, the
//! inner-loop RKHS term, the actuator bounds with hedging, and online centre growth.
//!
//! Each widget edits a copy of its scenario block and returns one [`ScenarioEdit`] with the whole
//! block; the workbench applies it live where the state layout stays and restarts the runs where
//! it does not. Numbers that may restart the runs are committed when a drag ends or typed text is
//! confirmed (Enter or focus loss), never on every frame of a drag.

use super::{field, labels};
use crate::egui;
use crate::sim::rkhs::kernel::Kernel;
use crate::sim::scenario::{ActuatorsConfig, GrowthConfig, InnerRkhsConfig, RkhsConfig, Scenario};
use crate::workbench::{Command, Preset, RunControl, ScenarioEdit};
use std::ops::RangeInclusive;

/// Largest inner cube offered in the UI (`n_rot³` centres); the core accepts up to 2000 centres.
pub const MAX_RATE_CUBE_N: u32 = 7;

/// Thrust bound a user starts from when bounding it [N]: the docs' "binds in the transient"
/// value, just under the 10.64 N the commanded thrust peaks at (`docs/extensions.md` §21).
pub const DEFAULT_THRUST_MAX_N: f64 = 10.4;

/// Least thrust a user starts from when bounding it [N] (SPEC §21.7).
pub const DEFAULT_THRUST_MIN_N: f64 = 9.7;

/// Torque bound a user starts from when bounding an axis [N·m] (`sweeps/v2_actuators.json`).
pub const DEFAULT_TORQUE_MAX_NM: f64 = 0.2;

/// One number, edited with a drag value whose id is `salt` (stable across frames and panels);
/// returns the new value once the drag ends or the typed text is confirmed. While a drag lasts
/// the value in progress is kept in egui's temporary memory, so the widget follows the pointer
/// without committing.
pub fn committed_value(
    ui: &mut egui::Ui,
    salt: &str,
    current: f64,
    range: RangeInclusive<f64>,
    speed: f64,
    decimals: usize,
) -> Option<f64> {
    let id = egui::Id::unique(("committed_value", salt));
    let mut value = ui.data(|d| d.get_temp::<f64>(id)).unwrap_or(current);
    // A layout-independent id (`field::stable`; egui's `push_id` still mixes in the parent's
    // counter), so the focus stays in this field when the panel above it re-lays out.
    let response = field::stable(ui, salt, |ui| {
        ui.add(
            egui::DragValue::new(&mut value)
                .range(range)
                .speed(speed)
                .max_decimals(decimals)
                .update_while_editing(false),
        )
    });
    if response.dragged() {
        ui.data_mut(|d| d.insert_temp(id, value));
        return None;
    }
    ui.data_mut(|d| d.remove::<f64>(id));
    (value != current && value.is_finite()).then_some(value)
}

/// A labelled [`committed_value`] on one row.
fn value_row(
    ui: &mut egui::Ui,
    label: &str,
    salt: &str,
    current: f64,
    range: RangeInclusive<f64>,
    speed: f64,
) -> Option<f64> {
    ui.horizontal(|ui| {
        let v = committed_value(ui, salt, current, range, speed, 4);
        ui.label(label);
        v
    })
    .inner
}

/// The kernel `W` of the outer term (SPEC §19), offered beside the length scale.
pub fn kernel_picker_ui(ui: &mut egui::Ui, rkhs: &RkhsConfig, commands: &mut Vec<Command>) {
    let mut kernel = rkhs.kernel;
    kernel_combo(ui, "Kernel W", &mut kernel);
    if kernel != rkhs.kernel {
        commands.push(ScenarioEdit::Kernel(kernel).into());
    }
}

fn kernel_combo(ui: &mut egui::Ui, label: &str, kernel: &mut Kernel) {
    egui::ComboBox::from_label(label)
        .selected_text(labels::kernel_label(*kernel))
        .show_ui(ui, |ui| {
            for k in Kernel::ALL {
                ui.selectable_value(kernel, k, labels::kernel_label(k));
            }
        })
        .response
        .on_hover_text(labels::KERNEL_HINT);
}

/// The three extension blocks, each under a collapsing header.
pub fn extensions_ui(ui: &mut egui::Ui, scenario: &Scenario, commands: &mut Vec<Command>) {
    ui.heading("Extensions (SPEC §19–§22)");
    egui::CollapsingHeader::new("Inner-loop RKHS (§20)")
        .id_salt("ext_inner")
        .show(ui, |ui| inner_rkhs_ui(ui, scenario, commands));
    egui::CollapsingHeader::new("Actuator bounds + hedging (§21)")
        .id_salt("ext_actuators")
        .show(ui, |ui| {
            if let Some(block) = actuators_ui(ui, &scenario.actuators) {
                commands.push(ScenarioEdit::Actuators(block).into());
            }
        });
    egui::CollapsingHeader::new("Online centre growth (§22)")
        .id_salt("ext_growth")
        .show(ui, |ui| {
            if let Some(block) = growth_ui(ui, &scenario.rkhs.growth) {
                commands.push(ScenarioEdit::Growth(block).into());
            }
        });
}

/// Enable, `γ_N,rot`, `ℓ_rot`, the kernel and the cube of the inner term, and the torque
/// disturbance's lever arm it is there to learn.
fn inner_rkhs_ui(ui: &mut egui::Ui, scenario: &Scenario, commands: &mut Vec<Command>) {
    let current = &scenario.inner_loop.rkhs;
    let mut block = current.clone();
    ui.checkbox(&mut block.enabled, "Inner RKHS term on")
        .on_hover_text(labels::INNER_RKHS_HINT);
    if let Some(g) = value_row(
        ui,
        "rate γ_N,rot",
        "inner_gamma",
        block.gamma,
        0.0..=1e6,
        10.0,
    ) {
        block.gamma = g;
    }
    if let Some(l) = value_row(
        ui,
        "length scale ℓ_rot [rad/s]",
        "inner_ell",
        block.length_scale,
        0.01..=5.0,
        0.005,
    ) {
        block.length_scale = l;
    }
    kernel_combo(ui, "Kernel W_rot", &mut block.kernel);
    rate_cube_ui(ui, &mut block);
    if block != *current {
        commands.push(ScenarioEdit::InnerRkhs(block).into());
    }
    let arm = scenario.disturbance.torque_arm_m;
    ui.label("Torque disturbance arm [m] (τ_dist = arm × F_dist, SPEC 4.2):");
    ui.horizontal(|ui| {
        let mut new_arm = arm;
        for (k, a) in new_arm.iter_mut().enumerate() {
            if let Some(v) =
                committed_value(ui, &format!("torque_arm_{k}"), *a, -0.2..=0.2, 1e-3, 3)
            {
                *a = v;
            }
        }
        if new_arm != arm {
            commands.push(ScenarioEdit::TorqueArm(new_arm).into());
        }
    });
}

fn rate_cube_ui(ui: &mut egui::Ui, block: &mut InnerRkhsConfig) {
    let cube = &mut block.cube;
    if let Some(n) = value_row(
        ui,
        "centres per axis n_rot",
        "inner_n",
        f64::from(cube.n_per_axis),
        1.0..=f64::from(MAX_RATE_CUBE_N),
        0.05,
    ) {
        cube.n_per_axis = n.round() as u32;
    }
    if let Some(s) = value_row(
        ui,
        "spacing s_rot [rad/s]",
        "inner_spacing",
        cube.spacing,
        0.01..=2.0,
        0.005,
    ) {
        cube.spacing = s;
    }
    ui.label(
        egui::RichText::new(format!(
            "N_rot = {} centres on a cube of side {:.2} rad/s",
            cube.n_centers(),
            cube.spacing * f64::from(cube.n_per_axis.saturating_sub(1))
        ))
        .small()
        .weak(),
    );
}

/// An optional bound: a checkbox ("bounded") and its value; `default` when newly bounded.
fn bound_row(
    ui: &mut egui::Ui,
    label: &str,
    salt: &str,
    bound: &mut Option<f64>,
    default: f64,
    range: RangeInclusive<f64>,
) {
    ui.horizontal(|ui| {
        let mut on = bound.is_some();
        if ui.checkbox(&mut on, label).changed() {
            *bound = on.then_some(default);
        }
        if let Some(b) = bound.as_mut()
            && let Some(v) = committed_value(ui, salt, *b, range, 0.01, 3)
        {
            *b = v;
        }
    });
}

/// The bounds (unchecked = unbounded) and hedging; `Some` with the new block when changed.
fn actuators_ui(ui: &mut egui::Ui, current: &ActuatorsConfig) -> Option<ActuatorsConfig> {
    let mut block = current.clone();
    bound_row(
        ui,
        "thrust ≥ [N]",
        "thrust_min",
        &mut block.thrust_min_n,
        DEFAULT_THRUST_MIN_N,
        0.0..=30.0,
    );
    bound_row(
        ui,
        "thrust ≤ [N]",
        "thrust_max",
        &mut block.thrust_max_n,
        DEFAULT_THRUST_MAX_N,
        0.1..=30.0,
    );
    for (k, axis) in ["|τ_x| ≤ [N·m]", "|τ_y| ≤ [N·m]", "|τ_z| ≤ [N·m]"]
        .into_iter()
        .enumerate()
    {
        bound_row(
            ui,
            axis,
            &format!("torque_max_{k}"),
            &mut block.torque_max_nm[k],
            DEFAULT_TORQUE_MAX_NM,
            1e-3..=2.0,
        );
    }
    ui.checkbox(&mut block.hedging, "Pseudo-control hedging")
        .on_hover_text(labels::HEDGING_HINT);
    (block != *current).then_some(block)
}

/// On/off, the threshold `P̄`, `N_max` and `Δ_min`; `Some` with the new block when changed.
fn growth_ui(ui: &mut egui::Ui, current: &GrowthConfig) -> Option<GrowthConfig> {
    let mut block = current.clone();
    ui.checkbox(&mut block.enabled, "Grow centres online")
        .on_hover_text(labels::GROWTH_HINT);
    if let Some(p) = value_row(
        ui,
        "threshold P̄ (add where P_N > P̄)",
        "growth_threshold",
        block.power_threshold,
        0.01..=0.99,
        0.005,
    ) {
        block.power_threshold = p;
    }
    if let Some(n) = value_row(
        ui,
        "max centres N_max",
        "growth_max",
        f64::from(block.max_centers),
        1.0..=2000.0,
        1.0,
    ) {
        block.max_centers = n.round() as u32;
    }
    if let Some(dt) = value_row(
        ui,
        "min interval Δ_min [s]",
        "growth_interval",
        block.min_interval_s,
        0.0..=5.0,
        0.005,
    ) {
        block.min_interval_s = dt;
    }
    (block != *current).then_some(block)
}

/// The "thesis future work" presets, one button each with what to look for as the tooltip.
pub fn future_work_presets_ui(ui: &mut egui::Ui, commands: &mut Vec<Command>) {
    ui.label(egui::RichText::new("Thesis future work").strong());
    ui.horizontal_wrapped(|ui| {
        for p in Preset::ALL.into_iter().filter(|p| p.is_future_work()) {
            if ui
                .button(labels::preset_label(p))
                .on_hover_text(labels::preset_description(p))
                .clicked()
            {
                commands.push(RunControl::ApplyPreset(p).into());
            }
        }
    });
}
