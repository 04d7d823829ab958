//! `pieces`, `blocking` and `info`: what ndbg sees and how fast.

use super::args::Input;
use super::print;
use super::session::{leave, Loaded};
use ndbg::plan::Motions;
use ndbg::report::{Info, PartAxis, Pieces, Seconds};
use ndbg::{Error, Result, Strategy};
use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;

pub fn pieces(input: &Input) -> Result<ExitCode> {
    print::json(&Pieces::of(&input.assembly()?));
    Ok(ExitCode::SUCCESS)
}

pub fn blocking(input: &Input, directions: &Path) -> Result<ExitCode> {
    let l = input.load()?;
    let text =
        std::fs::read_to_string(directions).map_err(|e| Error::input(directions, e.to_string()))?;
    let dirs: Vec<[f64; 3]> = serde_json::from_str(&text)
        .map_err(|e| Error::input(directions, format!("expected [[x,y,z], ...]: {e}")))?;
    let report = l.session.blocking(&dirs).map_err(|k| {
        let [x, y, z] = dirs[k];
        let problem = format!(
            "direction {} [{x}, {y}, {z}] is not a finite non-zero vector",
            k + 1
        );
        Error::input(directions, problem)
    })?;
    print::json(&report);
    Ok(ExitCode::SUCCESS)
}

/// The fingers of a prismatic form-closure grasp of order 1; exit 2 where they do
/// not hold everything.
pub fn grasp(input: &Input) -> Result<ExitCode> {
    let (assembly, _) = input.loaded()?;
    let report = ndbg::plan::grasp(&assembly, &assembly.part_names(), &assembly.part_volumes())?;
    if input.json {
        print::json(&report);
    } else {
        print::grasp(&report);
    }
    Ok(super::answer(report.complete))
}

pub fn info(input: &Input, search_two_step: bool, axes: bool) -> Result<ExitCode> {
    let t = Instant::now();
    let Loaded {
        session,
        load_s,
        ndbg_s,
    } = input.load()?;
    let (plan, session) = session.plan(Strategy::Single, Default::default())?;
    let planned_s = t.elapsed().as_secs_f64();
    let replayed = ndbg::validate::replay(&session.assembly, &plan)?.is_empty();
    let seconds = Seconds {
        load: load_s,
        ndbg: ndbg_s,
        plan: planned_s - load_s - ndbg_s,
        replay: t.elapsed().as_secs_f64() - planned_s,
    };
    // Where single translations leave it stuck, two per step may not (§6's
    // 2-prismatic instructions): a plan found, and replayed clean, is the witness.
    let (prismatic, session) = if plan.feasible {
        (Some(Some(1)), session)
    } else if !search_two_step {
        (None, session)
    } else {
        let two_step = Motions {
            two_step: true,
            turn: false,
        };
        let (two, session) = session.plan(Strategy::Single, two_step)?;
        let clean = two.feasible && ndbg::validate::replay(&session.assembly, &two)?.is_empty();
        (Some(clean.then_some(2)), session)
    };
    let mut report = Info::of(
        &session.assembly,
        &session.ndbg,
        plan.feasible,
        replayed,
        prismatic,
        seconds,
    );
    report.axes = axes.then(|| PartAxis::all(&session.assembly));
    if input.json {
        print::json(&report);
    } else {
        print::info(&report);
    }
    leave(session);
    Ok(ExitCode::SUCCESS)
}
