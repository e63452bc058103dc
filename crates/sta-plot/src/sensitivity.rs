//! The residual-versus-parameter chart input-shaping users read: the exact model's final
//! excitation Θ (`docs/theory.md` (T3.2), (T7.8)) of each design against the ratio of a
//! plant parameter's true value to its design value (§7.8), with the bound a design was made
//! to meet over its range.

use crate::chart::{Legend, LineChart, Panel};
use crate::series::{LineStyle, Series, PALETTE};
use plotters::style::RGBColor;

/// One design's curve: Θ (degrees) at each ratio; `None` where the pendulum fell or the
/// excitation left the measure's range (the curve is broken there).
#[derive(Debug, Clone, PartialEq)]
pub struct ResidualCurve {
    /// The design's label.
    pub label: String,
    /// Parameter ratios (true over design value), increasing.
    pub ratio: Vec<f64>,
    /// Θ at each ratio, degrees.
    pub theta_deg: Vec<Option<f64>>,
}

/// A bound drawn over the ratios it holds for: `Θ ≤ deg` on `[lo, hi]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RangeBound {
    /// Lowest ratio.
    pub lo: f64,
    /// Highest ratio.
    pub hi: f64,
    /// The bound, degrees.
    pub deg: f64,
}

/// Θ against the ratio for every curve, on a logarithmic Θ axis (a design insensitive over a
/// range shows a notch there), with each bound as a dashed black segment.
pub fn residual_chart(
    title: impl Into<String>,
    parameter: &str,
    curves: &[ResidualCurve],
    bounds: &[RangeBound],
) -> LineChart {
    let mut panel = Panel::new(
        "",
        format!("{parameter} (true) / {parameter} (design)"),
        "Θ (deg), exact model",
    )
    .log_y()
    .legend(Legend::Below);
    for (i, c) in curves.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        for (k, seg) in segments(c).into_iter().enumerate() {
            let label = if k == 0 {
                c.label.clone()
            } else {
                String::new()
            };
            panel = panel.with(Series::new(label, seg).color(color));
        }
    }
    for (k, b) in bounds.iter().enumerate() {
        let label = if k == 0 {
            "bound".to_string()
        } else {
            String::new()
        };
        panel = panel.with(
            Series::new(label, vec![(b.lo, b.deg), (b.hi, b.deg)])
                .color(RGBColor(0, 0, 0))
                .style(LineStyle::Dashed),
        );
    }
    LineChart::single(panel).title(title).size(1000, 640)
}

/// The runs of a curve between the points where it has no Θ (a positive floor keeps a Θ at
/// rounding level on the logarithmic axis).
fn segments(c: &ResidualCurve) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut run = Vec::new();
    for (&r, t) in c.ratio.iter().zip(&c.theta_deg) {
        match t {
            Some(v) if v.is_finite() => run.push((r, v.max(1e-12))),
            _ => {
                if !run.is_empty() {
                    out.push(std::mem::take(&mut run));
                }
            }
        }
    }
    if !run.is_empty() {
        out.push(run);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_curve_is_broken_where_it_has_no_value() {
        let c = ResidualCurve {
            label: "a".into(),
            ratio: vec![0.5, 0.75, 1.0, 1.25, 1.5],
            theta_deg: vec![Some(2.0), None, Some(0.0), Some(1.0), None],
        };
        let s = segments(&c);
        assert_eq!(s, vec![vec![(0.5, 2.0)], vec![(1.0, 1e-12), (1.25, 1.0)]]);
        let chart = residual_chart(
            "t",
            "l",
            &[c],
            &[RangeBound {
                lo: 0.9,
                hi: 1.1,
                deg: 0.5,
            }],
        );
        // two runs of the curve and the bound
        assert_eq!(chart.panels[0].series.len(), 3);
        assert_eq!(chart.panels[0].series[1].label, "");
    }
}
