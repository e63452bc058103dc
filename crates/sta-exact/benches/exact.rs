//! Exact-model design times of one link by inversion (`docs/theory.md` §5; `docs/benchmarks.md`,
//! section "Exact design"): `cargo bench -p sta-exact --bench exact`.

use criterion::{criterion_group, criterion_main, Criterion};
use sta_core::{CartMotion, Move, Pendulum};
use sta_exact::ExactDesign;

fn exact(c: &mut Criterion) {
    let cases = [
        ("exact_fig3_l10_d2_tf6", 10.0, 2.0, 6.0),
        ("exact_paper_l10_d10_tf6", 10.0, 10.0, 6.0),
        ("exact_pytrajectory_l0.5_d1_tf2", 0.5, 1.0, 2.0),
    ];
    for (name, l, d, tf) in cases {
        let design = ExactDesign::new(Pendulum::new(l).unwrap(), Move::new(d, tf).unwrap());
        c.bench_function(name, |b| b.iter(|| design.solve().unwrap()));
    }
    // one sample of the designed cart (x, v, a, jerk): the report's figures take 4001 of them
    let paper = ExactDesign::new(Pendulum::new(10.0).unwrap(), Move::new(10.0, 6.0).unwrap())
        .solve()
        .unwrap();
    c.bench_function("exact_paper_cart_1000_samples", |b| {
        b.iter(|| {
            (0..1000)
                .map(|i| paper.cart(6.0 * (i as f64 + 0.5) / 1000.0).position)
                .sum::<f64>()
        })
    });
    for (name, l, d, tf) in [
        ("exact_robust_fig3_l10_d2_tf6", 10.0, 2.0, 6.0),
        ("exact_robust_pytrajectory_l0.5_d1_tf2", 0.5, 1.0, 2.0),
    ] {
        let design =
            ExactDesign::new(Pendulum::new(l).unwrap(), Move::new(d, tf).unwrap()).robust(true);
        c.bench_function(name, |b| b.iter(|| design.solve().unwrap()));
    }
}

criterion_group! {
    name = benches;
    // no plots: criterion's plotting needs system fonts
    config = Criterion::default().without_plots();
    targets = exact
}
criterion_main!(benches);
