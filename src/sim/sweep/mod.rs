//! Batch experiments (SPEC §15): one base scenario, a few swept fields, every combination run as a
//! complete scenario of its own.
//!
//! # Sweep file (`schema_version` 1)
//!
//! ```json
//! {
//!   "schema_version": 1,
//!   "name": "cube_size",
//!   "description": "free text",
//!   "base": "../scenarios/sine__rkhs_cube.json",
//!   "overrides": { "horizon_s": 40.0, "rkhs.length_scale": 0.8 },
//!   "axes": [
//!     { "path": "rkhs.cube.n_per_axis", "values": [2, 3, 4, 5, 6, 7], "cube_extent": 0.8 },
//!     { "path": "disturbance.kind", "values": ["sine", "triangle", "square"] },
//!     { "path": "outer_loop.dead_zone", "values": [0.2, 0.05] }
//!   ]
//! }
//! ```
//!
//! * `schema_version` (must be 1), `name`, `base` and `axes` are required; `description` and
//!   `overrides` are optional; unknown fields are an error. `name` is a file-name-safe word
//!   (letters, digits, `_`, `-`, `.`): the CLI writes to `sweep-results/<name>/`.
//! * `base` is a scenario file (SPEC §12), its path relative to the sweep file, or a scenario
//!   object written inline (missing fields take their §14 defaults, as in any scenario file).
//! * `overrides` maps field paths to JSON values and is applied to the base, in the order written,
//!   before the axes.
//! * A field path is dotted, with `[k]` for list elements: `horizon_s`, `rkhs.length_scale`,
//!   `controller.kind`, `outer_loop.q_diag[2]`. It must name a field of the scenario format (see
//!   [`field_path`]). A value replaces the field; an object value naming a block (`"rkhs.cube":
//!   {"n_per_axis": 4}`) is merged into it, fields it does not mention keep their values.
//! * `axes` lists at least one axis, each with at least one value; no two axes may touch the same
//!   field. The points are the cartesian product of the axes' values, the first axis varying
//!   slowest, so `points[i]` of a sweep with axis lengths `(L0, L1, L2)` uses value
//!   `i / (L1·L2)` of axis 0, `(i / L2) mod L1` of axis 1 and `i mod L2` of axis 2.
//! * `cube_extent` (only on the `rkhs.cube.n_per_axis` axis) fixes the extent `E` of the centre
//!   cube: for each `n ≥ 2` the point also sets `rkhs.cube.spacing = E/(n − 1)` (SPEC §7.2, §15:
//!   `E = 0.8`); for `n = 1` the spacing is left as it is.
//!
//! Every point is written into the complete base document and re-parsed with
//! [`Scenario::from_value`](crate::Scenario::from_value), so it obeys every rule of SPEC §12; an invalid point is reported
//! against the axis value (`axes[1].values[2]: …`) or override (`overrides["horizon_s"]: …`) that
//! produced it, followed by the scenario field at fault. A point's scenario `name` becomes
//! `<sweep name>[<index>] <label>` unless `name` itself is an override or an axis.
//!
//! The module is pure (no clock, no threads, no file system): a `base` file path is resolved by a
//! loader the caller gives ([`SweepSpec::from_json_with`]; the native `rkhs_mrac::batch` reads it
//! relative to the sweep file), so the single-threaded web app can expand and run sweeps with
//! [`IncrementalSweep`]; the native batch runner runs the points in parallel.
//!
//! Modules: [`file`] the sweep-file format, [`spec`] the validated sweep, [`expand`] its points,
//! [`blame`] which axis value or override an invalid point comes from, [`summary`] the CSV
//! summary, [`field_path`] the dotted paths, [`incremental`] a sweep run a step budget at a time,
//! [`monte_carlo`] axes drawn from a distribution, [`stats`] statistics over the points.

pub mod blame;
pub mod expand;
pub mod field_path;
pub mod file;
pub mod incremental;
pub mod monte_carlo;
pub mod spec;
pub mod stats;
pub mod summary;

pub use expand::SweepPoint;
pub use field_path::FieldPath;
pub use incremental::{IncrementalSweep, SweepProgress, SweepState};
pub use monte_carlo::{Distribution, SplitMix64};
pub use spec::{SweepAxis, SweepBase, SweepSpec};
pub use summary::{
    METRIC_COLUMNS, STATIC_COLUMNS, SummaryColumn, SummaryRow, summary_csv, summary_header,
    write_summary_csv,
};

use serde_json::Value;

/// The sweep-file format version this module reads and writes.
pub const SCHEMA_VERSION: u32 = 1;

/// Largest number of points a sweep may expand to (a guard against a typo in a value list;
/// [`crate::limits::SWEEP_POINTS`]).
pub const MAX_POINTS: usize = crate::limits::SWEEP_POINTS.max as usize;

/// The only axis that may carry `cube_extent`.
pub const CUBE_N_PATH: &str = "rkhs.cube.n_per_axis";

/// The field `cube_extent` derives from `n` (SPEC §7.2).
pub const CUBE_SPACING_PATH: &str = "rkhs.cube.spacing";

/// The JSON text of a value in a label or CSV cell: strings bare, everything else as JSON.
pub fn value_text(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// A string as a JSON string literal (for paths in error locations: `overrides["horizon_s"]`).
fn quoted(s: &str) -> String {
    Value::String(s.to_owned()).to_string()
}

/// The parsed [`CUBE_SPACING_PATH`].
fn spacing_path() -> Result<FieldPath, String> {
    FieldPath::parse(CUBE_SPACING_PATH)
}
