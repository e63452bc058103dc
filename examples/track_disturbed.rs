//! The paper's move (l = 10 m, d = 2 m, tf = 6 s, poly7, inverted) on a pole 5 % longer than
//! designed for, with sensor noise; and the inverted double pendulum (l = (1, 1) m, d = 0.05 m,
//! tf = 2 s, poly:11) started 1.5° off on link 1. For each, the three controllers side by side,
//! then a Monte Carlo of `--runs N` (default 1000) draws.
//!
//! ```text
//! cargo run --release --example track_disturbed [-- --runs 1000 --seed 1 --figure docs/figures/tracking_theta.svg]
//! ```
//!
//! `--figure PATH` also writes θ(t) of the three controllers in both cases as an SVG.

use std::sync::Arc;
use std::time::Instant;

use sta_core::{bases, CartMotion, Chain, LinearDesign, Move, Pendulum};
use sta_track::{
    Comparison, MonteCarlo, MonteCarloReport, Run, TrackReport, Tracking, Trial, TvlqrSettings,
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

/// One panel of the figure: θ_1 (deg) against t for the three runs, clipped to ±`limit`.
fn panel(svg: &mut String, x0: f64, title: &str, runs: [&Run; 3], tf: f64, t_end: f64, limit: f64) {
    let (w, h, top, left) = (420.0, 260.0, 40.0, x0 + 50.0);
    let px = |t: f64| left + w * t / t_end;
    let py = |th: f64| top + h * (0.5 - th.clamp(-limit, limit) / (2.0 * limit));
    svg.push_str(&format!(
        "<rect x='{left}' y='{top}' width='{w}' height='{h}' fill='none' stroke='black'/>\n\
         <text x='{}' y='{}' text-anchor='middle' font-size='13'>{title}</text>\n",
        left + w / 2.0,
        top - 12.0
    ));
    for k in 0..=4 {
        let th = -limit + k as f64 * limit / 2.0;
        svg.push_str(&format!(
            "<line x1='{left}' x2='{}' y1='{y}' y2='{y}' stroke='#ddd'/><text x='{}' y='{}' text-anchor='end' font-size='11'>{th:.0}°</text>\n",
            left + w,
            left - 4.0,
            py(th) + 4.0,
            y = py(th)
        ));
    }
    let mut t = 0.0;
    while t <= t_end + 1e-9 {
        svg.push_str(&format!(
            "<text x='{}' y='{}' text-anchor='middle' font-size='11'>{t:.0}</text>\n",
            px(t),
            top + h + 14.0
        ));
        t += if t_end > 4.0 { 2.0 } else { 1.0 };
    }
    svg.push_str(&format!(
        "<line x1='{x}' x2='{x}' y1='{top}' y2='{}' stroke='#888' stroke-dasharray='4 3'/>\n\
         <text x='{}' y='{}' text-anchor='middle' font-size='11'>t (s)</text>\n",
        top + h,
        left + w / 2.0,
        top + h + 30.0,
        x = px(tf)
    ));
    let colours = ["#d62728", "#1f77b4", "#2ca02c"];
    for (run, colour) in runs.iter().zip(colours) {
        let points: Vec<String> = run
            .samples
            .iter()
            .map(|s| format!("{:.2},{:.2}", px(s.t), py(s.x[2].to_degrees())))
            .collect();
        svg.push_str(&format!(
            "<polyline fill='none' stroke='{colour}' stroke-width='1.5' points='{}'/>\n",
            points.join(" ")
        ));
    }
}

/// θ_1(t) of the three controllers for both cases, as an SVG.
fn figure(path: &str, single: [&Run; 3], double: [&Run; 3]) -> std::io::Result<()> {
    let mut svg = String::from(
        "<svg xmlns='http://www.w3.org/2000/svg' width='1000' height='360' font-family='sans-serif'>\n<rect width='1000' height='360' fill='white'/>\n",
    );
    panel(
        &mut svg,
        0.0,
        "paper's move, true l = 10.5 m: θ (deg)",
        single,
        6.0,
        8.0,
        10.0,
    );
    panel(
        &mut svg,
        500.0,
        "double pendulum, θ1(0) = 1.5°: θ1 (deg)",
        double,
        2.0,
        4.0,
        4.0,
    );
    for (k, (name, colour)) in [
        ("open loop", "#d62728"),
        ("feedforward + TVLQR", "#1f77b4"),
        ("LQR only", "#2ca02c"),
    ]
    .iter()
    .enumerate()
    {
        let x = 250.0 + 200.0 * k as f64;
        svg.push_str(&format!(
            "<line x1='{x}' x2='{}' y1='345' y2='345' stroke='{colour}' stroke-width='2'/><text x='{}' y='349' font-size='12'>{name}</text>\n",
            x + 25.0,
            x + 30.0
        ));
    }
    svg.push_str("</svg>\n");
    std::fs::write(path, svg)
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
    let figure_path = args
        .iter()
        .position(|a| a == "--figure")
        .and_then(|i| args.get(i + 1))
        .cloned();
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
    let single_runs = tracking.runs(&truth, &Trial::default().record(true))?;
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
    if let Some(path) = &figure_path {
        let r = tracking.runs(&chain, &trial.clone().record(true))?;
        let s = &single_runs;
        figure(
            path,
            [&s.open_loop, &s.tracked, &s.lqr_only],
            [&r.open_loop, &r.tracked, &r.lqr_only],
        )?;
        println!("\nwrote {path}");
    }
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
    Ok(())
}
