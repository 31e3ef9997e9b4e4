//! Seeded generators of the thesis's test graphs: the random graphs of sec. 3.6.3
//! ([`thesis_3_6()`]), the 250-node example of sec. 3.7 ([`thesis_3_7()`]) and the 3-node example
//! of Fig. 3-3 ([`fig_3_3()`]).

mod connect;
mod fig_3_3;
mod thesis_3_6;
mod thesis_3_7;
mod unit_square;

pub use connect::{segment_meets_box, spanning_tree_plus_shortest_pairs};
pub use fig_3_3::{FIG_3_3_CROSSOVER_SIGMA, fig_3_3};
pub use thesis_3_6::{
    TABLE_3_1, THESIS_3_6_COST_PER_LENGTH, Thesis36Params, high_uncertainty_region,
    table_3_1_arc_count, thesis_3_6,
};
pub use thesis_3_7::{Thesis37Params, thesis_3_7};
pub use unit_square::MAX_GENERATED_NODES;
