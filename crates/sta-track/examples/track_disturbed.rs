//! The paper's move (l = 10 m, d = 2 m, tf = 6 s, poly7, inverted) on a pole 5 % longer than
//! designed for, with sensor noise; and the inverted double pendulum (l = (1, 1) m, d = 0.05 m,
//! tf = 2 s, poly:11) started 1.5° off on link 1. For each, the three controllers side by side,
//! then a Monte Carlo of `--runs N` (default 1000) draws.
//!
//! ```text
//! cargo run --release -p sta-track --example track_disturbed [-- --runs 1000 --seed 1]
//! ```

use std::sync::Arc;
use std::time::Instant;

use sta_core::{bases, CartMotion, Chain, LinearDesign, Move, Pendulum, Plant};
use sta_track::{
    Comparison, MonteCarlo, MonteCarloReport, TrackReport, Tracking, Trial, TvlqrSettings,
};

fn opt(v: Option<f64>) -> String {
    v.map_or("—".into(), |x| format!("{x:.4}"))
}

fn row(name: &str, r: &TrackReport) {
    println!(
        "| {name:<19} | {:>9} | {:>9} | {:>5} | {:>7} | {:>8.4} | {:>7.3} | {:>7.3} … {:<6.3} | {:>7.3} | {:>5.3} |",
        opt(r.fictitious_angle_deg),
        opt(r.fictitious_angle_settled_deg),
        if r.fell { "yes" } else { "no" },
        r.fell_at_s.map_or("—".into(), |t| format!("{t:.2}")),
        r.cart_final_error_m,
        r.peak_acceleration_m_s2,
        r.cart_min_m,
        r.cart_max_m,
        r.max_abs_theta_deg,
        r.saturated_fraction,
    );
}

fn table(title: &str, c: &Comparison) {
    println!("\n{title}\n");
    println!("| controller          | Θ(tf) °   | Θ settl. ° | fell | fell at | x0 err m | peak u  | cart range m     | max θ ° | sat.  |");
    println!("|---------------------|-----------|-----------|------|---------|----------|---------|------------------|---------|-------|");
    row("open loop", &c.open_loop);
    row("feedforward + TVLQR", &c.tracked);
    row("LQR only", &c.lqr_only);
}

fn mc_table(title: &str, r: &MonteCarloReport, seconds: f64) {
    println!(
        "\n{title}: {} runs, seed {}, length error σ = {}, θ0 σ = {}°, {seconds:.2} s\n",
        r.runs, r.seed, r.uncertainty.l_error_std, r.uncertainty.theta0_std_deg
    );
    println!("| controller          | success | fell  | Θ(tf) p50 / p95 / max ° | Θ settled p50 / p95 / max ° | peak u p95 m/s² | max θ p95 ° |");
    println!("|---------------------|---------|-------|-------------------------|-----------------------------|-----------------|-------------|");
    let q = &r.quantiles;
    for (name, s, f, q) in [
        (
            "open loop",
            r.success_rate.open_loop,
            r.fell_rate.open_loop,
            &q.open_loop,
        ),
        (
            "feedforward + TVLQR",
            r.success_rate.tracked,
            r.fell_rate.tracked,
            &q.tracked,
        ),
        (
            "LQR only",
            r.success_rate.lqr_only,
            r.fell_rate.lqr_only,
            &q.lqr_only,
        ),
    ] {
        let three =
            |x: &sta_track::Quantiles| format!("{} / {} / {}", opt(x.p50), opt(x.p95), opt(x.max));
        println!(
            "| {name:<19} | {:>6.1}% | {:>4.1}% | {:<23} | {:<27} | {:>15} | {:>11} |",
            100.0 * s,
            100.0 * f,
            three(&q.fictitious_angle_deg),
            three(&q.fictitious_angle_settled_deg),
            opt(q.peak_acceleration_m_s2.p95),
            opt(q.max_abs_theta_deg.p95),
        );
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let value = |flag: &str, default: f64| -> f64 {
        args.iter()
            .position(|a| a == flag)
            .and_then(|i| args.get(i + 1))
            .and_then(|v| v.parse().ok())
            .unwrap_or(default)
    };
    let runs = value("--runs", 1000.0) as usize;
    let seed = value("--seed", 1.0) as u64;
    let settings = TvlqrSettings::default();

    // the paper's move, pole 5 % longer, 0.05° noise at 100 Hz
    let pendulum = Pendulum::new(10.0)?;
    let design: Arc<dyn CartMotion> = Arc::new(
        LinearDesign::new(pendulum, Move::new(2.0, 6.0)?, bases::from_name("poly7")?).solve()?,
    );
    let tracking = Tracking::new(design, &settings)?;
    let truth = Pendulum::new(10.5)?;
    table(
        "Paper's move (l = 10 m, d = 2 m, tf = 6 s, poly7), true l = 10.5 m, continuous controller",
        &tracking.compare(&truth, &Trial::default())?,
    );
    let noisy = Trial::default().rate_hz(100.0).noise_deg(0.05).seed(seed);
    table(
        "Same, sampled at 100 Hz with 0.05° angle noise",
        &tracking.compare(&truth, &noisy)?,
    );
    let mc = MonteCarlo::default()
        .runs(runs)
        .seed(seed)
        .l_error_std(0.05)
        .theta0_std_deg(0.5);
    let start = Instant::now();
    let report = mc.run(&tracking, &pendulum, &noisy)?;
    mc_table(
        "Monte Carlo, paper's move, 100 Hz, noise 0.05°",
        &report,
        start.elapsed().as_secs_f64(),
    );

    // the inverted double pendulum, 1.5° on link 1
    let chain = Chain::new(vec![1.0, 1.0], vec![1.0, 1.0])?;
    let design: Arc<dyn CartMotion> = Arc::new(
        LinearDesign::new(
            chain.clone(),
            Move::new(0.05, 2.0)?,
            bases::from_name("poly:11")?,
        )
        .solve()?,
    );
    let tracking = Tracking::new(design, &settings)?;
    let trial = Trial::default().theta0_deg(vec![1.5, 0.0]);
    table(
        "Inverted double pendulum (l = (1, 1) m, d = 0.05 m, tf = 2 s, poly:11), θ1(0) = 1.5°",
        &tracking.compare(&chain, &trial)?,
    );
    let noisy = Trial::default().rate_hz(200.0).noise_deg(0.02).seed(seed);
    let mc = MonteCarlo::default()
        .runs(runs)
        .seed(seed)
        .l_error_std(0.02)
        .theta0_std_deg(0.5);
    let start = Instant::now();
    let report = mc.run(&tracking, &chain, &noisy)?;
    mc_table(
        "Monte Carlo, double pendulum, 200 Hz, noise 0.02°",
        &report,
        start.elapsed().as_secs_f64(),
    );
    let _ = chain.coordinates();
    Ok(())
}
