//! Incremental update of the visibility graph for the six events of thesis sec. 2.2.

use rayon::prelude::*;
use uavplan_geom::{Point, Polygon, segment_enters_interior};

use crate::graph::{Node, corner_nodes};
use crate::{CostmapError, GraphDelta, NodeIndex, NodeKey, VisibilityGraph, WorldChange};

impl VisibilityGraph {
    /// Applies one change, touching only what thesis sec. 2.2 says it touches, and returns
    /// what changed. On error the graph is unchanged.
    ///
    /// - Pop-up obstacle (sec. 2.2.1): only existing edges that cross the new obstacle are
    ///   removed; the new corners are joined to every node.
    /// - Removed obstacle (sec. 2.2.1): its corners go; only pairs not joined before whose
    ///   segment crossed the removed obstacle are tested again.
    /// - Pop-up target, moved vehicle (sec. 2.2.2, 2.2.3): the one node is joined to every
    ///   node, O(N) visibility tests.
    /// - Removed target, lost vehicle: the node and its edges are erased; no test at all.
    pub fn apply(&mut self, change: &WorldChange) -> Result<GraphDelta, CostmapError> {
        let mut delta = GraphDelta::default();
        match change {
            WorldChange::PopUpObstacle { id, polygon } => {
                self.pop_up_obstacle(*id, polygon, &mut delta)?
            }
            WorldChange::RemoveObstacle(id) => self.remove_obstacle(*id, &mut delta)?,
            WorldChange::PopUpTarget { id, position } => {
                self.pop_up_terminal(NodeKey::Target(*id), *position, &mut delta)?
            }
            WorldChange::RemoveTarget(id) => {
                self.remove_terminal(NodeKey::Target(*id), &mut delta)?
            }
            WorldChange::VehicleLost(id) => {
                self.remove_terminal(NodeKey::Vehicle(*id), &mut delta)?
            }
            WorldChange::VehicleMoved { id, position } => {
                self.move_vehicle(*id, *position, &mut delta)?
            }
        }
        Ok(delta)
    }

    fn pop_up_obstacle(
        &mut self,
        id: u32,
        polygon: &Polygon,
        delta: &mut GraphDelta,
    ) -> Result<(), CostmapError> {
        if self.polygons.contains_key(&id) {
            return Err(CostmapError::DuplicateObstacle(id));
        }
        // A vehicle or target strictly inside the new obstacle is an input error.
        for node in self.slots.iter().flatten() {
            if node.key.is_terminal() && polygon.contains_strictly(node.position) {
                return Err(CostmapError::InsideObstacle {
                    node: node.key,
                    x: node.position.x,
                    y: node.position.y,
                    obstacle: id,
                });
            }
        }
        // Only edges that cross the new obstacle can disappear.
        let inflated = polygon.aabb().inflated();
        let graph = &*self;
        let blocked: Vec<(NodeIndex, NodeIndex)> = (0..graph.slots.len() as NodeIndex)
            .into_par_iter()
            .flat_map_iter(|a| {
                let pa = graph.slots[a as usize].as_ref().map(|n| n.position);
                graph
                    .neighbours(a)
                    .iter()
                    .filter(move |&&(b, _)| a < b)
                    .filter_map(move |&(b, _)| {
                        let (pa, pb) = (pa?, graph.node(b).position);
                        (inflated.may_intersect_segment(pa, pb)
                            && segment_enters_interior(pa, pb, polygon))
                        .then_some((a, b))
                    })
            })
            .collect();
        for &(a, b) in &blocked {
            self.adjacency[a as usize].retain(|&(n, _)| n != b);
            self.adjacency[b as usize].retain(|&(n, _)| n != a);
            delta.removed_edges.push((a, b));
        }
        self.polygons.insert(id, polygon.clone());
        self.reindex_obstacles();
        let corners: Vec<Node> = corner_nodes(id, polygon).collect();
        let new_slots: Vec<NodeIndex> = corners
            .into_iter()
            .map(|corner| {
                let key = corner.key;
                let slot = self.insert_node(corner);
                delta.added_nodes.push((slot, key));
                slot
            })
            .collect();
        self.join_to_all(&new_slots, delta);
        Ok(())
    }

    fn remove_obstacle(&mut self, id: u32, delta: &mut GraphDelta) -> Result<(), CostmapError> {
        let Some(polygon) = self.polygons.remove(&id) else {
            return Err(CostmapError::UnknownObstacle(id));
        };
        let corners: Vec<NodeIndex> = (0..polygon.len() as u32)
            .filter_map(|vertex| {
                self.index(NodeKey::Corner {
                    obstacle: id,
                    vertex,
                })
            })
            .collect();
        for slot in corners {
            self.remove_node(slot, delta);
        }
        self.reindex_obstacles();
        // Only pairs whose segment entered the removed obstacle can become visible. Pairs
        // already joined stay joined: removing an obstacle never blocks anything.
        let inflated = polygon.aabb().inflated();
        let graph = &*self;
        let live: Vec<(NodeIndex, Point)> = graph
            .slots
            .iter()
            .enumerate()
            .filter_map(|(i, n)| n.as_ref().map(|n| (i as NodeIndex, n.position)))
            .collect();
        let added: Vec<(NodeIndex, NodeIndex)> = (0..live.len())
            .into_par_iter()
            .flat_map_iter(|i| {
                let (a, pa) = live[i];
                let polygon = &polygon;
                live[i + 1..].iter().filter_map(move |&(b, pb)| {
                    (inflated.may_intersect_segment(pa, pb)
                        && segment_enters_interior(pa, pb, polygon)
                        && graph.edge_allowed(a, b))
                    .then_some((a, b))
                })
            })
            .collect();
        for &(a, b) in &added {
            self.add_edge(a, b);
        }
        delta.added_edges.extend(added);
        Ok(())
    }

    fn pop_up_terminal(
        &mut self,
        key: NodeKey,
        position: Point,
        delta: &mut GraphDelta,
    ) -> Result<(), CostmapError> {
        if self.index_of.contains_key(&key) {
            return Err(CostmapError::DuplicateNode(key));
        }
        self.check_free(key, position)?;
        let slot = self.insert_node(Node {
            key,
            position,
            beside: None,
        });
        delta.added_nodes.push((slot, key));
        self.join_to_all(&[slot], delta);
        Ok(())
    }

    fn remove_terminal(
        &mut self,
        key: NodeKey,
        delta: &mut GraphDelta,
    ) -> Result<(), CostmapError> {
        let slot = self.index(key).ok_or(CostmapError::UnknownNode(key))?;
        self.remove_node(slot, delta);
        Ok(())
    }

    fn move_vehicle(
        &mut self,
        id: u32,
        position: Point,
        delta: &mut GraphDelta,
    ) -> Result<(), CostmapError> {
        let key = NodeKey::Vehicle(id);
        let slot = self.index(key).ok_or(CostmapError::UnknownNode(key))?;
        self.check_free(key, position)?;
        self.remove_edges_of(slot, delta);
        self.slots[slot as usize]
            .as_mut()
            .expect("live slot")
            .position = position;
        delta.moved_nodes.push((slot, key));
        self.join_to_all(&[slot], delta);
        Ok(())
    }

    /// Joins each of `new` (nodes without edges yet) to every other live node it may see,
    /// including the others of `new`.
    fn join_to_all(&mut self, new: &[NodeIndex], delta: &mut GraphDelta) {
        let capacity = self.slots.len() as NodeIndex;
        let graph = &*self;
        let edges: Vec<(NodeIndex, NodeIndex)> = new
            .iter()
            .enumerate()
            .flat_map(|(k, &a)| {
                (0..capacity)
                    .into_par_iter()
                    .filter_map(move |b| {
                        // Among the new nodes, each pair once: the earlier one joins the later.
                        let new_before = new[..=k].contains(&b);
                        (b != a
                            && !new_before
                            && graph.slots[b as usize].is_some()
                            && graph.edge_allowed(a, b))
                        .then_some((a, b))
                    })
                    .collect::<Vec<_>>()
            })
            .collect();
        for &(a, b) in &edges {
            self.add_edge(a, b);
        }
        delta.added_edges.extend(edges);
    }
}
