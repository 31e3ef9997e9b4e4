//! The cost map: shortest paths between every ordered pair of vehicles and targets, and
//! its repair after a graph update.

use std::collections::{BTreeMap, HashSet};

use serde::{Deserialize, Serialize};
use uavplan_geom::Point;

use crate::dijkstra::{NO_NODE, ShortestPathTree};
use crate::parallel::{map_slice, map_slice_mut};
use crate::{GraphDelta, NodeIndex, NodeKey, VisibilityGraph};

/// Shortest-path trees from every vehicle and target over a [`VisibilityGraph`].
///
/// The map belongs to one graph: pass that graph, and the deltas of its updates in order,
/// to [`CostMap::refresh`], [`CostMap::path`] and [`CostMap::table`].
#[derive(Clone, Debug, Default)]
pub struct CostMap {
    trees: BTreeMap<NodeKey, ShortestPathTree>,
}

/// How much work a [`CostMap::refresh`] did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct RefreshStats {
    /// Rows computed by a full Dijkstra (new or moved sources).
    pub recomputed: usize,
    /// Rows repaired in place.
    pub repaired: usize,
    /// Labels reset and recomputed in the repaired rows (nodes below a lost tree edge).
    pub relabelled: usize,
    /// Rows dropped with their source.
    pub dropped: usize,
}

/// One shortest path between two vehicles or targets.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TerminalPath {
    /// Its length.
    pub length: f64,
    /// The nodes it passes, from the start to the end, both included.
    pub nodes: Vec<NodeKey>,
    /// Their positions.
    pub waypoints: Vec<Point>,
}

/// The cost map as a table over the vehicles and targets, in canonical order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CostTable {
    /// Row and column order: vehicles by id, then targets by id.
    pub nodes: Vec<NodeKey>,
    /// `cost[i][j]`: the length from `nodes[i]` to `nodes[j]`, `None` when unreachable.
    pub cost: Vec<Vec<Option<f64>>>,
    /// `paths[i][j]`: the waypoints of that path, `None` when unreachable.
    pub paths: Vec<Vec<Option<Vec<Point>>>>,
}

impl CostMap {
    /// Dijkstra from every vehicle and target, in parallel.
    pub fn compute(graph: &VisibilityGraph) -> CostMap {
        let sources: Vec<(NodeKey, NodeIndex)> = graph
            .nodes()
            .into_iter()
            .filter(|n| n.0.is_terminal())
            .map(|n| (n.0, n.1))
            .collect();
        let work = sources.len() * graph.slot_capacity();
        let trees = map_slice(&sources, work, |&(key, slot)| {
            (key, ShortestPathTree::compute(graph, slot))
        });
        CostMap {
            trees: trees.into_iter().collect(),
        }
    }

    /// Repairs the map after `graph` was updated by the change that returned `delta`.
    ///
    /// Thesis sec. 2.3 reruns every Dijkstra; here a row is recomputed only when its source
    /// is new or moved. Every other row is repaired in place, in two steps that together
    /// leave every label exact:
    /// 1. the nodes below a tree edge that went are relabelled from their neighbours outside
    ///    those subtrees, by a Dijkstra over the relabelled nodes only (labels elsewhere stay
    ///    exact: their tree paths are intact, and removing edges never shortens a path);
    /// 2. every added edge that improves a label seeds a Dijkstra that spreads the
    ///    improvement as far as it reaches.
    pub fn refresh(&mut self, graph: &VisibilityGraph, delta: &GraphDelta) -> RefreshStats {
        let mut stats = RefreshStats::default();
        for (_, key) in &delta.removed_nodes {
            if self.trees.remove(key).is_some() {
                stats.dropped += 1;
            }
        }
        let removed: HashSet<NodeIndex> = delta.removed_nodes.iter().map(|n| n.0).collect();
        let fresh: Vec<(NodeKey, NodeIndex)> = delta
            .added_nodes
            .iter()
            .chain(&delta.moved_nodes)
            .filter(|n| n.1.is_terminal())
            .map(|&(slot, key)| (key, slot))
            .collect();
        let fresh_keys: HashSet<NodeKey> = fresh.iter().map(|f| f.0).collect();
        let capacity = graph.slot_capacity();
        let mut kept: Vec<&mut ShortestPathTree> = self
            .trees
            .iter_mut()
            .filter(|(key, _)| !fresh_keys.contains(key))
            .map(|(_, tree)| tree)
            .collect();
        let work = kept.len() * capacity;
        let relabelled = map_slice_mut(&mut kept, work, |tree| {
            repair(tree, graph, delta, &removed, capacity)
        });
        stats.repaired = relabelled.len();
        stats.relabelled = relabelled.into_iter().sum();
        let recomputed = map_slice(&fresh, fresh.len() * capacity, |&(key, slot)| {
            (key, ShortestPathTree::compute(graph, slot))
        });
        stats.recomputed += recomputed.len();
        self.trees.extend(recomputed);
        stats
    }

    /// The vehicles and targets, in canonical order.
    pub fn terminals(&self) -> Vec<NodeKey> {
        self.trees.keys().copied().collect()
    }

    /// The shortest-path length from `from` to `to`; `None` when either is unknown or `to`
    /// cannot be reached.
    pub fn cost(&self, from: NodeKey, to: NodeKey) -> Option<f64> {
        let tree = self.trees.get(&from)?;
        let slot = *self.trees.get(&to).map(|t| &t.source)?;
        let d = tree.distance[slot as usize];
        d.is_finite().then_some(d)
    }

    /// The shortest path from `from` to `to` on `graph` (the graph this map belongs to).
    pub fn path(
        &self,
        graph: &VisibilityGraph,
        from: NodeKey,
        to: NodeKey,
    ) -> Option<TerminalPath> {
        let length = self.cost(from, to)?;
        let tree = &self.trees[&from];
        let mut slot = self.trees[&to].source;
        let mut slots = vec![slot];
        while slot != tree.source {
            slot = tree.predecessor[slot as usize];
            if slot == NO_NODE {
                return None;
            }
            slots.push(slot);
        }
        slots.reverse();
        Some(TerminalPath {
            length,
            nodes: slots.iter().filter_map(|&s| graph.key(s)).collect(),
            waypoints: slots.iter().filter_map(|&s| graph.position(s)).collect(),
        })
    }

    /// The whole map as a table.
    pub fn table(&self, graph: &VisibilityGraph) -> CostTable {
        let nodes = self.terminals();
        let cost = nodes
            .iter()
            .map(|&a| nodes.iter().map(|&b| self.cost(a, b)).collect())
            .collect();
        let paths = nodes
            .iter()
            .map(|&a| {
                nodes
                    .iter()
                    .map(|&b| self.path(graph, a, b).map(|p| p.waypoints))
                    .collect()
            })
            .collect();
        CostTable { nodes, cost, paths }
    }

    /// Whether both maps have the same rows and every cost agrees to a relative `1e-12`
    /// (two equally short paths may sum their lengths in another order).
    pub fn agrees_with(&self, other: &CostMap) -> bool {
        let keys = self.terminals();
        keys == other.terminals()
            && keys.iter().all(|&a| {
                keys.iter()
                    .all(|&b| match (self.cost(a, b), other.cost(a, b)) {
                        (None, None) => true,
                        (Some(x), Some(y)) => {
                            (x - y).abs() <= 1e-12 * x.abs().max(y.abs()).max(1.0)
                        }
                        _ => false,
                    })
            })
    }
}

/// Repairs one tree in place; returns how many labels it reset.
fn repair(
    tree: &mut ShortestPathTree,
    graph: &VisibilityGraph,
    delta: &GraphDelta,
    removed: &HashSet<NodeIndex>,
    capacity: usize,
) -> usize {
    tree.resize(capacity);
    let mut cut = Vec::new();
    for &(a, b) in &delta.removed_edges {
        for (parent, child) in [(a, b), (b, a)] {
            if tree.predecessor[child as usize] == parent && !removed.contains(&child) {
                cut.push(child);
            }
        }
    }
    for &slot in removed {
        tree.clear(slot);
    }
    let relabelled = if cut.is_empty() {
        0
    } else {
        tree.reattach_subtrees(graph, &cut)
    };
    tree.relax_added_edges(graph, &delta.added_edges);
    relabelled
}
