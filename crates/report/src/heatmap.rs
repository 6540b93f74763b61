//! Heatmaps of a suite: scenarios by valve strategies, one normalized metric per cell.
//!
//! Each cell holds a metric normalized by a reference (1.0 = as good as the reference, below
//! 1 better). The colour scale diverges in log2 around 1.0: white at 1.0, greener towards 0.5
//! (better), redder towards 2.0 (worse), saturated beyond (a ratio of 0.25 looks like 0.5).
//! Missing values are grey and labelled "–". Like every figure of this crate the map is
//! written as SVG and PNG, with text in the bundled DejaVu Sans.
//!
//! ```no_run
//! use std::path::Path;
//! use airride_report::heatmap::{Heatmap, write_heatmap};
//! let rows = vec!["paper-chicane".to_owned(), "paper-braking".to_owned()];
//! let columns = vec!["basic".to_owned(), "multichamber".to_owned()];
//! let values = vec![vec![Some(0.92), Some(0.71)], vec![Some(1.30), None]];
//! let map = Heatmap {
//!     title: "handling suite",
//!     metric: "J_roll / J_roll(hard)",
//!     rows: &rows,
//!     columns: &columns,
//!     values: &values,
//! };
//! write_heatmap(&map, Path::new("out/heatmap.png"), Path::new("out/heatmap.svg"))?;
//! # Ok::<(), airride_report::ReportError>(())
//! ```

use std::error::Error;
use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::ReportError;

use crate::plot::{FONT, register_font};

/// Colour of a cell at 1.0 (as good as the reference).
pub const NEUTRAL: RGBColor = RGBColor(255, 255, 255);
/// Colour of a cell at or below [`LOW_CLAMP`] (better than the reference).
pub const BETTER: RGBColor = RGBColor(26, 152, 80);
/// Colour of a cell at or above [`HIGH_CLAMP`] (worse than the reference).
pub const WORSE: RGBColor = RGBColor(215, 48, 39);
/// Colour of a cell without a value (missing, not a number, or negative).
pub const MISSING: RGBColor = RGBColor(210, 210, 210);
/// The normalized value at which the green end saturates.
pub const LOW_CLAMP: f64 = 0.5;
/// The normalized value at which the red end saturates.
pub const HIGH_CLAMP: f64 = 2.0;

/// A heatmap: one normalized metric for every scenario (row) and strategy (column).
#[derive(Debug, Clone, Copy)]
pub struct Heatmap<'a> {
    /// The figure's title.
    pub title: &'a str,
    /// What the cells hold, shown under the title (e.g. `J_roll / J_roll(hard)`).
    pub metric: &'a str,
    /// Row labels: the scenarios, top to bottom.
    pub rows: &'a [String],
    /// Column labels: the strategies, left to right.
    pub columns: &'a [String],
    /// `rows.len()` rows of `columns.len()` values each: the metric normalized by its
    /// reference (1.0 = reference), `None` where there is none (a failed run, say).
    pub values: &'a [Vec<Option<f64>>],
}

/// Position of a normalized value on the colour scale: `log2(value)` clamped to [−1, 1]
/// (−1 at [`LOW_CLAMP`] and below, 0 at 1.0, +1 at [`HIGH_CLAMP`] and above; 0 maps to −1).
/// `None` for a missing, NaN or negative value.
#[must_use]
pub fn scale_position(value: Option<f64>) -> Option<f64> {
    let v = value?;
    if v.is_nan() || v < 0.0 {
        return None;
    }
    // log2(0) = −inf and log2(+inf) = +inf clamp to the ends.
    Some(v.log2().clamp(LOW_CLAMP.log2(), HIGH_CLAMP.log2()))
}

/// The colour of a cell: [`NEUTRAL`] (white) at 1.0, blending linearly to [`BETTER`] (green)
/// at [`LOW_CLAMP`] and to [`WORSE`] (red) at [`HIGH_CLAMP`] by the [`scale_position`], so
/// that values the same factor away from 1.0 on either side are equally saturated.
/// [`MISSING`] (grey) where there is no position.
#[must_use]
pub fn cell_color(value: Option<f64>) -> RGBColor {
    match scale_position(value) {
        None => MISSING,
        Some(t) if t < 0.0 => blend(NEUTRAL, BETTER, -t),
        Some(t) => blend(NEUTRAL, WORSE, t),
    }
}

/// `from` moved the fraction `t` ∈ [0, 1] of the way to `to`, per channel.
fn blend(from: RGBColor, to: RGBColor, t: f64) -> RGBColor {
    let mix = |a: u8, b: u8| {
        let v = f64::from(a) + (f64::from(b) - f64::from(a)) * t;
        // Within [0, 255] since t is.
        v.round().clamp(0.0, 255.0) as u8
    };
    RGBColor(mix(from.0, to.0), mix(from.1, to.1), mix(from.2, to.2))
}

/// A cell's text: the value with two decimals, or "–" when there is none (or it is not
/// finite).
#[must_use]
pub fn cell_text(value: Option<f64>) -> String {
    match value {
        Some(v) if v.is_finite() => format!("{v:.2}"),
        _ => "–".to_owned(),
    }
}

/// Outer margin [px].
const PAD: i32 = 20;
/// Height of the title and metric lines [px].
const TITLE_H: i32 = 64;
/// Height of the column-label band [px].
const HEADER_H: i32 = 34;
/// Height of a row of cells [px].
const CELL_H: i32 = 34;
/// Narrowest cell [px].
const MIN_CELL_W: i32 = 84;
/// Width per character of a 16 px label (DejaVu Sans averages about 0.55 em) [px].
const CHAR_W: i32 = 9;
/// Gap between the cells and the legend [px].
const LEGEND_GAP: i32 = 30;
/// Width of the legend's colour bar [px].
const LEGEND_BAR_W: i32 = 22;
/// Room for the legend's tick labels [px].
const LEGEND_LABEL_W: i32 = 120;
/// Shortest legend bar [px].
const MIN_LEGEND_H: i32 = 170;
/// Label font size [px].
const LABEL_SIZE: f64 = 16.0;

/// Where everything goes, in pixels.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Layout {
    /// Left edge of the first column of cells.
    grid_x: i32,
    /// Top edge of the first row of cells.
    grid_y: i32,
    cell_w: i32,
    rows: i32,
    columns: i32,
    /// Left edge of the legend bar.
    legend_x: i32,
    /// Height of the legend bar (its top is `grid_y`).
    legend_h: i32,
    width: i32,
    height: i32,
}

/// Width of `text` in 16 px DejaVu Sans, estimated from its length [px].
fn text_width(text: &str) -> i32 {
    i32::try_from(text.chars().count())
        .unwrap_or(i32::MAX / CHAR_W)
        .saturating_mul(CHAR_W)
}

impl Layout {
    fn of(map: &Heatmap) -> Self {
        let widest = |labels: &[String]| labels.iter().map(|l| text_width(l)).max().unwrap_or(0);
        let row_label_w = widest(map.rows).max(60) + 16;
        let cell_w = (widest(map.columns) + 16).max(MIN_CELL_W);
        let rows = i32::try_from(map.rows.len()).unwrap_or(i32::MAX / CELL_H);
        let columns = i32::try_from(map.columns.len()).unwrap_or(i32::MAX / cell_w);
        let grid_x = PAD + row_label_w;
        let grid_y = PAD + TITLE_H + HEADER_H;
        let grid_w = columns.saturating_mul(cell_w);
        let grid_h = rows.saturating_mul(CELL_H);
        let legend_x = grid_x + grid_w + LEGEND_GAP;
        let legend_h = grid_h.max(MIN_LEGEND_H);
        // The title must fit too.
        let content_w = (legend_x + LEGEND_BAR_W + LEGEND_LABEL_W + PAD)
            .max(PAD + text_width(map.title) * 3 / 2 + PAD)
            .max(PAD + text_width(map.metric) + PAD);
        Self {
            grid_x,
            grid_y,
            cell_w,
            rows,
            columns,
            legend_x,
            legend_h,
            width: content_w,
            height: grid_y + legend_h + PAD,
        }
    }
}

impl Heatmap<'_> {
    /// The figure's size in pixels (width, height), the same for the SVG and the PNG: it
    /// grows with the number of rows and columns and the length of their labels.
    #[must_use]
    pub fn size(&self) -> (u32, u32) {
        let l = Layout::of(self);
        (l.width.unsigned_abs(), l.height.unsigned_abs())
    }

    /// The first problem with the shape of `values`, if any.
    fn shape_problem(&self) -> Option<String> {
        if self.values.len() != self.rows.len() {
            return Some(format!(
                "{} rows of values for {} row labels",
                self.values.len(),
                self.rows.len()
            ));
        }
        self.values.iter().enumerate().find_map(|(i, row)| {
            (row.len() != self.columns.len()).then(|| {
                format!(
                    "row {i} ({}) has {} values for {} columns",
                    self.rows[i],
                    row.len(),
                    self.columns.len()
                )
            })
        })
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), Box<dyn Error>>
    where
        DB::ErrorType: 'static,
    {
        let l = Layout::of(self);
        root.fill(&WHITE)?;
        let font = |size: f64, h: HPos, v: VPos| {
            TextStyle::from((FONT, size).into_font()).pos(Pos::new(h, v))
        };
        root.draw_text(self.title, &font(24.0, HPos::Left, VPos::Top), (PAD, PAD))?;
        root.draw_text(
            &format!(
                "{} (1.00 = reference; green better, red worse)",
                self.metric
            ),
            &font(15.0, HPos::Left, VPos::Top).color(&RGBColor(90, 90, 90)),
            (PAD, PAD + 34),
        )?;
        // Column labels on top, row labels on the left.
        let header = font(LABEL_SIZE, HPos::Center, VPos::Bottom);
        for (c, name) in self.columns.iter().enumerate() {
            let x = l.grid_x + c as i32 * l.cell_w + l.cell_w / 2;
            root.draw_text(name, &header, (x, l.grid_y - 8))?;
        }
        let row_font = font(LABEL_SIZE, HPos::Right, VPos::Center);
        for (r, name) in self.rows.iter().enumerate() {
            let y = l.grid_y + r as i32 * CELL_H + CELL_H / 2;
            root.draw_text(name, &row_font, (l.grid_x - 10, y))?;
        }
        // The cells: colour, then value, a thin white grid between them.
        for (r, row) in self.values.iter().enumerate() {
            for (c, &value) in row.iter().enumerate() {
                let x0 = l.grid_x + c as i32 * l.cell_w;
                let y0 = l.grid_y + r as i32 * CELL_H;
                root.draw(&Rectangle::new(
                    [(x0, y0), (x0 + l.cell_w, y0 + CELL_H)],
                    cell_color(value).filled(),
                ))?;
                root.draw(&Rectangle::new(
                    [(x0, y0), (x0 + l.cell_w, y0 + CELL_H)],
                    WHITE.stroke_width(1),
                ))?;
                // White text where the colour is dark.
                let dark = scale_position(value).is_some_and(|t| t.abs() > 0.75);
                let ink = if dark { WHITE } else { BLACK };
                root.draw_text(
                    &cell_text(value),
                    &font(LABEL_SIZE, HPos::Center, VPos::Center).color(&ink),
                    (x0 + l.cell_w / 2, y0 + CELL_H / 2),
                )?;
            }
        }
        self.draw_legend(root, &l)?;
        Ok(())
    }

    /// The colour bar: [`HIGH_CLAMP`] at the top, [`LOW_CLAMP`] at the bottom, log2 scale.
    fn draw_legend<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        l: &Layout,
    ) -> Result<(), Box<dyn Error>>
    where
        DB::ErrorType: 'static,
    {
        let (x0, x1) = (l.legend_x, l.legend_x + LEGEND_BAR_W);
        let (top, h) = (l.grid_y, l.legend_h);
        // Scale position of a pixel row: +1 at the top, −1 at the bottom.
        let position = |y: i32| 1.0 - 2.0 * f64::from(y - top) / f64::from(h.max(1));
        for y in top..top + h {
            let t = position(y) - 1.0 / f64::from(h.max(1));
            let value = 2f64.powf(t);
            root.draw(&Rectangle::new(
                [(x0, y), (x1, y + 1)],
                cell_color(Some(value)).filled(),
            ))?;
        }
        root.draw(&Rectangle::new(
            [(x0, top), (x1, top + h)],
            RGBColor(120, 120, 120).stroke_width(1),
        ))?;
        let tick =
            TextStyle::from((FONT, 14.0).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
        let ticks = [
            (HIGH_CLAMP, format!("≥ {HIGH_CLAMP:.1} worse")),
            (2f64.sqrt(), format!("{:.2}", 2f64.sqrt())),
            (1.0, "1.00".to_owned()),
            (0.5f64.sqrt(), format!("{:.2}", 0.5f64.sqrt())),
            (LOW_CLAMP, format!("≤ {LOW_CLAMP:.1} better")),
        ];
        for (value, text) in ticks {
            let y = top + ((1.0 - value.log2()) / 2.0 * f64::from(h)).round() as i32;
            root.draw(&PathElement::new(
                vec![(x1, y), (x1 + 5, y)],
                BLACK.stroke_width(1),
            ))?;
            root.draw_text(&text, &tick, (x1 + 8, y))?;
        }
        Ok(())
    }
}

/// Writes `map` as a PNG at `png` and an SVG at `svg` (their directories must exist), both
/// [`Heatmap::size`] pixels.
///
/// # Errors
///
/// [`ReportError::Plot`] naming the file when `values` is not `rows` × `columns` or a figure
/// cannot be drawn or written.
pub fn write_heatmap(map: &Heatmap, png: &Path, svg: &Path) -> Result<(), ReportError> {
    let plot_err = |path: &Path, message: String| ReportError::Plot {
        path: path.to_owned(),
        message,
    };
    if let Some(problem) = map.shape_problem() {
        return Err(plot_err(png, problem));
    }
    register_font();
    let size = map.size();
    {
        let root = SVGBackend::new(svg, size).into_drawing_area();
        map.draw(&root)
            .and_then(|()| root.present().map_err(Into::into))
            .map_err(|e| plot_err(svg, e.to_string()))?;
    }
    {
        let root = BitMapBackend::new(png, size).into_drawing_area();
        map.draw(&root)
            .and_then(|()| root.present().map_err(Into::into))
            .map_err(|e| plot_err(png, e.to_string()))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance of a colour from white, per channel summed.
    fn from_white(c: RGBColor) -> u32 {
        [c.0, c.1, c.2].iter().map(|&v| 255 - u32::from(v)).sum()
    }

    #[test]
    fn one_is_white_and_the_clamps_are_the_ends() {
        assert_eq!(cell_color(Some(1.0)), NEUTRAL);
        assert_eq!(cell_color(Some(0.5)), BETTER);
        assert_eq!(cell_color(Some(2.0)), WORSE);
        // Beyond the clamps: as saturated as the clamps.
        assert_eq!(cell_color(Some(0.1)), BETTER);
        assert_eq!(cell_color(Some(0.0)), BETTER);
        assert_eq!(cell_color(Some(10.0)), WORSE);
        assert_eq!(cell_color(Some(f64::INFINITY)), WORSE);
        // Green below, red above.
        let (g, r) = (cell_color(Some(0.8)), cell_color(Some(1.25)));
        assert!(g.1 > g.0 && g.1 > g.2, "{g:?}");
        assert!(r.0 > r.1 && r.0 > r.2, "{r:?}");
    }

    #[test]
    fn the_scale_is_symmetric_in_log2() {
        assert_eq!(scale_position(Some(1.0)), Some(0.0));
        assert_eq!(scale_position(Some(0.5)), Some(-1.0));
        assert_eq!(scale_position(Some(2.0)), Some(1.0));
        for k in [1.1, 2f64.sqrt(), 1.7] {
            let (lo, hi) = (
                scale_position(Some(1.0 / k)).unwrap(),
                scale_position(Some(k)).unwrap(),
            );
            assert!((lo + hi).abs() < 1e-12, "{k}: {lo} vs {hi}");
            assert!(lo < 0.0 && hi > 0.0);
        }
        // Halfway in log2 is halfway in colour, on both sides.
        let half =
            |c: RGBColor, end: RGBColor| f64::from(from_white(c)) / f64::from(from_white(end));
        let g = half(cell_color(Some(0.5f64.sqrt())), BETTER);
        let r = half(cell_color(Some(2f64.sqrt())), WORSE);
        assert!((g - 0.5).abs() < 0.01 && (r - 0.5).abs() < 0.01, "{g} {r}");
        // Monotone saturation away from 1.0.
        let s = |v: f64| from_white(cell_color(Some(v)));
        assert!(s(0.9) < s(0.7) && s(0.7) < s(0.55));
        assert!(s(1.1) < s(1.4) && s(1.4) < s(1.9));
    }

    #[test]
    fn missing_values_are_grey_dashes() {
        for v in [None, Some(f64::NAN), Some(-0.5)] {
            assert_eq!(scale_position(v), None, "{v:?}");
            assert_eq!(cell_color(v), MISSING, "{v:?}");
        }
        assert_eq!(cell_text(None), "–");
        assert_eq!(cell_text(Some(f64::NAN)), "–");
        assert_eq!(cell_text(Some(0.876)), "0.88");
        assert_eq!(cell_text(Some(1.0)), "1.00");
    }

    fn labels(names: &[&str]) -> Vec<String> {
        names.iter().map(|&s| s.to_owned()).collect()
    }

    #[test]
    fn a_bad_shape_is_refused_naming_the_file() {
        let rows = labels(&["a", "b"]);
        let columns = labels(&["x"]);
        let values = vec![vec![Some(1.0)], vec![Some(1.0), Some(2.0)]];
        let map = Heatmap {
            title: "t",
            metric: "m",
            rows: &rows,
            columns: &columns,
            values: &values,
        };
        let dir = scratch("shape");
        let (png, svg) = (dir.join("h.png"), dir.join("h.svg"));
        let e = write_heatmap(&map, &png, &svg).unwrap_err();
        let text = e.to_string();
        assert!(
            text.contains("h.png") && text.contains("row 1 (b)"),
            "{text}"
        );
        assert!(!png.exists() && !svg.exists());
        let _ = std::fs::remove_dir_all(&dir);
    }

    /// A fresh directory under the system temporary folder, named for this process.
    fn scratch(name: &str) -> std::path::PathBuf {
        let dir =
            std::env::temp_dir().join(format!("airride-heatmap-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn a_three_by_two_map_writes_both_figures() {
        let rows = labels(&["paper-chicane", "sine-dwell-low", "iso3888-2-lane-change"]);
        let columns = labels(&["basic", "multichamber"]);
        let values = vec![
            vec![Some(0.85), Some(0.5)],
            vec![Some(1.0), None],
            vec![Some(1.237), Some(3.0)],
        ];
        let map = Heatmap {
            title: "handling: roll",
            metric: "J_roll / J_roll(hard)",
            rows: &rows,
            columns: &columns,
            values: &values,
        };
        let dir = scratch("3x2");
        let (png, svg) = (dir.join("map.png"), dir.join("map.svg"));
        write_heatmap(&map, &png, &svg).unwrap();

        // The size follows the layout: past the legend's height, one more row is one cell
        // taller, and a longer column label widens every column.
        let (w, h) = map.size();
        let names: Vec<String> = (0..8).map(|i| format!("scenario-{i}")).collect();
        let grid: Vec<Vec<Option<f64>>> = vec![vec![Some(1.0); 2]; 8];
        let tall = |n: usize| Heatmap {
            rows: &names[..n],
            values: &grid[..n],
            ..map
        };
        assert_eq!(tall(8).size().1, tall(7).size().1 + CELL_H.unsigned_abs());
        assert_eq!(tall(1).size().1, h, "short maps are as tall as the legend");
        let wide_columns = labels(&["basic", "multichamber-early-inversion"]);
        let wide = Heatmap {
            columns: &wide_columns,
            ..map
        };
        assert!(wide.size().0 > w);
        let l = Layout::of(&map);
        assert_eq!((l.rows, l.columns), (3, 2));
        assert!(w > 2 * l.cell_w.unsigned_abs() && h > 3 * CELL_H.unsigned_abs());

        let image = png::decode(&std::fs::read(&png).unwrap());
        assert_eq!((image.width, image.height), (w, h));
        // Each cell's colour, sampled inside its corner (away from the text and the grid).
        for (r, row) in values.iter().enumerate() {
            for (c, &value) in row.iter().enumerate() {
                let x = l.grid_x + c as i32 * l.cell_w + 4;
                let y = l.grid_y + r as i32 * CELL_H + 4;
                let want = cell_color(value);
                assert_eq!(
                    image.pixel(x.unsigned_abs(), y.unsigned_abs()),
                    [want.0, want.1, want.2],
                    "cell ({r}, {c})"
                );
            }
        }
        // The margin is white.
        assert_eq!(image.pixel(1, h - 2), [255, 255, 255]);

        let text = std::fs::read_to_string(&svg).unwrap();
        assert!(
            text.contains(&format!(r#"width="{w}" height="{h}""#)),
            "SVG size"
        );
        let texts = svg_texts(&text);
        for label in rows.iter().chain(&columns) {
            assert!(texts.contains(label), "SVG lacks label {label}: {texts:?}");
        }
        for cell in ["0.85", "0.50", "1.00", "–", "1.24", "3.00"] {
            assert!(
                texts.iter().any(|t| t == cell),
                "SVG lacks cell {cell}: {texts:?}"
            );
        }
        assert_eq!(
            texts.iter().filter(|t| *t == "–").count(),
            1,
            "one missing cell"
        );
        assert!(texts.iter().any(|t| t == "handling: roll"));
        let _ = std::fs::remove_dir_all(&dir);
    }

    /// The content of every `<text>` element of an SVG, trimmed and unescaped.
    fn svg_texts(svg: &str) -> Vec<String> {
        svg.split("<text")
            .skip(1)
            .filter_map(|part| {
                let body = &part[part.find('>')? + 1..part.find("</text>")?];
                Some(
                    body.trim()
                        .replace("&lt;", "<")
                        .replace("&gt;", ">")
                        .replace("&quot;", "\"")
                        .replace("&apos;", "'")
                        .replace("&amp;", "&"),
                )
            })
            .collect()
    }

    /// Just enough of a PNG decoder for the figures plotters writes (8-bit RGB, not
    /// interlaced): the chunks with their CRCs, zlib inflate and the scanline filters.
    mod png {
        pub struct Image {
            pub width: u32,
            pub height: u32,
            rgb: Vec<u8>,
        }

        impl Image {
            pub fn pixel(&self, x: u32, y: u32) -> [u8; 3] {
                let i = 3 * (y as usize * self.width as usize + x as usize);
                [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
            }
        }

        fn crc32(bytes: &[u8]) -> u32 {
            let mut crc = 0xFFFF_FFFF_u32;
            for &b in bytes {
                crc ^= u32::from(b);
                for _ in 0..8 {
                    crc = if crc & 1 == 1 {
                        (crc >> 1) ^ 0xEDB8_8320
                    } else {
                        crc >> 1
                    };
                }
            }
            !crc
        }

        fn be32(b: &[u8]) -> u32 {
            u32::from_be_bytes([b[0], b[1], b[2], b[3]])
        }

        pub fn decode(file: &[u8]) -> Image {
            assert_eq!(&file[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
            let (mut at, mut header, mut data) = (8, None, Vec::new());
            loop {
                let len = be32(&file[at..]) as usize;
                let kind = &file[at + 4..at + 8];
                let body = &file[at + 8..at + 8 + len];
                let crc = be32(&file[at + 8 + len..]);
                assert_eq!(crc, crc32(&file[at + 4..at + 8 + len]), "chunk CRC");
                match kind {
                    b"IHDR" => {
                        header = Some((be32(body), be32(&body[4..]), body[8], body[9], body[12]))
                    }
                    b"IDAT" => data.extend_from_slice(body),
                    b"IEND" => break,
                    _ => {}
                }
                at += 12 + len;
            }
            let (width, height, depth, color, interlace) = header.expect("an IHDR chunk");
            assert_eq!(
                (depth, color, interlace),
                (8, 2, 0),
                "8-bit RGB, not interlaced"
            );
            assert_eq!(data[0] & 0x0F, 8, "zlib deflate");
            let raw = inflate(&data[2..]);
            let stride = 3 * width as usize;
            assert_eq!(raw.len(), height as usize * (stride + 1), "decoded size");
            let mut rgb = vec![0_u8; height as usize * stride];
            for y in 0..height as usize {
                let filter = raw[y * (stride + 1)];
                for i in 0..stride {
                    let x = raw[y * (stride + 1) + 1 + i];
                    let a = if i >= 3 { rgb[y * stride + i - 3] } else { 0 };
                    let b = if y > 0 { rgb[(y - 1) * stride + i] } else { 0 };
                    let c = if y > 0 && i >= 3 {
                        rgb[(y - 1) * stride + i - 3]
                    } else {
                        0
                    };
                    let predicted = match filter {
                        0 => 0,
                        1 => a,
                        2 => b,
                        3 => ((u16::from(a) + u16::from(b)) / 2) as u8,
                        4 => {
                            let p = i16::from(a) + i16::from(b) - i16::from(c);
                            let (pa, pb, pc) = (
                                (p - i16::from(a)).abs(),
                                (p - i16::from(b)).abs(),
                                (p - i16::from(c)).abs(),
                            );
                            if pa <= pb && pa <= pc {
                                a
                            } else if pb <= pc {
                                b
                            } else {
                                c
                            }
                        }
                        f => panic!("unknown filter {f}"),
                    };
                    rgb[y * stride + i] = x.wrapping_add(predicted);
                }
            }
            Image { width, height, rgb }
        }

        /// Bits of a deflate stream, least significant first.
        struct Bits<'a> {
            bytes: &'a [u8],
            at: usize,
        }

        impl Bits<'_> {
            fn bit(&mut self) -> u32 {
                let b = (self.bytes[self.at / 8] >> (self.at % 8)) & 1;
                self.at += 1;
                u32::from(b)
            }
            fn take(&mut self, n: u32) -> u32 {
                (0..n).fold(0, |v, k| v | (self.bit() << k))
            }
        }

        /// A canonical Huffman code: (code length, symbol) sorted by code.
        struct Code {
            counts: [u16; 16],
            symbols: Vec<u16>,
        }

        impl Code {
            fn new(lengths: &[u8]) -> Self {
                let mut counts = [0_u16; 16];
                for &l in lengths {
                    counts[l as usize] += 1;
                }
                counts[0] = 0;
                let mut symbols: Vec<(u8, u16)> = lengths
                    .iter()
                    .enumerate()
                    .filter(|(_, l)| **l > 0)
                    .map(|(s, &l)| (l, s as u16))
                    .collect();
                symbols.sort_unstable();
                Self {
                    counts,
                    symbols: symbols.into_iter().map(|(_, s)| s).collect(),
                }
            }
            fn read(&self, bits: &mut Bits<'_>) -> u16 {
                let (mut code, mut first, mut index) = (0_i32, 0_i32, 0_i32);
                for len in 1..16 {
                    code |= bits.bit() as i32;
                    let count = i32::from(self.counts[len]);
                    if code - first < count {
                        return self.symbols[(index + code - first) as usize];
                    }
                    index += count;
                    first = (first + count) << 1;
                    code <<= 1;
                }
                panic!("bad Huffman code");
            }
        }

        const LEN_BASE: [u16; 29] = [
            3, 4, 5, 6, 7, 8, 9, 10, 11, 13, 15, 17, 19, 23, 27, 31, 35, 43, 51, 59, 67, 83, 99,
            115, 131, 163, 195, 227, 258,
        ];
        const LEN_EXTRA: [u8; 29] = [
            0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0,
        ];
        const DIST_BASE: [u16; 30] = [
            1, 2, 3, 4, 5, 7, 9, 13, 17, 25, 33, 49, 65, 97, 129, 193, 257, 385, 513, 769, 1025,
            1537, 2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577,
        ];
        const DIST_EXTRA: [u8; 30] = [
            0, 0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 6, 6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12,
            12, 13, 13,
        ];

        fn inflate(stream: &[u8]) -> Vec<u8> {
            let mut bits = Bits {
                bytes: stream,
                at: 0,
            };
            let mut out = Vec::new();
            loop {
                let last = bits.bit() == 1;
                match bits.take(2) {
                    0 => {
                        bits.at = bits.at.div_ceil(8) * 8;
                        let len = bits.take(16) as usize;
                        let _nlen = bits.take(16);
                        let start = bits.at / 8;
                        out.extend_from_slice(&stream[start..start + len]);
                        bits.at += 8 * len;
                    }
                    kind @ (1 | 2) => {
                        let (lit, dist) = if kind == 1 {
                            let mut l = [8_u8; 288];
                            l[144..256].fill(9);
                            l[256..280].fill(7);
                            (Code::new(&l), Code::new(&[5; 30]))
                        } else {
                            dynamic_codes(&mut bits)
                        };
                        loop {
                            let sym = lit.read(&mut bits) as usize;
                            match sym {
                                0..=255 => out.push(sym as u8),
                                256 => break,
                                _ => {
                                    let k = sym - 257;
                                    let len = LEN_BASE[k] as usize
                                        + bits.take(u32::from(LEN_EXTRA[k])) as usize;
                                    let d = dist.read(&mut bits) as usize;
                                    let back = DIST_BASE[d] as usize
                                        + bits.take(u32::from(DIST_EXTRA[d])) as usize;
                                    let from = out.len() - back;
                                    for j in 0..len {
                                        out.push(out[from + j]);
                                    }
                                }
                            }
                        }
                    }
                    _ => panic!("reserved deflate block type"),
                }
                if last {
                    return out;
                }
            }
        }

        fn dynamic_codes(bits: &mut Bits<'_>) -> (Code, Code) {
            let hlit = bits.take(5) as usize + 257;
            let hdist = bits.take(5) as usize + 1;
            let hclen = bits.take(4) as usize + 4;
            const ORDER: [usize; 19] = [
                16, 17, 18, 0, 8, 7, 9, 6, 10, 5, 11, 4, 12, 3, 13, 2, 14, 1, 15,
            ];
            let mut cl = [0_u8; 19];
            for &i in ORDER.iter().take(hclen) {
                cl[i] = bits.take(3) as u8;
            }
            let cl = Code::new(&cl);
            let mut lengths = Vec::with_capacity(hlit + hdist);
            while lengths.len() < hlit + hdist {
                match cl.read(bits) {
                    s @ 0..=15 => lengths.push(s as u8),
                    16 => {
                        let prev = *lengths.last().expect("a length to repeat");
                        let n = 3 + bits.take(2) as usize;
                        lengths.extend(std::iter::repeat_n(prev, n));
                    }
                    17 => {
                        let n = 3 + bits.take(3) as usize;
                        lengths.extend(std::iter::repeat_n(0, n));
                    }
                    _ => {
                        let n = 11 + bits.take(7) as usize;
                        lengths.extend(std::iter::repeat_n(0, n));
                    }
                }
            }
            (Code::new(&lengths[..hlit]), Code::new(&lengths[hlit..]))
        }
    }
}
