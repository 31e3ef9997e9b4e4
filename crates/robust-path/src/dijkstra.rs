//! Dijkstra's algorithm on any non-negative arc weight, and the nominal shortest path (mean
//! costs, thesis sec. 3.2).
//!
//! Searches run from the goal over incoming arcs, as ARSP does (sec. 3.5): the result is, for
//! every node, its successor towards the goal. One engine serves nominal Dijkstra, ARSP, the
//! minimum-variance path and each Bertsimas-Sim subproblem, so their times compare fairly.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use serde::Serialize;

use crate::graph::{Adjacency, Neighbour};
use crate::{Path, PlanError, UncertainArc, UncertainGraph};

/// Marks "no step" in a label array.
const NO_STEP: (u32, u32) = (u32::MAX, u32::MAX);

/// One step of a shortest-path tree: the next node and the arc that leads there.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Step {
    /// The next node (towards the goal, in a tree built from the goal).
    pub node: usize,
    /// The arc taken, an index into [`UncertainGraph::arcs`].
    pub arc: usize,
}

/// Shortest distances to one goal and every node's successor towards it.
#[derive(Clone, Debug, PartialEq)]
pub struct ShortestPathTree {
    goal: usize,
    distance: Vec<f64>,
    successor: Vec<(u32, u32)>,
}

impl ShortestPathTree {
    /// The goal (the root of the tree).
    pub fn goal(&self) -> usize {
        self.goal
    }

    /// Shortest distance from `node` to the goal; None when the goal cannot be reached from
    /// `node` (or `node` is not a node).
    pub fn distance(&self, node: usize) -> Option<f64> {
        self.distance.get(node).copied().filter(|d| d.is_finite())
    }

    /// The next node and arc from `node` towards the goal; None at the goal and where the goal
    /// cannot be reached.
    pub fn successor(&self, node: usize) -> Option<Step> {
        self.successor
            .get(node)
            .filter(|&&s| s != NO_STEP)
            .map(|&(node, arc)| Step {
                node: node as usize,
                arc: arc as usize,
            })
    }

    /// The tree path from `origin` to the goal; None when there is none.
    pub fn path_from(&self, origin: usize) -> Option<Path> {
        self.distance(origin)?;
        let mut nodes = vec![origin];
        let mut arcs = Vec::new();
        let mut at = origin;
        while at != self.goal {
            let step = self.successor(at)?;
            nodes.push(step.node);
            arcs.push(step.arc);
            at = step.node;
        }
        Some(Path::from_parts(nodes, arcs))
    }
}

/// Which way a search runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Direction {
    /// From the goal over incoming arcs: labels are distances *to* the root, steps successors.
    TowardsRoot,
    /// From the origin over outgoing arcs: labels are distances *from* the root, steps
    /// predecessors.
    FromRoot,
}

/// When a search may stop early.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Stop {
    /// Stop once this node is settled.
    pub(crate) at: Option<usize>,
    /// Stop before settling a label above this.
    pub(crate) beyond: f64,
}

impl Stop {
    /// Search the whole graph.
    pub(crate) const NEVER: Stop = Stop {
        at: None,
        beyond: f64::INFINITY,
    };

    /// Stop once `node` is settled.
    pub(crate) fn at(node: usize) -> Stop {
        Stop {
            at: Some(node),
            beyond: f64::INFINITY,
        }
    }
}

/// A heap entry, smallest distance first, then smallest node (for determinism).
#[derive(Clone, Copy, PartialEq)]
struct Entry {
    distance: f64,
    node: u32,
}

impl Eq for Entry {}

impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .distance
            .total_cmp(&self.distance)
            .then_with(|| other.node.cmp(&self.node))
    }
}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// Dijkstra from `root`. `weight(entry)` gives the weight of the arc of an adjacency entry
/// (which carries the arc's index, mean and variance); it must be >= 0 (checked as arcs are
/// relaxed).
/// `on_settle(node, step)` runs once per node as it is settled (its label final), with its
/// final step `(via, arc)` (None at the root), so callers can carry more labels along the
/// tree (ARSP's M and V): `via` is settled before `node`. With `stop.at`, the search stops
/// once that node is settled; it also stops before settling any label above `stop.beyond`.
/// After a stop, labels not settled may be tentative; a label `<= stop.beyond` is final.
///
/// An infinite weight, or a label that overflows to infinity, would make a node the search
/// can reach look unreachable: that is [`PlanError::WeightOverflow`], reported when it leaves
/// a reachable node without a label (with `stop.at`, when that node is reachable and was not
/// settled). An overflow beside a finite label, or with a finite `stop.beyond`, changes
/// nothing.
pub(crate) fn search<W, U>(
    graph: &UncertainGraph,
    root: usize,
    direction: Direction,
    stop: Stop,
    weight: W,
    on_settle: U,
) -> Result<ShortestPathTree, PlanError>
where
    W: Fn(&Neighbour) -> f64,
    U: FnMut(usize, Option<(usize, usize)>),
{
    guided_search(graph, root, direction, stop, weight, |_| 0.0, on_settle)
}

/// [`search`] guided by a consistent potential (A*): nodes are settled in order of
/// `label + potential(node)`, which must never overestimate the rest of the way to the
/// search's target (`potential(i) <= weight(j -> i) + potential(j)` for every step, and 0 at
/// the target). Labels settled are exact; `stop.beyond` applies to `label + potential`.
pub(crate) fn guided_search<W, H, U>(
    graph: &UncertainGraph,
    root: usize,
    direction: Direction,
    stop: Stop,
    weight: W,
    potential: H,
    mut on_settle: U,
) -> Result<ShortestPathTree, PlanError>
where
    W: Fn(&Neighbour) -> f64,
    H: Fn(usize) -> f64,
    U: FnMut(usize, Option<(usize, usize)>),
{
    let n = graph.node_count();
    let adjacency: &Adjacency = match direction {
        Direction::TowardsRoot => graph.incoming_adjacency(),
        Direction::FromRoot => graph.outgoing_adjacency(),
    };
    let arcs = graph.arcs();
    let mut distance = vec![f64::INFINITY; n];
    let mut step = vec![NO_STEP; n];
    let mut heap = BinaryHeap::with_capacity(n);
    // Relaxations whose label overflowed, as (node, arc): rare, so a list, checked at the end.
    let mut overflows: Vec<(u32, u32)> = Vec::new();
    // Whether the heap ran dry (no stop cut the search short).
    let mut exhausted = true;
    distance[root] = 0.0;
    heap.push(Entry {
        distance: potential(root),
        node: root as u32,
    });
    while let Some(Entry {
        distance: key,
        node,
    }) = heap.pop()
    {
        let i = node as usize;
        let d = distance[i];
        // The same expression as at the push, so the latest entry of a node matches exactly.
        if key > d + potential(i) {
            continue;
        }
        if key > stop.beyond {
            exhausted = false;
            break;
        }
        let (via, arc) = step[i];
        on_settle(i, (via != u32::MAX).then_some((via as usize, arc as usize)));
        if stop.at == Some(i) {
            exhausted = false;
            break;
        }
        for entry in adjacency.of(i) {
            let (j, arc) = (entry.node, entry.arc);
            let w = weight(entry);
            if w.is_nan() || w < 0.0 {
                let a = &arcs[arc as usize];
                return Err(PlanError::InvalidWeight {
                    arc: arc as usize,
                    from: a.from(),
                    to: a.to(),
                    weight: w,
                });
            }
            let candidate = d + w;
            let jj = j as usize;
            // `d` is finite (the node was settled): an infinite candidate is an overflow.
            if candidate == f64::INFINITY {
                overflows.push((j, arc));
                continue;
            }
            if candidate < distance[jj] {
                distance[jj] = candidate;
                step[jj] = (node, arc);
                heap.push(Entry {
                    distance: candidate + potential(jj),
                    node: j,
                });
            }
        }
    }
    // Past a finite `stop.beyond`, an infinite label is only one more label beyond it.
    if exhausted
        && stop.beyond == f64::INFINITY
        && let Some(&(_, arc)) = overflows
            .iter()
            .find(|&&(j, _)| distance[j as usize] == f64::INFINITY)
    {
        // Unlabelled after an overflow: it matters to a full search, and to a search for
        // one node when that node is reachable at all (else "no path" is the truth).
        let matters = match stop.at {
            None => true,
            Some(target) => graph.reaches(adjacency, root, target),
        };
        if matters {
            let a = &arcs[arc as usize];
            return Err(PlanError::WeightOverflow {
                arc: arc as usize,
                from: a.from(),
                to: a.to(),
            });
        }
    }
    Ok(ShortestPathTree {
        goal: root,
        distance,
        successor: step,
    })
}

/// [`search`] towards `goal` for the tree alone, no labels carried along it.
fn tree_to_goal(
    graph: &UncertainGraph,
    goal: usize,
    stop: Stop,
    weight: impl Fn(&Neighbour) -> f64,
) -> Result<ShortestPathTree, PlanError> {
    search(graph, goal, Direction::TowardsRoot, stop, weight, |_, _| {})
}

/// Dijkstra towards `goal` with any non-negative weight of the arcs.
///
/// Errors: the goal is not a node; a weight is negative or NaN (naming the arc).
pub fn shortest_path_tree(
    graph: &UncertainGraph,
    goal: usize,
    weight: impl Fn(&UncertainArc) -> f64,
) -> Result<ShortestPathTree, PlanError> {
    PlanError::check_node("goal", goal, graph.node_count())?;
    let arcs = graph.arcs();
    tree_to_goal(graph, goal, Stop::NEVER, |e| weight(&arcs[e.arc as usize]))
}

/// The nominal shortest-path tree: Dijkstra towards `goal` on mean costs (ARSP with
/// alpha = 0, without the M and V labels).
pub fn nominal_tree(graph: &UncertainGraph, goal: usize) -> Result<ShortestPathTree, PlanError> {
    PlanError::check_node("goal", goal, graph.node_count())?;
    tree_to_goal(graph, goal, Stop::NEVER, |e| e.mean)
}

/// The nominal shortest path from `origin` to `goal` (mean costs); None when the goal cannot
/// be reached. Stops as soon as the origin is settled.
pub fn nominal_path(
    graph: &UncertainGraph,
    origin: usize,
    goal: usize,
) -> Result<Option<Path>, PlanError> {
    single_pair(graph, origin, goal, |e| e.mean)
}

/// The shortest `origin`-`goal` path under `weight(entry)`; stops once the origin is
/// settled.
pub(crate) fn single_pair(
    graph: &UncertainGraph,
    origin: usize,
    goal: usize,
    weight: impl Fn(&Neighbour) -> f64,
) -> Result<Option<Path>, PlanError> {
    PlanError::check_ends(origin, goal, graph.node_count())?;
    let tree = tree_to_goal(graph, goal, Stop::at(origin), weight)?;
    Ok(tree.path_from(origin))
}

/// The shortest `origin`-`goal` path under `weight(entry)` if its length is at most
/// `cutoff`, None otherwise (or when there is no path), by a search from the goal guided
/// towards the origin by `potential` (see [`guided_search`]; use `|_| 0.0` for plain
/// Dijkstra). Settles only nodes whose label plus potential is at most `cutoff`.
pub(crate) fn guided_single_pair_within(
    graph: &UncertainGraph,
    origin: usize,
    goal: usize,
    cutoff: f64,
    weight: impl Fn(&Neighbour) -> f64,
    potential: impl Fn(usize) -> f64,
) -> Result<Option<(f64, Path)>, PlanError> {
    let stop = Stop {
        at: Some(origin),
        beyond: cutoff,
    };
    let tree = guided_search(
        graph,
        goal,
        Direction::TowardsRoot,
        stop,
        weight,
        potential,
        |_, _| {},
    )?;
    // The origin's potential is 0: its label was settled iff it is at most `cutoff`.
    Ok(match tree.distance(origin) {
        Some(d) if d <= cutoff => tree.path_from(origin).map(|p| (d, p)),
        _ => None,
    })
}

/// Shortest distances from `origin` to every node under `weight(entry)` (infinite where
/// unreachable).
pub(crate) fn distances_from(
    graph: &UncertainGraph,
    origin: usize,
    weight: impl Fn(&Neighbour) -> f64,
) -> Result<Vec<f64>, PlanError> {
    let tree = search(
        graph,
        origin,
        Direction::FromRoot,
        Stop::NEVER,
        weight,
        |_, _| {},
    )?;
    Ok(tree.distance)
}

/// Shortest `origin`-`goal` distance under `weight(entry)`; None when unreachable.
pub(crate) fn single_pair_distance(
    graph: &UncertainGraph,
    origin: usize,
    goal: usize,
    weight: impl Fn(&Neighbour) -> f64,
) -> Result<Option<f64>, PlanError> {
    let tree = tree_to_goal(graph, goal, Stop::at(origin), weight)?;
    Ok(tree.distance(origin))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Runs nominal Dijkstra from `origin` to `goal` on a directed interval graph.
    fn check(
        arcs: &[(usize, usize, f64, f64)],
        origin: usize,
        goal: usize,
        want: Option<&[usize]>,
    ) {
        let n = arcs.iter().map(|a| a.0.max(a.1)).max().unwrap_or(0) + 1;
        let g =
            UncertainGraph::from_intervals(n.max(origin + 1).max(goal + 1), true, arcs).unwrap();
        let path = nominal_path(&g, origin, goal).unwrap();
        assert_eq!(path.as_ref().map(|p| p.nodes()), want);
        let tree = nominal_tree(&g, goal).unwrap();
        assert_eq!(tree.path_from(origin), path);
        if let Some(p) = path {
            let sum: f64 = p.arcs().iter().map(|&a| g.arc(a).mean()).sum();
            assert!((tree.distance(origin).unwrap() - sum).abs() < 1e-12);
        }
    }

    #[test]
    fn nominal_paths() {
        // Two routes 0 -> 3: via 1 (mean 2 + 2) and via 2 (mean 1 + 2.5).
        let arcs = [
            (0, 1, 1.0, 3.0),
            (1, 3, 1.0, 3.0),
            (0, 2, 0.0, 2.0),
            (2, 3, 2.0, 3.0),
        ];
        check(&arcs, 0, 3, Some(&[0, 2, 3]));
        check(&arcs, 3, 0, None);
        check(&arcs, 2, 2, Some(&[2]));
        check(&[(0, 1, 1.0, 1.0)], 0, 2, None);
    }

    #[test]
    fn weights_must_not_be_negative() {
        let g = UncertainGraph::from_intervals(2, true, &[(0, 1, 1.0, 2.0)]).unwrap();
        let e = shortest_path_tree(&g, 1, |a| -a.mean()).unwrap_err();
        assert_eq!(
            e.to_string(),
            "arc 0 (0 -> 1) has weight -1.5; Dijkstra needs weights >= 0"
        );
        let e = nominal_path(&g, 0, 2).unwrap_err();
        assert_eq!(
            e.to_string(),
            "the goal is node 2, but the graph's nodes are 0 to 1"
        );
    }

    /// A weight that overflowed to infinity made its node look unreachable, so a planner
    /// reported "no path" where there was one: now the overflow is the error, and only where
    /// it hides a node the search can reach.
    #[test]
    fn an_overflow_is_an_error_not_a_missing_path() {
        // 0 -> 1 -> 2, and 3 -> 4 apart; weights f64::MAX (or inf) on every arc.
        let g = UncertainGraph::from_intervals(
            5,
            true,
            &[(0, 1, 1.0, 1.0), (1, 2, 1.0, 1.0), (3, 4, 1.0, 1.0)],
        )
        .unwrap();
        let overflow = |e: PlanError| {
            assert_eq!(
                e,
                PlanError::WeightOverflow {
                    arc: 0,
                    from: 0,
                    to: 1
                }
            );
            assert_eq!(
                e.to_string(),
                "the weight of arc 0 (0 -> 1), or of a path through it, is too large for a \
                 64-bit float (it overflows to infinity)"
            );
        };
        // One step of f64::MAX is finite; the second overflows.
        overflow(single_pair(&g, 0, 2, |_| f64::MAX).unwrap_err());
        overflow(shortest_path_tree(&g, 2, |_| f64::MAX).unwrap_err());
        let e = single_pair(&g, 0, 2, |e| if e.arc == 1 { f64::INFINITY } else { 1.0 });
        assert_eq!(
            e.unwrap_err(),
            PlanError::WeightOverflow {
                arc: 1,
                from: 1,
                to: 2
            }
        );
        // The node the overflow hides is not the origin's way, or the origin is truly cut
        // off: the answers stand.
        let path = single_pair(&g, 1, 2, |_| f64::MAX).unwrap().unwrap();
        assert_eq!(path.nodes(), &[1, 2]);
        assert_eq!(single_pair(&g, 3, 2, |_| f64::MAX).unwrap(), None);
        assert_eq!(single_pair(&g, 4, 2, |_| f64::MAX).unwrap(), None);
        // Past a finite cutoff, an overflowed label is just one more label beyond it.
        let within = guided_single_pair_within(&g, 0, 2, 1e300, |_| f64::MAX, |_| 0.0);
        assert_eq!(within.unwrap(), None);
        // An overflow beside a finite label changes nothing.
        let parallel =
            UncertainGraph::from_intervals(2, true, &[(0, 1, 1.0, 1.0), (0, 1, 2.0, 2.0)]).unwrap();
        let tree = shortest_path_tree(&parallel, 1, |a| {
            if a.lower() == 1.0 {
                f64::INFINITY
            } else {
                a.lower()
            }
        })
        .unwrap();
        assert_eq!(tree.distance(0), Some(2.0));
    }

    #[test]
    fn distances_from_run_forward() {
        let g =
            UncertainGraph::from_intervals(3, true, &[(0, 1, 1.0, 1.0), (1, 2, 2.0, 2.0)]).unwrap();
        assert_eq!(
            distances_from(&g, 0, |e| g.arc(e.arc as usize).lower()).unwrap(),
            vec![0.0, 1.0, 3.0]
        );
        let d = single_pair_distance(&g, 0, 2, |e| g.arc(e.arc as usize).lower() + e.arc as f64)
            .unwrap();
        assert_eq!(d, Some(4.0));
    }
}
