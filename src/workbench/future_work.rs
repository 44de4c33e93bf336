//! The "thesis future work" presets (SPEC §19–§22): each extension set up where its effect is
//! visible, flown beside what it improves on — one controller twice with different settings where
//! that is the comparison. The settings are those of the measured rows in `docs/extensions.md`
//! (40-s sine runs from the thesis values), so the tooltips' numbers are what the user sees.

use super::presets::Setup;
use super::run::RunSpec;
use crate::sim::rkhs::kernel::Kernel;
use crate::sim::scenario::{ControllerKind, DisturbanceKind, Scenario};
use serde_json::{Map, Value, json};

/// Thrust bound of the hedging preset [N] (`sweeps/v2_actuators.json`): below the 10.64 N the
/// commanded thrust peaks at, so the clamp binds.
pub const HEDGING_THRUST_MAX_N: f64 = 10.4;

/// Torque bounds of the hedging preset [N·m] (`sweeps/v2_actuators.json`).
pub const HEDGING_TORQUE_MAX_NM: [f64; 3] = [0.2, 0.2, 0.05];

/// Lever arm of the torque disturbance of the inner-RKHS preset [m] (SPEC §20.5).
pub const TORQUE_ARM_M: [f64; 3] = [0.01, 0.02, 0.03];

/// Inner dead zone of the inner-RKHS preset [rad/s] (SPEC §20.5).
pub const INNER_RKHS_DEAD_ZONE: f64 = 0.01;

/// Outer dead zone of the growth and kernel presets: below MRAC's steady error, so the kernel
/// laws keep running and the layouts differ visibly (`docs/extensions.md` §19, §22).
pub const LEARNING_DEAD_ZONE: f64 = 0.05;

/// Run labels of the presets (ids too; the words are the UI's, but an id must be fixed here).
pub mod run_labels {
    /// MRAC with the bounds, without hedging.
    pub const BOUNDED: &str = "MRAC, bounded";
    /// MRAC with the bounds and hedging.
    pub const HEDGED: &str = "MRAC, bounded + hedging";
    /// MRAC with the inner kernel term.
    pub const INNER_RKHS: &str = "MRAC + inner RKHS";
    /// One centre at the origin, growing.
    pub const GROWN: &str = "RKHS grown from 1 centre";
    /// The cube with the Gaussian kernel.
    pub const GAUSSIAN: &str = "RKHS cube, Gaussian";
}

fn overrides(value: Value) -> Map<String, Value> {
    match value {
        Value::Object(map) => map,
        _ => Map::new(),
    }
}

fn labelled(controller: ControllerKind, label: &str, over: Value) -> RunSpec {
    RunSpec {
        controller,
        overrides: overrides(over),
        label: label.to_owned(),
    }
}

/// The thesis values on the sine wave with outer dead zone `d`.
fn sine(d: f64) -> Scenario {
    let mut scenario = Scenario {
        name: "app".to_owned(),
        ..Scenario::default()
    };
    scenario.disturbance.kind = DisturbanceKind::Sine;
    scenario.outer_loop.dead_zone = d;
    scenario
}

/// MRAC with thrust ≤ 10.4 N and torque ≤ [0.2, 0.2, 0.05] N·m, without and with hedging.
pub fn hedging() -> Setup {
    let mut scenario = sine(super::presets::TABLE_DEAD_ZONE);
    scenario.actuators.thrust_max_n = Some(HEDGING_THRUST_MAX_N);
    scenario.actuators.torque_max_nm = HEDGING_TORQUE_MAX_NM.map(Some);
    scenario.actuators.hedging = false;
    let bounded = labelled(ControllerKind::Mrac, run_labels::BOUNDED, json!({}));
    let hedged = labelled(
        ControllerKind::Mrac,
        run_labels::HEDGED,
        json!({"actuators": {"hedging": true}}),
    );
    let focus = hedged.id();
    Setup {
        scenario,
        compare: vec![bounded, hedged],
        focus,
    }
}

/// MRAC with the torque disturbance, inner MRAC rates 0 and `d_rot = 0.01` (SPEC §20.5), without
/// and with the inner kernel term.
pub fn inner_rkhs() -> Setup {
    let mut scenario = sine(super::presets::TABLE_DEAD_ZONE);
    scenario.disturbance.torque_arm_m = TORQUE_ARM_M;
    let inner = &mut scenario.inner_loop;
    inner.gamma_x = 0.0;
    inner.gamma_r = 0.0;
    inner.gamma_theta = 0.0;
    inner.dead_zone = INNER_RKHS_DEAD_ZONE;
    let with = labelled(
        ControllerKind::Mrac,
        run_labels::INNER_RKHS,
        json!({"inner_loop": {"rkhs": {"enabled": true}}}),
    );
    let focus = with.id();
    Setup {
        scenario,
        compare: vec![RunSpec::plain(ControllerKind::Mrac), with],
        focus,
    }
}

/// One centre at the origin growing online (`v2_growth__sine`) beside the fixed 27-centre cube,
/// `d = 0.05`.
pub fn growth() -> Setup {
    let mut scenario = sine(LEARNING_DEAD_ZONE);
    scenario.rkhs.custom.centers = vec![[0.0; 3]];
    let grown = labelled(
        ControllerKind::RkhsCustom,
        run_labels::GROWN,
        json!({"rkhs": {"growth": {"enabled": true}}}),
    );
    let focus = grown.id();
    Setup {
        scenario,
        compare: vec![RunSpec::plain(ControllerKind::RkhsCube), grown],
        focus,
    }
}

/// The default cube with Wendland ψ₃,₁ and with the Gaussian, `d = 0.05`.
pub fn kernels() -> Setup {
    let scenario = sine(LEARNING_DEAD_ZONE);
    let gaussian = labelled(
        ControllerKind::RkhsCube,
        run_labels::GAUSSIAN,
        json!({"rkhs": {"kernel": Kernel::Gaussian.as_str()}}),
    );
    let focus = gaussian.id();
    Setup {
        scenario,
        compare: vec![RunSpec::plain(ControllerKind::RkhsCube), gaussian],
        focus,
    }
}
