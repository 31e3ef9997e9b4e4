//! The charts of the reproduced figures, drawn as SVG strings with plotters: grouped bars (one
//! group per x label, one bar per series) and lines, each with a legend.
//!
//! plotters is built without its `ttf` feature, so it needs no system fonts: its "naive" font
//! only estimates text extents for the layout, and the SVG backend writes every label as a
//! `<text>` element that the viewer's own fonts render. Keep it that way: enabling `ttf`
//! anywhere in the workspace would make plotters look for fontconfig and system fonts.

use anyhow::{Result, anyhow, bail, ensure};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// The size of every chart, in pixels.
const SIZE: (u32, u32) = (900, 540);

/// The Okabe-Ito palette, readable by colour-blind readers; series cycle through it.
const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(230, 159, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(86, 180, 233),
    RGBColor(213, 94, 0),
    RGBColor(240, 228, 66),
    RGBColor(0, 0, 0),
];

const FONT: &str = "sans-serif";

fn series_color(index: usize) -> RGBColor {
    PALETTE[index % PALETTE.len()]
}

/// plotters' errors borrow nothing we can keep; keep their message.
fn drawing_error(error: impl std::fmt::Display) -> anyhow::Error {
    anyhow!("drawing the chart: {error}")
}

/// Draws on a fresh SVG canvas and returns the document.
fn svg_document(
    draw: impl FnOnce(&DrawingArea<SVGBackend<'_>, Shift>) -> Result<()>,
) -> Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(drawing_error)?;
        draw(&root)?;
        root.present().map_err(drawing_error)?;
    }
    Ok(svg)
}

/// A bar chart with one group of bars per x label and, in each group, one bar per series, in
/// series order; `series[i].1[j]` is the height of series `i` at `x_labels[j]`.
///
/// Fails when there is no label or no series, when a series does not have one value per label,
/// or when a value is not finite.
///
/// ```
/// let svg = xtask_figures::chart::grouped_bar_chart(
///     "Planning time per replan",
///     &["lost vehicle", "pop-up target"],
///     &[("from scratch", vec![1.6, 1.5]), ("incremental", vec![0.15, 0.2])],
///     "time [s]",
/// )
/// .unwrap();
/// assert!(svg.starts_with("<svg") && svg.contains("incremental"));
/// ```
pub fn grouped_bar_chart<Label, Name>(
    title: &str,
    x_labels: &[Label],
    series: &[(Name, Vec<f64>)],
    y_label: &str,
) -> Result<String>
where
    Label: AsRef<str>,
    Name: AsRef<str>,
{
    ensure!(!x_labels.is_empty(), "bar chart `{title}`: no x labels");
    ensure!(!series.is_empty(), "bar chart `{title}`: no series");
    for (name, values) in series {
        let name = name.as_ref();
        ensure!(
            values.len() == x_labels.len(),
            "bar chart `{title}`: series `{name}` has {} values for {} x labels",
            values.len(),
            x_labels.len()
        );
        if let Some(index) = values.iter().position(|value| !value.is_finite()) {
            bail!(
                "bar chart `{title}`: series `{name}` value {index} is {}",
                values[index]
            );
        }
    }
    let all_values = series.iter().flat_map(|(_, values)| values.iter().copied());
    let (low, high) = all_values.fold((0.0_f64, 0.0_f64), |(low, high), value| {
        (low.min(value), high.max(value))
    });
    // Bars start at zero; leave headroom above the tallest for the legend.
    let (low, high) = if high - low > 0.0 {
        let span = high - low;
        let bottom = if low < 0.0 { low - 0.05 * span } else { 0.0 };
        (bottom, high + span * legend_headroom(series.len()))
    } else {
        (0.0, 1.0)
    };
    let groups = x_labels.len();

    svg_document(|root| {
        let mut chart = ChartBuilder::on(root)
            .caption(title, (FONT, 22))
            .margin(16)
            .x_label_area_size(44)
            .y_label_area_size(72)
            .build_cartesian_2d(0.0..groups as f64, low..high)
            .map_err(drawing_error)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .max_light_lines(0)
            .x_labels(0)
            .y_label_formatter(&tick_label)
            .y_desc(y_label)
            .label_style((FONT, 14))
            .draw()
            .map_err(drawing_error)?;

        // Each group fills 80% of its unit slot; its bars share that width equally.
        let bar_width = 0.8 / series.len() as f64;
        for (series_index, (name, values)) in series.iter().enumerate() {
            let color = series_color(series_index);
            let bars = values.iter().enumerate().map(|(group, &value)| {
                let left = group as f64 + 0.1 + series_index as f64 * bar_width;
                Rectangle::new([(left, 0.0), (left + bar_width, value)], color.filled())
            });
            chart
                .draw_series(bars)
                .map_err(drawing_error)?
                .label(name.as_ref())
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 6), (x + 14, y + 6)], color.filled())
                });
        }

        // The group labels, centred under their groups, in pixel coordinates of the canvas.
        let label_style =
            TextStyle::from((FONT, 14).into_font()).pos(Pos::new(HPos::Center, VPos::Top));
        for (group, label) in x_labels.iter().enumerate() {
            let (x, y) = chart.backend_coord(&(group as f64 + 0.5, low));
            root.draw(&Text::new(label.as_ref(), (x, y + 8), label_style.clone()))
                .map_err(drawing_error)?;
        }

        draw_legend(&mut chart)
    })
}

/// A chart of one polyline per series, each point marked; `series[i].1` holds the (x, y) points
/// of series `i` in drawing order.
///
/// Fails when there is no series, when every series is empty, or when a coordinate is not
/// finite.
///
/// ```
/// let svg = xtask_figures::chart::line_chart(
///     "Planning time against graph size",
///     "nodes",
///     "time [ms]",
///     &[("Dijkstra", vec![(50.0, 0.1), (100.0, 0.4)]), ("ARSP", vec![(50.0, 0.2), (100.0, 0.8)])],
/// )
/// .unwrap();
/// assert!(svg.starts_with("<svg") && svg.contains("ARSP"));
/// ```
pub fn line_chart<Name>(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[(Name, Vec<(f64, f64)>)],
) -> Result<String>
where
    Name: AsRef<str>,
{
    ensure!(!series.is_empty(), "line chart `{title}`: no series");
    for (name, points) in series {
        if let Some(index) = points
            .iter()
            .position(|(x, y)| !x.is_finite() || !y.is_finite())
        {
            bail!(
                "line chart `{title}`: series `{}` point {index} is {:?}",
                name.as_ref(),
                points[index]
            );
        }
    }
    let points = || series.iter().flat_map(|(_, points)| points.iter().copied());
    ensure!(points().next().is_some(), "line chart `{title}`: no points");
    let x_range = padded_range(points().map(|(x, _)| x), 0.03, 0.03);
    let y_range = padded_range(
        points().map(|(_, y)| y),
        0.05,
        legend_headroom(series.len()),
    );

    svg_document(|root| {
        let mut chart = ChartBuilder::on(root)
            .caption(title, (FONT, 22))
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(72)
            .build_cartesian_2d(x_range, y_range)
            .map_err(drawing_error)?;
        chart
            .configure_mesh()
            .max_light_lines(0)
            .x_label_formatter(&tick_label)
            .y_label_formatter(&tick_label)
            .x_desc(x_label)
            .y_desc(y_label)
            .label_style((FONT, 14))
            .draw()
            .map_err(drawing_error)?;

        for (series_index, (name, points)) in series.iter().enumerate() {
            let color = series_color(series_index);
            chart
                .draw_series(LineSeries::new(
                    points.iter().copied(),
                    color.stroke_width(2),
                ))
                .map_err(drawing_error)?
                .label(name.as_ref())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
            chart
                .draw_series(
                    points
                        .iter()
                        .map(|&point| Circle::new(point, 3, color.filled())),
                )
                .map_err(drawing_error)?;
        }

        draw_legend(&mut chart)
    })
}

fn draw_legend<'a, X, Y>(
    chart: &mut ChartContext<'a, SVGBackend<'a>, Cartesian2d<X, Y>>,
) -> Result<()>
where
    X: Ranged,
    Y: Ranged,
{
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font((FONT, 14))
        .draw()
        .map_err(drawing_error)
}

/// The span of `values` widened below and above by these fractions of it (or by 1 when all
/// values are equal).
fn padded_range(values: impl Iterator<Item = f64>, below: f64, above: f64) -> std::ops::Range<f64> {
    let (low, high) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(low, high), value| {
        (low.min(value), high.max(value))
    });
    if high > low {
        let span = high - low;
        (low - span * below)..(high + span * above)
    } else {
        (low - 1.0)..(high + 1.0)
    }
}

/// How much of the data's span to add above it so that the legend, drawn in the upper right
/// corner, sits above the data rather than over it.
fn legend_headroom(series: usize) -> f64 {
    // Pixels: the legend's height, and roughly the plot's (the canvas less caption and axes).
    let legend = 20.0 + 20.0 * series as f64;
    let plot = f64::from(SIZE.1) - 150.0;
    legend / (plot - legend).max(legend) + 0.05
}

/// A tick label: at most six decimals, without trailing zeros (`60`, `0.25`, not `60.0`).
fn tick_label(value: &f64) -> String {
    let text = format!("{value:.6}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    match text {
        "-0" | "" => "0".to_owned(),
        text => text.to_owned(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The content of every `<text>` element, trimmed.
    fn texts(svg: &str) -> Vec<&str> {
        svg.split("<text")
            .skip(1)
            .filter_map(|element| {
                let content = &element[element.find('>')? + 1..];
                Some(content[..content.find("</text>")?].trim())
            })
            .collect()
    }

    /// A rough well-formedness check: one `<svg>` root, every `<text>` closed.
    fn assert_svg(svg: &str) {
        assert!(svg.starts_with("<svg"), "{}", &svg[..svg.len().min(200)]);
        assert!(svg.trim_end().ends_with("</svg>"));
        assert_eq!(svg.matches("<svg").count(), 1);
        assert_eq!(svg.matches("<text").count(), svg.matches("</text>").count());
    }

    #[test]
    fn a_grouped_bar_chart_shows_every_label_and_series() {
        let svg = grouped_bar_chart(
            "Cost-map time per replan",
            &["start", "vehicle 2 lost", "targets 14, 15 found"],
            &[
                ("from scratch", vec![1.6, 1.5, 1.7]),
                ("incremental", vec![1.6, 0.1, 0.2]),
            ],
            "time [s]",
        )
        .unwrap();
        assert_svg(&svg);
        for text in [
            "Cost-map time per replan",
            "start",
            "vehicle 2 lost",
            "targets 14, 15 found",
            "from scratch",
            "incremental",
            "time [s]",
        ] {
            assert!(texts(&svg).contains(&text), "missing {text}");
        }
        // 2 series x 3 groups bars, in their colours, plus the legend swatches.
        assert!(svg.matches("<rect").count() >= 6 + 2);
        assert!(svg.contains("#0072B2") && svg.contains("#E69F00"));
    }

    #[test]
    fn a_line_chart_shows_every_series_and_axis_label() {
        let svg = line_chart(
            "Planning time against graph size",
            "nodes",
            "time [ms]",
            &[
                (
                    "Dijkstra".to_owned(),
                    vec![(50.0, 0.1), (100.0, 0.4), (200.0, 1.6)],
                ),
                (
                    "ARSP".to_owned(),
                    vec![(50.0, 0.2), (100.0, 0.9), (200.0, 3.4)],
                ),
            ],
        )
        .unwrap();
        assert_svg(&svg);
        for text in [
            "Planning time against graph size",
            "nodes",
            "time [ms]",
            "Dijkstra",
            "ARSP",
        ] {
            assert!(texts(&svg).contains(&text), "missing {text}");
        }
        assert!(svg.matches("<polyline").count() >= 2);
    }

    #[test]
    fn text_is_escaped_for_xml() {
        let svg = line_chart(
            "a < b & c",
            "x",
            "y",
            &[("s<1>", vec![(0.0, 0.0), (1.0, 1.0)])],
        )
        .unwrap();
        assert!(texts(&svg).contains(&"a &lt; b &amp; c"));
        assert!(!svg.contains("s<1>"));
    }

    #[test]
    fn degenerate_data_still_draws() {
        assert_svg(&line_chart("one point", "x", "y", &[("only", vec![(3.0, 3.0)])]).unwrap());
        assert_svg(&grouped_bar_chart("zeros", &["a"], &[("z", vec![0.0])], "y").unwrap());
        assert_svg(
            &grouped_bar_chart("negative", &["a", "b"], &[("d", vec![-2.0, 1.0])], "%").unwrap(),
        );
    }

    #[test]
    fn bad_input_is_an_error_that_names_the_series() {
        let error = grouped_bar_chart("t", &["a", "b"], &[("short", vec![1.0])], "y").unwrap_err();
        assert!(
            error
                .to_string()
                .contains("series `short` has 1 values for 2 x labels")
        );
        let error = grouped_bar_chart("t", &["a"], &[("nan", vec![f64::NAN])], "y").unwrap_err();
        assert!(error.to_string().contains("series `nan` value 0"));
        let error = line_chart("t", "x", "y", &[("inf", vec![(0.0, f64::INFINITY)])]).unwrap_err();
        assert!(error.to_string().contains("series `inf` point 0"));
        assert!(line_chart("t", "x", "y", &[("empty", Vec::new())]).is_err());
        assert!(grouped_bar_chart::<&str, &str>("t", &[], &[], "y").is_err());
    }

    #[test]
    fn tick_labels_drop_trailing_zeros() {
        assert_eq!(tick_label(&60.0), "60");
        assert_eq!(tick_label(&0.25), "0.25");
        assert_eq!(tick_label(&(0.1 + 0.2)), "0.3");
        assert_eq!(tick_label(&-0.0), "0");
        assert_eq!(tick_label(&-1.5), "-1.5");
    }

    #[test]
    fn charts_are_deterministic() {
        let draw = || grouped_bar_chart("t", &["a", "b"], &[("s", vec![1.0, 2.0])], "y").unwrap();
        assert_eq!(draw(), draw());
    }
}
