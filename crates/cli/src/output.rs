//! The documents the command line prints: JSON for machines, text for people.

use std::fmt::Write;

use serde::Serialize;
use uavplan_costmap::{CostMap, NodeKey, VisibilityGraph};
use uavplan_mission::ReplayReport;

/// A node as `visgraph` and `costmap` list it. For a corner, `id` is its obstacle's id and
/// `vertex` its position in that obstacle's vertex list.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NodeDoc {
    /// `"vehicle"`, `"target"` or `"corner"`.
    pub kind: &'static str,
    /// The entity's id (the obstacle's, for a corner).
    pub id: u32,
    /// For a corner: the vertex's index in its obstacle.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vertex: Option<u32>,
    /// Position, x.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub x: Option<f64>,
    /// Position, y.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub y: Option<f64>,
}

impl NodeDoc {
    fn new(key: NodeKey) -> NodeDoc {
        let (kind, id, vertex) = match key {
            NodeKey::Vehicle(id) => ("vehicle", id, None),
            NodeKey::Target(id) => ("target", id, None),
            NodeKey::Corner { obstacle, vertex } => ("corner", obstacle, Some(vertex)),
        };
        NodeDoc {
            kind,
            id,
            vertex,
            x: None,
            y: None,
        }
    }
}

/// `uavplan visgraph --format json`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct VisgraphDoc {
    /// Nodes in canonical order: vehicles, targets, corners, each by id.
    pub nodes: Vec<NodeDoc>,
    /// `[a, b, length]`, `a < b` indexes into `nodes`.
    pub edges: Vec<(usize, usize, f64)>,
}

/// `uavplan costmap --format json`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CostmapDoc {
    /// Vehicles then targets, each by id.
    pub nodes: Vec<NodeDoc>,
    /// `cost[i][j]`: shortest length from `nodes[i]` to `nodes[j]`, `null` when unreachable.
    pub cost: Vec<Vec<Option<f64>>>,
    /// `paths[i][j]`: its waypoints `[x, y]` from start to end, `null` when unreachable.
    pub paths: Vec<Vec<Option<Vec<[f64; 2]>>>>,
}

/// The visibility graph as a document.
pub fn visgraph_document(graph: &VisibilityGraph) -> VisgraphDoc {
    let nodes = graph.nodes();
    let position: std::collections::HashMap<NodeKey, usize> =
        nodes.iter().enumerate().map(|(i, n)| (n.0, i)).collect();
    VisgraphDoc {
        nodes: nodes
            .iter()
            .map(|&(key, _, p)| NodeDoc {
                x: Some(p.x),
                y: Some(p.y),
                ..NodeDoc::new(key)
            })
            .collect(),
        edges: graph
            .edges()
            .into_iter()
            .map(|(a, b, length)| (position[&a], position[&b], length))
            .collect(),
    }
}

/// The cost map as a document.
pub fn costmap_document(costs: &CostMap, graph: &VisibilityGraph) -> CostmapDoc {
    let table = costs.table(graph);
    CostmapDoc {
        nodes: table.nodes.iter().map(|&k| NodeDoc::new(k)).collect(),
        cost: table.cost,
        paths: table
            .paths
            .into_iter()
            .map(|row| {
                row.into_iter()
                    .map(|p| p.map(|pts| pts.iter().map(|q| [q.x, q.y]).collect()))
                    .collect()
            })
            .collect(),
    }
}

/// A short label: `V1`, `T14`, `O3.2` (corner 2 of obstacle 3).
fn short(key: NodeKey) -> String {
    match key {
        NodeKey::Vehicle(id) => format!("V{id}"),
        NodeKey::Target(id) => format!("T{id}"),
        NodeKey::Corner { obstacle, vertex } => format!("O{obstacle}.{vertex}"),
    }
}

/// `n` and the noun, plural unless `n` is 1: `count(1, "vehicle")` is `1 vehicle`, `count(0,
/// "SAM site")` is `0 SAM sites`, `count(2, "fix")` is `2 fixes`. The nouns the binary counts
/// are regular: `es` after s, x, ch and sh, else `s`.
pub(crate) fn count(n: impl std::fmt::Display, noun: &str) -> String {
    let n = n.to_string();
    if n == "1" {
        return format!("1 {noun}");
    }
    let sibilant = ["s", "x", "ch", "sh"].iter().any(|end| noun.ends_with(end));
    format!("{n} {noun}{}", if sibilant { "es" } else { "s" })
}

/// The visibility graph for people: counts, then each node's neighbours.
pub fn visgraph_text(graph: &VisibilityGraph) -> String {
    let nodes = graph.nodes();
    let of_kind = |f: fn(&NodeKey) -> bool| nodes.iter().filter(|n| f(&n.0)).count();
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{} ({}, {}, {}), {}",
        count(nodes.len(), "node"),
        count(of_kind(|k| matches!(k, NodeKey::Vehicle(_))), "vehicle"),
        count(of_kind(|k| matches!(k, NodeKey::Target(_))), "target"),
        count(
            of_kind(|k| matches!(k, NodeKey::Corner { .. })),
            "convex corner"
        ),
        count(graph.edge_count(), "edge")
    );
    for (key, slot, p) in &nodes {
        let mut neighbours: Vec<NodeKey> = graph
            .neighbours(*slot)
            .iter()
            .filter_map(|edge| graph.key(edge.to))
            .collect();
        neighbours.sort_unstable();
        let list: Vec<String> = neighbours.into_iter().map(short).collect();
        let _ = writeln!(
            out,
            "{:>8} ({:>8.2}, {:>8.2})  sees {}",
            short(*key),
            p.x,
            p.y,
            list.join(" ")
        );
    }
    out
}

/// The cost map for people: a matrix of lengths, `-` where unreachable.
pub fn costmap_text(costs: &CostMap, graph: &VisibilityGraph) -> String {
    let table = costs.table(graph);
    let mut out = String::new();
    let _ = write!(out, "{:>8}", "from\\to");
    for key in &table.nodes {
        let _ = write!(out, " {:>8}", short(*key));
    }
    out.push('\n');
    for (i, key) in table.nodes.iter().enumerate() {
        let _ = write!(out, "{:>8}", short(*key));
        for cost in &table.cost[i] {
            match cost {
                Some(c) => {
                    let _ = write!(out, " {c:>8.2}");
                }
                None => {
                    let _ = write!(out, " {:>8}", "-");
                }
            }
        }
        out.push('\n');
    }
    out
}

/// The replay for people: one line per event.
pub fn replay_text(report: &ReplayReport) -> String {
    let ms = |s: f64| s * 1e3;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "initial plan: visibility {:.3} ms, dijkstra {:.3} ms",
        ms(report.initial.visibility),
        ms(report.initial.dijkstra)
    );
    if report.steps.is_empty() {
        out.push_str("no events: nothing to replay (the scenario's `events` list is empty)\n");
        return out;
    }
    let _ = writeln!(
        out,
        "{:>8}  {:<20} {:>11} {:>11} {:>11} {:>11} {:>8} {:>6} {:>6}  equal",
        "time",
        "event",
        "incr vis ms",
        "incr dij ms",
        "scr vis ms",
        "scr dij ms",
        "speedup",
        "+edges",
        "-edges"
    );
    for step in &report.steps {
        // A step with nothing to update (an ignored event) takes no incremental time: no ratio.
        let speedup = if step.incremental.total() > 0.0 {
            format!("{:.1}x", step.scratch.total() / step.incremental.total())
        } else {
            "-".to_owned()
        };
        let equal = match step.equal {
            Some(true) => "yes",
            Some(false) => "NO",
            None => "-",
        };
        let _ = writeln!(
            out,
            "{:>8.1}  {:<20} {:>11.3} {:>11.3} {:>11.3} {:>11.3} {:>8} {:>6} {:>6}  {}",
            step.time,
            step.event,
            ms(step.incremental.visibility),
            ms(step.incremental.dijkstra),
            ms(step.scratch.visibility),
            ms(step.scratch.dijkstra),
            speedup,
            step.edges_added,
            step.edges_removed,
            equal
        );
        if step.ignored {
            let _ = writeln!(
                out,
                "{:>8}  the vehicle was lost with a popped-up obstacle before: nothing to update",
                ""
            );
        }
        for vehicle in &step.lost_vehicles {
            let _ = writeln!(
                out,
                "{:>8}  vehicle {vehicle} inside the obstacle as it popped up: lost with it",
                ""
            );
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::count;

    #[test]
    fn counts_are_singular_only_for_one() {
        assert_eq!(count(1, "vehicle"), "1 vehicle");
        assert_eq!(count(0, "vehicle"), "0 vehicles");
        assert_eq!(count(2_u64, "SAM site"), "2 SAM sites");
        assert_eq!(count(1_u32, "fix"), "1 fix");
        assert_eq!(count(3, "fix"), "3 fixes");
        assert_eq!(count(11, "edge"), "11 edges");
    }
}
