//! A small, generic line-chart API on plotters: [`Series`] (`series.rs`) of (x, y) points drawn
//! in a [`Panel`] with axis labels, a legend and a line style; [`LineChart`] lays panels out in
//! a grid and writes SVG and PNG. Text uses the embedded DejaVu Sans (`fonts`), so it renders on
//! a bare machine. Used for the paper's Figs. 2–4 (`docs/theory.md` §3) and by any command that
//! wants a plot.

use std::path::{Path, PathBuf};

use plotters::coord::combinators::BindKeyPoints;
use plotters::coord::ranged1d::ValueFormatter;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::{draw_err, PlotError};
use crate::fonts::ensure_fonts;
use crate::series::{LineStyle, Marker, Series, MARKERS, PALETTE};
use crate::ticks::{log_ticks, tick};

/// Where the legend goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Legend {
    /// Outside the plotting area, to its right (never hides a curve).
    #[default]
    Right,
    /// Outside the plotting area, below it, in as many columns as fit (for wide panels with
    /// many long labels).
    Below,
    /// Upper right, inside the plotting area.
    UpperRight,
    /// Upper left.
    UpperLeft,
    /// Lower right.
    LowerRight,
    /// Lower left.
    LowerLeft,
    /// No legend.
    None,
}

/// One set of axes with its curves.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Panel {
    /// Title above the axes (e.g. "(a)").
    pub title: String,
    /// x-axis label, with units.
    pub x_label: String,
    /// y-axis label, with units.
    pub y_label: String,
    /// The curves.
    pub series: Vec<Series>,
    /// x range; `None` fits the data.
    pub x_range: Option<(f64, f64)>,
    /// y range; `None` fits the data (with a margin).
    pub y_range: Option<(f64, f64)>,
    /// Legend position.
    pub legend: Legend,
    /// Logarithmic y axis (points with y ≤ 0 are left out).
    pub log_y: bool,
}

impl Panel {
    /// An empty panel with axis labels.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            ..Default::default()
        }
    }

    /// Adds a series.
    pub fn with(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    /// Fixes the x range.
    pub fn x_range(mut self, lo: f64, hi: f64) -> Self {
        self.x_range = Some((lo, hi));
        self
    }

    /// Fixes the y range.
    pub fn y_range(mut self, lo: f64, hi: f64) -> Self {
        self.y_range = Some((lo, hi));
        self
    }

    /// Makes the y axis logarithmic.
    pub fn log_y(mut self) -> Self {
        self.log_y = true;
        self
    }

    /// Sets the legend position.
    pub fn legend(mut self, legend: Legend) -> Self {
        self.legend = legend;
        self
    }

    fn data_range(&self) -> Result<(Span, Span), PlotError> {
        let pts = self
            .series
            .iter()
            .flat_map(|s| s.points.iter())
            .filter(|(x, y)| x.is_finite() && y.is_finite() && (!self.log_y || *y > 0.0));
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for &(x, y) in pts {
            x0 = x0.min(x);
            x1 = x1.max(x);
            if self.x_range.is_none_or(|(a, b)| x >= a && x <= b) {
                y0 = y0.min(y);
                y1 = y1.max(y);
            }
        }
        let xr = match self.x_range {
            Some(r) => r,
            None if x0 <= x1 => (x0, x1),
            None => {
                return Err(PlotError::InvalidInput(format!(
                    "panel '{}' has no finite points",
                    self.title
                )))
            }
        };
        let yr = match self.y_range {
            Some(r) => r,
            None if y0 <= y1 && self.log_y => (y0 / 1.2, y1 * 1.2),
            None if y0 <= y1 => {
                let pad = 0.05 * (y1 - y0).max(1e-12 * y1.abs().max(1.0));
                (y0 - pad, y1 + pad)
            }
            None if self.log_y => (0.1, 10.0),
            None => (-1.0, 1.0),
        };
        let widen = |(a, b): (f64, f64)| if b > a { (a, b) } else { (a - 0.5, b + 0.5) };
        let yr = if self.log_y {
            if yr.0 > 0.0 && yr.1 > yr.0 {
                yr
            } else {
                return Err(PlotError::InvalidInput(format!(
                    "panel '{}': a logarithmic axis needs 0 < y_min < y_max",
                    self.title
                )));
            }
        } else {
            widen(yr)
        };
        Ok((widen(xr), yr))
    }

    /// Colour, line style and marker of series `i`: its own, or the panel's choice — the
    /// palette's colours in order, dashed once the palette wraps, and a marker cycle in panels
    /// of more than four series — so that ten series never look alike.
    fn look(&self, i: usize) -> (RGBColor, LineStyle, Marker) {
        let s = &self.series[i];
        let color = s.color.unwrap_or(PALETTE[i % PALETTE.len()]);
        let kind = match (s.style, s.color, i >= PALETTE.len()) {
            (LineStyle::Solid, None, true) => LineStyle::Dashed,
            (style, _, _) => style,
        };
        let marker = s.marker.unwrap_or(if self.series.len() > 4 {
            MARKERS[i % MARKERS.len()]
        } else {
            Marker::None
        });
        (color, kind, marker)
    }

    /// Draws the panel into a drawing area of any backend.
    pub fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        ensure_fonts();
        let ((x0, x1), (y0, y1)) = self.data_range()?;
        let (w, _) = area.dim_in_pixel();
        let scale = (w as f64 / 800.0).clamp(0.6, 3.0);
        let labelled: Vec<usize> = (0..self.series.len())
            .filter(|&i| !self.series[i].label.is_empty())
            .collect();
        // one legend entry: line sample, gap, label (measured in the embedded font)
        let label_font = TextStyle::from(("sans-serif", text_px(scale, LEGEND_PX)).into_font());
        let widest = labelled
            .iter()
            .map(|&i| {
                area.estimate_text_size(&self.series[i].label, &label_font)
                    .map(|(w, _)| w)
                    .unwrap_or(0)
            })
            .max()
            .unwrap_or(0);
        let entry_w = widest + px(text_scale(scale), 56.0);
        let row_h = px(text_scale(scale), 24.0);
        let (plot, legend) = match self.legend {
            _ if labelled.is_empty() => (area.clone(), None),
            Legend::Right => {
                let (a, b) = area.split_horizontally(w.saturating_sub(entry_w.min(w / 2)));
                (a, Some((b, 1, px(text_scale(scale), 12.0 + 22.0 + 20.0))))
            }
            Legend::Below => {
                let (_, h) = area.dim_in_pixel();
                let cols = ((w.saturating_sub(px(scale, 70.0))) / entry_w.max(1)).max(1) as usize;
                let rows = labelled.len().div_ceil(cols) as u32;
                let lh = (rows * row_h + px(scale, 8.0)).min(h / 2);
                let (a, b) = area.split_vertically(h - lh);
                // the legend's columns start under the plotting area
                let (_, b) = b.split_horizontally(px(scale, 70.0));
                (a, Some((b, cols, px(scale, 4.0))))
            }
            _ => (area.clone(), None),
        };
        let mut builder = ChartBuilder::on(&plot);
        builder
            .caption(&self.title, ("sans-serif", text_px(scale, TITLE_PX)))
            .margin(px(scale, 12.0))
            .x_label_area_size(px(text_scale(scale), 52.0))
            .y_label_area_size(px(text_scale(scale), 80.0));
        if self.log_y {
            let (labelled, light) = log_ticks(y0, y1);
            let y = (y0..y1)
                .log_scale()
                .with_key_points(labelled)
                .with_light_points(light);
            let mut chart = builder.build_cartesian_2d(x0..x1, y).map_err(draw_err)?;
            self.fill(&mut chart, scale, (x0, x1), (y0, y1))?;
        } else {
            let mut chart = builder
                .build_cartesian_2d(x0..x1, y0..y1)
                .map_err(draw_err)?;
            self.fill(&mut chart, scale, (x0, x1), (y0, y1))?;
        }
        if let Some((legend, cols, top)) = legend {
            self.draw_legend(&legend, &labelled, scale, cols, entry_w, top)?;
        }
        Ok(())
    }

    /// The legend in its own area beside the axes: a sample of each line, with its marker,
    /// and the label.
    fn draw_legend<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        labelled: &[usize],
        scale: f64,
        cols: usize,
        entry_w: u32,
        top: u32,
    ) -> Result<(), PlotError> {
        // the legend's geometry follows its text, which never shrinks
        let scale = text_scale(scale);
        let row = px(scale, 24.0) as i32;
        let top = top as i32 + row / 2;
        for (k, &i) in labelled.iter().enumerate() {
            let (color, kind, marker) = self.look(i);
            // entries fill the columns row by row
            let (c, r) = (k % cols, k / cols);
            let left = c as i32 * entry_w as i32;
            let (x0, x1) = (left + px(scale, 4.0) as i32, left + px(scale, 34.0) as i32);
            let y = top + r as i32 * row;
            let style = ShapeStyle {
                color: color.to_rgba(),
                filled: false,
                stroke_width: line_px(scale, self.series[i].width),
            };
            let pts = vec![(x0, y), (x1, y)];
            match dash(kind, scale) {
                None => area.draw(&PathElement::new(pts, style)),
                Some((d, g)) => {
                    area.draw(&plotters::element::DashedPathElement::new(pts, d, g, style))
                }
            }
            .map_err(draw_err)?;
            draw_marker(area, marker, ((x0 + x1) / 2, y), px(scale, 4.0), color)?;
            area.draw(&Text::new(
                self.series[i].label.clone(),
                (x1 + px(scale, 8.0) as i32, y),
                TextStyle::from(("sans-serif", text_px(scale, LEGEND_PX)).into_font()).pos(
                    plotters::style::text_anchor::Pos::new(
                        plotters::style::text_anchor::HPos::Left,
                        plotters::style::text_anchor::VPos::Center,
                    ),
                ),
            ))
            .map_err(draw_err)?;
        }
        Ok(())
    }

    fn fill<'a, DB, YC>(
        &self,
        chart: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, YC>>,
        scale: f64,
        (x0, x1): (f64, f64),
        (y0, y1): (f64, f64),
    ) -> Result<(), PlotError>
    where
        DB: DrawingBackend + 'a,
        YC: Ranged<ValueType = f64> + ValueFormatter<f64>,
    {
        let fmt = |v: &f64| tick(*v);
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .x_label_formatter(&fmt)
            .y_label_formatter(&fmt)
            .label_style(("sans-serif", text_px(scale, TICK_PX)))
            .axis_desc_style(("sans-serif", text_px(scale, AXIS_PX)))
            .light_line_style(RGBColor(235, 235, 235))
            .bold_line_style(RGBColor(215, 215, 215))
            .draw()
            .map_err(draw_err)?;
        let (ylo, yhi) = if self.log_y {
            (y0 / 1e3, y1 * 1e3)
        } else {
            (y0 - (y1 - y0), y1 + (y1 - y0))
        };
        for (i, s) in self.series.iter().enumerate() {
            let (color, kind, marker) = self.look(i);
            let style = ShapeStyle {
                color: color.to_rgba(),
                filled: false,
                stroke_width: line_px(scale, s.width),
            };
            let clip = |p: &(f64, f64)| (p.0.clamp(x0, x1), p.1.clamp(ylo, yhi));
            let mut first = true;
            for run in s.finite_runs(self.log_y) {
                let run: Vec<(f64, f64)> = run.iter().map(clip).collect();
                let (dash, gap) = dash(kind, scale).unwrap_or((0, 0));
                let ann = if dash == 0 {
                    chart
                        .draw_series(LineSeries::new(run, style))
                        .map_err(draw_err)?
                } else {
                    chart
                        .draw_series(DashedLineSeries::new(run, dash, gap, style))
                        .map_err(draw_err)?
                };
                if first && !s.label.is_empty() {
                    ann.label(s.label.clone()).legend(move |(x, y)| {
                        let pts = vec![(x, y), (x + 24, y)];
                        match kind {
                            LineStyle::Solid => PathElement::new(pts, style).into_dyn(),
                            _ => {
                                let (d, g) = match kind {
                                    LineStyle::Dotted => (2, 4),
                                    LineStyle::LongDashed => (12, 4),
                                    _ => (6, 4),
                                };
                                plotters::element::DashedPathElement::new(pts, d, g, style)
                                    .into_dyn()
                            }
                        }
                    });
                }
                first = false;
            }
            // markers at a few points, staggered between series so that they do not overlap
            let pts: Vec<(f64, f64)> = s.finite_runs(self.log_y).into_iter().flatten().collect();
            if marker != Marker::None && pts.len() > 1 {
                let n = 8;
                let shift = (i as f64 * 0.37).fract();
                let at = (0..n).map(|k| {
                    let u = (k as f64 + shift) / n as f64;
                    clip(&pts[((u * (pts.len() - 1) as f64).round() as usize).min(pts.len() - 1)])
                });
                let pa = chart.plotting_area();
                let (bx, by) = pa.get_base_pixel();
                let shifted = pa.strip_coord_spec();
                for p in at {
                    let (x, y) = pa.map_coordinate(&p);
                    draw_marker(&shifted, marker, (x - bx, y - by), px(scale, 4.0), color)?;
                }
            }
        }
        let pos = match self.legend {
            Legend::Right | Legend::Below => return Ok(()),
            Legend::UpperRight => SeriesLabelPosition::UpperRight,
            Legend::UpperLeft => SeriesLabelPosition::UpperLeft,
            Legend::LowerRight => SeriesLabelPosition::LowerRight,
            Legend::LowerLeft => SeriesLabelPosition::LowerLeft,
            Legend::None => return Ok(()),
        };
        if self.series.iter().any(|s| !s.label.is_empty()) {
            chart
                .configure_series_labels()
                .position(pos)
                .label_font(("sans-serif", text_px(scale, LEGEND_PX)))
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(160, 160, 160))
                .draw()
                .map_err(draw_err)?;
        }
        Ok(())
    }
}

/// Dash and gap lengths of a line style, px (`None`: solid).
fn dash(kind: LineStyle, scale: f64) -> Option<(u32, u32)> {
    match kind {
        LineStyle::Solid => None,
        LineStyle::Dashed => Some((px(scale, 9.0), px(scale, 6.0))),
        LineStyle::Dotted => Some((px(scale, 2.0), px(scale, 5.0))),
        LineStyle::LongDashed => Some((px(scale, 18.0), px(scale, 6.0))),
    }
}

/// Draws a marker centred at pixel `p` of `area`.
fn draw_marker<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    marker: Marker,
    p: (i32, i32),
    r: u32,
    color: RGBColor,
) -> Result<(), PlotError> {
    let r = r.max(2);
    let ri = r as i32;
    let line = ShapeStyle {
        color: color.to_rgba(),
        filled: false,
        stroke_width: 2,
    };
    match marker {
        Marker::None => Ok(()),
        Marker::Circle => area.draw(&Circle::new(p, r, color.filled())),
        Marker::Ring => area.draw(&Circle::new(p, r, line)),
        Marker::Triangle => area.draw(&TriangleMarker::new(p, r + 1, color.filled())),
        Marker::Cross => area.draw(&Cross::new(p, r, line)),
        Marker::Square => area.draw(&Rectangle::new(
            [(p.0 - ri, p.1 - ri), (p.0 + ri, p.1 + ri)],
            line,
        )),
    }
    .map_err(draw_err)
}

/// A closed interval `(lo, hi)`.
type Span = (f64, f64);

fn px(scale: f64, v: f64) -> u32 {
    (v * scale).round() as u32
}

/// Text sizes at the default size (800 px per panel), px: none is drawn smaller, however
/// small the panel, so that every title, label and tick stays at least 12 px high.
pub const TITLE_PX: f64 = 22.0;
/// Axis labels, px.
pub const AXIS_PX: f64 = 18.0;
/// Tick labels, px (DejaVu's digits are 0.73 em: 11.7 px of ink).
pub const TICK_PX: f64 = 16.0;
/// Legend entries, px.
pub const LEGEND_PX: f64 = 16.0;
/// The thinnest line of a curve, px: a 1-px line rasterised along a nearly flat stretch
/// breaks into dots, which make a solid curve look like a dotted or dashed one.
pub const MIN_LINE_PX: u32 = 2;

/// Text scales up with a large panel, never down with a small one.
fn text_scale(scale: f64) -> f64 {
    scale.max(1.0)
}

/// A text size of `base` px at the default size, for a panel at `scale`.
fn text_px(scale: f64, base: f64) -> u32 {
    px(text_scale(scale), base)
}

/// A curve's line width of `width` px at the default size, for a panel at `scale`.
fn line_px(scale: f64, width: u32) -> u32 {
    px(scale, width as f64).max(MIN_LINE_PX)
}

/// Panels laid out in `rows × cols`, with an optional overall title; written as SVG and PNG.
#[derive(Debug, Clone, PartialEq)]
pub struct LineChart {
    /// Overall title (empty: none).
    pub title: String,
    /// Panels, row by row.
    pub panels: Vec<Panel>,
    /// Columns of the layout (rows follow).
    pub cols: usize,
    /// Size in pixels (the SVG uses the same units).
    pub size: (u32, u32),
}

impl LineChart {
    /// One panel.
    pub fn single(panel: Panel) -> Self {
        Self {
            title: String::new(),
            panels: vec![panel],
            cols: 1,
            size: (800, 560),
        }
    }

    /// Panels side by side (one row).
    pub fn row(panels: Vec<Panel>) -> Self {
        let n = panels.len().max(1);
        Self {
            title: String::new(),
            cols: n,
            size: (760 * n as u32, 560),
            panels,
        }
    }

    /// Sets the overall title.
    pub fn title(mut self, title: impl Into<String>) -> Self {
        self.title = title.into();
        self
    }

    /// Sets the size in pixels.
    pub fn size(mut self, w: u32, h: u32) -> Self {
        self.size = (w, h);
        self
    }

    /// Draws into any backend's root area.
    pub fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        ensure_fonts();
        if self.panels.is_empty() {
            return Err(PlotError::InvalidInput(
                "a chart needs at least one panel".into(),
            ));
        }
        root.fill(&WHITE).map_err(draw_err)?;
        let area = if self.title.is_empty() {
            root.clone()
        } else {
            let scale = (self.size.0 as f64 / self.cols.max(1) as f64 / 800.0).clamp(0.6, 3.0);
            self.draw_title(&root, text_px(scale, TITLE_PX + 2.0))?
        };
        let cols = self.cols.clamp(1, self.panels.len());
        let rows = self.panels.len().div_ceil(cols);
        for (panel, sub) in self.panels.iter().zip(area.split_evenly((rows, cols))) {
            panel.draw(&sub)?;
        }
        root.present().map_err(draw_err)?;
        Ok(())
    }

    /// Draws the overall title centred at the top of `root` and returns the area below it. A
    /// title wider than the picture is set smaller, down to [`LEGEND_PX`], then wrapped after
    /// its items (`wrap.rs`): it is never cut at the frame's edge.
    fn draw_title<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        size: u32,
    ) -> Result<DrawingArea<DB, Shift>, PlotError> {
        let (w, _) = root.dim_in_pixel();
        let room = w.saturating_sub(2 * px(1.0, 12.0)) as f64;
        let width = |text: &str, size: u32| {
            root.estimate_text_size(text, &TextStyle::from(("sans-serif", size).into_font()))
                .map_or(0.0, |(w, _)| w as f64)
        };
        let smallest = (LEGEND_PX as u32).min(size);
        let mut size = size;
        while size > smallest && width(&self.title, size) > room {
            size -= 1;
        }
        let lines = crate::wrap::wrap(&self.title, |l| width(l, size) <= room);
        let step = (1.3 * size as f64).round() as i32;
        let top = (0.4 * size as f64).round() as i32;
        for (k, line) in lines.iter().enumerate() {
            root.draw(&Text::new(
                line.clone(),
                (w as i32 / 2, top + k as i32 * step),
                TextStyle::from(("sans-serif", size).into_font()).pos(
                    plotters::style::text_anchor::Pos::new(
                        plotters::style::text_anchor::HPos::Center,
                        plotters::style::text_anchor::VPos::Top,
                    ),
                ),
            ))
            .map_err(draw_err)?;
        }
        let used = top + lines.len() as i32 * step + top / 2;
        Ok(root.split_vertically(used.max(0) as u32).1)
    }

    /// Writes an SVG file.
    pub fn write_svg(&self, path: &Path) -> Result<(), PlotError> {
        crate::svg_text::write_svg(path, self.size, |root| self.draw(root))
    }

    /// Writes a PNG file.
    pub fn write_png(&self, path: &Path) -> Result<(), PlotError> {
        crate::bitmap::write_png(path, self.size, |root| self.draw(root))
    }

    /// Writes `dir/stem.svg` and `dir/stem.png` (creating `dir`) and returns both paths.
    pub fn write(&self, dir: &Path, stem: &str) -> Result<Vec<PathBuf>, PlotError> {
        write_both(dir, stem, |p| self.write_svg(p), |p| self.write_png(p))
    }
}

pub(crate) fn write_both(
    dir: &Path,
    stem: &str,
    svg: impl Fn(&Path) -> Result<(), PlotError>,
    png: impl Fn(&Path) -> Result<(), PlotError>,
) -> Result<Vec<PathBuf>, PlotError> {
    std::fs::create_dir_all(dir).map_err(|source| PlotError::Io {
        path: dir.display().to_string(),
        source,
    })?;
    let (s, p) = (
        dir.join(format!("{stem}.svg")),
        dir.join(format!("{stem}.png")),
    );
    svg(&s)?;
    png(&p)?;
    Ok(vec![s, p])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ten_series_get_distinct_looks_and_an_outside_legend() {
        let mut panel = Panel::new("ten", "t (s)", "y");
        for k in 0..10 {
            let x: Vec<f64> = (0..50).map(|i| i as f64 / 49.0).collect();
            let y: Vec<f64> = x
                .iter()
                .map(|t| (t * 3.0 + k as f64 * 0.3).sin() + k as f64 * 0.1)
                .collect();
            panel = panel.with(Series::from_xy(format!("series {k}"), &x, &y));
        }
        let looks: Vec<_> = (0..10).map(|i| panel.look(i)).collect();
        for i in 0..10 {
            for j in 0..i {
                assert_ne!(looks[i], looks[j], "series {i} and {j} look alike");
            }
        }
        assert_eq!(panel.legend, Legend::Right);
        let dir = std::env::temp_dir().join(format!("sta-plot-ten-{}", std::process::id()));
        let files = LineChart::single(panel).write(&dir, "ten").unwrap();
        assert!(std::fs::metadata(&files[1]).unwrap().len() > 1000);
        if std::env::var_os("STA_KEEP_TEST_FIGURES").is_none() {
            std::fs::remove_dir_all(&dir).ok();
        }
    }

    #[test]
    fn writes_svg_and_png_with_text() {
        let dir = std::env::temp_dir().join(format!("sta-plot-test-{}", std::process::id()));
        let chart = LineChart::row(vec![
            Panel::new("(a)", "t (s)", "θ (deg)")
                .with(Series::from_xy("exact", &[0.0, 1.0, 2.0], &[0.0, 1.0, 0.5]))
                .with(
                    Series::from_xy("linear", &[0.0, 1.0, 2.0], &[0.0, 0.9, 0.4])
                        .style(LineStyle::Dashed),
                ),
            Panel::new("(b)", "x", "y").log_y().with(
                Series::new(
                    "gap",
                    vec![(0.0, 1.0), (1.0, f64::NAN), (2.0, 3.0), (3.0, 2.0)],
                )
                .style(LineStyle::Dotted),
            ),
        ])
        .size(600, 300);
        let files = chart.write(&dir, "t").unwrap();
        let svg = std::fs::read_to_string(&files[0]).unwrap();
        assert!(svg.contains("exact") && svg.contains("t (s)"));
        assert!(std::fs::metadata(&files[1]).unwrap().len() > 1000);
        let empty = LineChart::single(Panel::new("", "", ""));
        assert!(empty.write_svg(&dir.join("e.svg")).is_err());
        std::fs::remove_dir_all(&dir).ok();
    }
}
