//! A small figure model (stacked line panels sharing the x axis, grouped bar charts) and its
//! rendering to SVG and PNG with plotters. Text uses the bundled DejaVu Sans.

use std::error::Error;
use std::path::{Path, PathBuf};
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::ReportError;

/// The font family every text element uses (registered from the bundled TTF).
pub(crate) const FONT: &str = "sans-serif";
static FONT_BYTES: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

type DrawResult = Result<(), Box<dyn Error>>;

/// Registers the bundled font under [`FONT`] (once per process).
pub(crate) fn register_font() {
    REGISTER.call_once(|| {
        // The bundled file is a valid TTF; a failure would show as missing text, not a crash.
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES);
    });
}

/// Colours of the valve modes and of the annotations.
pub(crate) mod colors {
    use plotters::style::RGBColor;
    pub const SOFT: RGBColor = RGBColor(31, 119, 180);
    pub const HARD: RGBColor = RGBColor(70, 70, 70);
    pub const BASIC: RGBColor = RGBColor(255, 127, 14);
    pub const PAPER: RGBColor = RGBColor(44, 160, 44);
    pub const MULTICHAMBER: RGBColor = RGBColor(214, 39, 40);
    pub const THRESHOLD: RGBColor = RGBColor(148, 103, 189);
    pub const SECONDARY: RGBColor = RGBColor(140, 86, 75);
    pub const CLOSE: RGBColor = RGBColor(23, 190, 207);
    pub const OPEN: RGBColor = RGBColor(188, 189, 34);
}

/// One polyline.
#[derive(Debug, Clone)]
pub(crate) struct Line {
    pub name: Option<String>,
    pub color: RGBColor,
    pub width: u32,
    pub dashed: bool,
    pub points: Vec<(f64, f64)>,
}

impl Line {
    pub fn new(name: impl Into<String>, color: RGBColor, points: Vec<(f64, f64)>) -> Self {
        Self {
            name: Some(name.into()),
            color,
            width: 2,
            dashed: false,
            points,
        }
    }

    pub fn dashed(mut self) -> Self {
        self.dashed = true;
        self
    }

    pub fn width(mut self, width: u32) -> Self {
        self.width = width;
        self
    }
}

/// Marker shapes.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Shape {
    Circle,
    Triangle,
}

/// A set of markers.
#[derive(Debug, Clone)]
pub(crate) struct Markers {
    pub name: String,
    pub color: RGBColor,
    pub shape: Shape,
    pub points: Vec<(f64, f64)>,
}

/// One panel of a stack: its y axis, lines and markers.
#[derive(Debug, Clone)]
pub(crate) struct Panel {
    pub y_desc: String,
    pub lines: Vec<Line>,
    pub markers: Vec<Markers>,
    pub legend: SeriesLabelPosition,
}

impl Panel {
    pub fn new(y_desc: impl Into<String>) -> Self {
        Self {
            y_desc: y_desc.into(),
            lines: Vec::new(),
            markers: Vec::new(),
            legend: SeriesLabelPosition::UpperRight,
        }
    }

    fn y_range(&self) -> (f64, f64) {
        let ys = self
            .lines
            .iter()
            .flat_map(|l| l.points.iter())
            .chain(self.markers.iter().flat_map(|m| m.points.iter()))
            .map(|p| p.1);
        padded(ys, 0.08)
    }
}

/// Panels stacked vertically, sharing the x axis (labelled on the bottom panel only).
#[derive(Debug, Clone)]
pub(crate) struct Stack {
    pub title: String,
    pub x_desc: String,
    pub panels: Vec<Panel>,
    pub size: (u32, u32),
}

/// A grouped bar chart with an optional horizontal reference line.
#[derive(Debug, Clone)]
pub(crate) struct Bars {
    pub title: String,
    pub y_desc: String,
    pub groups: Vec<String>,
    /// (name, colour, one value per group).
    pub series: Vec<(String, RGBColor, Vec<Option<f64>>)>,
    pub reference: Option<(f64, String)>,
    pub size: (u32, u32),
}

/// Something that draws itself on any plotters backend.
pub(crate) trait Figure {
    fn size(&self) -> (u32, u32);
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static;
}

/// Writes `dir/stem.svg` and `dir/stem.png`; returns both paths.
pub(crate) fn save(
    figure: &impl Figure,
    dir: &Path,
    stem: &str,
) -> Result<Vec<PathBuf>, ReportError> {
    register_font();
    let svg = dir.join(format!("{stem}.svg"));
    let png = dir.join(format!("{stem}.png"));
    let plot_err = |path: &Path, e: Box<dyn Error>| ReportError::Plot {
        path: path.to_owned(),
        message: e.to_string(),
    };
    {
        let root = SVGBackend::new(&svg, figure.size()).into_drawing_area();
        figure
            .draw(&root)
            .and_then(|()| root.present().map_err(Into::into))
            .map_err(|e| plot_err(&svg, e))?;
    }
    {
        let root = BitMapBackend::new(&png, figure.size()).into_drawing_area();
        figure
            .draw(&root)
            .and_then(|()| root.present().map_err(Into::into))
            .map_err(|e| plot_err(&png, e))?;
    }
    Ok(vec![png, svg])
}

/// (min, max) of `values`, widened by `pad` of the span on each side (a unit span if empty or
/// flat).
fn padded(values: impl Iterator<Item = f64>, pad: f64) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let span = hi - lo;
    if span <= 1e-12 * lo.abs().max(1.0) {
        let d = lo.abs().max(1.0) * 0.1;
        return (lo - d, hi + d);
    }
    (lo - pad * span, hi + pad * span)
}

impl Figure for Stack {
    fn size(&self) -> (u32, u32) {
        self.size
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        root.fill(&WHITE)?;
        let body = root.titled(&self.title, (FONT, 24))?;
        let xs = self
            .panels
            .iter()
            .flat_map(|p| p.lines.iter().flat_map(|l| l.points.iter()))
            .map(|p| p.0);
        let marker_xs = self
            .panels
            .iter()
            .flat_map(|p| p.markers.iter().flat_map(|m| m.points.iter()))
            .map(|p| p.0);
        // Lines span their x range; markers alone (a scatter) get room around them.
        let has_markers = self.panels.iter().any(|p| !p.markers.is_empty());
        let (x0, x1) = padded(xs.chain(marker_xs), if has_markers { 0.06 } else { 0.0 });
        let n = self.panels.len();
        let heights: Vec<i32> = {
            // The bottom panel also holds the x labels: give it that much more height.
            let (_, h) = body.dim_in_pixel();
            let label = 50_i32;
            let each = (i32::try_from(h).unwrap_or(i32::MAX) - label) / n.max(1) as i32;
            (0..n)
                .map(|i| if i + 1 == n { each + label } else { each })
                .collect()
        };
        let mut rest = body;
        for (i, panel) in self.panels.iter().enumerate() {
            let last = i + 1 == n;
            let (area, below) = if last {
                (rest.clone(), rest.clone())
            } else {
                rest.split_vertically(heights[i])
            };
            rest = below;
            let (y0, y1) = panel.y_range();
            let mut chart = ChartBuilder::on(&area)
                .margin_left(10)
                .margin_right(25)
                .margin_top(10)
                .margin_bottom(if last { 5 } else { 0 })
                .x_label_area_size(if last { 50 } else { 0 })
                .y_label_area_size(85)
                .build_cartesian_2d(x0..x1, y0..y1)?;
            let blank = |_: &f64| String::new();
            let mut mesh = chart.configure_mesh();
            mesh.y_desc(&panel.y_desc)
                .label_style((FONT, 15))
                .axis_desc_style((FONT, 17))
                .light_line_style(RGBColor(235, 235, 235))
                .y_labels(6);
            if last {
                mesh.x_desc(&self.x_desc);
            } else {
                mesh.x_label_formatter(&blank);
            }
            mesh.draw()?;
            let mut labelled = false;
            for line in &panel.lines {
                let style = ShapeStyle {
                    color: line.color.to_rgba(),
                    filled: false,
                    stroke_width: line.width,
                };
                let anno = if line.dashed {
                    chart.draw_series(DashedLineSeries::new(
                        line.points.iter().copied(),
                        10,
                        6,
                        style,
                    ))?
                } else {
                    chart.draw_series(LineSeries::new(line.points.iter().copied(), style))?
                };
                if let Some(name) = &line.name {
                    labelled = true;
                    anno.label(name.as_str())
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], style));
                }
            }
            for m in &panel.markers {
                let style = m.color.filled();
                let edge = BLACK.stroke_width(1);
                labelled = true;
                match m.shape {
                    Shape::Circle => {
                        chart
                            .draw_series(m.points.iter().map(|&c| Circle::new(c, 6, style)))?
                            .label(m.name.as_str())
                            .legend(move |(x, y)| Circle::new((x + 12, y), 6, style));
                        chart.draw_series(m.points.iter().map(|&c| Circle::new(c, 6, edge)))?;
                    }
                    Shape::Triangle => {
                        chart
                            .draw_series(
                                m.points.iter().map(|&c| TriangleMarker::new(c, 8, style)),
                            )?
                            .label(m.name.as_str())
                            .legend(move |(x, y)| TriangleMarker::new((x + 12, y), 8, style));
                    }
                }
            }
            if labelled {
                chart
                    .configure_series_labels()
                    .position(panel.legend.clone())
                    .background_style(WHITE.mix(0.85))
                    .border_style(RGBColor(160, 160, 160))
                    .label_font((FONT, 16))
                    .margin(8)
                    .draw()?;
            }
        }
        Ok(())
    }
}

impl Figure for Bars {
    fn size(&self) -> (u32, u32) {
        self.size
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        root.fill(&WHITE)?;
        let body = root.titled(&self.title, (FONT, 24))?;
        let groups = self.groups.len().max(1);
        let top = self
            .series
            .iter()
            .flat_map(|s| s.2.iter().flatten().copied())
            .chain(self.reference.iter().map(|r| r.0))
            .filter(|v| v.is_finite())
            .fold(0.0_f64, f64::max);
        let y1 = if top > 0.0 { top * 1.18 } else { 1.0 };
        // Group names are drawn inside the plot, below the zero line.
        let y0 = -0.07 * y1;
        let mut chart = ChartBuilder::on(&body)
            .margin(15)
            .x_label_area_size(10)
            .y_label_area_size(80)
            .build_cartesian_2d(0.0..groups as f64, y0..y1)?;
        let blank = |_: &f64| String::new();
        chart
            .configure_mesh()
            .disable_x_mesh()
            .y_desc(&self.y_desc)
            .x_label_formatter(&blank)
            .x_labels(0)
            .label_style((FONT, 16))
            .axis_desc_style((FONT, 17))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()?;
        let name_font =
            TextStyle::from((FONT, 17).into_font()).pos(Pos::new(HPos::Center, VPos::Center));
        chart.draw_series(self.groups.iter().enumerate().map(|(g, name)| {
            Text::new(name.clone(), (g as f64 + 0.5, y0 / 2.0), name_font.clone())
        }))?;
        chart.draw_series(LineSeries::new(
            [(0.0, 0.0), (groups as f64, 0.0)],
            BLACK.stroke_width(1),
        ))?;
        // The reference first: the bars cover it.
        if let Some((value, name)) = &self.reference {
            let style = BLACK.stroke_width(2);
            chart
                .draw_series(DashedLineSeries::new(
                    [(0.0, *value), (groups as f64, *value)],
                    10,
                    6,
                    style,
                ))?
                .label(name.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], style));
        }
        let k = self.series.len().max(1) as f64;
        let width = 0.8 / k;
        let value_font =
            TextStyle::from((FONT, 14).into_font()).pos(Pos::new(HPos::Center, VPos::Bottom));
        for (s, (name, color, values)) in self.series.iter().enumerate() {
            let color = *color;
            let bars: Vec<(f64, f64, f64)> = values
                .iter()
                .enumerate()
                .filter_map(|(g, v)| {
                    v.map(|v| {
                        let x0 = g as f64 + 0.1 + s as f64 * width;
                        (x0, x0 + width * 0.9, v)
                    })
                })
                .collect();
            chart
                .draw_series(
                    bars.iter()
                        .map(|&(a, b, v)| Rectangle::new([(a, 0.0), (b, v)], color.filled())),
                )?
                .label(name.as_str())
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 6), (x + 18, y + 6)], color.filled())
                });
            chart.draw_series(bars.iter().map(|&(a, b, v)| {
                Text::new(format!("{v:.2}"), ((a + b) / 2.0, v), value_font.clone())
            }))?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(160, 160, 160))
            .label_font((FONT, 15))
            .margin(8)
            .draw()?;
        Ok(())
    }
}

/// At most about `max_points` points of `points` (sorted by x), keeping each bucket's minimum and
/// maximum so that short peaks survive.
pub(crate) fn thin(points: Vec<(f64, f64)>, max_points: usize) -> Vec<(f64, f64)> {
    let buckets = (max_points / 2).max(1);
    if points.len() <= max_points {
        return points;
    }
    let size = points.len().div_ceil(buckets);
    let mut out = Vec::with_capacity(2 * buckets + 1);
    for chunk in points.chunks(size) {
        let (mut lo, mut hi) = (0, 0);
        for (i, p) in chunk.iter().enumerate() {
            if p.1 < chunk[lo].1 {
                lo = i;
            }
            if p.1 > chunk[hi].1 {
                hi = i;
            }
        }
        let (a, b) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        out.push(chunk[a]);
        if b != a {
            out.push(chunk[b]);
        }
    }
    out
}
