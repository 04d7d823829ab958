//! One error type for the whole pipeline: every variant names the file or part it is about.

use std::path::PathBuf;

/// Anything that can go wrong between reading input and printing a plan.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error("{path}: {message}")]
    Input { path: PathBuf, message: String },
    #[error("part '{part}': {message}")]
    Part { part: String, message: String },
    #[error(
        "parts '{a}' and '{b}' interpenetrate by {depth:.3e} (tolerance {tolerance:.3e}); if that is CAD interference, --tolerance {suggested:.0e} counts it as contact"
    )]
    Overlap {
        a: String,
        b: String,
        depth: f64,
        tolerance: f64,
        /// The relative tolerance (one significant digit, rounded up) that would
        /// accept this depth.
        suggested: f64,
    },
    #[error("{0}")]
    Usage(String),
}

impl Error {
    pub fn input(path: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        Error::Input {
            path: path.into(),
            message: message.into(),
        }
    }

    pub fn part(part: impl Into<String>, message: impl Into<String>) -> Self {
        Error::Part {
            part: part.into(),
            message: message.into(),
        }
    }
}

pub type Result<T> = std::result::Result<T, Error>;
