//! The cost map: shortest paths between every ordered pair of vehicles and targets, and
//! its repair after a graph update.

use std::collections::{BTreeMap, HashSet};

use serde::{Deserialize, Serialize};
use uavplan_geom::Point;

use crate::dijkstra::{NO_NODE, ShortestPathTree};
use crate::parallel::{map_slice, map_slice_mut};
use crate::{GraphDelta, GraphVersion, NodeIndex, NodeKey, VisibilityGraph};

/// Shortest-path trees over a [`VisibilityGraph`], rooted at every vehicle and target
/// ([`CostMap::compute`]) or at every target only ([`CostMap::to_targets`]).
///
/// The map belongs to one graph: pass that graph, and the deltas of its updates in order,
/// to [`CostMap::refresh`], [`CostMap::path`] and [`CostMap::table`]. The map remembers the
/// [`GraphVersion`] it is exact for, and those functions panic when given another graph, or
/// a delta that does not lead from that version to the graph's.
#[derive(Clone, Debug, Default)]
pub struct CostMap {
    roots: Roots,
    /// The version of the graph the trees are exact for.
    version: GraphVersion,
    trees: BTreeMap<NodeKey, ShortestPathTree>,
    /// Every vehicle and target of the graph, rooted or not, with its slot.
    terminals: BTreeMap<NodeKey, NodeIndex>,
}

/// Which vehicles and targets a [`CostMap`] grows its shortest-path trees from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Roots {
    /// Every vehicle and every target: a cost between any two of them, read from the tree
    /// of the first.
    #[default]
    Terminals,
    /// Every target only: a cost from any vehicle or target *to a target*, read from the
    /// target's tree (the graph is undirected, so it is the same length). This is all a task
    /// assigner needs, and a moved vehicle then costs no Dijkstra at all: only its own label
    /// in each tree is recomputed.
    Targets,
}

impl Roots {
    fn roots(self, key: NodeKey) -> bool {
        match self {
            Roots::Terminals => key.is_terminal(),
            Roots::Targets => matches!(key, NodeKey::Target(_)),
        }
    }
}

/// How much work a [`CostMap::refresh`] did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct RefreshStats {
    /// Rows computed by a full Dijkstra (new or moved sources).
    pub recomputed: usize,
    /// Rows repaired in place.
    pub repaired: usize,
    /// Labels reset and recomputed in the repaired rows: the nodes below a lost tree edge,
    /// and the vehicles and targets that moved or lost their own tree edge.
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
    /// Dijkstra from every vehicle and target, in parallel ([`Roots::Terminals`]).
    pub fn compute(graph: &VisibilityGraph) -> CostMap {
        CostMap::with_roots(graph, Roots::Terminals)
    }

    /// Dijkstra from every target only, in parallel ([`Roots::Targets`]): costs and paths
    /// from any vehicle or target to a target.
    ///
    /// ```
    /// use uavplan_costmap::{CostMap, NodeKey, Scene, VisibilityGraph};
    /// use uavplan_geom::Point;
    ///
    /// let scene = Scene {
    ///     vehicles: vec![(1, Point::new(0.0, 0.0))],
    ///     targets: vec![(1, Point::new(3.0, 4.0)), (2, Point::new(3.0, 0.0))],
    ///     obstacles: vec![],
    ///     bounds: None,
    /// };
    /// let graph = VisibilityGraph::build(&scene)?;
    /// let costs = CostMap::to_targets(&graph);
    /// assert_eq!(costs.cost(NodeKey::Vehicle(1), NodeKey::Target(1)), Some(5.0));
    /// assert_eq!(costs.cost(NodeKey::Target(2), NodeKey::Target(1)), Some(4.0));
    /// // No tree grows from the vehicle, so nothing leads to it.
    /// assert_eq!(costs.cost(NodeKey::Target(1), NodeKey::Vehicle(1)), None);
    /// # Ok::<(), uavplan_costmap::CostmapError>(())
    /// ```
    pub fn to_targets(graph: &VisibilityGraph) -> CostMap {
        CostMap::with_roots(graph, Roots::Targets)
    }

    /// Dijkstra from every node that `roots` roots, in parallel.
    pub fn with_roots(graph: &VisibilityGraph, roots: Roots) -> CostMap {
        let terminals: BTreeMap<NodeKey, NodeIndex> = graph
            .nodes()
            .into_iter()
            .filter(|n| n.0.is_terminal())
            .map(|n| (n.0, n.1))
            .collect();
        let sources: Vec<(NodeKey, NodeIndex)> = terminals
            .iter()
            .filter(|(key, _)| roots.roots(**key))
            .map(|(&key, &slot)| (key, slot))
            .collect();
        let work = sources.len() * graph.slot_capacity();
        let trees = map_slice(&sources, work, |&(key, slot)| {
            (key, ShortestPathTree::compute(graph, slot))
        });
        CostMap {
            roots,
            version: graph.version(),
            trees: trees.into_iter().collect(),
            terminals,
        }
    }

    /// The nodes this map grows its trees from.
    pub fn roots(&self) -> Roots {
        self.roots
    }

    /// Repairs the map after `graph` was updated by the change that returned `delta`.
    ///
    /// Thesis sec. 2.3 reruns every Dijkstra; here a row is recomputed only when its source
    /// is new or moved. Every other row is repaired in place, in three steps that together
    /// leave every label exact:
    /// 1. the nodes below a tree edge between corners (or the source) that went are
    ///    relabelled from their neighbours outside those subtrees, by a Dijkstra over the
    ///    relabelled nodes only (labels elsewhere stay exact: their tree paths are intact,
    ///    and removing edges never shortens a path);
    /// 2. every added edge between corners (or the source) that improves a label seeds a
    ///    Dijkstra that spreads the improvement as far as it reaches;
    /// 3. a vehicle or target other than the source is a leaf of every tree (paths never
    ///    pass through it), so a changed edge at one changes its own label only, with no
    ///    search at all: a new edge lowers it if it is shorter (O(1)); a lost tree edge, or
    ///    a move, has it recomputed from its neighbours' labels, now exact. A moved vehicle
    ///    costs only this in a [`Roots::Targets`] map.
    ///
    /// # Panics
    ///
    /// When `delta` does not lead from the graph this map is exact for to `graph` (a delta
    /// skipped, given twice or out of order, or of another graph): the repair would be
    /// wrong.
    pub fn refresh(&mut self, graph: &VisibilityGraph, delta: &GraphDelta) -> RefreshStats {
        let (before, after) = delta.versions();
        assert!(
            before == self.version && after == graph.version(),
            "CostMap::refresh: the map is of graph version {:?}, the delta leads from {before:?} \
             to {after:?} and the graph is at {:?}: give every delta once, in order, with the \
             graph it came from",
            self.version,
            graph.version(),
        );
        self.version = after;
        let mut stats = RefreshStats::default();
        for (_, key) in &delta.removed_nodes {
            self.terminals.remove(key);
            if self.trees.remove(key).is_some() {
                stats.dropped += 1;
            }
        }
        for &(slot, key) in &delta.added_nodes {
            if key.is_terminal() {
                self.terminals.insert(key, slot);
            }
        }
        let roots = self.roots;
        let fresh: Vec<(NodeKey, NodeIndex)> = delta
            .added_nodes
            .iter()
            .chain(&delta.moved_nodes)
            .filter(|n| roots.roots(n.1))
            .map(|&(slot, key)| (key, slot))
            .collect();
        let fresh_keys: HashSet<NodeKey> = fresh.iter().map(|f| f.0).collect();
        let capacity = graph.slot_capacity();
        let changes = Changes::of(graph, delta, self.terminals.values().copied());
        let mut kept: Vec<&mut ShortestPathTree> = self
            .trees
            .iter_mut()
            .filter(|(key, _)| !fresh_keys.contains(key))
            .map(|(_, tree)| tree)
            .collect();
        let work = kept.len() * changes.work();
        let relabelled = map_slice_mut(&mut kept, work, |tree| {
            repair(tree, graph, &changes, capacity)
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
        self.terminals.keys().copied().collect()
    }

    /// The tree a cost from `from` to `to` is read from, and the slot to read it at: the
    /// tree of `from` in a [`Roots::Terminals`] map, the tree of `to` in a
    /// [`Roots::Targets`] map.
    fn row(&self, from: NodeKey, to: NodeKey) -> Option<(&ShortestPathTree, NodeIndex)> {
        match self.roots {
            Roots::Terminals => Some((self.trees.get(&from)?, *self.terminals.get(&to)?)),
            Roots::Targets => Some((self.trees.get(&to)?, *self.terminals.get(&from)?)),
        }
    }

    /// The shortest-path length from `from` to `to`; `None` when either is unknown, when
    /// no tree gives it (to a vehicle in a [`Roots::Targets`] map), or when `to` cannot be
    /// reached.
    ///
    /// The answer is for the graph at [`CostMap::version`]: after the graph changes, it is
    /// stale until the change's delta is given to [`CostMap::refresh`]. This function takes
    /// no graph, so it cannot check (unlike [`CostMap::path`] and [`CostMap::table`]).
    pub fn cost(&self, from: NodeKey, to: NodeKey) -> Option<f64> {
        let (tree, slot) = self.row(from, to)?;
        let d = tree.distance[slot as usize];
        d.is_finite().then_some(d)
    }

    /// The shortest path from `from` to `to` on `graph` (the graph this map belongs to).
    ///
    /// # Panics
    ///
    /// When `graph` is not the graph, in the version, this map is exact for.
    pub fn path(
        &self,
        graph: &VisibilityGraph,
        from: NodeKey,
        to: NodeKey,
    ) -> Option<TerminalPath> {
        self.assert_of(graph);
        self.path_on(graph, from, to)
    }

    /// [`CostMap::path`] on a graph already checked to be this map's.
    fn path_on(&self, graph: &VisibilityGraph, from: NodeKey, to: NodeKey) -> Option<TerminalPath> {
        let length = self.cost(from, to)?;
        let (tree, end) = self.row(from, to)?;
        // The tree path from its source to `end`, walked back from `end`.
        let mut slot = end;
        let mut slots = vec![slot];
        while slot != tree.source {
            slot = tree.predecessor[slot as usize];
            if slot == NO_NODE {
                return None;
            }
            slots.push(slot);
        }
        // From `to`'s tree the walk already runs from `from` to `to`.
        if self.roots == Roots::Terminals {
            slots.reverse();
        }
        Some(TerminalPath {
            length,
            nodes: slots.iter().filter_map(|&s| graph.key(s)).collect(),
            waypoints: slots.iter().filter_map(|&s| graph.position(s)).collect(),
        })
    }

    /// The whole map as a table (in a [`Roots::Targets`] map, every cost to a vehicle is
    /// `None`).
    ///
    /// # Panics
    ///
    /// When `graph` is not the graph, in the version, this map is exact for.
    pub fn table(&self, graph: &VisibilityGraph) -> CostTable {
        self.assert_of(graph);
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
                    .map(|&b| self.path_on(graph, a, b).map(|p| p.waypoints))
                    .collect()
            })
            .collect();
        CostTable { nodes, cost, paths }
    }

    /// The version of the graph this map is exact for.
    pub fn version(&self) -> GraphVersion {
        self.version
    }

    fn assert_of(&self, graph: &VisibilityGraph) {
        assert!(
            graph.version() == self.version,
            "CostMap: the map is of graph version {:?}, the graph given is at {:?} (refresh \
             the map with the graph's deltas first)",
            self.version,
            graph.version(),
        );
    }

    /// Whether both maps have the same roots and terminals and every cost agrees to a
    /// relative `1e-12`
    /// (two equally short paths may sum their lengths in another order).
    pub fn agrees_with(&self, other: &CostMap) -> bool {
        let keys = self.terminals();
        self.roots == other.roots
            && keys == other.terminals()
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

/// A set of slots, as a flag by slot.
struct SlotFlags(Vec<bool>);

impl SlotFlags {
    /// The set of `slots`, for a graph of `capacity` slots. Slots as they were before an
    /// update can lie beyond the graph's capacity only for removed nodes; they are left out.
    fn of(capacity: usize, slots: impl IntoIterator<Item = NodeIndex>) -> SlotFlags {
        let mut flags = vec![false; capacity];
        for slot in slots {
            if let Some(flag) = flags.get_mut(slot as usize) {
                *flag = true;
            }
        }
        SlotFlags(flags)
    }

    fn has(&self, slot: NodeIndex) -> bool {
        self.0.get(slot as usize).copied().unwrap_or(false)
    }
}

/// A delta as the repair of every kept tree reads it, sorted once for all of them.
struct Changes {
    /// Slots of the removed nodes.
    removed: Vec<NodeIndex>,
    /// The slots that held a removed node.
    is_removed: SlotFlags,
    /// The slots of the live vehicles and targets, a leaf of every tree but its own.
    terminal: SlotFlags,
    /// Live vehicles and targets whose every edge is new (moved, or added): a leaf of every
    /// repaired tree, relabelled from scratch there.
    renewed: Vec<NodeIndex>,
    /// The removed and added edges without a renewed or removed vehicle or target at an
    /// end. An edge at such a leaf changes no other label: a path never passes through it.
    removed_edges: Vec<(NodeIndex, NodeIndex)>,
    added_edges: Vec<(NodeIndex, NodeIndex)>,
}

impl Changes {
    /// The changes of `delta`, with `terminals` the slots of the live vehicles and targets.
    fn of(
        graph: &VisibilityGraph,
        delta: &GraphDelta,
        terminals: impl Iterator<Item = NodeIndex>,
    ) -> Changes {
        let capacity = graph.slot_capacity();
        let renewed: Vec<NodeIndex> = delta
            .moved_nodes
            .iter()
            .chain(&delta.added_nodes)
            .filter(|n| n.1.is_terminal())
            .map(|n| n.0)
            .collect();
        // The leaves whose edges carry no other node's label: the renewed ones, and the
        // removed vehicles and targets (leaves of every kept tree; their own trees go).
        let removed_leaves = delta.removed_nodes.iter().filter(|n| n.1.is_terminal());
        let leaf_ends = SlotFlags::of(
            capacity,
            renewed.iter().copied().chain(removed_leaves.map(|n| n.0)),
        );
        let untouched = |&&(a, b): &&(NodeIndex, NodeIndex)| !leaf_ends.has(a) && !leaf_ends.has(b);
        let removed: Vec<NodeIndex> = delta.removed_nodes.iter().map(|n| n.0).collect();
        Changes {
            is_removed: SlotFlags::of(capacity, removed.iter().copied()),
            terminal: SlotFlags::of(capacity, terminals),
            removed,
            renewed,
            removed_edges: delta
                .removed_edges
                .iter()
                .filter(untouched)
                .copied()
                .collect(),
            added_edges: delta
                .added_edges
                .iter()
                .filter(untouched)
                .copied()
                .collect(),
        }
    }

    /// A measure of the work of one tree's repair, for the choice of threads.
    fn work(&self) -> usize {
        self.removed.len()
            + 64 * self.renewed.len()
            + self.removed_edges.len()
            + self.added_edges.len()
    }
}

/// Repairs one tree in place (the three steps of [`CostMap::refresh`]); returns how many
/// labels it reset.
fn repair(
    tree: &mut ShortestPathTree,
    graph: &VisibilityGraph,
    changes: &Changes,
    capacity: usize,
) -> usize {
    tree.resize(capacity);
    for &slot in &changes.removed {
        tree.clear(slot);
    }
    let source = tree.source;
    // A live vehicle or target other than the source: a leaf of this tree.
    let leaf = |slot: NodeIndex| slot != source && changes.terminal.has(slot);
    let mut leaves = changes.renewed.clone();
    let mut cut = Vec::new();
    for &(a, b) in &changes.removed_edges {
        for (parent, child) in [(a, b), (b, a)] {
            if tree.predecessor[child as usize] != parent || changes.is_removed.has(child) {
                continue;
            }
            if leaf(child) {
                leaves.push(child);
            } else {
                cut.push(child);
            }
        }
    }
    let mut inner_added = Vec::with_capacity(changes.added_edges.len());
    // New edges into a leaf, from the node a path passes through to the leaf.
    let mut into_leaves = Vec::new();
    for &(a, b) in &changes.added_edges {
        match (leaf(a), leaf(b)) {
            (false, false) => inner_added.push((a, b)),
            (true, false) => into_leaves.push((b, a)),
            (false, true) => into_leaves.push((a, b)),
            // A path passes through neither end.
            (true, true) => {}
        }
    }
    let mut relabelled = if cut.is_empty() {
        0
    } else {
        tree.reattach_subtrees(graph, &cut)
    };
    tree.relax_added_edges(graph, &inner_added);
    leaves.sort_unstable();
    leaves.dedup();
    for &slot in &leaves {
        tree.relabel_leaf(graph, slot);
    }
    // Every other leaf's label is exact over its old edges (the steps above lowered it
    // wherever a label it reads from went down, and reset it wherever its tree edge's
    // end was cut off), so a new edge can only lower it.
    tree.lower_through(graph, &into_leaves);
    relabelled += leaves.len();
    relabelled
}
