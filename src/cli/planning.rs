//! `plan`, `partitions` and `validate`.

use super::args::{Input, MotionArg};
use super::session::{leave, planned};
use super::{answer, print};
use ndbg::blocking::Ndbg;
use ndbg::plan::{Context, Plan};
use ndbg::report::{Partitions, Validation};
use ndbg::{Error, Result, Strategy};
use std::path::Path;
use std::process::ExitCode;

pub fn plan(input: &Input, strategy: Strategy) -> Result<ExitCode> {
    let (plan, loaded) = input.load()?.settle(planned(strategy))?;
    if input.json {
        print::json(&plan);
    } else {
        print::plan(&plan);
    }
    leave(loaded);
    Ok(answer(plan.feasible))
}

pub fn partitions(input: &Input, motion: MotionArg) -> Result<ExitCode> {
    let loaded = input.load_for(motion.motion())?;
    let translation = match motion {
        MotionArg::Local => Some(Ndbg::build(&loaded.assembly, loaded.assembly.tolerance)?),
        MotionArg::Translation => None,
    };
    let global = translation
        .as_ref()
        .map(|g| Context::new(g, &loaded.names, loaded.weights()));
    let report = Partitions::of(&loaded.context(), global.as_ref());
    if input.json {
        print::json(&report);
    } else {
        print::partitions(&report);
    }
    leave((loaded, translation));
    Ok(answer(!report.partitions.is_empty()))
}

pub fn validate(input: &Input, plan: &Path) -> Result<ExitCode> {
    let assembly = input.assembly()?;
    input.announce(&assembly);
    let text = std::fs::read_to_string(plan).map_err(|e| Error::input(plan, e.to_string()))?;
    let parsed: Plan =
        serde_json::from_str(&text).map_err(|e| Error::input(plan, format!("not a plan: {e}")))?;
    let report = Validation {
        steps: parsed.steps.len(),
        failures: ndbg::validate::replay(&assembly, &parsed)?,
    };
    if input.json {
        print::json(&report);
    } else {
        print::validation(&report);
    }
    Ok(answer(report.failures.is_empty()))
}
