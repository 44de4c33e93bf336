//! The words of the UI for the domain's values: controller, run, preset and disturbance names,
//! and the presets' tooltips. The core and the workbench name things by their JSON spelling;
//! what a person reads is decided here.

use crate::sim::scenario::{ControllerKind, DisturbanceKind};
use crate::workbench::{Preset, RunSpec};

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

/// A run's name in legends and tables: its label, or its controller's name.
pub fn run_label(spec: &RunSpec) -> &str {
    if spec.label.is_empty() {
        controller_label(spec.controller)
    } else {
        &spec.label
    }
}

/// A disturbance waveform's name, with what it is like.
pub fn disturbance_label(kind: DisturbanceKind) -> &'static str {
    match kind {
        DisturbanceKind::None => "None",
        DisturbanceKind::Sine => "Sine (smooth)",
        DisturbanceKind::Triangle => "Triangle (continuous)",
        DisturbanceKind::Square => "Square (discontinuous)",
    }
}

/// A preset's button label.
pub fn preset_label(preset: Preset) -> &'static str {
    match preset {
        Preset::ThesisTable => "Thesis table (d = 0.2)",
        Preset::LearningVisible => "Learning visible (d = 0.02)",
        Preset::Disturbance(DisturbanceKind::Sine) => "Thesis comparison: sine",
        Preset::Disturbance(DisturbanceKind::Triangle) => "Thesis comparison: triangle",
        Preset::Disturbance(DisturbanceKind::Square) => "Thesis comparison: square",
        Preset::Disturbance(DisturbanceKind::None) => "Comparison without disturbance",
    }
}

/// A preset's tooltip.
pub fn preset_description(preset: Preset) -> &'static str {
    match preset {
        Preset::ThesisTable => {
            "All parameters from the thesis tables, outer dead zone d = 0.2: ‖e‖ exceeds d only \
             briefly, so the adaptive laws barely run (SPEC §18)."
        }
        Preset::LearningVisible => {
            "Thesis values with d = 0.02, below MRAC's steady error: the laws keep adapting and \
             the RKHS weights learn the disturbance."
        }
        Preset::Disturbance(_) => {
            "Restart MRAC, RKHS-cube and RKHS-torus on this disturbance (thesis figures \
             5.38 / 5.43 / 5.48), keeping the dead-zone width."
        }
    }
}

/// The label of the mark at the time a run diverged, in the time plots.
pub fn diverged_mark(run: &str, t_s: f64) -> String {
    format!("{run} diverged at t = {t_s:.3} s")
}
