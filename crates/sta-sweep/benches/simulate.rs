//! The simulator's cost per right-hand-side evaluation against a bare loop of the same
//! evaluations (the floor an integrator cannot beat), on the paper's Fig. 3 case
//! (`docs/theory.md` §3, §6: l = 10 m, d = 2 m, tf = 6 s, rtol 1e-10, atol 1e-12).
//!
//! All are reported per evaluation (criterion throughput in elements = evaluations), so the
//! ratio to the bare loop is the integrator's overhead factor; the default DOP853 (the crate's
//! own) runs side by side with `ode_solvers`' DOP853 (time carried in the state). Run: `cargo bench -p sta-sweep --bench simulate`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use sta_core::{bases::Polynomial, CartMotion, LinearDesign, Move, Pendulum};
use sta_sim::{Method, SimSettings, Simulator};
use sta_sweep::{Design, Designer, PlantSpec};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let pendulum = Pendulum::new(10.0).unwrap();
    let mv = Move::new(2.0, 6.0).unwrap();
    let protocol = LinearDesign::new(pendulum, mv, Polynomial::paper())
        .solve()
        .unwrap();
    let sim = Simulator::new(SimSettings::default().rtol(1e-10).atol(1e-12)).unwrap();
    let evals = sim
        .simulate(&protocol, &pendulum)
        .unwrap()
        .stats
        .evaluations as u64;

    let mut g = c.benchmark_group("fig3_rtol1e-10");
    g.throughput(Throughput::Elements(evals));
    g.bench_function(BenchmarkId::new("simulate", evals), |b| {
        b.iter(|| black_box(sim.simulate(black_box(&protocol), &pendulum).unwrap()))
    });
    // the same run with ode_solvers' DOP853 (time carried in the state), the cross-check
    let upstream = Simulator::new(
        SimSettings::default()
            .method(Method::Dop853OdeSolvers)
            .rtol(1e-10)
            .atol(1e-12),
    )
    .unwrap();
    let upstream_evals = upstream
        .simulate(&protocol, &pendulum)
        .unwrap()
        .stats
        .evaluations as u64;
    g.throughput(Throughput::Elements(upstream_evals));
    g.bench_function(
        BenchmarkId::new("simulate_dop853_ode_solvers", upstream_evals),
        |b| b.iter(|| black_box(upstream.simulate(black_box(&protocol), &pendulum).unwrap())),
    );
    g.throughput(Throughput::Elements(evals));
    // the same number of right-hand-side evaluations, θ'' = (g sin θ − x0''(t) cos θ)/l, with
    // nothing around them; θ is fed back so the loop cannot be hoisted
    let ts: Vec<f64> = (0..evals).map(|i| 6.0 * i as f64 / evals as f64).collect();
    g.bench_function(BenchmarkId::new("bare_rhs_loop", evals), |b| {
        b.iter(|| {
            let mut theta = 0.0f64;
            let mut acc = 0.0;
            for &t in &ts {
                let a = protocol.acceleration(black_box(t));
                let dd = pendulum.angular_acceleration(theta, a);
                theta = 1e-3 * dd;
                acc += dd;
            }
            black_box(acc)
        })
    });
    g.finish();

    // what a sweep pays per duration: design (scaled unit solution) and simulation
    let design = Designer::paper();
    let spec = PlantSpec::from(pendulum);
    let mut g = c.benchmark_group("sweep_point");
    g.bench_function("design_and_simulate", |b| {
        b.iter(|| {
            let m = design.motion(&spec, black_box(mv)).unwrap();
            black_box(sim.simulate(&*m, &pendulum).unwrap())
        })
    });
    g.bench_function("full_linear_solve", |b| {
        b.iter(|| {
            black_box(
                LinearDesign::new(pendulum, black_box(mv), Polynomial::paper())
                    .solve()
                    .unwrap(),
            )
        })
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().without_plots().sample_size(30).warm_up_time(std::time::Duration::from_millis(500)).measurement_time(std::time::Duration::from_secs(2));
    targets = bench
}
criterion_main!(benches);
