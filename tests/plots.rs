//! What the time plots draw (issue 8, item 7), through the egui-free `ui::plot_data`: decimation
//! keeps extremes, a diverged run's blow-up does not set the y-range, and axis labels stay short.

#![cfg(feature = "app")]

mod common;

use rkhs_mrac::sim::{Simulation, Status};
use rkhs_mrac::ui::plot_data::{
    self, MAX_TICK_CHARS, Point, RUNAWAY_FACTOR, drawn, min_max_decimate, y_extent,
};

/// A slow sine sampled `n` times over 40 s.
fn sine(n: usize) -> Vec<Point> {
    (0..n)
        .map(|i| {
            let t = 40.0 * i as f64 / n as f64;
            [t, 0.1 + 0.05 * (0.7 * t).sin()]
        })
        .collect()
}

#[test]
fn a_single_sample_spike_survives_decimation_at_every_width() {
    for n in [701, 4096, 100_000] {
        for columns in [1, 7, 64, 350] {
            for (index, y) in [(n / 3, 5.0), (n - 2, -3.0), (1, 9.0)] {
                let mut points = sine(n);
                points[index][1] = y;
                let out = min_max_decimate(&points, columns);
                assert!(
                    out.len() <= 2 * columns + 2,
                    "{n} → {columns}: {}",
                    out.len()
                );
                assert!(
                    out.contains(&points[index]),
                    "spike at {index} of {n} lost at {columns} columns"
                );
                assert_eq!(out.first(), points.first(), "first kept");
                assert_eq!(out.last(), points.last(), "last kept");
                assert!(out.windows(2).all(|w| w[0][0] < w[1][0]), "time order");
                // Every-k-th thinning, what the plots did before, loses the spike.
                let k = n.div_ceil(2 * columns);
                if index % k != 0 && k > 1 {
                    assert!(!points.iter().step_by(k).any(|p| p[1] == y));
                }
            }
        }
    }
}

#[test]
fn decimation_drops_non_finite_points() {
    let mut points = sine(5000);
    points[10][1] = f64::NAN;
    points[20][1] = f64::INFINITY;
    let out = min_max_decimate(&points, 100);
    assert!(out.iter().all(|p| p[1].is_finite()));
    assert_eq!(min_max_decimate(&points[..4], 100).len(), 4);
}

/// `‖e_ω‖` over the run of `scenario` until it stops or diverges, with its status.
fn rate_error(mut scenario: rkhs_mrac::sim::Scenario, horizon_s: f64) -> (Vec<Point>, bool) {
    scenario.horizon_s = horizon_s;
    let mut sim = Simulation::new(scenario).expect("valid").with_history(4096);
    while matches!(sim.status(), Status::Running) {
        sim.step();
    }
    let diverged = matches!(sim.status(), Status::Diverged { .. });
    let points = sim
        .samples()
        .iter()
        .map(|s| [s.t_s, s.e_rot_norm])
        .collect();
    (points, diverged)
}

#[test]
fn a_diverged_run_does_not_set_the_y_range() {
    // SPEC §18: with d_rot = 0 the square/MRAC run leaves RK4's stability region within 0.06 s;
    // the same run with the shipped d_rot flies on. Plotted together, as the app does.
    let base = common::scenario("square__mrac.json");
    let (healthy, healthy_diverged) = rate_error(base.clone(), 0.2);
    assert!(!healthy_diverged);
    let mut stiff = base;
    stiff.inner_loop.dead_zone = 0.0;
    let (blown, diverged) = rate_error(stiff, 0.2);
    assert!(diverged, "the stiff run diverges");
    let raw = blown.iter().map(|p| p[1].abs()).fold(0.0_f64, |m, y| {
        if y.is_finite() {
            m.max(y)
        } else {
            f64::INFINITY
        }
    });
    let (_, healthy_max) = y_extent(&healthy).expect("finite");
    assert!(
        raw > 1e3 * healthy_max,
        "the blow-up: {raw} vs {healthy_max}"
    );

    let shown = drawn(&blown, true, Some(healthy_max), 350);
    let (lo, hi) = y_extent(&shown).expect("the healthy start is drawn");
    assert!(
        lo >= 0.0 && hi <= RUNAWAY_FACTOR * healthy_max,
        "{lo}..{hi}"
    );
    assert!(shown.len() >= 2, "the run is drawn up to its blow-up");
    // A run that did not diverge is drawn whole, spikes included.
    assert_eq!(drawn(&healthy, false, None, 10_000), healthy);
}

#[test]
fn a_diverged_run_alone_is_bounded_by_its_own_healthy_part() {
    // The torus after γ_N is raised to 1e6 live: ~0.1 for most of the run, then 1e24 at the end.
    let mut points = sine(4000);
    for (i, p) in points.iter_mut().enumerate().skip(3900) {
        p[1] = 10f64.powi((i - 3899) as i32 / 4);
    }
    points.push([40.0, f64::INFINITY]);
    let (_, hi) = y_extent(&drawn(&points, true, None, 350)).expect("drawn");
    assert!(hi <= 1.5, "bounded to the healthy samples: {hi}");
    let (_, raw) = y_extent(&points).expect("finite");
    assert!(raw >= 1e24);
}

#[test]
fn axis_labels_have_a_bounded_width() {
    for &(lo, hi) in &[
        (0.0, 2e24),
        (-1e-9, 1e-9),
        (0.0, 0.05),
        (1e3, 1e5),
        (-7.5, 3.0),
    ] {
        let step: f64 = (hi - lo) / 5.0;
        for k in 0..=5 {
            let v = lo + step * f64::from(k);
            let text = plot_data::tick_label(v, step);
            assert!(text.len() <= MAX_TICK_CHARS, "{v} (step {step}): {text}");
            assert_ne!(text, "-0");
            if v != 0.0 && v.abs() > step * 1e-3 {
                let back: f64 = text.parse().expect("a number");
                assert!((back - v).abs() <= step / 2.0, "{v} read back as {back}");
            }
        }
    }
    assert_eq!(plot_data::tick_label(2e24, 5e23), "2.0e24");
}

#[test]
fn the_history_envelope_keeps_every_steps_extremes() {
    // Every step recorded (stride 1) against a history thinned to 64 samples (stride 32 and
    // more): each thinned sample's envelope is exactly the range of the steps it stands for.
    let mut scenario = common::scenario("square__mrac.json");
    scenario.horizon_s = 2.5;
    let full_run = || Simulation::new(scenario.clone()).expect("valid");
    let mut full = full_run().with_history(10_000);
    let mut thin = full_run().with_history(64);
    while matches!(full.status(), Status::Running) {
        full.step();
        thin.step();
    }
    let all = full.samples();
    assert_eq!(full.history().expect("kept").stride(), 1);
    let history = thin.history().expect("kept");
    assert!(history.stride() >= 32, "stride {}", history.stride());
    assert_eq!(history.envelopes().len(), history.samples().len());
    let mut previous: Option<u64> = None;
    for (s, e) in history.samples().iter().zip(history.envelopes()) {
        let covered: Vec<_> = all
            .iter()
            .filter(|a| a.step <= s.step && previous.is_none_or(|p| a.step > p))
            .collect();
        let range = |f: fn(&rkhs_mrac::sim::sample::Sample) -> f64| {
            covered
                .iter()
                .map(|a| f(a))
                .fold([f64::INFINITY, f64::NEG_INFINITY], |r, y| {
                    [r[0].min(y), r[1].max(y)]
                })
        };
        assert_eq!(e.e_norm, range(|a| a.e_norm), "step {}", s.step);
        assert_eq!(e.e_rot_norm, range(|a| a.e_rot_norm), "step {}", s.step);
        previous = Some(s.step);
    }
    // The thinned samples alone miss the largest ‖e_ω‖ (the square wave's jumps); the envelope
    // has it.
    let peak = all.iter().map(|a| a.e_rot_norm).fold(0.0, f64::max);
    let thinned_peak = history
        .samples()
        .iter()
        .map(|a| a.e_rot_norm)
        .fold(0.0, f64::max);
    let envelope_peak = history
        .envelopes()
        .iter()
        .map(|e| e.e_rot_norm[1])
        .fold(0.0, f64::max);
    assert!(thinned_peak < peak, "{thinned_peak} vs {peak}");
    assert_eq!(envelope_peak, peak);
}
