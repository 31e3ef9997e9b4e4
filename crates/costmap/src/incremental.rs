//! Incremental update of the visibility graph for the six events of thesis sec. 2.2.

use uavplan_geom::{Point, Polygon, View, segment_enters_interior};

use crate::graph::{Edge, Node, corner_nodes};
use crate::parallel::flat_map_range;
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
                return self.update_terminals(&[NodeKey::Target(*id)], &[]);
            }
            WorldChange::VehicleLost(id) => {
                return self.update_terminals(&[NodeKey::Vehicle(*id)], &[]);
            }
            WorldChange::VehicleMoved { id, position } => {
                return self.update_terminals(&[], &[(*id, *position)]);
            }
        }
        Ok(self.stamp(delta))
    }

    /// Moves several vehicles at once: [`VisibilityGraph::update_terminals`] with nothing
    /// removed. An edge between two moved vehicles is tested once, at their new places.
    ///
    /// ```
    /// use uavplan_costmap::{CostMap, NodeKey, Scene, VisibilityGraph};
    /// use uavplan_geom::Point;
    ///
    /// let scene = Scene {
    ///     vehicles: vec![(1, Point::new(0.0, 0.0)), (2, Point::new(10.0, 0.0))],
    ///     targets: vec![(1, Point::new(5.0, 10.0))],
    ///     obstacles: vec![],
    ///     bounds: None,
    /// };
    /// let mut graph = VisibilityGraph::build(&scene)?;
    /// let mut costs = CostMap::compute(&graph);
    /// let delta = graph.move_vehicles(&[(1, Point::new(5.0, 0.0)), (2, Point::new(5.0, 5.0))])?;
    /// costs.refresh(&graph, &delta);
    /// assert_eq!(costs.cost(NodeKey::Vehicle(2), NodeKey::Target(1)), Some(5.0));
    /// # Ok::<(), uavplan_costmap::CostmapError>(())
    /// ```
    pub fn move_vehicles(&mut self, moves: &[(u32, Point)]) -> Result<GraphDelta, CostmapError> {
        self.update_terminals(&[], moves)
    }

    /// Removes vehicles and targets and moves vehicles, in one update: what a replan sees
    /// after a flight, with the targets visited and the vehicles lost on the way, and every
    /// other vehicle somewhere else (thesis sec. 2.2.2 and 2.2.3, each change). The edges of
    /// all of them go in one pass over their neighbours' lists, then the moved vehicles are
    /// joined to every node together, so one delta (and one [`crate::CostMap::refresh`])
    /// covers the lot.
    ///
    /// On error (a key that is no live vehicle or target, a vehicle moved that is unknown or
    /// removed too, one listed twice, a position inside an obstacle, outside the bounds or not
    /// finite) the graph is unchanged.
    ///
    /// ```
    /// use uavplan_costmap::{CostMap, NodeKey, Scene, VisibilityGraph};
    /// use uavplan_geom::Point;
    ///
    /// let scene = Scene {
    ///     vehicles: vec![(1, Point::new(0.0, 0.0)), (2, Point::new(10.0, 0.0))],
    ///     targets: vec![(1, Point::new(5.0, 10.0)), (2, Point::new(5.0, 5.0))],
    ///     obstacles: vec![],
    ///     bounds: None,
    /// };
    /// let mut graph = VisibilityGraph::build(&scene)?;
    /// let mut costs = CostMap::to_targets(&graph);
    /// // Vehicle 1 flew to target 2 and visited it; vehicle 2 was lost.
    /// let delta = graph.update_terminals(
    ///     &[NodeKey::Target(2), NodeKey::Vehicle(2)],
    ///     &[(1, Point::new(5.0, 5.0))],
    /// )?;
    /// costs.refresh(&graph, &delta);
    /// assert_eq!(costs.cost(NodeKey::Vehicle(1), NodeKey::Target(1)), Some(5.0));
    /// assert_eq!(costs.terminals(), [NodeKey::Vehicle(1), NodeKey::Target(1)]);
    /// # Ok::<(), uavplan_costmap::CostmapError>(())
    /// ```
    pub fn update_terminals(
        &mut self,
        removed: &[NodeKey],
        moved: &[(u32, Point)],
    ) -> Result<GraphDelta, CostmapError> {
        let mut slots = Vec::with_capacity(removed.len() + moved.len());
        for &key in removed {
            let slot = self
                .index(key)
                .filter(|_| key.is_terminal())
                .ok_or(CostmapError::UnknownNode(key))?;
            if slots.contains(&slot) {
                return Err(CostmapError::DuplicateNode(key));
            }
            slots.push(slot);
        }
        for &(id, position) in moved {
            let key = NodeKey::Vehicle(id);
            let slot = self.index(key).ok_or(CostmapError::UnknownNode(key))?;
            if slots.contains(&slot) {
                return Err(CostmapError::DuplicateNode(key));
            }
            self.check_free(key, position)?;
            slots.push(slot);
        }
        let mut delta = GraphDelta::default();
        self.remove_edges_of_all(&slots, &mut delta);
        let (gone, moving) = slots.split_at(removed.len());
        for &slot in gone {
            self.drop_node(slot, &mut delta);
        }
        for (&slot, &(id, position)) in moving.iter().zip(moved) {
            self.slots[slot as usize]
                .as_mut()
                .expect("live slot")
                .position = position;
            delta.moved_nodes.push((slot, NodeKey::Vehicle(id)));
        }
        self.join_to_all(moving, &mut delta);
        Ok(self.stamp(delta))
    }

    fn pop_up_obstacle(
        &mut self,
        id: u32,
        polygon: &Polygon,
        delta: &mut GraphDelta,
    ) -> Result<(), CostmapError> {
        let Err(index) = self.obstacle_index(id) else {
            return Err(CostmapError::DuplicateObstacle(id));
        };
        VisibilityGraph::check_obstacle_range(id, polygon)?;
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
        let blocked: Vec<(NodeIndex, NodeIndex)> = flat_map_range(
            graph.slots.len() as NodeIndex,
            2 * graph.edge_count(),
            |a| {
                let pa = graph.slots[a as usize].as_ref().map(|n| n.position);
                graph
                    .neighbours(a)
                    .iter()
                    .filter(move |edge| a < edge.to)
                    .filter_map(move |&Edge { to: b, .. }| {
                        let (pa, pb) = (pa?, graph.node(b).position);
                        (inflated.may_intersect_segment(pa, pb)
                            && segment_enters_interior(pa, pb, polygon))
                        .then_some((a, b))
                    })
            },
        );
        for &(a, b) in &blocked {
            self.remove_edge(a, b);
            delta.removed_edges.push((a, b));
        }
        self.obstacle_ids.insert(index, id);
        self.obstacles.insert(index, polygon.clone());
        let corners: Vec<Node> = corner_nodes(id, polygon, self.bounds).collect();
        let new_slots: Vec<NodeIndex> = corners
            .into_iter()
            .map(|corner| {
                let key = corner.key;
                let slot = self.insert_node(corner);
                delta.added_nodes.push((slot, key));
                slot
            })
            .collect();
        // After the corners are in, so that they are indexed too.
        self.index_corners();
        self.join_to_all(&new_slots, delta);
        Ok(())
    }

    fn remove_obstacle(&mut self, id: u32, delta: &mut GraphDelta) -> Result<(), CostmapError> {
        let Ok(index) = self.obstacle_index(id) else {
            return Err(CostmapError::UnknownObstacle(id));
        };
        let corners: Vec<NodeIndex> = (0..self.obstacles.polygons()[index].len() as u32)
            .filter_map(|vertex| {
                self.index(NodeKey::Corner {
                    obstacle: id,
                    vertex,
                })
            })
            .collect();
        self.remove_edges_of_all(&corners, delta);
        for slot in corners {
            self.drop_node(slot, delta);
        }
        self.obstacle_ids.remove(index);
        let polygon = self.obstacles.remove(index);
        self.index_corners();
        // Only pairs whose segment entered the removed obstacle can become visible. Pairs
        // already joined stay joined: removing an obstacle never blocks anything.
        let inflated = polygon.aabb().inflated();
        let graph = &*self;
        // Cohen-Sutherland outcodes: two points on the same outer side of the box cannot
        // join across it, which rejects most pairs with one AND.
        let outcode = |p: Point| {
            u8::from(p.x < inflated.min.x)
                | (u8::from(p.x > inflated.max.x) << 1)
                | (u8::from(p.y < inflated.min.y) << 2)
                | (u8::from(p.y > inflated.max.y) << 3)
        };
        let live: Vec<(NodeIndex, Point, u8)> = graph
            .slots
            .iter()
            .enumerate()
            .filter_map(|(i, n)| {
                n.as_ref()
                    .map(|n| (i as NodeIndex, n.position, outcode(n.position)))
            })
            .collect();
        let pairs = live.len() * live.len() / 2;
        let added: Vec<(NodeIndex, NodeIndex)> =
            flat_map_range(live.len() as NodeIndex, pairs, |i| {
                let (a, pa, code_a) = live[i as usize];
                let polygon = &polygon;
                live[i as usize + 1..]
                    .iter()
                    .filter_map(move |&(b, pb, code_b)| {
                        (code_a & code_b == 0
                            && inflated.may_intersect_segment(pa, pb)
                            && segment_enters_interior(pa, pb, polygon)
                            && graph.edge_allowed(a, b))
                        .then_some((a, b))
                    })
            });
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
        let slot = self.insert_node(Node::terminal(key, position));
        delta.added_nodes.push((slot, key));
        self.join_to_all(&[slot], delta);
        Ok(())
    }

    /// Joins each of `new` (nodes without edges yet) to every other live node it may see,
    /// including the others of `new`.
    fn join_to_all(&mut self, new: &[NodeIndex], delta: &mut GraphDelta) {
        let capacity = self.slots.len() as NodeIndex;
        let graph = &*self;
        // Each new node tests every other from its own viewpoint (see `uavplan_geom::View`).
        let views: Vec<View> = new
            .iter()
            .map(|&a| graph.obstacles.view_from(graph.node(a).position))
            .collect();
        // By slot: its place in `new`, or `usize::MAX` for a node that is not new. Among the
        // new nodes each pair is tested once: the earlier one joins the later.
        let mut rank = vec![usize::MAX; capacity as usize];
        for (k, &a) in new.iter().enumerate() {
            rank[a as usize] = k;
        }
        let work = new.len() * capacity as usize;
        let edges: Vec<(NodeIndex, NodeIndex)> = flat_map_range(capacity, work, |b| {
            let views = &views;
            // How many of `new` join `b`: all for an old node, the earlier ones for a new
            // node, none for a free slot.
            let joiners = if graph.slots[b as usize].is_some() {
                rank[b as usize]
            } else {
                0
            };
            new.iter()
                .zip(views)
                .take(joiners)
                .filter_map(move |(&a, view)| graph.edge_allowed_in(view, a, b).then_some((a, b)))
        });
        for &(a, b) in &edges {
            self.add_edge(a, b);
        }
        delta.added_edges.extend(edges);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Scene;

    fn square(x: f64, y: f64, side: f64) -> Polygon {
        Polygon::new(vec![
            Point::new(x, y),
            Point::new(x + side, y),
            Point::new(x + side, y + side),
            Point::new(x, y + side),
        ])
        .unwrap()
    }

    /// Two vehicles, two targets, one square between them.
    fn scene() -> Scene {
        Scene {
            vehicles: vec![(1, Point::new(0.0, 0.0)), (2, Point::new(20.0, 0.0))],
            targets: vec![(1, Point::new(0.0, 20.0)), (2, Point::new(20.0, 20.0))],
            obstacles: vec![(1, square(8.0, 8.0, 4.0))],
            bounds: None,
        }
    }

    /// Applies `change` and checks what the delta names, against a rebuild.
    fn check(change: WorldChange, expect: impl Fn(&VisibilityGraph, &GraphDelta)) {
        let mut graph = VisibilityGraph::build(&scene()).unwrap();
        let delta = graph.apply(&change).unwrap();
        assert!(graph.same_as(&VisibilityGraph::build(&graph.scene()).unwrap()));
        expect(&graph, &delta);
    }

    #[test]
    fn pop_up_target_touches_only_the_new_node() {
        check(
            WorldChange::PopUpTarget {
                id: 9,
                position: Point::new(10.0, 30.0),
            },
            |graph, delta| {
                let slot = graph.index(NodeKey::Target(9)).unwrap();
                assert_eq!(delta.added_nodes, vec![(slot, NodeKey::Target(9))]);
                assert!(delta.removed_edges.is_empty());
                assert!(!delta.added_edges.is_empty());
                assert!(
                    delta
                        .added_edges
                        .iter()
                        .all(|&(a, b)| a == slot || b == slot)
                );
            },
        );
    }

    #[test]
    fn removing_a_target_or_vehicle_only_erases() {
        for change in [WorldChange::RemoveTarget(1), WorldChange::VehicleLost(2)] {
            check(change, |_, delta| {
                assert_eq!(delta.removed_nodes.len(), 1);
                assert!(delta.added_edges.is_empty());
                assert!(delta.added_nodes.is_empty());
            });
        }
    }

    #[test]
    fn pop_up_obstacle_removes_crossing_edges_and_adds_its_corners() {
        check(
            WorldChange::PopUpObstacle {
                id: 2,
                polygon: square(-1.0, 9.0, 2.0),
            },
            |graph, delta| {
                assert_eq!(delta.added_nodes.len(), 4);
                // Vehicle 1 no longer sees target 1 straight up.
                let v1 = graph.index(NodeKey::Vehicle(1)).unwrap();
                let t1 = graph.index(NodeKey::Target(1)).unwrap();
                assert!(delta.removed_edges.contains(&(v1.min(t1), v1.max(t1))));
            },
        );
    }

    #[test]
    fn removing_an_obstacle_reopens_blocked_pairs() {
        check(WorldChange::RemoveObstacle(1), |graph, delta| {
            assert_eq!(delta.removed_nodes.len(), 4);
            let v1 = graph.index(NodeKey::Vehicle(1)).unwrap();
            let t2 = graph.index(NodeKey::Target(2)).unwrap();
            assert!(delta.added_edges.contains(&(v1.min(t2), v1.max(t2))));
            assert_eq!(graph.edge_count(), 6);
        });
    }

    /// Every edge's twin is the same edge seen from its other end, after every change of
    /// a long random sequence (removals move edges within their lists).
    #[test]
    fn every_edge_knows_its_twin_after_any_changes() {
        use crate::random_scene::{RandomSceneParams, random_change, random_scene};
        use rand::SeedableRng;
        let mut graph =
            VisibilityGraph::build(&random_scene(&RandomSceneParams::benchmark(12, 7))).unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let mut next_id = 1_000;
        let mut removed = 0;
        for _ in 0..200 {
            let change = random_change(&graph, &mut rng, &mut next_id);
            if let Ok(delta) = graph.apply(&change) {
                removed += delta.removed_edges.len();
            }
            for (a, list) in graph.adjacency.iter().enumerate() {
                for edge in list {
                    let twin = graph.adjacency[edge.to as usize][edge.twin as usize];
                    assert_eq!(twin.to, a as NodeIndex, "after {change:?}");
                    assert_eq!(twin.length, edge.length);
                }
            }
        }
        assert!(removed > 1_000, "the sequence removed only {removed} edges");
    }

    #[test]
    fn a_moved_vehicle_keeps_its_slot() {
        let before = VisibilityGraph::build(&scene()).unwrap();
        let slot = before.index(NodeKey::Vehicle(1)).unwrap();
        check(
            WorldChange::VehicleMoved {
                id: 1,
                position: Point::new(10.0, 2.0),
            },
            |graph, delta| {
                assert_eq!(graph.index(NodeKey::Vehicle(1)), Some(slot));
                assert_eq!(delta.moved_nodes, vec![(slot, NodeKey::Vehicle(1))]);
                assert_eq!(graph.position(slot), Some(Point::new(10.0, 2.0)));
            },
        );
    }

    #[test]
    fn refused_changes_name_the_fault_and_change_nothing() {
        let cases = [
            (
                WorldChange::PopUpTarget {
                    id: 5,
                    position: Point::new(10.0, 10.0),
                },
                "target 5 at (10, 10) lies inside obstacle 1",
            ),
            (
                WorldChange::PopUpTarget {
                    id: 1,
                    position: Point::new(1.0, 1.0),
                },
                "target 1 appears twice",
            ),
            (
                WorldChange::RemoveObstacle(7),
                "obstacle 7 is not in the scene",
            ),
            (WorldChange::VehicleLost(7), "vehicle 7 is not in the scene"),
            (
                WorldChange::PopUpObstacle {
                    id: 3,
                    polygon: square(-1.0, -1.0, 2.0),
                },
                "vehicle 1 at (0, 0) lies inside obstacle 3",
            ),
            (
                WorldChange::PopUpObstacle {
                    id: 1,
                    polygon: square(30.0, 30.0, 2.0),
                },
                "obstacle 1 appears twice",
            ),
            (
                WorldChange::VehicleMoved {
                    id: 2,
                    position: Point::new(f64::NAN, 0.0),
                },
                "vehicle 2 has a non-finite position (NaN, 0)",
            ),
            // A vehicle and a target 2e300 apart saw each other and were "unreachable": the
            // distance overflowed.
            (
                WorldChange::PopUpTarget {
                    id: 5,
                    position: Point::new(-1e300, 0.0),
                },
                "target 5 at (-1e300, 0) is too far out: coordinates must be within +-1e9",
            ),
            (
                WorldChange::VehicleMoved {
                    id: 2,
                    position: Point::new(0.0, 2e9),
                },
                "vehicle 2 at (0, 2000000000) is too far out: coordinates must be within +-1e9",
            ),
            (
                WorldChange::PopUpObstacle {
                    id: 3,
                    polygon: square(30.0, 30.0, 1e300),
                },
                "obstacle 3 has a vertex at (1e300, 30), too far out: coordinates must be within +-1e9",
            ),
        ];
        let mut far = scene();
        far.vehicles[0].1 = Point::new(1e300, 0.0);
        assert_eq!(
            VisibilityGraph::build(&far).unwrap_err().to_string(),
            "vehicle 1 at (1e300, 0) is too far out: coordinates must be within +-1e9"
        );
        let mut far = scene();
        far.obstacles[0].1 = square(-2e9, 0.0, 1.0);
        assert_eq!(
            VisibilityGraph::build(&far).unwrap_err().to_string(),
            "obstacle 1 has a vertex at (-2000000000, 0), too far out: coordinates must be within +-1e9"
        );
        for (change, message) in cases {
            let mut graph = VisibilityGraph::build(&scene()).unwrap();
            let error = graph.apply(&change).unwrap_err();
            assert_eq!(error.to_string(), message);
            assert!(graph.same_as(&VisibilityGraph::build(&scene()).unwrap()));
        }
    }
}
