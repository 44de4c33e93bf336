//! What the UI can ask of the workbench, as values: an edit of the scenario every run flies, or a
//! control of the runs themselves. [`super::Workbench::apply`] is the one place they take effect.

use super::presets::Preset;
use super::run::RunSpec;
use crate::sim::rkhs::kernel::Kernel;
use crate::sim::scenario::{
    ActuatorsConfig, DisturbanceKind, GrowthConfig, InnerRkhsConfig, Scenario,
};

/// Everything the UI can ask for.
#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    /// Change the edited scenario.
    Edit(ScenarioEdit),
    /// Control the runs.
    Control(RunControl),
}

impl From<ScenarioEdit> for Command {
    fn from(edit: ScenarioEdit) -> Self {
        Self::Edit(edit)
    }
}

impl From<RunControl> for Command {
    fn from(control: RunControl) -> Self {
        Self::Control(control)
    }
}

/// A change of the edited scenario. Every run takes it — live where its state layout stays, by
/// a restart of that run where the number of centres changes — or, if any run's scenario would
/// be invalid, none does.
#[derive(Debug, Clone, PartialEq)]
pub enum ScenarioEdit {
    /// Outer dead-zone width `d` (SPEC 6.11).
    DeadZone(f64),
    /// Disturbance waveform.
    Disturbance(DisturbanceKind),
    /// Amplitude `A` [N] of the active waveform.
    DisturbanceAmplitude(f64),
    /// Kernel length scale `ℓ` [m/s].
    LengthScale(f64),
    /// Kernel adaptation rate `γ_N`.
    KernelGamma(f64),
    /// Cube lattice (a new `n` changes the number of centres).
    Cube {
        /// `n_per_axis`.
        n_per_axis: u32,
        /// `spacing` [m/s].
        spacing: f64,
    },
    /// Torus layout (a new ring or per-ring count changes the number of centres).
    Torus {
        /// `n_rings`.
        n_rings: u32,
        /// `n_per_ring`.
        n_per_ring: u32,
        /// `radius` [m/s].
        radius: f64,
    },
    /// The outer kernel `W` (SPEC §19); live (the layout stays).
    Kernel(Kernel),
    /// The whole inner-loop RKHS block (SPEC §20: enable, `γ_N,rot`, `ℓ_rot`, kernel, cube);
    /// turning it on or changing `n_rot` changes the state layout, so the runs restart.
    InnerRkhs(InnerRkhsConfig),
    /// The torque-disturbance lever arm `torque_arm_m` [m] (SPEC 4.2): `τ_dist = arm × F_dist`.
    TorqueArm([f64; 3]),
    /// The actuator bounds and hedging (SPEC §21).
    Actuators(ActuatorsConfig),
    /// Online centre growth (SPEC §22).
    Growth(GrowthConfig),
}

impl ScenarioEdit {
    /// Writes the edit into `scenario` (unchecked: the workbench validates the result).
    pub fn apply_to(&self, scenario: &mut Scenario) {
        match *self {
            Self::DeadZone(d) => scenario.outer_loop.dead_zone = d,
            Self::Disturbance(kind) => scenario.disturbance.kind = kind,
            Self::DisturbanceAmplitude(a) => scenario.disturbance.set_amplitude_n(a),
            Self::LengthScale(l) => scenario.rkhs.length_scale = l,
            Self::KernelGamma(g) => scenario.rkhs.gamma = g,
            Self::Cube {
                n_per_axis,
                spacing,
            } => {
                scenario.rkhs.cube.n_per_axis = n_per_axis;
                scenario.rkhs.cube.spacing = spacing;
            }
            Self::Torus {
                n_rings,
                n_per_ring,
                radius,
            } => {
                let torus = &mut scenario.rkhs.torus;
                torus.n_rings = n_rings;
                torus.n_per_ring = n_per_ring;
                torus.radius = radius;
            }
            Self::Kernel(kernel) => scenario.rkhs.kernel = kernel,
            Self::InnerRkhs(ref block) => scenario.inner_loop.rkhs = block.clone(),
            Self::TorqueArm(arm) => scenario.disturbance.torque_arm_m = arm,
            Self::Actuators(ref block) => scenario.actuators = block.clone(),
            Self::Growth(ref block) => scenario.rkhs.growth = block.clone(),
        }
    }
}

/// A control of the runs: time, which runs fly, a preset or file, a centre moved by hand.
#[derive(Debug, Clone, PartialEq)]
pub enum RunControl {
    /// Start or stop time.
    SetPlaying(bool),
    /// Restart every run from `t = 0`.
    Reset,
    /// Advance every run by this many simulated seconds (rounded to whole steps, at least one),
    /// paused or not.
    Step(f64),
    /// Simulated seconds per real second (clamped to [`super::SPEED_RANGE`]).
    SetSpeed(f64),
    /// Restart automatically at the horizon.
    SetLoop(bool),
    /// Show this run in detail (it joins the comparison if absent).
    SetFocus(RunSpec),
    /// Add a run to the comparison or remove it (the last run stays).
    SetCompared(RunSpec, bool),
    /// Fly what a preset sets up (restarts every run; speed, play and loop stay).
    ApplyPreset(Preset),
    /// Replace the edited scenario (an import), restarting every run.
    LoadScenario(Box<Scenario>),
    /// Load the scenario of a shared link's fragment (`#s1=…`); a link that cannot be used
    /// changes nothing and leaves a warning that says why.
    LoadLink(String),
    /// Move centre `index` of the focused run to `position` [m/s] (live; the run's layout becomes
    /// custom).
    MoveCenter {
        /// Centre index.
        index: usize,
        /// New position [m/s].
        position: [f64; 3],
    },
}
