//! What a time plot draws, as plain numbers (no egui: the tests call it directly).
//!
//! - [`min_max_decimate`]: at most two points per pixel column — the smallest and the largest
//!   sample of the column, in time order — so a one-sample spike or an overshoot is drawn at
//!   every zoom, where keeping every k-th sample can lose it (issue 8, item 7).
//! - [`runaway_start`]: where a diverged run's blow-up begins, so its last samples do not set the
//!   auto-scaled y-axis and flatten every other curve. The plot draws the run up to there and
//!   marks the time of divergence instead.
//! - [`tick_label`]: axis numbers in plain or scientific notation, never wider than
//!   [`MAX_TICK_CHARS`] characters.

/// A point `[t, y]` of a curve.
pub type Point = [f64; 2];

/// At most two points per column: the points are cut into `columns` runs of consecutive samples
/// (the samples of a history are uniform in time, so these are pixel columns of equal width) and
/// each run is replaced by its minimum and its maximum, in the order they occur. The first and the
/// last point are always kept, and non-finite points are dropped (they cannot be drawn). With
/// `2 · columns` points or fewer, the finite points are returned unchanged.
pub fn min_max_decimate(points: &[Point], columns: usize) -> Vec<Point> {
    let finite: Vec<Point> = points
        .iter()
        .copied()
        .filter(|p| p[0].is_finite() && p[1].is_finite())
        .collect();
    let columns = columns.max(1);
    if finite.len() <= 2 * columns {
        return finite;
    }
    let width = finite.len().div_ceil(columns);
    let mut out = Vec::with_capacity(2 * columns + 2);
    out.push(finite[0]);
    for chunk in finite.chunks(width) {
        let (mut lo, mut hi) = (0, 0);
        for (i, p) in chunk.iter().enumerate() {
            if p[1] < chunk[lo][1] {
                lo = i;
            }
            if p[1] > chunk[hi][1] {
                hi = i;
            }
        }
        let (a, b) = (lo.min(hi), lo.max(hi));
        out.push(chunk[a]);
        if b != a {
            out.push(chunk[b]);
        }
    }
    let last = finite[finite.len() - 1];
    if out.last() != Some(&last) {
        out.push(last);
    }
    out.dedup();
    out
}

/// How many times the healthy scale a diverged run may reach before its samples count as the
/// blow-up (a control engineer's "an order of magnitude past anything seen before").
pub const RUNAWAY_FACTOR: f64 = 10.0;

/// The scale of the healthy part of a diverged run's values: the 90th percentile of `|y|` over
/// its finite values (the blow-up is the short last part of a diverged run), or of every finite
/// value if there are fewer than ten.
pub fn healthy_scale(values: &[f64]) -> f64 {
    let mut finite: Vec<f64> = values
        .iter()
        .map(|v| v.abs())
        .filter(|v| v.is_finite())
        .collect();
    if finite.is_empty() {
        return 0.0;
    }
    finite.sort_by(f64::total_cmp);
    finite[(finite.len() * 9 / 10).min(finite.len() - 1)]
}

/// The index of the first value of a diverged run's blow-up: the first that is not finite or
/// exceeds [`RUNAWAY_FACTOR`] × `scale` in magnitude (`values.len()` if none does). `scale` is
/// the healthy scale of the plot: the largest `|y|` of the runs that did not diverge, or the
/// diverged run's own [`healthy_scale`] if every run diverged. A zero scale (a curve that is
/// exactly 0 until it blows up) allows magnitudes up to [`RUNAWAY_FACTOR`] × `f64::MIN_POSITIVE`
/// only, so the blow-up is still cut.
pub fn runaway_start(values: &[f64], scale: f64) -> usize {
    let limit = RUNAWAY_FACTOR * scale.abs().max(f64::MIN_POSITIVE);
    values
        .iter()
        .position(|v| !v.is_finite() || v.abs() > limit)
        .unwrap_or(values.len())
}

/// What a plot draws of a run's curve `points`: all of it, or — if the run `diverged` — the
/// points before its blow-up ([`runaway_start`] with `scale`, or the curve's own
/// [`healthy_scale`] if `None`); then [`min_max_decimate`] to `columns`.
pub fn drawn(points: &[Point], diverged: bool, scale: Option<f64>, columns: usize) -> Vec<Point> {
    let keep = if diverged {
        let ys: Vec<f64> = points.iter().map(|p| p[1]).collect();
        runaway_start(&ys, scale.unwrap_or_else(|| healthy_scale(&ys)))
    } else {
        points.len()
    };
    min_max_decimate(&points[..keep], columns)
}

/// The smallest and largest finite `y` of `points` (`None` if there is none): the y-range the
/// plot's auto-scale fits.
pub fn y_extent(points: &[Point]) -> Option<(f64, f64)> {
    points
        .iter()
        .map(|p| p[1])
        .filter(|y| y.is_finite())
        .fold(None, |acc, y| match acc {
            None => Some((y, y)),
            Some((lo, hi)) => Some((lo.min(y), hi.max(y))),
        })
}

/// Widest axis label, in characters.
pub const MAX_TICK_CHARS: usize = 8;

/// The label of an axis tick at `value`, with ticks `step` apart: plain notation with as many
/// decimals as the step needs for magnitudes in `[10⁻³, 10⁴)`, scientific (`1.5e6`, `-2e-5`)
/// beyond, never `-0`, at most [`MAX_TICK_CHARS`] characters.
pub fn tick_label(value: f64, step: f64) -> String {
    if !value.is_finite() {
        return String::new();
    }
    let step = step.abs();
    // A tick within a thousandth of a step of zero is zero (float noise of the grid).
    if value == 0.0 || (step > 0.0 && value.abs() < step * 1e-3) {
        return "0".to_owned();
    }
    let magnitude = value.abs().max(step);
    if (1e-3..1e4).contains(&magnitude) {
        let decimals = if step > 0.0 && step < 1.0 {
            (-step.log10()).ceil().clamp(0.0, 6.0) as usize
        } else {
            0
        };
        let text = format!("{value:.decimals$}");
        if text.len() <= MAX_TICK_CHARS {
            return text;
        }
    }
    scientific(value, step)
}

/// A value read off a plot under the pointer: four decimals in `[10⁻³, 10⁴)`, else four
/// mantissa decimals in scientific notation (never hundreds of digits, never `-0`).
pub fn value_label(value: f64) -> String {
    if value == 0.0 {
        "0".to_owned()
    } else if (1e-3..1e4).contains(&value.abs()) {
        format!("{value:.4}")
    } else {
        format!("{value:.4e}")
    }
}

/// `value` in scientific notation with as many mantissa digits as the step needs (at most 3).
fn scientific(value: f64, step: f64) -> String {
    let exponent = value.abs().log10().floor();
    let digits = if step > 0.0 {
        (exponent - step.log10().floor()).clamp(0.0, 3.0) as usize
    } else {
        2
    };
    let mut text = format!("{value:.digits$e}");
    // Shorten from the mantissa until it fits (the exponent carries the magnitude).
    let mut d = digits;
    while text.len() > MAX_TICK_CHARS && d > 0 {
        d -= 1;
        text = format!("{value:.d$e}");
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_are_short_and_never_negative_zero() {
        assert_eq!(tick_label(0.25, 0.05), "0.25");
        assert_eq!(tick_label(-1e-17, 0.1), "0");
        assert_eq!(tick_label(2e24, 5e23), "2.0e24");
        assert_eq!(tick_label(1500.0, 500.0), "1500");
        assert_eq!(tick_label(3e-5, 1e-5), "3e-5");
        for v in [1.999_999_999e24, -1.234_567e-9, 12_345.678, 0.000_123_4] {
            assert!(tick_label(v, v / 7.0).len() <= MAX_TICK_CHARS, "{v}");
        }
    }
}
