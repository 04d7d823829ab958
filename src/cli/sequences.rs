//! `andor` and `connections`.

use super::args::Input;
use super::session::leave;
use super::{answer, print};
use ndbg::report::Connections;
use ndbg::sequences::{settled, Weights};
use ndbg::Result;
use std::process::ExitCode;

pub fn and_or(
    input: &Input,
    allow_disconnected: bool,
    max_nodes: usize,
    weights: Weights,
) -> Result<ExitCode> {
    let l = input.load()?;
    let (g, ndbg) = settled(&l.assembly, l.ndbg, allow_disconnected, max_nodes, weights)?;
    if input.json {
        print::json(&g);
    } else {
        print::and_or(&g);
    }
    leave((ndbg, l.assembly));
    Ok(answer(g.measures.feasible))
}

pub fn connections(input: &Input) -> Result<ExitCode> {
    let l = input.load()?;
    let report = Connections::of(&l.names, &l.ndbg);
    if input.json {
        print::json(&report);
    } else {
        print::connections(&report.connections);
    }
    Ok(ExitCode::SUCCESS)
}
