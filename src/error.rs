//! One error type for the whole pipeline: every variant names the file or part it is about.

use crate::model::{show_length, Units};
use std::path::PathBuf;

/// Anything that can go wrong between reading input and printing a plan.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error("{path}: {message}")]
    Input { path: PathBuf, message: String },
    #[error("part '{part}': {message}")]
    Part { part: String, message: String },
    #[error("{}", overlap_message(overlaps, *tolerance, *units, *suggested, *interference))]
    Overlap {
        /// Every part pair found interpenetrating, with its deepest overlap, deepest
        /// first.
        overlaps: Vec<Overlap>,
        /// The contact tolerance (user units).
        tolerance: f64,
        /// The user's unit, when known.
        units: Option<Units>,
        /// The relative tolerance that accepts every overlap, where each is slight
        /// enough to be CAD interference.
        suggested: Option<f64>,
        /// The relative `--interference` that accepts every overlap as contact.
        interference: f64,
    },
    #[error("{0}")]
    Usage(String),
    /// `--time-limit` ran out: no answer, and which phase was running on what.
    #[error(
        "no answer within the time limit of {seconds} s (stopped in phase '{phase}': {detail})"
    )]
    TimeLimit {
        seconds: f64,
        /// `loading`, `blocking` or `answering`.
        phase: String,
        detail: String,
    },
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

    /// What kind of problem it is, for machine output: `input` (a file),
    /// `part` (a part's geometry), `overlap` (parts interpenetrate), `usage` or
    /// `time_limit`.
    pub fn kind(&self) -> &'static str {
        match self {
            Error::Input { .. } => "input",
            Error::Part { .. } => "part",
            Error::Overlap { .. } => "overlap",
            Error::Usage(_) => "usage",
            Error::TimeLimit { .. } => "time_limit",
        }
    }
}

/// Two parts interpenetrating, and how deep (user units).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Overlap {
    pub parts: [String; 2],
    pub depth: f64,
}

fn overlap_message(
    overlaps: &[Overlap],
    tolerance: f64,
    units: Option<Units>,
    suggested: Option<f64>,
    interference: f64,
) -> String {
    let pair = |o: &Overlap, verb: &str| {
        let [a, b] = &o.parts;
        format!("'{a}' and '{b}' {verb}by {}", show_length(o.depth, units))
    };
    let mut head = format!(
        "parts {} (tolerance {})",
        pair(&overlaps[0], "interpenetrate "),
        show_length(tolerance, units)
    );
    if overlaps.len() > 1 {
        const SHOWN: usize = 4;
        let others: Vec<String> = overlaps[1..]
            .iter()
            .take(SHOWN)
            .map(|o| pair(o, ""))
            .collect();
        let more = overlaps.len() - 1 - others.len();
        head += &format!(
            ", and {} more part pair{} ({}{})",
            overlaps.len() - 1,
            if overlaps.len() == 2 { "" } else { "s" },
            others.join(", "),
            if more > 0 {
                format!(", {more} more")
            } else {
                String::new()
            }
        );
    }
    match suggested {
        Some(s) => format!("{head}; if that is CAD interference, --tolerance {s:.0e} counts every one as contact"),
        None => format!("{head}: too deep for slight interference, the parts overlap; if the overlap is modelled (a hole the mesh lacks), --interference {interference:.0e} accepts every one as contact"),
    }
}

pub type Result<T> = std::result::Result<T, Error>;
