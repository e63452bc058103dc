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
}

criterion_group!(benches, bench);
criterion_main!(benches);
