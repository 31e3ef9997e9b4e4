//! Shared oracles of the property tests: small random graphs and brute force over every
//! simple path.

#![allow(dead_code, unreachable_pub)]

use proptest::prelude::*;
use uavplan_robust_path::{Path, UncertainGraph};

/// A random graph of 2 to `max_nodes` nodes and n - 1 to `max_arcs` interval arcs (parallel arcs
/// allowed, no self-loops), directed or not, with lower costs in [0, 4] and widths in
/// [0, 4] (some exactly 0), plus an origin and a goal.
pub fn small_graph(
    max_nodes: usize,
    max_arcs: usize,
) -> impl Strategy<Value = (UncertainGraph, usize, usize)> {
    (2..=max_nodes, any::<bool>()).prop_flat_map(move |(n, directed)| {
        let arc = (0..n, 1..n, 0u8..=8, prop_oneof![Just(0u8), 0u8..=8]).prop_map(
            move |(from, step, lower, width)| {
                // Costs on a 0.5 grid keep sums exact, so ties are real ties.
                (
                    from,
                    (from + step) % n,
                    lower as f64 / 2.0,
                    (lower + width) as f64 / 2.0,
                )
            },
        );
        // At least n - 1 arcs, so most graphs join most of their nodes.
        let arcs = prop::collection::vec(arc, (n - 1)..=max_arcs.max(n - 1));
        (arcs, 0..n, 0..n).prop_map(move |(arcs, origin, goal)| {
            let graph = UncertainGraph::from_intervals(n, directed, &arcs)
                .expect("generated arcs are valid");
            (graph, origin, goal)
        })
    })
}

/// Every simple path (no repeated node) from `origin` to `goal`, as arc lists; None when
/// there are more than `limit`.
pub fn simple_paths(
    graph: &UncertainGraph,
    origin: usize,
    goal: usize,
    limit: usize,
) -> Option<Vec<Path>> {
    fn walk(
        graph: &UncertainGraph,
        at: usize,
        goal: usize,
        visited: &mut Vec<bool>,
        arcs: &mut Vec<usize>,
        out: &mut Vec<Vec<usize>>,
        limit: usize,
    ) -> bool {
        if at == goal {
            out.push(arcs.clone());
            return out.len() <= limit;
        }
        for (next, arc) in graph.outgoing(at).collect::<Vec<_>>() {
            if visited[next] {
                continue;
            }
            visited[next] = true;
            arcs.push(arc);
            let ok = walk(graph, next, goal, visited, arcs, out, limit);
            arcs.pop();
            visited[next] = false;
            if !ok {
                return false;
            }
        }
        true
    }
    let mut visited = vec![false; graph.node_count()];
    visited[origin] = true;
    let mut out = Vec::new();
    if !walk(
        graph,
        origin,
        goal,
        &mut visited,
        &mut Vec::new(),
        &mut out,
        limit,
    ) {
        return None;
    }
    Some(
        out.into_iter()
            .map(|arcs| Path::from_arcs(graph, origin, arcs).expect("walked arcs chain"))
            .collect(),
    )
}

/// Sum of `f(arc)` over a path.
pub fn sum(path: &Path, f: impl Fn(usize) -> f64) -> f64 {
    path.arcs().iter().map(|&a| f(a)).sum()
}

/// Bellman-Ford shortest origin-goal distance under `cost(arc)`: an oracle that shares no
/// code with the crate's Dijkstra.
pub fn bellman_ford(
    graph: &UncertainGraph,
    origin: usize,
    goal: usize,
    cost: impl Fn(usize) -> f64,
) -> f64 {
    let mut d = vec![f64::INFINITY; graph.node_count()];
    d[origin] = 0.0;
    for _ in 0..graph.node_count() {
        let mut changed = false;
        for (a, arc) in graph.arcs().iter().enumerate() {
            let mut relax = |i: usize, j: usize| {
                if d[i] + cost(a) < d[j] {
                    d[j] = d[i] + cost(a);
                    changed = true;
                }
            };
            relax(arc.from(), arc.to());
            if !graph.is_directed() {
                relax(arc.to(), arc.from());
            }
        }
        if !changed {
            break;
        }
    }
    d[goal]
}

/// Whether `a` and `b` agree to a relative 1e-9 (absolute near 0).
pub fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs()))
}
