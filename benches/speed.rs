//! Speed of the simulation core: normalized run time (wall time / simulated time) of the default
//! `sine__rkhs_cube` scenario and its growth with the number of centres.
//!
//! Run with `cargo bench --no-default-features --bench speed` (add `-- --quick` for fewer
//! repetitions). Prints medians over repeated runs; every number in one table comes from the same
//! process on the same machine, so ratios between rows are meaningful.

use rkhs_mrac::sim::history::DEFAULT_CAPACITY;
use rkhs_mrac::sim::{Scenario, Simulation};
use std::time::Instant;

/// Median wall time [s] of integrating `scenario` (set-up excluded), the median set-up time [s]
/// and the status string; `history` records the app's plotting history as well (the CLI and the
/// sweeps record none).
fn time_run(scenario: &Scenario, repetitions: usize, history: bool) -> (f64, f64, String) {
    let mut walls = Vec::with_capacity(repetitions);
    let mut setup = Vec::with_capacity(repetitions);
    let mut status = String::new();
    for _ in 0..repetitions {
        let t0 = Instant::now();
        let mut sim = Simulation::new(scenario.clone()).expect("valid scenario");
        if history {
            sim = sim.with_history(DEFAULT_CAPACITY);
        }
        let t1 = Instant::now();
        sim.run_to_end();
        walls.push(t1.elapsed().as_secs_f64());
        setup.push((t1 - t0).as_secs_f64());
        status = sim.status().to_string();
    }
    (median(&mut walls), median(&mut setup), status)
}

fn median(xs: &mut [f64]) -> f64 {
    xs.sort_by(f64::total_cmp);
    let n = xs.len();
    if n % 2 == 1 {
        xs[n / 2]
    } else {
        0.5 * (xs[n / 2 - 1] + xs[n / 2])
    }
}

fn load(name: &str) -> Scenario {
    let path = format!("{}/scenarios/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).expect("scenario file");
    Scenario::from_json(&text).expect("valid scenario")
}

/// Average number of centres within one length scale of the flown velocities.
fn mean_active(scenario: &Scenario) -> f64 {
    let mut s = scenario.clone();
    s.horizon_s = 2.0 * std::f64::consts::PI;
    s.horizon_s = (s.horizon_s / s.dt_s).round() * s.dt_s;
    let mut sim = Simulation::new(s).expect("valid");
    let mut total = 0usize;
    let mut count = 0usize;
    while sim.status().is_running() {
        sim.advance(50);
        if sim.n_centers() > 0 {
            total += sim.n_active_centers();
            count += 1;
        }
    }
    total as f64 / count.max(1) as f64
}

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    let reps = if quick { 3 } else { 7 };
    println!("rkhs-mrac core speed — medians of {reps} runs, one core, release build");
    println!();
    println!(
        "{:<34} {:>10} {:>12} {:>12}",
        "scenario (40 s, dt = 1 ms)", "wall [s]", "normalized", "status"
    );
    for name in [
        "sine__baseline.json",
        "sine__mrac.json",
        "sine__rkhs_cube.json",
        "sine__rkhs_torus.json",
        "square__rkhs_cube.json",
    ] {
        let s = load(name);
        let (wall, _, status) = time_run(&s, reps, false);
        println!(
            "{:<34} {:>10.4} {:>12.3e} {:>12}",
            name,
            wall,
            wall / s.horizon_s,
            status
        );
    }
    let s = load("sine__rkhs_cube.json");
    let (wall, _, status) = time_run(&s, reps, true);
    println!(
        "{:<34} {:>10.4} {:>12.3e} {:>12}",
        "sine__rkhs_cube.json + history",
        wall,
        wall / s.horizon_s,
        status
    );

    for dead_zone in [0.2, 0.02] {
        for tied in [false, true] {
            println!();
            println!(
                "cube n³ at a fixed extent 0.8 (spacing 0.8/(n−1)), sine, d = {dead_zone}, ℓ = {}",
                if tied { "2 × spacing" } else { "0.8" }
            );
            println!(
                "{:>5} {:>6} {:>9} {:>9} {:>10} {:>12} {:>10} {:>12}",
                "N", "ℓ", "n_active", "horizon", "wall [s]", "normalized", "setup [s]", "norm. / N"
            );
            for n in [3u32, 5, 7, 10] {
                let mut s = load("sine__rkhs_cube.json");
                s.rkhs.cube.n_per_axis = n;
                s.rkhs.cube.spacing = 0.8 / f64::from(n - 1);
                s.rkhs.length_scale = if tied { 2.0 * s.rkhs.cube.spacing } else { 0.8 };
                s.outer_loop.dead_zone = dead_zone;
                s.horizon_s = if n >= 10 { 10.0 } else { 40.0 };
                let active = mean_active(&s);
                let repetitions = if n >= 10 { reps.min(3) } else { reps };
                let (wall, setup, status) = time_run(&s, repetitions, false);
                let norm = wall / s.horizon_s;
                let big_n = f64::from(n).powi(3);
                println!(
                    "{:>5} {:>6.3} {:>9.1} {:>8.0}s {:>10.4} {:>12.3e} {:>10.4} {:>12.3e}{}",
                    big_n,
                    s.rkhs.length_scale,
                    active,
                    s.horizon_s,
                    wall,
                    norm,
                    setup,
                    norm / big_n,
                    if status == "finished" {
                        String::new()
                    } else {
                        format!("  ({status})")
                    }
                );
            }
        }
    }
}
