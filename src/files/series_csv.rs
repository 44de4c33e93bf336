//! The time series CSV of the app's runs: every run's recorded samples side by side, joined on
//! the sample time. The format — comment line, columns, numbers — is the core's
//! ([`crate::sim::series`]), written by the same writer as `rkhs-mrac run --series`; this module
//! only names each run's columns (its id) and hands the histories over.

use crate::sim::sample::Sample;
use crate::sim::series::{self, RunColumns};
use crate::workbench::{Run, RunId};

/// The quantities written for each run, defined once in the core.
pub use crate::sim::series::{Column, RUN_COLUMNS};

/// The header of [`series_csv`]: `t_s`, then `<run id>__<column>` for every run and
/// [`RUN_COLUMNS`] entry (`mrac__e_norm`, `rkhs_cube__r_x_m`, …) — the bare column names when one
/// run is shown, exactly as `rkhs-mrac run --series` writes them ([`series::header_names`]).
pub fn series_columns(runs: &[Run]) -> Vec<String> {
    let prefixes = column_prefixes(runs);
    series::header_names(&run_columns(runs, &prefixes))
}

/// A run's id as a column-name prefix: letters, digits and `_` (a label's other characters become
/// `_`), so the header needs no quoting. A plain run's id is its controller's JSON name.
fn column_prefix(id: &RunId) -> String {
    id.as_str()
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect()
}

fn column_prefixes(runs: &[Run]) -> Vec<String> {
    runs.iter().map(|r| column_prefix(&r.id())).collect()
}

/// Each run's column prefix and the stride of its history.
fn run_columns<'a>(runs: &[Run], prefixes: &'a [String]) -> Vec<RunColumns<'a>> {
    runs.iter()
        .zip(prefixes)
        .map(|(r, label)| RunColumns {
            label,
            stride: r.sim.history().map_or(1, |h| h.stride()),
        })
        .collect()
}

/// The downsampled histories of `runs` as one CSV table, written by the core's series writer
/// ([`series::write_joined`]): the same comment line, header and numbers as
/// `rkhs-mrac run --series` of the same run at the same stride.
///
/// Design: the runs are joined on the exact sample time `t_s`. Every run of a workbench
/// integrates the same `dt_s` grid from its own `t = 0` and its history keeps the same steps, so
/// in the usual case every row is complete. When the histories do not align — a run diverged
/// earlier, or was restarted and has a finer stride than the others — the table has a row for
/// every time any run sampled, and a run without a sample at that time leaves its cells empty.
/// The history is bounded (`DEFAULT_CAPACITY` samples per run), so the table is built in memory
/// for the file dialog or the browser download.
pub fn series_csv(runs: &[Run]) -> String {
    let prefixes = column_prefixes(runs);
    let columns = run_columns(runs, &prefixes);
    let tables: Vec<(RunColumns<'_>, &[Sample])> = columns
        .iter()
        .zip(runs)
        .map(|(c, r)| (*c, r.sim.samples()))
        .collect();
    let (name, dt_s) = runs.first().map_or(("", 0.0), |r| {
        (r.sim.scenario().name.as_str(), r.sim.dt_s())
    });
    // Writing to a Vec cannot fail.
    let bytes = series::write_joined(Vec::new(), name, dt_s, &tables).unwrap_or_default();
    String::from_utf8_lossy(&bytes).into_owned()
}
