//! Starting points of the app: the thesis's table values, a setting where learning is visible,
//! and the thesis's comparison under each disturbance.

use crate::sim::scenario::{ControllerKind, DisturbanceKind, Scenario};
use crate::workbench::Settings;
use serde::{Deserialize, Serialize};

/// Dead-zone width of the "learning visible" preset: below the steady tracking error of MRAC
/// (≈0.07), so the adaptive laws keep running; the table value 0.2 switches them off after 0.3 s.
pub const LEARNING_DEAD_ZONE: f64 = 0.02;

/// A named set of settings.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Preset {
    /// Thesis Table values (SPEC §14), `d = 0.2`: adaptation is active only during the first 0.3 s.
    ThesisTable,
    /// Table values with `d = 0.02`: the laws stay active and the kernel weights visibly learn.
    LearningVisible,
    /// The thesis's comparison (MRAC vs RKHS cube vs torus) under one disturbance, keeping `d`.
    Disturbance(DisturbanceKind),
}

impl Preset {
    /// The presets offered in the UI, in order.
    pub const ALL: [Self; 5] = [
        Self::LearningVisible,
        Self::ThesisTable,
        Self::Disturbance(DisturbanceKind::Sine),
        Self::Disturbance(DisturbanceKind::Triangle),
        Self::Disturbance(DisturbanceKind::Square),
    ];

    /// Button label.
    pub fn label(self) -> &'static str {
        match self {
            Self::ThesisTable => "Thesis table (d = 0.2)",
            Self::LearningVisible => "Learning visible (d = 0.02)",
            Self::Disturbance(DisturbanceKind::Sine) => "Thesis comparison: sine",
            Self::Disturbance(DisturbanceKind::Triangle) => "Thesis comparison: triangle",
            Self::Disturbance(DisturbanceKind::Square) => "Thesis comparison: square",
            Self::Disturbance(DisturbanceKind::None) => "Comparison without disturbance",
        }
    }

    /// Tooltip.
    pub fn description(self) -> &'static str {
        match self {
            Self::ThesisTable => {
                "All parameters from the thesis tables, outer dead zone d = 0.2: ‖e‖ exceeds d only \
                 briefly, so the adaptive laws barely run (SPEC §18)."
            }
            Self::LearningVisible => {
                "Thesis values with d = 0.02, below MRAC's steady error: the laws keep adapting and \
                 the RKHS weights learn the disturbance."
            }
            Self::Disturbance(_) => {
                "Restart MRAC, RKHS-cube and RKHS-torus on this disturbance (thesis figures \
                 5.38 / 5.43 / 5.48), keeping the dead-zone width."
            }
        }
    }

    /// The settings of the preset; `current` is the scenario in force (its disturbance and dead
    /// zone are kept where the preset does not set them).
    pub fn settings_from(self, current: &Scenario) -> Settings {
        let (disturbance, dead_zone) = match self {
            Self::ThesisTable => (current.disturbance.kind, 0.2),
            Self::LearningVisible => (current.disturbance.kind, LEARNING_DEAD_ZONE),
            Self::Disturbance(kind) => (kind, current.outer_loop.dead_zone),
        };
        let mut scenario = Scenario {
            name: "app".to_owned(),
            ..Scenario::default()
        };
        scenario.disturbance.kind = disturbance;
        scenario.outer_loop.dead_zone = dead_zone;
        Settings {
            scenario,
            compare: vec![
                ControllerKind::Mrac,
                ControllerKind::RkhsCube,
                ControllerKind::RkhsTorus,
            ],
            focus: ControllerKind::RkhsCube,
            speed: 2.0,
            playing: true,
            loop_runs: false,
        }
    }

    /// The settings of the preset from the built-in defaults with disturbance `kind`.
    pub fn settings(self, kind: DisturbanceKind) -> Settings {
        let mut base = Scenario::default();
        base.disturbance.kind = kind;
        base.outer_loop.dead_zone = LEARNING_DEAD_ZONE;
        self.settings_from(&base)
    }
}
