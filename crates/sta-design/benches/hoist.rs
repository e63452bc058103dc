//! Hoisting against a constant length (`docs/theory.md` §11.1; `docs/benchmarks.md`, section
//! "Hoisting"): the move, d = 20 m in tf = 20 s on the hanging crane of l = 8 m, designed
//! through the facade (`sta_design::design`) and simulated on the exact and linear models by
//! the `Simulator` (rtol 1e-10, atol 1e-12), with the rope going 8 → 3 m and at 8 m throughout;
//! the linear designs (the load path `d·a1`, `poly7`) and the exact ones (the hoist's inversion
//! (T11.13)–(T11.16), the one-link inversion of §5).
//!
//! Run: `cargo bench -p sta-design --bench hoist`.

use criterion::{criterion_group, criterion_main, Criterion};
use sta_design::hoist::HoistChoice;
use sta_design::{design, DesignChoice, DesignSpec, PlantSpec};
use sta_sim::{SimSettings, Simulator};
use std::hint::black_box;

fn spec(ansatz: Option<&str>, l_final: Option<f64>) -> DesignSpec {
    let choice = DesignChoice {
        ansatz: ansatz.map(str::to_string),
        hoist: l_final.map(|l_final| HoistChoice {
            l_final,
            start: None,
            end: None,
            v_max: None,
            a_max: None,
        }),
        ..DesignChoice::default()
    };
    DesignSpec::new(PlantSpec::pendulum(8.0).hanging(), 20.0, 20.0).with_choice(choice)
}

fn bench(c: &mut Criterion) {
    let sim = Simulator::new(SimSettings::default().rtol(1e-10).atol(1e-12)).unwrap();
    let plant = PlantSpec::pendulum(8.0).hanging().build().unwrap();
    let mut g = c.benchmark_group("hoist/design+simulate");
    g.sample_size(20);
    for (name, ansatz, l_final) in [
        ("linear, l 8 -> 3 m", None, Some(3.0)),
        ("linear, l = 8 m", None, None),
        ("exact, l 8 -> 3 m", Some("exact"), Some(3.0)),
        ("exact, l = 8 m", Some("exact"), None),
    ] {
        let s = spec(ansatz, l_final);
        g.bench_function(name, |b| {
            b.iter(|| {
                let d = design(&s).unwrap();
                let exact = sim.simulate(d.motion(), &*plant).unwrap();
                let linear = sim.simulate_linear(d.motion(), &*plant).unwrap();
                black_box((exact.theta_final, linear.theta_final))
            })
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    // no plots: criterion's plotting needs system fonts
    config = Criterion::default().without_plots();
    targets = bench
}
criterion_main!(benches);
