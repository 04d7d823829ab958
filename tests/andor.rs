//! AND/OR graphs of all sequences, from the bundled meshes and generated stacks.

mod common;

use common::*;
use ndbg::andor::and_or_graph;
use ndbg::geom::Assembly;
use ndbg::ndbg::Ndbg;

/// The AND/OR graph of `a`, with the NDBG it came from.
fn graph_and_ndbg(a: &Assembly) -> (ndbg::andor::AndOrGraph, Ndbg) {
    let s = Solved::of(a);
    let g = and_or_graph(&s.ctx(), false, 100_000).unwrap();
    (g, s.ndbg)
}

fn graph(a: &Assembly) -> ndbg::andor::AndOrGraph {
    graph_and_ndbg(a).0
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
    for model in ["flashlight", "stack"] {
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
                !dbg.arcs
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
