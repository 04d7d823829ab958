//! The command line, one file per group of commands: [`args`] (what can be asked),
//! [`session`] (loading with progress and notes), the commands, and [`print`] (all
//! human output). Machine output is the library's reports as JSON.

pub mod args;
mod bench;
mod inspect;
mod planning;
mod print;
mod sequences;
mod session;

use args::{Cli, Command};
use ndbg::{Error, Result};
use std::process::ExitCode;

/// Exit codes: 0 success/feasible, 1 error (bad input or usage), 2 a negative
/// answer: infeasible plan, nothing separates, or validation failed; 3 no answer
/// within `--time-limit`.
pub fn run(cli: Cli) -> Result<ExitCode> {
    if let Some(input) = cli.command.input() {
        if let Some(seconds) = input.time_limit()? {
            session::stop_after(seconds, input.json);
        }
    }
    match cli.command {
        Command::Plan {
            input,
            strategy,
            motions,
            draw,
        } => planning::plan(&input, strategy.into(), motions.into(), draw.into()),
        Command::Instance {
            input,
            params,
            random,
            out,
        } => planning::instance(&input, params.as_deref(), random, &out),
        Command::Partitions {
            input,
            motion,
            turn,
        } => planning::partitions(&input, motion, turn),
        Command::Validate { input, plan, draw } => planning::validate(&input, &plan, draw.into()),
        Command::Andor {
            input,
            motion,
            allow_disconnected,
            max_nodes,
            weights,
        } => sequences::and_or(&input, motion, allow_disconnected, max_nodes, weights),
        Command::Connections { input } => sequences::connections(&input),
        Command::Pieces { input } => inspect::pieces(&input),
        Command::Blocking { input, directions } => inspect::blocking(&input, &directions),
        Command::View {
            input,
            plan,
            motions,
            out,
            svg,
            moving,
        } => planning::view(
            &input,
            (plan.as_deref(), motions.into()),
            out.as_deref(),
            svg.as_deref(),
            &moving,
        ),
        Command::Export {
            input,
            plan,
            motions,
            gltf,
        } => planning::export(&input, plan.as_deref(), motions.into(), &gltf),
        Command::Info {
            input,
            prismatic,
            axes,
        } => inspect::info(&input, prismatic, axes),
        Command::Grasp { input } => inspect::grasp(&input),
        Command::Bench(options) => bench::bench(&options),
    }
}

/// An error on stderr, and with `--json` also on stdout as
/// `{"error": {"kind": ..., "message": ...}}`: a time limit adds its `phase`, an
/// overlap every part pair with its depth and what accepts them all.
pub fn print_error(e: &Error, json: bool) {
    eprintln!("error: {e}");
    if !json {
        return;
    }
    let mut error = serde_json::json!({"kind": e.kind(), "message": e.to_string()});
    match e {
        Error::TimeLimit { phase, .. } => error["phase"] = phase.as_str().into(),
        Error::Overlap {
            overlaps,
            suggested,
            interference,
            ..
        } => {
            error["overlaps"] = serde_json::json!(overlaps);
            error["accepted_by"] =
                serde_json::json!({"tolerance": suggested, "interference": interference});
        }
        _ => {}
    }
    print::json(&serde_json::json!({ "error": error }));
}

/// 1 for an error, 3 when the time limit stopped the command.
pub fn exit_code(e: &Error) -> u8 {
    match e {
        Error::TimeLimit { .. } => 3,
        _ => 1,
    }
}

/// 0 for a positive answer, 2 for a negative one.
fn answer(positive: bool) -> ExitCode {
    ExitCode::from(if positive { 0 } else { 2 })
}
