//! `plan`, `partitions` and `validate`.

use super::args::{Input, MotionArg};
use super::session::leave;
use super::{answer, print};
use ndbg::blocking::Ndbg;
use ndbg::plan::{MotionKind, Motions, Plan};
use ndbg::report::Validation;
use ndbg::validate::Failure;
use ndbg::variation::answer::{plan as toleranced_plan, sample, Draw, Guarantee};
use ndbg::variation::instance::{instance as instance_at, values_from_user, Draws};
use ndbg::variation::Toleranced;
use ndbg::{view, Error, PartSet, Result, Session, Strategy};
use std::path::Path;
use std::process::ExitCode;
use std::sync::Arc;

pub fn plan(input: &Input, strategy: Strategy, motions: Motions, draw: Draw) -> Result<ExitCode> {
    let (assembly, load_s) = input.loaded()?;
    if motions.any() && (assembly.variation.is_some() || input.ndbg.is_some()) {
        return Err(Error::Usage(
            "--two-step and --turn plan the loaded geometry only: an input with tolerances takes neither (plan an instance of it)".into(),
        ));
    }
    if let (Some(strong), None) = (Toleranced::strong(&assembly), input.ndbg) {
        let strong = input
            .built(assembly.clone(), load_s, Arc::new(strong))
            .map(|l| l.session);
        let answer = toleranced_plan(&assembly, strong, strategy, draw)?;
        if input.json {
            print::json(&answer);
        } else {
            print::toleranced_plan(&answer);
        }
        return Ok(super::answer(
            answer.guarantee == Guarantee::Guaranteed && answer.sampled.clean(),
        ));
    }
    let motion = input.translation(&assembly)?;
    let (plan, session) = input
        .built(assembly, load_s, motion)?
        .session
        .plan(strategy, motions)?;
    if input.json {
        print::json(&plan);
    } else {
        print::plan(&plan);
    }
    leave(session);
    Ok(answer(plan.feasible))
}

pub fn partitions(input: &Input, motion: MotionArg, turn: bool) -> Result<ExitCode> {
    if turn && motion != MotionArg::Local {
        return Err(Error::Usage(
            "--turn gives infinitesimal twists: it goes with --motion local".into(),
        ));
    }
    let session = input.load_with(motion)?.session;
    let translation = match motion {
        MotionArg::Local => Some(Ndbg::build(&session.assembly, session.assembly.tolerance)?),
        MotionArg::Translation => None,
    };
    let mut report = session.partitions(translation.as_ref());
    if turn {
        report.turns = Some(session.turn_partitions());
    }
    if input.json {
        print::json(&report);
    } else {
        print::partitions(&report);
    }
    leave((session, translation));
    Ok(answer(!report.partitions.is_empty()))
}

/// One instance of the toleranced input written into `out`.
pub fn instance(
    input: &Input,
    params: Option<&Path>,
    random: Option<u64>,
    out: &Path,
) -> Result<ExitCode> {
    let assembly = input.assembly()?;
    input.announce(&assembly);
    let Some(v) = &assembly.variation else {
        return Err(Error::input(
            &input.input,
            "the input has no tolerances (a \"tolerances\" key)",
        ));
    };
    let values = match (params, random) {
        (Some(path), _) => {
            let text =
                std::fs::read_to_string(path).map_err(|e| Error::input(path, e.to_string()))?;
            let user: Vec<f64> = serde_json::from_str(&text)
                .map_err(|e| Error::input(path, format!("expected a JSON list of numbers: {e}")))?;
            values_from_user(&assembly, v, &user).map_err(|m| Error::input(path, m))?
        }
        (None, Some(seed)) => Draws::new(seed).values(v),
        (None, None) => return Err(Error::Usage("give --params FILE or --random SEED".into())),
    };
    let one = instance_at(&assembly, v, &values)?;
    let written = ndbg::io::write_assembly(&one, out)?;
    if input.json {
        let user: Vec<f64> = values
            .iter()
            .map(|&x| assembly.tolerance.to_user(x))
            .collect();
        print::json(&serde_json::json!({"input": written, "values": user}));
    } else if !input.quiet {
        eprintln!("wrote {}", written.display());
    }
    Ok(answer(true))
}

/// A plan file as a plan.
fn read_plan(path: &Path) -> Result<Plan> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::input(path, e.to_string()))?;
    serde_json::from_str(&text).map_err(|e| Error::input(path, format!("not a plan: {e}")))
}

pub fn validate(input: &Input, plan_path: &Path, draw: Draw) -> Result<ExitCode> {
    let assembly = input.assembly()?;
    input.announce(&assembly);
    let plan = read_plan(plan_path)?;
    let report = match (&plan.instance, &assembly.variation) {
        // A plan for one instance of a toleranced product replays on that instance.
        (Some(values), Some(v)) => {
            let values = values_from_user(&assembly, v, values)
                .map_err(|m| Error::input(plan_path, format!("\"instance\": {m}")))?;
            Validation::of(&instance_at(&assembly, v, &values)?, &plan)?
        }
        (Some(_), None) => return Err(Error::input(
            plan_path,
            "the plan is for an instance of a toleranced product, but the input has no tolerances",
        )),
        // A plan for every instance replays on drawn ones too.
        (None, Some(v)) => Validation {
            sampled: Some(sample(&assembly, v, &plan, draw)?),
            ..Validation::of(&assembly, &plan)?
        },
        (None, None) => Validation::of(&assembly, &plan)?,
    };
    if input.json {
        print::json(&report);
    } else {
        print::validation(&report);
    }
    Ok(answer(report.clean()))
}

/// `plan` (or the plan made now, with the further `motions` asked for) over the input with
/// its NDBG, and its replay's failures (on stderr as warnings): what `view` and
/// `export` show.
fn shown(
    input: &Input,
    plan: Option<&Path>,
    motions: Motions,
) -> Result<(Plan, Session, Vec<Failure>)> {
    let session = input.load()?.session;
    let (plan, session) = match plan {
        Some(path) => (read_plan(path)?, session),
        None => session.plan(Strategy::Single, motions)?,
    };
    let failures = Validation::of(&session.assembly, &plan)?.failures;
    for f in &failures {
        eprintln!("warning: {f}");
    }
    Ok((plan, session, failures))
}

/// `bytes` written to `out`.
fn write(input: &Input, out: &Path, bytes: &[u8], what: &str) -> Result<()> {
    std::fs::write(out, bytes).map_err(|e| Error::input(out, e.to_string()))?;
    if !input.quiet {
        eprintln!("wrote {} ({what})", out.display());
    }
    Ok(())
}

/// The plan drawn over the input into the page `out` (a plan that does not replay
/// clean is drawn with its failures, and exits 2), and the sphere of directions of
/// `moving` (default: the first step's) into `svg`.
pub fn view(
    input: &Input,
    (plan, motions): (Option<&Path>, Motions),
    out: Option<&Path>,
    svg: Option<&Path>,
    moving: &[String],
) -> Result<ExitCode> {
    let (plan, session, failures) = shown(input, plan, motions)?;
    let a = &session.assembly;
    if let Some(svg) = svg {
        let (moving, within, marked) = match plan.steps.first() {
            _ if !moving.is_empty() => (
                view::part_set(a, moving)?,
                PartSet::full(a.parts.len()),
                None,
            ),
            Some(step) => (
                view::part_set(a, &step.moving)?,
                view::part_set(a, &step.from)?,
                (step.motion == MotionKind::Translate).then(|| step.direction.into()),
            ),
            None => {
                return Err(Error::Usage(
                    "the plan has no step: name the parts to draw with --moving".into(),
                ))
            }
        };
        let names: Vec<&str> = moving
            .iter()
            .map(|p| a.parts[p as usize].name.as_str())
            .collect();
        let title = format!("where {} can leave", names.join(", "));
        let picture = view::sphere::svg(&session.ndbg, a.planar, &moving, &within, marked, &title);
        write(input, svg, picture.as_bytes(), "sphere of directions")?;
    }
    if let Some(out) = out {
        let spheres = view::step_spheres(&session.ndbg, a, &plan)?;
        let page = view::html::page(a, &plan, &failures, &spheres);
        write(
            input,
            out,
            page.as_bytes(),
            &format!("{} steps", plan.steps.len()),
        )?;
    }
    leave(session);
    Ok(answer(failures.is_empty()))
}

/// The plan's exploded view over the input as binary glTF in `out`.
pub fn export(
    input: &Input,
    plan: Option<&Path>,
    motions: Motions,
    out: &Path,
) -> Result<ExitCode> {
    let (plan, session, failures) = shown(input, plan, motions)?;
    let glb = view::gltf::glb(&session.assembly, &plan)?;
    write(input, out, &glb, &format!("{} steps", plan.steps.len()))?;
    leave(session);
    Ok(answer(failures.is_empty()))
}
