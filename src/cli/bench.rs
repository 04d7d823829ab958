//! `bench`: one line per assembly over whole datasets, and a summary — what a user
//! runs over a folder of exports to see what ndbg makes of them, and how fast.

use super::args::{checked_time_limit, Bench};
use super::print;
use indicatif::{ProgressBar, ProgressStyle};
use ndbg::io::{extension, folder_entries, is_mesh_file};
use ndbg::{Error, Result};
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::collections::BTreeMap;
use std::io::{IsTerminal, Read};
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode, Stdio};
use std::time::{Duration, Instant};

/// What became of one assembly.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// Every part comes apart.
    Planned,
    /// A plan, ending in subassemblies no translation splits.
    Stuck,
    /// Refused: parts interpenetrate deeper than the tolerance.
    Overlap,
    /// Refused for its input: a file, a part's geometry, an option.
    Error,
    /// No answer within the time limit.
    Timeout,
}

impl Outcome {
    pub fn name(self) -> &'static str {
        match self {
            Outcome::Planned => "planned",
            Outcome::Stuck => "stuck",
            Outcome::Overlap => "overlap",
            Outcome::Error => "error",
            Outcome::Timeout => "timeout",
        }
    }
}

/// One assembly's run.
#[derive(Serialize, Deserialize)]
pub struct Record {
    /// The assembly's name in the table: its path within the folder it came from, or
    /// the input as given.
    pub name: String,
    pub input: PathBuf,
    pub outcome: Outcome,
    /// Every part got its convex pieces (the run got past loading).
    pub intake_passed: bool,
    /// Wall-clock seconds of the whole run.
    pub seconds: f64,
    /// Why there is no plan (the error's message).
    pub message: Option<String>,
    /// `ndbg info --json`'s report, for a run that answered.
    pub info: Option<Value>,
}

/// Counts over every assembly.
#[derive(Serialize)]
pub struct Summary {
    pub assemblies: usize,
    pub intake_passed: usize,
    pub outcomes: BTreeMap<Outcome, usize>,
    /// Of the runs with a plan (planned or stuck), how many replayed clean.
    pub replayed: usize,
    pub median_seconds: f64,
    /// Parts per intake mode, over the runs that answered.
    pub intake: BTreeMap<String, usize>,
    /// Repairs (kinds of change, each a note) over those parts.
    pub repairs: u64,
}

#[derive(Serialize)]
struct Report<'a> {
    assemblies: &'a [Record],
    summary: Summary,
}

pub fn bench(b: &Bench) -> Result<ExitCode> {
    let limit = checked_time_limit(b.time_limit)?;
    let inputs = b
        .inputs
        .iter()
        .map(|i| assemblies(i))
        .collect::<Result<Vec<_>>>()?
        .concat();
    if inputs.is_empty() {
        return Err(Error::Usage("bench needs at least one input".into()));
    }
    let exe = std::env::current_exe().map_err(|e| Error::Usage(e.to_string()))?;
    if b.jobs == 0 {
        return Err(Error::Usage("--jobs must be at least 1".into()));
    }
    let mut records = match &b.out {
        Some(out) => recorded(out)?,
        None => Vec::new(),
    };
    let done: std::collections::HashSet<PathBuf> =
        records.iter().map(|r| r.input.clone()).collect();
    let todo: Vec<&(String, PathBuf)> = inputs.iter().filter(|(_, i)| !done.contains(i)).collect();
    if b.list {
        for (name, input) in &todo {
            if b.json {
                println!("{}", serde_json::json!({"name": name, "input": input}));
            } else {
                println!("{name:<28} {}", input.display());
            }
        }
        return Ok(ExitCode::SUCCESS);
    }
    if !b.json {
        println!(
            "{:<28} {:>5} {:>6} {:>7} {:>6} {:<22} {:>4} {:<8} {:<6} {:>7} {:>7} {:>7} {:>7}",
            "assembly",
            "parts",
            "pieces",
            "tris",
            "cells",
            "intake",
            "rep",
            "result",
            "replay",
            "load s",
            "ndbg s",
            "plan s",
            "MiB"
        );
    }
    let mut log = match &b.out {
        Some(out) => Some(
            std::fs::OpenOptions::new()
                .create(true)
                .append(true)
                .open(out)
                .map_err(|e| Error::input(out, e.to_string()))?,
        ),
        None => None,
    };
    if !b.json {
        for r in &records {
            println!("{}", line(r));
        }
    }
    let bar = progress(todo.len());
    let next = std::sync::atomic::AtomicUsize::new(0);
    let (send, receive) = std::sync::mpsc::channel();
    std::thread::scope(|scope| -> Result<()> {
        for _ in 0..b.jobs.min(todo.len()) {
            let (send, next, todo, exe) = (send.clone(), &next, &todo, &exe);
            scope.spawn(move || loop {
                let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let Some((name, input)) = todo.get(k) else {
                    break;
                };
                if send.send(run(exe, name, input, limit, &b.options)).is_err() {
                    break;
                }
            });
        }
        drop(send);
        for record in receive {
            let record = record?;
            if let (Some(file), Some(out)) = (log.as_mut(), &b.out) {
                let mut text = serde_json::to_string(&record).expect("records serialize");
                text.push('\n');
                std::io::Write::write_all(file, text.as_bytes())
                    .map_err(|e| Error::input(out, e.to_string()))?;
            }
            bar.suspend(|| {
                if !b.json {
                    println!("{}", line(&record));
                }
            });
            bar.inc(1);
            records.push(record);
        }
        Ok(())
    })?;
    bar.finish_and_clear();
    // The table and report in the order of the inputs.
    let order: BTreeMap<&Path, usize> = inputs
        .iter()
        .enumerate()
        .map(|(k, (_, i))| (i.as_path(), k))
        .collect();
    records.sort_by_key(|r| order.get(r.input.as_path()).copied().unwrap_or(usize::MAX));
    let summary = summarise(&records);
    if b.json {
        print::json(&Report {
            assemblies: &records,
            summary,
        });
    } else {
        print::bench_summary(&summary);
    }
    if records.iter().all(|r| r.outcome == Outcome::Error) {
        return Err(Error::Usage(format!(
            "every one of the {} inputs failed",
            records.len()
        )));
    }
    Ok(ExitCode::SUCCESS)
}

/// Assemblies done and their rate on stderr, on a terminal only.
fn progress(n: usize) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(n as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "{bar:30} {pos}/{len} assemblies, {per_sec}, {elapsed} (eta {eta})",
        )
        .expect("valid template"),
    );
    bar
}

/// The records of an earlier run in `out` (none if it does not exist yet). An
/// unfinished last line (a run stopped while writing it) is cut off, with a note:
/// its assembly runs again.
fn recorded(out: &Path) -> Result<Vec<Record>> {
    let mut text = match std::fs::read_to_string(out) {
        Ok(text) => text,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(Error::input(out, e.to_string())),
    };
    if !text.is_empty() && !text.ends_with('\n') {
        let complete = text.rfind('\n').map_or(0, |k| k + 1);
        text.truncate(complete);
        std::fs::OpenOptions::new()
            .write(true)
            .open(out)
            .and_then(|f| f.set_len(complete as u64))
            .map_err(|e| Error::input(out, e.to_string()))?;
        eprintln!(
            "note: {}: cut off an unfinished last line (its assembly runs again)",
            out.display()
        );
    }
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(k, l)| {
            serde_json::from_str(l).map_err(|e| {
                Error::input(
                    out,
                    format!("line {}: not a record of ndbg bench: {e}", k + 1),
                )
            })
        })
        .collect()
}

/// The assemblies an input stands for, named: itself, or for a folder holding no
/// mesh file, each assembly in it (a sub-folder — its `assembly.json` if it has
/// one — and each .urdf and .json file), in name order.
fn assemblies(input: &Path) -> Result<Vec<(String, PathBuf)>> {
    let itself = vec![(input.display().to_string(), input.to_path_buf())];
    if !input.is_dir() || folder_entries(input)?.iter().any(|p| is_mesh_file(p)) {
        return Ok(itself);
    }
    let found: Vec<(String, PathBuf)> = folder_entries(input)?
        .into_iter()
        .filter_map(|p| {
            let name = p.file_name()?.to_string_lossy().into_owned();
            if p.is_dir() {
                let manifest = p.join("assembly.json");
                Some((name, if manifest.is_file() { manifest } else { p }))
            } else {
                matches!(extension(&p).as_deref(), Some("urdf" | "json")).then_some((name, p))
            }
        })
        .collect();
    // A folder with nothing to read is one input, whose run says so.
    Ok(if found.is_empty() { itself } else { found })
}

/// `ndbg info --json` on one input in a process of its own, stopped by its own
/// `--time-limit` (and killed a while after, should it not stop).
fn run(exe: &Path, name: &str, input: &Path, limit: f64, options: &[String]) -> Result<Record> {
    let start = Instant::now();
    let mut child = Command::new(exe)
        .args([
            "info",
            "--json",
            "--quiet",
            "--time-limit",
            &limit.to_string(),
        ])
        .arg(input)
        .args(options)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| Error::Usage(format!("cannot run {}: {e}", exe.display())))?;
    let drain = |pipe: Option<Box<dyn Read + Send>>| {
        std::thread::spawn(move || {
            let mut text = String::new();
            if let Some(mut p) = pipe {
                let _ = p.read_to_string(&mut text);
            }
            text
        })
    };
    let stdout = drain(child.stdout.take().map(|p| Box::new(p) as _));
    let stderr = drain(child.stderr.take().map(|p| Box::new(p) as _));
    let backstop = Duration::from_secs_f64(limit + 30.0);
    let killed = loop {
        if child
            .try_wait()
            .map_err(|e| Error::Usage(e.to_string()))?
            .is_some()
        {
            break false;
        }
        if start.elapsed() > backstop {
            let _ = child.kill();
            let _ = child.wait();
            break true;
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    let seconds = start.elapsed().as_secs_f64();
    let stdout = stdout.join().unwrap_or_default();
    let stderr = stderr.join().unwrap_or_default();
    let value: Option<Value> = serde_json::from_str(&stdout).ok();
    let record = |outcome, intake_passed, message: Option<String>, info| Record {
        name: name.to_string(),
        input: input.to_path_buf(),
        outcome,
        intake_passed,
        seconds,
        message,
        info,
    };
    if killed {
        let message = format!("killed after {seconds:.0} s: the time limit did not stop it");
        return Ok(record(Outcome::Timeout, false, Some(message), None));
    }
    Ok(match value {
        Some(v) if v.get("error").is_some() => {
            let e = &v["error"];
            let message = e["message"].as_str().map(str::to_string);
            match e["kind"].as_str() {
                Some("overlap") => record(Outcome::Overlap, true, message, None),
                Some("time_limit") => {
                    let loaded = e["phase"].as_str() != Some("loading");
                    record(Outcome::Timeout, loaded, message, None)
                }
                _ => record(Outcome::Error, false, message, None),
            }
        }
        Some(v) => {
            let outcome = if v["feasible"].as_bool() == Some(true) {
                Outcome::Planned
            } else {
                Outcome::Stuck
            };
            record(outcome, true, None, Some(v))
        }
        // No report at all: a crash, or an error before the options were read.
        None => {
            let message = stderr.trim();
            let message = message.strip_prefix("error: ").unwrap_or(message);
            record(Outcome::Error, false, Some(message.to_string()), None)
        }
    })
}

/// A run's line of the table.
fn line(r: &Record) -> String {
    let name = &r.name;
    let Some(v) = &r.info else {
        return format!(
            "{name:<28} {:<8} {:.2} s: {}",
            r.outcome.name(),
            r.seconds,
            r.message.as_deref().unwrap_or("")
        );
    };
    let number = |k: &str| v[k].as_u64().unwrap_or(0);
    let c = &v["cells"];
    let cells: u64 = ["vertices", "edges", "faces"]
        .iter()
        .map(|k| c[k].as_u64().unwrap_or(0))
        .sum();
    let t = &v["seconds"];
    let seconds = |k: &str| t[k].as_f64().unwrap_or(f64::NAN);
    let (modes, repairs) = intake_of(v);
    let modes = print::tally(modes);
    format!(
        "{name:<28} {:>5} {:>6} {:>7} {:>6} {:<22} {:>4} {:<8} {:<6} {:>7.3} {:>7.3} {:>7.3} {:>7.0}",
        number("parts"),
        number("pieces"),
        number("triangles"),
        cells,
        modes,
        repairs,
        r.outcome.name(),
        if v["replayed"].as_bool() == Some(true) {
            "ok"
        } else {
            "FAILED"
        },
        seconds("load"),
        seconds("ndbg"),
        seconds("plan"),
        v["peak_rss_mib"].as_f64().unwrap_or(f64::NAN)
    )
}

/// Parts per intake mode, and the repairs, of one report.
fn intake_of(v: &Value) -> (BTreeMap<String, usize>, u64) {
    let mut modes = BTreeMap::new();
    let mut repairs = 0;
    for p in v["intake"].as_array().into_iter().flatten() {
        *modes
            .entry(p["intake"].as_str().unwrap_or("?").to_string())
            .or_default() += 1;
        repairs += p["repairs"].as_u64().unwrap_or(0);
    }
    (modes, repairs)
}

fn summarise(records: &[Record]) -> Summary {
    let mut outcomes = BTreeMap::new();
    let mut intake = BTreeMap::new();
    let mut repairs = 0;
    for r in records {
        *outcomes.entry(r.outcome).or_default() += 1;
        if let Some(v) = &r.info {
            let (modes, fixed) = intake_of(v);
            for (m, n) in modes {
                *intake.entry(m).or_default() += n;
            }
            repairs += fixed;
        }
    }
    let mut seconds: Vec<f64> = records.iter().map(|r| r.seconds).collect();
    seconds.sort_by(f64::total_cmp);
    let median_seconds = match seconds.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => seconds[n / 2],
        n => (seconds[n / 2 - 1] + seconds[n / 2]) / 2.0,
    };
    Summary {
        assemblies: records.len(),
        intake_passed: records.iter().filter(|r| r.intake_passed).count(),
        outcomes,
        replayed: records
            .iter()
            .filter(|r| {
                r.info
                    .as_ref()
                    .is_some_and(|v| v["replayed"].as_bool() == Some(true))
            })
            .count(),
        median_seconds,
        intake,
        repairs,
    }
}
