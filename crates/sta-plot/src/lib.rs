//! # sta-plot: figures for `sta`
//!
//! A small generic API that writes SVG and PNG with plotters — [`LineChart`] of [`Panel`]s of
//! [`Series`], and [`Heatmap`] for maps — with text in the embedded DejaVu Sans ([`fonts`]), so
//! it works on a bare machine; and the paper's Figs. 2–5 built on it ([`paper`],
//! `docs/theory.md` §3).
//!
//! ```no_run
//! use sta_plot::{LineChart, LineStyle, Panel, Series};
//! let chart = LineChart::single(
//!     Panel::new("", "t (s)", "θ (deg)")
//!         .with(Series::from_xy("exact", &[0.0, 1.0], &[0.0, 0.2]))
//!         .with(Series::from_xy("linear", &[0.0, 1.0], &[0.0, 0.1]).style(LineStyle::Dashed)),
//! );
//! chart.write(std::path::Path::new("out"), "theta")?; // out/theta.svg, out/theta.png
//! # Ok::<(), sta_plot::PlotError>(())
//! ```
#![warn(missing_docs)]

pub mod animation;
pub mod bitmap;
pub mod chart;
pub mod crane2d_scene;
pub mod error;
pub mod fonts;
pub mod frames;
pub mod heatmap;
pub mod inspect;
pub mod paper;
pub mod sensitivity;
pub mod series;
pub mod svg_text;
pub mod ticks;
mod wrap;

pub use animation::{AnimationSettings, Scene};
pub use chart::{Legend, LineChart, Panel};
pub use crane2d_scene::Crane2dScene;
pub use error::PlotError;
pub use fonts::ensure_fonts;
pub use frames::Animated;
pub use heatmap::{viridis, Heatmap};
pub use plotters::style::RGBColor;
pub use sensitivity::{residual_chart, RangeBound, ResidualCurve};
pub use series::{LineStyle, Marker, Series, MARKERS, PALETTE};
pub use ticks::tick;
