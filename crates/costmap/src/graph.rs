//! The visibility graph: its nodes, edges and the edge rule shared by every builder.

use std::collections::{BTreeSet, HashMap};
use std::sync::atomic::{AtomicU64, Ordering};

use uavplan_geom::{
    Aabb, Obstacles, Orientation, Point, Polygon, View, is_within_coordinate_range, orientation,
};

use crate::{CostmapError, NodeIndex, NodeKey, Scene};

/// A node: what it is, where it is, and for a corner the two vertices beside it.
#[derive(Clone, Debug)]
pub(crate) struct Node {
    pub(crate) key: NodeKey,
    pub(crate) position: Point,
    /// For a corner: the previous and next vertex of its polygon (counter-clockwise).
    pub(crate) beside: Option<(Point, Point)>,
    /// For a corner of a convex obstacle: the obstacle's index in the spatial index
    /// ([`VisibilityGraph::index_corners`]). An edge tangent at the corner cannot enter
    /// that obstacle, so its visibility test skips it.
    pub(crate) convex_obstacle: Option<usize>,
}

impl Node {
    /// A vehicle or target.
    pub(crate) fn terminal(key: NodeKey, position: Point) -> Node {
        Node {
            key,
            position,
            beside: None,
            convex_obstacle: None,
        }
    }
}

/// An edge as the list of one of its ends holds it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Edge {
    /// The node at the other end.
    pub to: NodeIndex,
    /// Its length (the same double in both ends' lists).
    pub length: f64,
    /// The place of the same edge in the list of `to`, so that removing an edge costs O(1),
    /// not a search of the other end's list.
    pub(crate) twin: u32,
}

/// The visibility graph over vehicles, targets and convex obstacle corners.
///
/// An edge joins two nodes that see each other (the segment between them crosses no
/// obstacle's interior) and that is tangent at each corner end (see the crate docs). Its
/// weight is the Euclidean length.
#[derive(Clone, Debug, Default)]
pub struct VisibilityGraph {
    pub(crate) slots: Vec<Option<Node>>,
    pub(crate) free_slots: Vec<NodeIndex>,
    /// By slot: its edges, in no particular order (a removal moves the list's last edge
    /// into the freed place).
    pub(crate) adjacency: Vec<Vec<Edge>>,
    /// By slot: whether it holds a corner, the only nodes a path passes through (besides its
    /// start). Kept beside `slots` so that Dijkstra reads a byte, not a node.
    pub(crate) corner: Vec<bool>,
    pub(crate) index_of: HashMap<NodeKey, NodeIndex>,
    /// The obstacles' ids, ascending: `obstacle_ids[i]` is obstacle `i` of `obstacles`.
    pub(crate) obstacle_ids: Vec<u32>,
    /// The obstacles, in the order of their ids, with the spatial index over them.
    pub(crate) obstacles: Obstacles,
    /// The scene's bounds: no corner outside them is a node, no vehicle or target lies
    /// outside them.
    pub(crate) bounds: Option<Aabb>,
    /// This state of the graph: new at the build and at every update.
    pub(crate) version: GraphVersion,
}

/// One state of one [`VisibilityGraph`]: a build and every update give the graph a version no
/// other graph of the process has had (a clone shares its original's version until either is
/// updated). A [`crate::CostMap`] remembers the version it was computed or refreshed for, and
/// refuses a graph or a [`GraphDelta`] of another.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct GraphVersion(u64);

impl GraphVersion {
    /// A version no graph has had yet (the empty default graph's is 0).
    pub(crate) fn new() -> GraphVersion {
        static NEXT: AtomicU64 = AtomicU64::new(1);
        GraphVersion(NEXT.fetch_add(1, Ordering::Relaxed))
    }
}

/// What one update changed, in the slots of the graph after the update.
///
/// Edges incident to removed nodes are listed in `removed_edges`; edges of added nodes in
/// `added_edges`. A moved vehicle keeps its slot: its old edges are removed, its new ones
/// added, and it is listed in `moved_nodes`. The delta also knows which version of the graph
/// it leads from and to ([`GraphDelta::versions`]): so two deltas are equal only when they
/// are of the same update, and a delta made by hand (its versions are the default) is refused
/// by [`crate::CostMap::refresh`]; deltas come from the graph's updates.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GraphDelta {
    /// Nodes added, with their slots.
    pub added_nodes: Vec<(NodeIndex, NodeKey)>,
    /// Nodes removed, with the slots they had.
    pub removed_nodes: Vec<(NodeIndex, NodeKey)>,
    /// Nodes that kept their slot but changed position.
    pub moved_nodes: Vec<(NodeIndex, NodeKey)>,
    /// Edges added, as slot pairs.
    pub added_edges: Vec<(NodeIndex, NodeIndex)>,
    /// Edges removed, as slot pairs (slots as they were before the update).
    pub removed_edges: Vec<(NodeIndex, NodeIndex)>,
    /// The graph's version before the update and after it.
    pub(crate) versions: (GraphVersion, GraphVersion),
}

impl GraphDelta {
    /// Whether nothing changed.
    pub fn is_empty(&self) -> bool {
        self.added_nodes.is_empty()
            && self.removed_nodes.is_empty()
            && self.moved_nodes.is_empty()
            && self.added_edges.is_empty()
            && self.removed_edges.is_empty()
    }

    /// The version of the graph before the update that gave this delta, and after it.
    pub fn versions(&self) -> (GraphVersion, GraphVersion) {
        self.versions
    }
}

impl VisibilityGraph {
    /// This state of the graph (see [`GraphVersion`]).
    pub fn version(&self) -> GraphVersion {
        self.version
    }

    /// Gives the graph a new version, and `delta` the versions it leads from and to: the last
    /// step of every update that succeeded.
    pub(crate) fn stamp(&mut self, mut delta: GraphDelta) -> GraphDelta {
        let next = GraphVersion::new();
        delta.versions = (self.version, next);
        self.version = next;
        delta
    }

    /// The scene the graph currently describes, in canonical order (each list by id).
    pub fn scene(&self) -> Scene {
        let mut vehicles = Vec::new();
        let mut targets = Vec::new();
        for node in self.slots.iter().flatten() {
            match node.key {
                NodeKey::Vehicle(id) => vehicles.push((id, node.position)),
                NodeKey::Target(id) => targets.push((id, node.position)),
                NodeKey::Corner { .. } => {}
            }
        }
        vehicles.sort_by_key(|v| v.0);
        targets.sort_by_key(|t| t.0);
        Scene {
            vehicles,
            targets,
            obstacles: self
                .polygons()
                .map(|(id, polygon)| (id, polygon.clone()))
                .collect(),
            bounds: self.bounds,
        }
    }

    /// The scene's bounds, if it has them (see [`Scene`]).
    pub fn bounds(&self) -> Option<Aabb> {
        self.bounds
    }

    /// Number of live nodes.
    pub fn node_count(&self) -> usize {
        self.index_of.len()
    }

    /// Number of edges.
    pub fn edge_count(&self) -> usize {
        self.adjacency.iter().map(Vec::len).sum::<usize>() / 2
    }

    /// One past the largest slot in use: the length of per-slot arrays.
    pub fn slot_capacity(&self) -> usize {
        self.slots.len()
    }

    /// The slot of a node, if it is in the graph.
    pub fn index(&self, key: NodeKey) -> Option<NodeIndex> {
        self.index_of.get(&key).copied()
    }

    /// What the node in `slot` is, if the slot is live.
    pub fn key(&self, slot: NodeIndex) -> Option<NodeKey> {
        self.slot(slot).map(|n| n.key)
    }

    /// Where the node in `slot` is, if the slot is live.
    pub fn position(&self, slot: NodeIndex) -> Option<Point> {
        self.slot(slot).map(|n| n.position)
    }

    /// The edges of `slot`: its neighbours and the edge lengths (empty for a dead slot).
    pub fn neighbours(&self, slot: NodeIndex) -> &[Edge] {
        self.adjacency
            .get(slot as usize)
            .map_or(&[][..], Vec::as_slice)
    }

    /// Live nodes in canonical order (see [`NodeKey`]), with their slots and positions.
    pub fn nodes(&self) -> Vec<(NodeKey, NodeIndex, Point)> {
        let mut nodes: Vec<_> = self
            .slots
            .iter()
            .enumerate()
            .filter_map(|(i, n)| n.as_ref().map(|n| (n.key, i as NodeIndex, n.position)))
            .collect();
        nodes.sort_by_key(|n| n.0);
        nodes
    }

    /// Every edge once, as `(a, b, length)` with `a < b` in canonical order, sorted.
    pub fn edges(&self) -> Vec<(NodeKey, NodeKey, f64)> {
        let mut edges = Vec::with_capacity(self.edge_count());
        for (i, list) in self.adjacency.iter().enumerate() {
            let Some(a) = self.key(i as NodeIndex) else {
                continue;
            };
            for edge in list {
                if let Some(b) = self.key(edge.to)
                    && a < b
                {
                    edges.push((a, b, edge.length));
                }
            }
        }
        edges.sort_by_key(|e| (e.0, e.1));
        edges
    }

    /// The edges as a set of key pairs, for comparisons.
    pub fn edge_set(&self) -> BTreeSet<(NodeKey, NodeKey)> {
        self.edges().into_iter().map(|(a, b, _)| (a, b)).collect()
    }

    /// Whether two graphs have the same nodes at the same positions, the same edges with the
    /// same lengths, whatever their slots, and the same bounds.
    pub fn same_as(&self, other: &VisibilityGraph) -> bool {
        let positions =
            |g: &VisibilityGraph| -> Vec<_> { g.nodes().into_iter().map(|n| (n.0, n.2)).collect() };
        positions(self) == positions(other)
            && self.edges() == other.edges()
            && self.bounds == other.bounds
    }

    /// The obstacles with their ids, by id.
    pub fn polygons(&self) -> impl ExactSizeIterator<Item = (u32, &Polygon)> {
        self.obstacle_ids
            .iter()
            .copied()
            .zip(self.obstacles.polygons())
    }

    /// Where obstacle `id` is in the spatial index, or where it would go (`Err`).
    pub(crate) fn obstacle_index(&self, id: u32) -> Result<usize, usize> {
        self.obstacle_ids.binary_search(&id)
    }

    /// Whether `slot` holds a corner.
    pub(crate) fn is_corner(&self, slot: NodeIndex) -> bool {
        self.corner.get(slot as usize).copied().unwrap_or(false)
    }

    pub(crate) fn slot(&self, slot: NodeIndex) -> Option<&Node> {
        self.slots.get(slot as usize).and_then(Option::as_ref)
    }

    pub(crate) fn node(&self, slot: NodeIndex) -> &Node {
        self.slots[slot as usize]
            .as_ref()
            .expect("slot refers to a live node")
    }

    /// Places a node in a free slot (or a new one) without edges.
    pub(crate) fn insert_node(&mut self, node: Node) -> NodeIndex {
        let key = node.key;
        let corner = !key.is_terminal();
        let slot = match self.free_slots.pop() {
            Some(slot) => {
                self.slots[slot as usize] = Some(node);
                self.corner[slot as usize] = corner;
                slot
            }
            None => {
                self.slots.push(Some(node));
                self.adjacency.push(Vec::new());
                self.corner.push(corner);
                (self.slots.len() - 1) as NodeIndex
            }
        };
        self.index_of.insert(key, slot);
        slot
    }

    /// Frees the slot of a node whose edges are already gone, recording the removal.
    pub(crate) fn drop_node(&mut self, slot: NodeIndex, delta: &mut GraphDelta) {
        debug_assert!(self.adjacency[slot as usize].is_empty());
        let node = self.slots[slot as usize].take().expect("live slot");
        self.corner[slot as usize] = false;
        self.index_of.remove(&node.key);
        self.free_slots.push(slot);
        delta.removed_nodes.push((slot, node.key));
    }

    /// Removes every edge at any of `slots`, recording each once: O(1) an edge, whatever
    /// the length of the other end's list.
    pub(crate) fn remove_edges_of_all(&mut self, slots: &[NodeIndex], delta: &mut GraphDelta) {
        for &slot in slots {
            // Emptied from its end, so that it keeps its capacity for the edges a moved
            // vehicle gets back. An edge between two of `slots` goes (and is recorded) with
            // the first of them.
            while let Some(edge) = self.adjacency[slot as usize].pop() {
                self.unlink(edge.to, edge.twin);
                delta.removed_edges.push((slot, edge.to));
            }
        }
    }

    /// Removes the edge between `a` and `b` (the caller knows it is present).
    pub(crate) fn remove_edge(&mut self, a: NodeIndex, b: NodeIndex) {
        let place = self.adjacency[a as usize]
            .iter()
            .position(|edge| edge.to == b)
            .expect("the edge is present");
        let twin = self.adjacency[a as usize][place].twin;
        self.unlink(b, twin);
        self.unlink(a, place as u32);
    }

    /// Takes the edge at `place` out of `slot`'s list, moving the list's last edge into its
    /// place and telling that edge's twin where it now is. The twin of the edge taken out is
    /// the caller's to remove.
    fn unlink(&mut self, slot: NodeIndex, place: u32) {
        let list = &mut self.adjacency[slot as usize];
        list.swap_remove(place as usize);
        if let Some(&moved) = list.get(place as usize) {
            self.adjacency[moved.to as usize][moved.twin as usize].twin = place;
        }
    }

    /// The length of the segment between two live slots: the double an edge between them
    /// stores, whichever end comes first (a difference negated is exact).
    pub(crate) fn length(&self, a: NodeIndex, b: NodeIndex) -> Option<f64> {
        Some((self.position(a)? - self.position(b)?).norm())
    }

    /// Adds an undirected edge (the caller knows it is absent).
    pub(crate) fn add_edge(&mut self, a: NodeIndex, b: NodeIndex) {
        let length = self.length(a, b).expect("both ends are live");
        let place_in_a = self.adjacency[a as usize].len() as u32;
        let place_in_b = self.adjacency[b as usize].len() as u32;
        self.adjacency[a as usize].push(Edge {
            to: b,
            length,
            twin: place_in_b,
        });
        self.adjacency[b as usize].push(Edge {
            to: a,
            length,
            twin: place_in_a,
        });
    }

    /// Sets every corner's [`Node::convex_obstacle`] from the spatial index: after the
    /// obstacle set changed, as the later obstacles' indices moved.
    pub(crate) fn index_corners(&mut self) {
        let (ids, obstacles) = (&self.obstacle_ids, &self.obstacles);
        for node in self.slots.iter_mut().flatten() {
            if let NodeKey::Corner { obstacle, .. } = node.key {
                node.convex_obstacle = ids
                    .binary_search(&obstacle)
                    .ok()
                    .filter(|&index| obstacles.is_convex(index));
            }
        }
    }

    /// Fails when a vertex of obstacle `id` lies beyond [`uavplan_geom::MAX_COORDINATE`].
    pub(crate) fn check_obstacle_range(id: u32, polygon: &Polygon) -> Result<(), CostmapError> {
        match polygon
            .vertices()
            .iter()
            .find(|v| !is_within_coordinate_range(v.x, v.y))
        {
            Some(v) => Err(CostmapError::ObstacleOutOfRange {
                obstacle: id,
                x: v.x,
                y: v.y,
            }),
            None => Ok(()),
        }
    }

    /// Fails when `position` is not finite, lies beyond [`uavplan_geom::MAX_COORDINATE`], lies
    /// outside the bounds or lies strictly inside an obstacle.
    pub(crate) fn check_free(&self, node: NodeKey, position: Point) -> Result<(), CostmapError> {
        if !position.x.is_finite() || !position.y.is_finite() {
            return Err(CostmapError::NonFinite {
                node,
                x: position.x,
                y: position.y,
            });
        }
        if !is_within_coordinate_range(position.x, position.y) {
            return Err(CostmapError::OutOfRange {
                node,
                x: position.x,
                y: position.y,
            });
        }
        if let Some(bounds) = self.bounds.filter(|b| !b.contains(position)) {
            return Err(CostmapError::OutsideBounds {
                node,
                x: position.x,
                y: position.y,
                bounds,
            });
        }
        if let Some(&index) = self.obstacles.containing(position).first() {
            return Err(CostmapError::InsideObstacle {
                node,
                x: position.x,
                y: position.y,
                obstacle: self.obstacle_ids[index],
            });
        }
        Ok(())
    }

    /// The edge rule: tangent at both ends and visible. Used by every builder, so the
    /// incremental and scratch graphs agree by construction of the rule.
    pub(crate) fn edge_allowed(&self, a: NodeIndex, b: NodeIndex) -> bool {
        let (na, nb) = (self.node(a), self.node(b));
        tangent_at_both(na, nb) && self.obstacles.is_visible(na.position, nb.position)
    }

    /// [`Self::edge_allowed`], with the visibility test from `view`, the view from `a`.
    /// The test skips the convex obstacles of corner ends: the edge is tangent there.
    pub(crate) fn edge_allowed_in(&self, view: &View, a: NodeIndex, b: NodeIndex) -> bool {
        let (na, nb) = (self.node(a), self.node(b));
        if !tangent_at_both(na, nb) {
            return false;
        }
        match (na.convex_obstacle, nb.convex_obstacle) {
            (None, None) => view.sees(nb.position, &[]),
            (Some(i), None) | (None, Some(i)) => view.sees(nb.position, &[i]),
            (Some(i), Some(j)) => view.sees(nb.position, &[i, j]),
        }
    }
}

/// Whether an edge between `a` and `b` is tangent at both ends.
pub(crate) fn tangent_at_both(a: &Node, b: &Node) -> bool {
    tangent(a, b.position) && tangent(b, a.position)
}

/// Whether an edge from `node` to `other` is tangent at `node`: always for a vehicle or
/// target; for a corner, when its two neighbouring vertices are not strictly on opposite
/// sides of the line through the edge.
pub(crate) fn tangent(node: &Node, other: Point) -> bool {
    match node.beside {
        None => true,
        Some((prev, next)) => {
            let a = orientation(other, node.position, prev);
            let b = orientation(other, node.position, next);
            !matches!(
                (a, b),
                (Orientation::CounterClockwise, Orientation::Clockwise)
                    | (Orientation::Clockwise, Orientation::CounterClockwise)
            )
        }
    }
}

/// The corner nodes of obstacle `id`: its convex corners within `bounds` (closed).
pub(crate) fn corner_nodes(
    id: u32,
    polygon: &Polygon,
    bounds: Option<Aabb>,
) -> impl Iterator<Item = Node> + '_ {
    polygon
        .convex_corners()
        .filter(move |&i| bounds.is_none_or(|b| b.contains(polygon.vertex(i))))
        .map(move |i| Node {
            key: NodeKey::Corner {
                obstacle: id,
                vertex: polygon.input_index(i) as u32,
            },
            position: polygon.vertex(i),
            beside: Some(polygon.neighbours(i)),
            // Set by `VisibilityGraph::index_corners` once the obstacle is indexed.
            convex_obstacle: None,
        })
}
