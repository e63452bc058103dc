//! What a chart draws: a [`Series`] of (x, y) points with its label, line style, colour and
//! marker, and the palette and markers that series without an explicit look take in turn
//! (drawn by [`Panel`](crate::Panel) in `chart.rs`).

use plotters::style::RGBColor;

/// How a series' line is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LineStyle {
    /// Continuous line.
    #[default]
    Solid,
    /// Dashes.
    Dashed,
    /// Dots.
    Dotted,
    /// Long dashes (stands for dash-dot).
    LongDashed,
}

/// A marker drawn at a few points along a series, so that curves stay distinguishable in
/// grey print and where colours repeat.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    /// No marker.
    None,
    /// Filled circle.
    Circle,
    /// Open square.
    Square,
    /// Filled triangle.
    Triangle,
    /// Open circle.
    Ring,
    /// Cross.
    Cross,
}

/// The markers given, in order, to the series of a busy panel (more than four series).
pub const MARKERS: [Marker; 5] = [
    Marker::Circle,
    Marker::Square,
    Marker::Triangle,
    Marker::Ring,
    Marker::Cross,
];

/// One curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend label (empty: not in the legend).
    pub label: String,
    /// Points in data coordinates; non-finite points break the line.
    pub points: Vec<(f64, f64)>,
    /// Line style.
    pub style: LineStyle,
    /// Colour; `None` takes the next colour of [`PALETTE`].
    pub color: Option<RGBColor>,
    /// Line width, px (at the default size).
    pub width: u32,
    /// Marker; `None` lets the panel choose (markers in panels of more than four series).
    pub marker: Option<Marker>,
}

impl Series {
    /// A solid series.
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            label: label.into(),
            points,
            style: LineStyle::Solid,
            color: None,
            width: 2,
            marker: None,
        }
    }

    /// From separate x and y vectors (zipped; the shorter length wins).
    pub fn from_xy(label: impl Into<String>, x: &[f64], y: &[f64]) -> Self {
        Self::new(label, x.iter().copied().zip(y.iter().copied()).collect())
    }

    /// Sets the line style.
    pub fn style(mut self, style: LineStyle) -> Self {
        self.style = style;
        self
    }

    /// Sets the colour.
    pub fn color(mut self, color: RGBColor) -> Self {
        self.color = Some(color);
        self
    }

    /// Sets the line width.
    pub fn width(mut self, width: u32) -> Self {
        self.width = width;
        self
    }

    /// Sets the marker.
    pub fn marker(mut self, marker: Marker) -> Self {
        self.marker = Some(marker);
        self
    }

    pub(crate) fn finite_runs(&self, log_y: bool) -> Vec<Vec<(f64, f64)>> {
        let mut runs = vec![Vec::new()];
        for &(x, y) in &self.points {
            if x.is_finite() && y.is_finite() && (!log_y || y > 0.0) {
                runs.last_mut().expect("non-empty").push((x, y));
            } else if !runs.last().expect("non-empty").is_empty() {
                runs.push(Vec::new());
            }
        }
        runs.retain(|r| !r.is_empty());
        runs
    }
}

/// Line colours, in order (colour-blind-safe Okabe–Ito, then black).
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
    RGBColor(240, 228, 66),
];
