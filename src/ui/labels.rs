//! The words of the UI for the domain's values: controller, run, preset and disturbance names,
//! and the presets' tooltips. The core and the workbench name things by their JSON spelling;
//! what a person reads is decided here.

use crate::sim::rkhs::kernel::Kernel;
use crate::sim::scenario::{ControllerKind, DisturbanceKind};
use crate::workbench::{BuildKind, BuildProgress, Preset, RunSpec};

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
        Preset::Hedging => "Hedging off vs on (§21)",
        Preset::InnerRkhs => "Inner RKHS, torque disturbance (§20)",
        Preset::Growth => "Growth from one centre (§22)",
        Preset::Kernels => "Gaussian vs Wendland (§19)",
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
        Preset::Hedging => {
            "MRAC twice on the sine, thrust ≤ 10.4 N, torque ≤ [0.2, 0.2, 0.05] N·m. Look at the \
             actuator plots: without hedging the commanded thrust winds up (8.6e10 N by 40 s, \
             steady-state ‖e‖ 399) while the delivered one sits on the bound; with hedging the \
             reference slows instead and ‖e‖ settles at 0.0535."
        }
        Preset::InnerRkhs => {
            "MRAC twice under the torque disturbance (arm [0.01, 0.02, 0.03] m), inner MRAC \
             rates 0, d_rot = 0.01: with the inner kernel term ‖e_ω‖ falls 3× (steady state \
             0.0294 → 0.0094 rad/s) and f̂_N,rot follows τ_dist on the learning plots. The \
             velocity view's body-rate toggle shows the ω centres."
        }
        Preset::Growth => {
            "One centre at the origin growing online (d = 0.05) beside the fixed 27-centre cube. \
             Watch centres appear along the flown velocities and N over time: 24 added in the \
             first 5.9 s, none after; the steady-state error ends as the cube's (0.0336 vs \
             0.0325)."
        }
        Preset::Kernels => {
            "The default cube with Wendland ψ₃,₁ and with the Gaussian (d = 0.05). Open the \
             power function: sup P_N 0.77 vs 0.09 (d0 2.9 vs 0.33). Tracking hardly differs \
             (0.0325 vs 0.0346); the Gaussian learns the force better (RMS(F_dist − f̂_N) 0.325 \
             vs 0.285 N in the table)."
        }
    }
}

/// A kernel's name in the picker, with its smoothness or support (SPEC §19).
pub fn kernel_label(kernel: Kernel) -> &'static str {
    match kernel {
        Kernel::Wendland31 => "Wendland ψ₃,₁ (C², compact)",
        Kernel::Wendland32 => "Wendland ψ₃,₂ (C⁴, compact)",
        Kernel::Wendland33 => "Wendland ψ₃,₃ (C⁶, compact)",
        Kernel::Gaussian => "Gaussian (global)",
        Kernel::InverseMultiquadric => "Inverse multiquadric (global)",
    }
}

/// What the kernel picker's tooltip says (numbers from `docs/extensions.md`, default cube).
pub const KERNEL_HINT: &str = "The kernel W of (7.2), SPEC §19. The Wendland functions vanish \
    beyond one length scale (only nearby centres act); the Gaussian and the inverse multiquadric \
    reach everywhere: sup P_N falls from 0.77 to 0.09 and d0 from 2.9 to 0.33 on the default \
    cube, at a Gram matrix 10⁴ times worse conditioned. Live: the weights stay.";

/// The inner-loop RKHS switch's tooltip (SPEC §20; numbers from `docs/extensions.md`).
pub const INNER_RKHS_HINT: &str = "A kernel term over the body rates ω, subtracted from τ_ad \
    (20.3), adapting inside the inner dead zone (20.4). Its state follows Θ̂_N, so switching it \
    on restarts the runs. With the torque disturbance (arm [0.01, 0.02, 0.03] m), inner MRAC \
    rates 0 and d_rot = 0.01 it cuts the rotational steady-state error 0.0294 → 0.0094 rad/s.";

/// The hedging switch's tooltip (SPEC §21; numbers from `docs/extensions.md`).
pub const HEDGING_HINT: &str = "Slow the reference models by what the actuators could not \
    deliver (21.3)–(21.6). MRAC, sine, thrust ≤ 10.4 N and torque ≤ [0.2, 0.2, 0.05] N·m: \
    without hedging the run drifts (steady-state ‖e‖ 399, thrust command 8.6e10 N); with it \
    0.0535. A bound that never binds gives a hedge of exactly 0.";

/// The growth switch's tooltip (SPEC §22; numbers from `docs/extensions.md`).
pub const GROWTH_HINT: &str = "Between steps, add a centre at the current velocity where the \
    power function exceeds P̄ (22.1)–(22.2); K⁻¹ grows by the bordered inverse. Only the kernel \
    runs grow. From one centre at d = 0.05 the layout builds itself: 24 centres in 5.9 s, then \
    none, ending as good as the 27-centre cube (0.0336 vs 0.0325).";

/// The label of the mark at the time a run diverged, in the time plots.
pub fn diverged_mark(run: &str, t_s: f64) -> String {
    format!("{run} diverged at t = {t_s:.3} s")
}

/// What a pending build is for, in its progress indicator.
pub fn build_label(kind: BuildKind) -> &'static str {
    match kind {
        BuildKind::Restart => "Restarting the runs",
        BuildKind::Preset => "Building the preset's runs",
        BuildKind::Scenario => "Building the loaded scenario's runs",
        BuildKind::Link => "Building the shared link's runs",
        BuildKind::Change => "Rebuilding the runs' models",
        BuildKind::AddRun => "Building the added run",
        BuildKind::Loop => "Restarting the loop",
    }
}

/// The progress bar's text: for how many centres, how far (what is built is the line above it,
/// [`build_label`]); short enough for the controls panel at its narrowest.
pub fn build_progress_text(p: &BuildProgress) -> String {
    format!(
        "Gram inverse, N = {}: {:.0} %",
        p.centers,
        p.fraction * 100.0
    )
}

/// The progress indicator's tooltip.
pub const BUILD_HINT: &str = "K and its inverse are built off the frame (SPEC 7.4); the runs on \
    screen keep flying until the new ones are ready, then replace them. A newer command \
    supersedes this one.";
