//! AND/OR graphs of all sequences, from the bundled meshes and generated stacks.

mod common;

use common::*;
use ndbg::blocking::Ndbg;
use ndbg::sequences::Weights;
use ndbg::sequences::{Precedence, Relations};
use ndbg::{Assembly, Session};
use std::collections::BTreeSet;

/// The AND/OR graph of `a` weighted by `w`, with the NDBG it came from, refined for
/// the graph's subassemblies.
fn settled(a: &Assembly, w: Weights) -> (ndbg::sequences::AndOrGraph, Ndbg) {
    let session = Session::new(a.clone()).unwrap();
    let (g, session) = session.and_or(false, 100_000, w).unwrap();
    (g, session.ndbg)
}

fn graph_and_ndbg(a: &Assembly) -> (ndbg::sequences::AndOrGraph, Ndbg) {
    settled(a, Weights::default())
}

fn graph(a: &Assembly) -> ndbg::sequences::AndOrGraph {
    graph_and_ndbg(a).0
}

fn weighted(a: &Assembly, freedom: f64, complexity: f64) -> ndbg::sequences::AndOrGraph {
    let w = Weights {
        freedom,
        complexity,
    };
    settled(a, w).0
}

/// Sanderson et al. §5 on the flashlight: by freedom alone the best trees attach an end
/// to the receptacle (or the stick into it) first, never the loose stick-in-a-cup
/// pairs; by task complexity alone the best tree uses the one easy task, a stick put
/// into a cup (an open set of directions) rather than an exact fit. The tree allowing
/// most orders allows two, as the paper finds.
#[test]
fn weighted_evaluation_prefers_stable_subassemblies() {
    let a = rotated(&load_path(&repo("urdf/flashlight.urdf")), rotation(21));
    let g = weighted(&a, 1.0, 0.0);
    let node = |names: &[&str]| g.nodes.iter().position(|n| n == names).unwrap();
    let loose = [node(&["stick", "cap"]), node(&["stick", "handle"])];
    for (k, d) in g.freedom.iter().enumerate() {
        let expected = match g.nodes[k].len() {
            1 => 0,
            _ if loose.contains(&k) => 3,
            _ => 1, // exact fits: out along the axis only
        };
        assert_eq!(*d, expected, "{:?}", g.nodes[k]);
    }
    let best = g.measures.lightest.as_ref().unwrap();
    assert_eq!(best.value, 3.0);
    assert!(best
        .tree
        .iter()
        .all(|&h| g.hyperarcs[h].parts.iter().all(|p| !loose.contains(p))));
    let easy: Vec<u32> = g.hyperarcs.iter().map(|h| h.complexity).collect();
    assert!(easy.contains(&0) && easy.contains(&2));
    let g = weighted(&a, 0.0, 1.0);
    let best = g.measures.lightest.as_ref().unwrap();
    assert_eq!(best.value, 4.0);
    assert!(best.tree.iter().any(|&h| g.hyperarcs[h].complexity == 0));
    let most = g.measures.most_orders.as_ref().unwrap();
    assert_eq!((most.value, most.tree.len()), (2, 3));
}

#[test]
fn flashlight_has_the_papers_ten_sequences() {
    let a = load_path(&repo("urdf/flashlight.urdf"));
    let g = graph(&a);
    assert_eq!(g.sequences, 10);
    // Linear (cap, stick, handle one by one), and two levels deep at best
    // ({cap, stick} | {receptacle, handle}, then each pair).
    assert!(g.measures.feasible && g.measures.linearizable);
    assert_eq!(g.measures.min_depth, Some(2));
    assert_eq!(g.measures.min_moving_parts, Some(3));
    // Cap, stick and receptacle all leave along the axis the same way.
    assert_eq!(g.measures.min_direction_changes, Some(0));
    assert_eq!(g.measures.shallowest_tree.len(), 3);
    for seed in 0..3 {
        assert_eq!(graph(&rotated(&a, rotation(seed + 40))).sequences, 10);
    }
}

fn relations(g: &ndbg::sequences::AndOrGraph) -> &Relations {
    match &g.precedence {
        Precedence::Computed(r) => r,
        Precedence::Skipped { reason } => panic!("no relations: {reason}"),
    }
}

fn texts<T>(v: &[T], text: impl Fn(&T) -> &str) -> BTreeSet<String> {
    v.iter().map(|r| text(r).to_string()).collect()
}

/// The paper's pen: 6 parts, 5 connections, 12 sequences, an AND/OR graph of 17
/// nodes, and its precedence relations word for word (the model lists its parts so
/// that the sorted contacts number as the paper's). The paper's directed graph has
/// 24 nodes, but its own Type 1 relations leave only 14 of the 2^5 states of a
/// 5-connection tree feasible, and 14 is what the geometry gives.
#[test]
fn pen_has_the_papers_sequences_and_precedence_relations() {
    let a = load_path(&repo("urdf/pen.urdf"));
    for seed in [None, Some(7), Some(8), Some(9)] {
        let a = seed.map_or(a.clone(), |s| rotated(&a, rotation(s)));
        let g = graph(&a);
        assert_eq!((g.nodes.len(), g.sequences, g.states), (17, 12, Some(14)));
        let pairs: Vec<String> = g
            .connections
            .iter()
            .map(|[a, b]| format!("{a}-{b}"))
            .collect();
        assert_eq!(
            pairs,
            [
                "tail-body",
                "tail-button",
                "body-spring",
                "body-ink",
                "body-clip"
            ]
        );
        let r = relations(&g);
        assert!(r.type1_exact && r.type2_exact);
        assert_eq!(
            r.candidate_sequences, 120,
            "every order of a tree's 5 connections"
        );
        assert_eq!(
            texts(&r.type1, |t| &t.text),
            texts(&["c4 → x1·x2", "c3 → x4", "c1 → x5"], |t| t)
        );
        assert_eq!(
            texts(&r.type2, |t| &t.text),
            texts(&["c1 ≤ c5", "c3 ≤ c4", "c4 ≤ c2 + c1"], |t| t)
        );
    }
}

/// The flashlight's relations are the paper's up to its numbering of connections
/// (paper c1..c5 = receptacle–cap, stick–cap, receptacle–stick, receptacle–handle,
/// stick–handle): Type 2 is the one relation c3 ≤ c1·c5 + c2·c4, and Type 1 forbids
/// exactly the two states the paper lists (both ends on the receptacle without the
/// stick, both ends on the stick without the receptacle).
#[test]
fn flashlight_precedence_relations_are_the_papers() {
    let g = graph(&load_path(&repo("urdf/flashlight.urdf")));
    let r = relations(&g);
    assert!(r.type1_exact && r.type2_exact);
    let name = |k: usize| g.connections[k - 1].join("-");
    // The paper's numbering, as connection names.
    let paper = [
        "receptacle-cap",
        "stick-cap",
        "receptacle-stick",
        "receptacle-handle",
        "stick-handle",
    ];
    let to_paper = |k: usize| paper.iter().position(|p| *p == name(k)).unwrap() + 1;
    let [t2] = &r.type2[..] else {
        panic!("{:?}", r.type2)
    };
    let terms: BTreeSet<BTreeSet<usize>> = t2
        .terms
        .iter()
        .map(|t| t.iter().map(|&k| to_paper(k)).collect())
        .collect();
    assert!(t2.no_later && to_paper(t2.connection) == 3);
    assert_eq!(
        terms,
        BTreeSet::from([BTreeSet::from([1, 5]), BTreeSet::from([2, 4])])
    );
    let states: BTreeSet<BTreeSet<usize>> = r
        .type1
        .iter()
        .map(|t| t.state.iter().map(|&k| to_paper(k)).collect())
        .collect();
    assert_eq!(
        states,
        BTreeSet::from([BTreeSet::from([2, 5]), BTreeSet::from([1, 4])])
    );
}

/// A linear stack of `n` boxes: only contiguous splits keep both halves connected, so
/// the nodes are the n(n+1)/2 intervals, the trees Catalan(n − 1), and every order of
/// making the n − 1 joints is a sequence: (n − 1)!. At 24 parts every subset can slide
/// sideways, so only enumerating connected subsets keeps this fast.
#[test]
fn linear_stacks_match_the_closed_forms() {
    use ndbg::io::{build_assembly, primitives::cuboid, LoadOptions, RawPart};
    for n in [2usize, 3, 5, 8, 12, 24] {
        let raw = (0..n)
            .map(|k| {
                let mut m = cuboid([2.0, 2.0, 1.0]);
                m.map_vertices(|v| v + ndbg::geom::Vec3::new(0.0, 0.0, k as f64 + 0.5));
                RawPart {
                    name: format!("b{k:02}"),
                    source: "test".into(),
                    mesh: m,
                    pieces: Vec::new(),
                    pieces_from_groups: false,
                    axes: Vec::new(),
                }
            })
            .collect();
        let a = build_assembly("stack".into(), raw, Vec::new(), &LoadOptions::default()).unwrap();
        let g = graph(&rotated(&a, rotation(n as u64)));
        let catalan = (0..n as u128 - 1).fold(1u128, |c, k| c * 2 * (2 * k + 1) / (k + 2));
        let factorial: u128 = (1..n as u128).product();
        assert_eq!(g.nodes.len(), n * (n + 1) / 2, "n = {n}");
        assert_eq!(g.trees, catalan, "n = {n}");
        assert_eq!(g.sequences, factorial, "n = {n}");
        assert!(g.measures.linearizable);
        // Every box slides off sideways, in one direction.
        assert_eq!(g.measures.min_direction_changes, Some(0), "n = {n}");
        assert_eq!(
            g.measures.min_depth,
            Some((n as f64).log2().ceil() as u32),
            "n = {n}"
        );
        // Nothing constrains the order: no relation, and exactly so.
        if n <= 8 {
            let r = relations(&g);
            assert!(r.type1.is_empty() && r.type2.is_empty() && r.type1_exact && r.type2_exact);
        } else {
            assert!(
                matches!(g.precedence, Precedence::Skipped { .. }),
                "n = {n}"
            );
        }
    }
}

#[test]
fn interlocked_rings_have_no_tree() {
    let g = graph(&load_path(&repo("urdf/rings.urdf")));
    assert_eq!((g.trees, g.sequences), (0, 0));
    assert!(!g.measures.feasible && !g.measures.linearizable);
    assert_eq!(g.measures.min_depth, None);
    assert_eq!(g.measures.min_direction_changes, None);
}

#[test]
fn every_hyperarc_direction_lets_its_side_leave() {
    for model in ["flashlight", "pen", "stack"] {
        let a = rotated(
            &load_path(&repo(&format!("urdf/{model}.urdf"))),
            rotation(9),
        );
        let (g, n) = graph_and_ndbg(&a);
        let names = a.part_names();
        let index = |s: &String| names.iter().position(|x| x == s).unwrap() as u32;
        for h in &g.hyperarcs {
            let side: Vec<u32> = g.nodes[h.parts[0]].iter().map(index).collect();
            let rest: Vec<u32> = g.nodes[h.parts[1]].iter().map(index).collect();
            let dbg = n.dbg_at(ndbg::geom::Vec3::from(h.direction));
            assert!(
                !dbg.arcs()
                    .iter()
                    .any(|(x, y)| side.contains(x) && rest.contains(y)),
                "{model}: {:?} cannot leave {:?} along {:?}",
                g.nodes[h.parts[0]],
                g.nodes[h.parts[1]],
                h.direction
            );
        }
    }
}

/// The bolted stack comes apart with one reorientation at best: nuts up, then bolts,
/// base and plates each down; no order does it all one way (the nuts must go up).
#[test]
fn bolted_stack_needs_one_change_of_direction() {
    let g = graph(&load_path(&repo("urdf/stack.urdf")));
    assert_eq!(g.measures.min_direction_changes, Some(1));
}

/// The 23-part gearbox, by its design: the whole comes apart only by pulling one bolt
/// or by lifting the cover with all four (5 splits); the shaft with its sixteen gears
/// and spacers lifts out of the housing in one piece; and off the housing, the rings
/// leave only from the shaft's right end, the collar holding the left, so the shaft
/// with its first k rings parts from the other 16 − k, k = 0…15 (16 splits). The same
/// in another pose.
#[test]
fn gearbox_comes_apart_as_designed() {
    let a = load_path(&repo("urdf/gearbox.urdf"));
    let counts = |g: &ndbg::sequences::AndOrGraph| (g.nodes.len(), g.hyperarcs.len(), g.trees);
    let g = graph(&a);
    assert!(g.measures.feasible && g.measures.linearizable);
    let splits_of = |node: usize| g.hyperarcs.iter().filter(|h| h.node == node).count();
    assert_eq!(splits_of(0), 5);
    let node = |names: &[&str]| {
        let mut v: Vec<String> = names.iter().map(|s| s.to_string()).collect();
        v.sort();
        let k = g.nodes.iter().position(|n| {
            let mut n = n.clone();
            n.sort();
            n == v
        });
        k.unwrap_or_else(|| panic!("no node {v:?}"))
    };
    let rings: Vec<String> = (1..=16)
        .map(|k| format!("{}{k:02}", if k % 2 == 1 { "gear" } else { "spacer" }))
        .collect();
    let mut stack: Vec<&str> = rings.iter().map(String::as_str).collect();
    stack.push("shaft");
    let stack_node = node(&stack);
    assert!(g
        .hyperarcs
        .iter()
        .any(|h| h.parts.contains(&stack_node) && h.parts.contains(&node(&["housing"]))));
    assert_eq!(splits_of(stack_node), 16);
    assert_eq!(counts(&graph(&rotated(&a, rotation(5)))), counts(&g));
}

/// The bundled models and `more` (repository paths, named by them).
fn bundled_and(more: &[&str]) -> Vec<(String, Assembly)> {
    let more = more.iter().map(|m| (m.to_string(), load_path(&repo(m))));
    bundled().into_iter().chain(more).collect()
}

/// A stack (Wilson & Latombe §6: one acyclic DBG) comes apart one part at a time
/// along its one direction, in the order given: replayed by the separating-axis
/// sweeps, independent of the DBG. Products no one direction takes apart (the rings,
/// the gearbox's shaft and gears, the drawer) are no stack.
#[test]
fn stacks_come_apart_along_their_one_direction() {
    let mut stacks = 0;
    let models = bundled_and(&[
        "urdf/drawer.urdf",
        "urdf/gearbox.urdf",
        "meshes/puzzle2d.json",
    ]);
    for (name, a) in models {
        let g = graph(&a);
        let Some(stack) = &g.measures.stack else {
            assert!(
                ["rings", "urdf/drawer.urdf", "urdf/gearbox.urdf"].contains(&name.as_str()),
                "{name}: no stack"
            );
            continue;
        };
        stacks += 1;
        assert_eq!(stack.order.len(), a.parts.len(), "{name}");
        let mut left: Vec<String> = a.part_names();
        let mut steps = Vec::new();
        for p in &stack.order[..stack.order.len() - 1] {
            steps.push(ndbg::plan::Step {
                from: a
                    .part_names()
                    .into_iter()
                    .filter(|n| left.contains(n))
                    .collect(),
                moving: vec![p.clone()],
                motion: ndbg::plan::MotionKind::Translate,
                first: None,
                rotation: None,
                direction: stack.direction,
                cell: stack.cell,
                floats: None,
            });
            left.retain(|n| n != p);
        }
        let plan = ndbg::Plan {
            approximate: false,
            interference: None,
            parts: a.part_names(),
            feasible: true,
            steps,
            stuck: Vec::new(),
            instance: None,
        };
        let failures = ndbg::validate::replay(&a, &plan).unwrap();
        assert!(failures.is_empty(), "{name}: {failures:?}");
    }
    assert_eq!(stacks, 6);
}

/// The candidate sequences of infinitesimal translations (`andor --motion local`,
/// §6) include every real one: wherever translations to infinity take a product
/// apart, local motion does too, in no more depth. The drawer has candidates but no
/// real sequence (it needs two translations), nor have the interlocked rings and a
/// block shut in a frame, which touch nothing; SGAL's interlocked stick maze has no
/// candidate at all: no sequence of translations takes it apart monotonically.
#[test]
fn local_candidates_bound_the_translation_sequences() {
    let local = |a: &Assembly| {
        let s = Session::build_with(
            a.clone(),
            ndbg::blocking::Pairs::Lazy,
            std::sync::Arc::new(ndbg::blocking::Local),
        )
        .unwrap();
        s.and_or(false, 100_000, Weights::default()).unwrap().0
    };
    let maze = shared_data().map(|d| {
        let m = "sgal/stick_maze_4_interlocked/assembly.json";
        (m.to_string(), load_path(&d.join(m)))
    });
    let models = bundled_and(&[
        "urdf/drawer.urdf",
        "urdf/gearbox.urdf",
        "meshes/enclosed2d.json",
    ])
    .into_iter()
    .chain(maze);
    let mut compared = 0;
    let mut proved = 0;
    for (name, a) in models {
        let (real, candidates) = (graph(&a).measures, local(&a).measures);
        if real.feasible {
            assert!(candidates.feasible, "{name}");
            assert!(candidates.min_depth <= real.min_depth, "{name}");
            compared += 1;
        }
        match name.as_str() {
            "urdf/drawer.urdf" | "meshes/enclosed2d.json" | "rings" => {
                assert!(!real.feasible && candidates.feasible, "{name}")
            }
            "sgal/stick_maze_4_interlocked/assembly.json" => {
                assert!(!candidates.feasible, "{name}");
                proved += 1;
            }
            _ => assert!(real.feasible, "{name}"),
        }
    }
    assert_eq!(compared, 6);
    assert_eq!(proved, usize::from(shared_data().is_some()));
}
