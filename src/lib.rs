//! rkhs-mrac: a quadcopter flight-control simulator with robust MRAC and an RKHS adaptive term.
//!
//! * [`sim`] — the headless core (no UI dependency; usable as a library on its own).
//! * `cli` — the command line (native and WASI; not in the web build).
//! * `batch` — the sweep runner behind `rkhs-mrac sweep` (parallel natively, sequential on WASI).
//! * `input` — bounded reading of scenario and sweep documents from files and stdin (not on the web).
//! * `workbench` — the experiment the app shows, its runs, presets and commands (no UI dependency).
//! * `app`, `ui`, `render` — the interactive visualiser (feature `app`); `files` — what its File
//!   menu writes, decided without a window.

// Nothing on a user path may panic (STYLE.md §7); tests (`cfg(test)`) are exempt via clippy.toml.
#![warn(clippy::unwrap_used, clippy::expect_used)]
// Units are written in brackets as in SPEC.md (`[m/s]`, `[N·m]`), which rustdoc reads as links.
#![allow(rustdoc::broken_intra_doc_links)]

pub mod share;
/// The headless core, its own crate (`src/sim/`, `rkhs-mrac-sim`).
pub use rkhs_mrac_sim as sim;
pub mod workbench;

// Not in the web build (wasm32-unknown-unknown has no files and no process to exit).
#[cfg(not(all(target_arch = "wasm32", target_os = "unknown")))]
pub mod batch;
#[cfg(not(all(target_arch = "wasm32", target_os = "unknown")))]
pub mod cli;
#[cfg(not(all(target_arch = "wasm32", target_os = "unknown")))]
pub mod input;

#[cfg(feature = "app")]
pub mod app;
#[cfg(feature = "app")]
pub mod files;
#[cfg(feature = "app")]
pub mod render;
#[cfg(feature = "app")]
pub mod ui;
#[cfg(feature = "app")]
pub use eframe::egui;
