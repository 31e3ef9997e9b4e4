//! Figs. 4-2 and 4-3: the Bayesian update of eq. 4.1 under repeated detections from
//! P = 0.5, and the uncertainty of eq. 4.3 against the entropy of eq. 4.4.

use anyhow::Result;
use uavplan_search_track::{UncertaintyMeasure, bayes_update};

use crate::chart::{LineChart, Series, SeriesLabelPosition};
use crate::{Context, Figure, FigureOutput, ReportRow, csv};

/// Fig. 4-2.
pub(crate) struct Fig4_2;

/// Fig. 4-3.
pub(crate) struct Fig4_3;

/// The sensor accuracy of the thesis's simulations.
const ZETA: f64 = 0.75;

impl Figure for Fig4_2 {
    fn id(&self) -> &'static str {
        "fig4-2"
    }

    fn title(&self) -> &'static str {
        "Fig. 4-2: Bayesian update (eq. 4.1), b = 1 every step, P(0) = 0.5"
    }

    fn run(&self, _ctx: &Context) -> Result<FigureOutput> {
        let zetas = [0.6, ZETA, 0.9];
        let curves: Vec<Vec<f64>> = zetas
            .iter()
            .map(|&zeta| {
                let mut p = 0.5;
                let mut curve = vec![p];
                for _ in 0..10 {
                    p = bayes_update(p, zeta, true);
                    curve.push(p);
                }
                curve
            })
            .collect();
        let series: Vec<(String, Vec<(f64, f64)>)> = zetas
            .iter()
            .zip(&curves)
            .map(|(zeta, curve)| {
                (
                    format!("zeta = {zeta}"),
                    curve
                        .iter()
                        .enumerate()
                        .map(|(k, &p)| (k as f64, p))
                        .collect(),
                )
            })
            .collect();
        // P is a probability: the axis stops at 1, and the legend sits under the rising curves.
        let svg = series
            .iter()
            .fold(
                LineChart::new(self.title(), "step k", "P(x, y, k)")
                    .y_max(1.0)
                    .legend(SeriesLabelPosition::LowerRight),
                |chart, (name, points)| chart.series(Series::new(name, points.clone())),
            )
            .to_svg()?;
        let csv = csv::to_string(
            &["k", "p_zeta_0.6", "p_zeta_0.75", "p_zeta_0.9"],
            (0..curves[0].len()).map(|k| {
                let mut row = vec![k.to_string()];
                row.extend(curves.iter().map(|c| format!("{:.6}", c[k])));
                row
            }),
        );
        let main = &curves[1];
        let gains: Vec<f64> = main.windows(2).map(|w| w[1] - w[0]).collect();
        let shrinking = gains.windows(2).all(|w| w[1] < w[0]);
        let rising = gains.iter().all(|&gain| gain > 0.0);
        let rows = vec![
            ReportRow::new(
                "Fig. 4-2 P after 1, 2, 3 detections (zeta = 0.75)",
                "rising, each step less (curve only)",
                format!("{:.3}, {:.3}, {:.3}", main[1], main[2], main[3]),
                "",
            )
            .differs_if(!(rising && shrinking)),
            ReportRow::new(
                "Fig. 4-2 the gain of each detection shrinks",
                "yes",
                if shrinking { "yes" } else { "no" },
                "",
            )
            .differs_if(!shrinking),
        ];
        Ok(FigureOutput { svg, csv, rows })
    }
}

impl Figure for Fig4_3 {
    fn id(&self) -> &'static str {
        "fig4-3"
    }

    fn title(&self) -> &'static str {
        "Fig. 4-3: uncertainty U against P, eq. 4.3 and the entropy of eq. 4.4"
    }

    fn run(&self, _ctx: &Context) -> Result<FigureOutput> {
        let ps: Vec<f64> = (0..=100).map(|k| f64::from(k) / 100.0).collect();
        let curve = |measure: UncertaintyMeasure| -> Vec<(f64, f64)> {
            ps.iter().map(|&p| (p, measure.of(p))).collect()
        };
        // Both measures lie in [0, 1]; the legend sits under the humps.
        let svg = LineChart::new(self.title(), "P(x, y, k)", "U(x, y, k)")
            .y_min(0.0)
            .y_max(1.0)
            .legend(SeriesLabelPosition::LowerMiddle)
            .series(Series::new(
                "eq. 4.3: -4 (P^2 - P)",
                curve(UncertaintyMeasure::Quadratic),
            ))
            .series(Series::new(
                "eq. 4.4: Shannon entropy",
                curve(UncertaintyMeasure::Shannon),
            ))
            .to_svg()?;
        let csv = csv::to_string(
            &["p", "quadratic", "shannon"],
            ps.iter().map(|&p| {
                [
                    format!("{p:.2}"),
                    format!("{:.6}", UncertaintyMeasure::Quadratic.of(p)),
                    format!("{:.6}", UncertaintyMeasure::Shannon.of(p)),
                ]
            }),
        );
        // Where the two measures meet (within rounding), and whether eq. 4.3 is strictly
        // below eq. 4.4 everywhere else.
        let gap = |p: f64| UncertaintyMeasure::Shannon.of(p) - UncertaintyMeasure::Quadratic.of(p);
        let equal_at: Vec<String> = ps
            .iter()
            .filter(|&&p| gap(p).abs() < 1e-12)
            .map(|p| format!("{p}"))
            .collect();
        let below_elsewhere = ps.iter().all(|&p| gap(p).abs() < 1e-12 || gap(p) > 0.0);
        let largest_gap = ps
            .iter()
            .map(|&p| (gap(p), p))
            .fold((0.0, 0.0), |a, b| if b.0 > a.0 { b } else { a });
        let u = |p: f64| UncertaintyMeasure::Quadratic.of(p);
        let rows = vec![
            ReportRow::new(
                "Fig. 4-3 U at P = 0.5 and at P = 0, 1",
                "1 and 0",
                format!("{} and {}, {}", u(0.5), u(0.0), u(1.0)),
                "",
            )
            .differs_if(!((u(0.5) - 1.0).abs() < 1e-12 && u(0.0) == 0.0 && u(1.0) == 0.0)),
            ReportRow::new(
                "Fig. 4-3 eq. 4.3 is flatter at both ends than eq. 4.4",
                "yes",
                if below_elsewhere {
                    format!(
                        "yes: below it except at P = {}, where they are equal (on a grid of step 0.01; most apart at P = {:.2}, by {:.3})",
                        equal_at.join(", "),
                        largest_gap.1,
                        largest_gap.0
                    )
                } else {
                    "no".to_owned()
                },
                "",
            )
            .differs_if(!below_elsewhere),
        ];
        Ok(FigureOutput { svg, csv, rows })
    }
}
