//! The charts of the reproduced figures, drawn as SVG strings with plotters: grouped bars (one
//! group per x label, one bar per series) and lines, each with a legend. [`line_chart`] draws
//! plain polylines; [`LineChart`] adds options, each off by default so that `line_chart`'s
//! output never changes: per-series style ([`Style`]: dashed, points only), colour and width,
//! shaded [`Band`]s (a range over seeds), y limits at a physical floor or maximum, whole-number
//! or labelled x ticks ([`XTicks`]), logarithmic axes ticked with real values, dashed reference
//! lines, a y span shared with charts beside it, and the legend's place. Likewise
//! [`grouped_bar_chart`] is [`BarChart`] without its options: per-series colour, pale bars
//! ([`Bars`]) and dashed reference lines, across the chart or one group of bars.
//!
//! plotters is built without its `ttf` feature, so it needs no system fonts: its "naive" font
//! only estimates text extents for the layout, and the SVG backend writes every label as a
//! `<text>` element that the viewer's own fonts render. Keep it that way: enabling `ttf`
//! anywhere in the workspace would make plotters look for fontconfig and system fonts.

use anyhow::{Result, anyhow, bail, ensure};
use plotters::coord::Shift;
use plotters::coord::ranged1d::{AsRangedCoord, DefaultFormatting, KeyPointHint, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

pub use plotters::chart::SeriesLabelPosition;
pub use plotters::style::RGBColor;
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
    palette(index)
}

/// Colour `index` of the palette (Okabe-Ito: blue, orange, green, pink, sky blue,
/// vermillion, yellow, black), cycling; what series take in order when given no colour.
pub fn palette(index: usize) -> RGBColor {
    PALETTE[index % PALETTE.len()]
}

/// plotters' errors borrow nothing we can keep; keep their message.
fn drawing_error(error: impl std::fmt::Display) -> anyhow::Error {
    anyhow!("drawing the chart: {error}")
}

/// Refuses a reference line that is not a finite number, naming the chart and the line.
fn check_reference_lines<'a>(
    kind: &str,
    title: &str,
    lines: impl IntoIterator<Item = &'a (f64, String)>,
) -> Result<()> {
    for (y, label) in lines {
        ensure!(
            y.is_finite(),
            "{kind} chart `{title}`: line `{label}` is at {y}"
        );
    }
    Ok(())
}

/// The dashed horizontal reference lines of a chart, across `x_span`, each named by a label
/// above its right end.
fn draw_reference_lines<X, Y>(
    chart: &mut ChartContext<'_, SVGBackend<'_>, Cartesian2d<X, Y>>,
    root: &DrawingArea<SVGBackend<'_>, Shift>,
    lines: &[(f64, String)],
    (x_start, x_end): (f64, f64),
) -> Result<()>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    for (y, label) in lines {
        chart
            .draw_series(DashedLineSeries::new(
                [(x_start, *y), (x_end, *y)],
                8,
                5,
                BLACK.mix(0.6).stroke_width(1),
            ))
            .map_err(drawing_error)?;
        let style =
            TextStyle::from((FONT, 13).into_font()).pos(Pos::new(HPos::Right, VPos::Bottom));
        let (px, py) = chart.backend_coord(&(x_end, *y));
        root.draw(&Text::new(label.as_str(), (px - 6, py - 3), style))
            .map_err(drawing_error)?;
    }
    Ok(())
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
/// This is [`BarChart`] with every option at its default; use that for pale bars, colours and
/// reference lines.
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
    series
        .iter()
        .fold(
            BarChart::new(title, x_labels, y_label),
            |chart, (name, values)| chart.series(Bars::new(name.as_ref(), values.clone())),
        )
        .to_svg()
}

/// One series of a [`BarChart`]: a bar per x label, a legend name and a fill.
#[derive(Clone, Debug, PartialEq)]
pub struct Bars {
    name: String,
    values: Vec<f64>,
    colour: Option<RGBColor>,
    pale: bool,
}

impl Bars {
    /// Solid bars of the `values`, one per x label, in the palette's next colour.
    pub fn new(name: impl Into<String>, values: Vec<f64>) -> Bars {
        Bars {
            name: name.into(),
            values,
            colour: None,
            pale: false,
        }
    }

    /// Draws them in `colour` (see [`palette`]) instead of the palette's next one.
    pub fn colour(mut self, colour: RGBColor) -> Bars {
        self.colour = Some(colour);
        self
    }

    /// Fills them with a pale tint of their colour, edged in the colour itself: a second
    /// measurement of the same quantity beside the solid bars of that colour.
    pub fn pale(mut self) -> Bars {
        self.pale = true;
        self
    }
}

/// A grouped bar chart with options; [`grouped_bar_chart`] is this with none set.
///
/// ```
/// use xtask_figures::chart::{BarChart, Bars, palette};
/// let svg = BarChart::new("Cost-map share", &["fig2-4", "city-40"], "share (%)")
///     .series(Bars::new("from scratch", vec![0.2, 7.8]))
///     .series(Bars::new("replayed", vec![0.1, 5.0]).colour(palette(0)).pale())
///     .horizontal_line(50.0, "thesis: about 50%")
///     .to_svg()
///     .unwrap();
/// assert!(svg.contains("thesis: about 50%") && svg.contains("replayed"));
/// ```
#[derive(Clone, Debug)]
pub struct BarChart {
    title: String,
    x_labels: Vec<String>,
    y_label: String,
    series: Vec<Bars>,
    lines: Vec<(f64, String)>,
    /// Lines across one group only: (group, (y, label)).
    group_lines: Vec<(usize, (f64, String))>,
}

impl BarChart {
    /// A chart of one group of bars per x label, with no series yet.
    pub fn new<Label: AsRef<str>>(title: &str, x_labels: &[Label], y_label: &str) -> BarChart {
        BarChart {
            title: title.to_owned(),
            x_labels: x_labels.iter().map(|l| l.as_ref().to_owned()).collect(),
            y_label: y_label.to_owned(),
            series: Vec::new(),
            lines: Vec::new(),
            group_lines: Vec::new(),
        }
    }

    /// Adds a series: in each group, a bar to the right of the earlier series' bars.
    pub fn series(mut self, bars: Bars) -> BarChart {
        self.series.push(bars);
        self
    }

    /// Adds a dashed horizontal reference line at `y` (a value the thesis gives, a total),
    /// drawn over the bars and named by a label above its right end; the y axis reaches it.
    pub fn horizontal_line(mut self, y: f64, label: impl Into<String>) -> BarChart {
        self.lines.push((y, label.into()));
        self
    }

    /// Adds a dashed horizontal reference line at `y` across the bars of group `group` (the
    /// index of its x label) only: a value that belongs to that group alone, such as the
    /// thesis's figure for one of several scenarios. Labelled above its right end, as
    /// [`BarChart::horizontal_line`]; keep the label short enough for one group's width.
    pub fn group_line(mut self, group: usize, y: f64, label: impl Into<String>) -> BarChart {
        self.group_lines.push((group, (y, label.into())));
        self
    }

    /// Draws the chart.
    ///
    /// Fails when there is no label or no series, when a series does not have one value per
    /// label, when a value or a line is not finite, or when a group line names no group.
    pub fn to_svg(&self) -> Result<String> {
        let (title, x_labels, series) = (&self.title, &self.x_labels, &self.series);
        ensure!(!x_labels.is_empty(), "bar chart `{title}`: no x labels");
        ensure!(!series.is_empty(), "bar chart `{title}`: no series");
        for Bars { name, values, .. } in series {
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
        check_reference_lines(
            "bar",
            title,
            self.lines
                .iter()
                .chain(self.group_lines.iter().map(|(_, line)| line)),
        )?;
        if let Some((group, (_, label))) = self
            .group_lines
            .iter()
            .find(|(group, _)| *group >= x_labels.len())
        {
            bail!(
                "bar chart `{title}`: line `{label}` is over group {group} of {}",
                x_labels.len()
            );
        }
        let all_values = series
            .iter()
            .flat_map(|bars| bars.values.iter().copied())
            .chain(self.lines.iter().map(|&(y, _)| y))
            .chain(self.group_lines.iter().map(|&(_, (y, _))| y));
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
                .y_desc(&self.y_label)
                .label_style((FONT, 14))
                .draw()
                .map_err(drawing_error)?;

            // Each group fills 80% of its unit slot; its bars share that width equally.
            let bar_width = 0.8 / series.len() as f64;
            for (series_index, bars) in series.iter().enumerate() {
                let colour = bars.colour.unwrap_or_else(|| series_color(series_index));
                let left = |group: usize| group as f64 + 0.1 + series_index as f64 * bar_width;
                let corners = |(group, &value): (usize, &f64)| {
                    [(left(group), 0.0), (left(group) + bar_width, value)]
                };
                if bars.pale {
                    let fill = pale(colour);
                    let drawn = chart
                        .draw_series(
                            bars.values
                                .iter()
                                .enumerate()
                                .map(|bar| Rectangle::new(corners(bar), fill.filled())),
                        )
                        .map_err(drawing_error)?;
                    drawn.label(bars.name.as_str()).legend(move |(x, y)| {
                        EmptyElement::at((x, y))
                            + Rectangle::new([(0, -6), (14, 6)], fill.filled())
                            + Rectangle::new([(0, -6), (14, 6)], colour.stroke_width(1))
                    });
                    chart
                        .draw_series(
                            bars.values
                                .iter()
                                .enumerate()
                                .map(|bar| Rectangle::new(corners(bar), colour.stroke_width(1))),
                        )
                        .map_err(drawing_error)?;
                } else {
                    chart
                        .draw_series(
                            bars.values
                                .iter()
                                .enumerate()
                                .map(|bar| Rectangle::new(corners(bar), colour.filled())),
                        )
                        .map_err(drawing_error)?
                        .label(bars.name.as_str())
                        .legend(move |(x, y)| {
                            Rectangle::new([(x, y - 6), (x + 14, y + 6)], colour.filled())
                        });
                }
            }

            draw_reference_lines(&mut chart, root, &self.lines, (0.0, groups as f64))?;
            // A group's line reaches a little past its bars (which fill 0.1 to 0.9 of its slot).
            for (group, line) in &self.group_lines {
                let start = *group as f64;
                draw_reference_lines(
                    &mut chart,
                    root,
                    std::slice::from_ref(line),
                    (start + 0.04, start + 0.96),
                )?;
            }

            // The group labels, centred under their groups, in pixel coordinates of the canvas.
            let label_style =
                TextStyle::from((FONT, 14).into_font()).pos(Pos::new(HPos::Center, VPos::Top));
            for (group, label) in x_labels.iter().enumerate() {
                let (x, y) = chart.backend_coord(&(group as f64 + 0.5, low));
                root.draw(&Text::new(label.as_str(), (x, y + 8), label_style.clone()))
                    .map_err(drawing_error)?;
            }

            draw_legend(&mut chart)
        })
    }
}

/// The pale tint of `colour` that [`Bars::pale`] fills with: a third of the colour on white.
fn pale(colour: RGBColor) -> RGBColor {
    let tint = |channel: u8| {
        let white = 255.0 - f64::from(channel);
        (f64::from(channel) + white * (2.0 / 3.0)).round() as u8
    };
    RGBColor(tint(colour.0), tint(colour.1), tint(colour.2))
}

/// A chart of one polyline per series, each point marked; `series[i].1` holds the (x, y) points
/// of series `i` in drawing order. The series take the palette's colours in order.
///
/// This is [`LineChart`] with every option at its default; use that for bands, dashed or
/// points-only series, axis limits, integer or labelled x ticks and reference lines.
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
    series
        .iter()
        .fold(
            LineChart::new(title, x_label, y_label),
            |chart, (name, points)| chart.series(Series::new(name.as_ref(), points.clone())),
        )
        .to_svg()
}

/// How a [`Series`] is drawn.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Style {
    /// A solid polyline with every point marked by a dot ([`line_chart`]'s style).
    #[default]
    LineAndPoints,
    /// A solid polyline, no dots.
    Line,
    /// A dashed polyline, no dots.
    Dashed,
    /// Dots only, not joined: for values that are not a sequence (one per graph, per
    /// instance), where a joining line would suggest a trend between them.
    Points,
}

/// One series of a [`LineChart`]: points in drawing order, a legend name and a style.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    name: String,
    points: Vec<(f64, f64)>,
    style: Style,
    colour: Option<RGBColor>,
    width: u32,
    in_legend: bool,
}

impl Series {
    /// A series drawn as [`Style::LineAndPoints`], 2 px wide, in the palette's next colour.
    pub fn new(name: impl Into<String>, points: Vec<(f64, f64)>) -> Series {
        Series {
            name: name.into(),
            points,
            style: Style::default(),
            colour: None,
            width: 2,
            in_legend: true,
        }
    }

    /// Draws it in `style`.
    pub fn style(mut self, style: Style) -> Series {
        self.style = style;
        self
    }

    /// Draws it in `colour` (see [`palette`]) instead of the palette's next one.
    pub fn colour(mut self, colour: RGBColor) -> Series {
        self.colour = Some(colour);
        self
    }

    /// Its line width in pixels (the dots' radius is `width + 1`).
    pub fn width(mut self, width: u32) -> Series {
        self.width = width;
        self
    }

    /// Leaves it out of the legend.
    pub fn without_legend(mut self) -> Series {
        self.in_legend = false;
        self
    }
}

/// A shaded band between a lower and an upper curve of a [`LineChart`], e.g. the range of a
/// quantity over seeds around its mean; drawn below every series, lightly, edged by thin lines.
#[derive(Clone, Debug, PartialEq)]
pub struct Band {
    name: String,
    /// (x, lower, upper), in drawing order.
    points: Vec<(f64, f64, f64)>,
    colour: RGBColor,
}

impl Band {
    /// A band of `colour` through the (x, lower, upper) points.
    pub fn new(name: impl Into<String>, points: Vec<(f64, f64, f64)>, colour: RGBColor) -> Band {
        Band {
            name: name.into(),
            points,
            colour,
        }
    }
}

/// Where the tick marks of a [`LineChart`]'s x axis go.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum XTicks {
    /// plotters' own choice of round numbers.
    #[default]
    Auto,
    /// Whole numbers only, each labelled (every k-th when there are more than 20).
    Integers,
    /// A categorical axis: label `i` at x = i (give the series x = 0, 1, 2, ...).
    Labels(Vec<String>),
}

/// A line chart with options; [`line_chart`] is this with none set.
///
/// ```
/// use xtask_figures::chart::{Band, LineChart, Series, Style, XTicks, palette};
/// let svg = LineChart::new("Found targets", "graph", "targets")
///     .band(Band::new("range", vec![(1.0, 2.0, 4.0), (2.0, 5.0, 7.0)], palette(0)))
///     .series(Series::new("mean", vec![(1.0, 3.0), (2.0, 6.0)]).style(Style::Points).colour(palette(0)))
///     .y_min(0.0)
///     .y_max(9.0)
///     .x_ticks(XTicks::Integers)
///     .horizontal_line(9.0, "all 9 targets")
///     .to_svg()
///     .unwrap();
/// assert!(svg.contains("all 9 targets") && svg.contains("<polygon"));
/// ```
#[derive(Clone, Debug)]
pub struct LineChart {
    title: String,
    x_label: String,
    y_label: String,
    series: Vec<Series>,
    bands: Vec<Band>,
    lines: Vec<(f64, String)>,
    y_min: Option<f64>,
    y_max: Option<f64>,
    /// Values the y axis reaches whatever the data (see [`LineChart::y_covers`]).
    y_covers: Vec<f64>,
    x_ticks: XTicks,
    log_x: bool,
    log_y: bool,
    legend: SeriesLabelPosition,
    legend_below: bool,
}

impl LineChart {
    /// A chart with no series yet, its legend in the upper right corner.
    pub fn new(title: &str, x_label: &str, y_label: &str) -> LineChart {
        LineChart {
            title: title.to_owned(),
            x_label: x_label.to_owned(),
            y_label: y_label.to_owned(),
            series: Vec::new(),
            bands: Vec::new(),
            lines: Vec::new(),
            y_min: None,
            y_max: None,
            y_covers: Vec::new(),
            x_ticks: XTicks::Auto,
            log_x: false,
            log_y: false,
            legend: SeriesLabelPosition::UpperRight,
            legend_below: false,
        }
    }

    /// Adds a series, drawn above the earlier ones.
    pub fn series(mut self, series: Series) -> LineChart {
        self.series.push(series);
        self
    }

    /// Adds a band, drawn below every series.
    pub fn band(mut self, band: Band) -> LineChart {
        self.bands.push(band);
        self
    }

    /// Adds a dashed horizontal reference line at `y` (a total, a threshold), named by a
    /// label above its right end.
    pub fn horizontal_line(mut self, y: f64, label: impl Into<String>) -> LineChart {
        self.lines.push((y, label.into()));
        self
    }

    /// The least the y axis may show, where the quantity has a physical floor (0 for a count):
    /// the padding below the data stops there. Data below it still show.
    pub fn y_min(mut self, y_min: f64) -> LineChart {
        self.y_min = Some(y_min);
        self
    }

    /// The most the y axis may show, where the quantity has a physical maximum (100% of an
    /// uncertainty, the number of targets): the padding and the legend's headroom above the
    /// data stop there. Data above it still show. Put the legend where the data leave room
    /// ([`LineChart::legend`]).
    pub fn y_max(mut self, y_max: f64) -> LineChart {
        self.y_max = Some(y_max);
        self
    }

    /// Makes the y axis reach from `low` to `high` (with its padding) whatever the data, so
    /// that charts drawn side by side, each with its own data, share one scale: give each the
    /// lowest and highest value of all. [`LineChart::y_min`] and [`LineChart::y_max`] still
    /// cap the padding.
    pub fn y_covers(mut self, low: f64, high: f64) -> LineChart {
        self.y_covers.extend([low, high]);
        self
    }

    /// Where the x ticks go.
    pub fn x_ticks(mut self, x_ticks: XTicks) -> LineChart {
        self.x_ticks = x_ticks;
        self
    }

    /// Draws the x axis on a logarithmic scale, for a quantity that grows by factors (a
    /// graph's size): ticked at the powers of ten, or at 1, 2 and 5 times them, or at every
    /// whole multiple of them, whichever first gives three ticks in the data's span (two for
    /// the whole multiples; a narrower span gets four ticks spread over it), each
    /// labelled with its value (`10`, `20`, `100`). A power law is a straight line on a log-log
    /// chart ([`LineChart::log_y`] too). Every x must be positive, and the ticks automatic
    /// ([`XTicks::Auto`]).
    pub fn log_x(mut self) -> LineChart {
        self.log_x = true;
        self
    }

    /// Draws the y axis on a logarithmic scale, ticked as [`LineChart::log_x`] says, for
    /// values that span decades (times of microseconds to seconds). Every y, reference line
    /// and y limit must be positive.
    pub fn log_y(mut self) -> LineChart {
        self.log_y = true;
        self
    }

    /// Where the legend goes (upper right unless told); headroom for it is left above the
    /// data when it is at the top, below them when it is at the bottom.
    pub fn legend(mut self, position: SeriesLabelPosition) -> LineChart {
        self.legend = position;
        self
    }

    /// Puts the legend under the x axis, in two columns, where it never covers the data (the
    /// plot grows shorter by its rows); for curves that leave no corner free.
    pub fn legend_below(mut self) -> LineChart {
        self.legend_below = true;
        self
    }

    /// The legend's entries, in drawing order.
    fn legend_entries(&self) -> Vec<(LegendSample, &str)> {
        let bands = self
            .bands
            .iter()
            .map(|b| (LegendSample::Band(b.colour), b.name.as_str()));
        let series = self
            .series
            .iter()
            .enumerate()
            .filter(|(_, s)| s.in_legend)
            .map(|(index, s)| {
                let colour = s.colour.unwrap_or_else(|| palette(index));
                (
                    LegendSample::Series(s.style, colour, s.width),
                    s.name.as_str(),
                )
            });
        bands.chain(series).collect()
    }

    /// The rows of the legend under the axis, when it is there.
    fn legend_rows_below(&self) -> u32 {
        if self.legend_below {
            self.legend_entries().len().div_ceil(2) as u32
        } else {
            0
        }
    }

    /// Draws the chart.
    ///
    /// Fails when there is no series or band, when all are empty, or when a coordinate is
    /// not finite.
    pub fn to_svg(&self) -> Result<String> {
        let title = &self.title;
        ensure!(
            !self.series.is_empty() || !self.bands.is_empty(),
            "line chart `{title}`: no series"
        );
        for series in &self.series {
            if let Some(index) = series
                .points
                .iter()
                .position(|(x, y)| !x.is_finite() || !y.is_finite())
            {
                bail!(
                    "line chart `{title}`: series `{}` point {index} is {:?}",
                    series.name,
                    series.points[index]
                );
            }
        }
        for band in &self.bands {
            if let Some(index) = band
                .points
                .iter()
                .position(|&(x, low, high)| !(x.is_finite() && low.is_finite() && high.is_finite()))
            {
                bail!(
                    "line chart `{title}`: band `{}` point {index} is {:?}",
                    band.name,
                    band.points[index]
                );
            }
        }
        check_reference_lines("line", title, &self.lines)?;
        if let Some(y) = self.y_covers.iter().find(|y| !y.is_finite()) {
            bail!("line chart `{title}`: the y axis cannot cover {y}");
        }
        let points = || {
            let series = self.series.iter().flat_map(|s| s.points.iter().copied());
            let bands = self.bands.iter().flat_map(|b| {
                b.points
                    .iter()
                    .flat_map(|&(x, low, high)| [(x, low), (x, high)])
            });
            series.chain(bands)
        };
        ensure!(points().next().is_some(), "line chart `{title}`: no points");
        if self.log_x {
            ensure!(
                self.x_ticks == XTicks::Auto,
                "line chart `{title}`: a log x axis takes automatic ticks"
            );
            if let Some((x, _)) = points().find(|&(x, _)| x <= 0.0) {
                bail!("line chart `{title}`: x = {x} on a log x axis");
            }
        }
        if self.log_y {
            let limits = self
                .y_min
                .into_iter()
                .chain(self.y_max)
                .chain(self.y_covers.iter().copied());
            let lines = self.lines.iter().map(|&(y, _)| y);
            if let Some(y) = points()
                .map(|(_, y)| y)
                .chain(lines)
                .chain(limits)
                .find(|&y| y <= 0.0)
            {
                bail!("line chart `{title}`: y = {y} on a log y axis");
            }
        }
        // The ranges are found in the axes' own scale (log10 of the values on a log axis),
        // where the padding and the legend's headroom are fractions of the plot.
        let x_axis = |x: f64| if self.log_x { x.log10() } else { x };
        let y_axis = |y: f64| if self.log_y { y.log10() } else { y };

        let x_range = match &self.x_ticks {
            XTicks::Auto => padded_range(points().map(|(x, _)| x_axis(x)), 0.03, 0.03),
            XTicks::Integers => whole_range(points().map(|(x, _)| x)),
            XTicks::Labels(labels) => {
                let last = labels.len().saturating_sub(1) as f64;
                whole_range(points().map(|(x, _)| x).chain([0.0, last]))
            }
        };
        let entries = self.series.iter().filter(|s| s.in_legend).count() + self.bands.len();
        let headroom = legend_headroom(entries);
        let (below, above) = match &self.legend {
            _ if self.legend_below => (0.05, 0.05),
            SeriesLabelPosition::LowerLeft
            | SeriesLabelPosition::LowerMiddle
            | SeriesLabelPosition::LowerRight => (headroom, 0.05),
            SeriesLabelPosition::UpperLeft
            | SeriesLabelPosition::UpperMiddle
            | SeriesLabelPosition::UpperRight => (0.05, headroom),
            _ => (0.05, 0.05),
        };
        let ys = || {
            points()
                .map(|(_, y)| y)
                .chain(self.lines.iter().map(|&(y, _)| y))
                .chain(self.y_covers.iter().copied())
                .map(y_axis)
        };
        let padded = padded_range(ys(), below, above);
        let (data_low, data_high) = ys().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), y| {
            (l.min(y), h.max(y))
        });
        let mut y_range = padded.clone();
        if let Some(y_min) = self.y_min {
            y_range.start = y_range.start.max(y_axis(y_min)).min(data_low);
        }
        if let Some(y_max) = self.y_max {
            y_range.end = y_range.end.min(y_axis(y_max)).max(data_high);
        }
        if y_range.end <= y_range.start {
            y_range = padded;
        }
        let from_log =
            |range: std::ops::Range<f64>| 10_f64.powf(range.start)..10_f64.powf(range.end);

        svg_document(|root| {
            if self.log_y {
                let y_range = from_log(y_range);
                let ticks = log_ticks(&y_range);
                let label = log_tick_labeller(&ticks);
                self.draw_x(root, x_range, GivenTicks::log(y_range, ticks), &label)
            } else {
                self.draw_x(root, x_range, y_range, &tick_label)
            }
        })
    }

    /// Draws the chart on the y axis given, with the x axis its options ask for; `x_range`
    /// is in the x axis's scale (log10 of the values on a log axis).
    fn draw_x<Y>(
        &self,
        root: &DrawingArea<SVGBackend<'_>, Shift>,
        x_range: std::ops::Range<f64>,
        y_axis: Y,
        y_tick_label: &dyn Fn(&f64) -> String,
    ) -> Result<()>
    where
        Y: AsRangedCoord<Value = f64>,
        Y::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
    {
        match &self.x_ticks {
            XTicks::Auto if self.log_x => {
                let x_range = 10_f64.powf(x_range.start)..10_f64.powf(x_range.end);
                let ticks = log_ticks(&x_range);
                let label = log_tick_labeller(&ticks);
                let x_axis = GivenTicks::log(x_range, ticks);
                self.draw(root, x_axis, y_axis, &label, y_tick_label)
            }
            XTicks::Auto => self.draw(root, x_range, y_axis, &tick_label, y_tick_label),
            XTicks::Integers => {
                let ticks = whole_ticks(&x_range);
                let x_axis = GivenTicks::new(x_range, ticks);
                self.draw(root, x_axis, y_axis, &tick_label, y_tick_label)
            }
            XTicks::Labels(labels) => {
                let ticks = (0..labels.len()).map(|i| i as f64).collect();
                let label = |x: &f64| {
                    let index = x.round();
                    if index >= 0.0 && (x - index).abs() < 1e-6 {
                        labels.get(index as usize).cloned().unwrap_or_default()
                    } else {
                        String::new()
                    }
                };
                let x_axis = GivenTicks::new(x_range, ticks);
                self.draw(root, x_axis, y_axis, &label, y_tick_label)
            }
        }
    }

    fn draw<X, Y>(
        &self,
        root: &DrawingArea<SVGBackend<'_>, Shift>,
        x_range: X,
        y_range: Y,
        x_tick_label: &dyn Fn(&f64) -> String,
        y_tick_label: &dyn Fn(&f64) -> String,
    ) -> Result<()>
    where
        X: AsRangedCoord<Value = f64>,
        X::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
        Y: AsRangedCoord<Value = f64>,
        Y::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
    {
        // A legend below takes its rows off the bottom of the canvas.
        let below = LEGEND_ROW * self.legend_rows_below();
        let (area, legend_area) = root.split_vertically(SIZE.1 - below);
        let mut chart = ChartBuilder::on(&area)
            .caption(&self.title, (FONT, 22))
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(72)
            .build_cartesian_2d(x_range, y_range)
            .map_err(drawing_error)?;
        chart
            .configure_mesh()
            .max_light_lines(0)
            .x_label_formatter(x_tick_label)
            .y_label_formatter(y_tick_label)
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .label_style((FONT, 14))
            .draw()
            .map_err(drawing_error)?;

        for band in &self.bands {
            let colour = band.colour;
            let outline: Vec<(f64, f64)> = band
                .points
                .iter()
                .map(|&(x, low, _)| (x, low))
                .chain(band.points.iter().rev().map(|&(x, _, high)| (x, high)))
                .collect();
            chart
                .draw_series(std::iter::once(Polygon::new(
                    outline,
                    colour.mix(0.18).filled(),
                )))
                .map_err(drawing_error)?
                .label(band.name.as_str())
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 6), (x + 20, y + 6)], colour.mix(0.35).filled())
                });
            for edge in [
                band.points
                    .iter()
                    .map(|&(x, low, _)| (x, low))
                    .collect::<Vec<_>>(),
                band.points.iter().map(|&(x, _, high)| (x, high)).collect(),
            ] {
                chart
                    .draw_series(LineSeries::new(edge, colour.mix(0.45).stroke_width(1)))
                    .map_err(drawing_error)?;
            }
        }

        let x_span = (chart.x_range().start, chart.x_range().end);
        draw_reference_lines(&mut chart, root, &self.lines, x_span)?;

        for (series_index, series) in self.series.iter().enumerate() {
            let colour = series.colour.unwrap_or_else(|| palette(series_index));
            let width = series.width;
            let line = colour.stroke_width(width);
            let points = series.points.iter().copied();
            let drawn = match series.style {
                Style::LineAndPoints | Style::Line => chart
                    .draw_series(LineSeries::new(points, line))
                    .map_err(drawing_error)?,
                Style::Dashed => chart
                    .draw_series(DashedLineSeries::new(points, 8, 5, line))
                    .map_err(drawing_error)?,
                Style::Points => chart
                    .draw_series(points.map(|point| Circle::new(point, width + 1, colour.filled())))
                    .map_err(drawing_error)?,
            };
            if series.in_legend {
                let legend = drawn.label(series.name.as_str());
                match series.style {
                    Style::LineAndPoints | Style::Line => legend
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], line)),
                    Style::Dashed => legend.legend(move |(x, y)| {
                        EmptyElement::at((x, y))
                            + PathElement::new(vec![(0, 0), (7, 0)], line)
                            + PathElement::new(vec![(13, 0), (20, 0)], line)
                    }),
                    Style::Points => legend.legend(move |(x, y)| {
                        EmptyElement::at((x + 10, y))
                            + Circle::new((0, 0), width + 1, colour.filled())
                    }),
                };
            }
            if series.style == Style::LineAndPoints {
                chart
                    .draw_series(
                        series
                            .points
                            .iter()
                            .map(|&point| Circle::new(point, width + 1, colour.filled())),
                    )
                    .map_err(drawing_error)?;
            }
        }

        if self.legend_below {
            draw_legend_below(&legend_area, &self.legend_entries())
        } else {
            draw_legend_at(&mut chart, self.legend.clone())
        }
    }
}

/// The height of a row of the legend under the axis, pixels.
const LEGEND_ROW: u32 = 22;

/// What a legend entry shows beside its name.
#[derive(Clone, Copy)]
enum LegendSample {
    Band(RGBColor),
    Series(Style, RGBColor, u32),
}

/// The legend under the x axis, in `root` (the strip below the chart): two columns, filled
/// row by row.
fn draw_legend_below(
    root: &DrawingArea<SVGBackend<'_>, Shift>,
    entries: &[(LegendSample, &str)],
) -> Result<()> {
    let row = LEGEND_ROW as i32;
    // The plot's left edge (canvas margin and y label area) and half its width.
    let (left, column) = (16 + 72, (SIZE.0 as i32 - 16 - 16 - 72) / 2);
    let top = -6;
    let style = TextStyle::from((FONT, 14).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
    for (index, (sample, name)) in entries.iter().enumerate() {
        let (x, y) = (
            left + (index as i32 % 2) * column,
            top + (index as i32 / 2) * row + row / 2,
        );
        match *sample {
            LegendSample::Band(colour) => root.draw(&Rectangle::new(
                [(x, y - 6), (x + 20, y + 6)],
                colour.mix(0.35).filled(),
            )),
            LegendSample::Series(Style::LineAndPoints | Style::Line, colour, width) => root.draw(
                &PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(width)),
            ),
            LegendSample::Series(Style::Dashed, colour, width) => root
                .draw(&PathElement::new(
                    vec![(x, y), (x + 7, y)],
                    colour.stroke_width(width),
                ))
                .and_then(|()| {
                    root.draw(&PathElement::new(
                        vec![(x + 13, y), (x + 20, y)],
                        colour.stroke_width(width),
                    ))
                }),
            LegendSample::Series(Style::Points, colour, width) => {
                root.draw(&Circle::new((x + 10, y), width + 1, colour.filled()))
            }
        }
        .map_err(drawing_error)?;
        root.draw(&Text::new(*name, (x + 28, y), style.clone()))
            .map_err(drawing_error)?;
    }
    Ok(())
}

/// An axis whose ticks are given, linear or (`GivenTicks<LogCoord<f64>>`) logarithmic.
/// (plotters' own `with_key_points` on an `f64` range loses the value formatter that drawing
/// the mesh needs.)
struct GivenTicks<R = RangedCoordf64> {
    range: R,
    ticks: Vec<f64>,
}

impl GivenTicks {
    fn new(range: std::ops::Range<f64>, ticks: Vec<f64>) -> GivenTicks {
        GivenTicks {
            range: range.into(),
            ticks,
        }
    }
}

impl GivenTicks<LogCoord<f64>> {
    /// A log axis over `range` (positive), ticked at `ticks`.
    fn log(range: std::ops::Range<f64>, ticks: Vec<f64>) -> GivenTicks<LogCoord<f64>> {
        GivenTicks {
            range: range.log_scale().into(),
            ticks,
        }
    }
}

impl<R: Ranged<ValueType = f64>> Ranged for GivenTicks<R> {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.range.map(value, limit)
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        // Light (minor) grid lines are off in every chart here; the bold ones are the ticks.
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.range.range()
    }
}

/// The ticks of a log axis over `range` (positive): the powers of ten in it (every k-th when
/// there would be more than 20); where that gives fewer than three, 1, 2 and 5 times the
/// powers of ten; where that still does, every whole multiple of them, 1 to 9 times.
fn log_ticks(range: &std::ops::Range<f64>) -> Vec<f64> {
    let (low, high) = (range.start.log10(), range.end.log10());
    let decades = whole_ticks(&(low..high));
    if decades.len() >= 3 {
        return decades.iter().map(|&e| power_of_ten(1, e as i32)).collect();
    }
    let multiples = |mantissas: &[u32]| -> Vec<f64> {
        (low.floor() as i32..=high.ceil() as i32)
            .flat_map(|e| mantissas.iter().map(move |&m| power_of_ten(m, e)))
            .filter(|tick| range.contains(tick))
            .collect()
    };
    let ticks = multiples(&[1, 2, 5]);
    if ticks.len() >= 3 {
        return ticks;
    }
    let ticks = multiples(&[1, 2, 3, 4, 5, 6, 7, 8, 9]);
    if ticks.len() >= 2 {
        return ticks;
    }
    // A span between two whole multiples (1.1 to 1.6): four ticks spread evenly over it on
    // the log scale, each to two significant digits.
    let mut spread: Vec<f64> = (0..4)
        .map(|k| 10_f64.powf(low + (high - low) * (0.5 + k as f64) / 4.0))
        .map(|tick| {
            format!("{tick:.1e}")
                .parse()
                .expect("a formatted float parses")
        })
        .filter(|tick| range.contains(tick))
        .collect();
    spread.dedup();
    spread
}

/// `mantissa` times 10 to the `exponent`, the double nearest to it (`2e-6`, not
/// `1.9999999999999999e-6` as `2.0 * 10_f64.powi(-6)` gives), so that its label is exact.
fn power_of_ten(mantissa: u32, exponent: i32) -> f64 {
    format!("{mantissa}e{exponent}")
        .parse()
        .unwrap_or_else(|_| f64::from(mantissa) * 10_f64.powi(exponent))
}

/// The labeller of a log axis's `ticks`: each tick plainly (`0.001`, `20`, `100000`) when all
/// are from 0.0001 to below a million, else each as a power of ten (`1e-6`, `2e3`), never the
/// two mixed on one axis.
fn log_tick_labeller(ticks: &[f64]) -> impl Fn(&f64) -> String + use<> {
    let plain = ticks.iter().all(|tick| (1e-4..1e6).contains(tick));
    move |value: &f64| {
        if plain {
            tick_label(value)
        } else {
            format!("{value:e}")
        }
    }
}

/// The range of whole-number ticks: the data's span widened by 3%, and by at least half a
/// unit, so that the first and last ticks are not on the frame.
fn whole_range(values: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let (low, high) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(low, high), value| {
        (low.min(value), high.max(value))
    });
    let pad = (0.03 * (high - low)).max(0.5);
    (low - pad)..(high + pad)
}

/// Every whole number in `range`, or every k-th (from a multiple of k) when there would be
/// more than 20.
fn whole_ticks(range: &std::ops::Range<f64>) -> Vec<f64> {
    let (first, last) = (range.start.ceil(), range.end.floor());
    let count = (last - first + 1.0).max(0.0);
    let step = (count / 20.0).ceil().max(1.0);
    let mut ticks = Vec::new();
    let mut tick = (first / step).ceil() * step;
    while tick <= last {
        ticks.push(tick);
        tick += step;
    }
    ticks
}

fn draw_legend<'a, X, Y>(
    chart: &mut ChartContext<'a, SVGBackend<'a>, Cartesian2d<X, Y>>,
) -> Result<()>
where
    X: Ranged,
    Y: Ranged,
{
    draw_legend_at(chart, SeriesLabelPosition::UpperRight)
}

fn draw_legend_at<'a, X, Y>(
    chart: &mut ChartContext<'a, SVGBackend<'a>, Cartesian2d<X, Y>>,
    position: SeriesLabelPosition,
) -> Result<()>
where
    X: Ranged,
    Y: Ranged,
{
    chart
        .configure_series_labels()
        .position(position)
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

    /// The numbers among the texts (the tick labels).
    fn numbers(svg: &str) -> Vec<f64> {
        texts(svg).iter().filter_map(|t| t.parse().ok()).collect()
    }

    #[test]
    fn a_points_only_series_is_not_joined() {
        let svg = LineChart::new("per graph", "graph", "index")
            .series(
                Series::new("ARSP", vec![(1.0, 2.0), (2.0, 3.0), (3.0, 2.5)]).style(Style::Points),
            )
            .to_svg()
            .unwrap();
        assert_svg(&svg);
        // The axes and ticks are black polylines; the series, in the palette's first colour, is
        // none.
        let coloured_lines = svg
            .split("<polyline")
            .skip(1)
            .filter(|element| element[..element.find('>').unwrap_or(0)].contains("#0072B2"))
            .count();
        assert_eq!(coloured_lines, 0);
        // Three dots and the legend's.
        assert_eq!(svg.matches("<circle").count(), 4);
    }

    #[test]
    fn y_max_caps_the_axis_but_never_hides_data() {
        let falling: Vec<(f64, f64)> = (0..=50)
            .map(|k| (f64::from(k), 100.0 - f64::from(k)))
            .collect();
        let capped = LineChart::new("u", "step", "%")
            .series(Series::new("mean", falling))
            .y_min(0.0)
            .y_max(100.0)
            .to_svg()
            .unwrap();
        assert!(numbers(&capped).iter().all(|&v| (0.0..=100.0).contains(&v)));
        let above = LineChart::new("u", "step", "%")
            .series(Series::new("mean", vec![(0.0, 50.0), (1.0, 130.0)]))
            .y_max(100.0)
            .to_svg()
            .unwrap();
        assert!(numbers(&above).iter().any(|&v| v >= 120.0));
    }

    #[test]
    fn integer_ticks_are_whole_numbers() {
        let svg = LineChart::new("per graph", "graph", "time")
            .series(Series::new(
                "a",
                (1..=8)
                    .map(|g| (f64::from(g), 100.0 * f64::from(g)))
                    .collect(),
            ))
            .x_ticks(XTicks::Integers)
            .to_svg()
            .unwrap();
        let numbers = numbers(&svg);
        for graph in 1..=8 {
            assert!(numbers.contains(&f64::from(graph)), "no tick {graph}");
        }
        assert!(numbers.iter().all(|v| v.fract() == 0.0), "{numbers:?}");
        assert_eq!(
            whole_ticks(&(0.5..100.5)),
            (1..=20).map(|k| f64::from(5 * k)).collect::<Vec<_>>()
        );
    }

    #[test]
    fn labelled_ticks_name_the_categories() {
        let labels = ["fig2-4", "city-40", "fig5-4"].map(str::to_owned).to_vec();
        let svg = LineChart::new("per instance", "instance", "ms")
            .series(
                Series::new("solve", vec![(0.0, 1.0), (1.0, 4.0), (2.0, 9.0)]).style(Style::Points),
            )
            .x_ticks(XTicks::Labels(labels.clone()))
            .to_svg()
            .unwrap();
        for label in &labels {
            assert!(texts(&svg).contains(&label.as_str()), "missing {label}");
        }
    }

    #[test]
    fn bands_dashes_and_reference_lines_draw_with_their_legend() {
        let svg = LineChart::new("found", "step", "targets")
            .band(Band::new(
                "tree, range",
                vec![(0.0, 0.0, 1.0), (10.0, 4.0, 8.0)],
                palette(0),
            ))
            .series(
                Series::new("tree, mean", vec![(0.0, 0.5), (10.0, 6.0)])
                    .style(Style::Line)
                    .colour(palette(0)),
            )
            .series(Series::new("random", vec![(0.0, 0.0), (10.0, 3.0)]).style(Style::Dashed))
            .series(Series::new("hidden", vec![(0.0, 1.0), (10.0, 1.0)]).without_legend())
            .horizontal_line(9.0, "all 9 targets")
            .y_min(0.0)
            .y_max(9.5)
            .legend(SeriesLabelPosition::LowerRight)
            .to_svg()
            .unwrap();
        assert_svg(&svg);
        for text in ["tree, range", "tree, mean", "random", "all 9 targets"] {
            assert!(texts(&svg).contains(&text), "missing {text}");
        }
        assert!(!texts(&svg).contains(&"hidden"));
        assert!(svg.contains("<polygon"));
        assert!(numbers(&svg).iter().all(|&v| v <= 10.0));
    }

    #[test]
    fn a_legend_below_lists_every_entry_under_the_axis() {
        let svg = LineChart::new("found", "step", "targets")
            .band(Band::new(
                "tree, range",
                vec![(0.0, 0.0, 1.0), (10.0, 4.0, 8.0)],
                palette(0),
            ))
            .series(Series::new("tree, mean", vec![(0.0, 0.5), (10.0, 6.0)]).style(Style::Line))
            .series(Series::new("random", vec![(0.0, 0.0), (10.0, 3.0)]).style(Style::Dashed))
            .legend_below()
            .to_svg()
            .unwrap();
        assert_svg(&svg);
        // The legend's texts sit below the x axis's description ("step"), near the bottom.
        let y_of = |name: &str| -> Option<f64> {
            let element = svg
                .split("<text")
                .skip(1)
                .find(|element| element.contains(&format!("\n{name}\n</text>")))?;
            element
                .split("y=\"")
                .nth(1)?
                .split('"')
                .next()?
                .parse()
                .ok()
        };
        let axis = y_of("step").unwrap();
        for name in ["tree, range", "tree, mean", "random"] {
            assert!(texts(&svg).contains(&name), "missing {name}");
            assert!(y_of(name).unwrap() > axis, "{name} not below the axis");
        }
    }

    #[test]
    fn a_bad_band_or_line_is_an_error_that_names_it() {
        let error = LineChart::new("t", "x", "y")
            .band(Band::new("spread", vec![(0.0, f64::NAN, 1.0)], palette(1)))
            .to_svg()
            .unwrap_err();
        assert!(error.to_string().contains("band `spread` point 0"));
        let error = LineChart::new("t", "x", "y")
            .series(Series::new("s", vec![(0.0, 1.0)]))
            .horizontal_line(f64::INFINITY, "total")
            .to_svg()
            .unwrap_err();
        assert!(error.to_string().contains("line `total`"));
        assert!(LineChart::new("t", "x", "y").to_svg().is_err());
    }

    /// The positions (x, y attributes) of the `<text>` elements whose content is `text`.
    fn texts_at(svg: &str, text: &str) -> Vec<(f64, f64)> {
        svg.split("<text")
            .skip(1)
            .filter(|element| element.contains(&format!("\n{text}\n</text>")))
            .filter_map(|element| Some((attribute(element, "x")?, attribute(element, "y")?)))
            .collect()
    }

    /// The number in the attribute `name` of an SVG element's text.
    fn attribute(element: &str, name: &str) -> Option<f64> {
        element
            .split(&format!(" {name}=\""))
            .nth(1)?
            .split('"')
            .next()?
            .parse()
            .ok()
    }

    /// The position of the first `<text>` element whose content is `text`.
    fn text_at(svg: &str, text: &str) -> Option<(f64, f64)> {
        texts_at(svg, text).first().copied()
    }

    /// The points of every polyline drawn with `attributes` (e.g. a reference line's
    /// `opacity="0.6"`).
    fn polyline_points(svg: &str, attributes: &str) -> Vec<(f64, f64)> {
        svg.split("<polyline")
            .skip(1)
            .filter(|element| element[..element.find('>').unwrap_or(0)].contains(attributes))
            .flat_map(|element| {
                let points = element.split("points=\"").nth(1).unwrap_or("");
                let points = &points[..points.find('"').unwrap_or(0)];
                points
                    .split_whitespace()
                    .filter_map(|point| {
                        let (x, y) = point.split_once(',')?;
                        Some((x.parse().ok()?, y.parse().ok()?))
                    })
                    .collect::<Vec<_>>()
            })
            .collect()
    }

    /// The centres of the circles filled with `colour`.
    fn circle_centres(svg: &str, colour: &str) -> Vec<(f64, f64)> {
        svg.split("<circle")
            .skip(1)
            .filter(|element| element.contains(&format!("fill=\"{colour}\"")))
            .filter_map(|element| Some((attribute(element, "cx")?, attribute(element, "cy")?)))
            .collect()
    }

    #[test]
    fn a_bar_chart_reference_line_is_drawn_at_its_value_and_labelled() {
        let svg = BarChart::new("share", &["fig2-4", "city-40", "fig5-4"], "share (%)")
            .series(Bars::new("from scratch", vec![0.2, 7.8, 0.6]))
            .series(Bars::new("incremental", vec![0.1, 3.2, 8.3]))
            .horizontal_line(50.0, "thesis: about 50%")
            .to_svg()
            .unwrap();
        assert_svg(&svg);
        assert!(texts(&svg).contains(&"thesis: about 50%"));
        // The axis reaches the line, far above the bars: a tick at 50 and one beyond.
        let ticks = numbers(&svg);
        assert!(
            ticks.contains(&50.0) && ticks.iter().any(|&v| v > 50.0),
            "{ticks:?}"
        );
        // Every dash is at the height of the tick labelled 50, across the plot, and the label
        // sits just above the line's right end.
        let dashes = polyline_points(&svg, "opacity=\"0.6\"");
        let (_, tick_y) = text_at(&svg, "50").unwrap();
        assert!(dashes.len() > 20, "{dashes:?}");
        assert!(
            dashes.iter().all(|&(_, y)| y == tick_y),
            "{dashes:?} against {tick_y}"
        );
        let (left, right) = dashes
            .iter()
            .fold((f64::MAX, f64::MIN), |(l, r), &(x, _)| (l.min(x), r.max(x)));
        assert!(right - left > 700.0, "the line spans {left}..{right}");
        let (label_x, label_y) = text_at(&svg, "thesis: about 50%").unwrap();
        assert!(
            (tick_y - 10.0..tick_y).contains(&label_y),
            "label at {label_y}"
        );
        assert!(label_x > right - 20.0, "label at x = {label_x}");
        // Without the line there is neither a dash nor the label, and the axis stays low.
        let plain = grouped_bar_chart(
            "share",
            &["fig2-4", "city-40", "fig5-4"],
            &[("from scratch", vec![0.2, 7.8, 0.6])],
            "share (%)",
        )
        .unwrap();
        assert!(polyline_points(&plain, "opacity=\"0.6\"").is_empty());
        assert!(numbers(&plain).iter().all(|&v| v < 20.0));
        let error = BarChart::new("t", &["a"], "y")
            .series(Bars::new("s", vec![1.0]))
            .horizontal_line(f64::NAN, "thesis")
            .to_svg()
            .unwrap_err();
        assert!(error.to_string().contains("line `thesis`"));
    }

    /// A line that belongs to one group (the thesis's value for one scenario of three) spans
    /// that group's bars only, at its value, and is labelled at its right end.
    #[test]
    fn a_group_line_spans_its_group_only() {
        let svg = BarChart::new("share", &["fig2-4", "city-40", "fig5-4"], "share (%)")
            .series(Bars::new("from scratch", vec![0.2, 7.8, 0.6]))
            .series(Bars::new("incremental", vec![0.1, 3.2, 8.3]))
            .group_line(0, 50.0, "thesis: about 50%")
            .to_svg()
            .unwrap();
        assert_svg(&svg);
        let dashes = polyline_points(&svg, "opacity=\"0.6\"");
        let (_, tick_y) = text_at(&svg, "50").unwrap();
        assert!(!dashes.is_empty() && dashes.iter().all(|&(_, y)| y == tick_y));
        // The groups' labels are centred under them: the line covers the first group's
        // centre and stops short of the second's, half-way at the most.
        let (first, _) = text_at(&svg, "fig2-4").unwrap();
        let (second, _) = text_at(&svg, "city-40").unwrap();
        let (left, right) = dashes
            .iter()
            .fold((f64::MAX, f64::MIN), |(l, r), &(x, _)| (l.min(x), r.max(x)));
        assert!(
            left < first && first < right,
            "{left}..{right} against {first}"
        );
        assert!(
            right < (first + second) / 2.0,
            "{right} reaches group 2 ({second})"
        );
        let (label_x, label_y) = text_at(&svg, "thesis: about 50%").unwrap();
        assert!((tick_y - 10.0..tick_y).contains(&label_y) && label_x > right - 20.0);
        // The axis reaches it as for a line across the chart.
        assert!(numbers(&svg).iter().any(|&v| v > 50.0));
        let error = BarChart::new("t", &["a"], "y")
            .series(Bars::new("s", vec![1.0]))
            .group_line(1, 5.0, "thesis")
            .to_svg()
            .unwrap_err();
        assert!(
            error
                .to_string()
                .contains("line `thesis` is over group 1 of 1"),
            "{error}"
        );
    }

    /// Two charts of different data given the same cover share their y ticks.
    #[test]
    fn charts_that_cover_one_span_share_their_y_ticks() {
        let chart = |points: Vec<(f64, f64)>| {
            LineChart::new("u", "step", "%")
                .series(Series::new("mean", points))
                .y_min(0.0)
                .y_max(100.0)
                .y_covers(20.0, 100.0)
        };
        let high = chart(vec![(0.0, 100.0), (10.0, 60.0)]).to_svg().unwrap();
        let low = chart(vec![(0.0, 100.0), (10.0, 20.0)]).to_svg().unwrap();
        assert_eq!(numbers(&high), numbers(&low));
        assert!(numbers(&high).contains(&20.0), "{:?}", numbers(&high));
        // Without it, the first chart's axis stops above 20.
        let alone = LineChart::new("u", "step", "%")
            .series(Series::new("mean", vec![(0.0, 100.0), (10.0, 60.0)]))
            .to_svg()
            .unwrap();
        assert_ne!(numbers(&alone), numbers(&high));
        let error = chart(vec![(0.0, 1.0)])
            .y_covers(f64::NAN, 1.0)
            .to_svg()
            .unwrap_err();
        assert!(error.to_string().contains("cannot cover NaN"), "{error}");
    }

    #[test]
    fn pale_bars_are_a_tint_of_their_colour_edged_in_it() {
        assert_eq!(pale(palette(0)), RGBColor(170, 208, 229));
        let svg = BarChart::new("cost map", &["1", "2"], "ms")
            .series(Bars::new("loop", vec![0.1, 0.1]).colour(palette(0)))
            .series(
                Bars::new("events only", vec![0.05, 0.02])
                    .colour(palette(0))
                    .pale(),
            )
            .to_svg()
            .unwrap();
        assert!(texts(&svg).contains(&"events only"));
        // Two pale bars and the legend's swatch; each edged in the solid colour.
        assert_eq!(svg.matches("fill=\"#AAD0E5\"").count(), 3);
        assert_eq!(svg.matches("stroke=\"#0072B2\"").count(), 3);
    }

    #[test]
    fn log_axes_carry_real_values_and_draw_a_power_law_straight() {
        // t = 1e-6 N^2.5 ms, from 50 to 200 nodes: 0.018 to 0.57 ms.
        let power_law: Vec<(f64, f64)> = [50.0, 80.0, 110.0, 140.0, 200.0]
            .iter()
            .map(|&n: &f64| (n, 1e-6 * n.powf(2.5)))
            .collect();
        let svg = LineChart::new("time against size", "nodes", "ms")
            .series(Series::new("planner", power_law.clone()))
            .series(Series::new("slow", vec![(50.0, 40.0), (80.0, 300.0)]))
            .log_x()
            .log_y()
            .to_svg()
            .unwrap();
        assert_svg(&svg);
        let ticks = numbers(&svg);
        // The x ticks are 50, 100, 200 (too few powers of ten in the span), the y ticks the
        // powers of ten: the values, not their logarithms (1.7, 2.3; -1, 0, 1, 2).
        for tick in [50.0, 100.0, 200.0, 0.1, 1.0, 10.0, 100.0] {
            assert!(ticks.contains(&tick), "no tick {tick} in {ticks:?}");
        }
        assert!(ticks.iter().all(|&v| v > 0.0), "{ticks:?}");
        assert!(!ticks.contains(&2.0) && !ticks.contains(&-1.0), "{ticks:?}");
        // Equal ratios are equal distances: 0.1 to 1 as long as 1 to 10 and 10 to 100, and
        // 50 to 100 as 100 to 200.
        // A y tick's label is left of the plot, an x tick's below it (100 is both).
        let y = |t: &str| {
            let at = texts_at(&svg, t);
            at.iter()
                .copied()
                .min_by(|a, b| a.0.total_cmp(&b.0))
                .unwrap()
                .1
        };
        let x = |t: &str| {
            let at = texts_at(&svg, t);
            at.iter()
                .copied()
                .max_by(|a, b| a.1.total_cmp(&b.1))
                .unwrap()
                .0
        };
        let decade = y("0.1") - y("1");
        assert!(decade > 50.0);
        assert!((y("1") - y("10") - decade).abs() <= 1.0);
        assert!((y("10") - y("100") - decade).abs() <= 1.0);
        assert!((x("200") - x("100") - (x("100") - x("50"))).abs() <= 1.0);
        // The power law's dots are on one straight line (to the pixel), of slope 2.5 in
        // decades per decade.
        let dots = circle_centres(&svg, "#0072B2");
        assert_eq!(dots.len(), power_law.len(), "{dots:?}");
        let (first, last) = (dots[0], dots[dots.len() - 1]);
        for &(px, py) in &dots {
            let on_line = first.1 + (last.1 - first.1) * (px - first.0) / (last.0 - first.0);
            assert!((py - on_line).abs() <= 1.5, "({px}, {py}) is off the line");
        }
        let x_decade = (x("200") - x("50")) / 4_f64.log10();
        let slope = (first.1 - last.1) / decade / ((last.0 - first.0) / x_decade);
        assert!((slope - 2.5).abs() < 0.05, "slope {slope}");
    }

    #[test]
    fn log_ticks_are_powers_of_ten_or_their_multiples() {
        assert_eq!(
            log_ticks(&(0.002..20_000.0)),
            vec![0.01, 0.1, 1.0, 10.0, 100.0, 1000.0, 10_000.0]
        );
        assert_eq!(log_ticks(&(48.0..210.0)), vec![50.0, 100.0, 200.0]);
        assert_eq!(
            log_ticks(&(5.8..27.0)),
            vec![6.0, 7.0, 8.0, 9.0, 10.0, 20.0]
        );
        // Between two whole multiples: spread over the span.
        assert_eq!(log_ticks(&(1.08..1.69)), vec![1.1, 1.3, 1.4, 1.6]);
        assert_eq!(log_ticks(&(108.0..169.0)), vec![110.0, 130.0, 140.0, 160.0]);
        // 61 powers of ten: every fourth.
        let many = log_ticks(&(1e-30..1e30));
        assert_eq!((many.len(), many[0], many[1]), (15, 1e-28, 1e-24));
        assert_eq!(power_of_ten(2, -6), 2e-6);
        // Plain labels where they are short, powers of ten for all where one would not be.
        let plain = log_tick_labeller(&[0.001, 0.01, 1000.0]);
        assert_eq!(
            (plain(&0.001), plain(&1000.0)),
            ("0.001".to_owned(), "1000".to_owned())
        );
        let powers = log_tick_labeller(&[1e-6, 1e-5, 1e-4]);
        assert_eq!(
            (powers(&1e-6), powers(&1e-4)),
            ("1e-6".to_owned(), "1e-4".to_owned())
        );
    }

    #[test]
    fn a_log_axis_refuses_values_it_cannot_show() {
        let chart =
            || LineChart::new("t", "x", "y").series(Series::new("s", vec![(0.0, 1.0), (1.0, 2.0)]));
        let error = chart().log_x().to_svg().unwrap_err();
        assert!(
            error.to_string().contains("x = 0 on a log x axis"),
            "{error}"
        );
        let error = chart().y_min(0.0).log_y().to_svg().unwrap_err();
        assert!(
            error.to_string().contains("y = 0 on a log y axis"),
            "{error}"
        );
        let error = LineChart::new("t", "x", "y")
            .series(Series::new("s", vec![(1.0, 1.0), (2.0, 2.0)]))
            .x_ticks(XTicks::Integers)
            .log_x()
            .to_svg()
            .unwrap_err();
        assert!(error.to_string().contains("automatic ticks"), "{error}");
        // A linear x with a log y draws.
        assert_svg(&chart().log_y().to_svg().unwrap());
    }

    #[test]
    fn charts_are_deterministic() {
        let draw = || grouped_bar_chart("t", &["a", "b"], &[("s", vec![1.0, 2.0])], "y").unwrap();
        assert_eq!(draw(), draw());
    }
}
