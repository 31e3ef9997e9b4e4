//! Fig. 3-2 (sec. 3.3): the Berry-Esseen bound `c L_n / (1 + |z|)^3` (eq. 3.5, c = 0.4,
//! z = 1) against the simulated central-limit error of sums of zero-mean uniform variables,
//! (a) identical and (b) with variances drawn on `[0, 20^2 / 3]`.

use anyhow::{Result, anyhow};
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

/// The largest `bound - error` over the points where `error` has a value, and the `n` where it
/// is reached (the first such `n` on a tie); None when no point has an error.
fn largest_gap(
    points: &[CltErrorPoint],
    error: impl Fn(&CltErrorPoint) -> Option<f64>,
) -> Option<Gap> {
    points
        .iter()
        .filter_map(|p| {
            error(p).map(|e| Gap {
                value: p.bound - e,
                n: p.n,
            })
        })
        .fold(None, |best: Option<Gap>, gap| match best {
            Some(best) if best.value >= gap.value => Some(best),
            _ => Some(gap),
        })
}

/// A gap between the bound and an error curve, and where it is largest.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Gap {
    value: f64,
    n: usize,
}

impl Gap {
    /// "2.95% at n = 2".
    fn describe(self) -> String {
        format!("{:.2}% at n = {}", 100.0 * self.value, self.n)
    }
}

/// Whether the simulated error stays under the bound everywhere, up to `slack` (the Monte Carlo
/// noise allowed).
fn bound_holds(points: &[CltErrorPoint], slack: f64) -> bool {
    points.iter().all(|p| p.simulated <= p.bound + slack)
}

/// `20000` as "20,000".
fn thousands(count: usize) -> String {
    let digits = count.to_string();
    let mut text = String::new();
    for (index, digit) in digits.chars().enumerate() {
        if index > 0 && (digits.len() - index).is_multiple_of(3) {
            text.push(',');
        }
        text.push(digit);
    }
    text
}

/// The thesis's claim: the bound exceeds the simulated error by less than this.
const THESIS_GAP: f64 = 0.03;

/// Why a panel's largest gap exceeds [`THESIS_GAP`], or None when it does not. `exact` is the
/// gap against the exact error where the panel has one; `simulated` the gap against the
/// simulation, whose error has standard error `standard_error`.
fn gap_excess_note(
    panel: &str,
    exact: Option<Gap>,
    simulated: Gap,
    standard_error: f64,
) -> Option<String> {
    match exact {
        Some(exact) if exact.value > THESIS_GAP => Some(format!(
            "{panel} the bound exceeds the exact error by {}, more than 3%",
            exact.describe()
        )),
        Some(exact) if simulated.value > THESIS_GAP => Some(format!(
            "{panel} against the exact error the largest gap is {}, under 3%: the {} against \
             the simulated error is Monte Carlo noise",
            exact.describe(),
            simulated.describe()
        )),
        Some(_) => None,
        None if simulated.value > THESIS_GAP => {
            let excess = simulated.value - THESIS_GAP;
            Some(format!(
                "{panel} has no exact error: its {} exceeds 3% by {:.2} points, {} one standard \
                 error",
                simulated.describe(),
                100.0 * excess,
                if excess <= standard_error {
                    "within"
                } else {
                    "more than"
                }
            ))
        }
        None => None,
    }
}

/// Whether a panel's largest gap is above [`THESIS_GAP`]: the exact one where the panel has
/// it, else the simulated one by more than its `standard_error`.
fn gap_above_thesis(exact: Option<Gap>, simulated: Gap, standard_error: f64) -> bool {
    match exact {
        Some(exact) => exact.value > THESIS_GAP,
        None => simulated.value > THESIS_GAP + standard_error,
    }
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

        let exact_a = |p: &CltErrorPoint| exact_clt_error_identical(p.n, THESIS_Z);
        let curve = |points: &[CltErrorPoint], f: fn(&CltErrorPoint) -> f64| {
            points
                .iter()
                .map(|p| (p.n as f64, f(p)))
                .collect::<Vec<_>>()
        };
        let exact_curve = identical
            .iter()
            .filter_map(|p| Some((p.n as f64, exact_a(p)?)))
            .collect::<Vec<_>>();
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
                ("(a) identical: exact (Irwin-Hall)", exact_curve),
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
                        exact_a(p).map_or(String::new(), |e| format!("{e:.6}"))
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
        let standard_error = (0.84_f64 * 0.16 / samples as f64).sqrt();
        let slack = 4.0 * standard_error;
        let holds_a = bound_holds(&identical, slack);
        let holds_b = bound_holds(&random, slack);
        let exact_gap_a = largest_gap(&identical, exact_a);
        let simulated_gap_a = largest_gap(&identical, |p| Some(p.simulated))
            .ok_or_else(|| anyhow!("Fig. 3-2(a): no points"))?;
        let simulated_gap_b = largest_gap(&random, |p| Some(p.simulated))
            .ok_or_else(|| anyhow!("Fig. 3-2(b): no points"))?;
        let exact_n_max = identical
            .iter()
            .filter(|p| exact_a(p).is_some())
            .map(|p| p.n)
            .max()
            .unwrap_or(0);
        let ours_a = match exact_gap_a {
            Some(exact) => format!(
                "(a) {} against the exact error (n <= {exact_n_max}), {} against the simulated",
                exact.describe(),
                simulated_gap_a.describe()
            ),
            None => format!("(a) {} against the simulated", simulated_gap_a.describe()),
        };
        let notes = [
            gap_excess_note("(a)", exact_gap_a, simulated_gap_a, standard_error),
            gap_excess_note("(b)", None, simulated_gap_b, standard_error),
        ]
        .into_iter()
        .flatten()
        .collect::<Vec<_>>();
        let mut why = Vec::new();
        if ctx.quick {
            why.push(format!("quick run: {} samples per n", thousands(samples)));
        }
        if !notes.is_empty() {
            why.push(format!(
                "the simulated error's standard error is {:.2} points; {}",
                100.0 * standard_error,
                notes.join("; ")
            ));
        }
        let rows = vec![
            ReportRow::new(
                format!(
                    "Fig. 3-2 largest bound - error gap, n = 1..{MAX_TERMS}: (a) identical, (b) random variances"
                ),
                "below 3% (a tight bound) in both panels",
                format!(
                    "{ours_a}; (b) {} against the simulated (no exact form); bound {} (a), {} (b)",
                    simulated_gap_b.describe(),
                    if holds_a { "holds" } else { "VIOLATED" },
                    if holds_b { "holds" } else { "VIOLATED" }
                ),
                why.join("; "),
            )
            .differs_if(
                !(holds_a && holds_b)
                    || gap_above_thesis(exact_gap_a, simulated_gap_a, standard_error)
                    || gap_above_thesis(None, simulated_gap_b, standard_error),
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
    fn the_gap_is_the_largest_excess_of_the_bound_and_says_where() {
        let points = [
            point(1, 0.05, 0.01),
            point(2, 0.03, 0.02),
            point(3, 0.05, 0.01),
        ];
        let gap = largest_gap(&points, |p| Some(p.simulated)).unwrap();
        assert!((gap.value - 0.04).abs() < 1e-15);
        assert_eq!(gap.n, 1, "a tie keeps the first n");
        let only_late = largest_gap(&points, |p| (p.n > 1).then_some(p.simulated)).unwrap();
        assert_eq!(only_late.n, 3);
        assert_eq!(largest_gap(&points, |_| None), None);
    }

    #[test]
    fn counts_get_thousands_separators() {
        assert_eq!(thousands(7), "7");
        assert_eq!(thousands(20_000), "20,000");
        assert_eq!(thousands(400_000), "400,000");
        assert_eq!(thousands(1_234_567), "1,234,567");
    }

    #[test]
    fn the_bound_holds_up_to_the_slack() {
        assert!(bound_holds(&[point(1, 0.05, 0.01)], 0.0));
        assert!(!bound_holds(&[point(1, 0.01, 0.02)], 0.005));
        assert!(bound_holds(&[point(1, 0.01, 0.012)], 0.005));
    }

    #[test]
    fn an_excess_is_blamed_on_noise_only_when_the_exact_gap_is_under_3_percent() {
        let gap = |value, n| Gap { value, n };
        let note = gap_excess_note("(a)", Some(gap(0.029, 2)), gap(0.033, 3), 0.0026).unwrap();
        assert!(note.contains("2.90% at n = 2") && note.contains("Monte Carlo noise"));
        let note = gap_excess_note("(a)", Some(gap(0.031, 2)), gap(0.033, 3), 0.0026).unwrap();
        assert!(note.contains("more than 3%") && !note.contains("noise"));
        assert_eq!(
            gap_excess_note("(a)", Some(gap(0.02, 2)), gap(0.025, 3), 0.0026),
            None
        );
        let note = gap_excess_note("(b)", None, gap(0.0305, 4), 0.0026).unwrap();
        assert!(note.contains("0.05 points, within one standard error"));
        let note = gap_excess_note("(b)", None, gap(0.04, 4), 0.0026).unwrap();
        assert!(note.contains("more than one standard error"));
    }
}
