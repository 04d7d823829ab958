//! `plan`, `partitions` and `validate`.

use super::args::{Input, MotionArg};
use super::session::leave;
use super::{answer, print};
use ndbg::blocking::Ndbg;
use ndbg::plan::Plan;
use ndbg::report::Validation;
use ndbg::{Error, Result, Strategy};
use std::path::Path;
use std::process::ExitCode;

pub fn plan(input: &Input, strategy: Strategy) -> Result<ExitCode> {
    let (plan, session) = input.load()?.session.plan(strategy)?;
    if input.json {
        print::json(&plan);
    } else {
        print::plan(&plan);
    }
    leave(session);
    Ok(answer(plan.feasible))
}

pub fn partitions(input: &Input, motion: MotionArg) -> Result<ExitCode> {
    let session = input.load_for(motion.motion())?.session;
    let translation = match motion {
        MotionArg::Local => Some(Ndbg::build(&session.assembly, session.assembly.tolerance)?),
        MotionArg::Translation => None,
    };
    let report = session.partitions(translation.as_ref());
    if input.json {
        print::json(&report);
    } else {
        print::partitions(&report);
    }
    leave((session, translation));
    Ok(answer(!report.partitions.is_empty()))
}

/// A plan file as a plan.
fn read_plan(path: &Path) -> Result<Plan> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::input(path, e.to_string()))?;
    serde_json::from_str(&text).map_err(|e| Error::input(path, format!("not a plan: {e}")))
}

pub fn validate(input: &Input, plan: &Path) -> Result<ExitCode> {
    let assembly = input.assembly()?;
    input.announce(&assembly);
    let report = Validation::of(&assembly, &read_plan(plan)?)?;
    if input.json {
        print::json(&report);
    } else {
        print::validation(&report);
    }
    Ok(answer(report.failures.is_empty()))
}

/// `plan` (or the plan made now) drawn over the input into the page `out`; a plan
/// that does not replay clean is drawn with its failures, and exits 2.
pub fn view(input: &Input, plan: Option<&Path>, out: &Path) -> Result<ExitCode> {
    let (plan, assembly) = match plan {
        Some(path) => {
            let assembly = input.assembly()?;
            input.announce(&assembly);
            (read_plan(path)?, assembly)
        }
        None => {
            let (plan, session) = input.load()?.session.plan(Strategy::Single)?;
            (plan, session.assembly)
        }
    };
    let replay = Validation::of(&assembly, &plan)?;
    for f in &replay.failures {
        eprintln!("warning: {f}");
    }
    let page = ndbg::view::html(&assembly, &plan, &replay.failures);
    std::fs::write(out, page).map_err(|e| Error::input(out, e.to_string()))?;
    if !input.quiet {
        eprintln!("wrote {} ({} steps)", out.display(), plan.steps.len());
    }
    Ok(answer(replay.failures.is_empty()))
}
