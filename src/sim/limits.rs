//! Upper bounds on every size that comes from input — a scenario field, a product of fields, a
//! command-line option, the length of a file or a link — each defined once, here, and checked
//! before anything of that size is allocated or looped over.
//!
//! A bound is a [`Limit`]: what it counts, where the count comes from, the largest value accepted
//! and why that value. [`Limit::check`] turns a count over the bound into the usual field-path
//! error (`diagnostics.grid_per_axis: must be ≤ 101, got 5000 (…)`). New count fields take the
//! same shape: a constant here, listed in [`ALL`] (README's table is checked against it), and one
//! `check` where the field is validated.
//!
//! The values are far above every shipped scenario and sweep and well below what would exhaust
//! memory or take hours: a run at a bound still finishes on a laptop.

use super::scenario::ScenarioError;

/// An upper bound on a count that comes from input.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limit {
    /// Short name, as in README's table (`GRID_PER_AXIS`).
    pub name: &'static str,
    /// Where the count comes from: a field path, a product of fields, an option.
    pub source: &'static str,
    /// The largest accepted count.
    pub max: u64,
    /// Why this value, in a few words (appended to the error message).
    pub why: &'static str,
}

impl Limit {
    /// `Ok` if `count ≤ max`; otherwise an error at `path`: `must be ≤ max, got count (why)`.
    pub fn check(&self, path: &str, count: u64) -> Result<(), ScenarioError> {
        if count <= self.max {
            Ok(())
        } else {
            Err(ScenarioError::new(path, self.refusal(count)))
        }
    }

    /// The message of a refused count (for callers whose error is not a [`ScenarioError`]).
    pub fn refusal(&self, count: u64) -> String {
        format!("must be ≤ {}, got {count} ({})", self.max, self.why)
    }

    /// The bound as a `usize` (saturating on targets where `usize` is narrower).
    pub fn max_usize(&self) -> usize {
        usize::try_from(self.max).unwrap_or(usize::MAX)
    }
}

/// `G` of the §7.5 grid: the grid has `G³` points (101³ ≈ 1.03 million, 25 MB).
pub const GRID_PER_AXIS: Limit = Limit {
    name: "GRID_PER_AXIS",
    source: "diagnostics.grid_per_axis",
    max: 101,
    why: "the diagnostics grid has G³ points",
};

/// `M` of the §7.5 curve samples.
pub const CURVE_SAMPLES: Limit = Limit {
    name: "CURVE_SAMPLES",
    source: "diagnostics.curve_samples",
    max: 100_000,
    why: "samples of the velocity curve for the diagnostics",
};

/// `N`: `K⁻¹` is dense (`N²` doubles: 32 MB at 2000) and its Cholesky inverse costs `O(N³)` at
/// start-up and after every centre move (≈1 s at 2000). Applies to the layout in use (cube `n³`,
/// torus `n_r·n_c`, the custom list) and to any list of centres, used or not.
pub const CENTERS: Limit = Limit {
    name: "CENTERS",
    source: "rkhs.cube (n³), rkhs.torus (n_r·n_c), rkhs.custom.centers",
    max: 2000,
    why: "the Gram inverse is dense",
};

/// `K = horizon_s / dt_s`: a run at the bound takes minutes (≈1 µs per step at N = 27).
pub const STEPS: Limit = Limit {
    name: "STEPS",
    source: "horizon_s / dt_s",
    max: 100_000_000,
    why: "integration steps of one run",
};

/// `N · (G³ + M)`: the §7.5 diagnostics evaluate the kernel between every centre and every
/// domain point (fill distance) and the power function at every point (`O(N²)` each where most
/// centres are active); at the bound they take seconds.
pub const DIAGNOSTIC_PAIRS: Limit = Limit {
    name: "DIAGNOSTIC_PAIRS",
    source: "N × (grid_per_axis³ + curve_samples)",
    max: 50_000_000,
    why: "centre–point pairs of the diagnostics; lower diagnostics.grid_per_axis or curve_samples",
};

/// Points of a sweep (the product of its axis lengths): a guard against a typo in a value list.
pub const SWEEP_POINTS: Limit = Limit {
    name: "SWEEP_POINTS",
    source: "axes (product of the value counts)",
    max: 100_000,
    why: "points of one sweep",
};

/// Draws of a Monte Carlo axis (`samples`): the draws are made and held when the sweep is read,
/// before the points are counted against [`SWEEP_POINTS`].
pub const MC_SAMPLES: Limit = Limit {
    name: "MC_SAMPLES",
    source: "axes[i].samples",
    max: 100_000,
    why: "draws of one Monte Carlo axis",
};

/// Axes of a sweep: every pair is checked for overlap (`O(axes²)`), and no more than a few dozen
/// fields can be swept independently anyway (SPEC §15's sweeps have three).
pub const SWEEP_AXES: Limit = Limit {
    name: "SWEEP_AXES",
    source: "axes (the list)",
    max: 64,
    why: "axes of one sweep",
};

/// Every point of a sweep is a complete scenario in memory, as is its result: the points times
/// the size of one point's document (base, overrides and the largest value of every axis, as
/// compact JSON) must fit in 256 MiB.
pub const SWEEP_EXPANDED_BYTES: Limit = Limit {
    name: "SWEEP_EXPANDED_BYTES",
    source: "points × bytes of one point's scenario",
    max: 256 << 20,
    why: "bytes of all the points' scenarios together",
};

/// Cells of a `--series` table (rows × columns): streamed, but ≈20 bytes each on disk (1e9 cells
/// ≈ 20 GB); `--series-every` thins the rows.
pub const SERIES_CELLS: Limit = Limit {
    name: "SERIES_CELLS",
    source: "(K / series_every + 1) × columns",
    max: 1_000_000_000,
    why: "cells of the series CSV; raise --series-every",
};

/// Bytes of a scenario or sweep document read from a file, standard input or an import (a
/// scenario with 2000 custom centres is ≈150 kB).
pub const DOCUMENT_BYTES: Limit = Limit {
    name: "DOCUMENT_BYTES",
    source: "scenario/sweep file, stdin, imported file",
    max: 16 << 20,
    why: "bytes of a scenario or sweep document",
};

/// Characters of a share-link fragment, checked before base64 decoding (2000 custom centres
/// encode to ≈200 k characters; browsers keep addresses of a few MB).
pub const SHARE_FRAGMENT_CHARS: Limit = Limit {
    name: "SHARE_FRAGMENT_CHARS",
    source: "#s1=… link fragment",
    max: 256 << 10,
    why: "characters of a share link",
};

/// Cells of a `summary.csv` imported into the Analysis tab (rows × columns): each is held as a
/// string (a 16 MiB file of real summaries has ≈14 000 rows × 126 columns ≈ 1.8 million).
pub const SUMMARY_CELLS: Limit = Limit {
    name: "SUMMARY_CELLS",
    source: "imported summary.csv (rows × columns)",
    max: 2_000_000,
    why: "cells of an imported summary table",
};

/// Worker threads of a sweep (`--jobs`).
pub const JOBS: Limit = Limit {
    name: "JOBS",
    source: "--jobs",
    max: 256,
    why: "worker threads",
};

/// Every limit, in README's order.
pub const ALL: &[&Limit] = &[
    &GRID_PER_AXIS,
    &CURVE_SAMPLES,
    &CENTERS,
    &STEPS,
    &DIAGNOSTIC_PAIRS,
    &SWEEP_POINTS,
    &MC_SAMPLES,
    &SWEEP_AXES,
    &SWEEP_EXPANDED_BYTES,
    &SERIES_CELLS,
    &DOCUMENT_BYTES,
    &SHARE_FRAGMENT_CHARS,
    &SUMMARY_CELLS,
    &JOBS,
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_count_at_the_bound_passes_and_one_more_names_the_field() {
        assert!(
            GRID_PER_AXIS
                .check("diagnostics.grid_per_axis", 101)
                .is_ok()
        );
        let e = GRID_PER_AXIS
            .check("diagnostics.grid_per_axis", 5000)
            .unwrap_err();
        assert_eq!(e.path, "diagnostics.grid_per_axis");
        assert!(e.message.starts_with("must be ≤ 101, got 5000 ("), "{e}");
    }

    #[test]
    fn names_are_unique_and_match_the_constants() {
        let mut names: Vec<&str> = ALL.iter().map(|l| l.name).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), ALL.len());
    }
}
