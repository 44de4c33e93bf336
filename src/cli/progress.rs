//! Progress of `rkhs-mrac sweep` on stderr: on a terminal an indicatif bar that ticks on a timer
//! (so a long point does not freeze it), fits the terminal width (the list of running points is
//! the one wide element, truncated to what is left) and shows points done, elapsed time, an
//! estimate of the time left (from the steps of the finished points, so points with many centres
//! — slower to set up and to step — make it optimistic) and the running points; a diverged point
//! keeps a line of its own above the bar. Otherwise (a CI log, a file) one plain line per
//! finished point: `[3/36] n_per_axis=4,kind=sine: finite, sse=0.01234 (0.21 s)`.

use super::output::note;
use super::sweep::short_number;
use crate::batch::{PointDone, SweepEvent};
use crate::sim::{Metrics, RunResult};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::sync::{Mutex, PoisonError};
use std::time::Duration;

/// How often the bar redraws by itself.
const TICK: Duration = Duration::from_millis(250);

/// The bar's layout; `{wide_msg}` (the running points) takes the rest of the line.
const TEMPLATE: &str =
    "{spinner} {prefix} [{bar:20}] {elapsed_precise} ETA {eta_precise} {wide_msg}";

/// The progress display of one sweep.
pub struct Progress {
    bar: Option<ProgressBar>,
    /// `(index, label)` of the points being run.
    running: Mutex<Vec<(usize, String)>>,
}

impl Progress {
    /// A bar when stderr is a terminal, plain lines otherwise.
    pub fn new() -> Self {
        let bar = std::io::stderr().is_terminal().then(|| {
            // A length of 1 until the first point reports the real one: 0 would draw a full bar.
            let bar = ProgressBar::with_draw_target(Some(1), ProgressDrawTarget::stderr());
            let style = ProgressStyle::with_template(TEMPLATE)
                .map(|s| s.progress_chars("=> "))
                .unwrap_or_else(|_| ProgressStyle::default_bar());
            bar.set_style(style);
            bar.enable_steady_tick(TICK);
            bar
        });
        Self {
            bar,
            running: Mutex::new(Vec::new()),
        }
    }

    /// Shows an event of the sweep (called from its worker threads).
    pub fn event(&self, event: &SweepEvent<'_>) {
        let mut running = self.running.lock().unwrap_or_else(PoisonError::into_inner);
        match event {
            SweepEvent::Started {
                point,
                points_total,
                steps_total,
            } => {
                running.push((point.index, point.label.clone()));
                running.sort_unstable();
                if let Some(bar) = &self.bar {
                    bar.set_length(*steps_total);
                    if bar.prefix().is_empty() {
                        bar.set_prefix(format!("0/{points_total}"));
                    }
                }
            }
            SweepEvent::Finished(done) => {
                running.retain(|(i, _)| *i != done.point.index);
                match &self.bar {
                    Some(bar) => {
                        if !done.result.metrics.is_finite() {
                            bar.println(plain_line(done));
                        }
                        bar.set_position(done.steps_done);
                        bar.set_prefix(format!("{}/{}", done.points_done, done.points_total));
                    }
                    None => note(&plain_line(done)),
                }
            }
        }
        if let Some(bar) = &self.bar {
            let labels: Vec<&str> = running.iter().map(|(_, l)| l.as_str()).collect();
            bar.set_message(labels.join(" | "));
        }
    }

    /// Removes the bar (call once after the sweep).
    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

/// `[3/36] label: finite, sse=0.01234 (0.21 s)` or `…: diverged at t = 1.234 s (0.05 s)`.
pub fn plain_line(done: &PointDone<'_>) -> String {
    let outcome = match &done.result.metrics {
        Metrics::Finite(m) => format!("finite, sse={}", short_number(m.steady_state_error)),
        Metrics::Diverged(m) => format!("diverged at t = {:.3} s", m.nonfinite_at_s),
    };
    let (wall, _) = timing(done.result);
    let wall = wall.map_or(String::new(), |w| format!(" ({w:.2} s)"));
    format!(
        "[{}/{}] {}: {outcome}{wall}",
        done.points_done, done.points_total, done.point.label
    )
}

/// `(wall_time_s, normalized_run_time)` of a result.
pub fn timing(result: &RunResult) -> (Option<f64>, Option<f64>) {
    match &result.metrics {
        Metrics::Finite(m) => (m.wall_time_s, m.normalized_run_time),
        Metrics::Diverged(m) => (m.wall_time_s, m.normalized_run_time),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bar_template_is_valid() {
        assert!(ProgressStyle::with_template(TEMPLATE).is_ok());
    }
}
