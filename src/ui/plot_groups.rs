//! The time plots in named groups — errors, gains, learning, actuators, signals — that the user
//! shows or hides, with how many plot rows fill the visible height. The choice is persisted with
//! the app (serde defaults: settings saved before the groups existed load with the defaults);
//! a preset brings its own sensible choice ([`PlotGroups::for_preset`]).

use super::{plots, plots_learning};
use crate::egui;
use crate::workbench::{Preset, Workbench};
use serde::{Deserialize, Serialize};

/// Plot rows that fill the visible height, at most (more scroll).
pub const ROWS_RANGE: std::ops::RangeInclusive<u32> = 1..=6;

/// Smallest height of one plot [points]: below it tick labels collide at 1280×800.
pub const MIN_PLOT_HEIGHT: f32 = 110.0;

/// Which plot groups are shown (persisted).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default)]
pub struct PlotGroups {
    /// `‖e‖` with the dead zone, `‖e_ω‖`.
    pub errors: bool,
    /// The adaptive-gain norms.
    pub gains: bool,
    /// `f̂_N` vs `F_dist` and `N` over time (with a kernel run), `f̂_N,rot` vs `τ_dist` (where a
    /// torque is injected or learned) (SPEC §22–§23).
    pub learning: bool,
    /// Commanded vs delivered thrust and torque (SPEC §21).
    pub actuators: bool,
    /// The disturbance waveform and the position per axis.
    pub signals: bool,
    /// Plot rows that fill the visible height (in [`ROWS_RANGE`]).
    pub rows: u32,
}

impl Default for PlotGroups {
    /// Errors, gains, learning and signals, three rows to the screen.
    fn default() -> Self {
        Self {
            errors: true,
            gains: true,
            learning: true,
            actuators: false,
            signals: true,
            rows: 3,
        }
    }
}

impl PlotGroups {
    /// What a preset is about: the actuators for hedging, the learning for the inner term,
    /// growth and kernels (with the errors always), the v1 groups for the thesis presets.
    pub fn for_preset(preset: Preset) -> Self {
        let only = |learning: bool, actuators: bool| Self {
            errors: true,
            gains: false,
            learning,
            actuators,
            signals: false,
            rows: 3,
        };
        match preset {
            Preset::Hedging => only(false, true),
            Preset::InnerRkhs | Preset::Growth | Preset::Kernels => only(true, false),
            Preset::ThesisTable | Preset::LearningVisible | Preset::Disturbance(_) => {
                Self::default()
            }
        }
    }

    fn groups_mut(&mut self) -> [(&'static str, &mut bool); 5] {
        [
            ("errors", &mut self.errors),
            ("gains", &mut self.gains),
            ("learning", &mut self.learning),
            ("actuators", &mut self.actuators),
            ("signals", &mut self.signals),
        ]
    }
}

/// The group toggles and the rows setting, on one line.
fn toggles_ui(ui: &mut egui::Ui, groups: &mut PlotGroups) {
    ui.horizontal_wrapped(|ui| {
        ui.label("Plots:");
        for (name, on) in groups.groups_mut() {
            ui.toggle_value(on, name)
                .on_hover_text(format!("Show or hide the {name} plots"));
        }
        ui.separator();
        ui.add(egui::Slider::new(&mut groups.rows, ROWS_RANGE).text("rows per screen"))
            .on_hover_text("How many plot rows fill the visible height; more rows scroll");
    });
}

/// A plot of the grid: draws itself at the given height.
type PlotFn = fn(&mut egui::Ui, &Workbench, f32);

/// A plot and the title drawn above it (`None`: the plot draws its own).
type Entry = (Option<&'static str>, PlotFn);

/// The plots of the shown groups, in order.
fn shown(groups: &PlotGroups, wb: &Workbench) -> Vec<Entry> {
    let mut out: Vec<Entry> = Vec::new();
    if groups.errors {
        out.push((None, plots::error_plot));
        out.push((
            Some("Inner (rate) error ‖e_ω‖ with the inner dead zone d_rot"),
            plots::rate_error_plot,
        ));
    }
    if groups.gains {
        out.push((
            Some("Adaptive gain norms of the controller in detail"),
            plots::gains_plot,
        ));
    }
    if groups.learning {
        let kernel = wb.runs().iter().any(|r| r.kind().is_rkhs());
        if kernel {
            out.push((None, plots_learning::learned_force_plot));
        }
        // The torque plot only where there is a torque to learn or an inner term learning it.
        let torque = wb.settings().scenario.disturbance.torque_arm_m != [0.0; 3]
            || wb.runs().iter().any(|r| r.sim.n_centers_rot() > 0);
        if torque {
            out.push((None, plots_learning::learned_torque_plot));
        }
        if kernel {
            out.push((None, plots_learning::centers_plot));
        }
    }
    if groups.actuators {
        out.push((None, plots_learning::thrust_plot));
        out.push((None, plots_learning::torque_plot));
    }
    if groups.signals {
        out.push((Some("Disturbance waveform f(t)"), plots::disturbance_plot));
        out.push((Some("Position x (N)"), |ui, wb, h| {
            plots::position_plot(ui, wb, 0, h);
        }));
        out.push((Some("Position y (E)"), |ui, wb, h| {
            plots::position_plot(ui, wb, 1, h);
        }));
        out.push((Some("Position z (D)"), |ui, wb, h| {
            plots::position_plot(ui, wb, 2, h);
        }));
    }
    out
}

/// The toggles, then the shown plots in two columns, `rows` of them filling the visible height
/// (at least [`MIN_PLOT_HEIGHT`] each), in a vertical scroll area. Returns the scroll area's
/// rectangle (what the PNG export crops to).
pub fn grouped_plots_ui(ui: &mut egui::Ui, wb: &Workbench, groups: &mut PlotGroups) -> egui::Rect {
    toggles_ui(ui, groups);
    groups.rows = groups.rows.clamp(*ROWS_RANGE.start(), *ROWS_RANGE.end());
    let plots = shown(groups, wb);
    if plots.is_empty() {
        return ui
            .label(egui::RichText::new("Every plot group is hidden.").weak())
            .rect;
    }
    // Each plot carries a one-line title above it.
    let rows = (plots.len().div_ceil(2) as f32).min(groups.rows as f32);
    let plot_h = ((ui.available_height() - 8.0) / rows - 22.0).max(MIN_PLOT_HEIGHT);
    let area = egui::ScrollArea::vertical()
        .id_salt("plots")
        .show(ui, |ui| {
            ui.columns(2, |cols| {
                for (i, (title, plot)) in plots.iter().enumerate() {
                    let ui = &mut cols[i % 2];
                    if let Some(title) = title {
                        ui.label(egui::RichText::new(*title).small());
                    }
                    plot(ui, wb, plot_h);
                }
            });
        });
    area.inner_rect
}
