//! Compares ansatz families and objectives on two moves, each row validated by the exact
//! simulator: the paper's Fig. 3 case (l = 10 m, d = 2 m, tf = 6 s) and a harder one
//! (d = 5 m). Prints a table per case and writes x0(t) and x0''(t) of every row as SVG and
//! PNG (default `target/figures/compare_ansatz/`, or the directory given as first argument).
//!
//! `cargo run --release --example compare_ansatz [-- OUT_DIR]`

use std::path::PathBuf;
use std::time::Instant;

use sta_core::{CartMotion, Move, Pendulum};
use sta_optim::{DesignRequest, Limits, Objective, Solution};
use sta_plot::{LineChart, Panel, Series};
use sta_sim::{SimSettings, Simulator};

struct Row {
    label: String,
    request: DesignRequest,
}

fn rows(p: Pendulum, m: Move) -> Vec<Row> {
    let d = m.d();
    let req = |a: &str| DesignRequest::new(p, m, a);
    let track = Limits::none().with_track(-0.13 * d, 1.13 * d);
    vec![
        Row {
            label: "poly7 (paper)".into(),
            request: req("poly7"),
        },
        Row {
            label: "poly:9".into(),
            request: req("poly:9"),
        },
        Row {
            label: "poly:11".into(),
            request: req("poly:11"),
        },
        Row {
            label: "fourier:8 accel-energy".into(),
            request: req("fourier:8"),
        },
        Row {
            label: "bernstein:20 accel-energy".into(),
            request: req("bernstein:20"),
        },
        Row {
            label: "bernstein:20 peak-accel".into(),
            request: req("bernstein:20").with_objective(Objective::PeakAcceleration),
        },
        Row {
            label: format!(
                "bernstein:20 peak-accel, track [{:.2}, {:.2}]",
                -0.13 * d,
                1.13 * d
            ),
            request: req("bernstein:20")
                .with_objective(Objective::PeakAcceleration)
                .with_limits(track),
        },
        Row {
            label: "bernstein:20 peak-accel robust".into(),
            request: req("bernstein:20")
                .with_objective(Objective::PeakAcceleration)
                .with_robust(true),
        },
    ]
}

/// Θ in degrees as a table cell: the pendulum may fall, or leave the measure's range.
fn theta_cell(sim: &Simulator, protocol: &sta_core::Protocol, plant: &Pendulum) -> String {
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
            "| design | peak |v| m/s | peak |a| m/s² | peak |jerk| m/s³ | cart range m | Θ exact ° | Θ l−5 % ° | Θ l−1 % ° | Θ l+1 % ° | Θ l+5 % ° | design ms |"
        );
        println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
        let (mut pos, mut acc) = (
            Panel::new("cart position", "t (s)", "x0 (m)"),
            Panel::new("cart acceleration", "t (s)", "x0'' (m/s²)"),
        );
        for row in rows(pendulum, mv) {
            let start = Instant::now();
            let sol: Solution = match row.request.solve() {
                Ok(s) => s,
                Err(e) => {
                    println!("| {} | design failed: {e} |", row.label);
                    continue;
                }
            };
            let ms = start.elapsed().as_secs_f64() * 1e3;
            let p = &sol.protocol;
            // validation: the cart ends at d, at rest, and the exact model is simulated
            let end = p.cart(mv.tf());
            assert!((end.position - d).abs() < 1e-8 && end.velocity == 0.0);
            let f = &sol.report.peaks;
            let mut cells = vec![theta_cell(&sim, p, &pendulum)];
            for rel in [0.95, 0.99, 1.01, 1.05] {
                cells.push(theta_cell(
                    &sim,
                    p,
                    &pendulum.with_length(pendulum.l() * rel)?,
                ));
            }
            println!(
                "| {} | {:.4} | {:.4} | {:.3} | [{:.3}, {:.3}] | {} | {ms:.2} |",
                row.label,
                f.peak_velocity,
                f.peak_acceleration,
                f.peak_jerk,
                f.min_position,
                f.max_position,
                cells.join(" | "),
            );
            let samples = p.sample(601);
            let t: Vec<f64> = samples.iter().map(|s| s.t).collect();
            let x: Vec<f64> = samples.iter().map(|s| s.cart.position).collect();
            let a: Vec<f64> = samples.iter().map(|s| s.cart.acceleration).collect();
            pos = pos.with(Series::from_xy(row.label.clone(), &t, &x));
            acc = acc.with(Series::from_xy(row.label.clone(), &t, &a));
        }
        let chart = LineChart::row(vec![pos, acc])
            .title(format!("Ansatz comparison: l = 10 m, d = {d} m, tf = 6 s"))
            .size(1600, 650);
        for path in chart.write(&out_dir, case)? {
            println!("\nwrote {}", path.display());
        }
    }
    Ok(())
}
