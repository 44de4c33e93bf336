//! Writing the output directory's files atomically: a killed run or a full disk never leaves a
//! half-written file under a final name.

use super::BatchError;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// Writes `contents` to `path` through a temporary file in the same directory
/// (`.<name>.tmp-<pid>`), flushed to disk and then renamed over `path`: readers see the old file
/// or the new one, never a part. The process id keeps concurrent shards writing the same
/// `sweep.json` into a shared directory apart; within a process, files have different names.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<(), BatchError> {
    write_atomic_with(path, |out| out.write_all(contents))
}

/// [`write_atomic`] of what `write` streams (a large summary is not held in memory).
pub fn write_atomic_with(
    path: &Path,
    write: impl FnOnce(&mut BufWriter<File>) -> std::io::Result<()>,
) -> Result<(), BatchError> {
    let temp = temp_path(path);
    let written = File::create(&temp).and_then(|f| {
        let mut out = BufWriter::new(f);
        write(&mut out)?;
        out.into_inner().map_err(|e| e.into_error())?.sync_all()
    });
    if let Err(e) = written.and_then(|()| std::fs::rename(&temp, path)) {
        let _ = std::fs::remove_file(&temp);
        return Err(io_error(path, &e));
    }
    Ok(())
}

/// Whether a file name is one of [`write_atomic`]'s temporary files (left by a killed run).
pub fn is_temp_name(name: &str) -> bool {
    name.starts_with('.') && name.contains(".tmp-")
}

fn temp_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.tmp-{}", process_id()))
}

/// The process id (native), which keeps concurrent shards' temporary files apart.
#[cfg(not(target_arch = "wasm32"))]
fn process_id() -> u32 {
    std::process::id()
}

/// WASI has no process ids (`std::process::id` panics there): one fixed name, so two WASI shards
/// must not write into the same directory at the same time.
#[cfg(target_arch = "wasm32")]
fn process_id() -> u32 {
    0
}

/// A [`BatchError::Io`] for `path`.
pub fn io_error(path: &Path, e: &std::io::Error) -> BatchError {
    BatchError::Io {
        path: path.to_owned(),
        message: e.to_string(),
    }
}
