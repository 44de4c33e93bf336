//! Shared helpers of the integration tests: reading the reference vectors and scenarios shipped in
//! the repository, and comparing numbers with the SPEC §16 tolerance.
#![allow(dead_code)]

use rkhs_mrac::sim::Scenario;
use serde_json::Value;
use std::path::{Path, PathBuf};

/// The repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A reference-vector file from `tests/data/reference-vectors/`.
pub fn reference(name: &str) -> Value {
    let path = root().join("tests/data/reference-vectors").join(name);
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// A scenario from `scenarios/` by file name, or by the reference vectors' `shared/scenarios/…` path.
pub fn scenario(name: &str) -> Scenario {
    let file = Path::new(name)
        .file_name()
        .unwrap_or_else(|| panic!("no file name in {name}"));
    let path = root().join("scenarios").join(file);
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    Scenario::from_json(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The scenario a reference file names (`scenario_file`) or embeds (`scenario`).
pub fn scenario_of(reference: &Value) -> Scenario {
    if let Some(s) = reference.get("scenario") {
        Scenario::from_json(&s.to_string()).expect("embedded scenario parses")
    } else {
        scenario(reference["scenario_file"].as_str().expect("scenario_file"))
    }
}

/// The scenario files of `scenarios/` whose names pass `keep`, sorted, as (file name, scenario).
fn scenarios_named(keep: impl Fn(&str) -> bool) -> Vec<(String, Scenario)> {
    let mut names: Vec<String> = std::fs::read_dir(root().join("scenarios"))
        .expect("scenarios/ exists")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".json") && keep(n))
        .collect();
    names.sort();
    names
        .into_iter()
        .map(|n| (n.clone(), scenario(&n)))
        .collect()
}

/// The 12 default scenarios of SPEC §12 (3 disturbances × baseline / MRAC / RKHS cube / torus),
/// as (file name, scenario); the v2 examples are [`v2_example_scenarios`].
pub fn default_scenarios() -> Vec<(String, Scenario)> {
    let all = scenarios_named(|n| !n.starts_with("v2_"));
    assert_eq!(all.len(), 12, "scenarios/ holds the 12 default scenarios");
    all
}

/// The five SPEC Part II example scenarios (`scenarios/v2_*.json`), as (file name, scenario).
pub fn v2_example_scenarios() -> Vec<(String, Scenario)> {
    let all = scenarios_named(|n| n.starts_with("v2_"));
    assert_eq!(all.len(), 5, "scenarios/ holds the five v2 examples");
    all
}

/// A JSON number.
pub fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// A JSON array of numbers.
pub fn vec_of(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap_or_else(|| panic!("not an array: {v}"))
        .iter()
        .map(num)
        .collect()
}

/// A JSON array of arrays of numbers.
pub fn mat_of(v: &Value) -> Vec<Vec<f64>> {
    v.as_array()
        .unwrap_or_else(|| panic!("not an array: {v}"))
        .iter()
        .map(vec_of)
        .collect()
}

/// `|got − want| ≤ tol · max(1, |want|)` (SPEC §16), with a message naming the quantity.
pub fn assert_close(what: &str, got: f64, want: f64, tol: f64) {
    let bound = tol * want.abs().max(1.0);
    assert!(
        (got - want).abs() <= bound,
        "{what}: got {got:e}, reference {want:e}, |Δ| = {:e} > {bound:e}",
        (got - want).abs()
    );
}

/// Element-wise [`assert_close`] over two slices of equal length.
pub fn assert_all_close(what: &str, got: &[f64], want: &[f64], tol: f64) {
    assert_eq!(got.len(), want.len(), "{what}: length");
    for (i, (&g, &w)) in got.iter().zip(want).enumerate() {
        assert_close(&format!("{what}[{i}]"), g, w, tol);
    }
}

/// The SPEC §16 base tolerance.
pub const TOL: f64 = 1e-12;
