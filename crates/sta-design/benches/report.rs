//! The cost of a simulation report (`sta simulate --format json`): building the report of the
//! paper's Fig. 3 move (`docs/theory.md` §3, §6: l = 10 m, d = 2 m, tf = 6 s) from its outcomes
//! and serialising it to JSON text, beside the simulation itself for scale. Run:
//! `cargo bench -p sta-design --bench report`.

use criterion::{criterion_group, criterion_main, Criterion};
use sta_design::report::{design_params, measured, simulation_report};
use sta_design::{design, DesignSpec, PlantSpec};
use sta_sim::{SimSettings, Simulator};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let spec = DesignSpec::new(PlantSpec::pendulum(10.0), 2.0, 6.0);
    let designed = design(&spec).unwrap();
    let plant = spec.plant.build().unwrap();
    let sim = Simulator::new(SimSettings::default()).unwrap();
    let outcome = sim.simulate(designed.motion(), &*plant).unwrap();
    let linear = sim.simulate_linear(designed.motion(), &*plant).unwrap();
    let figures = measured(designed.motion()).unwrap();

    let mut g = c.benchmark_group("simulation_report_fig3");
    g.bench_function("build_and_serialise", |b| {
        b.iter(|| {
            let report = simulation_report(
                black_box(&outcome),
                black_box(&linear),
                &figures,
                &*plant,
                Some(&designed),
                design_params(&spec),
            );
            black_box(serde_json::to_string_pretty(&report).unwrap())
        })
    });
    // the command line's path: the report as a JSON value (its keys sorted), then the text
    g.bench_function("build_value_and_serialise", |b| {
        b.iter(|| {
            let report = simulation_report(
                black_box(&outcome),
                black_box(&linear),
                &figures,
                &*plant,
                Some(&designed),
                design_params(&spec),
            );
            let value = serde_json::to_value(&report).unwrap();
            black_box(serde_json::to_string_pretty(&value).unwrap())
        })
    });
    g.bench_function("simulate_exact_and_linear", |b| {
        b.iter(|| {
            black_box(sim.simulate(designed.motion(), &*plant).unwrap());
            black_box(sim.simulate_linear(designed.motion(), &*plant).unwrap())
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
