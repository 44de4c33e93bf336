//! Runs being built off the frame: a command that builds runs (restart, preset, scenario file,
//! share link, an edit that rebuilds a model, another run to compare, the loop's restart) turns
//! into a [`PendingBuild`] of the core's [`PreparedBuild`]s, one per run, which a driver advances:
//! the native app runs them to the end on a worker thread ([`Workbench::take_build_job`], then
//! [`Workbench::deliver_build`]), the browser a time budget's worth of work per frame
//! ([`Workbench::advance_build`]), the tests to the end at once ([`Workbench::finish_build`]).
//! One path, three drivers; the result is the same as building in the command's frame.
//!
//! The policy, where the issue is silent:
//! * **Small builds stay synchronous.** A command whose builds together cost at most
//!   [`SYNC_MAX_WORK`] units (the core's units, about one multiply-add each — chosen by work, not
//!   by platform) completes in the frame that issued it, as before.
//! * **The old runs stay on screen, and keep flying**, until the build completes: they are valid
//!   runs of the settings before the command, and stopping them would look like a freeze. A live
//!   change is then applied at the state they have reached; a restart starts from `t = 0` anyway.
//! * **A newer command supersedes a pending build.** A scenario edit on top of a pending edit
//!   replaces it (the edited scenario already holds both); any other combination rebuilds every
//!   run from the settings as they then stand (a restart: the runs on screen describe neither
//!   command). A worker still busy with the superseded build is ignored when it delivers.
//! * **A refused build changes nothing**: the notice names the run and the field, and the
//!   settings return to those of the runs on screen.
//! * **Centres cannot be dragged while a build is pending** (the runs they belong to are about to
//!   be replaced): the move is refused with a notice.

use super::Workbench;
use super::notice::Notice;
use super::run::{Run, RunId, RunSpec};
use crate::sim::history::DEFAULT_CAPACITY;
use crate::sim::scenario::{Scenario, ScenarioError};
use crate::sim::{Applied, Prepared, PreparedBuild, Simulation};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

/// Largest total work (the core's units, [`PreparedBuild::total_work`]) a command builds in its
/// own frame: 4·10⁶ units, one cube of ≈ 150 centres (≈ 2 ms natively at the ≈ 2·10³ units/µs
/// `benches/frames.rs` measures, a few ms in the browser: well inside a 60 Hz frame). Every
/// shipped preset builds below it.
pub const SYNC_MAX_WORK: u64 = 4_000_000;

/// Units a worker does between two progress reports (≈ 1 ms natively).
const JOB_CHUNK: u64 = 1_000_000;

/// What a pending build will do once complete (the UI names it, `ui/labels.rs`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BuildKind {
    /// Every run restarted (Reset).
    Restart,
    /// A preset's runs.
    Preset,
    /// A scenario file's runs.
    Scenario,
    /// A shared link's runs.
    Link,
    /// An edited scenario (applied live where the layout allows).
    Change,
    /// Another run to compare.
    AddRun,
    /// The loop restarting the runs at the horizon.
    Loop,
}

/// Where a pending build stands, for a progress indicator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BuildProgress {
    /// What it builds.
    pub kind: BuildKind,
    /// Fraction of the work done, in `[0, 1]`, never decreasing for one build.
    pub fraction: f64,
    /// Kernel centres of the largest run being built.
    pub centers: usize,
}

/// What a complete build does to the runs.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Plan {
    /// Replaces every run with the built ones; the notice, if any, says so.
    Replace(Option<String>),
    /// Applies the built models to the runs of the same id (live, or restarting them).
    Change,
    /// Adds the built run at the others' time.
    Add,
}

/// The settings of the runs on screen, restored if the build is refused.
#[derive(Debug, Clone)]
pub(super) struct Before {
    scenario: Scenario,
    compare: Vec<RunSpec>,
    focus: RunId,
}

#[derive(Debug, Clone)]
enum Slot {
    Building(Box<PreparedBuild>),
    Ready(Box<Prepared>),
    /// On a worker thread ([`BuildJob`]).
    Away,
}

/// Runs being built (see the module doc). A clone shares the progress of work already on a
/// worker; whichever clone that worker's result is delivered to completes.
#[derive(Debug, Clone)]
pub struct PendingBuild {
    id: u64,
    kind: BuildKind,
    plan: Plan,
    /// What a refusal's notice starts with ("scenario refused: ", …).
    refused: &'static str,
    specs: Vec<RunSpec>,
    slots: Vec<Slot>,
    before: Before,
    total: u64,
    centers: usize,
    /// Work done by the driver in this frame's thread, and by a worker.
    done_here: u64,
    away: Arc<AtomicU64>,
}

/// The staged builds of a pending build, moved to a worker: [`BuildJob::run`] there, then
/// [`Workbench::deliver_build`].
#[derive(Debug)]
pub struct BuildJob {
    id: u64,
    parts: Vec<(usize, PreparedBuild)>,
    progress: Arc<AtomicU64>,
}

/// What a [`BuildJob`] built.
#[derive(Debug)]
pub struct BuildDone {
    id: u64,
    results: Vec<(usize, Result<Prepared, ScenarioError>)>,
}

impl BuildJob {
    /// Runs every build to the end (or its refusal), reporting progress on the way. Stops early,
    /// delivering nothing, once its pending build is gone (superseded: only this job still holds
    /// the progress counter).
    pub fn run(self) -> BuildDone {
        let progress = self.progress;
        let mut results = Vec::with_capacity(self.parts.len());
        for (i, mut b) in self.parts {
            let r = loop {
                if b.is_done() {
                    break b.finish();
                }
                if Arc::strong_count(&progress) == 1 {
                    return BuildDone {
                        id: self.id,
                        results: Vec::new(),
                    };
                }
                match b.advance(JOB_CHUNK) {
                    Ok(spent) => progress.fetch_add(spent, Ordering::Relaxed),
                    Err(e) => break Err(e),
                };
            };
            results.push((i, r));
        }
        BuildDone {
            id: self.id,
            results,
        }
    }
}

fn next_id() -> u64 {
    static NEXT: AtomicU64 = AtomicU64::new(1);
    NEXT.fetch_add(1, Ordering::Relaxed)
}

impl PendingBuild {
    fn progress(&self) -> BuildProgress {
        let done = self.done_here + self.away.load(Ordering::Relaxed);
        let fraction = if self.total == 0 {
            1.0
        } else {
            (done as f64 / self.total as f64).min(1.0)
        };
        BuildProgress {
            kind: self.kind,
            fraction,
            centers: self.centers,
        }
    }

    fn is_complete(&self) -> bool {
        self.slots.iter().all(|s| matches!(s, Slot::Ready(_)))
    }

    /// Advances the staged builds here by about `budget` units; `Err((run, why))` on a refusal.
    fn advance(&mut self, budget: u64) -> Result<(), (usize, ScenarioError)> {
        let mut spent = 0;
        for (i, slot) in self.slots.iter_mut().enumerate() {
            if let Slot::Building(b) = slot {
                while spent < budget && !b.is_done() {
                    spent += b.advance(budget - spent).map_err(|e| (i, e))?;
                }
                if b.is_done() {
                    let Slot::Building(b) = std::mem::replace(slot, Slot::Away) else {
                        unreachable!("matched above")
                    };
                    *slot = Slot::Ready(Box::new(b.finish().map_err(|e| (i, e))?));
                }
            }
            if spent >= budget {
                break;
            }
        }
        self.done_here += spent;
        Ok(())
    }
}

impl Workbench {
    /// The pending build's progress, if runs are being built.
    pub fn build_progress(&self) -> Option<BuildProgress> {
        self.pending.as_ref().map(PendingBuild::progress)
    }

    /// Advances the pending build by about `budget` work units in this thread (the browser's
    /// driver: a frame's time budget turned into units); completes it when done.
    pub fn advance_build(&mut self, budget: u64) {
        let Some(mut p) = self.pending.take() else {
            return;
        };
        match p.advance(budget) {
            Ok(()) if p.is_complete() => self.complete(p),
            Ok(()) => self.pending = Some(p),
            Err((i, e)) => self.refuse(p, i, &e),
        }
    }

    /// Runs the pending build to the end here (the synchronous driver).
    pub fn finish_build(&mut self) {
        while self.pending.is_some() {
            self.advance_build(u64::MAX);
        }
    }

    /// Moves the pending build's staged work to the caller (a worker thread); `None` if there is
    /// none left here. Its result comes back through [`Workbench::deliver_build`].
    pub fn take_build_job(&mut self) -> Option<BuildJob> {
        let p = self.pending.as_mut()?;
        let parts: Vec<_> = p
            .slots
            .iter_mut()
            .enumerate()
            .filter(|(_, s)| matches!(s, Slot::Building(_)))
            .map(|(i, s)| match std::mem::replace(s, Slot::Away) {
                Slot::Building(b) => (i, *b),
                _ => unreachable!("filtered"),
            })
            .collect();
        (!parts.is_empty()).then(|| BuildJob {
            id: p.id,
            parts,
            progress: Arc::clone(&p.away),
        })
    }

    /// Takes a worker's result; ignored if its build was superseded meanwhile.
    pub fn deliver_build(&mut self, done: BuildDone) {
        let Some(mut p) = self.pending.take() else {
            return;
        };
        if p.id != done.id {
            self.pending = Some(p);
            return;
        }
        for (i, r) in done.results {
            match r {
                Ok(prepared) => p.slots[i] = Slot::Ready(Box::new(prepared)),
                Err(e) => return self.refuse(p, i, &e),
            }
        }
        if p.is_complete() {
            self.complete(p);
        } else {
            self.pending = Some(p);
        }
    }

    /// Whether runs are being built (centre drags wait for them).
    pub fn is_building(&self) -> bool {
        self.pending.is_some()
    }

    /// Starts building `specs` on the edited scenario; a build small enough completes at once.
    /// Refusals found before any work (an invalid scenario) are returned, with nothing changed.
    pub(super) fn start_build(
        &mut self,
        kind: BuildKind,
        plan: Plan,
        refused: &'static str,
        specs: Vec<RunSpec>,
        before: Option<Before>,
    ) -> Result<(), String> {
        let (kind, plan, specs) = match (&self.pending, plan) {
            (None, plan) => (kind, plan, specs),
            (Some(p), Plan::Change) if p.plan == Plan::Change => (kind, Plan::Change, specs),
            (Some(_), plan) => {
                let notice = match plan {
                    Plan::Replace(n) => n,
                    _ => Some("runs restarted".to_owned()),
                };
                (kind, Plan::Replace(notice), self.settings.compare.clone())
            }
        };
        let before = match (&self.pending, before) {
            (Some(p), _) => p.before.clone(),
            (None, Some(before)) => before,
            (None, None) => self.before(),
        };
        let mut slots = Vec::with_capacity(specs.len());
        for spec in &specs {
            let b = self
                .scenario_for(spec)
                .and_then(PreparedBuild::new)
                .map_err(|e| format!("{}: {e}", spec.id()))?;
            slots.push(b);
        }
        let total = slots.iter().map(PreparedBuild::total_work).sum();
        let centers = slots
            .iter()
            .map(|b| b.scenario().n_centers())
            .max()
            .unwrap_or(0);
        let pending = PendingBuild {
            id: next_id(),
            kind,
            plan,
            refused,
            specs,
            slots: slots
                .into_iter()
                .map(|b| Slot::Building(Box::new(b)))
                .collect(),
            before,
            total,
            centers,
            done_here: 0,
            away: Arc::new(AtomicU64::new(0)),
        };
        self.pending = Some(pending);
        if total <= SYNC_MAX_WORK {
            self.finish_build();
        }
        Ok(())
    }

    /// The settings of the runs on screen, for a refused build to restore.
    pub(super) fn before(&self) -> Before {
        Before {
            scenario: self.settings.scenario.clone(),
            compare: self.settings.compare.clone(),
            focus: self.settings.focus.clone(),
        }
    }

    /// A refused build: the settings of the runs on screen come back, and the notice says why.
    fn refuse(&mut self, p: PendingBuild, slot: usize, e: &ScenarioError) {
        self.settings.scenario = p.before.scenario;
        self.settings.compare = p.before.compare;
        self.settings.focus = p.before.focus;
        self.warn(format!("{}{}: {e}", p.refused, p.specs[slot].id()));
    }

    fn complete(&mut self, p: PendingBuild) {
        let built = p
            .specs
            .into_iter()
            .zip(p.slots)
            .map(|(spec, slot)| match slot {
                Slot::Ready(prepared) => (spec, *prepared),
                _ => unreachable!("complete"),
            });
        match p.plan {
            Plan::Replace(notice) => {
                // A run removed from the comparison meanwhile stays out.
                let compare = &self.settings.compare;
                self.runs = built
                    .filter(|(spec, _)| compare.iter().any(|s| s.has_id(&spec.id())))
                    .map(|(spec, p)| fly(spec, p))
                    .collect();
                self.step_debt = 0.0;
                if let Some(text) = notice {
                    self.notice = Some(Notice::info(text));
                }
            }
            Plan::Change => {
                let mut restarted = Vec::new();
                for (spec, prepared) in built {
                    let id = spec.id();
                    if let Some(run) = self.runs.iter_mut().find(|r| r.has_id(&id))
                        && let Applied::Restarted(why) = run.sim.apply_or_restart(prepared)
                    {
                        restarted.push(format!("{id} ({why})"));
                    }
                }
                self.notice = (!restarted.is_empty())
                    .then(|| Notice::info(format!("restarted {}", restarted.join(", "))));
            }
            Plan::Add => {
                let steps = self.runs.first().map_or(0, |r| r.sim.step_index());
                let compare = &self.settings.compare;
                let wanted: Vec<_> = built
                    .filter(|(spec, _)| compare.iter().any(|s| s.has_id(&spec.id())))
                    .collect();
                for (spec, prepared) in wanted {
                    let mut run = fly(spec, prepared);
                    run.sim.advance(steps);
                    self.runs.push(run);
                }
            }
        }
    }
}

/// A run of `spec` from its built model, recording the history the plots draw.
pub(super) fn fly(spec: RunSpec, prepared: Prepared) -> Run {
    Run {
        sim: Simulation::from_prepared(prepared).with_history(DEFAULT_CAPACITY),
        spec,
    }
}
