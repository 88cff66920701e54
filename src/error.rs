//! The crate's error type: what went wrong, where (file and JSON path), and what was expected.
//!
//! Bad input ([`Error::Spec`], [`Error::Json`], [`Error::Input`]) maps to exit code 2 in the binary;
//! a physically impossible request ([`Error::Physics`]) maps to exit code 1.

use std::path::PathBuf;

/// Everything that can go wrong in keel.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// A file is not valid JSON.
    #[error("{file}: malformed JSON at line {line}, column {column}: {reason}")]
    Json {
        /// The file.
        file: String,
        /// Line of the error (1-based).
        line: usize,
        /// Column of the error (1-based).
        column: usize,
        /// What the parser expected.
        reason: String,
    },
    /// A field of a spec or scene is missing, of the wrong type, or out of range.
    #[error("{file}: {path}: {reason}")]
    Spec {
        /// The file (or `<memory>` for specs built in code).
        file: String,
        /// JSON path of the field, e.g. `structure.hull.halfBreadths.table[3]`.
        path: String,
        /// What was expected and what was found.
        reason: String,
    },
    /// A command-line value or API argument is out of range.
    #[error("{what}: {reason}")]
    Input {
        /// The argument, e.g. `--draft`.
        what: String,
        /// What was expected.
        reason: String,
    },
    /// The request is valid but has no physical answer (a ship too heavy to float, GMt <= 0).
    #[error("{0}")]
    Physics(String),
    /// A simulation diverged or a run failed.
    #[error("{0}")]
    Simulation(String),
    /// A run was stopped by a signal (Ctrl-C, SIGTERM) at this simulated time, s.
    #[error("interrupted at t = {0:.3} s")]
    Interrupted(f64),
    /// A batch (a sweep) was stopped by a signal; what it says is how far it got.
    #[error("interrupted: {0}")]
    BatchInterrupted(String),
    /// A plot or CSV could not be produced.
    #[error("{what}: {reason}")]
    Output {
        /// The output, e.g. a file name.
        what: String,
        /// The reason.
        reason: String,
    },
}

impl Error {
    /// Builds a [`Error::Spec`].
    pub fn spec(file: &str, path: impl Into<String>, reason: impl Into<String>) -> Self {
        Error::Spec {
            file: file.to_string(),
            path: path.into(),
            reason: reason.into(),
        }
    }

    /// Builds an [`Error::Input`].
    pub fn input(what: impl Into<String>, reason: impl Into<String>) -> Self {
        Error::Input {
            what: what.into(),
            reason: reason.into(),
        }
    }

    /// The process exit code this error should give: 2 for bad input, 1 otherwise.
    pub fn exit_code(&self) -> u8 {
        match self {
            Error::Json { .. } | Error::Spec { .. } | Error::Input { .. } => 2,
            Error::Io { .. } => 2,
            Error::Physics(_) | Error::Simulation(_) | Error::Output { .. } => 1,
            Error::Interrupted(_) | Error::BatchInterrupted(_) => 130,
        }
    }
}

/// The crate's result type.
pub type Result<T> = std::result::Result<T, Error>;

/// A number as a message shows it: as written for ordinary magnitudes, in exponent form for
/// tiny and huge ones (`5e-324`, where `{}` spells out 330 digits).
pub fn shown(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-4..1e15).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}
