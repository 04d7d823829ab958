//! The `ndbg` command line: a thin layer over the library.

use clap::{Args, Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use ndbg::geom::{Assembly, DEFAULT_RELATIVE_TOLERANCE};
use ndbg::io::{load, LoadOptions};
use ndbg::ndbg::{CellKind, Ndbg, Pairs};
use ndbg::plan::{self, Context, Plan, Strategy};
use ndbg::precedence::Precedence;
use parry3d_f64::glamx::{DQuat, EulerRot};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

#[derive(Parser)]
#[command(
    name = "ndbg",
    version,
    about = "Assembly planning with non-directional blocking graphs"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// A complete disassembly plan (read backwards: an assembly sequence).
    Plan {
        #[command(flatten)]
        input: Input,
        /// How to choose among the splits of a subassembly.
        #[arg(long, value_enum, default_value_t = Strategy::Single)]
        strategy: Strategy,
    },
    /// Every minimal subassembly that can be translated away from the rest.
    Partitions {
        #[command(flatten)]
        input: Input,
    },
    /// Replays a plan (JSON from `ndbg plan --json`) and reports any interpenetration.
    Validate {
        #[command(flatten)]
        input: Input,
        /// The plan to replay.
        plan: PathBuf,
    },
    /// The AND/OR graph of all feasible assembly sequences, with counts.
    Andor {
        #[command(flatten)]
        input: Input,
        /// Allow decompositions whose halves are not connected by contacts.
        #[arg(long)]
        allow_disconnected: bool,
        /// Give up beyond this many AND/OR nodes.
        #[arg(long, default_value_t = 100_000)]
        max_nodes: usize,
        /// Weights k_D,k_C of the weighted evaluation: k_D on each subassembly's
        /// freedom (0 rigid, 1 exact fit, 2 slides, 3 loose), k_C on each task's
        /// complexity (0 any of an open set of directions, 1 arcs, 2 single directions).
        #[arg(long, value_name = "KD,KC", default_value = "1,1", value_parser = parse_weights)]
        weights: ndbg::andor::Weights,
    },
    /// The graph of connections: part pairs in contact (within the tolerance).
    Connections {
        #[command(flatten)]
        input: Input,
    },
    /// The convex pieces of every part (JSON), with the tolerance: what external
    /// checkers (tools/coal_check.py) replay plans against.
    Pieces {
        #[command(flatten)]
        input: Input,
    },
    /// The DBG at each direction of a JSON list [[x,y,z], ...], with the angular
    /// distance of each direction to the nearest cone boundary.
    Blocking {
        #[command(flatten)]
        input: Input,
        /// A JSON file holding a list of directions.
        directions: PathBuf,
    },
    /// Parts, pieces, triangles and cells of an assembly, with timings per phase and
    /// peak memory.
    Info {
        #[command(flatten)]
        input: Input,
    },
    /// One table over several inputs: `ndbg info` for each, in its own process (so
    /// that peak memory is per model).
    Bench {
        /// Inputs (any form `ndbg plan` takes).
        inputs: Vec<PathBuf>,
    },
}

#[derive(Args)]
struct Input {
    /// A .urdf file, an assembly.json manifest, or a folder of .stl/.obj parts.
    input: PathBuf,
    /// Print JSON on stdout instead of a human summary.
    #[arg(long)]
    json: bool,
    /// No progress output on stderr.
    #[arg(long)]
    quiet: bool,
    /// Multiply all coordinates (e.g. 0.001 for mm to m).
    #[arg(long, default_value_t = 1.0)]
    scale: f64,
    /// Contact tolerance relative to the model size (the diameter of the bounding
    /// sphere about the surface centroid).
    #[arg(long, default_value_t = DEFAULT_RELATIVE_TOLERANCE)]
    tolerance: f64,
    /// Sides of tessellated URDF cylinders and spheres.
    #[arg(long, default_value_t = 16)]
    segments: usize,
    /// Resolve package://NAME/ to DIR (repeatable).
    #[arg(long = "package", value_name = "NAME=DIR")]
    packages: Vec<String>,
    /// Rotate the whole assembly by Euler angles in degrees (x, then y, then z) after
    /// loading, e.g. to check that answers do not depend on orientation.
    #[arg(
        long,
        value_name = "RX,RY,RZ",
        value_delimiter = ',',
        allow_hyphen_values = true
    )]
    rotate: Option<Vec<f64>>,
    /// Build the arrangement from every piece pair instead of contacts first with
    /// distant pairs added where they matter (same answers, slower; for checking).
    #[arg(long)]
    all_pairs: bool,
    /// How non-convex parts without given pieces become convex pieces: `exact` (plane
    /// splits, the part exactly) or `approx` (V-HACD hulls: every answer is then
    /// approximate, and says so).
    #[arg(long, value_enum, default_value_t = Decompose::Exact)]
    decompose: Decompose,
    /// Accept interference up to this depth (relative to the model size) as contact:
    /// for modelled overlaps, such as a dowel in a hole the panel's mesh lacks. Every
    /// answer then says so.
    #[arg(long, value_name = "DEPTH", default_value_t = 0.0)]
    interference: f64,
    /// Where parts without given pieces get them: `auto` (a closed solid is decomposed,
    /// anything else planned as a surface of its faces) or `faces` (every part a
    /// surface).
    #[arg(long, value_enum, default_value_t = Pieces::Auto)]
    pieces: Pieces,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum Pieces {
    Auto,
    Faces,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum Decompose {
    Exact,
    Approx,
}

/// `KD,KC` as weights.
fn parse_weights(s: &str) -> Result<ndbg::andor::Weights, String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|x| x.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|e| format!("{s}: {e}"))?;
    match v[..] {
        [freedom, complexity] if v.iter().all(|x| x.is_finite() && *x >= 0.0) => {
            Ok(ndbg::andor::Weights {
                freedom,
                complexity,
            })
        }
        _ => Err(format!("{s}: expected two non-negative numbers KD,KC")),
    }
}

/// Exit codes: 0 success/feasible, 1 error (bad input or usage), 2 a negative
/// answer: infeasible plan, nothing separates, or validation failed.
fn main() -> ExitCode {
    // Output piped into a reader that stops early (`| head`) ends the program quietly,
    // as command-line tools do, instead of a panic on the broken pipe.
    #[cfg(unix)]
    // SAFETY: restoring the default disposition of one signal at start-up, before any
    // thread exists.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let _ = e.print();
            return ExitCode::from(u8::from(e.use_stderr()));
        }
    };
    match run(cli) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    }
}

struct Loaded {
    assembly: Assembly,
    ndbg: Ndbg,
    names: Vec<String>,
    weights: Vec<f64>,
    load_s: f64,
    ndbg_s: f64,
}

impl Loaded {
    fn context(&self) -> Context<'_> {
        Context {
            ndbg: &self.ndbg,
            names: &self.names,
            weights: &self.weights,
        }
    }

    /// `query`'s answer once the NDBG is refined for the subassemblies it names
    /// ([`Ndbg::settle`]).
    fn settle<T>(
        mut self,
        mut query: impl FnMut(&Context) -> ndbg::Result<(T, Vec<Vec<u32>>)>,
    ) -> ndbg::Result<(T, Loaded)> {
        let (names, weights) = (&self.names, &self.weights);
        let (answer, ndbg) = self.ndbg.settle(&self.assembly, |n| {
            query(&Context {
                ndbg: n,
                names,
                weights,
            })
        })?;
        self.ndbg = ndbg;
        Ok((answer, self))
    }
}

/// A plan, naming the subassemblies it found stuck (a stuck one may only look stuck
/// in a lazy cell, so the NDBG is refined for them).
fn planned(strategy: Strategy) -> impl FnMut(&Context) -> ndbg::Result<(Plan, Vec<Vec<u32>>)> {
    move |ctx| {
        let plan = plan::plan(ctx, strategy);
        let stuck = plan.stuck.iter().map(|s| ctx.indices(s)).collect();
        Ok((plan, stuck))
    }
}

impl Input {
    fn options(&self) -> ndbg::Result<LoadOptions> {
        if !(self.tolerance > 0.0 && self.tolerance < 1.0) {
            return Err(ndbg::Error::Usage(format!(
                "--tolerance must be in (0, 1), got {}",
                self.tolerance
            )));
        }
        if !(self.scale > 0.0 && self.scale.is_finite()) {
            return Err(ndbg::Error::Usage(format!(
                "--scale must be positive and finite, got {}",
                self.scale
            )));
        }
        if !(0.0..1.0).contains(&self.interference) {
            return Err(ndbg::Error::Usage(format!(
                "--interference must be in [0, 1), got {}",
                self.interference
            )));
        }
        if self.segments < 3 {
            return Err(ndbg::Error::Usage(format!(
                "--segments must be at least 3, got {}",
                self.segments
            )));
        }
        let packages = self
            .packages
            .iter()
            .map(|p| {
                p.split_once('=')
                    .map(|(n, d)| (n.to_string(), PathBuf::from(d)))
                    .ok_or_else(|| {
                        ndbg::Error::Usage(format!("--package expects NAME=DIR, got '{p}'"))
                    })
            })
            .collect::<ndbg::Result<Vec<_>>>()?;
        Ok(LoadOptions {
            scale: self.scale,
            segments: self.segments,
            packages,
            relative_tolerance: self.tolerance,
            approximate: self.decompose == Decompose::Approx,
            faces: self.pieces == Pieces::Faces,
            interference: self.interference,
        })
    }

    /// The assembly as loaded, rotated if asked.
    fn assembly(&self) -> ndbg::Result<Assembly> {
        let mut a = load(&self.input, &self.options()?)?;
        if let Some(r) = &self.rotate {
            if r.len() != 3 || r.iter().any(|x| !x.is_finite()) {
                return Err(ndbg::Error::Usage(
                    "--rotate expects three angles RX,RY,RZ in degrees".into(),
                ));
            }
            if a.planar && (r[0] != 0.0 || r[1] != 0.0) {
                return Err(ndbg::Error::Usage(
                    "a 2D assembly turns in its plane only: --rotate 0,0,RZ".into(),
                ));
            }
            let q = DQuat::from_euler(
                EulerRot::XYZ,
                r[0].to_radians(),
                r[1].to_radians(),
                r[2].to_radians(),
            );
            a.map_vertices(|v| q * v);
        }
        Ok(a)
    }

    /// The notes on stderr (unless quiet), and what makes every answer below
    /// qualified on stdout (unless JSON, which carries it in fields).
    fn announce(&self, assembly: &Assembly) {
        if !self.quiet {
            for note in &assembly.notes {
                eprintln!("note: {note}");
            }
            if assembly.tolerance.is_coarse() {
                eprintln!(
                    "note: --tolerance {} is coarse: interference up to {:.3e} counts as contact and parts may pass through features that small",
                    self.tolerance,
                    assembly.tolerance.to_user(assembly.tolerance.length())
                );
            }
        }
        if self.json {
            return;
        }
        if let Some(depth) = assembly.tolerance.accepted_interference() {
            println!(
                "INTERFERENCE ACCEPTED: overlaps up to {depth:.1e} of the model size ({:.3e}) count as contact; the answers below hold for parts that may interpenetrate that deep",
                assembly.tolerance.to_user(assembly.tolerance.contact())
            );
        }
        if assembly.approximate {
            println!("APPROXIMATE: some parts were decomposed by V-HACD (--decompose approx); the answers below hold for those hulls, not exactly for the parts");
        }
    }

    fn progress(&self) -> ProgressBar {
        if self.quiet || !std::io::stderr().is_terminal() {
            return ProgressBar::hidden();
        }
        let bar = ProgressBar::new_spinner();
        bar.set_style(
            ProgressStyle::with_template("{spinner} {elapsed} {msg}").expect("valid template"),
        );
        bar.enable_steady_tick(std::time::Duration::from_millis(100));
        bar
    }

    fn load(&self) -> ndbg::Result<Loaded> {
        let bar = self.progress();
        bar.set_message(format!("loading {}", self.input.display()));
        let t = Instant::now();
        let assembly = self.assembly()?;
        let load_s = t.elapsed().as_secs_f64();
        bar.suspend(|| self.announce(&assembly));
        bar.set_message(format!(
            "blocking cones and arrangement: {} parts, {} pieces",
            assembly.parts.len(),
            assembly.piece_count()
        ));
        let t = Instant::now();
        let pairs = if self.all_pairs {
            Pairs::All
        } else {
            Pairs::Lazy
        };
        let ndbg = Ndbg::build_with(&assembly, assembly.tolerance, pairs)?;
        let ndbg_s = t.elapsed().as_secs_f64();
        bar.finish_and_clear();
        Ok(Loaded {
            names: assembly.part_names(),
            weights: assembly.part_volumes(),
            assembly,
            ndbg,
            load_s,
            ndbg_s,
        })
    }
}

fn print_json(value: &impl serde::Serialize) {
    println!(
        "{}",
        serde_json::to_string_pretty(value).expect("serializable")
    );
}

/// A direction to four decimals, with no negative zeros.
fn fmt_dir(d: [f64; 3]) -> String {
    let c = d.map(|x| if (x * 1e4).round() == 0.0 { 0.0 } else { x });
    format!("({:+.4}, {:+.4}, {:+.4})", c[0], c[1], c[2])
}

/// `n` and the noun, singular or plural (an `s` added, `vertex` made `vertices`).
fn count(n: usize, noun: &str) -> String {
    match (n, noun) {
        (1, _) => format!("1 {noun}"),
        (_, "vertex") => format!("{n} vertices"),
        _ => format!("{n} {noun}s"),
    }
}

/// A set of names in braces, the first few of a long one.
fn fmt_set(names: &[String]) -> String {
    const SHOWN: usize = 6;
    if names.len() <= SHOWN + 1 {
        format!("{{{}}}", names.join(", "))
    } else {
        format!(
            "{{{}, … {} more}}",
            names[..SHOWN].join(", "),
            names.len() - SHOWN
        )
    }
}

fn kind_name(k: CellKind) -> &'static str {
    match k {
        CellKind::Vertex => "vertex",
        CellKind::Edge => "edge",
        CellKind::Face => "face",
    }
}

fn run(cli: Cli) -> ndbg::Result<ExitCode> {
    match cli.command {
        Command::Plan { input, strategy } => {
            let (plan, _) = input.load()?.settle(planned(strategy))?;
            if input.json {
                print_json(&plan);
            } else {
                print_plan(&plan);
            }
            Ok(ExitCode::from(if plan.feasible { 0 } else { 2 }))
        }
        Command::Partitions { input } => {
            let l = input.load()?;
            let ctx = l.context();
            let partitions = plan::partitions(&ctx);
            let code = ExitCode::from(if partitions.is_empty() { 2 } else { 0 });
            if input.json {
                print_json(&serde_json::json!({
                    "parts": l.names,
                    "partitions": partitions,
                    "cells": l.ndbg.counts(),
                    "approximate": l.ndbg.approximate,
                    "interference": l.ndbg.tolerance.accepted_interference(),
                }));
            } else {
                let c = l.ndbg.counts();
                println!(
                    "{}; {} ({}, {}, {}); {}",
                    count(l.names.len(), "part"),
                    count(c.vertices + c.edges + c.faces, "cell"),
                    count(c.vertices, "vertex"),
                    count(c.edges, "edge"),
                    count(c.faces, "face"),
                    count(partitions.len(), "partition")
                );
                for p in &partitions {
                    println!(
                        "  {} along {} ({})",
                        fmt_set(&p.moving),
                        fmt_dir(p.direction),
                        kind_name(p.cell)
                    );
                }
                if partitions.is_empty() {
                    println!("  nothing can be translated away: every subset is blocked in every direction");
                }
            }
            Ok(code)
        }
        Command::Validate { input, plan } => {
            let assembly = input.assembly()?;
            input.announce(&assembly);
            let text = std::fs::read_to_string(&plan)
                .map_err(|e| ndbg::Error::input(&plan, e.to_string()))?;
            let parsed: Plan = serde_json::from_str(&text)
                .map_err(|e| ndbg::Error::input(&plan, format!("not a plan: {e}")))?;
            let failures = ndbg::validate::replay(&assembly, &parsed)?;
            if input.json {
                print_json(&serde_json::json!({"steps": parsed.steps.len(), "failures": failures}));
            } else if failures.is_empty() {
                println!(
                    "{} replayed from the whole assembly: no interpenetration",
                    count(parsed.steps.len(), "step")
                );
            } else {
                for f in &failures {
                    println!("{f}");
                }
            }
            Ok(ExitCode::from(if failures.is_empty() { 0 } else { 2 }))
        }
        Command::Andor {
            input,
            allow_disconnected,
            max_nodes,
            weights,
        } => {
            let l = input.load()?;
            let (g, _) =
                ndbg::andor::settled(&l.assembly, l.ndbg, allow_disconnected, max_nodes, weights)?;
            if input.json {
                print_json(&g);
            } else {
                let states = match (g.states, g.state_edges) {
                    (Some(n), Some(e)) => format!("{n} nodes, {e} edges"),
                    _ => format!("more than {} nodes", ndbg::andor::MAX_STATES),
                };
                println!(
                    "AND/OR graph: {} nodes, {} hyperarcs; {} assembly trees, {} sequences; state graph {states}",
                    g.nodes.len(),
                    g.hyperarcs.len(),
                    g.trees,
                    g.sequences,
                );
                let m = &g.measures;
                let show = |x: Option<u32>| x.map_or("-".to_string(), |v| v.to_string());
                println!(
                    "measures: feasible {}, linearizable {}, minimum depth {}, minimum moving parts {}, fewest direction changes {}",
                    m.feasible,
                    m.linearizable,
                    show(m.min_depth),
                    show(m.min_moving_parts),
                    show(m.min_direction_changes)
                );
                let describe = |tree: &[usize]| {
                    tree.iter()
                        .map(|&h| {
                            let arc = &g.hyperarcs[h];
                            let [a, b] = arc.parts.map(|p| g.nodes[p].join("+"));
                            format!("{a} | {b}")
                        })
                        .collect::<Vec<_>>()
                        .join("; ")
                };
                if let Some(t) = &m.lightest {
                    println!("lightest tree (W1 = {:.3}): {}", t.value, describe(&t.tree));
                }
                if let Some(t) = &m.most_orders {
                    println!("most orders ({}): {}", t.value, describe(&t.tree));
                }
                match &g.precedence {
                    Precedence::Computed(r) => {
                        let list = |v: Vec<&String>| {
                            v.iter().map(|s| s.as_str()).collect::<Vec<_>>().join(", ")
                        };
                        println!(
                            "connections: {}",
                            g.connections
                                .iter()
                                .enumerate()
                                .map(|(k, [a, b])| format!("c{} {a}–{b}", k + 1))
                                .collect::<Vec<_>>()
                                .join(", ")
                        );
                        let exact = |e: bool| {
                            if e {
                                ""
                            } else {
                                " (not exact: the product lacks the paper's independence property)"
                            }
                        };
                        println!(
                            "precedence type 1{}: {}",
                            exact(r.type1_exact),
                            list(r.type1.iter().map(|t| &t.text).collect())
                        );
                        println!(
                            "precedence type 2{}: {}",
                            exact(r.type2_exact),
                            list(r.type2.iter().map(|t| &t.text).collect())
                        );
                    }
                    Precedence::Skipped { reason } => {
                        println!("precedence relations: not computed ({reason})")
                    }
                }
            }
            Ok(ExitCode::from(if g.measures.feasible { 0 } else { 2 }))
        }
        Command::Connections { input } => {
            let l = input.load()?;
            let names = l.assembly.part_names();
            let pairs: Vec<[&String; 2]> = l
                .ndbg
                .contacts
                .iter()
                .map(|&(a, b)| [&names[a as usize], &names[b as usize]])
                .collect();
            if input.json {
                print_json(&serde_json::json!({"parts": names, "connections": pairs}));
            } else {
                for (k, [a, b]) in pairs.iter().enumerate() {
                    println!("c{} {a} -- {b}", k + 1);
                }
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Pieces { input } => {
            let a = input.assembly()?;
            let t = a.tolerance;
            let parts: Vec<_> = a
                .parts
                .iter()
                .map(|p| {
                    let pieces: Vec<Vec<[f64; 3]>> = p
                        .pieces
                        .iter()
                        .map(|q| {
                            q.vertices
                                .iter()
                                .map(|v| a.frame.to_user(*v).to_array())
                                .collect()
                        })
                        .collect();
                    serde_json::json!({"name": p.name, "pieces": pieces})
                })
                .collect();
            print_json(&serde_json::json!({
                "parts": parts,
                "size": t.to_user(t.size()),
                "tolerance": {"length": t.to_user(t.contact()), "angle": t.angle(), "relative": t.relative()},
                "interference": t.accepted_interference(),
            }));
            Ok(ExitCode::SUCCESS)
        }
        Command::Blocking { input, directions } => {
            let l = input.load()?;
            let text = std::fs::read_to_string(&directions)
                .map_err(|e| ndbg::Error::input(&directions, e.to_string()))?;
            let dirs: Vec<[f64; 3]> = serde_json::from_str(&text).map_err(|e| {
                ndbg::Error::input(&directions, format!("expected [[x,y,z], ...]: {e}"))
            })?;
            let units = dirs
                .iter()
                .enumerate()
                .map(|(k, d)| {
                    ndbg::validate::unit_direction(*d).ok_or_else(|| {
                        ndbg::Error::input(
                            &directions,
                            format!(
                                "direction {} [{}, {}, {}] is not a finite non-zero vector",
                                k + 1,
                                d[0],
                                d[1],
                                d[2]
                            ),
                        )
                    })
                })
                .collect::<ndbg::Result<Vec<_>>>()?;
            let names = l.assembly.part_names();
            let out: Vec<_> = units
                .into_iter()
                .map(|d| {
                    let arcs: Vec<[&String; 2]> = l
                        .ndbg
                        .dbg_at(d)
                        .arcs
                        .iter()
                        .map(|&(a, b)| [&names[a as usize], &names[b as usize]])
                        .collect();
                    serde_json::json!({
                        "direction": d.to_array(),
                        "blocked_by": arcs,
                        "boundary_distance": l.ndbg.boundary_distance(d),
                    })
                })
                .collect();
            print_json(&out);
            Ok(ExitCode::SUCCESS)
        }
        Command::Info { input } => {
            let t = Instant::now();
            let (plan, l) = input.load()?.settle(planned(Strategy::Single))?;
            let plan_s = t.elapsed().as_secs_f64() - l.load_s - l.ndbg_s;
            let c = l.ndbg.counts();
            let info = serde_json::json!({
                "name": l.assembly.name,
                "approximate": l.assembly.approximate,
                "parts": l.assembly.parts.len(),
                "pieces": l.assembly.piece_count(),
                "triangles": l.assembly.triangle_count(),
                "regions": l.ndbg.regions.len(),
                "rounds": l.ndbg.rounds,
                "cells": c,
                "distinct_dbgs": l.ndbg.dbgs.len(),
                "contacts": l.ndbg.contacts.len(),
                "feasible": plan.feasible,
                "seconds": {"load": l.load_s, "ndbg": l.ndbg_s, "plan": plan_s},
                "peak_rss_mib": peak_rss_mib(),
            });
            if input.json {
                print_json(&info);
            } else {
                println!(
                    "{}: {} parts, {} pieces, {} triangles, {} contacts; cells V={} E={} F={} ({} distinct DBGs); {}; load {:.3} s, NDBG {:.3} s, plan {:.3} s; peak {:.0} MiB",
                    l.assembly.name,
                    l.assembly.parts.len(),
                    l.assembly.piece_count(),
                    l.assembly.triangle_count(),
                    l.ndbg.contacts.len(),
                    c.vertices,
                    c.edges,
                    c.faces,
                    l.ndbg.dbgs.len(),
                    if plan.feasible { "feasible" } else { "not fully separable" },
                    l.load_s,
                    l.ndbg_s,
                    plan_s,
                    peak_rss_mib()
                );
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Bench { inputs } => {
            if inputs.is_empty() {
                return Err(ndbg::Error::Usage("bench needs at least one input".into()));
            }
            let exe = std::env::current_exe().map_err(|e| ndbg::Error::Usage(e.to_string()))?;
            let mut failed = 0;
            println!(
                "{:<36} {:>6} {:>6} {:>8} {:>8} {:>9} {:>9} {:>9} {:>8}",
                "model",
                "parts",
                "pieces",
                "tris",
                "cells",
                "load s",
                "ndbg s",
                "plan s",
                "peak MiB"
            );
            for input in &inputs {
                let out = std::process::Command::new(&exe)
                    .args(["info", "--json", "--quiet"])
                    .arg(input)
                    .output()
                    .map_err(|e| ndbg::Error::Usage(e.to_string()))?;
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
                let label = v["name"].as_str().unwrap_or_default();
                let number = |k: &str| v[k].as_u64().unwrap_or(0);
                let c = &v["cells"];
                let cells = c["vertices"].as_u64().unwrap_or(0)
                    + c["edges"].as_u64().unwrap_or(0)
                    + c["faces"].as_u64().unwrap_or(0);
                let t = &v["seconds"];
                println!(
                    "{:<36} {:>6} {:>6} {:>8} {:>8} {:>9.4} {:>9.4} {:>9.4} {:>8.0}",
                    label,
                    number("parts"),
                    number("pieces"),
                    number("triangles"),
                    cells,
                    t["load"].as_f64().unwrap_or(f64::NAN),
                    t["ndbg"].as_f64().unwrap_or(f64::NAN),
                    t["plan"].as_f64().unwrap_or(f64::NAN),
                    v["peak_rss_mib"].as_f64().unwrap_or(f64::NAN)
                );
            }
            if failed == inputs.len() {
                return Err(ndbg::Error::Usage(format!(
                    "every one of the {} inputs failed",
                    inputs.len()
                )));
            }
            Ok(ExitCode::SUCCESS)
        }
    }
}

/// The process's peak resident memory (Linux; NaN elsewhere).
fn peak_rss_mib() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1)?.parse::<f64>().ok())
        })
        .map_or(f64::NAN, |kb| kb / 1024.0)
}

fn print_plan(plan: &Plan) {
    println!(
        "{}: {}, {}",
        if plan.feasible {
            "feasible"
        } else {
            "infeasible"
        },
        count(plan.parts.len(), "part"),
        count(plan.steps.len(), "step")
    );
    for (k, s) in plan.steps.iter().enumerate() {
        let rest: Vec<String> = s
            .from
            .iter()
            .filter(|p| !s.moving.contains(p))
            .cloned()
            .collect();
        let from = if s.from.len() == plan.parts.len() {
            "the whole assembly".to_string()
        } else {
            fmt_set(&s.from)
        };
        println!(
            "  {:>3}. split {from}: move {} along {} ({}), leaving {}",
            k + 1,
            fmt_set(&s.moving),
            fmt_dir(s.direction),
            kind_name(s.cell),
            fmt_set(&rest)
        );
    }
    for s in &plan.stuck {
        println!(
            "  stuck: {}: interlocked, their blocking graph is strongly connected in every direction",
            fmt_set(s)
        );
    }
}
