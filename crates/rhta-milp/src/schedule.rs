//! The earliest schedule of a set of chosen petals: the arrival times when every vehicle
//! flies its petal and loiters only as long as windows and "after" gaps demand, including
//! gaps to targets on *other* vehicles' petals, which no single petal can know.
//!
//! The times are the least solution of difference constraints (travel along each petal,
//! window opens, gaps after predecessors), found in topological order; a cycle among them
//! (two petals that each wait for the other) or a closed window makes the choice infeasible.
//! For each petal the evaluation also reports which other petals its times depend on, which
//! is what a timing cut of the MILP needs (see `milp.rs`).

use std::collections::{BTreeSet, HashMap, VecDeque};

use crate::state::PlanState;
use crate::{Petal, Problem};

/// The one time tolerance of the crate, in seconds: a window's close or an obligation's
/// deadline counts as met up to it, and the schedule checker allows it on every inequality.
/// Mission times are at most about 1e5 s, where one ulp is about 1e-11 s.
pub const TIME_TOLERANCE: f64 = 1e-6;

/// The earliest schedule of a feasible choice of petals.
#[derive(Clone, Debug)]
pub(crate) struct Schedule {
    /// For each chosen petal, the arrival at each of its targets.
    pub(crate) times: Vec<Vec<f64>>,
    /// For each chosen petal, its score lost to waiting for other petals:
    /// the score at the petal's own arrivals minus the score at these, at least 0.
    pub(crate) loss: Vec<f64>,
    /// For each chosen petal, the length of its prefix through its last target that loses
    /// anything: every petal of that vehicle beginning with the same targets loses at least
    /// as much with the same other petals.
    pub(crate) losing_prefix: Vec<usize>,
    /// For each chosen petal, the other chosen petals the times of its losing prefix depend
    /// on, each as (position in the choice, length of the prefix that matters).
    pub(crate) depends_on: Vec<Vec<(usize, usize)>>,
}

/// Why a choice of petals cannot be flown: any choice holding petals that begin with these
/// prefixes, (position in the choice, prefix length), cannot, whatever else it holds. No
/// prefixes: the choice visits a target without one it must follow (which the MILP's
/// precedence rows exclude).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Conflict {
    pub(crate) prefixes: Vec<(usize, usize)>,
}

/// For each petal touched by `nodes`, the prefix they span: the petal's nodes that are
/// ancestors of a node always form a prefix, because travel chains each petal in order.
fn prefixes(nodes: impl IntoIterator<Item = (usize, usize)>) -> Vec<(usize, usize)> {
    let mut longest: std::collections::BTreeMap<usize, usize> = Default::default();
    for (c, i) in nodes {
        let entry = longest.entry(c).or_insert(0);
        *entry = (*entry).max(i + 1);
    }
    longest.into_iter().collect()
}

/// The petal nodes on or behind a cycle of the visits' order that runs through committed
/// visits, if there is one: a petal's target that a committed visit must follow (an
/// obligation), the committed visit, and a petal target that must follow it, back to the
/// first. Its times may all hold (at one place, with zero gaps), but no vehicle can go first:
/// each waits for a visit that waits for it. The constraint graph itself (`incoming`) holds
/// no committed visits; here each is a node of its own.
fn order_cycle_through_commitments(
    problem: &Problem,
    state: &PlanState,
    nodes: &[(usize, usize)],
    incoming: &[Vec<(usize, f64)>],
    target: impl Fn(usize) -> usize,
) -> Option<Vec<usize>> {
    let mut committed: HashMap<usize, usize> = HashMap::new();
    let mut edges: Vec<(usize, usize)> = Vec::new();
    for (u, from) in incoming.iter().enumerate() {
        edges.extend(from.iter().map(|&(w, _)| (w, u)));
    }
    let node_of_commitment = |k: usize, committed: &mut HashMap<usize, usize>| {
        let next = nodes.len() + committed.len();
        *committed.entry(k).or_insert(next)
    };
    for u in 0..nodes.len() {
        let j = target(u);
        for &(k, _) in &problem.predecessors[j] {
            if state.committed[k].is_some() {
                edges.push((node_of_commitment(k, &mut committed), u));
            }
        }
        for &s in &problem.successors[j] {
            if state.committed[s].is_some() {
                edges.push((u, node_of_commitment(s, &mut committed)));
            }
        }
    }
    if committed.is_empty() {
        return None;
    }
    let unsorted = on_or_behind_a_cycle(nodes.len() + committed.len(), &edges);
    (!unsorted.is_empty()).then(|| unsorted.into_iter().filter(|&u| u < nodes.len()).collect())
}

/// The nodes of the directed graph on `0..n` with `edges` that no topological order reaches
/// (those on a cycle or behind one), ascending: empty when the graph has no cycle (Kahn).
pub(crate) fn on_or_behind_a_cycle(n: usize, edges: &[(usize, usize)]) -> Vec<usize> {
    let mut outgoing: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut indegree = vec![0usize; n];
    for &(from, to) in edges {
        outgoing[from].push(to);
        indegree[to] += 1;
    }
    let mut queue: VecDeque<usize> = (0..n).filter(|&u| indegree[u] == 0).collect();
    while let Some(u) = queue.pop_front() {
        for &x in &outgoing[u] {
            indegree[x] -= 1;
            if indegree[x] == 0 {
                queue.push_back(x);
            }
        }
    }
    (0..n).filter(|&u| indegree[u] > 0).collect()
}

/// The earliest schedule of `chosen` (at most one petal per vehicle, each target at most
/// once) from `state`.
///
/// The times of a node depend only on its ancestors in the constraint graph, and adding
/// petals only adds constraints, so a conflict or a loss found here holds for every choice
/// that contains the same ancestor prefixes.
pub(crate) fn earliest_schedule(
    problem: &Problem,
    state: &PlanState,
    chosen: &[&Petal],
    discount: f64,
) -> Result<Schedule, Conflict> {
    // Nodes: (petal, position) flattened.
    let mut node_of: HashMap<usize, usize> = HashMap::new();
    let mut nodes: Vec<(usize, usize)> = Vec::new();
    for (c, petal) in chosen.iter().enumerate() {
        for (i, &j) in petal.targets.iter().enumerate() {
            node_of.insert(j, nodes.len());
            nodes.push((c, i));
        }
    }
    let target = |u: usize| chosen[nodes[u].0].targets[nodes[u].1];
    // base[u]: the constraints that do not depend on another node; edges: (from, weight).
    let mut base = vec![f64::NEG_INFINITY; nodes.len()];
    let mut incoming: Vec<Vec<(usize, f64)>> = vec![Vec::new(); nodes.len()];
    for (u, &(c, i)) in nodes.iter().enumerate() {
        let petal = chosen[c];
        let v = petal.vehicle;
        let j = petal.targets[i];
        if i == 0 {
            base[u] = state.ready[v] + state.travel(problem, v, j);
        } else {
            incoming[u].push((u - 1, problem.target_travel(v, petal.targets[i - 1], j)));
        }
        base[u] = base[u].max(problem.window(j).0);
        for &(k, gap) in &problem.predecessors[j] {
            if let Some((_, t)) = state.committed[k] {
                base[u] = base[u].max(t + gap);
            } else if let Some(&w) = node_of.get(&k) {
                incoming[u].push((w, gap));
            } else {
                // The predecessor is not visited at all, which the MILP's precedence rows
                // exclude: an inconsistent choice, reported with no prefixes.
                return Err(Conflict {
                    prefixes: Vec::new(),
                });
            }
        }
    }
    if let Some(on_cycle) =
        order_cycle_through_commitments(problem, state, &nodes, &incoming, target)
    {
        return Err(Conflict {
            prefixes: prefixes(on_cycle.into_iter().map(|u| nodes[u])),
        });
    }
    // Kahn's algorithm over the constraint graph.
    let mut outgoing: Vec<Vec<usize>> = vec![Vec::new(); nodes.len()];
    let mut indegree = vec![0usize; nodes.len()];
    for (u, edges) in incoming.iter().enumerate() {
        for &(w, _) in edges {
            outgoing[w].push(u);
            indegree[u] += 1;
        }
    }
    let mut queue: VecDeque<usize> = (0..nodes.len()).filter(|&u| indegree[u] == 0).collect();
    let mut time = vec![f64::NAN; nodes.len()];
    let mut ancestors: Vec<BTreeSet<usize>> = vec![BTreeSet::new(); nodes.len()];
    let mut done = 0;
    while let Some(u) = queue.pop_front() {
        done += 1;
        let mut t = base[u];
        let mut from = BTreeSet::from([u]);
        for &(w, weight) in &incoming[u] {
            t = t.max(time[w] + weight);
            from.extend(ancestors[w].iter().copied());
        }
        time[u] = t;
        ancestors[u] = from;
        if t > state.deadline[target(u)] + crate::TIME_TOLERANCE || !t.is_finite() {
            return Err(Conflict {
                prefixes: prefixes(ancestors[u].iter().map(|&a| nodes[a])),
            });
        }
        for &x in &outgoing[u] {
            indegree[x] -= 1;
            if indegree[x] == 0 {
                queue.push_back(x);
            }
        }
    }
    if done < nodes.len() {
        // Every node left is on or behind a cycle: the prefixes through them deadlock.
        return Err(Conflict {
            prefixes: prefixes(
                (0..nodes.len())
                    .filter(|&u| indegree[u] > 0)
                    .map(|u| nodes[u]),
            ),
        });
    }
    let mut times: Vec<Vec<f64>> = chosen.iter().map(|p| vec![0.0; p.targets.len()]).collect();
    let mut loss = vec![0.0; chosen.len()];
    let mut losing_prefix = vec![0usize; chosen.len()];
    for (u, &(c, i)) in nodes.iter().enumerate() {
        times[c][i] = time[u];
        let j = chosen[c].targets[i];
        let lost = problem.visit_score(j, chosen[c].arrivals[i], discount)
            - problem.visit_score(j, time[u], discount);
        if lost > 0.0 {
            loss[c] += lost;
            losing_prefix[c] = losing_prefix[c].max(i + 1);
        }
    }
    let mut feeding: Vec<BTreeSet<usize>> = vec![BTreeSet::new(); chosen.len()];
    for (u, &(c, i)) in nodes.iter().enumerate() {
        if i < losing_prefix[c] {
            feeding[c].extend(ancestors[u].iter().copied().filter(|&a| nodes[a].0 != c));
        }
    }
    let depends_on = feeding
        .into_iter()
        .map(|set| prefixes(set.into_iter().map(|a| nodes[a])))
        .collect();
    Ok(Schedule {
        times,
        loss,
        losing_prefix,
        depends_on,
    })
}
