//! Starting points of the app: the thesis's table values, a setting where learning is visible,
//! and the thesis's comparison under each disturbance. A preset says what is flown (scenario,
//! runs, focus); how fast and whether time runs stay the user's. Names and tooltips are the UI's
//! (`crate::ui::labels`). The "thesis future work" set is in [`super::future_work`].

use super::future_work;
use super::run::{RunId, RunSpec};
use crate::sim::scenario::{ControllerKind, DisturbanceKind, Scenario};
use serde::{Deserialize, Serialize};

/// Dead-zone width of the "learning visible" preset: below the steady tracking error of MRAC
/// (≈0.07), so the adaptive laws keep running; the table value 0.2 switches them off after 0.3 s.
pub const LEARNING_DEAD_ZONE: f64 = 0.02;

/// The outer dead-zone width of the thesis tables (SPEC §14).
pub const TABLE_DEAD_ZONE: f64 = 0.2;

/// A named starting point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Preset {
    /// Thesis Table values (SPEC §14), `d = 0.2`: adaptation is active only during the first 0.3 s.
    ThesisTable,
    /// Table values with `d = 0.02`: the laws stay active and the kernel weights visibly learn.
    LearningVisible,
    /// The thesis's comparison (MRAC vs RKHS cube vs torus) under one disturbance, keeping `d`.
    Disturbance(DisturbanceKind),
    /// Future work (SPEC §21): bounded MRAC without and with pseudo-control hedging.
    Hedging,
    /// Future work (SPEC §20): MRAC under the torque disturbance without and with the inner RKHS.
    InnerRkhs,
    /// Future work (SPEC §22): one centre growing online beside the fixed cube.
    Growth,
    /// Future work (SPEC §19): the cube with the Wendland ψ₃,₁ and the Gaussian kernel.
    Kernels,
}

/// What a preset flies.
#[derive(Debug, Clone, PartialEq)]
pub struct Setup {
    /// The edited scenario.
    pub scenario: Scenario,
    /// The runs, in display order.
    pub compare: Vec<RunSpec>,
    /// The run shown in detail (one of `compare`).
    pub focus: RunId,
}

impl Preset {
    /// The presets offered in the UI, in order.
    pub const ALL: [Self; 9] = [
        Self::LearningVisible,
        Self::ThesisTable,
        Self::Disturbance(DisturbanceKind::Sine),
        Self::Disturbance(DisturbanceKind::Triangle),
        Self::Disturbance(DisturbanceKind::Square),
        Self::Hedging,
        Self::InnerRkhs,
        Self::Growth,
        Self::Kernels,
    ];

    /// Whether the preset is one of the "thesis future work" set (SPEC §19–§22), offered apart.
    pub fn is_future_work(self) -> bool {
        matches!(
            self,
            Self::Hedging | Self::InnerRkhs | Self::Growth | Self::Kernels
        )
    }

    /// The preset's setup; `current` is the scenario in force (its disturbance and dead zone are
    /// kept where the preset does not set them).
    pub fn setup_from(self, current: &Scenario) -> Setup {
        let (disturbance, dead_zone) = match self {
            Self::ThesisTable => (current.disturbance.kind, TABLE_DEAD_ZONE),
            Self::LearningVisible => (current.disturbance.kind, LEARNING_DEAD_ZONE),
            Self::Disturbance(kind) => (kind, current.outer_loop.dead_zone),
            Self::Hedging => return future_work::hedging(),
            Self::InnerRkhs => return future_work::inner_rkhs(),
            Self::Growth => return future_work::growth(),
            Self::Kernels => return future_work::kernels(),
        };
        let mut scenario = Scenario {
            name: "app".to_owned(),
            ..Scenario::default()
        };
        scenario.disturbance.kind = disturbance;
        scenario.outer_loop.dead_zone = dead_zone;
        Setup {
            scenario,
            compare: [
                ControllerKind::Mrac,
                ControllerKind::RkhsCube,
                ControllerKind::RkhsTorus,
            ]
            .map(RunSpec::plain)
            .to_vec(),
            focus: RunId::of(ControllerKind::RkhsCube),
        }
    }

    /// The preset's setup from the built-in defaults with disturbance `kind` and the
    /// "learning visible" dead zone.
    pub fn setup(self, kind: DisturbanceKind) -> Setup {
        let mut base = Scenario::default();
        base.disturbance.kind = kind;
        base.outer_loop.dead_zone = LEARNING_DEAD_ZONE;
        self.setup_from(&base)
    }
}
