//! A cell map of a scalar over a 2-D grid with a colour bar, cells without a value marked: the
//! paper's Fig. 5, least Θ over tf on a (d, l) grid (`docs/theory.md` §3, (T3.2)).

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::chart::write_both;
use crate::error::{draw_err, PlotError};
use crate::fonts::ensure_fonts;
use crate::ticks::tick;

/// Values on a grid `x × y`; `values[i_x * y.len() + i_y]`, `None` for a cell without a value.
#[derive(Debug, Clone, PartialEq)]
pub struct Heatmap {
    /// Title.
    pub title: String,
    /// Cell centres along x.
    pub x: Vec<f64>,
    /// Cell centres along y.
    pub y: Vec<f64>,
    /// The values, x outer, y inner.
    pub values: Vec<Option<f64>>,
    /// x-axis label with units.
    pub x_label: String,
    /// y-axis label with units.
    pub y_label: String,
    /// Colour-bar label with units.
    pub value_label: String,
    /// Colour scale: logarithmic (values must be positive) or linear.
    pub log_scale: bool,
    /// Print each value in its cell.
    pub annotate: bool,
    /// What a cell without a value means (shown under the colour bar).
    pub missing_label: String,
    /// Size in pixels.
    pub size: (u32, u32),
}

impl Heatmap {
    /// A map with default styling (log scale, annotated cells, 900 × 700 px).
    pub fn new(x: Vec<f64>, y: Vec<f64>, values: Vec<Option<f64>>) -> Self {
        Self {
            title: String::new(),
            x,
            y,
            values,
            x_label: String::new(),
            y_label: String::new(),
            value_label: String::new(),
            log_scale: true,
            annotate: true,
            missing_label: "no value".into(),
            size: (900, 700),
        }
    }

    fn range(&self) -> Option<(f64, f64)> {
        let vals = self
            .values
            .iter()
            .flatten()
            .copied()
            .filter(|v| v.is_finite() && (!self.log_scale || *v > 0.0));
        let (lo, hi) = vals.fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(v), b.max(v)));
        (lo <= hi).then_some((lo, if hi > lo { hi } else { lo * 1.01 + 1e-12 }))
    }

    fn unit(&self, v: f64, (lo, hi): (f64, f64)) -> f64 {
        let u = if self.log_scale {
            (v.max(lo).ln() - lo.ln()) / (hi.ln() - lo.ln())
        } else {
            (v - lo) / (hi - lo)
        };
        u.clamp(0.0, 1.0)
    }

    /// Draws into any backend's root area.
    pub fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        ensure_fonts();
        let (nx, ny) = (self.x.len(), self.y.len());
        if nx == 0 || ny == 0 || self.values.len() != nx * ny {
            return Err(PlotError::InvalidInput(format!(
                "heatmap needs {nx} × {ny} = {} values, has {}",
                nx * ny,
                self.values.len()
            )));
        }
        root.fill(&WHITE).map_err(draw_err)?;
        let scale = (self.size.0 as f64 / 900.0).clamp(0.6, 3.0);
        let px = |v: f64| (v * scale).round() as u32;
        let (w, _) = root.dim_in_pixel();
        let (main, bar) = root.split_horizontally(w - px(150.0));
        let edges = |c: &[f64]| -> (f64, f64) {
            let h = if c.len() > 1 {
                0.5 * (c[1] - c[0])
            } else {
                0.5
            };
            (c[0] - h, c[c.len() - 1] + h)
        };
        let ((x0, x1), (y0, y1)) = (edges(&self.x), edges(&self.y));
        let mut chart = ChartBuilder::on(&main)
            .caption(&self.title, ("sans-serif", px(22.0)))
            .margin(px(12.0))
            .x_label_area_size(px(50.0))
            .y_label_area_size(px(60.0))
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(draw_err)?;
        let fmt = |v: &f64| tick(*v);
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .x_label_formatter(&fmt)
            .y_label_formatter(&fmt)
            .x_labels(nx.min(14))
            .y_labels(ny.min(14))
            .label_style(("sans-serif", px(15.0)))
            .axis_desc_style(("sans-serif", px(17.0)))
            .draw()
            .map_err(draw_err)?;
        let range = self.range();
        let half = |c: &[f64], i: usize| -> (f64, f64) {
            let lo = if i > 0 {
                0.5 * (c[i - 1] + c[i])
            } else {
                edges(c).0
            };
            let hi = if i + 1 < c.len() {
                0.5 * (c[i] + c[i + 1])
            } else {
                edges(c).1
            };
            (lo, hi)
        };
        for ix in 0..nx {
            for iy in 0..ny {
                let (xa, xb) = half(&self.x, ix);
                let (ya, yb) = half(&self.y, iy);
                let v = self.values[ix * ny + iy].filter(|v| v.is_finite());
                let color = match (v, range) {
                    (Some(v), Some(r)) => viridis(self.unit(v, r)),
                    _ => RGBColor(200, 200, 200),
                };
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(xa, ya), (xb, yb)],
                        color.filled(),
                    )))
                    .map_err(draw_err)?;
                let (cx, cy) = (self.x[ix], self.y[iy]);
                if let Some(v) = v {
                    if !self.annotate {
                        continue;
                    }
                    let u = range.map(|r| self.unit(v, r)).unwrap_or(0.0);
                    let text_color = if u > 0.6 { BLACK } else { WHITE };
                    let s = if v < 0.1 {
                        format!("{v:.3}")
                    } else if v < 10.0 {
                        format!("{v:.2}")
                    } else {
                        format!("{v:.1}")
                    };
                    let style = ("sans-serif", px(12.0)).into_font().color(&text_color).pos(
                        plotters::style::text_anchor::Pos::new(
                            plotters::style::text_anchor::HPos::Center,
                            plotters::style::text_anchor::VPos::Center,
                        ),
                    );
                    chart
                        .draw_series(std::iter::once(Text::new(s, (cx, cy), style)))
                        .map_err(draw_err)?;
                } else {
                    chart
                        .draw_series(std::iter::once(PathElement::new(
                            vec![(xa, ya), (xb, yb)],
                            RGBColor(120, 120, 120).stroke_width(1),
                        )))
                        .map_err(draw_err)?;
                }
            }
        }
        // colour bar
        if let Some((lo, hi)) = range {
            let mut cb = ChartBuilder::on(&bar)
                .margin_top(px(60.0))
                .margin_bottom(px(110.0))
                .margin_right(px(70.0))
                .y_label_area_size(px(10.0))
                .right_y_label_area_size(px(55.0))
                .build_cartesian_2d(0.0..1.0, 0.0..1.0)
                .map_err(draw_err)?;
            let n = 100;
            for k in 0..n {
                let (a, b) = (k as f64 / n as f64, (k + 1) as f64 / n as f64);
                cb.draw_series(std::iter::once(Rectangle::new(
                    [(0.0, a), (1.0, b)],
                    viridis(0.5 * (a + b)).filled(),
                )))
                .map_err(draw_err)?;
            }
            let ticks = colorbar_ticks(lo, hi, self.log_scale);
            // labels stand clear of the bar (a tick touching its label reads as a minus sign):
            // ticks inside the bar's right edge, labels 8 px to its right
            let bar_px = cb.plotting_area().dim_in_pixel().0.max(1) as f64;
            let label_x = 1.0 + 8.0 * scale / bar_px;
            let label_style = TextStyle::from(("sans-serif", px(14.0)).into_font());
            for v in ticks {
                let u = self.unit(v, (lo, hi));
                cb.draw_series(std::iter::once(PathElement::new(
                    vec![(0.6, u), (1.0, u)],
                    WHITE.stroke_width(1),
                )))
                .map_err(draw_err)?;
                let style = label_style
                    .clone()
                    .pos(plotters::style::text_anchor::Pos::new(
                        plotters::style::text_anchor::HPos::Left,
                        plotters::style::text_anchor::VPos::Center,
                    ));
                cb.draw_series(std::iter::once(Text::new(tick(v), (label_x, u), style)))
                    .map_err(draw_err)?;
            }
            let (bw, bh) = bar.dim_in_pixel();
            bar.draw(&Text::new(
                self.value_label.clone(),
                (px(8.0) as i32, px(25.0) as i32),
                ("sans-serif", px(16.0)).into_font(),
            ))
            .map_err(draw_err)?;
            if self.values.iter().any(|v| v.is_none_or(|v| !v.is_finite())) {
                let y = bh as i32 - px(80.0) as i32;
                bar.draw(&Rectangle::new(
                    [(px(8.0) as i32, y), (px(30.0) as i32, y + px(22.0) as i32)],
                    RGBColor(200, 200, 200).filled(),
                ))
                .map_err(draw_err)?;
                let _ = bw;
                bar.draw(&Text::new(
                    self.missing_label.clone(),
                    (px(36.0) as i32, y + px(4.0) as i32),
                    ("sans-serif", px(13.0)).into_font(),
                ))
                .map_err(draw_err)?;
            }
        }
        root.present().map_err(draw_err)?;
        Ok(())
    }

    /// Writes `dir/stem.svg` and `dir/stem.png`.
    pub fn write(&self, dir: &Path, stem: &str) -> Result<Vec<PathBuf>, PlotError> {
        write_both(
            dir,
            stem,
            |p| crate::svg_text::write_svg(p, self.size, |root| self.draw(root)),
            |p| crate::bitmap::write_png(p, self.size, |root| self.draw(root)),
        )
    }
}

fn colorbar_ticks(lo: f64, hi: f64, log: bool) -> Vec<f64> {
    if log {
        let mut t = Vec::new();
        let (a, b) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
        for e in a..=b {
            for m in [1.0, 2.0, 5.0] {
                let v = m * 10f64.powi(e);
                if v >= lo * 0.999 && v <= hi * 1.001 {
                    t.push(v);
                }
            }
        }
        if t.len() < 2 {
            t = vec![lo, hi];
        }
        t
    } else {
        (0..=5).map(|k| lo + (hi - lo) * k as f64 / 5.0).collect()
    }
}

/// The viridis colour map at `u ∈ [0, 1]` (piecewise linear through 9 of its colours).
pub fn viridis(u: f64) -> RGBColor {
    const C: [(u8, u8, u8); 9] = [
        (68, 1, 84),
        (71, 44, 122),
        (59, 81, 139),
        (44, 113, 142),
        (33, 144, 141),
        (39, 173, 129),
        (92, 200, 99),
        (170, 220, 50),
        (253, 231, 37),
    ];
    let u = if u.is_finite() {
        u.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let s = u * (C.len() - 1) as f64;
    let i = (s.floor() as usize).min(C.len() - 2);
    let f = s - i as f64;
    let mix = |a: u8, b: u8| (a as f64 + f * (b as f64 - a as f64)).round() as u8;
    let (a, b) = (C[i], C[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_a_map_with_missing_cells() {
        let dir = std::env::temp_dir().join(format!("sta-heat-{}", std::process::id()));
        let mut h = Heatmap::new(
            vec![1.0, 2.0, 3.0],
            vec![2.0, 4.0],
            vec![
                Some(0.1),
                Some(0.5),
                Some(3.0),
                None,
                Some(12.0),
                Some(40.0),
            ],
        );
        h.value_label = "Θ (deg)".into();
        h.size = (500, 400);
        let files = h.write(&dir, "m").unwrap();
        assert!(std::fs::read_to_string(&files[0])
            .unwrap()
            .contains("Θ (deg)"));
        h.values.pop();
        assert!(h.write(&dir, "bad").is_err());
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn viridis_ends() {
        assert_eq!(viridis(0.0), RGBColor(68, 1, 84));
        assert_eq!(viridis(1.0), RGBColor(253, 231, 37));
        assert_eq!(viridis(f64::NAN), RGBColor(68, 1, 84));
    }
}
