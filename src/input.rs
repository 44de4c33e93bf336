//! Reading a scenario or sweep document from a file or standard input (native only), bounded by
//! [`limits::DOCUMENT_BYTES`] before it is held in memory: a file or pipe longer than that is
//! refused after reading one byte more than the bound, whatever its real size.

use crate::sim::limits;
use std::io::Read;
use std::path::Path;

/// Whether `path` is `-`, which names standard input (or output) on the command line.
pub fn is_stdio(path: &Path) -> bool {
    path.as_os_str() == "-"
}

/// How a source is named in messages and results: `stdin` for `-`, otherwise the path.
pub fn source_name(path: &Path) -> String {
    if is_stdio(path) {
        "stdin".to_owned()
    } else {
        path.display().to_string()
    }
}

/// The text of `path` (`-`: standard input), at most [`limits::DOCUMENT_BYTES`] of UTF-8; the
/// error says what went wrong, with the source's name.
pub fn read_document(path: &Path) -> Result<String, String> {
    let name = source_name(path);
    if is_stdio(path) {
        read_bounded(std::io::stdin().lock(), &name)
    } else {
        let file = std::fs::File::open(path).map_err(|e| format!("cannot read {name}: {e}"))?;
        read_bounded(file, &name)
    }
}

/// Reads at most [`limits::DOCUMENT_BYTES`] + 1 bytes of `source`; more is an error.
pub fn read_bounded(source: impl Read, name: &str) -> Result<String, String> {
    let max = limits::DOCUMENT_BYTES.max;
    let mut bytes = Vec::new();
    source
        .take(max.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|e| format!("cannot read {name}: {e}"))?;
    if bytes.len() as u64 > max {
        return Err(format!(
            "{name}: {}",
            limits::DOCUMENT_BYTES
                .refusal(bytes.len() as u64)
                .replacen("got", "got at least", 1)
        ));
    }
    String::from_utf8(bytes).map_err(|e| format!("{name}: not UTF-8 text ({e})"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_source_longer_than_the_bound_is_refused_without_reading_it_all() {
        // An endless source: only the bound plus one byte is ever read.
        let endless = std::io::repeat(b' ');
        let e = read_bounded(endless, "pipe").unwrap_err();
        assert!(
            e.starts_with("pipe: must be ≤ 16777216, got at least 16777217"),
            "{e}"
        );
        assert_eq!(read_bounded(&b"{}"[..], "x").as_deref(), Ok("{}"));
        assert!(
            read_bounded(&[0xff, 0xfe][..], "x")
                .unwrap_err()
                .contains("UTF-8")
        );
    }

    #[test]
    fn dash_names_standard_input() {
        assert!(is_stdio(Path::new("-")));
        assert!(!is_stdio(Path::new("./-")));
        assert_eq!(source_name(Path::new("-")), "stdin");
    }
}
