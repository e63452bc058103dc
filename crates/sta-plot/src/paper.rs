//! The paper's figures (`docs/theory.md` §3, "The paper's figures"), reproduced with its
//! parameters: Fig. 2 the cart trajectory (T2.8), Fig. 3 θ(t) exact against linear and the
//! phase portrait, Fig. 4 Θ (T3.2) against tf, Fig. 5 the least Θ over tf on a (d, l) grid —
//! and Fig. 5 again for any other design.

use std::path::{Path, PathBuf};

use serde::Serialize;
use sta_core::{bases::Polynomial, CartMotion, LinearDesign, Move, Pendulum};
use sta_sim::Simulator;
use sta_sweep::{
    map, optimal_tf, sweep_tf, Case, Design, Grid, Map, MapSettings, Observer, TfSearch,
};

use crate::chart::{Legend, LineChart, Panel};
use crate::error::PlotError;
use crate::heatmap::Heatmap;
use crate::series::{LineStyle, Series};
use crate::RGBColor;

fn compute<E: std::fmt::Display>(e: E) -> PlotError {
    PlotError::Compute(e.to_string())
}

const GREEN: RGBColor = RGBColor(0, 150, 60);
const BLUE: RGBColor = RGBColor(0, 90, 200);
const RED: RGBColor = RGBColor(210, 30, 30);
const BLACK: RGBColor = RGBColor(0, 0, 0);

/// Fig. 2: x0(t)/d (a) and x0'(t)/d (b) of the paper's protocol for tf = 1.5, 2, 4, 8 s,
/// l = 1 m (the velocity is per unit distance: the paper does not state d and x0' ∝ d).
pub fn fig2(dir: &Path) -> Result<Vec<PathBuf>, PlotError> {
    let p = Pendulum::new(1.0).map_err(compute)?;
    let styles = [
        (1.5, GREEN, LineStyle::Solid),
        (2.0, BLUE, LineStyle::Dashed),
        (4.0, RED, LineStyle::LongDashed),
        (8.0, BLACK, LineStyle::Dotted),
    ];
    let mut a = Panel::new("(a) cart trajectory", "t (s)", "x0(t)/d").legend(Legend::Right);
    let mut b = Panel::new("(b) cart velocity", "t (s)", "x0'(t)/d (1/s)");
    for (tf, color, style) in styles {
        let proto = LinearDesign::new(p, Move::new(1.0, tf).map_err(compute)?, Polynomial::paper())
            .solve()
            .map_err(compute)?;
        let n = 801;
        let t: Vec<f64> = (0..n).map(|i| tf * i as f64 / (n - 1) as f64).collect();
        let x: Vec<f64> = t.iter().map(|&t| proto.cart(t).position).collect();
        let v: Vec<f64> = t.iter().map(|&t| proto.cart(t).velocity).collect();
        let label = format!("tf = {tf} s");
        a.series
            .push(Series::from_xy(&label, &t, &x).color(color).style(style));
        b.series
            .push(Series::from_xy(&label, &t, &v).color(color).style(style));
    }
    LineChart::row(vec![a, b])
        .title("Fig. 2: the paper's cart motion, l = 1 m")
        .write(dir, "fig2_cart")
}

/// Fig. 3: θ(t) of the exact model against the linear one (a) and the phase portrait (b),
/// l = 10 m, d = 2 m, tf = 6 s. Returns the files and Θ of the run (degrees).
pub fn fig3(dir: &Path, sim: &Simulator) -> Result<(Vec<PathBuf>, Option<f64>), PlotError> {
    let p = Pendulum::new(10.0).map_err(compute)?;
    let proto = LinearDesign::new(
        p,
        Move::new(2.0, 6.0).map_err(compute)?,
        Polynomial::paper(),
    )
    .solve()
    .map_err(compute)?;
    let (out, _, tr) = sim.trace(&proto, &p, 1201).map_err(compute)?;
    let deg = |v: &[f64]| v.iter().map(|x| x.to_degrees()).collect::<Vec<_>>();
    let (th, thd) = (deg(&tr.theta), deg(&tr.theta_dot));
    let (tl, tld) = (deg(&tr.theta_linear), deg(&tr.theta_linear_dot));
    let a = Panel::new("(a) swing angle", "t (s)", "θ (deg)")
        .with(Series::from_xy("exact model", &tr.t, &th).color(BLUE))
        .with(
            Series::from_xy("linear model", &tr.t, &tl)
                .color(RED)
                .style(LineStyle::Dashed),
        )
        .legend(Legend::Right);
    let b = Panel::new("(b) phase portrait", "θ (deg)", "θ' (deg/s)")
        .with(Series::from_xy("exact model", &th, &thd).color(BLUE))
        .with(
            Series::from_xy("linear model", &tl, &tld)
                .color(RED)
                .style(LineStyle::Dashed),
        );
    let files = LineChart::row(vec![a, b])
        .title(format!(
            "Fig. 3: l = 10 m, d = 2 m, tf = 6 s (final Θ = {:.4}°)",
            out.fictitious_angle_deg().unwrap_or(f64::NAN)
        ))
        .write(dir, "fig3_theta")?;
    Ok((files, out.fictitious_angle_deg()))
}

/// The minimum of one Fig. 4 curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CurveMinimum {
    /// Panel, `a` or `b`.
    pub panel: char,
    /// d, m.
    pub d: f64,
    /// l, m.
    pub l: f64,
    /// Optimal tf, s.
    pub tf_opt: Option<f64>,
    /// ω tf at the optimum.
    pub omega_tf_opt: Option<f64>,
    /// Least Θ, degrees.
    pub theta_deg: Option<f64>,
    /// Number of local minima over ω tf ∈ [1, 25].
    pub local_minima: usize,
}

/// The (d, l) of the curves of Fig. 4: (a) d = 2, 4, …, 12 m at l = 16 m; (b) l = 10, 12, …,
/// 20 m at d = 5 m.
pub fn fig4_cases() -> Vec<(char, f64, f64)> {
    let mut v: Vec<(char, f64, f64)> = (1..=6).map(|k| ('a', 2.0 * k as f64, 16.0)).collect();
    v.extend((0..6).map(|k| ('b', 5.0, 10.0 + 2.0 * k as f64)));
    v
}

/// Θ against tf for the double pendulum (`l = (1, 1)` m, unit masses) in its unique design
/// `poly:11` (`docs/theory.md` §7): (a) hanging (a crane's hook and load), d = 2 m, and
/// (b) inverted, d = 0.05 m; `points` durations over tf ∈ [1, 8] s, log scale.
pub fn double_pendulum_theta_vs_tf(
    dir: &Path,
    sim: &Simulator,
    points: usize,
) -> Result<Vec<PathBuf>, PlotError> {
    use sta_sweep::{Designer, PlantSpec};
    let tfs = Grid::new("tf", 1.0, 8.0, points.max(2))
        .map_err(compute)?
        .values();
    let design = Designer::default_design();
    let chain = PlantSpec::chain(vec![1.0, 1.0], vec![1.0, 1.0]);
    let mut panels = Vec::new();
    for (title, plant, d, color) in [
        ("(a) hanging, d = 2 m", chain.clone().hanging(), 2.0, BLUE),
        ("(b) inverted, d = 0.05 m", chain.clone(), 0.05, RED),
    ] {
        let case = Case::new(plant, d).map_err(compute)?;
        let pts = sweep_tf(&design, &case, &tfs, sim).map_err(compute)?;
        let xy: Vec<(f64, f64)> = pts
            .iter()
            .map(|q| (q.tf, q.fictitious_angle_deg.unwrap_or(f64::NAN)))
            .collect();
        panels.push(
            Panel::new(title, "tf (s)", "Θ (deg)")
                .log_y()
                .with(Series::new("poly:11", xy).color(color)),
        );
    }
    LineChart::row(panels)
        .title("Θ against the duration, double pendulum l = (1, 1) m (poly:11)")
        .write(dir, "double_pendulum_theta_vs_tf")
}

/// Fig. 4: Θ against tf ∈ [1, 30] s (`points` durations per curve, log scale), with the minimum
/// of every curve found by [`optimal_tf`] over ω tf ∈ [1, 25].
pub fn fig4(
    dir: &Path,
    design: &dyn Design,
    sim: &Simulator,
    points: usize,
) -> Result<(Vec<PathBuf>, Vec<CurveMinimum>), PlotError> {
    let tfs = Grid::new("tf", 1.0, 30.0, points.max(2))
        .map_err(compute)?
        .values();
    let mut a = Panel::new(
        "(a) l = 16 m; d = 2, 4, …, 12 m (bottom to top)",
        "tf (s)",
        "Θ (deg)",
    )
    .log_y()
    .legend(Legend::Right);
    let mut b = Panel::new(
        "(b) d = 5 m; l = 20, 18, …, 10 m (bottom to top)",
        "tf (s)",
        "Θ (deg)",
    )
    .log_y()
    .legend(Legend::Right);
    let mut minima = Vec::new();
    for (i, (panel, d, l)) in fig4_cases().into_iter().enumerate() {
        let p = Pendulum::new(l).map_err(compute)?;
        let case = Case::new(p, d).map_err(compute)?;
        let pts = sweep_tf(design, &case, &tfs, sim).map_err(compute)?;
        let xy: Vec<(f64, f64)> = pts
            .iter()
            .map(|q| (q.tf, q.fictitious_angle_deg.unwrap_or(f64::NAN)))
            .collect();
        let label = if panel == 'a' {
            format!("d = {d} m")
        } else {
            format!("l = {l} m")
        };
        let s = Series::new(label, xy).color(crate::PALETTE[i % 6]);
        if panel == 'a' {
            a.series.push(s);
        } else {
            b.series.push(s);
        }
        let search = TfSearch::omega_range(p.omega(), 1.0, 25.0).map_err(compute)?;
        let best = optimal_tf(design, &case, &search, sim).map_err(compute)?;
        minima.push(CurveMinimum {
            panel,
            d,
            l,
            tf_opt: best.tf_opt,
            omega_tf_opt: best.tf_opt.map(|t| t * p.omega()),
            theta_deg: best.theta,
            local_minima: best.local_minima.len(),
        });
    }
    let files = LineChart::row(vec![a, b])
        .title(format!(
            "Fig. 4: fictitious angle against the duration ({})",
            design.name()
        ))
        .write(dir, "fig4_theta_vs_tf")?;
    Ok((files, minima))
}

/// Fig. 5: the least Θ over tf (searched over ω tf in `settings`) on the grid `d × l`, written
/// as `dir/stem.{svg,png}`.
#[allow(clippy::too_many_arguments)]
pub fn fig5(
    dir: &Path,
    stem: &str,
    design: &dyn Design,
    d: &Grid,
    l: &Grid,
    settings: &MapSettings,
    sim: &Simulator,
    observer: &dyn Observer,
) -> Result<(Vec<PathBuf>, Map), PlotError> {
    let m = map(design, d, l, settings, sim, observer).map_err(compute)?;
    let files = map_figure(&m, &design.name()).write(dir, stem)?;
    Ok((files, m))
}

/// The heatmap of a map's least Θ.
pub fn map_figure(m: &Map, design_name: &str) -> Heatmap {
    let mut h = Heatmap::new(
        m.d.clone(),
        m.l.clone(),
        m.cells.iter().map(|c| c.theta).collect(),
    );
    h.title = format!(
        "Fig. 5: least Θ over tf, ω tf ∈ [{}, {}] ({design_name})",
        m.settings.omega_tf_min, m.settings.omega_tf_max
    );
    h.x_label = "d (m)".into();
    h.y_label = "l (m)".into();
    h.value_label = "min Θ (deg)".into();
    h.missing_label = "falls / no valid tf".into();
    h
}

/// The paper's Fig. 5 grid: d = 1, 2, …, 12 m; l = 2, 4, …, 20 m.
pub fn fig5_grid() -> (Grid, Grid) {
    (
        Grid::new("d", 1.0, 12.0, 12).expect("valid"),
        Grid::new("l", 2.0, 20.0, 10).expect("valid"),
    )
}
