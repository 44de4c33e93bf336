//! The time series CSV of the app's runs: every run's recorded samples side by side, joined on
//! the sample time. The columns of one run are the core's ([`crate::sim::series`]); this module
//! only prefixes them with the run's id and joins the runs.

use crate::sim::sample::Sample;
use crate::sim::series;
use crate::workbench::{Run, RunId};
use std::fmt::Write as _;

/// The quantities written for each run, defined once in the core.
pub use crate::sim::series::{Column, RUN_COLUMNS};

/// The header of [`series_csv`]: `t_s`, then `<run id>__<column>` for every run and
/// [`RUN_COLUMNS`] entry (`mrac__e_norm`, `rkhs_cube__r_x_m`, …).
pub fn series_columns(runs: &[Run]) -> Vec<String> {
    let mut names = vec!["t_s".to_owned()];
    for run in runs {
        let prefix = column_prefix(&run.id());
        names.extend(RUN_COLUMNS.iter().map(|c| format!("{prefix}__{}", c.name)));
    }
    names
}

/// A run's id as a column-name prefix: letters, digits and `_` (a label's other characters become
/// `_`), so the header needs no quoting. A plain run's id is its controller's JSON name.
fn column_prefix(id: &RunId) -> String {
    id.as_str()
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect()
}

/// The downsampled histories of `runs` as one CSV table: the header line first, then one row
/// per sample time, oldest first; comma separated, nothing quoted (names and numbers only).
///
/// Design: the runs are joined on the exact sample time `t_s`. Every run of a workbench
/// integrates the same `dt_s` grid from its own `t = 0` and its history keeps the same steps, so
/// in the usual case every row is complete and there is one row per sample. When the histories
/// do not align — a run diverged earlier, or was restarted and has a finer stride than the others
/// — the table has a row for every time any run sampled, and a run without a sample at that time
/// leaves its cells empty (a plain reader sees empty fields, a dataframe reader missing values).
/// One shape for every case keeps the columns the same for every reader.
///
/// Numbers are written in Rust's shortest round-trip form, so they parse back to the identical
/// `f64`.
pub fn series_csv(runs: &[Run]) -> String {
    let histories: Vec<&[Sample]> = runs.iter().map(|r| r.sim.samples()).collect();
    let rows: usize = histories.iter().map(|h| h.len()).max().unwrap_or(0);
    let mut out = String::with_capacity((rows + 1) * (1 + runs.len() * RUN_COLUMNS.len()) * 12);
    out.push_str(&series_columns(runs).join(","));
    out.push('\n');
    let mut next = vec![0usize; histories.len()];
    loop {
        let t = histories
            .iter()
            .zip(&next)
            .filter_map(|(h, &i)| h.get(i).map(|s| s.t_s))
            .min_by(f64::total_cmp);
        let Some(t) = t else { break };
        // Writing to a String cannot fail.
        let _ = write!(out, "{t}");
        for (h, i) in histories.iter().zip(next.iter_mut()) {
            match h.get(*i) {
                Some(s) if s.t_s.total_cmp(&t).is_eq() => {
                    series::write_run_cells(&mut out, s);
                    *i += 1;
                }
                _ => out.extend(std::iter::repeat_n(',', RUN_COLUMNS.len())),
            }
        }
        out.push('\n');
    }
    out
}
