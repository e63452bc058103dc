//! Figures for `sta`: a small generic line-chart API that writes SVG and PNG with plotters,
//! and the paper's figures built on it.
#![warn(missing_docs)]

pub mod fonts;

pub use fonts::ensure_fonts;
