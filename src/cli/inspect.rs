//! `pieces`, `blocking` and `info`: what ndbg sees and how fast.

use super::args::Input;
use super::print;
use super::session::{leave, planned};
use ndbg::report::{Blocking, Info, Pieces, Seconds};
use ndbg::validate::unit_direction;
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
    let report = dirs
        .iter()
        .enumerate()
        .map(|(k, d)| {
            let unit = unit_direction(*d).ok_or_else(|| {
                let [x, y, z] = d;
                let problem = format!(
                    "direction {} [{x}, {y}, {z}] is not a finite non-zero vector",
                    k + 1
                );
                Error::input(directions, problem)
            })?;
            Ok(Blocking::at(&l.names, &l.ndbg, unit))
        })
        .collect::<Result<Vec<_>>>()?;
    print::json(&report);
    Ok(ExitCode::SUCCESS)
}

pub fn info(input: &Input) -> Result<ExitCode> {
    let t = Instant::now();
    let (plan, l) = input.load()?.settle(planned(Strategy::Single))?;
    let planned_s = t.elapsed().as_secs_f64();
    let replayed = ndbg::validate::replay(&l.assembly, &plan)?.is_empty();
    let seconds = Seconds {
        load: l.load_s,
        ndbg: l.ndbg_s,
        plan: planned_s - l.load_s - l.ndbg_s,
        replay: t.elapsed().as_secs_f64() - planned_s,
    };
    let report = Info::of(&l.assembly, &l.ndbg, plan.feasible, replayed, seconds);
    if input.json {
        print::json(&report);
    } else {
        print::info(&report);
    }
    leave(l);
    Ok(ExitCode::SUCCESS)
}
