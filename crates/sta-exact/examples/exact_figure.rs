//! Writes `docs/figures/exact_design.svg`: θ(t) and x0(t) of the paper's protocol and of the
//! exact design for d = 10 m, l = 10 m, tf = 6 s, both simulated on the exact model.
//!
//! `cargo run --release -p sta-exact --example exact_figure [OUT_DIR [png]]`

use sta_core::bases::Polynomial;
use sta_core::{CartMotion, LinearDesign, Move, Pendulum};
use sta_exact::ExactDesign;
use sta_plot::{LineChart, LineStyle, Panel, Series};
use sta_sim::{SimSettings, Simulator};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "docs/figures".into());
    let (pendulum, mv) = (Pendulum::new(10.0)?, Move::new(10.0, 6.0)?);
    let paper = LinearDesign::new(pendulum, mv, Polynomial::paper()).solve()?;
    let exact = ExactDesign::new(pendulum, mv).solve()?;
    let sim = Simulator::new(SimSettings::default().rtol(1e-12).atol(1e-14))?;
    let n = 301;
    let (po, _, pt) = sim.trace(&paper, &pendulum, n)?;
    let (eo, _, et) = sim.trace(&exact, &pendulum, n)?;
    let deg = |v: &[f64]| v.iter().map(|x| x.to_degrees()).collect::<Vec<_>>();
    let t: Vec<f64> = pt.t.clone();
    let x_paper: Vec<f64> = t.iter().map(|&s| paper.cart(s).position).collect();
    let x_exact: Vec<f64> = t.iter().map(|&s| exact.cart(s).position).collect();
    let th_design: Vec<f64> = t
        .iter()
        .map(|&s| exact.designed_angle(s)[0].to_degrees())
        .collect();
    let label = |name: &str, o: &sta_sim::Outcome| match o.fictitious_angle_deg() {
        Some(v) if v >= 0.01 => format!("{name} (Θ = {v:.1}°)"),
        Some(v) => format!("{name} (Θ = {v:.1e}°)"),
        None => format!("{name} (Θ out of range)"),
    };
    let chart = LineChart::row(vec![
        Panel::new("pendulum angle, exact model", "t (s)", "θ (deg)")
            .with(Series::from_xy(
                label("paper's protocol", &po),
                &pt.t,
                &deg(&pt.theta),
            ))
            .with(Series::from_xy(
                label("exact design", &eo),
                &et.t,
                &deg(&et.theta),
            ))
            .with(
                Series::from_xy("exact design: prescribed θ", &t, &th_design)
                    .style(LineStyle::Dashed),
            ),
        Panel::new("cart position", "t (s)", "x0 (m)")
            .with(Series::from_xy("paper's protocol", &t, &x_paper))
            .with(Series::from_xy("exact design", &t, &x_exact)),
    ])
    .title("d = 10 m, l = 10 m, tf = 6 s (inverted)")
    .size(1100, 420);
    std::fs::create_dir_all(&dir)?;
    chart.write_svg(&std::path::Path::new(&dir).join("exact_design.svg"))?;
    if std::env::args().nth(2).as_deref() == Some("png") {
        chart.write_png(&std::path::Path::new(&dir).join("exact_design.png"))?;
    }
    println!(
        "paper Θ = {:?}°, exact Θ = {:?}°, max |θ| paper {:.2}°, exact {:.2}°",
        po.fictitious_angle_deg(),
        eo.fictitious_angle_deg(),
        po.max_abs_theta.to_degrees(),
        exact.report().max_theta_deg
    );
    Ok(())
}
