//! The error of a scenario-shaped document (a scenario, a sweep file): where it is — the field
//! path and, for parsed text, the line and column — and what is wrong, each kept as data.

use std::fmt;

/// A position in a JSON text (1-based line and column, as serde_json counts them).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TextPosition {
    /// Line, from 1.
    pub line: usize,
    /// Column, from 1.
    pub column: usize,
}

/// A document that failed to parse or validate.
///
/// Displayed as `path: message`, followed by ` (line L, column C)` when the error has a text
/// position: `rkhs.length_scale: must be > 0, got -1`,
/// `rkhs.length_scale: invalid type: string "wide", expected f64 (line 1, column 33)`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ScenarioError {
    /// Dotted field path (`rkhs.cube.spacing`, `rkhs.custom.centers[2]`); `.` for the whole
    /// document.
    pub path: String,
    /// What is wrong, in words (`must be > 0, got -1`), without the location.
    pub message: String,
    /// Where in the parsed text, when the error came from parsing one (validation errors and
    /// errors of documents built in memory have none).
    pub position: Option<TextPosition>,
}

impl ScenarioError {
    /// An error at `path`, with no text position.
    pub fn new(path: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            path: path.into(),
            message: message.into(),
            position: None,
        }
    }

    /// The same error at a position of the parsed text.
    #[must_use]
    pub fn at_text(mut self, position: TextPosition) -> Self {
        self.position = Some(position);
        self
    }

    /// The same error without its text position (for a text the user never saw).
    #[must_use]
    pub fn without_position(mut self) -> Self {
        self.position = None;
        self
    }

    /// The same error inside the block `head`: a path `rkhs.length_scale` becomes
    /// `head.rkhs.length_scale`, the whole document `.` becomes `head`.
    #[must_use]
    pub fn within(mut self, head: &str) -> Self {
        self.path = if self.path == "." || self.path.is_empty() {
            head.to_owned()
        } else {
            format!("{head}.{}", self.path)
        };
        self
    }
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.path, self.message)?;
        if let Some(p) = self.position {
            write!(f, " (line {}, column {})", p.line, p.column)?;
        }
        Ok(())
    }
}

impl std::error::Error for ScenarioError {}
