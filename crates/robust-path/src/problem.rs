//! A robust shortest-path problem: an uncertain graph with its origin and goal.

use crate::{GraphError, UncertainGraph};

/// An uncertain graph with the origin and goal to plan between (what a graph file holds and
/// what the generators produce).
#[derive(Clone, Debug, PartialEq)]
pub struct RobustProblem {
    graph: UncertainGraph,
    origin: usize,
    goal: usize,
}

impl RobustProblem {
    /// A problem on `graph`; origin and goal must be nodes of it.
    pub fn new(graph: UncertainGraph, origin: usize, goal: usize) -> Result<Self, GraphError> {
        for (role, node) in [("origin", origin), ("goal", goal)] {
            if node >= graph.node_count() {
                return Err(GraphError::UnknownEndpoint {
                    role,
                    node,
                    node_count: graph.node_count(),
                });
            }
        }
        Ok(RobustProblem {
            graph,
            origin,
            goal,
        })
    }

    /// The graph.
    pub fn graph(&self) -> &UncertainGraph {
        &self.graph
    }

    /// Where paths start.
    pub fn origin(&self) -> usize {
        self.origin
    }

    /// Where paths end.
    pub fn goal(&self) -> usize {
        self.goal
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn endpoints_must_be_nodes() {
        let g = UncertainGraph::from_intervals(2, false, &[(0, 1, 1.0, 2.0)]).unwrap();
        assert!(RobustProblem::new(g.clone(), 0, 1).is_ok());
        let e = RobustProblem::new(g, 0, 2).unwrap_err();
        assert_eq!(
            e.to_string(),
            "the goal is node 2, but the graph's nodes are 0 to 1"
        );
    }
}
