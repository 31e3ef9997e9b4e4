//! Monte Carlo evaluation of paths (thesis sec. 3.6.3): realizations of every arc's cost,
//! each uniform on its interval and independent, and the distribution of each path's cost
//! under the same realizations.
//!
//! Realizations are drawn in fixed chunks of [`REALIZATIONS_PER_CHUNK`]; chunk `k` uses
//! ChaCha8 seeded with the seed on stream `2^63 + k` (the graph generators draw on stream
//! 0), and draws every arc of the graph in index order. So the costs depend only on the seed and the graph: not on the thread count, and
//! not on which other paths are evaluated alongside.

use rand::{Rng, RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;

use crate::{Path, PlanError, UncertainGraph};

/// Realizations drawn from one random stream.
pub const REALIZATIONS_PER_CHUNK: usize = 64;

/// The thesis's number of realizations (sec. 3.6.3).
pub const THESIS_SAMPLES: usize = 2000;

/// The most realizations [`evaluate_paths`] draws: every path's cost in every realization is
/// kept (for the quantiles), 0.8 GB per path at this count.
pub const MAX_SAMPLES: usize = 100_000_000;

/// The distribution of one path's cost over the realizations.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CostDistribution {
    /// The cost in every realization, in realization order (so two paths' costs pair up).
    pub costs: Vec<f64>,
    /// Sample mean.
    pub mean: f64,
    /// Sample standard deviation (denominator `n - 1`; 0 for one sample).
    pub sd: f64,
    /// Smallest cost seen.
    pub min: f64,
    /// Largest cost seen.
    pub max: f64,
    #[serde(skip)]
    sorted: Vec<f64>,
}

/// Counts of costs in equal-width bins over `[lower, upper]`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Histogram {
    /// Left edge of the first bin.
    pub lower: f64,
    /// Right edge of the last bin (included in it).
    pub upper: f64,
    /// Count per bin.
    pub counts: Vec<usize>,
    /// Costs below `lower`.
    pub below: usize,
    /// Costs above `upper`.
    pub above: usize,
}

impl CostDistribution {
    fn new(costs: Vec<f64>) -> CostDistribution {
        let n = costs.len() as f64;
        let mean = costs.iter().sum::<f64>() / n;
        let squares: f64 = costs.iter().map(|c| (c - mean).powi(2)).sum();
        let sd = if costs.len() > 1 {
            (squares / (n - 1.0)).sqrt()
        } else {
            0.0
        };
        let mut sorted = costs.clone();
        sorted.sort_by(f64::total_cmp);
        CostDistribution {
            mean,
            sd,
            min: sorted[0],
            max: sorted[sorted.len() - 1],
            costs,
            sorted,
        }
    }

    /// The `p`-quantile (`p` clamped to [0, 1]; a NaN `p` gives the median), interpolating
    /// linearly between order statistics (Hyndman and Fan's type 7, the default of R and
    /// NumPy).
    pub fn quantile(&self, p: f64) -> f64 {
        let p = if p.is_nan() { 0.5 } else { p.clamp(0.0, 1.0) };
        let h = p * (self.sorted.len() - 1) as f64;
        let below = h.floor() as usize;
        let above = (below + 1).min(self.sorted.len() - 1);
        let fraction = h - below as f64;
        self.sorted[below] + fraction * (self.sorted[above] - self.sorted[below])
    }

    /// Several quantiles at once.
    pub fn quantiles(&self, ps: &[f64]) -> Vec<f64> {
        ps.iter().map(|&p| self.quantile(p)).collect()
    }

    /// A histogram of `bins` equal bins from the smallest to the largest cost (0 bins is
    /// taken as 1).
    pub fn histogram(&self, bins: usize) -> Histogram {
        self.histogram_over(bins, self.min, self.max)
    }

    /// A histogram of `bins` equal bins over `[lower, upper]` (0 bins is taken as 1), so
    /// several paths can share bins.
    pub fn histogram_over(&self, bins: usize, lower: f64, upper: f64) -> Histogram {
        let bins = bins.max(1);
        let mut histogram = Histogram {
            lower,
            upper,
            counts: vec![0; bins],
            below: 0,
            above: 0,
        };
        let width = (upper - lower) / bins as f64;
        for &cost in &self.sorted {
            if cost < lower {
                histogram.below += 1;
            } else if cost > upper {
                histogram.above += 1;
            } else {
                let bin = if width > 0.0 {
                    (((cost - lower) / width) as usize).min(bins - 1)
                } else {
                    0
                };
                histogram.counts[bin] += 1;
            }
        }
        histogram
    }
}

/// Evaluates every path of `paths` under the same `samples` realizations drawn from `seed`.
/// Returns one distribution per path, in order.
///
/// Errors: `samples` is 0 or above [`MAX_SAMPLES`].
///
/// # Panics
/// If a path names an arc `graph` does not have.
pub fn evaluate_paths(
    graph: &UncertainGraph,
    paths: &[Path],
    samples: usize,
    seed: u64,
) -> Result<Vec<CostDistribution>, PlanError> {
    if !(1..=MAX_SAMPLES).contains(&samples) {
        return Err(PlanError::InvalidParameter {
            name: "samples",
            value: samples as f64,
            requirement: "in 1..=100000000 (MAX_SAMPLES)",
        });
    }
    let chunks = samples.div_ceil(REALIZATIONS_PER_CHUNK);
    let per_chunk: Vec<Vec<Vec<f64>>> = (0..chunks)
        .into_par_iter()
        .map(|chunk| {
            let count = REALIZATIONS_PER_CHUNK.min(samples - chunk * REALIZATIONS_PER_CHUNK);
            let mut rng = chunk_rng(seed, chunk);
            let mut realization = vec![0.0; graph.arc_count()];
            let mut costs = vec![Vec::with_capacity(count); paths.len()];
            for _ in 0..count {
                draw_realization(graph, &mut rng, &mut realization);
                for (path, out) in paths.iter().zip(costs.iter_mut()) {
                    // From +0: `sum()` of no arcs (a path that stays at its origin) is -0.
                    out.push(
                        path.arcs()
                            .iter()
                            .fold(0.0, |cost, &a| cost + realization[a]),
                    );
                }
            }
            costs
        })
        .collect();
    let mut all = vec![Vec::with_capacity(samples); paths.len()];
    for chunk in per_chunk {
        for (out, costs) in all.iter_mut().zip(chunk) {
            out.extend(costs);
        }
    }
    Ok(all.into_iter().map(CostDistribution::new).collect())
}

/// Evaluates one path: [`evaluate_paths`] with a single path.
pub fn evaluate_path(
    graph: &UncertainGraph,
    path: &Path,
    samples: usize,
    seed: u64,
) -> Result<CostDistribution, PlanError> {
    let mut all = evaluate_paths(graph, std::slice::from_ref(path), samples, seed)?;
    Ok(all.remove(0))
}

/// The first of the streams the chunks draw on: the upper half of ChaCha's stream numbers.
/// The graph generators draw on stream 0 of `ChaCha8Rng::seed_from_u64(seed)`, so with the
/// graph's own seed the first chunk used to replay the generator's numbers (its first
/// realization was a function of the node coordinates and the arcs' gammas).
const MONTE_CARLO_STREAMS: u64 = 1 << 63;

/// The random stream of chunk `chunk`.
fn chunk_rng(seed: u64, chunk: usize) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(MONTE_CARLO_STREAMS | chunk as u64);
    rng
}

/// One realization: every arc's cost uniform on `[lower, upper]`, in arc order.
fn draw_realization(graph: &UncertainGraph, rng: &mut impl Rng, out: &mut [f64]) {
    for (cost, arc) in out.iter_mut().zip(graph.arcs()) {
        let u: f64 = rng.random();
        *cost = arc.lower() + u * arc.deviation();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn graph() -> UncertainGraph {
        UncertainGraph::from_intervals(
            3,
            false,
            &[(0, 1, 1.0, 3.0), (1, 2, 2.0, 2.0), (0, 2, 0.0, 10.0)],
        )
        .unwrap()
    }

    fn check(nodes: Vec<usize>, mean: f64, sd: f64) {
        let g = graph();
        let path = Path::from_nodes(&g, nodes).unwrap();
        let d = evaluate_path(&g, &path, 20_000, 7).unwrap();
        // 4 standard errors of the mean; sd within 3%.
        let tolerance = 4.0 * sd / (20_000f64).sqrt() + 1e-12;
        assert!((d.mean - mean).abs() <= tolerance, "mean {}", d.mean);
        assert!((d.sd - sd).abs() <= 0.03 * sd + 1e-12, "sd {}", d.sd);
        assert!(d.min >= path_lower(&g, &path) && d.max <= path_upper(&g, &path));
    }

    fn path_lower(g: &UncertainGraph, p: &Path) -> f64 {
        p.arcs().iter().map(|&a| g.arc(a).lower()).sum()
    }

    fn path_upper(g: &UncertainGraph, p: &Path) -> f64 {
        p.arcs().iter().map(|&a| g.arc(a).upper()).sum()
    }

    #[test]
    fn costs_are_uniform_on_the_intervals() {
        check(vec![0, 1, 2], 4.0, 2.0 / 12f64.sqrt());
        check(vec![0, 2], 5.0, 10.0 / 12f64.sqrt());
        check(vec![1], 0.0, 0.0);
    }

    #[test]
    fn a_path_that_stays_at_its_origin_costs_plus_zero() {
        let g = graph();
        let d = evaluate_path(&g, &Path::from_nodes(&g, vec![1]).unwrap(), 10, 1).unwrap();
        for cost in [d.mean, d.sd, d.min, d.max] {
            assert!(cost == 0.0 && cost.is_sign_positive(), "{cost:?}");
        }
    }

    #[test]
    fn the_chunks_do_not_replay_a_generator_seeded_alike() {
        // The generators draw on stream 0 of the seed; every chunk on a stream of its own.
        for seed in [0, 5, 2004] {
            let mut generator = ChaCha8Rng::seed_from_u64(seed);
            let drawn: Vec<u64> = (0..8).map(|_| generator.next_u64()).collect();
            for chunk in 0..4 {
                let mut rng = chunk_rng(seed, chunk);
                let ours: Vec<u64> = (0..8).map(|_| rng.next_u64()).collect();
                assert_ne!(ours, drawn, "seed {seed}, chunk {chunk}");
            }
        }
    }

    #[test]
    fn same_seed_same_costs_whatever_else_is_evaluated() {
        let g = graph();
        let a = Path::from_nodes(&g, vec![0, 1, 2]).unwrap();
        let b = Path::from_nodes(&g, vec![0, 2]).unwrap();
        let both = evaluate_paths(&g, &[a.clone(), b], 1000, 3).unwrap();
        let alone = evaluate_path(&g, &a, 1000, 3).unwrap();
        assert_eq!(both[0], alone);
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let serial = pool.install(|| evaluate_path(&g, &a, 1000, 3).unwrap());
        assert_eq!(serial, alone);
        assert_ne!(evaluate_path(&g, &a, 1000, 4).unwrap(), alone);
    }

    #[test]
    fn quantiles_and_histograms() {
        let d = CostDistribution::new(vec![4.0, 1.0, 3.0, 2.0, 5.0]);
        assert_eq!(d.quantile(0.0), 1.0);
        assert_eq!(d.quantile(0.5), 3.0);
        assert_eq!(d.quantile(0.125), 1.5);
        assert_eq!(d.quantiles(&[1.0, 2.0]), vec![5.0, 5.0]);
        assert!((d.sd - 2.5f64.sqrt()).abs() < 1e-12);
        let h = d.histogram(2);
        assert_eq!(h.counts, vec![2, 3]);
        let h = d.histogram_over(3, 2.0, 4.0);
        assert_eq!((h.below, h.counts.clone(), h.above), (1, vec![1, 1, 1], 1));
        for (samples, shown) in [
            (0, "0"),
            (MAX_SAMPLES + 1, "100000001"),
            (usize::MAX, "1.8446744073709552e19"),
        ] {
            assert_eq!(
                evaluate_paths(&graph(), &[], samples, 1)
                    .unwrap_err()
                    .to_string(),
                format!("samples is {shown}, but it must be in 1..=100000000 (MAX_SAMPLES)")
            );
        }
    }
}
