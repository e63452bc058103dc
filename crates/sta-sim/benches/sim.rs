//! The simulator's wall time on the paper's Fig. 3 case (single pendulum, l = 10 m, d = 2 m,
//! tf = 6 s, poly7; `docs/theory.md` §3, §6) and on two double pendulums under their unique
//! design (`poly:11`, `docs/theory.md` (T7.9): hanging l = (1, 1) m, d = 2 m, tf = 3 s;
//! inverted l = (1, 1) m, d = 0.05 m, tf = 2 s), each beside the same move of a single pendulum
//! of l = 1 m (poly7), all at rtol 1e-10, atol 1e-12 (DOP853). The benchmark id carries the
//! number of right-hand-side evaluations, so the time per evaluation can be read off. The Fig. 3
//! case and the hanging double are also run on their plant behind an `Arc<dyn Plant>`, as the
//! CLI, the sweeps and the Python package hold it (`_dyn`): the same compiled path, so the same
//! time.
//!
//! `rods_rtol1e-10`: a chain of uniform rods (`docs/theory.md` §10.1: c = L/2, J = m L²/12),
//! undamped and with damped joints (§10.2), beside the point-mass chain of the same links
//! (2 links: l = (1, 0.6) m, m = (2, 1) kg, d = 1 m, tf = 3 s; 3 links: l = (1, 0.7, 0.5) m,
//! m = (1, 2, 0.5) kg, d = 1.5 m, tf = 4 s; hanging, each under its own unique design
//! `poly:(4N+3)`): the same compiled kernel reads other coefficients, so a run should cost what
//! the point chain's costs per evaluation.
//!
//! Run: `cargo bench -p sta-sim --bench sim`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use sta_core::{bases::Polynomial, Chain, LinearDesign, Move, Orientation, Pendulum, Plant};
use sta_sim::{SimSettings, Simulator};
use std::hint::black_box;
use std::sync::Arc;

fn bench(c: &mut Criterion) {
    let sim = Simulator::new(SimSettings::default().rtol(1e-10).atol(1e-12)).unwrap();

    let pendulum = Pendulum::new(10.0).unwrap();
    let fig3 = LinearDesign::new(pendulum, Move::new(2.0, 6.0).unwrap(), Polynomial::paper())
        .solve()
        .unwrap();
    let evals = sim.simulate(&fig3, &pendulum).unwrap().stats.evaluations;
    let mut g = c.benchmark_group("fig3_rtol1e-10");
    g.bench_function(BenchmarkId::new("simulate", evals), |b| {
        b.iter(|| black_box(sim.simulate(black_box(&fig3), &pendulum).unwrap()))
    });
    let behind: Arc<dyn Plant> = Arc::new(pendulum);
    g.bench_function(BenchmarkId::new("simulate_dyn", evals), |b| {
        b.iter(|| black_box(sim.simulate(black_box(&fig3), &*behind).unwrap()))
    });
    g.finish();

    let mut g = c.benchmark_group("double_rtol1e-10");
    for (name, o, d, tf) in [
        ("hanging_l1_1_d2_tf3", Orientation::Hanging, 2.0, 3.0),
        ("inverted_l1_1_d0.05_tf2", Orientation::Inverted, 0.05, 2.0),
    ] {
        let chain = Chain::new(vec![1.0, 1.0], vec![1.0, 1.0])
            .unwrap()
            .with_orientation(o);
        let design = LinearDesign::new(
            chain.clone(),
            Move::new(d, tf).unwrap(),
            Polynomial::new(11).unwrap(),
        )
        .solve()
        .unwrap();
        let evals = sim.simulate(&design, &chain).unwrap().stats.evaluations;
        g.bench_function(BenchmarkId::new(name, evals), |b| {
            b.iter(|| black_box(sim.simulate(black_box(&design), &chain).unwrap()))
        });
        if o == Orientation::Hanging {
            let behind: Arc<dyn Plant> = Arc::new(chain.clone());
            g.bench_function(BenchmarkId::new(format!("{name}_dyn"), evals), |b| {
                b.iter(|| black_box(sim.simulate(black_box(&design), &*behind).unwrap()))
            });
        }
        // the same move of one link of the first link's length, the reference of the 3× bound
        let single = Pendulum::new(1.0).unwrap().with_orientation(o);
        let design = LinearDesign::new(single, Move::new(d, tf).unwrap(), Polynomial::paper())
            .solve()
            .unwrap();
        let evals = sim.simulate(&design, &single).unwrap().stats.evaluations;
        let name = format!("single_{}", name.replace("_l1_1", "_l1"));
        g.bench_function(BenchmarkId::new(name, evals), |b| {
            b.iter(|| black_box(sim.simulate(black_box(&design), &single).unwrap()))
        });
    }
    g.finish();

    let mut g = c.benchmark_group("rods_rtol1e-10");
    for (l, m, d, tf) in [
        (vec![1.0, 0.6], vec![2.0, 1.0], 1.0, 3.0),
        (vec![1.0, 0.7, 0.5], vec![1.0, 2.0, 0.5], 1.5, 4.0),
    ] {
        let n = l.len();
        let point = Chain::new(l.clone(), m.clone())
            .unwrap()
            .with_orientation(Orientation::Hanging);
        let rods = point
            .clone()
            .with_bodies(
                l.iter().map(|x| 0.5 * x).collect(),
                l.iter().zip(&m).map(|(x, w)| w * x * x / 12.0).collect(),
            )
            .unwrap();
        let damped = rods
            .clone()
            .with_damping((0..n).map(|k| 0.2 / (k + 1) as f64).collect())
            .unwrap();
        for (kind, chain) in [("point", point), ("rods", rods), ("rods_damped", damped)] {
            let design = LinearDesign::new(
                chain.clone(),
                Move::new(d, tf).unwrap(),
                Polynomial::new(4 * n + 3).unwrap(),
            )
            .solve()
            .unwrap();
            let evals = sim.simulate(&design, &chain).unwrap().stats.evaluations;
            g.bench_function(BenchmarkId::new(format!("{kind}_{n}"), evals), |b| {
                b.iter(|| black_box(sim.simulate(black_box(&design), &chain).unwrap()))
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
