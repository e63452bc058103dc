//! Wall time of one exact simulation (`docs/theory.md` §6), the median of repeated batches:
//! the paper's Fig. 3 case (single pendulum, l = 10 m, d = 2 m, tf = 6 s) and two double
//! pendulums under their unique design (`poly:11`, `docs/theory.md` (T7.9): hanging
//! l = (1, 1) m, d = 2 m, tf = 3 s; inverted l = (1, 1) m, d = 0.05 m, tf = 2 s), each beside the
//! same move of a single pendulum of l = 1 m (`poly7`), all at rtol 1e-10, atol 1e-12. Prints one
//! JSON object per case.
//!
//! Usage: `cargo run --release -p sta-sim --example sim_speed -- [repeats] [batches] [case]`,
//! where `case` is one of `fig3` (alias `single`), `single_hanging`, `double_hanging`,
//! `single_inverted`, `double_inverted`, or absent for all five (a case alone is what an
//! instruction count under `valgrind --tool=callgrind` needs).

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
         \"rhs_evaluations\":{},\"accepted_steps\":{},\"rejected_steps\":{},\
         \"fictitious_angle_deg\":{:.12}}}",
        times[0],
        out.stats.evaluations,
        out.stats.accepted_steps,
        out.stats.rejected_steps,
        out.fictitious_angle_deg().unwrap_or(-1.0)
    );
    Ok(median)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let repeats: usize = args.first().map(|s| s.parse()).transpose()?.unwrap_or(2000);
    let batches: usize = args.get(1).map(|s| s.parse()).transpose()?.unwrap_or(15);
    let only = match args.get(2).map(String::as_str) {
        Some("single") => Some("fig3"),
        other => other,
    };
    let run = |case: &str| only.is_none_or(|o| o == case);
    let sim = Simulator::new(SimSettings::default().rtol(1e-10).atol(1e-12))?;

    let mut fig3_time = None;
    if run("fig3") {
        let pendulum = Pendulum::new(10.0)?;
        let fig3 =
            LinearDesign::new(pendulum, Move::new(2.0, 6.0)?, Polynomial::paper()).solve()?;
        fig3_time = Some(time(
            "fig3_pendulum",
            &sim,
            &fig3,
            &pendulum,
            repeats,
            batches,
        )?);
    }
    for (kind, o, d, tf) in [
        ("hanging", Orientation::Hanging, 2.0, 3.0),
        ("inverted", Orientation::Inverted, 0.05, 2.0),
    ] {
        let mv = Move::new(d, tf)?;
        let mut single_time = None;
        if run(&format!("single_{kind}")) {
            let pendulum = Pendulum::new(1.0)?.with_orientation(o);
            let design = LinearDesign::new(pendulum, mv, Polynomial::paper()).solve()?;
            let name = format!("single_{kind}_l1_d{d}_tf{tf}");
            single_time = Some(time(&name, &sim, &design, &pendulum, repeats, batches)?);
        }
        if run(&format!("double_{kind}")) {
            let chain = Chain::new(vec![1.0, 1.0], vec![1.0, 1.0])?.with_orientation(o);
            let design = LinearDesign::new(chain.clone(), mv, Polynomial::new(11)?).solve()?;
            let name = format!("double_{kind}_l1_1_d{d}_tf{tf}");
            let t = time(&name, &sim, &design, &chain, repeats, batches)?;
            if let Some(f) = fig3_time {
                println!("{{\"case\":\"{name}\",\"ratio_to_fig3\":{:.3}}}", t / f);
            }
            if let Some(s) = single_time {
                println!(
                    "{{\"case\":\"{name}\",\"ratio_to_same_move_single\":{:.3}}}",
                    t / s
                );
            }
        }
    }
    Ok(())
}
