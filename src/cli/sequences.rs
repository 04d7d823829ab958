//! `andor` and `connections`.

use super::args::{Input, MotionArg};
use super::session::leave;
use super::{answer, print};
use ndbg::sequences::Weights;
use ndbg::Result;
use std::process::ExitCode;

pub fn and_or(
    input: &Input,
    motion: MotionArg,
    allow_disconnected: bool,
    max_nodes: usize,
    weights: Weights,
) -> Result<ExitCode> {
    let session = input.load_with(motion)?.session;
    let (g, session) = session.and_or(allow_disconnected, max_nodes, weights)?;
    if input.json {
        print::json(&g);
    } else {
        if motion == MotionArg::Local {
            println!(
                "for infinitesimal translations: candidate plans, each step only locally free"
            );
        }
        print::and_or(&g);
    }
    leave(session);
    Ok(answer(g.measures.feasible))
}

pub fn connections(input: &Input) -> Result<ExitCode> {
    let report = input.load()?.session.connections();
    if input.json {
        print::json(&report);
    } else {
        print::connections(&report.connections);
    }
    Ok(ExitCode::SUCCESS)
}
