//! Node identities: what a visibility-graph node stands for, and its slot in the graph.

use serde::{Deserialize, Serialize};

/// What a node of the visibility graph is. Stable across updates, unlike [`NodeIndex`].
///
/// The order (vehicles, then targets, then corners; each by id) is the canonical order of
/// every listing this crate produces.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum NodeKey {
    /// A vehicle, by id.
    Vehicle(u32),
    /// A target, by id.
    Target(u32),
    /// A convex corner of an obstacle: the obstacle's id and the vertex's position in the
    /// obstacle's vertex list as given (0-based).
    Corner {
        /// The obstacle's id.
        obstacle: u32,
        /// The vertex's index in the obstacle's input vertex list.
        vertex: u32,
    },
}

impl NodeKey {
    /// Whether this is a vehicle or a target (an end point of cost-map paths).
    pub fn is_terminal(self) -> bool {
        !matches!(self, NodeKey::Corner { .. })
    }
}

impl std::fmt::Display for NodeKey {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            NodeKey::Vehicle(id) => write!(f, "vehicle {id}"),
            NodeKey::Target(id) => write!(f, "target {id}"),
            NodeKey::Corner { obstacle, vertex } => {
                write!(f, "corner {vertex} of obstacle {obstacle}")
            }
        }
    }
}

/// A node's slot in one [`crate::VisibilityGraph`]. Slots of removed nodes are reused by
/// later additions, so an index means nothing outside the graph state it came from.
pub type NodeIndex = u32;
