//! The 2-D crane's exact design against a planar one (`docs/theory.md` §11.2;
//! `docs/benchmarks.md`, section "The 2-D crane"): the diagonal move d = (10, 4) m in tf = 12 s
//! on the hanging crane of l = 8 m, designed by shooting with both inputs (T11.38)–(T11.40) and
//! simulated on the exact 2-D model, against the planar move of the same length along the line
//! designed exactly (the one-link inversion of §5, and multiple shooting of §8) and simulated
//! by the `Simulator`; every run at rtol 1e-12, atol 1e-15.
//!
//! Run: `cargo bench -p sta-design --bench crane2d`.

use criterion::{criterion_group, criterion_main, Criterion};
use sta_design::crane2d::{design_exact, Crane2dSpec};
use sta_design::{design, DesignChoice, DesignSpec, PlantSpec};
use sta_sim::{SimSettings, Simulator, SwingState};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let settings = SimSettings::default().rtol(1e-12).atol(1e-15);
    let sim = Simulator::new(settings).unwrap();
    let plant = PlantSpec::pendulum(8.0).hanging();
    let built = plant.build().unwrap();
    let big = 10f64.hypot(4.0);
    let mut g = c.benchmark_group("crane2d/exact design+simulate");
    g.sample_size(20);
    for (name, ansatz) in [
        ("planar, exact (inversion)", "exact"),
        ("planar, exact-shooting", "exact-shooting"),
    ] {
        let s = DesignSpec::new(plant.clone(), big, 12.0).with_choice(DesignChoice::named(ansatz));
        g.bench_function(name, |b| {
            b.iter(|| {
                let d = design(&s).unwrap();
                black_box(sim.simulate(d.motion(), &*built).unwrap().theta_final)
            })
        });
    }
    let spec = Crane2dSpec::new(plant.clone(), [10.0, 4.0], 12.0, DesignChoice::default());
    let p = spec.pendulum().unwrap();
    g.bench_function("2-D, exact (shooting with both inputs)", |b| {
        b.iter(|| {
            let e = design_exact(&spec, &settings).unwrap();
            let (o, _) = e
                .trolley
                .simulate(&p, SwingState::default(), &settings, &[])
                .unwrap();
            black_box(o.end)
        })
    });
    g.finish();
}

criterion_group! {
    name = benches;
    // no plots: criterion's plotting needs system fonts
    config = Criterion::default().without_plots();
    targets = bench
}
criterion_main!(benches);
