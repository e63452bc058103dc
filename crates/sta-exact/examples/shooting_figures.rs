//! Accuracy and time of the exact design by shooting (`docs/theory.md` §8) on the chains of
//! the benchmark, each design re-simulated from rest by the project's simulator (separate code:
//! `sta-sim`, the direct form at rtol 1e-13 and 1e-14, the deviation form at rtol 1e-13 and
//! atol 1e-18) and its end state set against the floor that
//! double precision allows on an inverted chain, `ε · e^{ω_N tf} · max|θ|` (T6.2).
//!
//! `cargo run --release -p sta-exact --example shooting_figures [repeats]`

use std::time::Instant;

use sta_core::{Chain, Move, Orientation, Plant};
use sta_exact::shooting::ShootingDesign;
use sta_sim::{Formulation, SimSettings, Simulator};

fn chain(l: &[f64], m: &[f64], orientation: Orientation) -> Chain {
    Chain::new(l.to_vec(), m.to_vec())
        .expect("valid chain")
        .with_orientation(orientation)
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |a, x| a.max(x.abs()))
}

fn end_state(sim: &Simulator, p: &dyn sta_core::CartMotion, plant: &Chain) -> (Vec<f64>, f64) {
    let out = sim.simulate(p, plant).expect("simulates");
    assert!(!out.fell(), "fell");
    let mut end: Vec<f64> = out.links.iter().map(|l| l.theta_final).collect();
    end.extend(out.links.iter().map(|l| l.theta_dot_final));
    (end, out.fictitious_angle_deg().unwrap_or(f64::NAN))
}

fn main() {
    let repeats: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(5);
    let (h, i) = (Orientation::Hanging, Orientation::Inverted);
    let cases = [
        (
            "double hanging l=1,1 d=2 tf=3",
            chain(&[1.0, 1.0], &[1.0, 1.0], h),
            2.0,
            3.0,
        ),
        (
            "double hanging l=5,2 d=8 tf=6",
            chain(&[5.0, 2.0], &[1.0, 1.0], h),
            8.0,
            6.0,
        ),
        (
            "double hanging l=.5,.5 d=1 tf=1.5",
            chain(&[0.5, 0.5], &[1.0, 1.0], h),
            1.0,
            1.5,
        ),
        (
            "double inverted l=1,1 d=.2 tf=2",
            chain(&[1.0, 1.0], &[1.0, 1.0], i),
            0.2,
            2.0,
        ),
        (
            "double inverted l=.8,.5 m=2,1 d=.3 tf=2.5",
            chain(&[0.8, 0.5], &[2.0, 1.0], i),
            0.3,
            2.5,
        ),
        (
            "triple hanging l=1,1,1 d=1 tf=3",
            chain(&[1.0; 3], &[1.0; 3], h),
            1.0,
            3.0,
        ),
        (
            "triple hanging l=1,1,1 d=2 tf=3",
            chain(&[1.0; 3], &[1.0; 3], h),
            2.0,
            3.0,
        ),
        (
            "triple inverted l=1,1,1 d=.05 tf=2",
            chain(&[1.0; 3], &[1.0; 3], i),
            0.05,
            2.0,
        ),
    ];
    let sim = |f, rtol: f64, atol: f64| {
        Simulator::new(
            SimSettings::default()
                .rtol(rtol)
                .atol(atol)
                .formulation(f)
                .max_steps(1_000_000),
        )
        .expect("valid")
    };
    // the deviation form integrates η = θ − θ_ref, of the size of the design's defects: its
    // absolute tolerance must be far below them to resolve anything
    let deviation = sim(Formulation::Deviation, 1e-13, 1e-18);
    let direct13 = sim(Formulation::Direct, 1e-13, 1e-15);
    let direct14 = sim(Formulation::Direct, 1e-14, 1e-16);
    println!("| case | design ms (min of {repeats}) | iterations | segments | largest defect | sim. direct end, rtol 1e-13 | rtol 1e-14 | sim. deviation end | Θ ° (deviation) | max θ rad | e^(ω_N tf) | floor ε·e^(ω_N tf)·max θ |");
    println!("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |");
    for (name, plant, d, tf) in cases {
        let mv = Move::new(d, tf).expect("valid move");
        let mut best = f64::INFINITY;
        let mut p = None;
        for _ in 0..repeats.max(1) {
            let start = Instant::now();
            let q = ShootingDesign::new(plant.clone(), mv)
                .solve()
                .expect("converges");
            best = best.min(start.elapsed().as_secs_f64() * 1e3);
            p = Some(q);
        }
        let p = p.expect("one design");
        let r = p.report();
        let (dev, theta) = end_state(&deviation, &p, &plant);
        let (dir13, _) = end_state(&direct13, &p, &plant);
        let (dir14, _) = end_state(&direct14, &p, &plant);
        let omega = plant
            .flat()
            .modes
            .iter()
            .map(|m| m.omega())
            .fold(0.0, f64::max);
        let amp = if plant.orientation() == Orientation::Inverted {
            (omega * tf).exp()
        } else {
            1.0
        };
        let peak = r.max_abs_theta_deg().to_radians();
        println!(
            "| {name} | {best:.1} | {} | {} | {:.1e} | {:.1e} | {:.1e} | {:.1e} | {theta:.1e} | {peak:.2} | {amp:.1e} | {:.1e} |",
            r.newton_iterations,
            r.shooting_segments,
            r.max_defect,
            max_abs(&dir13),
            max_abs(&dir14),
            max_abs(&dev),
            f64::EPSILON * amp * peak,
        );
    }
}
