//! Compares ansatz families, objectives and design methods on two moves, each row validated by
//! the exact simulator: the paper's Fig. 3 case (l = 10 m, d = 2 m, tf = 6 s) and a harder one
//! (d = 5 m). Linear designs (closed form, or optimised with Clarabel) and exact-model designs
//! share one table. Prints a table per case and writes x0(t) and x0''(t) of every row as SVG
//! and PNG (default `target/figures/compare_ansatz/`, or the directory given as first argument).
//!
//! `cargo run --release --example compare_ansatz [-- OUT_DIR]`

use std::path::PathBuf;
use std::time::Instant;

use sta_core::{CartFigures, CartMotion, Move, Pendulum};
use sta_exact::ExactDesign;
use sta_optim::{DesignRequest, Limits, Objective};
use sta_plot::{Legend, LineChart, Panel, Series};
use sta_sim::{SimSettings, Simulator};

/// How a row's design is made.
enum Method {
    /// The linear design in a named ansatz, spare freedom on the least acceleration energy
    /// (`sta_core::LinearDesign`).
    Plain(Pendulum, Move, String),
    /// A linear design by ansatz name, objective, limits (`sta_optim`).
    Linear(DesignRequest),
    /// An exact-model design (`sta_exact`).
    Exact(ExactDesign),
}

impl Method {
    fn solve(&self) -> Result<Box<dyn CartMotion>, String> {
        match self {
            Method::Plain(p, m, name) => sta_core::bases::from_name(name)
                .and_then(|a| sta_core::LinearDesign::new(*p, *m, a).solve())
                .map(|p| Box::new(p) as Box<dyn CartMotion>)
                .map_err(|e| e.to_string()),
            Method::Linear(r) => r
                .solve()
                .map(|s| Box::new(s.protocol) as Box<dyn CartMotion>)
                .map_err(|e| e.to_string()),
            Method::Exact(e) => e
                .solve()
                .map(|p| Box::new(p) as Box<dyn CartMotion>)
                .map_err(|e| e.to_string()),
        }
    }
}

struct Row {
    label: String,
    request: Method,
}

fn rows(p: Pendulum, m: Move) -> Vec<Row> {
    let d = m.d();
    let req = |a: &str| DesignRequest::new(p, m, a);
    let plain = |label: &str| Row {
        label: label.into(),
        request: Method::Plain(p, m, label.split(' ').next().unwrap_or(label).to_string()),
    };
    let lin = |label: &str, r: DesignRequest| Row {
        label: label.into(),
        request: Method::Linear(r),
    };
    let track = Limits::none().with_track(-0.13 * d, 1.13 * d);
    vec![
        plain("poly7 (paper)"),
        plain("poly:9"),
        plain("poly:11"),
        plain("fourier:8 accel-energy"),
        plain("bernstein:20 accel-energy"),
        lin(
            "bernstein:20 peak-accel",
            req("bernstein:20").with_objective(Objective::PeakAcceleration),
        ),
        lin(
            &format!(
                "bernstein:20 peak-accel, track [{:.2}, {:.2}]",
                -0.13 * d,
                1.13 * d
            ),
            req("bernstein:20")
                .with_objective(Objective::PeakAcceleration)
                .with_limits(track),
        ),
        lin(
            "bernstein:20 accel-energy robust",
            req("bernstein:20").with_robust(true),
        ),
        Row {
            label: "exact (θ in poly7)".into(),
            request: Method::Exact(ExactDesign::new(p, m)),
        },
        Row {
            label: "exact robust (θ in poly:9)".into(),
            request: Method::Exact(ExactDesign::new(p, m).robust(true)),
        },
    ]
}

/// Θ in degrees as a table cell: the pendulum may fall, or leave the measure's range.
fn theta_cell(sim: &Simulator, protocol: &dyn CartMotion, plant: &Pendulum) -> String {
    match sim.simulate(protocol, plant) {
        Ok(out) if out.fell_at.is_some() => "fell".into(),
        Ok(out) => match out.fictitious_angle_deg() {
            Some(th) => format!("{th:.3e}"),
            None => "> range".into(),
        },
        Err(e) => format!("error: {e}"),
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out_dir = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("target/figures/compare_ansatz"));
    let sim = Simulator::new(SimSettings::default().rtol(1e-12).atol(1e-14))?;
    let pendulum = Pendulum::new(10.0)?;
    for (case, d) in [("fig3_d2", 2.0), ("hard_d5", 5.0)] {
        let mv = Move::new(d, 6.0)?;
        println!(
            "\n## l = {} m, d = {d} m, tf = {} s (inverted); Θ by DOP853, rtol 1e-12\n",
            pendulum.l(),
            mv.tf()
        );
        println!(
            "| design | peak speed m/s | peak accel. m/s² | peak jerk m/s³ | cart range m | Θ exact ° | Θ l−5 % ° | Θ l−1 % ° | Θ l+1 % ° | Θ l+5 % ° | design time |"
        );
        println!("|---|---|---|---|---|---|---|---|---|---|---|");
        let (mut pos, mut acc) = (
            Panel::new("cart position", "t (s)", "x0 (m)").legend(Legend::Below),
            Panel::new("cart acceleration", "t (s)", "x0'' (m/s²)").legend(Legend::Below),
        );
        for row in rows(pendulum, mv) {
            let start = Instant::now();
            let p = match row.request.solve() {
                Ok(p) => p,
                Err(e) => {
                    println!("| {} | design failed: {e} |", row.label);
                    continue;
                }
            };
            // design time: the median of repeated solves for the fast designs
            let mut times = vec![start.elapsed().as_secs_f64()];
            while times.iter().sum::<f64>() < 0.05 && times.len() < 200 {
                let t0 = Instant::now();
                let _ = row.request.solve();
                times.push(t0.elapsed().as_secs_f64());
            }
            times.sort_by(f64::total_cmp);
            let ms = times[times.len() / 2] * 1e3;
            // validation: the cart ends at d, at rest, and the exact model is simulated
            let end = p.cart(mv.tf());
            assert!((end.position - d).abs() < 1e-8 && end.velocity == 0.0);
            let f = CartFigures::measure(&*p, 20_001);
            let mut cells = vec![theta_cell(&sim, &*p, &pendulum)];
            for rel in [0.95, 0.99, 1.01, 1.05] {
                cells.push(theta_cell(
                    &sim,
                    &*p,
                    &pendulum.with_length(pendulum.l() * rel)?,
                ));
            }
            println!(
                "| {} | {:.4} | {:.4} | {:.3} | [{:.3}, {:.3}] | {} | {} |",
                row.label,
                f.peak_velocity,
                f.peak_acceleration,
                f.peak_jerk,
                f.min_position,
                f.max_position,
                cells.join(" | "),
                if ms < 0.1 {
                    format!("{:.1} µs", ms * 1e3)
                } else {
                    format!("{ms:.2} ms")
                },
            );
            let samples: Vec<(f64, sta_core::CartState)> = (0..601)
                .map(|i| mv.tf() * i as f64 / 600.0)
                .map(|t| (t, p.cart(t)))
                .collect();
            let t: Vec<f64> = samples.iter().map(|s| s.0).collect();
            let x: Vec<f64> = samples.iter().map(|s| s.1.position).collect();
            let a: Vec<f64> = samples.iter().map(|s| s.1.acceleration).collect();
            pos = pos.with(Series::from_xy(row.label.clone(), &t, &x));
            acc = acc.with(Series::from_xy(row.label.clone(), &t, &a));
        }
        let chart = LineChart::row(vec![pos, acc])
            .title(format!("Ansatz comparison: l = 10 m, d = {d} m, tf = 6 s"))
            .size(1800, 900);
        for path in chart.write(&out_dir, case)? {
            println!("\nwrote {}", path.display());
        }
    }
    Ok(())
}
