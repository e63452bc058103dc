//! Wall time of one exact simulation (`docs/theory.md` §6), the median of repeated batches:
//! the paper's Fig. 3 case (single pendulum, l = 10 m, d = 2 m, tf = 6 s) and two double
//! pendulums under their unique design (`poly:11`, SPEC §7: hanging l = (1, 1) m, d = 2 m,
//! tf = 3 s; inverted l = (1, 1) m, d = 0.05 m, tf = 2 s), at rtol 1e-10, atol 1e-12.
//! Prints one JSON object per case.
//!
//! Usage: `cargo run --release -p sta-sim --example sim_speed -- [repeats] [batches] [single]`

use std::time::Instant;

use sta_core::{
    bases::Polynomial, CartMotion, Chain, LinearDesign, Move, Orientation, Pendulum, Plant,
};
use sta_sim::{SimSettings, Simulator};

fn time<M: CartMotion, P: Plant + 'static>(
    name: &str,
    sim: &Simulator,
    motion: &M,
    plant: &P,
    repeats: usize,
    batches: usize,
) -> Result<f64, Box<dyn std::error::Error>> {
    let out = sim.simulate(motion, plant)?;
    for _ in 0..repeats / 10 + 1 {
        std::hint::black_box(sim.simulate(motion, plant)?);
    }
    let mut times = Vec::with_capacity(batches);
    for _ in 0..batches {
        let t0 = Instant::now();
        for _ in 0..repeats {
            std::hint::black_box(sim.simulate(std::hint::black_box(motion), plant)?);
        }
        times.push(t0.elapsed().as_secs_f64() / repeats as f64);
    }
    times.sort_by(f64::total_cmp);
    let median = times[times.len() / 2];
    println!(
        "{{\"case\":\"{name}\",\"seconds_median\":{median:e},\"seconds_min\":{:e},\
         \"rhs_evaluations\":{},\"accepted_steps\":{},\"fictitious_angle_deg\":{:.12}}}",
        times[0],
        out.stats.evaluations,
        out.stats.accepted_steps,
        out.fictitious_angle_deg().unwrap_or(-1.0)
    );
    Ok(median)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let repeats: usize = args.first().map(|s| s.parse()).transpose()?.unwrap_or(2000);
    let batches: usize = args.get(1).map(|s| s.parse()).transpose()?.unwrap_or(15);
    let sim = Simulator::new(SimSettings::default().rtol(1e-10).atol(1e-12))?;

    let pendulum = Pendulum::new(10.0)?;
    let fig3 = LinearDesign::new(pendulum, Move::new(2.0, 6.0)?, Polynomial::paper()).solve()?;
    let single = time("fig3_pendulum", &sim, &fig3, &pendulum, repeats, batches)?;
    if args.get(2).is_some_and(|a| a == "single") {
        return Ok(());
    }

    for (name, o, d, tf) in [
        ("double_hanging_l1_1_d2_tf3", Orientation::Hanging, 2.0, 3.0),
        (
            "double_inverted_l1_1_d0.05_tf2",
            Orientation::Inverted,
            0.05,
            2.0,
        ),
    ] {
        let chain = Chain::new(vec![1.0, 1.0], vec![1.0, 1.0])?.with_orientation(o);
        let design =
            LinearDesign::new(chain.clone(), Move::new(d, tf)?, Polynomial::new(11)?).solve()?;
        let t = time(name, &sim, &design, &chain, repeats, batches)?;
        println!(
            "{{\"case\":\"{name}\",\"ratio_to_single\":{:.3}}}",
            t / single
        );
    }
    Ok(())
}
