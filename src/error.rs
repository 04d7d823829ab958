//! One error type for the whole pipeline: every variant names the file or part it is about.

use std::path::PathBuf;

/// Anything that can go wrong between reading input and printing a plan.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error("{path}: {message}")]
    Input { path: PathBuf, message: String },
    #[error("part '{part}': {message}")]
    Part { part: String, message: String },
    #[error("{}", overlap_message(a, b, *depth, *tolerance, *suggested, *interference))]
    Overlap {
        a: String,
        b: String,
        /// How deep they interpenetrate (user units).
        depth: f64,
        /// The contact tolerance (user units).
        tolerance: f64,
        /// The relative tolerance that would accept this depth, where the depth is
        /// small enough to be CAD interference.
        suggested: Option<f64>,
        /// The relative `--interference` that would accept it as contact.
        interference: f64,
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

fn overlap_message(
    a: &str,
    b: &str,
    depth: f64,
    tolerance: f64,
    suggested: Option<f64>,
    interference: f64,
) -> String {
    let head =
        format!("parts '{a}' and '{b}' interpenetrate by {depth:.3e} (tolerance {tolerance:.3e})");
    match suggested {
        Some(s) => format!("{head}; if that is CAD interference, --tolerance {s:.0e} counts it as contact"),
        None => format!("{head}: too deep for slight interference, the parts overlap; if the overlap is modelled (a hole the mesh lacks), --interference {interference:.0e} accepts it as contact"),
    }
}

pub type Result<T> = std::result::Result<T, Error>;
