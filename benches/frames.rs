//! What a user feels at large N (issue 11, items 3 and 5), in one process on one machine:
//!
//! * **set-up**: building a run of the N = 343 and N = 1000 cubes (ℓ tied, d = 0.02) with
//!   `Simulation::new` (the synchronous build) against the same build in work slices
//!   (`PreparedBuild`, the browser driver's unit of work), with the longest slice and a bit-for-bit
//!   check of `K⁻¹`;
//! * **the browser driver**: the app's per-frame driver (`advance_in_frame`, a 10 ms budget)
//!   building the N = 1000 cube in this thread: frames taken and the longest frame's build time;
//! * **the diagnostics**: the static diagnostics at N = 343 and 1000 in one go (the native
//!   worker's job) and in the browser driver's slices (frames of 10 ms), the Gram spectrum by the
//!   sliced recipe against nalgebra's full `symmetric_eigen`;
//! * **the drag frame**: the real app driven by egui_kittest (no GPU: the 3D views tessellate,
//!   nothing is rasterised), the 10×10×10 cube loaded, a centre dragged over 30 frames; the
//!   app's own time per drag frame (its frame report's "drag frames"), median and max.
//!
//! Run with `cargo bench --bench frames` (`-- --quick` for fewer repetitions).

use egui_kittest::Harness;
use rkhs_mrac::app::building::{
    BUILD_BUDGET_S, DiagnosticsSlices, UNITS_PER_CALL, advance_in_frame,
};
use rkhs_mrac::app::{Persisted, RkhsMracApp};
use rkhs_mrac::egui;
use rkhs_mrac::sim::rkhs::spectrum::symmetric_spectrum;
use rkhs_mrac::sim::{ControllerKind, PreparedBuild, Scenario, Simulation};
use rkhs_mrac::workbench::{RunControl, RunSpec, ScenarioEdit, Settings, Workbench};
use std::time::Instant;

fn median(xs: &mut [f64]) -> f64 {
    xs.sort_by(f64::total_cmp);
    xs[xs.len() / 2]
}

fn cube(n: u32) -> Scenario {
    let path = format!(
        "{}/scenarios/sine__rkhs_cube.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(path).expect("scenario file");
    let mut s = Scenario::from_json(&text).expect("valid");
    s.rkhs.cube.n_per_axis = n;
    s.rkhs.cube.spacing = 0.8 / f64::from(n - 1);
    s.rkhs.length_scale = 2.0 * s.rkhs.cube.spacing;
    s.outer_loop.dead_zone = 0.02;
    s
}

fn inverse_bits(sim: &Simulation) -> Vec<u64> {
    let gram = sim.model().rkhs().expect("rkhs").gram();
    gram.inverse.iter().map(|x| x.to_bits()).collect()
}

fn setup_rows(reps: usize) {
    println!();
    println!(
        "set-up of one run (cube n³, ℓ tied): synchronous vs in slices of {UNITS_PER_CALL} units"
    );
    println!(
        "{:>5} {:>10} {:>10} {:>8} {:>14} {:>10} {:>9} {:>10} {:>10}",
        "N",
        "sync [s]",
        "sliced [s]",
        "slices",
        "longest [ms]",
        "(at)",
        "p99 [ms]",
        "units/µs",
        "K⁻¹ bits"
    );
    for n in [7u32, 10] {
        let s = cube(n);
        let (mut sync, mut sliced, mut longest) = (Vec::new(), Vec::new(), Vec::new());
        let (mut p99, mut worst_at) = (Vec::new(), 0.0);
        let mut slices = 0;
        let mut total = 0;
        let mut same = true;
        for _ in 0..reps {
            let t0 = Instant::now();
            let a = Simulation::new(s.clone()).expect("valid");
            sync.push(t0.elapsed().as_secs_f64());
            let t0 = Instant::now();
            let mut b = PreparedBuild::new(s.clone()).expect("valid");
            total = b.total_work();
            let mut times = Vec::new();
            while !b.is_done() {
                let at = b.fraction();
                let t = Instant::now();
                b.advance(UNITS_PER_CALL).expect("valid");
                times.push((t.elapsed().as_secs_f64(), at));
            }
            slices = times.len();
            let (worst, at) = times
                .iter()
                .copied()
                .fold((0.0, 0.0), |a, b| if b.0 > a.0 { b } else { a });
            let mut sorted: Vec<f64> = times.iter().map(|t| t.0).collect();
            sorted.sort_by(f64::total_cmp);
            p99.push(sorted[sorted.len() * 99 / 100]);
            worst_at = at;
            let b = Simulation::from_prepared(b.finish().expect("valid"));
            sliced.push(t0.elapsed().as_secs_f64());
            longest.push(worst);
            same &= inverse_bits(&a) == inverse_bits(&b);
        }
        let t = median(&mut sliced);
        println!(
            "{:>5} {:>10.3} {:>10.3} {:>8} {:>14.2} {:>9.1}% {:>9.3} {:>10.0} {:>10}",
            n.pow(3),
            median(&mut sync),
            t,
            slices,
            median(&mut longest) * 1e3,
            worst_at * 100.0,
            median(&mut p99) * 1e3,
            total as f64 / t / 1e6,
            if same { "equal" } else { "DIFFER" }
        );
    }
}

/// The browser's driver, run here: frames of `BUILD_BUDGET_S` until the N = 1000 cube is built.
fn browser_driver_rows() {
    println!();
    println!(
        "the per-frame driver (budget {:.0} ms) building the N = 1000 cube run in this thread",
        BUILD_BUDGET_S * 1e3
    );
    let mut wb = Workbench::new(Settings::default());
    wb.apply(RunControl::SetPlaying(false));
    wb.apply(ScenarioEdit::Cube {
        n_per_axis: 10,
        spacing: 0.8 / 9.0,
    });
    let (mut frames, mut longest, mut fractions) = (0, 0.0_f64, Vec::new());
    let t0 = Instant::now();
    while wb.is_building() {
        longest = longest.max(advance_in_frame(&mut wb, BUILD_BUDGET_S));
        frames += 1;
        if let Some(p) = wb.build_progress() {
            fractions.push(p.fraction);
        }
    }
    let monotone = fractions.windows(2).all(|w| w[0] <= w[1]);
    println!(
        "frames {frames}, total {:.3} s, longest frame's build {:.2} ms, progress monotone: {monotone}",
        t0.elapsed().as_secs_f64(),
        longest * 1e3
    );
}

fn diagnostics_rows() {
    println!();
    println!("static diagnostics (cube n³, ℓ tied, default domain: 9 621 points)");
    println!(
        "{:>5} {:>12} {:>12} {:>14} {:>10} {:>16} {:>12}",
        "N", "one go [s]", "spectrum [s]", "nalgebra [s]", "frames", "longest frame", "|Δλ_min|/λ"
    );
    for n in [7u32, 10] {
        let sim = Simulation::new(cube(n)).expect("valid");
        let t0 = Instant::now();
        let whole = sim.clone().static_diagnostics().clone();
        let one_go = t0.elapsed().as_secs_f64();
        let k = &sim.model().rkhs().expect("rkhs").gram().matrix;
        let t0 = Instant::now();
        let (lo, _) = symmetric_spectrum(k);
        let spectrum = t0.elapsed().as_secs_f64();
        let t0 = Instant::now();
        let ev = k.clone().symmetric_eigen().eigenvalues;
        let full = t0.elapsed().as_secs_f64();
        let want_lo = ev.iter().copied().fold(f64::INFINITY, f64::min);
        let mut sliced = sim.clone();
        let t0 = Instant::now();
        let b = sliced.static_diagnostics_build().expect("not cached");
        let start_ms = t0.elapsed().as_secs_f64() * 1e3;
        drop(b);
        let mut driver = DiagnosticsSlices::default();
        let (mut frames, mut longest) = (0, 0.0_f64);
        loop {
            let t = Instant::now();
            let done = driver.drive(&mut sliced, BUILD_BUDGET_S);
            longest = longest.max(t.elapsed().as_secs_f64());
            frames += 1;
            if done {
                break;
            }
        }
        assert_eq!(sliced.static_diagnostics(), &whole, "the same numbers");
        println!(
            "{:>5} {:>12.3} {:>12.3} {:>14.3} {:>10} {:>13.2} ms {:>12.1e}",
            n.pow(3),
            one_go,
            spectrum,
            full,
            frames,
            longest * 1e3,
            (lo - want_lo).abs() / want_lo
        );
        println!("      (starting the build, copies of K and K⁻¹: {start_ms:.2} ms)");
    }
}

/// The app at N = 1000 with a centre dragged over `frames` frames.
fn drag_rows(frames: usize) {
    println!();
    println!("drag frames in the app (egui_kittest, 1280×800, no GPU), cube 10³, ℓ tied, paused");
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .build_eframe(|_cc| RkhsMracApp::with_persisted(Persisted::default()));
    h.run_steps(2);
    h.state_mut().apply(RunControl::SetPlaying(false));
    h.state_mut().apply(RunControl::SetFocus(RunSpec::plain(
        ControllerKind::RkhsCube,
    )));
    h.state_mut()
        .apply(ScenarioEdit::LengthScale(2.0 * 0.8 / 9.0));
    let t0 = Instant::now();
    h.state_mut().apply(ScenarioEdit::Cube {
        n_per_axis: 10,
        spacing: 0.8 / 9.0,
    });
    let mut build_frames = 0;
    let mut slowest = 0.0_f64;
    while h.state().workbench().is_building() {
        let t = Instant::now();
        h.run_steps(1);
        slowest = slowest.max(t.elapsed().as_secs_f64());
        build_frames += 1;
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    println!(
        "build on the worker: {:.3} s over {build_frames} frames, slowest frame meanwhile {:.2} ms",
        t0.elapsed().as_secs_f64(),
        slowest * 1e3
    );
    h.run_steps(3);
    let n = h
        .state()
        .workbench()
        .focused()
        .expect("focus")
        .sim
        .n_centers();
    assert_eq!(n, 1000, "the cube is flown");
    let index = 999;
    let start = h.state().center_screen_pos(index).expect("centre visible");
    let end = start + egui::vec2(-40.0, 25.0);
    h.hover_at(start);
    h.run_steps(1);
    h.drag_at(start);
    h.run_steps(1);
    let mut walls = Vec::new();
    for k in 1..=frames {
        h.hover_at(start + (end - start) * (k as f32 / frames as f32));
        let t = Instant::now();
        h.run_steps(1);
        walls.push(t.elapsed().as_secs_f64() * 1e3);
    }
    h.drop_at(end);
    h.run_steps(2);
    let (median_ms, max_ms, n) = h.state().stats().drag_ms().expect("drag frames recorded");
    let max_wall = walls.iter().copied().fold(0.0, f64::max);
    if std::env::var_os("FRAMES_DEBUG").is_some() {
        println!("{walls:.1?}");
    }
    let over = walls.iter().filter(|&&w| w > 30.0).count();
    let med = median(&mut walls);
    let p90 = walls[walls.len() * 9 / 10];
    println!(
        "drag frames: median {median_ms:.2} ms, max {max_ms:.2} ms (n {n}); the harness's whole frame (with tessellation): median {med:.2} ms, p90 {p90:.2} ms, max {max_wall:.2} ms, {over} of {} over 30 ms",
        walls.len()
    );
    let moved = h.state().workbench().focused().expect("focus");
    assert_eq!(
        moved.kind(),
        ControllerKind::RkhsCustom,
        "the drag moved the centre"
    );
}

fn main() {
    let quick = std::env::args().any(|a| a == "--quick")
        || std::env::var_os("RKHS_BENCH_QUICK").is_some_and(|v| !v.is_empty() && v != "0");
    let reps = if quick { 1 } else { 3 };
    println!("rkhs-mrac frames at large N — medians of {reps}, release build");
    setup_rows(reps);
    browser_driver_rows();
    diagnostics_rows();
    drag_rows(30);
}
