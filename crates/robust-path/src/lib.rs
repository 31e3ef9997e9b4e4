//! Robust shortest paths on graphs with uncertain arc costs (thesis ch. 3).
//!
//! An [`UncertainGraph`] gives each arc an interval `[c_l, c_u]` and the mean and standard
//! deviation that go with it (uniform costs, SPEC "Chapter 3"). On it:
//!
//! - [`nominal_path`]: Dijkstra on mean costs;
//! - [`arsp()`]: the Approximate Robust Shortest Path of sec. 3.5, Dijkstra on
//!   `c-bar + alpha sigma^2` from the goal, with every node's successor, `D`, `M` and `V`;
//!   [`minimum_variance_path`] (eq. 3.8), [`alpha_from_beta`] (eq. 3.11) and
//!   [`arsp_for_beta`], which turns a confidence `beta` into an alpha;
//! - [`bertsimas_sim()`]: the robust path with budget Gamma of sec. 3.6.2, one Dijkstra per
//!   distinct deviation in parallel, with [`bertsimas_sim_lee_kwon`] (about half the
//!   subproblems, same objective), [`bertsimas_sim_pruned()`] (the same objective from about a
//!   tenth of them, by exact bounds and A*) and [`bertsimas_sim_milp()`] (the robust
//!   counterpart on HiGHS) beside it;
//! - [`rdsp()`]: the minimax-regret path of sec. 3.6.1 (eq. 3.12) on HiGHS, with a time limit
//!   and a [`MilpStatus`];
//! - [`evaluate_paths`]: seeded, parallel Monte Carlo of path costs (sec. 3.6.3);
//! - [`generators`]: the thesis's random graphs (sec. 3.6.3, with costs in the unit of its
//!   Table 3.2, [`generators::THESIS_3_6_COST_PER_LENGTH`]; sec. 3.7; Fig. 3-3), and
//!   [`berry_esseen`]: the bound of eq. 3.5 and the error it bounds (Fig. 3-2).
//!
//! Graph files (JSON or RON, `docs/robust-graph-format.md`) are parsed from text by
//! [`RobustProblem::from_json_str`] and [`RobustProblem::from_ron_str`]; this crate reads no
//! files and prints nothing. "No path" is a result (`None`, [`MilpStatus::NoPath`]), a MILP
//! stopped by its time limit is a status, and bad numbers are errors naming the arc. Costs are
//! at most [`MAX_COST`] and graphs have at most [`MAX_NODES`] nodes, so no sum a planner forms
//! overflows; a parameter that makes a weight overflow (a huge alpha or beta) is an error
//! ([`PlanError::WeightOverflow`], [`PlanError::AlphaTooLarge`], [`PlanError::BetaTooLarge`]),
//! never a missing path.
//!
//! ```
//! use uavplan_robust_path::{UncertainGraph, arsp_for_beta, nominal_path, path_stats};
//!
//! // From node 0 to node 3: a short route through an uncertain region (via 1) and a longer,
//! // predictable one (via 2). Arcs are (from, to, lower cost, upper cost), undirected.
//! let graph = UncertainGraph::from_intervals(
//!     4,
//!     false,
//!     &[(0, 1, 0.5, 2.5), (1, 3, 0.5, 2.5), (0, 2, 1.6, 1.8), (2, 3, 1.6, 1.8)],
//! )?;
//! let nominal = nominal_path(&graph, 0, 3)?.expect("0 reaches 3");
//! assert_eq!(nominal.nodes(), &[0, 1, 3]);
//!
//! // Ask for the path whose cost stays below mean + 1 sigma (about 84% confidence).
//! let (choice, robust) = arsp_for_beta(&graph, 0, 3, 1.0)?.expect("0 reaches 3");
//! assert_eq!(robust.path.nodes(), &[0, 2, 3]);
//! let (n, r) = (path_stats(&graph, &nominal), path_stats(&graph, &robust.path));
//! assert!(r.mean > n.mean && r.sigma() < n.sigma());
//! assert!(r.mean + r.sigma() < n.mean + n.sigma());
//! assert!(choice.alpha > 0.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod alpha_choice;
mod arsp;
pub mod berry_esseen;
mod bertsimas_sim;
mod bertsimas_sim_milp;
mod bertsimas_sim_pruned;
mod dijkstra;
mod error;
mod file;
pub mod generators;
mod graph;
mod lee_kwon;
mod milp;
mod monte_carlo;
mod path;
mod problem;
mod rdsp;
mod visibility;

pub use alpha_choice::{
    AlphaChoice, alpha_from_beta, arsp_for_beta, choose_alpha, minimum_variance_path,
};
pub use arsp::{ArspRoute, ArspTree, arsp, arsp_route};
pub use bertsimas_sim::{BertsimasSimRoute, bertsimas_sim, robust_cost};
pub use bertsimas_sim_milp::bertsimas_sim_milp;
pub use bertsimas_sim_pruned::bertsimas_sim_pruned;
pub use dijkstra::{ShortestPathTree, Step, nominal_path, nominal_tree, shortest_path_tree};
pub use error::{FilePart, GraphError, PlanError};
pub use graph::{ArcCost, ArcInput, MAX_COST, MAX_NODES, UncertainArc, UncertainGraph};
pub use lee_kwon::bertsimas_sim_lee_kwon;
pub use milp::{MilpOptions, MilpRoute, MilpStatus};
pub use monte_carlo::{
    CostDistribution, Histogram, MAX_SAMPLES, REALIZATIONS_PER_CHUNK, THESIS_SAMPLES,
    evaluate_path, evaluate_paths,
};
pub use path::{Path, PathStats, path_stats, performance_index};
pub use problem::RobustProblem;
pub use rdsp::{rdsp, robust_deviation};
pub use visibility::KeyedUncertainGraph;
