//! Bounds that turn a failed check into a field-path error (`plant.mass_kg: must be > 0, got 0`).

use super::ScenarioError;

/// `at` + `.` + `field`: the path of a field of the block at `at`.
pub(super) fn field(at: &str, name: &str) -> String {
    format!("{at}.{name}")
}

pub(super) fn finite(path: &str, x: f64) -> Result<(), ScenarioError> {
    if x.is_finite() {
        Ok(())
    } else {
        Err(ScenarioError::new(path, format!("must be finite, got {x}")))
    }
}

pub(super) fn positive(path: &str, x: f64) -> Result<(), ScenarioError> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(ScenarioError::new(path, format!("must be > 0, got {x}")))
    }
}

pub(super) fn non_negative(path: &str, x: f64) -> Result<(), ScenarioError> {
    if x.is_finite() && x >= 0.0 {
        Ok(())
    } else {
        Err(ScenarioError::new(path, format!("must be ≥ 0, got {x}")))
    }
}

pub(super) fn at_least_one(path: &str, n: u32) -> Result<(), ScenarioError> {
    if n >= 1 {
        Ok(())
    } else {
        Err(ScenarioError::new(path, format!("must be ≥ 1, got {n}")))
    }
}

pub(super) fn each_finite(path: &str, xs: &[f64]) -> Result<(), ScenarioError> {
    xs.iter()
        .enumerate()
        .try_for_each(|(k, &x)| finite(&format!("{path}[{k}]"), x))
}

pub(super) fn each_positive(path: &str, xs: &[f64]) -> Result<(), ScenarioError> {
    xs.iter()
        .enumerate()
        .try_for_each(|(k, &x)| positive(&format!("{path}[{k}]"), x))
}

pub(super) fn each_non_negative(path: &str, xs: &[f64]) -> Result<(), ScenarioError> {
    xs.iter()
        .enumerate()
        .try_for_each(|(k, &x)| non_negative(&format!("{path}[{k}]"), x))
}
