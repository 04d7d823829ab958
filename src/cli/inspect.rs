//! `pieces`, `blocking`, `info` and `bench`: what ndbg sees and how fast.

use super::args::Input;
use super::print;
use super::session::planned;
use ndbg::report::{Blocking, Info, Pieces, Seconds};
use ndbg::validate::unit_direction;
use ndbg::{Error, Result, Strategy};
use std::path::{Path, PathBuf};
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
    let seconds = Seconds {
        load: l.load_s,
        ndbg: l.ndbg_s,
        plan: t.elapsed().as_secs_f64() - l.load_s - l.ndbg_s,
    };
    let report = Info::of(&l.assembly, &l.ndbg, plan.feasible, seconds);
    if input.json {
        print::json(&report);
    } else {
        print::info(&report);
    }
    Ok(ExitCode::SUCCESS)
}

/// One table over several inputs: `ndbg info` for each in its own process (so that
/// peak memory is per model).
pub fn bench(inputs: &[PathBuf]) -> Result<ExitCode> {
    if inputs.is_empty() {
        return Err(Error::Usage("bench needs at least one input".into()));
    }
    let exe = std::env::current_exe().map_err(|e| Error::Usage(e.to_string()))?;
    let mut failed = 0;
    println!(
        "{:<36} {:>6} {:>6} {:>8} {:>8} {:>9} {:>9} {:>9} {:>8}",
        "model", "parts", "pieces", "tris", "cells", "load s", "ndbg s", "plan s", "peak MiB"
    );
    for input in inputs {
        let out = std::process::Command::new(&exe)
            .args(["info", "--json", "--quiet"])
            .arg(input)
            .output()
            .map_err(|e| Error::Usage(e.to_string()))?;
        let Ok(v) = serde_json::from_slice::<serde_json::Value>(&out.stdout) else {
            failed += 1;
            let stderr = String::from_utf8_lossy(&out.stderr);
            let message = stderr.trim();
            println!(
                "{:<36} error: {}",
                input.display(),
                message.strip_prefix("error: ").unwrap_or(message)
            );
            continue;
        };
        let number = |k: &str| v[k].as_u64().unwrap_or(0);
        let c = &v["cells"];
        let cells: u64 = ["vertices", "edges", "faces"]
            .iter()
            .map(|k| c[k].as_u64().unwrap_or(0))
            .sum();
        let t = &v["seconds"];
        let seconds = |k: &str| t[k].as_f64().unwrap_or(f64::NAN);
        println!(
            "{:<36} {:>6} {:>6} {:>8} {:>8} {:>9.4} {:>9.4} {:>9.4} {:>8.0}",
            v["name"].as_str().unwrap_or_default(),
            number("parts"),
            number("pieces"),
            number("triangles"),
            cells,
            seconds("load"),
            seconds("ndbg"),
            seconds("plan"),
            v["peak_rss_mib"].as_f64().unwrap_or(f64::NAN)
        );
    }
    if failed == inputs.len() {
        return Err(Error::Usage(format!(
            "every one of the {} inputs failed",
            inputs.len()
        )));
    }
    Ok(ExitCode::SUCCESS)
}
