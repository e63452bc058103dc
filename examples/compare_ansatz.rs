//! Compares ansatz families, objectives and design methods on two moves, each row validated by
//! the exact simulator: the paper's Fig. 3 case (l = 10 m, d = 2 m, tf = 6 s) and a harder one
//! (d = 5 m). Linear designs (closed form, or optimised with Clarabel) and exact-model designs
//! share one table; every row is made by the facade (`sta_design::design`). Then a table for
//! the double pendulum: a crane's hook and load (hanging), an inverted double pendulum, and a
//! double pendulum of unequal uniform rods (rigid links, `docs/theory.md` §10.1) on a 10 kg cart,
//! hanging and inverted, with the peak force on the cart. The single-pendulum tables give the peak force on the cart that realises each move on the exact
//! model (a 1 kg bob on a 10 kg cart, `docs/theory.md` §10.3). Prints a table per case and
//! writes x0(t) and x0''(t) of every row as SVG
//! and PNG (default `target/figures/compare_ansatz/`, or the directory given as first argument).
//!
//! `cargo run --release --example compare_ansatz [-- OUT_DIR]`

use std::path::PathBuf;
use std::time::Instant;

use sta_core::{CartFigures, CartMotion, Chain, Move, Plant};
use sta_design::{design, DesignChoice, DesignSpec, PlantSpec};
use sta_optim::{Limits, Objective};
use sta_plot::{Legend, LineChart, Panel, Series};
use sta_sim::{SimSettings, Simulator};

/// A row: its label and the design choice, made through the facade (`sta_design::design`).
struct Row {
    label: String,
    choice: DesignChoice,
}

impl Row {
    fn new(label: impl Into<String>, choice: DesignChoice) -> Self {
        Self {
            label: label.into(),
            choice,
        }
    }

    fn solve(&self, plant: &PlantSpec, m: Move) -> Result<Box<dyn CartMotion>, String> {
        let spec = DesignSpec::new(plant.clone(), m.d(), m.tf()).with_choice(self.choice.clone());
        design(&spec)
            .map(|d| d.into_motion())
            .map_err(|e| e.to_string())
    }
}

fn rows(d: f64) -> Vec<Row> {
    let plain = |label: &str| {
        Row::new(
            label,
            DesignChoice::named(label.split(' ').next().unwrap_or(label)),
        )
    };
    let peak = DesignChoice::named("bernstein:20").objective(Objective::PeakAcceleration);
    let track = Limits::none().with_track(-0.13 * d, 1.13 * d);
    vec![
        plain("poly7 (paper)"),
        plain("poly:9"),
        plain("poly:11"),
        plain("fourier:8 accel-energy"),
        plain("bernstein:20 accel-energy"),
        Row::new("bernstein:20 peak-accel", peak.clone()),
        Row::new(
            format!(
                "bernstein:20 peak-accel, track [{:.2}, {:.2}]",
                -0.13 * d,
                1.13 * d
            ),
            peak.limits(track),
        ),
        Row::new(
            "bernstein:20 accel-energy robust",
            DesignChoice::named("bernstein:20").robust(),
        ),
        Row::new("exact (θ in poly7)", DesignChoice::named("exact")),
        Row::new(
            "exact robust (θ in poly:9)",
            DesignChoice::named("exact").robust(),
        ),
    ]
}

/// The double-pendulum rows: the unique design poly:11, and bernstein:24 plain and robust.
fn chain_rows() -> Vec<Row> {
    vec![
        Row::new("poly:11 (unique)", DesignChoice::default()),
        Row::new(
            "bernstein:24 accel-energy",
            DesignChoice::named("bernstein:24"),
        ),
        Row::new(
            "bernstein:24 robust",
            DesignChoice::named("bernstein:24").robust(),
        ),
        Row::new(
            "bernstein:24 peak-accel",
            DesignChoice::named("bernstein:24").objective(Objective::PeakAcceleration),
        ),
        Row::new("exact (shooting, §8)", DesignChoice::named("exact")),
    ]
}

/// Θ in degrees as a table cell: the pendulum may fall, or leave the measure's range.
fn theta_cell(sim: &Simulator, protocol: &dyn CartMotion, plant: &(dyn Plant + 'static)) -> String {
    match sim.simulate(protocol, plant) {
        Ok(out) if out.fell_at.is_some() => "fell".into(),
        Ok(out) => match out.fictitious_angle_deg() {
            Some(th) => format!("{th:.3e}"),
            None => "> range".into(),
        },
        Err(e) => format!("error: {e}"),
    }
}

/// The cart's and the bob's mass for the force column, kg.
const CART_MASS: f64 = 10.0;
const BOB_MASS: f64 = 1.0;

/// The peak force on the cart (N) that realises the move on the exact model of `plant`.
fn force_cell(sim: &Simulator, protocol: &dyn CartMotion, plant: &(dyn Plant + 'static)) -> String {
    match sim.simulate(protocol, plant) {
        Ok(out) if out.fell_at.is_some() => "fell".into(),
        Ok(out) => match out.force {
            Some(f) => format!("{:.3}", f.peak_force_n),
            None => "-".into(),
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
    let pendulum = PlantSpec::pendulum(10.0);
    // the same pendulum as a one-link chain on a cart with a mass: the same angle equation
    let on_cart = Chain::new(vec![10.0], vec![BOB_MASS])?.with_cart(CART_MASS, 0.0)?;
    for (case, d) in [("fig3_d2", 2.0), ("hard_d5", 5.0)] {
        let mv = Move::new(d, 6.0)?;
        println!(
            "\n## l = {} m, d = {d} m, tf = {} s (inverted); Θ by DOP853, rtol 1e-12\n",
            pendulum.stored("l")[0],
            mv.tf()
        );
        println!(
            "| design | peak speed m/s | peak accel. m/s² | peak jerk m/s³ | cart range m | Θ exact ° | Θ l−5 % ° | Θ l−1 % ° | Θ l+1 % ° | Θ l+5 % ° | peak force N ({BOB_MASS} kg on {CART_MASS} kg) | design time |"
        );
        println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
        let (mut pos, mut acc) = (
            Panel::new("cart position", "t (s)", "x0 (m)").legend(Legend::Below),
            Panel::new("cart acceleration", "t (s)", "x0'' (m/s²)").legend(Legend::Below),
        );
        for row in rows(d) {
            let start = Instant::now();
            let p = match row.solve(&pendulum, mv) {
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
                let _ = row.solve(&pendulum, mv);
                times.push(t0.elapsed().as_secs_f64());
            }
            times.sort_by(f64::total_cmp);
            let ms = times[times.len() / 2] * 1e3;
            // validation: the cart ends at d, at rest, and the exact model is simulated
            let end = p.cart(mv.tf());
            assert!((end.position - d).abs() < 1e-8 && end.velocity == 0.0);
            let f = CartFigures::measure(&*p, 20_001);
            let mut cells = vec![theta_cell(&sim, &*p, &*pendulum.build()?)];
            for rel in [0.95, 0.99, 1.01, 1.05] {
                cells.push(theta_cell(&sim, &*p, &*pendulum.scaled(rel)?.build()?));
            }
            cells.push(force_cell(&sim, &*p, &on_cart));
            println!(
                "| {} | {:.4} | {:.4} | {:.3} | [{}, {}] | {} | {} |",
                row.label,
                f.peak_velocity,
                f.peak_acceleration,
                f.peak_jerk,
                metres(f.min_position),
                metres(f.max_position),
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
    // the shooting designs are integrated directly with tolerances on the final state; their
    // end state is near zero, so rtol 1e-14 resolves it where 1e-12 would leave ~1e-11 rad
    let chain_sim = Simulator::new(SimSettings::default().rtol(1e-14).atol(1e-18))?;
    chain_table(&chain_sim)?;
    hoist_table()?;
    diagonal_table()
}

/// The 2-D crane (`docs/theory.md` §11.2): d = (10, 4) m in tf = 12 s on an 8 m rope, the
/// linear design per axis (`sta_design::crane2d`) with the same profile on both axes (a straight
/// move, proportional profiles), with per-axis limits (a bridge slower than its trolley: the
/// profiles differ), with a limit on the acceleration's magnitude, and a start swinging 3° out of
/// the plane; each next to its exact design (shooting with both inputs), all on the exact 2-D
/// model (the spherical pendulum, rtol 1e-12).
fn diagonal_table() -> Result<(), Box<dyn std::error::Error>> {
    use sta_design::crane2d::{design_exact, design_linear, Crane2dSpec, MagnitudeLimits};
    use sta_sim::SwingState;
    let settings = SimSettings::default().rtol(1e-12).atol(1e-15);
    let plant = PlantSpec::pendulum(8.0).hanging();
    println!("\n## the 2-D crane: d = (10, 4) m, tf = 12 s, l = 8 m (hanging, rtol 1e-12)\n");
    println!(
        "| case | design | peak a_x (m/s^2) | peak a_y (m/s^2) | peak |a| (m/s^2) | \
         max rope angle (deg) | Θ exact 2-D (deg) | |end swing| (rad, rad/s) | Newton its | \
         time (ms) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    let basis = DesignChoice::named("bernstein:16");
    let mut cases: Vec<(&str, Crane2dSpec)> = Vec::new();
    cases.push((
        "same profile (poly7)",
        Crane2dSpec::new(plant.clone(), [10.0, 4.0], 12.0, DesignChoice::default()),
    ));
    let mut per_axis = Crane2dSpec::new(plant.clone(), [10.0, 4.0], 12.0, basis.clone());
    per_axis.choice[0].limits = Limits::none().with_a_max(0.5);
    per_axis.choice[1].limits = Limits::none().with_a_max(0.15);
    cases.push(("a_max 0.5, 0.15 per axis", per_axis));
    let mut norm = Crane2dSpec::new(plant.clone(), [10.0, 4.0], 12.0, basis);
    norm.magnitude = MagnitudeLimits {
        a_max: Some(0.45),
        ..MagnitudeLimits::default()
    };
    cases.push(("|a| <= 0.45", norm));
    let mut swinging = Crane2dSpec::new(plant.clone(), [10.0, 4.0], 12.0, DesignChoice::default());
    swinging.start = SwingState {
        beta: 3f64.to_radians(),
        ..SwingState::default()
    };
    cases.push(("start beta = 3 deg", swinging));
    for (case, spec) in &cases {
        let p = spec.pendulum()?;
        for exact in [false, true] {
            let start = Instant::now();
            let (trolley, its) = if exact {
                let e = design_exact(spec, &settings)?;
                (e.trolley, e.iterations.to_string())
            } else {
                (design_linear(spec)?, "-".into())
            };
            let (o, _) = trolley.simulate(&p, spec.start, &settings, &[])?;
            let ms = start.elapsed().as_secs_f64() * 1e3;
            let [fx, fy] = [&trolley.x, &trolley.y]
                .map(|m| CartFigures::measure(m.as_ref(), CartFigures::DEFAULT_POINTS));
            let [_, a, _] = trolley.peak_magnitudes(CartFigures::DEFAULT_POINTS);
            let e = o.end;
            let swing = [e.alpha, e.beta, e.alpha_dot, e.beta_dot]
                .iter()
                .fold(0.0f64, |m, v| m.max(v.abs()));
            println!(
                "| {case} | {} | {:.4} | {:.4} | {:.4} | {:.4} | {} | {:.1e} | {its} | {:.1} |",
                if exact {
                    "exact 2-D"
                } else {
                    "linear per axis"
                },
                fx.peak_acceleration,
                fy.peak_acceleration,
                a,
                o.max_rope_angle.to_degrees(),
                o.fictitious_angle_deg()
                    .map_or("-".into(), |t| format!("{t:.3e}")),
                swing,
                ms,
            );
        }
    }
    Ok(())
}

/// Hoisting during the move (`docs/theory.md` §11.1): d = 20 m in tf = 20 s while the rope goes
/// from 8 m to 3 m, the linear design (the load path d·a1) and the exact one (T11.13)–(T11.16),
/// each made by the facade and simulated by the `Simulator` on the hoisting crane's exact and
/// linear models; the same move at a constant 8 m (today's poly7 and exact designs) beside them.
fn hoist_table() -> Result<(), Box<dyn std::error::Error>> {
    use sta_design::hoist::HoistChoice;
    let sim = Simulator::new(SimSettings::default().rtol(1e-12).atol(1e-15))?;
    let plant = PlantSpec::pendulum(8.0).hanging();
    let built = plant.build()?;
    println!("\n## hoisting: d = 20 m, tf = 20 s, l 8 -> 3 m (hanging, rtol 1e-12)\n");
    println!(
        "| design | l final (m) | peak v (m/s) | peak a (m/s^2) | hoist peak l' (m/s) | \
         hoist peak l'' (m/s^2) | max |θ| (deg) | Θ exact (deg) | exact θ(tf) (rad) | \
         linear θ(tf) (rad) | time (ms) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    for (l1, ansatz) in [
        (3.0, None),
        (3.0, Some("exact")),
        (8.0, None),
        (8.0, Some("exact")),
    ] {
        let choice = DesignChoice {
            ansatz: ansatz.map(str::to_string),
            hoist: Some(HoistChoice {
                l_final: l1,
                start: None,
                end: None,
                v_max: None,
                a_max: None,
            }),
            ..DesignChoice::default()
        };
        let spec = DesignSpec::new(plant.clone(), 20.0, 20.0).with_choice(choice);
        let start = Instant::now();
        let d = design(&spec)?;
        let o = sim.simulate(d.motion(), &*built)?;
        let lin = sim.simulate_linear(d.motion(), &*built)?;
        let ms = start.elapsed().as_secs_f64() * 1e3;
        let f = CartFigures::measure(d.motion(), CartFigures::DEFAULT_POINTS);
        let peaks = d.motion().rope().map(|r| r.peaks());
        let hoist = |v: Option<f64>| v.map_or("0".into(), |v| format!("{v:.4}"));
        println!(
            "| {} | {:.3} | {:.4} | {:.4} | {} | {} | {:.4} | {} | {:.2e} | {:.2e} | {:.1} |",
            d.name(),
            l1,
            f.peak_velocity,
            f.peak_acceleration,
            hoist(peaks.map(|p| p.velocity)),
            hoist(peaks.map(|p| p.acceleration)),
            o.max_abs_theta.to_degrees(),
            o.fictitious_angle_deg()
                .map_or("-".into(), |t| format!("{t:.3e}")),
            o.theta_final,
            lin.theta_final,
            ms,
        );
    }
    Ok(())
}

/// The double pendulum (unit masses): a crane's hook and load, hanging, in two sizes, and an
/// inverted double pendulum; Θ (T7.8) of the exact chain, and at a common length error. The
/// linear designs next to the exact one (multiple shooting, `docs/theory.md` §8).
fn chain_table(sim: &Simulator) -> Result<(), Box<dyn std::error::Error>> {
    let rods = |l: Vec<f64>, m: Vec<f64>| {
        PlantSpec::chain(l, m)
            .with_rods()
            .with_parameter("cart_mass", vec![CART_MASS])
    };
    let cases = [
        (
            "hook and load, hanging",
            PlantSpec::chain(vec![1.0, 1.0], vec![1.0, 1.0]).hanging(),
            2.0,
            3.0,
        ),
        (
            "hook and load, hanging",
            PlantSpec::chain(vec![5.0, 2.0], vec![1.0, 1.0]).hanging(),
            8.0,
            6.0,
        ),
        (
            "inverted",
            PlantSpec::chain(vec![1.0, 1.0], vec![1.0, 1.0]),
            0.05,
            2.0,
        ),
        (
            "uniform rods on a 10 kg cart, hanging",
            rods(vec![1.0, 0.6], vec![2.0, 1.0]).hanging(),
            2.0,
            3.0,
        ),
        (
            "uniform rods on a 10 kg cart, inverted",
            rods(vec![1.0, 0.6], vec![2.0, 1.0]),
            0.05,
            2.0,
        ),
    ];
    for (what, plant, d, tf) in cases {
        let mv = Move::new(d, tf)?;
        println!(
            "\n## {}, {what}: {}, d = {d} m, tf = {tf} s; Θ by DOP853, rtol 1e-12, atol 1e-18\n",
            plant.noun(),
            plant.parameters_text()
        );
        println!("| design | peak speed m/s | peak accel. m/s² | cart range m | max θ1, θ2 ° | peak force N | Θ exact ° | Θ l−1 % ° | Θ l+1 % ° |");
        println!("|---|---|---|---|---|---|---|---|---|");
        for row in chain_rows() {
            let p = match row.solve(&plant, mv) {
                Ok(p) => p,
                Err(e) => {
                    println!("| {} | design failed: {e} |", row.label);
                    continue;
                }
            };
            let end = p.cart(tf);
            assert!((end.position - d).abs() < 1e-8 * d.abs().max(1.0));
            let f = CartFigures::measure(&*p, 20_001);
            let out = sim.simulate(&*p, &*plant.build()?)?;
            let max: Vec<String> = out
                .links
                .iter()
                .map(|k| format!("{:.2}", k.max_abs_theta.to_degrees()))
                .collect();
            let mut cells = vec![
                force_cell(sim, &*p, &*plant.build()?),
                theta_cell(sim, &*p, &*plant.build()?),
            ];
            for rel in [0.99, 1.01] {
                cells.push(theta_cell(sim, &*p, &*plant.scaled(rel)?.build()?));
            }
            println!(
                "| {} | {:.4} | {:.4} | [{}, {}] | {} | {} |",
                row.label,
                f.peak_velocity,
                f.peak_acceleration,
                metres(f.min_position),
                metres(f.max_position),
                max.join(", "),
                cells.join(" | "),
            );
        }
    }
    Ok(())
}

/// A position to the millimetre, a rounding-level dip below zero shown as 0.000 (not -0.000).
fn metres(x: f64) -> String {
    let s = format!("{x:.3}");
    if s == "-0.000" {
        "0.000".to_string()
    } else {
        s
    }
}
