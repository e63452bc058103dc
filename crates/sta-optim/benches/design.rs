//! Design time: every unique-solution ansatz (the generic builder, `docs/theory.md` (T4.3)),
//! the closed-form least-energy design, and the Clarabel LP for least peak acceleration on a
//! 500-point grid (T4.5), including its check-grid measurement, alone and under track limits
//! (T4.6).

use criterion::{criterion_group, criterion_main, Criterion};
use sta_core::{bases, LinearDesign, Move, Pendulum};
use sta_optim::{DesignRequest, Limits, Objective, OptimSettings};
use std::hint::black_box;

fn unique(c: &mut Criterion) {
    let (p, m) = (Pendulum::new(10.0).unwrap(), Move::new(2.0, 6.0).unwrap());
    let mut g = c.benchmark_group("design/unique");
    for name in ["poly7", "poly:9", "poly:11", "fourier:4", "bernstein:7"] {
        let design = LinearDesign::with_shared_ansatz(p, m, bases::from_name(name).unwrap().into());
        g.bench_function(name, |b| b.iter(|| black_box(design.solve().unwrap())));
    }
    g.finish();
}

fn optimised(c: &mut Criterion) {
    let (p, m) = (Pendulum::new(10.0).unwrap(), Move::new(2.0, 6.0).unwrap());
    let mut g = c.benchmark_group("design/optimised");
    g.sample_size(30);
    let energy =
        LinearDesign::with_shared_ansatz(p, m, bases::from_name("bernstein:20").unwrap().into());
    g.bench_function("bernstein:20 accel-energy (core, closed form)", |b| {
        b.iter(|| black_box(energy.solve().unwrap()))
    });
    let lp = DesignRequest::new(p, m, "bernstein:20").with_objective(Objective::PeakAcceleration);
    g.bench_function("bernstein:20 peak-accel (Clarabel LP, 500 points)", |b| {
        b.iter(|| black_box(lp.solve().unwrap()))
    });
    let full = OptimSettings::builder()
        .coarse_start(false)
        .build()
        .unwrap();
    let lp_full = lp.clone().with_settings(full);
    g.bench_function(
        "bernstein:20 peak-accel, one solve on all 500 points",
        |b| b.iter(|| black_box(lp_full.solve().unwrap())),
    );
    let track = lp
        .clone()
        .with_limits(Limits::none().with_track(-0.26, 2.26));
    g.bench_function("bernstein:20 peak-accel, track [-0.26, 2.26]", |b| {
        b.iter(|| black_box(track.solve().unwrap()))
    });
    let d5 = Move::new(5.0, 6.0).unwrap();
    let track5 = DesignRequest::new(p, d5, "bernstein:20")
        .with_objective(Objective::PeakAcceleration)
        .with_limits(Limits::none().with_track(-0.65, 5.65));
    g.bench_function("bernstein:20 peak-accel, d = 5, track [-0.65, 5.65]", |b| {
        b.iter(|| black_box(track5.solve().unwrap()))
    });
    g.finish();
}

criterion_group! {
    name = benches;
    // plots need system fonts; the figures here are the numbers
    config = Criterion::default()
        .without_plots()
        .warm_up_time(std::time::Duration::from_millis(500))
        .measurement_time(std::time::Duration::from_secs(2));
    targets = unique, optimised
}
criterion_main!(benches);
