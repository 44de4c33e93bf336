//! The Analysis tab's shipped results (`assets/analysis/`, `scripts/ship-analysis.sh`) are the
//! code's: every file covers every point of its sweep, and a fixed sample of the points,
//! recomputed now with the core at the file's horizon, gives the stored cells.
//!
//! Text cells, flags and integers must be equal; numbers equal to [`REL_TOL`] relative. Not
//! exactly: the core calls the platform's libm (`sin_cos`, `exp`, `powf`, `atan2` of std; glibc
//! picks FMA or non-FMA variants by CPU, which may differ in the last bit), and issue 11 lets the
//! core's hot loops be reorganised with results equal "to the SPEC tolerance". Measured on the
//! sample: a one-ulp change of the disturbance amplitude moves the stored metrics by at most
//! 3e-14 relative, so 1e-12 admits that and nothing a reader of the plot could see. On the machine
//! that wrote the files the cells are bit-identical (the test prints how many were). The run
//! times measure the machine and are not compared.
//!
//! Regenerating the files is no part of any test: when this fails after a deliberate change of the
//! numbers, run `scripts/ship-analysis.sh` and commit the files.

use rkhs_mrac::batch::load_sweep_file;
use rkhs_mrac::sim::sweep::{SummaryRow, SweepPoint, summary_header, value_text};
use rkhs_mrac::sim::{ControllerKind, run};
use rkhs_mrac::ui::analysis::{Experiment, Metric, Outcome, Shipped};
use std::collections::BTreeSet;
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Relative tolerance of a recomputed number (module documentation).
const REL_TOL: f64 = 1e-12;

/// Two numbers equal to [`REL_TOL`], or both missing.
fn close(a: Option<f64>, b: Option<f64>) -> bool {
    match (a, b) {
        (Some(a), Some(b)) => a == b || (a - b).abs() <= REL_TOL * a.abs().max(b.abs()),
        (a, b) => a.is_none() && b.is_none(),
    }
}

/// Two cells: equal text, or two non-integer numbers equal to [`REL_TOL`].
fn same(stored: &str, fresh: &str) -> bool {
    let number = |s: &str| s.parse::<f64>().ok().filter(|_| s.contains(['.', 'e']));
    stored == fresh
        || matches!((number(stored), number(fresh)), (Some(a), Some(b)) if close(Some(a), Some(b)))
}

fn is_rkhs(p: &SweepPoint) -> bool {
    !matches!(
        p.scenario.controller.kind,
        ControllerKind::Baseline | ControllerKind::Mrac
    )
}

/// The recomputed sample, a fixed rule: the middle point `⌊n/2⌋`, and the first point of the other
/// controller family (MRAC vs RKHS) if the sweep has both, else point `⌊n/4⌋`. For the shipped
/// sweeps that is 10 points, none with N = 1000 (slow to set up) or the slow diverging cube.
fn sample(points: &[SweepPoint]) -> Vec<usize> {
    let mid = points.len() / 2;
    let other = points
        .iter()
        .position(|p| is_rkhs(p) != is_rkhs(&points[mid]))
        .unwrap_or(points.len() / 4);
    vec![mid, other]
}

/// Every experiment has its file, and there is no other file in `assets/analysis/`.
#[test]
fn every_experiment_and_only_they_have_shipped_results() {
    let on_disk: BTreeSet<String> = std::fs::read_dir(root().join("assets/analysis"))
        .expect("assets/analysis")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    let wanted: BTreeSet<String> = Experiment::ALL
        .iter()
        .map(|e| e.shipped_file().to_owned())
        .collect();
    assert_eq!(on_disk, wanted);
}

/// Each file, read by an independent CSV reader, has one row per point of its sweep (read from
/// `sweeps/` by the CLI's loader), in order, with the point's index, label and swept values.
#[test]
fn every_shipped_file_covers_every_point_of_its_sweep() {
    for e in Experiment::ALL {
        let spec = load_sweep_file(&root().join("sweeps").join(e.sweep_file()))
            .unwrap_or_else(|err| panic!("{}: {err}", e.sweep_file()));
        let points = spec.points().expect("points");
        let path = root().join("assets/analysis").join(e.shipped_file());
        let mut reader = csv::ReaderBuilder::new()
            .comment(Some(b'#'))
            .from_path(&path)
            .expect("shipped file");
        let header = reader.headers().expect("header").clone();
        let rows: Vec<csv::StringRecord> = reader.records().map(|r| r.expect("row")).collect();
        assert_eq!(rows.len(), points.len(), "{}", path.display());
        let axes = spec.axis_paths();
        for (row, p) in rows.iter().zip(&points) {
            assert_eq!(&row[0], p.index.to_string(), "{}", path.display());
            assert_eq!(&row[1], p.label, "{}", path.display());
            for (a, (axis, value)) in axes.iter().zip(&p.values) {
                let c = header.iter().position(|h| h == *a).expect("axis column");
                assert_eq!(
                    &row[c],
                    value_text(value),
                    "{} {}: {axis}",
                    path.display(),
                    p.label
                );
            }
        }
        // The app reads the same file as the same points, at the horizon its comment names.
        let shipped = Shipped::load(e).unwrap_or_else(|err| panic!("{err}"));
        assert_eq!(shipped.points, points, "{e:?}");
        assert!(
            points
                .iter()
                .all(|p| p.scenario.horizon_s == shipped.provenance.horizon_s)
        );
    }
}

/// The sample, recomputed: every stored cell but the run time equals the CLI's cell of the new
/// result, and the app's reading of the file equals its reading of the new result.
#[test]
fn a_sample_of_the_shipped_points_equals_its_recomputation() {
    let start = std::time::Instant::now();
    let clock = || start.elapsed().as_secs_f64();
    let (mut compared, mut identical) = (0, 0);
    for e in Experiment::ALL {
        let shipped = Shipped::load(e).unwrap_or_else(|err| panic!("{err}"));
        let spec = load_sweep_file(&root().join("sweeps").join(e.sweep_file())).expect("sweep");
        let header = summary_header(&spec.axis_paths());
        let indices = sample(&shipped.points);
        if shipped.points.iter().any(is_rkhs) && shipped.points.iter().any(|p| !is_rkhs(p)) {
            let families: BTreeSet<bool> = indices
                .iter()
                .map(|&i| is_rkhs(&shipped.points[i]))
                .collect();
            assert_eq!(families.len(), 2, "{e:?}: one MRAC and one RKHS point");
        }
        for i in indices {
            let point = &shipped.points[i];
            let result = run(point.scenario.clone(), &point.scenario_file, clock, |_| {})
                .unwrap_or_else(|err| panic!("{e:?} point {i}: {err}"));
            let cells = SummaryRow {
                point,
                result: &result,
            }
            .cells();
            for name in &shipped.table.header {
                if name == Metric::NormalizedRunTime.column() {
                    continue;
                }
                let c = header
                    .iter()
                    .position(|h| h == name)
                    .expect("a summary.csv column");
                let stored = shipped.cell(i, name).expect("stored cell");
                let fresh = cells[c].as_str();
                assert!(
                    same(stored, fresh),
                    "{}: point {i} ({}), {name}: stored {stored}, recomputed {fresh}",
                    e.shipped_file(),
                    point.label
                );
                compared += 1;
                identical += usize::from(stored == fresh);
            }
            // The app reads the stored cells as it reads a live result.
            let fresh = Outcome::of_result(&result);
            let stored = &shipped.outcomes[i];
            assert!(
                close(stored.diverged_at_s, fresh.diverged_at_s),
                "{e:?} point {i}"
            );
            for &m in e.metrics().iter().filter(|m| !m.is_machine_dependent()) {
                assert!(close(stored.get(m), fresh.get(m)), "{e:?} point {i}: {m:?}");
            }
        }
    }
    eprintln!("{compared} cells compared, {identical} bit-identical");
    assert!(compared >= 60, "{compared} cells compared");
}
