//! Drives the workbench's pending build ([`crate::workbench::pending`]) from the frame loop:
//! natively on a worker thread (the frame only polls for the result), in the browser — no
//! threads — a slice of at most [`BUILD_BUDGET_S`] of work per frame. While a build is pending the
//! frame keeps repainting, so the progress indicator moves. [`DiagnosticsSlices`] does the same
//! for the static diagnostics in the browser (natively they have their own worker, `app/mod.rs`).

use crate::egui;
use crate::sim::{Simulation, StaticDiagnosticsBuild};
use crate::workbench::Workbench;
#[cfg(not(target_arch = "wasm32"))]
use crate::workbench::{BuildDone, BuildJob};
use web_time::Instant;

/// Time spent building per frame where the build runs in the frame [s]: with drawing, a frame
/// stays near 60 Hz.
pub const BUILD_BUDGET_S: f64 = 0.010;

/// Most time spent building in one frame [s], where frames are slow anyway (see
/// [`frame_budget_s`]).
pub const MAX_BUILD_BUDGET_S: f64 = 0.050;

/// The time a frame may spend building, given the interval between the last frames [s]: at
/// least [`BUILD_BUDGET_S`]; a quarter of the interval where frames already take longer than
/// 40 ms (a software renderer, a slow device), at most [`MAX_BUILD_BUDGET_S`] — the frame rate
/// then drops by a fifth at most, instead of a build taking minutes at a fixed 10 ms per slow
/// frame.
pub fn frame_budget_s(interval_s: f64) -> f64 {
    if interval_s.is_finite() {
        (0.25 * interval_s).clamp(BUILD_BUDGET_S, MAX_BUILD_BUDGET_S)
    } else {
        BUILD_BUDGET_S
    }
}

/// Work units per [`Workbench::advance_build`] call inside the budget (≈ 0.1–0.5 ms; one call
/// overruns by at most one item, `N²` units, ≈ 1–3 ms at `N = 1000`).
pub const UNITS_PER_CALL: u64 = 250_000;

/// How often the progress indicator repaints while a worker builds.
#[cfg(not(target_arch = "wasm32"))]
const PROGRESS_REPAINT: std::time::Duration = std::time::Duration::from_millis(50);

/// The driver's state: natively, the worker's channel; and what the log line says when a build
/// ends (when it started, frames, the longest time spent building in one frame).
#[derive(Default)]
pub struct BuildDriver {
    #[cfg(not(target_arch = "wasm32"))]
    worker: Option<std::sync::mpsc::Receiver<BuildDone>>,
    started: Option<(Instant, u32, f64)>,
}

impl BuildDriver {
    /// Advances the pending build for this frame (see the module doc); `interval_s` is the time
    /// between the last frames ([`frame_budget_s`]).
    pub fn drive(&mut self, wb: &mut Workbench, ctx: &egui::Context, interval_s: f64) {
        if !wb.is_building() {
            return;
        }
        let t0 = Instant::now();
        #[cfg(not(target_arch = "wasm32"))]
        {
            let _ = interval_s;
            self.drive_worker(wb, ctx);
        }
        #[cfg(target_arch = "wasm32")]
        {
            advance_in_frame(wb, frame_budget_s(interval_s));
            ctx.request_repaint();
        }
        let spent = t0.elapsed().as_secs_f64();
        let (start, frames, longest) = self.started.get_or_insert((t0, 0, 0.0));
        *frames += 1;
        *longest = longest.max(spent);
        if !wb.is_building() {
            log::info!(
                "runs built in {:.2} s over {frames} frames (longest in one frame {:.1} ms)",
                start.elapsed().as_secs_f64(),
                *longest * 1e3
            );
            self.started = None;
        }
    }

    #[cfg(not(target_arch = "wasm32"))]
    fn drive_worker(&mut self, wb: &mut Workbench, ctx: &egui::Context) {
        use std::sync::mpsc::TryRecvError;
        if let Some(rx) = &self.worker {
            match rx.try_recv() {
                Ok(done) => {
                    wb.deliver_build(done);
                    self.worker = None;
                }
                Err(TryRecvError::Empty) => {}
                // The worker died (a bug): finish the build here rather than never.
                Err(TryRecvError::Disconnected) => {
                    self.worker = None;
                    wb.finish_build();
                }
            }
        }
        // A new build (none yet, or the last one superseded) goes to a fresh worker.
        if let Some(job) = wb.take_build_job() {
            self.worker = Some(spawn(job, ctx.clone()));
        }
        if wb.is_building() {
            ctx.request_repaint_after(PROGRESS_REPAINT);
        }
    }
}

/// Runs `job` on a new thread; its result arrives on the returned channel.
#[cfg(not(target_arch = "wasm32"))]
fn spawn(job: BuildJob, ctx: egui::Context) -> std::sync::mpsc::Receiver<BuildDone> {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        // The app may have moved on (superseded or closed): nobody waits then.
        let _ = tx.send(job.run());
        ctx.request_repaint();
    });
    rx
}

/// Advances the pending build in this thread for about `budget_s` (whole calls of
/// [`UNITS_PER_CALL`]); returns the time spent [s]. The browser's driver, and the benches'.
pub fn advance_in_frame(wb: &mut Workbench, budget_s: f64) -> f64 {
    let t0 = Instant::now();
    while wb.is_building() && t0.elapsed().as_secs_f64() < budget_s {
        wb.advance_build(UNITS_PER_CALL);
    }
    t0.elapsed().as_secs_f64()
}

/// The focused run's static diagnostics being computed in slices (the browser's driver; natively
/// only the benches use it).
#[derive(Default)]
pub struct DiagnosticsSlices {
    build: Option<StaticDiagnosticsBuild>,
}

impl DiagnosticsSlices {
    /// Advances the diagnostics of `sim`'s current model for about `budget_s` (starting them if
    /// needed; a build for an older model is dropped). Returns whether they are complete — then
    /// stored in `sim` ([`Simulation::set_static_diagnostics`]).
    pub fn drive(&mut self, sim: &mut Simulation, budget_s: f64) -> bool {
        // Starting counts against the budget: it copies the term (K and K⁻¹, 16 MB at N = 1000).
        let t0 = Instant::now();
        let generation = sim.generation();
        if self
            .build
            .as_ref()
            .is_none_or(|b| b.generation() != generation)
        {
            self.build = sim.static_diagnostics_build();
        }
        let Some(build) = self.build.as_mut() else {
            return true; // cached
        };
        while !build.is_done() && t0.elapsed().as_secs_f64() < budget_s {
            build.advance(UNITS_PER_CALL);
        }
        if !build.is_done() {
            return false;
        }
        if let Some(b) = self.build.take() {
            sim.set_static_diagnostics(generation, b.finish());
        }
        true
    }

    /// The fraction done of the diagnostics being computed, if any.
    pub fn fraction(&self) -> Option<f64> {
        self.build.as_ref().map(StaticDiagnosticsBuild::fraction)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_frame_budget_grows_only_where_frames_are_slow() {
        assert_eq!(frame_budget_s(1.0 / 60.0), BUILD_BUDGET_S);
        assert_eq!(frame_budget_s(0.0), BUILD_BUDGET_S);
        assert_eq!(frame_budget_s(f64::NAN), BUILD_BUDGET_S);
        assert!((frame_budget_s(0.1) - 0.025).abs() < 1e-15);
        assert_eq!(frame_budget_s(0.8), MAX_BUILD_BUDGET_S);
    }
}
