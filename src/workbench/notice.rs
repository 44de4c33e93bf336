//! The message the workbench leaves for the user about the last change.

/// How serious a notice is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Level {
    /// Something happened as asked, with a side effect worth knowing (a restart).
    Info,
    /// The change was refused or adjusted.
    Warning,
}

/// A message for the user about the last change.
#[derive(Debug, Clone, PartialEq)]
pub struct Notice {
    /// Severity.
    pub level: Level,
    /// What happened, in words.
    pub text: String,
}

impl Notice {
    /// An information.
    pub fn info(text: impl Into<String>) -> Self {
        Self {
            level: Level::Info,
            text: text.into(),
        }
    }

    /// A warning.
    pub fn warning(text: impl Into<String>) -> Self {
        Self {
            level: Level::Warning,
            text: text.into(),
        }
    }
}
