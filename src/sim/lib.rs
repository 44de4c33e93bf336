//! The headless simulation core: plant, disturbances, trajectories, outer and inner loops, the RKHS
//! terms, actuator bounds, online centre growth, the closed loop, RK4, metrics and the scenario
//! format of SPEC.md (v1 §1–§18 and the extensions §19–§23).
//!
//! Pure and deterministic: no UI or web dependency, no clock, no threads, no file system (the only
//! process-wide state is the counter behind `Simulation::generation`, which no number depends
//! on). The app, the CLI, the sweeps ([`sweep`]) and the tests all drive
//! [`simulation::Simulation`] or [`result::run`].

// Nothing on a user path may panic (STYLE.md §7); tests (`cfg(test)`) are exempt via clippy.toml.
#![warn(clippy::unwrap_used, clippy::expect_used)]
// Units are written in brackets as in SPEC.md (`[m/s]`, `[N·m]`), which rustdoc reads as links.
#![allow(rustdoc::broken_intra_doc_links)]

pub mod actuators;
pub mod closed_loop;
pub mod csv_text;
pub mod disturbance;
pub mod growth;
pub mod history;
pub mod inner_loop;
pub mod integrator;
pub mod json;
pub mod kinematics;
pub mod limits;
pub mod lyapunov;
pub mod metrics;
pub mod outer_loop;
pub mod plant;
pub mod result;
pub mod rkhs;
pub mod sample;
pub mod scenario;
pub mod series;
pub mod simulation;
pub mod sweep;
pub mod thrust;
pub mod trajectory;
pub mod trig;

pub use metrics::{Metrics, StaticDiagnostics};
pub use result::{RunResult, run, run_while};
pub use scenario::{ControllerKind, DisturbanceKind, Scenario, ScenarioError};
pub use simulation::{
    Applied, ChangeError, DeadZones, Prepared, PreparedBuild, Simulation, StaticDiagnosticsBuild,
    Status,
};
