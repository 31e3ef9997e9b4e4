//! Dijkstra over the visibility graph from one vehicle or target, with vehicles and targets
//! other than the source as end points only.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use crate::{NodeIndex, VisibilityGraph};

/// Marks "no predecessor".
pub(crate) const NO_NODE: NodeIndex = NodeIndex::MAX;

/// Shortest distances and the shortest-path tree from one source, by slot.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct ShortestPathTree {
    pub(crate) source: NodeIndex,
    /// `f64::INFINITY` where unreachable (never written to a file: see [`crate::CostTable`]).
    pub(crate) distance: Vec<f64>,
    pub(crate) predecessor: Vec<NodeIndex>,
}

/// A heap entry ordered by smallest distance first.
#[derive(Clone, Copy, PartialEq)]
struct Entry {
    distance: f64,
    slot: NodeIndex,
}

impl Eq for Entry {}

impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .distance
            .total_cmp(&self.distance)
            .then_with(|| other.slot.cmp(&self.slot))
    }
}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl ShortestPathTree {
    /// Full Dijkstra from `source`.
    pub(crate) fn compute(graph: &VisibilityGraph, source: NodeIndex) -> ShortestPathTree {
        let n = graph.slot_capacity();
        let mut tree = ShortestPathTree {
            source,
            distance: vec![f64::INFINITY; n],
            predecessor: vec![NO_NODE; n],
        };
        tree.distance[source as usize] = 0.0;
        tree.propagate(
            graph,
            vec![Entry {
                distance: 0.0,
                slot: source,
            }],
        );
        tree
    }

    /// Whether the search may continue through `slot`: corners, and the source itself.
    pub(crate) fn passes_through(&self, graph: &VisibilityGraph, slot: NodeIndex) -> bool {
        slot == self.source || graph.is_corner(slot)
    }

    /// Settles the nodes reachable from the seeded entries, lowering labels only. With labels
    /// that are exact except for the seeds' improvements, the result is exact.
    fn propagate(&mut self, graph: &VisibilityGraph, seeds: Vec<Entry>) {
        let mut heap = BinaryHeap::from(seeds);
        while let Some(Entry { distance, slot }) = heap.pop() {
            if distance > self.distance[slot as usize] {
                continue;
            }
            if !self.passes_through(graph, slot) {
                continue;
            }
            for edge in graph.neighbours(slot) {
                let candidate = distance + edge.length;
                if self.lower(edge.to, slot, candidate) {
                    heap.push(Entry {
                        distance: candidate,
                        slot: edge.to,
                    });
                }
            }
        }
    }

    /// Lowers the label of `to` to `distance`, reached from `from`, if that is shorter;
    /// whether it did.
    #[inline]
    fn lower(&mut self, to: NodeIndex, from: NodeIndex, distance: f64) -> bool {
        let shorter = distance < self.distance[to as usize];
        if shorter {
            self.distance[to as usize] = distance;
            self.predecessor[to as usize] = from;
        }
        shorter
    }

    /// Grows the arrays to the graph's slot capacity (new slots unreachable).
    pub(crate) fn resize(&mut self, capacity: usize) {
        if self.distance.len() < capacity {
            self.distance.resize(capacity, f64::INFINITY);
            self.predecessor.resize(capacity, NO_NODE);
        }
    }

    /// Forgets a slot's label.
    pub(crate) fn clear(&mut self, slot: NodeIndex) {
        self.distance[slot as usize] = f64::INFINITY;
        self.predecessor[slot as usize] = NO_NODE;
    }

    /// Repairs the tree after the tree edges into `cut` were removed (Ramalingam-Reps style
    /// decremental repair): every node below a cut node loses its label, takes the best label
    /// offered by a neighbour outside the cut subtrees, and a Dijkstra restricted to what
    /// improves settles the rest. Returns how many nodes were relabelled.
    ///
    /// Labels outside the cut subtrees stay exact: their tree paths are intact and removing
    /// edges never shortens a path.
    pub(crate) fn reattach_subtrees(
        &mut self,
        graph: &VisibilityGraph,
        cut: &[NodeIndex],
    ) -> usize {
        let n = self.predecessor.len();
        // Children lists in compressed form: `first[p]..first[p + 1]` indexes `children`.
        let mut first = vec![0u32; n + 1];
        for &p in &self.predecessor {
            if p != NO_NODE {
                first[p as usize + 1] += 1;
            }
        }
        for i in 0..n {
            first[i + 1] += first[i];
        }
        let mut fill = first.clone();
        let mut children = vec![0 as NodeIndex; first[n] as usize];
        for (child, &p) in self.predecessor.iter().enumerate() {
            if p != NO_NODE {
                children[fill[p as usize] as usize] = child as NodeIndex;
                fill[p as usize] += 1;
            }
        }
        let mut affected = vec![false; n];
        let mut members = Vec::new();
        let mut stack: Vec<NodeIndex> = cut.to_vec();
        while let Some(x) = stack.pop() {
            if std::mem::replace(&mut affected[x as usize], true) {
                continue;
            }
            members.push(x);
            let range = first[x as usize] as usize..first[x as usize + 1] as usize;
            stack.extend_from_slice(&children[range]);
        }
        for &x in &members {
            self.clear(x);
        }
        let mut seeds = Vec::new();
        for &x in &members {
            for edge in graph.neighbours(x) {
                let from = edge.to;
                if affected[from as usize] || !self.passes_through(graph, from) {
                    continue;
                }
                self.lower(x, from, self.distance[from as usize] + edge.length);
            }
            if self.distance[x as usize].is_finite() {
                seeds.push(Entry {
                    distance: self.distance[x as usize],
                    slot: x,
                });
            }
        }
        self.propagate(graph, seeds);
        members.len()
    }

    /// Recomputes the label of `slot`, a vehicle or target other than the source, from its
    /// neighbours' labels. A path never passes through such a node, so Dijkstra's label
    /// there is the same minimum, over the neighbours a path passes through, of their
    /// (final) labels plus the edge: with exact labels at those neighbours it is exact.
    pub(crate) fn relabel_leaf(&mut self, graph: &VisibilityGraph, slot: NodeIndex) {
        self.clear(slot);
        for edge in graph.neighbours(slot) {
            if !self.passes_through(graph, edge.to) {
                continue;
            }
            self.lower(slot, edge.to, self.distance[edge.to as usize] + edge.length);
        }
    }

    /// Lowers the label of each `to` along the new edge from `from`, a node a path passes
    /// through, if that is shorter. Nothing spreads: each `to` is a leaf.
    pub(crate) fn lower_through(
        &mut self,
        graph: &VisibilityGraph,
        edges: &[(NodeIndex, NodeIndex)],
    ) {
        for &(from, to) in edges {
            if let Some(length) = graph.length(from, to) {
                self.lower(to, from, self.distance[from as usize] + length);
            }
        }
    }

    /// Lowers labels after edges were added: every added edge that improves an end's label
    /// seeds a Dijkstra that spreads the improvement (incremental shortest paths for edge
    /// insertion).
    pub(crate) fn relax_added_edges(
        &mut self,
        graph: &VisibilityGraph,
        added: &[(NodeIndex, NodeIndex)],
    ) {
        let mut seeds = Vec::new();
        for &(a, b) in added {
            for (from, to) in [(a, b), (b, a)] {
                if !self.passes_through(graph, from) {
                    continue;
                }
                let Some(length) = graph.length(from, to) else {
                    continue;
                };
                let candidate = self.distance[from as usize] + length;
                if self.lower(to, from, candidate) {
                    seeds.push(Entry {
                        distance: candidate,
                        slot: to,
                    });
                }
            }
        }
        self.propagate(graph, seeds);
    }
}
