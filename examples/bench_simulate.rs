//! Timings for `benches/scipy_compare.sh` and `docs/benchmarks.md`, printed one JSON object
//! per line: one exact simulation of the paper's Fig. 3 case (`docs/theory.md` §3: l = 10 m,
//! d = 2 m, tf = 6 s) at the given tolerances, and the Fig. 5 map on the 12 × 10 grid
//! (d = 1..12 m, l = 2..20 m) with the optimal tf of every cell refined to 1e-6 s.
//!
//! Usage: `cargo run --release --example bench_simulate -- [rtol] [atol] [repeats] [map|nomap]`

use std::time::Instant;

use sta_core::{bases::Polynomial, LinearDesign, Move, Pendulum};
use sta_sim::{SimSettings, Simulator};
use sta_sweep::{map, Designer, Grid, MapSettings, Silent};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let rtol: f64 = args
        .first()
        .map(|s| s.parse())
        .transpose()?
        .unwrap_or(1e-10);
    let atol: f64 = args.get(1).map(|s| s.parse()).transpose()?.unwrap_or(1e-12);
    let repeats: usize = args.get(2).map(|s| s.parse()).transpose()?.unwrap_or(2000);
    let do_map = args.get(3).map(|s| s != "nomap").unwrap_or(true);

    let pendulum = Pendulum::new(10.0)?;
    let protocol =
        LinearDesign::new(pendulum, Move::new(2.0, 6.0)?, Polynomial::paper()).solve()?;
    let sim = Simulator::new(SimSettings::default().rtol(rtol).atol(atol))?;
    let out = sim.simulate(&protocol, &pendulum)?;
    // warm up, then time the best of several batches
    for _ in 0..repeats / 10 + 1 {
        std::hint::black_box(sim.simulate(&protocol, &pendulum)?);
    }
    let mut best = f64::INFINITY;
    for _ in 0..5 {
        let t0 = Instant::now();
        for _ in 0..repeats {
            std::hint::black_box(sim.simulate(std::hint::black_box(&protocol), &pendulum)?);
        }
        best = best.min(t0.elapsed().as_secs_f64() / repeats as f64);
    }
    // design + simulate, as a sweep does it
    let t0 = Instant::now();
    for _ in 0..repeats {
        let p = LinearDesign::new(pendulum, Move::new(2.0, 6.0)?, Polynomial::paper()).solve()?;
        std::hint::black_box(sim.simulate(&p, &pendulum)?);
    }
    let with_design = t0.elapsed().as_secs_f64() / repeats as f64;
    println!(
        "{{\"case\":\"fig3\",\"rtol\":{rtol:e},\"atol\":{atol:e},\"seconds_per_run\":{best:e},\
         \"seconds_per_design_and_run\":{with_design:e},\"rhs_evaluations\":{},\"accepted_steps\":{},\
         \"theta_final\":{:.15e},\"theta_dot_final\":{:.15e},\"fictitious_angle_deg\":{:.12}}}",
        out.stats.evaluations,
        out.stats.accepted_steps,
        out.theta_final,
        out.theta_dot_final,
        out.fictitious_angle_deg().unwrap_or(f64::NAN)
    );

    if do_map {
        let d = Grid::new("d", 1.0, 12.0, 12)?;
        let l = Grid::new("l", 2.0, 20.0, 10)?;
        let sim = Simulator::new(SimSettings::default())?;
        let design = Designer::paper();
        let settings = MapSettings::default();
        let mut times = Vec::new();
        let mut result = None;
        for _ in 0..3 {
            let t0 = Instant::now();
            result = Some(map(&design, &d, &l, &settings, &sim, &Silent)?);
            times.push(t0.elapsed().as_secs_f64());
        }
        let m = result.expect("ran");
        let valid = m.cells.iter().filter(|c| c.theta.is_some()).count();
        times.sort_by(f64::total_cmp);
        println!(
            "{{\"case\":\"map12x10\",\"threads\":{},\"seconds_best\":{:e},\"seconds_median\":{:e},\
             \"simulations\":{},\"cells\":{},\"valid_cells\":{valid}}}",
            rayon_threads(),
            times[0],
            times[1],
            m.evaluations,
            m.cells.len()
        );
    }
    Ok(())
}

fn rayon_threads() -> usize {
    std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1)
}
