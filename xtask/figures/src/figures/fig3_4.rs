//! Fig. 3-4 (sec. 3.3.1): on the 3-node graph of Fig. 3-3, `mu_i + mu_3 + sqrt(sigma_i^2 +
//! sigma_3^2)` for paths i = 1, 2 against `sigma_3`: past the crossover (0.025) path 1 wins
//! although path 2 wins from node 1 to node 2, so `c-bar + beta sigma` cannot be propagated
//! node by node as Dijkstra propagates its labels.

use anyhow::{Result, anyhow};
use uavplan_robust_path::generators::{FIG_3_3_CROSSOVER_SIGMA, fig_3_3};
use uavplan_robust_path::{Path, arsp_for_beta, performance_index};

use crate::{Context, Figure, FigureOutput, ReportRow, Verdict, chart, csv};

/// Fig. 3-4.
pub(crate) struct Fig3_4;

/// The confidence of sec. 3.3.1.
const BETA: f64 = 1.0;
/// The plotted range of `sigma_3`.
const SIGMA_3_MAX: f64 = 0.05;
const STEPS: usize = 100;

/// `c-bar + beta sigma` from node 0 to node 2 through arc `first` (0: path 1, 1: path 2) and
/// path 3.
fn index_through(sigma_3: f64, first: usize) -> Result<f64> {
    let problem = fig_3_3(sigma_3)?;
    let graph = problem.graph();
    let path = Path::from_arcs(graph, 0, vec![first, 2])?;
    Ok(performance_index(graph, &path, BETA))
}

/// The `sigma_3` in `[low, high]` where `f` changes sign, by bisection to `tolerance`;
/// `f(low)` and `f(high)` must differ in sign.
fn bisect(
    f: impl Fn(f64) -> Result<f64>,
    mut low: f64,
    mut high: f64,
    tolerance: f64,
) -> Result<f64> {
    let mut f_low = f(low)?;
    if f_low.signum() == f(high)?.signum() {
        return Err(anyhow!("no sign change of f on [{low}, {high}]"));
    }
    while high - low > tolerance {
        let middle = 0.5 * (low + high);
        let f_middle = f(middle)?;
        if f_middle.signum() == f_low.signum() {
            (low, f_low) = (middle, f_middle);
        } else {
            high = middle;
        }
    }
    Ok(0.5 * (low + high))
}

impl Figure for Fig3_4 {
    fn id(&self) -> &'static str {
        "fig3-4"
    }

    fn title(&self) -> &'static str {
        "Fig. 3-4: nonlinearity of c + beta sigma on the 3-node example of Fig. 3-3 (beta = 1)"
    }

    fn run(&self, _ctx: &Context) -> Result<FigureOutput> {
        let sigmas: Vec<f64> = (0..=STEPS)
            .map(|k| SIGMA_3_MAX * k as f64 / STEPS as f64)
            .collect();
        let mut path_1 = Vec::with_capacity(sigmas.len());
        let mut path_2 = Vec::with_capacity(sigmas.len());
        for &s in &sigmas {
            path_1.push((s, index_through(s, 0)?));
            path_2.push((s, index_through(s, 1)?));
        }
        let svg = chart::line_chart(
            self.title(),
            "sigma_3",
            "mu_i + mu_3 + sqrt(sigma_i^2 + sigma_3^2)",
            &[
                ("paths 1 + 3", path_1.clone()),
                ("paths 2 + 3", path_2.clone()),
            ],
        )?;
        let csv = csv::to_string(
            &["sigma_3", "paths_1_3", "paths_2_3", "better"],
            path_1.iter().zip(&path_2).map(|(&(s, one), &(_, two))| {
                vec![
                    format!("{s:.4}"),
                    format!("{one:.6}"),
                    format!("{two:.6}"),
                    if one < two { "1+3" } else { "2+3" }.to_owned(),
                ]
            }),
        );
        let crossover = bisect(
            |s| Ok(index_through(s, 0)? - index_through(s, 1)?),
            0.0,
            SIGMA_3_MAX,
            1e-9,
        )?;
        // Propagating c-bar + sigma node by node keeps path 2 at node 1 (it is better there);
        // past the crossover that choice is wrong. ARSP with the alpha of eq. 3.11 is asked
        // the same question at sigma_3 = 0.04.
        let problem = fig_3_3(0.04)?;
        let (_, arsp) = arsp_for_beta(problem.graph(), 0, 2, BETA)?
            .ok_or_else(|| anyhow!("Fig. 3-3 graph: no path"))?;
        let arsp_first = if arsp.path.arcs()[0] == 0 { 1 } else { 2 };
        let rows = vec![
            ReportRow::new(
                "Fig. 3-4 sigma_3 above which paths 1 + 3 beat paths 2 + 3",
                format!("{FIG_3_3_CROSSOVER_SIGMA}"),
                format!("{crossover:.4}"),
                "the thesis gives only the crossover; our means and sigmas are chosen to put it \
                 there, and the crossing is computed from the curves",
            )
            // Equal by construction.
            .with_verdict(Verdict::NoComparison),
            ReportRow::new(
                "Fig. 3-4 at sigma_3 = 0.04: node-by-node propagation against ARSP (eq. 3.11 alpha)",
                "propagation keeps path 2, which is wrong past the crossover",
                format!(
                    "propagation keeps path 2 (index {:.4}); best is path 1 ({:.4}); ARSP picks path {arsp_first}",
                    index_through(0.04, 1)?,
                    index_through(0.04, 0)?
                ),
                "propagation's choice of path 2 at node 1 is ours by construction (the graph's \
                 means and sigmas); what is measured is that path 1 is better end to end at \
                 sigma_3 = 0.04, so keeping path 2 is wrong, and that ARSP picks path 1",
            )
            // Measured: path 1 is better end to end there, and ARSP with eq. 3.11's alpha
            // finds it where the propagation does not.
            .differs_if(index_through(0.04, 0)? >= index_through(0.04, 1)? || arsp_first != 1),
        ];
        Ok(FigureOutput { svg, csv, rows })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bisection_finds_a_known_root() {
        let root = bisect(|x| Ok(x * x - 2.0), 0.0, 2.0, 1e-12).unwrap();
        assert!((root - 2f64.sqrt()).abs() < 1e-11);
        assert!(bisect(|x| Ok(x + 1.0), 0.0, 1.0, 1e-6).is_err());
    }

    #[test]
    fn the_curves_cross_at_the_generator_crossover() {
        assert!(index_through(0.01, 1).unwrap() < index_through(0.01, 0).unwrap());
        assert!(index_through(0.04, 0).unwrap() < index_through(0.04, 1).unwrap());
    }
}
