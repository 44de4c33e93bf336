//! Speed of the simulation core: normalized run time (wall time / simulated time) of the default
//! `sine__rkhs_cube` scenario, its growth with the number of centres, and each SPEC v2 extension
//! against the same scenario without it (the global kernels' dense path included).
//!
//! Run with `cargo bench --no-default-features --bench speed` (add `-- --quick`, or set
//! `RKHS_BENCH_QUICK=1`, for fewer repetitions — a full run in a few minutes on 2 cores; `-- --v2`
//! for the extension tables only, `-- --moves` for the centre-move table only). Prints medians over repeated runs; every
//! number in one table comes from the same process on the same machine, so ratios between rows are
//! meaningful.

use rkhs_mrac::sim::history::DEFAULT_CAPACITY;
use rkhs_mrac::sim::rkhs::RkhsTerm;
use rkhs_mrac::sim::rkhs::kernel::Kernel;
use rkhs_mrac::sim::rkhs::moved::Refresh;
use rkhs_mrac::sim::{ControllerKind, Scenario, Simulation};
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

/// `name` with a change.
fn with(name: &str, change: impl FnOnce(&mut Scenario)) -> Scenario {
    let mut s = load(name);
    change(&mut s);
    s
}

/// The §20.5 setting: sine with a torque arm, inner MRAC gains 0, `d_rot = 0.01`.
fn torque_disturbance(s: &mut Scenario) {
    s.disturbance.torque_arm_m = [0.01, 0.02, 0.03];
    s.inner_loop.gamma_x = 0.0;
    s.inner_loop.gamma_r = 0.0;
    s.inner_loop.gamma_theta = 0.0;
    s.inner_loop.dead_zone = 0.01;
}

/// Thrust at most 10.4 N, torque [0.2, 0.2, 0.05] N·m: bounds under which both runs stay finite
/// (hedging flies at ‖e‖ ≈ 0.05, without it the integrators wind up; `sweeps/v2_actuators.json`).
fn bounded(s: &mut Scenario, hedging: bool) {
    s.actuators.thrust_max_n = Some(10.4);
    s.actuators.torque_max_nm = [Some(0.2), Some(0.2), Some(0.05)];
    s.actuators.hedging = hedging;
}

/// One row per extension: its scenario, the same without it, and the ratio of their
/// normalized run times.
fn extension_rows(reps: usize) {
    println!();
    println!("SPEC v2 extensions, 40 s, against the same scenario without the extension");
    println!(
        "{:<52} {:>12} {:>12} {:>7} {:>10}",
        "extension (scenario)", "normalized", "without", "ratio", "N final"
    );
    let d005 = |s: &mut Scenario| s.outer_loop.dead_zone = 0.05;
    let mut rows: Vec<(String, Scenario, Scenario)> = Vec::new();
    for kernel in &Kernel::ALL[1..] {
        rows.push((
            format!("kernel {} (sine, rkhs_cube, d = 0.05)", kernel.as_str()),
            with("sine__rkhs_cube.json", |s| {
                d005(s);
                s.rkhs.kernel = *kernel;
            }),
            with("sine__rkhs_cube.json", d005),
        ));
    }
    rows.push((
        "inner RKHS (sine + torque arm, mrac, d_rot = 0.01)".to_owned(),
        with("sine__mrac.json", |s| {
            torque_disturbance(s);
            s.inner_loop.rkhs.enabled = true;
        }),
        with("sine__mrac.json", torque_disturbance),
    ));
    for hedging in [true, false] {
        rows.push((
            format!("bounds 10.4 N / [0.2, 0.2, 0.05], hedging {hedging}"),
            with("sine__mrac.json", |s| bounded(s, hedging)),
            load("sine__mrac.json"),
        ));
    }
    rows.push((
        "growth from the cube (sine, rkhs_cube, d = 0.2)".to_owned(),
        with("sine__rkhs_cube.json", |s| s.rkhs.growth.enabled = true),
        load("sine__rkhs_cube.json"),
    ));
    rows.push((
        "growth from one centre (v2_growth__sine, d = 0.05)".to_owned(),
        load("v2_growth__sine.json"),
        with("v2_growth__sine.json", |s| s.rkhs.growth.enabled = false),
    ));
    for (what, on, off) in rows {
        let (wall_on, _, status) = time_run(&on, reps, false);
        let (wall_off, _, _) = time_run(&off, reps, false);
        let mut sim = Simulation::new(on.clone()).expect("valid");
        sim.run_to_end();
        println!(
            "{:<52} {:>12.3e} {:>12.3e} {:>7.2} {:>10}{}",
            what,
            wall_on / on.horizon_s,
            wall_off / off.horizon_s,
            wall_on / wall_off,
            sim.n_centers(),
            if status == "finished" {
                String::new()
            } else {
                format!("  ({status})")
            }
        );
    }
}

/// The global kernels' dense path (every centre active, no grid) against Wendland ψ₃,₁ on cubes
/// of growing size at ℓ = 2 × spacing, with a narrow dead zone (d = 0.05).
fn dense_path_rows(reps: usize) {
    println!();
    println!("dense path: cube n³ at extent 0.8, ℓ = 2 × spacing, sine, d = 0.05, 10 s");
    println!(
        "{:>5} {:<22} {:>9} {:>12} {:>12}",
        "N", "kernel", "n_active", "normalized", "norm. / N"
    );
    for n in [3u32, 5, 7] {
        for kernel in [
            Kernel::Wendland31,
            Kernel::Gaussian,
            Kernel::InverseMultiquadric,
        ] {
            let s = with("sine__rkhs_cube.json", |s| {
                s.controller.kind = ControllerKind::RkhsCube;
                s.rkhs.cube.n_per_axis = n;
                s.rkhs.cube.spacing = 0.8 / f64::from(n - 1);
                s.rkhs.length_scale = 2.0 * s.rkhs.cube.spacing;
                s.rkhs.kernel = kernel;
                s.outer_loop.dead_zone = 0.05;
                s.horizon_s = 10.0;
            });
            let big_n = f64::from(n).powi(3);
            if let Err(e) = Simulation::new(s.clone()) {
                println!("{big_n:>5} {:<22} refused: {e}", kernel.as_str());
                continue;
            }
            let active = mean_active(&s);
            let (wall, _, status) = time_run(&s, reps, false);
            let norm = wall / s.horizon_s;
            println!(
                "{:>5} {:<22} {:>9.1} {:>12.3e} {:>12.3e}{}",
                big_n,
                kernel.as_str(),
                active,
                norm,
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

/// Cube `n³` at extent 0.8, ℓ = 2 × spacing: the kernel term of the cube tables.
fn cube_term(n: usize) -> RkhsTerm {
    let s = 0.8 / (n as f64 - 1.0);
    let o = (n as f64 - 1.0) / 2.0;
    let centers = (0..n * n * n)
        .map(|i| {
            let (x, y, z) = (i / (n * n), (i / n) % n, i % n);
            nalgebra::Vector3::new(x as f64 - o, y as f64 - o, z as f64 - o) * s
        })
        .collect();
    RkhsTerm::new(centers, 2.0 * s, Kernel::Wendland31).expect("valid cube")
}

/// A centre move (SPEC §7.4, `rkhs::moved`): median time of the checked `O(N²)` update of `K⁻¹`
/// against a fresh Cholesky inverse of the moved set, and after the moves how far the updated
/// inverse is from a fresh one.
fn move_rows(reps: usize) {
    println!();
    println!(
        "centre move, cube n³ at extent 0.8, ℓ = 2 × spacing: K, K⁻¹ and grid for the moved set"
    );
    println!(
        "{:>5} {:>7} {:>12} {:>12} {:>8} {:>9} {:>14}",
        "N", "moves", "update [ms]", "fresh [ms]", "ratio", "refactor.", "max |ΔK⁻¹|"
    );
    for n in [5usize, 7, 10] {
        let mut term = cube_term(n);
        let big_n = term.len();
        let spacing = 0.8 / (n as f64 - 1.0);
        let mut seed = 7u64;
        let mut rnd = move || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let moves = if n >= 10 { 4 * reps } else { 10 * reps };
        let (mut updates, mut refactorised) = (Vec::new(), 0);
        for _ in 0..moves {
            let index = (rnd() * big_n as f64) as usize % big_n;
            let jitter = nalgebra::Vector3::new(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5);
            let target = term.centers()[index] + jitter * (0.6 * spacing);
            let t0 = Instant::now();
            let how = term
                .relocate_center_updated(index, target)
                .expect("free spot");
            updates.push(t0.elapsed().as_secs_f64());
            refactorised += usize::from(how == Refresh::Refactorised);
        }
        let mut fresh_times = Vec::new();
        let mut fresh = term.clone();
        for _ in 0..reps.min(3) {
            let t0 = Instant::now();
            fresh
                .relocate_center_fresh(0, term.centers()[0])
                .expect("valid");
            fresh_times.push(t0.elapsed().as_secs_f64());
        }
        let error = term
            .gram()
            .inverse
            .iter()
            .zip(fresh.gram().inverse.iter())
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        let (update, fresh) = (median(&mut updates), median(&mut fresh_times));
        println!(
            "{:>5} {:>7} {:>12.3} {:>12.3} {:>8.1} {:>9} {:>14.2e}",
            big_n,
            moves,
            update * 1e3,
            fresh * 1e3,
            fresh / update,
            refactorised,
            error
        );
    }
}

/// What a drag frame adds to a frame: `Simulation::relocate_center` of a flying run (K⁻¹, the
/// scenario's custom centres, the first stage of the next step), median over moves.
fn drag_rows(reps: usize) {
    println!();
    println!("drag: Simulation::relocate_center on a run at t = 1 s (cube n³, ℓ tied, d = 0.02)");
    println!("{:>5} {:>7} {:>14}", "N", "moves", "per move [ms]");
    for n in [7u32, 10] {
        let mut s = load("sine__rkhs_cube.json");
        s.rkhs.cube.n_per_axis = n;
        s.rkhs.cube.spacing = 0.8 / f64::from(n - 1);
        s.rkhs.length_scale = 2.0 * s.rkhs.cube.spacing;
        s.outer_loop.dead_zone = 0.02;
        let mut sim = Simulation::new(s).expect("valid");
        sim.advance_to(1.0);
        let mut times = Vec::new();
        let moves = 4 * reps;
        for m in 0..moves {
            let index = (m * 37) % sim.n_centers();
            let target = sim.centers()[index] + nalgebra::Vector3::new(0.01, -0.005, 0.003);
            let t0 = Instant::now();
            sim.relocate_center(index, target).expect("free spot");
            times.push(t0.elapsed().as_secs_f64());
        }
        println!(
            "{:>5} {:>7} {:>14.3}",
            sim.n_centers(),
            moves,
            median(&mut times) * 1e3
        );
    }
}

fn main() {
    let quick = std::env::args().any(|a| a == "--quick")
        || std::env::var_os("RKHS_BENCH_QUICK").is_some_and(|v| !v.is_empty() && v != "0");
    let only_v2 = std::env::args().any(|a| a == "--v2");
    let only_moves = std::env::args().any(|a| a == "--moves");
    let reps = if quick { 3 } else { 7 };
    println!("rkhs-mrac core speed — medians of {reps} runs, one core, release build");
    if only_v2 {
        extension_rows(reps);
        dense_path_rows(reps);
        return;
    }
    if only_moves {
        move_rows(reps);
        drag_rows(reps);
        return;
    }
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
    move_rows(reps);
    drag_rows(reps);
    extension_rows(reps);
    dense_path_rows(reps);
}
