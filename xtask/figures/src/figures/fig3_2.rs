//! Fig. 3-2 (sec. 3.3): the Berry-Esseen bound `c L_n / (1 + |z|)^3` (eq. 3.5, c = 0.4,
//! z = 1) against the simulated central-limit error of sums of zero-mean uniform variables,
//! (a) identical and (b) with variances drawn on `[0, 20^2 / 3]`.

use anyhow::Result;
use uavplan_robust_path::berry_esseen::{
    CltErrorPoint, FIG_3_2_MAX_VARIANCE, THESIS_C, THESIS_Z, clt_error_curve,
    exact_clt_error_identical, random_variances,
};

use crate::{Context, Figure, FigureOutput, ReportRow, chart, csv};

/// Fig. 3-2.
pub(crate) struct Fig3_2;

/// The largest number of variables summed (the thesis's axis ends near here).
const MAX_TERMS: usize = 30;
const SEED: u64 = 32;

/// The largest `bound - simulated` over the curve and whether the bound held everywhere
/// (up to `slack`, the Monte Carlo noise allowed).
fn bound_gap(points: &[CltErrorPoint], slack: f64) -> (f64, bool) {
    let gap = points
        .iter()
        .map(|p| p.bound - p.simulated)
        .fold(f64::NEG_INFINITY, f64::max);
    let holds = points.iter().all(|p| p.simulated <= p.bound + slack);
    (gap, holds)
}

impl Figure for Fig3_2 {
    fn id(&self) -> &'static str {
        "fig3-2"
    }

    fn title(&self) -> &'static str {
        "Fig. 3-2: Berry-Esseen bound against the simulated CLT error (uniform sums, z = 1)"
    }

    fn run(&self, ctx: &Context) -> Result<FigureOutput> {
        let samples = if ctx.quick { 20_000 } else { 400_000 };
        // Fig. 3-2(a): identical variables (variance 1/3, uniform on [-1, 1]).
        let identical = clt_error_curve(
            &vec![1.0 / 3.0; MAX_TERMS],
            THESIS_Z,
            THESIS_C,
            samples,
            SEED,
        )?;
        // Fig. 3-2(b): variances uniform on [0, 20^2 / 3].
        let variances = random_variances(MAX_TERMS, FIG_3_2_MAX_VARIANCE, SEED);
        let random = clt_error_curve(&variances, THESIS_Z, THESIS_C, samples, SEED + 1)?;

        let curve = |points: &[CltErrorPoint], f: fn(&CltErrorPoint) -> f64| {
            points
                .iter()
                .map(|p| (p.n as f64, f(p)))
                .collect::<Vec<_>>()
        };
        let svg = chart::line_chart(
            self.title(),
            "number of variables n",
            "|P(Z_n <= 1) - Phi(1)|",
            &[
                ("(a) identical: bound", curve(&identical, |p| p.bound)),
                (
                    "(a) identical: simulated",
                    curve(&identical, |p| p.simulated),
                ),
                ("(b) random variances: bound", curve(&random, |p| p.bound)),
                (
                    "(b) random variances: simulated",
                    curve(&random, |p| p.simulated),
                ),
            ],
        )?;
        let csv = csv::to_string(
            &[
                "panel",
                "n",
                "lyapunov_ratio",
                "bound",
                "simulated",
                "exact_irwin_hall",
            ],
            identical
                .iter()
                .map(|p| ("a", p))
                .chain(random.iter().map(|p| ("b", p)))
                .map(|(panel, p)| {
                    let exact = if panel == "a" {
                        exact_clt_error_identical(p.n, THESIS_Z)
                            .map_or(String::new(), |e| format!("{e:.6}"))
                    } else {
                        String::new()
                    };
                    vec![
                        panel.to_owned(),
                        p.n.to_string(),
                        format!("{:.6}", p.lyapunov_ratio),
                        format!("{:.6}", p.bound),
                        format!("{:.6}", p.simulated),
                        exact,
                    ]
                }),
        );
        // Binomial standard error of a probability near 0.84 from `samples` draws; allow 4.
        let slack = 4.0 * (0.84_f64 * 0.16 / samples as f64).sqrt();
        let (gap_a, holds_a) = bound_gap(&identical, slack);
        let (gap_b, holds_b) = bound_gap(&random, slack);
        let quick = if ctx.quick {
            "quick run: 20,000 samples per n; "
        } else {
            ""
        };
        let rows = vec![
            ReportRow::new(
                format!(
                    "Fig. 3-2 largest bound - simulated error, n = 1..{MAX_TERMS}: (a) identical, (b) random variances"
                ),
                "below 3% (a tight bound) in both panels",
                format!(
                    "(a) {:.1}%, (b) {:.1}%; bound {} (a), {} (b)",
                    100.0 * gap_a,
                    100.0 * gap_b,
                    if holds_a { "holds" } else { "VIOLATED" },
                    if holds_b { "holds" } else { "VIOLATED" }
                ),
                if gap_a.max(gap_b) < 0.0305 {
                    quick.trim_end_matches("; ").to_owned()
                } else {
                    format!(
                        "{quick}the gap is largest at n = 1, where L_n is largest, and our \
                         curves start there"
                    )
                },
            ),
            ReportRow::new(
                "Fig. 3-2 bound and simulated error at n = 12 (identical)",
                "n = 12 is where a uniform sum may be taken as normal",
                format!(
                    "bound {:.2}%, simulated {:.2}% (exact {:.2}%)",
                    100.0 * identical[11].bound,
                    100.0 * identical[11].simulated,
                    100.0 * exact_clt_error_identical(12, THESIS_Z).unwrap_or(f64::NAN)
                ),
                "",
            ),
        ];
        Ok(FigureOutput { svg, csv, rows })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(n: usize, bound: f64, simulated: f64) -> CltErrorPoint {
        CltErrorPoint {
            n,
            lyapunov_ratio: 0.0,
            bound,
            simulated,
        }
    }

    #[test]
    fn the_gap_is_the_largest_excess_of_the_bound() {
        let points = [point(1, 0.05, 0.01), point(2, 0.03, 0.02)];
        let (gap, holds) = bound_gap(&points, 0.0);
        assert!((gap - 0.04).abs() < 1e-15);
        assert!(holds);
        let (_, holds) = bound_gap(&[point(1, 0.01, 0.02)], 0.005);
        assert!(!holds);
        let (_, holds) = bound_gap(&[point(1, 0.01, 0.012)], 0.005);
        assert!(holds);
    }
}
