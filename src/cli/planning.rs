//! `plan`, `partitions` and `validate`.

use super::args::{Input, MotionArg};
use super::session::leave;
use super::{answer, print};
use ndbg::blocking::Ndbg;
use ndbg::plan::Plan;
use ndbg::report::Validation;
use ndbg::validate::Failure;
use ndbg::{Assembly, Error, Result, Strategy};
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

/// `plan` (or the plan made now) over the input, and its replay's failures (on
/// stderr as warnings): what `view` and `export` show.
fn shown(input: &Input, plan: Option<&Path>) -> Result<(Plan, Assembly, Vec<Failure>)> {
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
    let failures = Validation::of(&assembly, &plan)?.failures;
    for f in &failures {
        eprintln!("warning: {f}");
    }
    Ok((plan, assembly, failures))
}

/// `bytes` written to `out`; exit 2 when the plan shown does not replay clean.
fn written(
    input: &Input,
    out: &Path,
    bytes: &[u8],
    plan: &Plan,
    failures: &[Failure],
) -> Result<ExitCode> {
    std::fs::write(out, bytes).map_err(|e| Error::input(out, e.to_string()))?;
    if !input.quiet {
        eprintln!("wrote {} ({} steps)", out.display(), plan.steps.len());
    }
    Ok(answer(failures.is_empty()))
}

/// The plan drawn over the input into the page `out`; a plan that does not replay
/// clean is drawn with its failures.
pub fn view(input: &Input, plan: Option<&Path>, out: &Path) -> Result<ExitCode> {
    let (plan, assembly, failures) = shown(input, plan)?;
    let page = ndbg::view::html::page(&assembly, &plan, &failures);
    written(input, out, page.as_bytes(), &plan, &failures)
}

/// The plan's exploded view over the input as binary glTF in `out`.
pub fn export(input: &Input, plan: Option<&Path>, out: &Path) -> Result<ExitCode> {
    let (plan, assembly, failures) = shown(input, plan)?;
    let glb = ndbg::view::gltf::glb(&assembly, &plan)?;
    written(input, out, &glb, &plan, &failures)
}
