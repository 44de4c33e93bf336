//! Where the command line's output goes: data to standard output or a file through a checked,
//! buffered writer; messages to standard error ([`note`]).
//!
//! Rust ignores `SIGPIPE`, so writing to a closed pipe (`rkhs-mrac run … --series - | head -1`)
//! returns `BrokenPipe` — and `print!` would panic on it. Every byte of data goes through
//! [`Output`] instead, and a `BrokenPipe` (on stdout, or on a path that is a pipe such as
//! `/dev/stdout`) becomes [`Failure::Closed`]: the reader has what it wanted, the program ends
//! quietly with status 0. Messages never fail the
//! program: a closed standard error only loses them.

use super::Failure;
use crate::input::{is_stdio, source_name};
use std::fs::File;
use std::io::{self, BufWriter, ErrorKind, Stdout, Write};
use std::path::Path;

/// Writes a message line to standard error; a closed standard error is ignored.
pub fn note(message: &str) {
    let mut err = io::stderr().lock();
    let _ = err.write_all(message.as_bytes());
    let _ = err.write_all(b"\n");
    let _ = err.flush();
}

/// What a write error means: the reader of a pipe went away ([`Failure::Closed`]) — standard
/// output, or a path that is a pipe (`--series /dev/stdout | head`) — or the destination `name`
/// cannot be written. A broken pipe ends the reader's interest wherever it happens, as `SIGPIPE`
/// would have it.
pub fn classify(name: &str, e: &io::Error) -> Failure {
    if e.kind() == ErrorKind::BrokenPipe {
        Failure::Closed
    } else {
        Failure::Invalid(format!("cannot write {name}: {e}"))
    }
}

enum Sink {
    Stdout(BufWriter<Stdout>),
    File(BufWriter<File>),
}

/// A destination of data: standard output or a file, buffered; errors name the destination.
pub struct Output {
    name: String,
    sink: Sink,
}

impl Output {
    /// Standard output.
    pub fn stdout() -> Self {
        Self {
            name: "stdout".to_owned(),
            sink: Sink::Stdout(BufWriter::with_capacity(1 << 16, io::stdout())),
        }
    }

    /// `path`, created or truncated (`-`: standard output).
    pub fn create(path: &Path) -> Result<Self, Failure> {
        if is_stdio(path) {
            return Ok(Self::stdout());
        }
        let name = source_name(path);
        let file = File::create(path)
            .map_err(|e| Failure::Invalid(format!("cannot write {name}: {e}")))?;
        Ok(Self {
            name,
            sink: Sink::File(BufWriter::with_capacity(1 << 16, file)),
        })
    }

    /// Whether this is standard output.
    pub fn is_stdout(&self) -> bool {
        matches!(self.sink, Sink::Stdout(_))
    }

    /// What a write error means here (see [`classify`]).
    pub fn failure(&self, e: &io::Error) -> Failure {
        classify(&self.name, e)
    }

    /// The destination's name in messages (`stdout`, a path).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Writes all of `bytes`, classifying a failure.
    pub fn put(&mut self, bytes: &[u8]) -> Result<(), Failure> {
        self.write_all(bytes).map_err(|e| self.failure(&e))
    }

    /// Flushes everything written, classifying a failure.
    pub fn finish(mut self) -> Result<(), Failure> {
        self.flush().map_err(|e| self.failure(&e))
    }
}

impl Write for Output {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        match &mut self.sink {
            Sink::Stdout(w) => w.write(buf),
            Sink::File(w) => w.write(buf),
        }
    }

    fn flush(&mut self) -> io::Result<()> {
        match &mut self.sink {
            Sink::Stdout(w) => w.flush(),
            Sink::File(w) => w.flush(),
        }
    }
}

/// `rows` (the header first) as text columns left-aligned to their widest cell (in characters),
/// two spaces apart, one line per row, no trailing spaces: the CLI's tables on a terminal.
pub fn aligned_columns(rows: &[Vec<String>]) -> String {
    let n_columns = rows.iter().map(Vec::len).max().unwrap_or(0);
    let widths: Vec<usize> = (0..n_columns)
        .map(|c| {
            let width = |r: &Vec<String>| r.get(c).map_or(0, |cell| cell.chars().count());
            rows.iter().map(width).max().unwrap_or(0)
        })
        .collect();
    rows.iter()
        .map(|r| {
            let cells: Vec<String> = r
                .iter()
                .zip(&widths)
                .map(|(cell, w)| format!("{cell:<w$}"))
                .collect();
            cells.join("  ").trim_end().to_owned() + "\n"
        })
        .collect()
}
