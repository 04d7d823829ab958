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

pub fn validate(input: &Input, plan: &Path) -> Result<ExitCode> {
    let assembly = input.assembly()?;
    input.announce(&assembly);
    let text = std::fs::read_to_string(plan).map_err(|e| Error::input(plan, e.to_string()))?;
    let parsed: Plan =
        serde_json::from_str(&text).map_err(|e| Error::input(plan, format!("not a plan: {e}")))?;
    let report = Validation::of(&assembly, &parsed)?;
    if input.json {
        print::json(&report);
    } else {
        print::validation(&report);
    }
    Ok(answer(report.failures.is_empty()))
}
