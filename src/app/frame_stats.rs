//! Frame-time statistics of the app: medians over the last frames of the CPU time per frame, the
//! part of it spent stepping the simulations, the interval between frames and the steps taken;
//! and the frames in which a kernel centre was dragged (each moves a centre: `K⁻¹` follows in
//! `O(N²)`, issue 11), timed by the app itself from the start to the end of its `ui` pass.

/// Frame-time statistics (medians over the last frames).
#[derive(Debug, Clone, Default)]
pub struct FrameStats {
    frame_ms: Vec<f32>,
    sim_ms: Vec<f32>,
    interval_ms: Vec<f32>,
    steps: Vec<f32>,
    /// The app's own time of each drag frame [ms] (the last [`FrameStats::WINDOW`]).
    drag_ms: Vec<f32>,
    /// Drag frames recorded in all.
    drag_frames: u64,
    /// Steps each run took in the last frame.
    pub last_steps: u64,
}

impl FrameStats {
    const WINDOW: usize = 120;

    /// Records one frame.
    pub fn push(&mut self, frame_ms: Option<f32>, sim_ms: f32, interval_ms: f32, steps: u64) {
        if let Some(f) = frame_ms {
            self.frame_ms.push(f);
        }
        self.sim_ms.push(sim_ms);
        self.interval_ms.push(interval_ms);
        self.steps.push(steps as f32);
        for v in [
            &mut self.frame_ms,
            &mut self.sim_ms,
            &mut self.interval_ms,
            &mut self.steps,
        ] {
            if v.len() > Self::WINDOW {
                v.remove(0);
            }
        }
        self.last_steps = steps;
    }

    /// Records a frame in which a centre was being dragged, `ms` of the app's own time.
    pub fn push_drag(&mut self, ms: f32) {
        self.drag_ms.push(ms);
        if self.drag_ms.len() > Self::WINDOW {
            self.drag_ms.remove(0);
        }
        self.drag_frames += 1;
    }

    /// Median and slowest time of the recent drag frames [ms], and how many frames were drags in
    /// all; `None` before the first drag.
    pub fn drag_ms(&self) -> Option<(f32, f32, u64)> {
        let median = Self::median(&self.drag_ms)?;
        let max = self.drag_ms.iter().copied().reduce(f32::max)?;
        Some((median, max, self.drag_frames))
    }

    fn median(v: &[f32]) -> Option<f32> {
        let mut s = v.to_vec();
        s.sort_by(f32::total_cmp);
        s.get(s.len() / 2).copied()
    }

    /// Median CPU time of a whole frame [ms] (eframe's measurement).
    pub fn frame_ms(&self) -> Option<f32> {
        Self::median(&self.frame_ms)
    }

    /// Slowest CPU time of a frame in the window [ms]: a centre drag or a change that rebuilds a
    /// model shows here, not in the median.
    pub fn max_frame_ms(&self) -> Option<f32> {
        self.frame_ms.iter().copied().reduce(f32::max)
    }

    /// Median time spent stepping the simulations per frame [ms].
    pub fn sim_ms(&self) -> Option<f32> {
        Self::median(&self.sim_ms)
    }

    /// Median wall time between frames [ms] (1000 / fps).
    pub fn interval_ms(&self) -> Option<f32> {
        Self::median(&self.interval_ms)
    }

    /// Median fixed steps per run per frame.
    pub fn steps(&self) -> Option<f32> {
        Self::median(&self.steps)
    }

    /// One line for logs and the `--frame-report` output.
    pub fn summary(&self, runs: usize, speed: f64) -> String {
        let f = |x: Option<f32>| x.map_or("–".to_owned(), |v| format!("{v:.2}"));
        let drags = self.drag_ms().map_or(String::new(), |(median, max, n)| {
            format!("; drag frames: median {median:.2} ms, max {max:.2} ms (n {n})")
        });
        format!(
            "median frame CPU {} ms (slowest {} ms), frame interval {} ms, simulation {} ms/frame, {} steps/run/frame, {runs} runs at {speed}× real time{drags}",
            f(self.frame_ms()),
            f(self.max_frame_ms()),
            f(self.interval_ms()),
            f(self.sim_ms()),
            f(self.steps()),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn drag_frames_show_in_the_summary_once_there_are_any() {
        let mut s = FrameStats::default();
        s.push(Some(2.0), 1.0, 16.0, 10);
        assert!(!s.summary(3, 1.0).contains("drag frames"));
        for ms in [12.0, 30.0, 14.0] {
            s.push_drag(ms);
        }
        assert_eq!(s.drag_ms(), Some((14.0, 30.0, 3)));
        let line = s.summary(3, 1.0);
        assert!(
            line.ends_with("; drag frames: median 14.00 ms, max 30.00 ms (n 3)"),
            "{line}"
        );
    }
}
