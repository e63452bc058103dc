//! Speed of sta-track: the Riccati solve plus one closed-loop run (single and double inverted
//! pendulum), and 1000-run Monte Carlo studies.
//!
//! ```text
//! cargo bench -p sta-track --bench track
//! ```

use std::hint::black_box;
use std::sync::Arc;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use sta_core::{bases, CartMotion, Chain, LinearDesign, Move, Pendulum};
use sta_track::{simulate, MonteCarlo, Tracking, Trial, Tvlqr, TvlqrSettings};

fn paper() -> Arc<dyn CartMotion> {
    Arc::new(
        LinearDesign::new(
            Pendulum::new(10.0).unwrap(),
            Move::new(2.0, 6.0).unwrap(),
            bases::from_name("poly7").unwrap(),
        )
        .solve()
        .unwrap(),
    )
}

fn double() -> (Chain, Arc<dyn CartMotion>) {
    let chain = Chain::new(vec![1.0, 1.0], vec![1.0, 1.0]).unwrap();
    let design = LinearDesign::new(
        chain.clone(),
        Move::new(0.05, 2.0).unwrap(),
        bases::from_name("poly:11").unwrap(),
    )
    .solve()
    .unwrap();
    (chain, Arc::new(design))
}

fn riccati_and_run(c: &mut Criterion) {
    let settings = TvlqrSettings::default();
    let single = paper();
    let truth = Pendulum::new(10.5).unwrap();
    let (chain, dbl) = double();
    let mut g = c.benchmark_group("riccati + closed loop");
    g.measurement_time(Duration::from_secs(4));
    for (name, trial) in [
        ("continuous", Trial::default()),
        (
            "100 Hz, noise",
            Trial::default().rate_hz(100.0).noise_deg(0.05),
        ),
    ] {
        g.bench_function(format!("single pendulum, {name}"), |b| {
            b.iter(|| {
                let t = Tvlqr::new(single.clone(), &settings).unwrap();
                black_box(simulate(&truth, &t, 6.0, 2.0, &trial).unwrap())
            })
        });
        let trial = trial.theta0_deg(vec![1.5, 0.0]);
        g.bench_function(format!("double pendulum, {name}"), |b| {
            b.iter(|| {
                let t = Tvlqr::new(dbl.clone(), &settings).unwrap();
                black_box(simulate(&chain, &t, 2.0, 0.05, &trial).unwrap())
            })
        });
    }
    g.bench_function("single pendulum, Riccati alone", |b| {
        b.iter(|| black_box(Tvlqr::new(single.clone(), &settings).unwrap()))
    });
    g.bench_function("double pendulum, Riccati alone", |b| {
        b.iter(|| black_box(Tvlqr::new(dbl.clone(), &settings).unwrap()))
    });
    g.finish();
}

fn monte_carlo(c: &mut Criterion) {
    let settings = TvlqrSettings::default();
    let mut g = c.benchmark_group("monte carlo, 1000 runs x 3 controllers");
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(20));
    let single = Tracking::new(paper(), &settings).unwrap();
    let pendulum = Pendulum::new(10.0).unwrap();
    let mc = MonteCarlo::default()
        .runs(1000)
        .seed(1)
        .l_error_std(0.05)
        .theta0_std_deg(0.5);
    let trial = Trial::default().rate_hz(100.0).noise_deg(0.05);
    g.bench_function("single pendulum, 100 Hz", |b| {
        b.iter(|| black_box(mc.run(&single, &pendulum, &trial).unwrap()))
    });
    let (chain, dbl) = double();
    let dbl = Tracking::new(dbl, &settings).unwrap();
    let mc = mc.l_error_std(0.02);
    let trial = Trial::default().rate_hz(200.0).noise_deg(0.02);
    g.bench_function("double pendulum, 200 Hz", |b| {
        b.iter(|| black_box(mc.run(&dbl, &chain, &trial).unwrap()))
    });
    g.finish();
}

criterion_group!(benches, riccati_and_run, monte_carlo);
criterion_main!(benches);
