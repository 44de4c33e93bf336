//! `rkhs-mrac run`: one scenario to the end, the result JSON, optionally the series CSV streamed
//! row by row (SPEC §12, §13).

use super::output::{Output, classify};
use super::{Failure, RunArgs};
use crate::input::{is_stdio, read_document, source_name};
use crate::sim::sample::PendingFlags;
use crate::sim::series::{self, RunColumns, SeriesWriter};
use crate::sim::{RunResult, Scenario, limits, run_while};
use std::ops::ControlFlow;
use std::path::Path;
use std::time::Instant;

/// Runs `a.scenario` (or the built-in default) and writes what was asked for.
pub(super) fn run(a: &RunArgs) -> Result<(), Failure> {
    let (scenario, file) = match &a.scenario {
        Some(path) => (load_scenario(path)?, scenario_file(path)),
        None => (Scenario::default(), "builtin:default".to_owned()),
    };
    let result_to_stdout = a.out.as_deref().is_none_or(is_stdio);
    if result_to_stdout && a.series.as_deref().is_some_and(is_stdio) {
        return Err(Failure::Usage {
            message: "--series - and the result JSON cannot both go to stdout: give --out FILE"
                .to_owned(),
            command: "run",
        });
    }
    let mut series = match &a.series {
        Some(path) => Some(open_series(path, &scenario, a.series_every)?),
        None => None,
    };
    let origin = Instant::now();
    let clock = || origin.elapsed().as_secs_f64();
    let mut pending = PendingFlags::default();
    let mut write_failure = None;
    let result = run_while(scenario, &file, clock, |sim| {
        let Some(writer) = series.as_mut() else {
            return ControlFlow::Continue(());
        };
        if sim.step_index().is_multiple_of(a.series_every) {
            let row = pending.stamp(sim.sample());
            if let Err(e) = writer.sample(&row) {
                write_failure = Some(writer.get_ref().failure(&e));
                return ControlFlow::Break(());
            }
        } else {
            pending.absorb(PendingFlags::of_signals(sim.signals()));
        }
        ControlFlow::Continue(())
    })
    .map_err(|e| Failure::Invalid(format!("{file}: {e}")))?;
    if let Some(failure) = write_failure {
        return Err(failure);
    }
    if let Some(writer) = series {
        let name = writer.get_ref().name().to_owned();
        writer.finish().map_err(|e| classify(&name, &e))?;
    }
    match result {
        Some(result) => write_result(&result, a.out.as_deref()),
        None => Err(Failure::Invalid(format!("{file}: the run was stopped"))),
    }
}

/// Reads and validates a scenario file (`-`: stdin); errors name the file and the field.
pub fn load_scenario(path: &Path) -> Result<Scenario, Failure> {
    let text = read_document(path).map_err(Failure::Invalid)?;
    Scenario::from_json(&text).map_err(|e| Failure::Invalid(format!("{}: {e}", source_name(path))))
}

/// The `scenario_file` field: the path as given, without a leading `./` (`stdin` for `-`).
fn scenario_file(path: &Path) -> String {
    if is_stdio(path) {
        return source_name(path);
    }
    path.strip_prefix("./")
        .unwrap_or(path)
        .display()
        .to_string()
}

/// Opens the series destination and writes its comment line and header, after checking that the
/// table stays within [`limits::SERIES_CELLS`].
fn open_series(
    path: &Path,
    scenario: &Scenario,
    every: u64,
) -> Result<SeriesWriter<Output>, Failure> {
    let rows = scenario.n_steps() / every.max(1) + 1;
    let columns = series::columns().count() as u64;
    let cells = rows.saturating_mul(columns);
    if cells > limits::SERIES_CELLS.max {
        return Err(Failure::Invalid(format!(
            "--series-every: {rows} rows × {columns} columns = {cells} cells; {}",
            limits::SERIES_CELLS.refusal(cells)
        )));
    }
    let out = Output::create(path)?;
    let name = out.name().to_owned();
    let run = RunColumns {
        label: scenario.controller.kind.as_str(),
        stride: every,
    };
    SeriesWriter::new(out, &scenario.name, scenario.dt_s, &[run]).map_err(|e| classify(&name, &e))
}

/// The result JSON (pretty, with a final line break) to `--out` or stdout.
fn write_result(result: &RunResult, out: Option<&Path>) -> Result<(), Failure> {
    let mut output = match out {
        Some(path) => Output::create(path)?,
        None => Output::stdout(),
    };
    serde_json::to_writer_pretty(&mut output, result).map_err(|e| match e.io_error_kind() {
        Some(kind) => output.failure(&std::io::Error::from(kind)),
        None => Failure::Invalid(format!("cannot write the result: {e}")),
    })?;
    output.put(b"\n")?;
    output.finish()
}
