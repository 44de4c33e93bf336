//! The shipped results of the Analysis tab's experiments (`assets/analysis/<stem>.csv`, written
//! by `scripts/ship-analysis.sh`), so the tab opens with the thesis's figures instead of empty.
//!
//! The format is `summary.csv` (docs/sweeps.md) pruned to the columns the tab shows — `index`,
//! `label`, one column per axis, `finite`, `nonfinite_at_s`, then the experiment's
//! [`super::Metric::column`]s ([`columns`]) — with the cells exactly as `rkhs-mrac sweep` wrote them
//! (shortest round-trip numbers), after one comment line saying where they come from
//! ([`Provenance`]):
//!
//! ```text
//! # rkhs-mrac sweep sweeps/cube_size.json --jobs 1; horizon_s=40; tool=rkhs-mrac 0.1.0; date=2026-12-18; machine=2-core x86_64
//! index,label,rkhs.cube.n_per_axis,disturbance.kind,outer_loop.dead_zone,finite,nonfinite_at_s,steady_state_error_si,…
//! ```
//!
//! Reading ([`Shipped::from_text`]) checks the file against the experiment's sweep: the header is
//! [`columns`], there is one row per point of `SweepSpec::points()` in order with its index, label
//! and swept values, and the horizon is the points' — a file that no longer matches its sweep is
//! an error shown in the tab, not a plot of other runs. `tests/shipped_analysis.rs` recomputes a
//! sample of the points and compares the numbers.

use super::experiments::{Experiment, Outcome};
use crate::files::summary_csv::{SummaryTable, number};
use crate::sim::csv_text::{Number, quoted};
use crate::sim::sweep::{SweepPoint, value_text};
use std::fmt;

/// The columns of every shipped file between the swept columns and the experiment's metrics.
pub const OUTCOME_COLUMNS: [&str; 2] = ["finite", "nonfinite_at_s"];

/// Where shipped results come from: the comment line of the file.
#[derive(Debug, Clone, PartialEq)]
pub struct Provenance {
    /// The command that computed them (`rkhs-mrac sweep sweeps/<file> --jobs 1`).
    pub command: String,
    /// The horizon of every point [s].
    pub horizon_s: f64,
    /// `rkhs-mrac --version` of the CLI that computed them.
    pub tool: String,
    /// The day they were computed (UTC, `YYYY-MM-DD`).
    pub date: String,
    /// The machine they were computed on (cores, architecture, CPU): the run times are its.
    pub machine: String,
}

impl Provenance {
    /// Reads the comment line (without its `#`): the command, then `key=value` fields separated
    /// by `; `, each of `horizon_s`, `tool`, `date`, `machine` once, no others.
    pub fn parse(line: &str) -> Result<Self, String> {
        let mut parts = line.split("; ");
        let command = parts.next().unwrap_or_default().trim().to_owned();
        if command.is_empty() {
            return Err("the comment line names no command".to_owned());
        }
        let mut fields: [(&str, Option<&str>); 4] = [
            ("horizon_s", None),
            ("tool", None),
            ("date", None),
            ("machine", None),
        ];
        for part in parts {
            let (key, value) = part
                .split_once('=')
                .ok_or_else(|| format!("comment line: `{part}` is not key=value"))?;
            let slot = fields
                .iter_mut()
                .find(|(k, _)| *k == key)
                .ok_or_else(|| format!("comment line: unknown field `{key}`"))?;
            if slot.1.replace(value).is_some() {
                return Err(format!("comment line: `{key}` is given twice"));
            }
        }
        let [horizon, tool, date, machine] =
            fields.map(|(k, v)| v.ok_or_else(|| format!("comment line: `{k}` is missing")));
        let horizon = horizon?;
        let horizon_s = number(horizon).filter(|h| *h > 0.0).ok_or_else(|| {
            format!("comment line: horizon_s must be a number > 0, got `{horizon}`")
        })?;
        Ok(Self {
            command,
            horizon_s,
            tool: tool?.to_owned(),
            date: date?.to_owned(),
            machine: machine?.to_owned(),
        })
    }
}

impl fmt::Display for Provenance {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}; horizon_s={}; tool={}; date={}; machine={}",
            self.command,
            Number(self.horizon_s),
            self.tool,
            self.date,
            self.machine
        )
    }
}

/// The header of an experiment's shipped file, given its sweep's axis paths.
pub fn columns(experiment: Experiment, axis_paths: &[&str]) -> Vec<String> {
    ["index", "label"]
        .iter()
        .chain(axis_paths)
        .chain(&OUTCOME_COLUMNS)
        .map(|s| (*s).to_owned())
        .chain(experiment.metrics().iter().map(|m| m.column().to_owned()))
        .collect()
}

/// The shipped file of `experiment` from the CLI's `summary.csv` of its sweep: the comment line,
/// then [`columns`] of every row, the cells unchanged (`scripts/ship-analysis.sh`). The error
/// names a column the summary lacks.
pub fn shipped_csv(
    experiment: Experiment,
    summary: &SummaryTable,
    provenance: &Provenance,
) -> Result<String, String> {
    let spec = experiment.spec(false).map_err(|e| e.to_string())?;
    let header = columns(experiment, &spec.axis_paths());
    let picked = header
        .iter()
        .map(|name| {
            summary
                .column(name)
                .ok_or_else(|| format!("summary.csv has no column `{name}`"))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let line = |cells: Vec<&str>| cells.into_iter().map(quoted).collect::<Vec<_>>().join(",");
    let mut out = format!("# {provenance}\n");
    out += &line(header.iter().map(String::as_str).collect());
    out.push('\n');
    for row in &summary.rows {
        out += &line(picked.iter().map(|&c| row[c].as_str()).collect());
        out.push('\n');
    }
    Ok(out)
}

/// An experiment's shipped results, read and checked against its sweep.
#[derive(Debug, Clone)]
pub struct Shipped {
    /// Where they come from.
    pub provenance: Provenance,
    /// The sweep's points at the full horizon, in order.
    pub points: Vec<SweepPoint>,
    /// `outcomes[i]` is of `points[i]`; only the experiment's metrics are set.
    pub outcomes: Vec<Outcome>,
    /// The file as read (the cells as stored).
    pub table: SummaryTable,
}

impl Shipped {
    /// The built-in results of `experiment` ([`Experiment::shipped_text`]).
    pub fn load(experiment: Experiment) -> Result<Self, String> {
        Self::from_text(experiment, experiment.shipped_text())
            .map_err(|e| format!("assets/analysis/{}: {e}", experiment.shipped_file()))
    }

    /// Reads `text` as the shipped results of `experiment` (module documentation); the error
    /// names the line, row or column.
    pub fn from_text(experiment: Experiment, text: &str) -> Result<Self, String> {
        let table = SummaryTable::parse(text)?;
        let provenance = match table.comments.as_slice() {
            [line] => Provenance::parse(line)?,
            other => {
                return Err(format!(
                    "needs one comment line before the header, got {}",
                    other.len()
                ));
            }
        };
        let spec = experiment.spec(false).map_err(|e| e.to_string())?;
        let axes = spec.axis_paths();
        let header = columns(experiment, &axes);
        if table.header != header {
            return Err(format!(
                "the header must be `{}`, got `{}`",
                header.join(","),
                table.header.join(",")
            ));
        }
        let points = spec.points().map_err(|e| e.to_string())?;
        if table.rows.len() != points.len() {
            return Err(format!(
                "{} rows, but sweeps/{} has {} points",
                table.rows.len(),
                experiment.sweep_file(),
                points.len()
            ));
        }
        let outcomes = points
            .iter()
            .zip(&table.rows)
            .map(|(p, row)| {
                outcome(experiment, p, row, axes.len(), provenance.horizon_s)
                    .map_err(|e| format!("row {} ({}): {e}", p.index, p.label))
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self {
            provenance,
            points,
            outcomes,
            table,
        })
    }

    /// The stored cell of point `index` in column `name` (as the CLI wrote it).
    pub fn cell(&self, index: usize, name: &str) -> Option<&str> {
        let c = self.table.column(name)?;
        Some(self.table.rows.get(index)?.get(c)?.as_str())
    }
}

/// The outcome of one row, checked against its point: index, label, swept values, horizon.
fn outcome(
    experiment: Experiment,
    point: &SweepPoint,
    row: &[String],
    n_axes: usize,
    horizon_s: f64,
) -> Result<Outcome, String> {
    if row[0] != point.index.to_string() || row[1] != point.label {
        return Err(format!("is `{},{}`: not this point", row[0], row[1]));
    }
    for ((path, value), cell) in point.values.iter().zip(&row[2..]) {
        if *cell != value_text(value) {
            return Err(format!("{path} is `{cell}`, the sweep has {value}"));
        }
    }
    if point.scenario.horizon_s != horizon_s {
        return Err(format!(
            "the point's horizon is {} s, the file's {horizon_s} s",
            point.scenario.horizon_s
        ));
    }
    let cell = |i: usize, name: &str| -> Result<Option<f64>, String> {
        let text = row[i].as_str();
        match number(text) {
            Some(x) => Ok(Some(x)),
            None if text.is_empty() => Ok(None),
            None => Err(format!("{name} is `{text}`, not a number")),
        }
    };
    let at = 2 + n_axes;
    let nonfinite_at = cell(at + 1, OUTCOME_COLUMNS[1])?;
    let diverged_at_s = match (row[at].as_str(), nonfinite_at) {
        ("true", None) => None,
        ("false", Some(t)) => Some(t),
        (finite, t) => {
            return Err(format!(
                "finite is `{finite}` with nonfinite_at_s {t:?}: needs true and empty, or false and a time"
            ));
        }
    };
    let mut out = Outcome {
        diverged_at_s,
        ..Outcome::default()
    };
    for (k, &m) in experiment.metrics().iter().enumerate() {
        out.set(m, cell(at + 2 + k, m.column())?);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn provenance() -> Provenance {
        Provenance {
            command: "rkhs-mrac sweep sweeps/dead_zone.json --jobs 1".to_owned(),
            horizon_s: 40.0,
            tool: "rkhs-mrac 0.1.0".to_owned(),
            date: "2026-12-18".to_owned(),
            machine: "2-core x86_64".to_owned(),
        }
    }

    #[test]
    fn the_provenance_line_reads_back() {
        let p = provenance();
        let line = p.to_string();
        assert_eq!(
            line,
            "rkhs-mrac sweep sweeps/dead_zone.json --jobs 1; horizon_s=40; tool=rkhs-mrac 0.1.0; date=2026-12-18; machine=2-core x86_64"
        );
        assert_eq!(Provenance::parse(&line), Ok(p));
        let e = Provenance::parse("x; horizon_s=40; tool=t; date=d").unwrap_err();
        assert_eq!(e, "comment line: `machine` is missing");
        let e = Provenance::parse("x; horizon_s=-1; tool=t; date=d; machine=m").unwrap_err();
        assert!(e.contains("horizon_s must be a number > 0"), "{e}");
        let e = Provenance::parse("x; horizon_s=1; horizon_s=1").unwrap_err();
        assert_eq!(e, "comment line: `horizon_s` is given twice");
    }

    /// Every built-in file reads and matches its sweep (the numbers are checked by
    /// tests/shipped_analysis.rs).
    #[test]
    fn every_experiment_has_shipped_results() {
        for e in Experiment::ALL {
            let s = Shipped::load(e).unwrap_or_else(|err| panic!("{err}"));
            assert_eq!(s.points.len(), s.outcomes.len());
            assert!(s.provenance.command.contains(e.sweep_file()), "{e:?}");
            assert!(!super::super::experiments::curves(e, &s.points, &s.outcomes).is_empty());
        }
    }

    /// A shipped file that does not match its sweep is refused with the place named.
    #[test]
    fn a_file_that_does_not_match_its_sweep_is_refused() {
        let e = Experiment::DeadZone;
        let text = e.shipped_text();
        let check = |edited: String, want: &str| {
            let err = Shipped::from_text(e, &edited).unwrap_err();
            assert!(err.contains(want), "{err}");
        };
        let mut lines: Vec<&str> = text.lines().collect();
        lines.pop();
        check(
            lines.join("\n"),
            "44 rows, but sweeps/dead_zone.json has 45 points",
        );
        check(
            text.replacen("mrac,disturbance.kind=sine", "mrac,disturbance.kind=x", 1),
            "row 0",
        );
        check(
            text.replacen("horizon_s=40", "horizon_s=10", 1),
            "horizon is 40 s",
        );
        check(text.replacen(",true,,", ",yes,,", 1), "finite is `yes`");
        check(text.replacen("finite,", "finit,", 1), "the header must be");
        check(
            text.lines().skip(1).collect::<Vec<_>>().join("\n"),
            "one comment line",
        );
    }

    /// Pruning a summary keeps the named columns, cells unchanged.
    #[test]
    fn pruning_keeps_the_cells_as_written() {
        let e = Experiment::DeadZone;
        let shipped = Shipped::load(e).unwrap();
        // A summary with an extra column in front and the shipped columns in another order.
        let mut header = vec!["extra".to_owned()];
        header.extend(shipped.table.header.iter().rev().cloned());
        let rows = shipped
            .table
            .rows
            .iter()
            .map(|r| {
                std::iter::once("1".to_owned())
                    .chain(r.iter().rev().cloned())
                    .collect()
            })
            .collect();
        let summary = SummaryTable {
            comments: vec![],
            header,
            rows,
        };
        let text = shipped_csv(e, &summary, &shipped.provenance).unwrap();
        assert_eq!(text, e.shipped_text());
        let mut missing = summary.clone();
        missing.header[1] = "other".to_owned();
        let err = shipped_csv(e, &missing, &shipped.provenance).unwrap_err();
        assert!(err.contains("no column"), "{err}");
    }
}
