//! Human output, all of it: concise lines over the library's reports.

use super::bench::{Outcome, Summary};
use ndbg::blocking::CellKind;
use ndbg::plan::Plan;
use ndbg::report::{Info, Partitions, Validation};
use ndbg::sequences::{AndOrGraph, Precedence, MAX_STATES};
use ndbg::variation::answer::{Guarantee, Sampling, TolerancedPlan};

/// A report as pretty JSON on stdout.
pub fn json(value: &impl serde::Serialize) {
    println!(
        "{}",
        serde_json::to_string_pretty(value).expect("serializable")
    );
}

/// A direction to four decimals, with no negative zeros.
fn direction(d: [f64; 3]) -> String {
    let c = d.map(|x| if (x * 1e4).round() == 0.0 { 0.0 } else { x });
    format!("({:+.4}, {:+.4}, {:+.4})", c[0], c[1], c[2])
}

/// `n` and the noun, singular or plural (an `s` added, `vertex` made `vertices`,
/// `assembly` made `assemblies`, `axis` made `axes`).
pub fn count(n: usize, noun: &str) -> String {
    match (n, noun) {
        (1, _) => format!("1 {noun}"),
        (_, "vertex") => format!("{n} vertices"),
        (_, "assembly") => format!("{n} assemblies"),
        (_, "axis") => format!("{n} axes"),
        _ => format!("{n} {noun}s"),
    }
}

/// Counts by kind, as `3 surface, 1 convex`.
pub fn tally<K: std::fmt::Display>(counts: impl IntoIterator<Item = (K, usize)>) -> String {
    counts
        .into_iter()
        .map(|(k, n)| format!("{n} {k}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A set of names in braces, the first few of a long one.
fn set(names: &[String]) -> String {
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

fn kind(k: CellKind) -> &'static str {
    match k {
        CellKind::Vertex => "vertex",
        CellKind::Edge => "edge",
        CellKind::Face => "face",
    }
}

pub fn plan(plan: &Plan) {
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
            set(&s.from)
        };
        let floats = s
            .floats
            .map_or(String::new(), |[m, r]| format!("; floats {m} + {r}"));
        let first = match (s.first, s.rotation) {
            (Some(f), _) => {
                let by = ndbg::model::show_length(f.distance, None);
                format!("by {by} along {}, then ", direction(f.direction))
            }
            (None, Some(r)) => format!(
                "{} {:.1}° about {} through {}{}, then ",
                if r.pitch == 0.0 {
                    "turning"
                } else {
                    "screwing"
                },
                r.angle.to_degrees(),
                direction(r.axis),
                point(r.point),
                if r.pitch == 0.0 {
                    String::new()
                } else {
                    format!(" (pitch {})", ndbg::model::show_length(r.pitch, None))
                }
            ),
            (None, None) => String::new(),
        };
        println!(
            "  {:>3}. split {from}: move {} {first}along {} ({}), leaving {}{floats}",
            k + 1,
            set(&s.moving),
            direction(s.direction),
            kind(s.cell),
            set(&rest)
        );
    }
    for s in &plan.stuck {
        println!(
            "  stuck: {}: interlocked, their blocking graph is strongly connected in every direction",
            set(s)
        );
    }
}

pub fn toleranced_plan(t: &TolerancedPlan) {
    let what = match t.guarantee {
        Guarantee::Guaranteed => {
            "GUARANTEED: this plan works for every instance the tolerances allow"
        }
        Guarantee::Possible => {
            "POSSIBLE: no plan works for every instance; this one works for some"
        }
        Guarantee::Never => "NEVER: no instance can be taken apart",
        Guarantee::Unknown => {
            "UNKNOWN: no plan works for every instance, and no instance tried comes apart"
        }
    };
    println!("{what}");
    println!("  why: {}", t.reason);
    let hands = if t.plan.steps.is_empty() {
        String::new()
    } else {
        format!(
            "; assembled backwards, an operation holds at most {} floats",
            t.hands
        )
    };
    println!("  {} parameters{hands}", t.parameters.len());
    match &t.plan.instance {
        Some(values) if values.iter().all(|&x| x == 0.0) => {
            println!("  for the nominal instance (the loaded geometry)")
        }
        Some(values) => println!(
            "  for one instance: its {} parameter values are the \"instance\" of `plan --json`",
            values.len()
        ),
        None => {}
    }
    sampling(&t.sampled);
    plan(&t.plan);
}

pub fn partitions(r: &Partitions) {
    let c = r.cells;
    println!(
        "{}; {} ({}, {}, {}); {}",
        count(r.parts.len(), "part"),
        count(c.vertices + c.edges + c.faces, "cell"),
        count(c.vertices, "vertex"),
        count(c.edges, "edge"),
        count(c.faces, "face"),
        count(r.partitions.len(), "partition")
    );
    for p in &r.partitions {
        let only = match p.globally_free {
            Some(false) => "; locally only: no translation to infinity frees it",
            _ => "",
        };
        println!(
            "  {} along {} ({}{only})",
            set(&p.moving),
            direction(p.direction),
            kind(p.cell)
        );
    }
    if r.partitions.is_empty() {
        println!("  nothing can be translated away: every subset is blocked in every direction");
    }
    for line in r.turns.iter().flatten() {
        let threads = line
            .pitches
            .iter()
            .map(|p| format!(", a thread of pitch {}", ndbg::model::show_length(*p, None)))
            .collect::<String>();
        println!(
            "  twisting about {} through {}{threads}: {}",
            direction(line.direction),
            point(line.point),
            count(line.partitions.len(), "partition")
        );
        for t in &line.partitions {
            let how = match (t.turn == 0.0, t.advance == 0.0) {
                (true, _) => format!(
                    "advancing {} the line",
                    if t.advance > 0.0 { "along" } else { "against" }
                ),
                (false, true) => format!(
                    "turning {}",
                    if t.turn > 0.0 {
                        "right-handed"
                    } else {
                        "left-handed"
                    }
                ),
                (false, false) => format!(
                    "screwing (pitch {})",
                    ndbg::model::show_length(std::f64::consts::TAU * t.advance / t.turn, None)
                ),
            };
            let only = if t.translation_frees {
                ""
            } else {
                "; no translation frees it"
            };
            println!("    {} {how} ({}{only})", set(&t.moving), kind(t.cell));
        }
    }
}

pub fn validation(v: &Validation) {
    if v.failures.is_empty() {
        println!(
            "{} replayed from the whole assembly: no interpenetration",
            count(v.steps, "step")
        );
    }
    for f in &v.failures {
        println!("{f}");
    }
    if let Some(s) = &v.sampled {
        sampling(s);
        if let Some(values) = &s.failed {
            println!(
                "  first failing instance: {} parameter values in --json (\"sampled\": \"failed\"), for `ndbg instance --params`",
                values.len()
            );
        }
    }
}

/// A plan's replays on a toleranced product's drawn instances.
fn sampling(s: &Sampling) {
    if s.instances == 0 {
        return;
    }
    println!(
        "  replayed on {} instances drawn from the zones (seed {}): {} clean, rate {:.3} (95% interval {:.3}–{:.3}); extremes {}",
        s.instances,
        s.seed,
        s.clean,
        s.rate,
        s.interval[0],
        s.interval[1],
        match s.extremes {
            [true, true] => "both clean",
            [false, false] => "both fail",
            [true, false] => "lowest clean, highest fails",
            [false, true] => "lowest fails, highest clean",
        }
    );
}

pub fn connections(pairs: &[[String; 2]]) {
    for (k, [a, b]) in pairs.iter().enumerate() {
        println!("c{} {a} -- {b}", k + 1);
    }
}

pub fn info(i: &Info) {
    let c = i.cells;
    let mut modes = std::collections::BTreeMap::new();
    for p in &i.intake {
        *modes.entry(p.intake.name()).or_insert(0) += 1;
    }
    let modes = tally(modes);
    let repairs: usize = i.intake.iter().map(|p| p.repairs).sum();
    println!(
        "{}: {} parts ({modes}; {}), {} pieces, {} triangles, {} contacts; cells V={} E={} F={} ({} distinct DBGs); {}, {}; load {:.3} s, NDBG {:.3} s, plan {:.3} s, replay {:.3} s; peak {:.0} MiB",
        i.name,
        i.parts,
        count(repairs, "repair"),
        i.pieces,
        i.triangles,
        i.contacts,
        c.vertices,
        c.edges,
        c.faces,
        i.distinct_dbgs,
        match (i.feasible, i.prismatic) {
            (true, _) => "feasible (1-prismatic)".to_string(),
            (false, Some(Some(m))) => {
                format!("not fully separable by single translations; {m}-prismatic")
            }
            (false, Some(None)) => "not fully separable (no 2-prismatic plan found)".to_string(),
            (false, None) => "not fully separable".to_string(),
        },
        if i.replayed { "the plan replays clean" } else { "THE PLAN DOES NOT REPLAY" },
        i.seconds.load,
        i.seconds.ndbg,
        i.seconds.plan,
        i.seconds.replay,
        i.peak_rss_mib
    );
    if let Some(axes) = &i.axes {
        println!("  {} (plan --turn):", count(axes.len(), "axis"));
        for a in axes {
            let thread = if a.pitch == 0.0 {
                String::new()
            } else {
                format!(
                    ", a thread of pitch {}",
                    ndbg::model::show_length(a.pitch, None)
                )
            };
            println!(
                "    {}: {} through {}{thread} ({})",
                a.part,
                direction(a.direction),
                point(a.point),
                if a.listed { "listed" } else { "found" }
            );
        }
    }
}

pub fn grasp(g: &ndbg::plan::Grasp) {
    println!(
        "{}: {}",
        if g.complete {
            "form closure of order 1 (prismatic)"
        } else {
            "incomplete: some subassembly has no free face to hold it by"
        },
        count(g.fingers.len(), "finger")
    );
    for (k, f) in g.fingers.iter().enumerate() {
        println!(
            "  {:>3}. on {} at {}, its face's normal {}",
            k + 1,
            f.part,
            point(f.point),
            direction(f.normal)
        );
    }
}

pub fn and_or(g: &AndOrGraph) {
    let states = match (g.states, g.state_edges) {
        (Some(n), Some(e)) => format!("{n} nodes, {e} edges"),
        _ => format!("more than {MAX_STATES} nodes"),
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
    match &m.stack {
        Some(s) => println!(
            "stack product: every part leaves along {} ({}), in the order {}",
            direction(s.direction),
            kind(s.cell),
            s.order.join(", ")
        ),
        None => println!("no stack product: no one direction takes it apart part by part"),
    }
    if let Some(t) = &m.lightest {
        println!("lightest tree (W1 = {:.3}): {}", t.value, describe(&t.tree));
    }
    if let Some(t) = &m.most_orders {
        println!("most orders ({}): {}", t.value, describe(&t.tree));
    }
    precedence(g);
}

fn precedence(g: &AndOrGraph) {
    let r = match &g.precedence {
        Precedence::Computed(r) => r,
        Precedence::Skipped { reason } => {
            println!("precedence relations: not computed ({reason})");
            return;
        }
    };
    let list = |v: Vec<&String>| v.iter().map(|s| s.as_str()).collect::<Vec<_>>().join(", ");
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

pub fn bench_summary(s: &Summary) {
    let share = |n: usize| 100.0 * n as f64 / s.assemblies.max(1) as f64;
    let outcomes = tally(s.outcomes.iter().map(|(o, n)| (o.name(), *n)));
    let planned = s.outcomes.get(&Outcome::Planned).copied().unwrap_or(0)
        + s.outcomes.get(&Outcome::Stuck).copied().unwrap_or(0);
    let intake = tally(s.intake.iter().map(|(m, n)| (m, *n)));
    println!(
        "{}: {} through intake ({:.0} %); {outcomes}; {} of {} plans replay clean; median {:.2} s; parts: {intake}; {}",
        count(s.assemblies, "assembly"),
        s.intake_passed,
        share(s.intake_passed),
        s.replayed,
        planned,
        s.median_seconds,
        count(s.repairs as usize, "repair")
    );
}

/// A point in user coordinates, each to 5 significant digits (fixed where that
/// reads well, in exponent form for very small or large values); a coordinate a
/// billion times smaller than the largest is rounding, shown as 0.
fn point(p: [f64; 3]) -> String {
    let big = p.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let coordinate = |x: f64| {
        let x = if x.abs() <= 1e-9 * big { 0.0 } else { x };
        if x == 0.0 || (1e-3..1e5).contains(&x.abs()) {
            format!("{x:.4}")
        } else {
            format!("{x:.4e}")
        }
    };
    let [x, y, z] = p.map(coordinate);
    format!("({x}, {y}, {z})")
}
