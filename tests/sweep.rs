//! Sweeps (SPEC §15) are bookkeeping around ordinary runs, so a sweep point's result — every §13
//! metric except `wall_time_s` and `normalized_run_time`, the static diagnostics and the complete
//! scenario — must equal *exactly* (no tolerance: the same deterministic RK4 recurrence runs on the
//! same numbers) the result of a single `rkhs_mrac::sim::run` of the point's scenario, whether the
//! points run on 1 or 2 batch threads or through `IncrementalSweep` in small step budgets.
//!
//! Also checked: a malformed sweep fails with an error that starts with the field path; every
//! shipped sweep in `sweeps/` expands to its SPEC §15 point count with the intended values; the
//! summary CSV parses back with the documented header, one row per point, numbers that round-trip
//! and empty cells where a field does not apply (a diverged run, an MRAC point's RKHS columns); a
//! cancelled `IncrementalSweep` takes no further steps. Horizons are 1–2 s, so this runs in seconds.

#![expect(
    clippy::expect_used,
    reason = "a test fails by panicking, with the message"
)]

use rkhs_mrac::batch::{SweepEvent, load_sweep_file, run_sweep, run_sweep_to_dir};
use rkhs_mrac::sim::sweep::{
    IncrementalSweep, METRIC_COLUMNS, STATIC_COLUMNS, SweepBase, SweepPoint, SweepSpec, SweepState,
    summary_header,
};
use rkhs_mrac::sim::{ControllerKind, Metrics, RunResult, Scenario, run};
use serde_json::{Value, json};
use std::collections::BTreeSet;
use std::path::PathBuf;
use std::sync::Mutex;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn read(relative: &str) -> String {
    let path = root().join(relative);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()))
}

fn load(relative: &str) -> SweepSpec {
    load_sweep_file(&root().join(relative)).unwrap_or_else(|e| panic!("{relative}: {e}"))
}

fn points(spec: &SweepSpec) -> Vec<SweepPoint> {
    spec.points()
        .unwrap_or_else(|e| panic!("{}: {e}", spec.name()))
}

/// The result with the wall-clock fields cleared: everything that must not depend on timing.
fn untimed(r: &RunResult) -> RunResult {
    let mut r = r.clone();
    match &mut r.metrics {
        Metrics::Finite(m) => (m.wall_time_s, m.normalized_run_time) = (None, None),
        Metrics::Diverged(m) => (m.wall_time_s, m.normalized_run_time) = (None, None),
    }
    r
}

fn wall_time_s(r: &RunResult) -> f64 {
    let w = match &r.metrics {
        Metrics::Finite(m) => m.wall_time_s,
        Metrics::Diverged(m) => m.wall_time_s,
    };
    w.unwrap_or_else(|| panic!("{}: no wall time", r.scenario_file))
}

/// Single runs of the points' scenarios, the reference every sweep runner must reproduce.
fn single_runs(points: &[SweepPoint]) -> Vec<RunResult> {
    points
        .iter()
        .map(|p| {
            run(p.scenario.clone(), &p.scenario_file, || 0.0, |_| {})
                .unwrap_or_else(|e| panic!("{}: {e}", p.label))
        })
        .collect()
}

fn assert_same_results(how: &str, got: &[RunResult], want: &[RunResult]) {
    assert_eq!(got.len(), want.len(), "{how}: number of results");
    for (g, w) in got.iter().zip(want) {
        assert_eq!(
            untimed(g),
            untimed(w),
            "{how}: {} differs from a single run",
            w.scenario_file
        );
    }
}

/// Drives an incremental sweep with `budget` steps per call and a clock that advances by exactly
/// 1 s per reading; returns the results and the number of clock readings.
fn run_incrementally(spec: &SweepSpec, budget: u64) -> (Vec<RunResult>, u64) {
    let mut sweep = IncrementalSweep::new(spec).unwrap_or_else(|e| panic!("{e}"));
    let mut readings = 0_u64;
    let mut calls = 0;
    loop {
        let before = sweep.progress().steps_done;
        let progress = sweep.advance(budget, || {
            readings += 1;
            readings as f64
        });
        calls += 1;
        assert!(
            progress.steps_done - before <= budget,
            "a call took more than its budget"
        );
        if !progress.is_running() {
            assert_eq!(progress.state, SweepState::Finished);
            assert_eq!(progress.steps_done, progress.steps_total);
            break;
        }
        assert!(calls < 1_000_000, "the sweep does not end");
    }
    let (_, results) = sweep.into_parts();
    (results, readings)
}

#[test]
fn smoke_points_are_the_intended_scenarios() {
    let spec = load("sweeps/smoke.json");
    let base = Scenario::from_json(&read("scenarios/sine__rkhs_cube.json")).expect("base parses");
    let kinds = [
        ControllerKind::Mrac,
        ControllerKind::RkhsCube,
        ControllerKind::RkhsTorus,
    ];
    let points = points(&spec);
    assert_eq!(points.len(), kinds.len());
    for (i, (p, kind)) in points.iter().zip(kinds).enumerate() {
        let mut want = base.clone();
        want.horizon_s = 2.0;
        want.controller.kind = kind;
        want.name = format!("smoke[{i}] kind={}", kind.as_str());
        assert_eq!(p.scenario, want, "point {i}");
        assert_eq!(p.index, i);
        assert_eq!(p.label, format!("kind={}", kind.as_str()));
        assert_eq!(
            p.values,
            [("controller.kind".to_owned(), json!(kind.as_str()))]
        );
        assert_eq!(p.scenario_file, format!("sweep:smoke#{i}"));
    }
}

#[test]
fn every_way_of_running_a_sweep_reproduces_single_runs() {
    let spec = load("sweeps/smoke.json");
    let points = points(&spec);
    let want = single_runs(&points);
    for jobs in [1, 2] {
        let seen = Mutex::new(Vec::new());
        let started = Mutex::new(Vec::new());
        let got = run_sweep(&spec, jobs, |e: &SweepEvent<'_>| match e {
            SweepEvent::Started { point, .. } => started.lock().expect("lock").push(point.index),
            SweepEvent::Finished(d) => {
                seen.lock()
                    .expect("lock")
                    .push((d.point.index, d.points_done, d.steps_done));
            }
        })
        .unwrap_or_else(|e| panic!("{jobs} jobs: {e}"));
        assert_same_results(&format!("run_sweep with {jobs} jobs"), &got, &want);
        let mut started = started.into_inner().expect("lock");
        started.sort_unstable();
        assert_eq!(started, [0, 1, 2], "{jobs} jobs: every point starts once");
        let mut seen = seen.into_inner().expect("lock");
        seen.sort_by_key(|s| s.1);
        let indices: BTreeSet<usize> = seen.iter().map(|s| s.0).collect();
        assert_eq!(
            indices.len(),
            points.len(),
            "{jobs} jobs: one report per point"
        );
        assert_eq!(
            seen.last().map(|s| (s.1, s.2)),
            Some((3, 3 * 2000)),
            "{jobs} jobs: final counts"
        );
    }
    for budget in [1, 7, 1999, 2001, 1_000_000] {
        let (got, readings) = run_incrementally(&spec, budget);
        assert_same_results(
            &format!("IncrementalSweep with budget {budget}"),
            &got,
            &want,
        );
        // Each stretch of stepping reads the clock twice and adds exactly 1 s to its point.
        let total: f64 = got.iter().map(wall_time_s).sum();
        assert_eq!(
            total,
            (readings / 2) as f64,
            "budget {budget}: wall time is the sum of the clock deltas"
        );
        let stretches = 2000_u64.div_ceil(budget) as f64;
        assert!(
            got.iter().all(|r| wall_time_s(r) >= stretches),
            "budget {budget}: every stretch is timed"
        );
    }
}

#[test]
fn a_diverged_point_is_a_result_and_the_sweep_goes_on() {
    // SPEC §18: with d_rot = 0.05 the stiff inner adaptation of sine/mrac diverges within 0.06 s.
    let text = json!({
        "schema_version": 1, "name": "diverge",
        "base": {"controller": {"kind": "mrac"}, "horizon_s": 1.0},
        "axes": [{"path": "inner_loop.dead_zone", "values": [0.05, 0.1]}]
    });
    let spec = SweepSpec::from_json(&text.to_string()).expect("sweep parses");
    let got = run_sweep(&spec, 2, |_| {}).expect("the sweep runs");
    assert!(
        !got[0].metrics.is_finite(),
        "d_rot = 0.05 should diverge (SPEC §18): {:?}",
        got[0].metrics
    );
    assert!(
        got[1].metrics.is_finite(),
        "d_rot = 0.1 should stay finite: {:?}",
        got[1].metrics
    );
    assert_same_results("diverging sweep", &got, &single_runs(&points(&spec)));

    let mut sweep = IncrementalSweep::new(&spec).expect("points");
    let progress = sweep.advance(5_000, || 0.0);
    assert_eq!(progress.state, SweepState::Finished);
    assert_eq!(
        progress.steps_done, progress.steps_total,
        "a diverged point counts in full"
    );
}

/// A sweep around the repository's default scenario, with one axis or field changed.
fn malformed(edit: impl FnOnce(&mut Value)) -> String {
    let mut v = json!({
        "schema_version": 1,
        "name": "bad",
        "base": "../scenarios/sine__rkhs_cube.json",
        "axes": [
            {"path": "rkhs.cube.n_per_axis", "values": [2, 3], "cube_extent": 0.8},
            {"path": "disturbance.kind", "values": ["sine", "triangle", "square"]}
        ]
    });
    edit(&mut v);
    let loader = |path: &str| -> Result<String, String> {
        match path {
            "../scenarios/sine__rkhs_cube.json" => Ok(read("scenarios/sine__rkhs_cube.json")),
            other => Err(format!("no such scenario {other}")),
        }
    };
    match SweepSpec::from_json_with(&v.to_string(), loader) {
        Ok(spec) => panic!(
            "accepted a malformed sweep with {} points: {v}",
            spec.n_points()
        ),
        Err(e) => e.to_string(),
    }
}

#[test]
fn malformed_sweeps_name_the_field() {
    let cases: Vec<(&str, String)> = vec![
        (
            "axes[0].path: unknown scenario field rkhs.cube.n_per_ax",
            malformed(|v| v["axes"][0] = json!({"path": "rkhs.cube.n_per_ax", "values": [2]})),
        ),
        (
            "axes[0].values[1]: rkhs.cube.n_per_axis: invalid type: string \"three\"",
            malformed(|v| {
                v["axes"][0] = json!({"path": "rkhs.cube.n_per_axis", "values": [2, "three"]})
            }),
        ),
        (
            "axes[0].values[1]: cube_extent needs an integer n_per_axis ≥ 1, got 2.5",
            malformed(|v| v["axes"][0]["values"] = json!([2, 2.5])),
        ),
        (
            "axes[1].values[2]: disturbance.kind: unknown variant `sawtooth`",
            malformed(|v| v["axes"][1]["values"] = json!(["sine", "square", "sawtooth"])),
        ),
        (
            "axes[1].values[0]: rkhs.length_scale: must be > 0, got -1",
            malformed(|v| v["axes"][1] = json!({"path": "rkhs.length_scale", "values": [-1.0]})),
        ),
        (
            "axis: unknown field `axis`",
            malformed(|v| v["axis"] = json!([])),
        ),
        (
            "axes[0].cube_extnt: unknown field `cube_extnt`",
            malformed(|v| {
                v["axes"][0] =
                    json!({"path": "rkhs.cube.n_per_axis", "values": [2], "cube_extnt": 0.8})
            }),
        ),
        (
            "axes: must list at least one axis",
            malformed(|v| v["axes"] = json!([])),
        ),
        (
            "axes[1].values: must list at least one value",
            malformed(|v| v["axes"][1]["values"] = json!([])),
        ),
        (
            "axes[1].cube_extent: only allowed on the rkhs.cube.n_per_axis axis, not on disturbance.kind",
            malformed(|v| v["axes"][1]["cube_extent"] = json!(0.8)),
        ),
        (
            "axes[0].cube_extent: must be > 0, got 0",
            malformed(|v| v["axes"][0]["cube_extent"] = json!(0.0)),
        ),
        (
            "axes[1].path: rkhs.cube overlaps axes[0].path rkhs.cube.n_per_axis",
            malformed(|v| {
                v["axes"][1] = json!({"path": "rkhs.cube", "values": [{"spacing": 0.1}]})
            }),
        ),
        (
            "axes[1].path: rkhs.cube.spacing conflicts with axes[0].path rkhs.cube.n_per_axis",
            malformed(|v| v["axes"][1] = json!({"path": "rkhs.cube.spacing", "values": [0.1]})),
        ),
        (
            "overrides[\"rkhs.gama\"]: unknown scenario field rkhs.gama",
            malformed(|v| v["overrides"] = json!({"rkhs.gama": 1.0})),
        ),
        (
            "overrides[\"horizon_s\"]: horizon_s: must be > 0, got -2",
            malformed(|v| v["overrides"] = json!({"horizon_s": -2.0})),
        ),
        (
            "overrides: invalid type",
            malformed(|v| v["overrides"] = json!([1])),
        ),
        (
            "base: no such scenario ../x.json",
            malformed(|v| v["base"] = json!("../x.json")),
        ),
        (
            "base.rkhs.length_scale: must be > 0, got 0",
            malformed(|v| v["base"] = json!({"rkhs": {"length_scale": 0.0}})),
        ),
        (
            "base: must be a scenario file path (string) or an inline scenario object",
            malformed(|v| v["base"] = json!(3)),
        ),
        (
            "schema_version: must be 1, got 2",
            malformed(|v| v["schema_version"] = json!(2)),
        ),
        (
            "name: must be a file-name-safe word",
            malformed(|v| v["name"] = json!("../up")),
        ),
        (
            "axes: 2 × 3 × 100000 values make more than the supported 100000 points",
            malformed(|v| {
                let axes = v["axes"].as_array_mut().expect("axes");
                axes.push(json!({"path": "outer_loop.dead_zone", "values": vec![0.1; 100_000]}));
            }),
        ),
    ];
    for (want, got) in cases {
        assert!(
            got.starts_with(want),
            "expected an error starting with\n  {want}\ngot\n  {got}"
        );
    }

    let no_loader =
        SweepSpec::from_json(&read("sweeps/smoke.json")).expect_err("a file base needs a loader");
    assert_eq!(no_loader.path, "base", "{no_loader}");
    let missing = load_sweep_file(&root().join("sweeps/no_such_sweep.json")).expect_err("no file");
    assert!(missing.message.starts_with("cannot read"), "{missing}");
}

#[test]
fn shipped_sweeps_expand_to_the_spec_point_counts() {
    let expected = [
        ("cube_size", 36),
        ("dead_zone", 45),
        ("length_scale", 72),
        ("robustness_mass_drag", 400),
        ("run_time_vs_centers", 4),
        ("smoke", 3),
        ("v2_actuators", 36),
        ("v2_growth_threshold", 28),
        ("v2_inner_rkhs", 32),
        ("v2_kernels", 30),
    ];
    let mut files: Vec<String> = std::fs::read_dir(root().join("sweeps"))
        .expect("sweeps/ exists")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".json"))
        .collect();
    files.sort();
    let names: Vec<String> = expected.iter().map(|(n, _)| format!("{n}.json")).collect();
    assert_eq!(
        files, names,
        "every shipped sweep needs an expected point count here"
    );
    for (name, count) in expected {
        let spec = load(&format!("sweeps/{name}.json"));
        let pts = points(&spec);
        assert_eq!((spec.name(), pts.len()), (name, count), "{name}: points");
        assert_eq!(spec.n_points(), count);
        assert_eq!(
            *spec.base_source(),
            SweepBase::File("../scenarios/sine__rkhs_cube.json".into())
        );
        let horizon = match name {
            "smoke" => 2.0,
            "robustness_mass_drag" => 20.0,
            _ => 40.0,
        };
        assert!(
            pts.iter().all(|p| p.scenario.horizon_s == horizon),
            "{name}: horizon"
        );
        let labels: BTreeSet<&str> = pts.iter().map(|p| p.label.as_str()).collect();
        assert_eq!(labels.len(), count, "{name}: labels are distinct");
    }

    // Cube size and run time: spacing tied to the fixed extent 0.8, ℓ = 0.8 (SPEC §7.2, §15).
    for (name, sizes) in [
        ("cube_size", vec![2, 3, 4, 5, 6, 7]),
        ("run_time_vs_centers", vec![3, 5, 7, 10]),
    ] {
        let pts = points(&load(&format!("sweeps/{name}.json")));
        let seen: BTreeSet<u32> = pts
            .iter()
            .map(|p| p.scenario.rkhs.cube.n_per_axis)
            .collect();
        assert_eq!(
            seen.into_iter().collect::<Vec<_>>(),
            sizes,
            "{name}: n_per_axis"
        );
        for p in &pts {
            let cube = &p.scenario.rkhs.cube;
            let extent = cube.spacing * f64::from(cube.n_per_axis - 1);
            assert!(
                (extent - 0.8).abs() < 1e-15,
                "{name} {}: extent {extent}",
                p.label
            );
            assert_eq!(p.scenario.rkhs.length_scale, 0.8, "{name} {}", p.label);
            assert_eq!(
                p.scenario.controller.kind,
                ControllerKind::RkhsCube,
                "{name} {}",
                p.label
            );
        }
    }
    let centres: Vec<usize> = points(&load("sweeps/run_time_vs_centers.json"))
        .iter()
        .map(|p| p.scenario.n_centers())
        .collect();
    assert_eq!(centres, [27, 125, 343, 1000]);

    // Length scale and dead zone: every combination once.
    let combos = |name: &str| -> BTreeSet<String> {
        points(&load(&format!("sweeps/{name}.json")))
            .iter()
            .map(|p| {
                let s = &p.scenario;
                format!(
                    "{} {} {} {}",
                    s.rkhs.length_scale,
                    s.controller.kind.as_str(),
                    s.disturbance.kind.as_str(),
                    s.outer_loop.dead_zone
                )
            })
            .collect()
    };
    assert_eq!(combos("length_scale").len(), 6 * 2 * 3 * 2);
    assert_eq!(combos("dead_zone").len(), 5 * 3 * 3);
}

/// RFC 4180 fields of one line (quotes with doubled quotes; no line breaks inside fields).
fn csv_fields(line: &str) -> Vec<String> {
    let mut fields = vec![String::new()];
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                chars.next();
                fields.last_mut().expect("a field").push('"');
            }
            ('"', _) => quoted = !quoted,
            (',', false) => fields.push(String::new()),
            (c, _) => fields.last_mut().expect("a field").push(c),
        }
    }
    fields
}

#[test]
fn summary_csv_parses_back_with_the_documented_columns() {
    let text = json!({
        "schema_version": 1, "name": "csv",
        "base": {"horizon_s": 1.0},
        "axes": [
            {"path": "controller.kind", "values": ["mrac", "rkhs_cube"]},
            {"path": "inner_loop.dead_zone", "values": [0.05, 0.1]}
        ]
    });
    let spec = SweepSpec::from_json(&text.to_string()).expect("sweep parses");
    let pts = points(&spec);
    let results = run_sweep(&spec, 2, |_| {}).expect("the sweep runs");
    let mut sweep = IncrementalSweep::new(&spec).expect("points");
    sweep.advance(u64::MAX, || 0.0);
    let csv = sweep.summary_csv();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines.len(),
        1 + pts.len(),
        "header plus one row per point:\n{csv}"
    );

    let header = csv_fields(lines[0]);
    let mut want: Vec<String> = ["index", "label", "controller.kind", "inner_loop.dead_zone"]
        .map(str::to_owned)
        .to_vec();
    want.extend(
        METRIC_COLUMNS
            .iter()
            .chain(STATIC_COLUMNS)
            .map(|c| c.name().into_owned()),
    );
    assert_eq!(header, want);
    assert_eq!(header, summary_header(&spec.axis_paths()));
    let docs = read("docs/sweeps.md");
    for column in METRIC_COLUMNS.iter().chain(STATIC_COLUMNS) {
        let name = column.name();
        assert!(
            docs.contains(&format!("`{name}`")),
            "docs/sweeps.md does not document column {name}"
        );
        // Every number names its unit: an SI suffix (`_nm`: N·m), `_1` (dimensionless) or `_si` (mixed units).
        let units = [
            "_s", "_m", "_mps", "_rad", "_radps", "_n", "_nm", "_1", "_si",
        ];
        let text = ["finite", "nonfinite_reason"].contains(&column.field);
        assert!(
            text || units.iter().any(|u| name.ends_with(u)),
            "summary column {name} names no unit"
        );
    }
    assert!(
        !csv.contains(",-0,") && !csv.contains(",-0\n"),
        "no -0 cell:\n{csv}"
    );

    // Every §13 field has a column (3-vectors as _x/_y/_z).
    let finite = results
        .iter()
        .find(|r| r.metrics.is_finite() && r.static_diagnostics.rkhs.is_some());
    let finite = finite.expect("a finite RKHS point");
    for (what, value, columns) in [
        (
            "metrics",
            serde_json::to_value(&finite.metrics),
            METRIC_COLUMNS,
        ),
        (
            "static",
            serde_json::to_value(&finite.static_diagnostics),
            STATIC_COLUMNS,
        ),
    ] {
        let value = value.expect("serialises");
        for key in value.as_object().expect("an object").keys() {
            let covered = columns
                .iter()
                .any(|c| c.field == key || c.field == format!("{key}_x"));
            assert!(covered, "{what}.{key} has no summary column");
        }
    }

    // Columns by the §13 field they read (their names carry a unit suffix).
    let col = |field: &str| {
        let name = METRIC_COLUMNS
            .iter()
            .chain(STATIC_COLUMNS)
            .find(|c| c.field == field)
            .map_or_else(|| field.to_owned(), |c| c.name().into_owned());
        header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("no column {name}"))
    };
    let mut diverged_rows = 0;
    for (line, (p, r)) in lines[1..].iter().zip(pts.iter().zip(&results)) {
        let row = csv_fields(line);
        assert_eq!(row.len(), header.len(), "row {}: {line}", p.index);
        assert_eq!(row[col("index")], p.index.to_string());
        assert_eq!(row[col("label")], p.label, "labels with commas are quoted");
        assert_eq!(
            row[col("controller.kind")],
            p.scenario.controller.kind.as_str()
        );
        assert_eq!(
            row[col("inner_loop.dead_zone")].parse::<f64>(),
            Ok(p.scenario.inner_loop.dead_zone)
        );
        assert_eq!(row[col("finite")], r.metrics.is_finite().to_string());
        // Numbers round-trip exactly through the CSV.
        let metrics = serde_json::to_value(&r.metrics).expect("serialises");
        let statics = serde_json::to_value(&r.static_diagnostics).expect("serialises");
        for (name, field) in [
            ("steady_state_error", &metrics["steady_state_error"]),
            ("nonfinite_at_s", &metrics["nonfinite_at_s"]),
            ("final_position_z", &metrics["final_position"][2]),
            ("n_steps", &metrics["n_steps"]),
            ("norm_PB", &statics["norm_PB"]),
            ("fill_distance", &statics["fill_distance"]),
            ("domain_box_hi_y", &statics["domain_box_hi"][1]),
        ] {
            let cell = &row[col(name)];
            match field.as_f64() {
                Some(x) => assert_eq!(
                    cell.parse::<f64>(),
                    Ok(x),
                    "row {} {name}: {cell:?}",
                    p.index
                ),
                None => assert_eq!(cell, "", "row {} {name} does not apply", p.index),
            }
        }
        for (name, cell) in header.iter().zip(&row) {
            let text_column =
                ["label", "controller.kind", "finite", "nonfinite_reason"].contains(&name.as_str());
            if !cell.is_empty() && !text_column {
                assert!(
                    cell.parse::<f64>().is_ok(),
                    "row {} {name}: {cell:?} is not a number",
                    p.index
                );
            }
        }
        let empty = |name: &str| row[col(name)].is_empty();
        assert!(
            !empty("wall_time_s") && !empty("norm_PB"),
            "row {}",
            p.index
        );
        assert_eq!(
            empty("n_centers"),
            p.scenario.controller.kind == ControllerKind::Mrac,
            "row {}",
            p.index
        );
        if r.metrics.is_finite() {
            assert!(
                empty("nonfinite_at_s") && !empty("max_abs_state"),
                "row {}",
                p.index
            );
        } else {
            diverged_rows += 1;
            assert!(
                !empty("nonfinite_at_s") && !empty("nonfinite_reason"),
                "row {}",
                p.index
            );
            assert!(
                empty("steady_state_error") && empty("final_position_x"),
                "row {}",
                p.index
            );
        }
    }
    assert!(
        diverged_rows >= 1,
        "d_rot = 0.05 with mrac should diverge (SPEC §18)"
    );
}

#[test]
fn the_output_directory_holds_results_summary_and_a_self_contained_copy() {
    let spec = load("sweeps/smoke.json");
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("sweep-smoke");
    let _ = std::fs::remove_dir_all(&dir);
    let out = run_sweep_to_dir(&spec, &dir, 2, |_| {}).expect("the sweep runs");
    let names: Vec<String> = out
        .point_files
        .iter()
        .map(|f| {
            f.file_name()
                .expect("a file name")
                .to_string_lossy()
                .into_owned()
        })
        .collect();
    assert_eq!(
        names,
        [
            "0_kind=mrac.json",
            "1_kind=rkhs_cube.json",
            "2_kind=rkhs_torus.json"
        ]
    );
    for (file, result) in out.point_files.iter().zip(&out.results) {
        let text = std::fs::read_to_string(file).expect("result file");
        let back: RunResult = serde_json::from_str(&text).expect("a §13 result");
        assert_eq!(&back, result, "{}", file.display());
    }
    let summary = std::fs::read_to_string(&out.summary_file).expect("summary.csv");
    assert_eq!(summary.lines().count(), 4);
    assert!(out.other_files.is_empty(), "{:?}", out.other_files);

    let copy = std::fs::read_to_string(&out.spec_file).expect("sweep.json");
    let again = SweepSpec::from_json(&copy).unwrap_or_else(|e| panic!("sweep.json: {e}"));
    assert_eq!(points(&again), out.points, "the copy reproduces the points");
    assert_eq!(*again.base_source(), SweepBase::Inline);
}

#[test]
fn cancelling_an_incremental_sweep_stops_it() {
    let spec = load("sweeps/smoke.json");
    let mut sweep = IncrementalSweep::new(&spec).expect("points");
    let before = sweep.advance(2_500, || 0.0);
    assert_eq!(
        (before.points_done, before.steps_done, before.state.clone()),
        (1, 2_500, SweepState::Running)
    );
    assert!(sweep.current().is_some(), "point 1 is in progress");
    sweep.cancel();
    let after = sweep.advance(1_000_000, || 0.0);
    assert_eq!(after.state, SweepState::Cancelled);
    assert_eq!(
        (after.points_done, after.steps_done),
        (before.points_done, before.steps_done)
    );
    assert_eq!(sweep.results().len(), 1);
    assert!(sweep.current().is_none());
    assert_eq!(
        sweep.summary_csv().lines().count(),
        2,
        "the summary holds the finished point"
    );

    let mut done = IncrementalSweep::new(&spec).expect("points");
    done.advance(u64::MAX, || 0.0);
    done.cancel();
    assert_eq!(
        *done.state(),
        SweepState::Finished,
        "cancelling a finished sweep changes nothing"
    );
}

#[test]
fn v2_sweeps_set_up_the_extension_they_are_about() {
    use rkhs_mrac::sim::rkhs::kernel::Kernel;
    let kernels: BTreeSet<&str> = points(&load("sweeps/v2_kernels.json"))
        .iter()
        .map(|p| p.scenario.rkhs.kernel.as_str())
        .collect();
    assert_eq!(kernels.len(), Kernel::ALL.len(), "every kernel of SPEC §19");

    for p in points(&load("sweeps/v2_growth_threshold.json")) {
        let s = &p.scenario;
        assert!(
            s.rkhs.growth.enabled && s.controller.kind.is_rkhs(),
            "{}",
            p.label
        );
        if s.controller.kind == ControllerKind::RkhsCustom {
            assert_eq!(s.n_centers(), 1, "{}: grows from one centre", p.label);
        }
    }
    let actuators = points(&load("sweeps/v2_actuators.json"));
    assert!(
        actuators
            .iter()
            .all(|p| p.scenario.controller.kind == ControllerKind::Mrac)
    );
    assert_eq!(
        actuators
            .iter()
            .filter(|p| p.scenario.actuators.hedging)
            .count(),
        actuators.len() / 2,
        "each bound with and without hedging"
    );
    for p in points(&load("sweeps/v2_inner_rkhs.json")) {
        let inner = &p.scenario.inner_loop;
        assert!(inner.rkhs.enabled, "{}", p.label);
        assert_eq!(
            (inner.gamma_x, inner.gamma_r, inner.gamma_theta),
            (0.0, 0.0, 0.0),
            "{}: the inner MRAC rates are off (SPEC §20.5)",
            p.label
        );
        assert_eq!(p.scenario.disturbance.torque_arm_m, [0.01, 0.02, 0.03]);
    }
}
