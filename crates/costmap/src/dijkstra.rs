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
        slot == self.source || graph.key(slot).is_some_and(|k| !k.is_terminal())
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
            for &(next, length) in graph.neighbours(slot) {
                let candidate = distance + length;
                if candidate < self.distance[next as usize] {
                    self.distance[next as usize] = candidate;
                    self.predecessor[next as usize] = slot;
                    heap.push(Entry {
                        distance: candidate,
                        slot: next,
                    });
                }
            }
        }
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

    /// Recomputes the label of an end point (a vehicle or target other than the source) from
    /// its neighbours, whose labels are exact.
    pub(crate) fn relabel_end_point(&mut self, graph: &VisibilityGraph, slot: NodeIndex) {
        self.clear(slot);
        for &(from, length) in graph.neighbours(slot) {
            if self.passes_through(graph, from) {
                let candidate = self.distance[from as usize] + length;
                if candidate < self.distance[slot as usize] {
                    self.distance[slot as usize] = candidate;
                    self.predecessor[slot as usize] = from;
                }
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
                let (Some(p), Some(q)) = (graph.position(from), graph.position(to)) else {
                    continue;
                };
                // The same expression as the stored edge length, so the same double.
                let length = (p - q).norm();
                let candidate = self.distance[from as usize] + length;
                if candidate < self.distance[to as usize] {
                    self.distance[to as usize] = candidate;
                    self.predecessor[to as usize] = from;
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
