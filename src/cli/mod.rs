//! The command line, one file per group of commands: [`args`] (what can be asked),
//! [`session`] (loading with progress and notes), the commands, and [`print`] (all
//! human output). Machine output is the library's reports as JSON.

pub mod args;
mod inspect;
mod planning;
mod print;
mod sequences;
mod session;

use args::{Cli, Command};
use ndbg::Result;
use std::process::ExitCode;

/// Exit codes: 0 success/feasible, 1 error (bad input or usage), 2 a negative
/// answer: infeasible plan, nothing separates, or validation failed.
pub fn run(cli: Cli) -> Result<ExitCode> {
    match cli.command {
        Command::Plan { input, strategy } => planning::plan(&input, strategy.into()),
        Command::Partitions { input, motion } => planning::partitions(&input, motion),
        Command::Validate { input, plan } => planning::validate(&input, &plan),
        Command::Andor {
            input,
            allow_disconnected,
            max_nodes,
            weights,
        } => sequences::and_or(&input, allow_disconnected, max_nodes, weights),
        Command::Connections { input } => sequences::connections(&input),
        Command::Pieces { input } => inspect::pieces(&input),
        Command::Blocking { input, directions } => inspect::blocking(&input, &directions),
        Command::Info { input } => inspect::info(&input),
        Command::Bench { inputs } => inspect::bench(&inputs),
    }
}

/// 0 for a positive answer, 2 for a negative one.
fn answer(positive: bool) -> ExitCode {
    ExitCode::from(if positive { 0 } else { 2 })
}
