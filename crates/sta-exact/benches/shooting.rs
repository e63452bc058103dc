//! Exact design by shooting (`docs/theory.md` §8): one full design per iteration, from the
//! linear design to the converged protocol with its dense angles; the robust cases (T8.7)
//! carry the length sensitivity as more state.
//!
//! `cargo bench -p sta-exact --bench shooting`

use criterion::{criterion_group, criterion_main, Criterion};
use sta_core::{Chain, Move, Orientation};
use sta_exact::shooting::ShootingDesign;

fn chain(l: &[f64], orientation: Orientation) -> Chain {
    Chain::new(l.to_vec(), vec![1.0; l.len()])
        .expect("valid chain")
        .with_orientation(orientation)
}

fn bench(c: &mut Criterion) {
    let cases = [
        (
            "double_inverted_d0.2_tf2",
            chain(&[1.0, 1.0], Orientation::Inverted),
            0.2,
            2.0,
        ),
        (
            "double_hanging_d2_tf3",
            chain(&[1.0, 1.0], Orientation::Hanging),
            2.0,
            3.0,
        ),
        (
            "double_hanging_l5,2_d8_tf6",
            chain(&[5.0, 2.0], Orientation::Hanging),
            8.0,
            6.0,
        ),
        (
            "double_hanging_l0.5,0.5_d1_tf1.5",
            chain(&[0.5, 0.5], Orientation::Hanging),
            1.0,
            1.5,
        ),
        (
            "triple_hanging_d1_tf3",
            chain(&[1.0, 1.0, 1.0], Orientation::Hanging),
            1.0,
            3.0,
        ),
        (
            "triple_inverted_d0.05_tf2",
            chain(&[1.0, 1.0, 1.0], Orientation::Inverted),
            0.05,
            2.0,
        ),
    ];
    let robust = [
        (
            "double_hanging_d2_tf3_robust",
            chain(&[1.0, 1.0], Orientation::Hanging),
            2.0,
            3.0,
        ),
        (
            "double_hanging_l5,2_d8_tf6_robust",
            chain(&[5.0, 2.0], Orientation::Hanging),
            8.0,
            6.0,
        ),
    ];
    let mut group = c.benchmark_group("shooting");
    group.sample_size(10);
    let all = cases
        .into_iter()
        .map(|c| (c, false))
        .chain(robust.into_iter().map(|c| (c, true)));
    for ((name, plant, d, tf), robust) in all {
        let mv = Move::new(d, tf).expect("valid move");
        group.bench_function(name, |b| {
            b.iter(|| {
                ShootingDesign::new(plant.clone(), mv)
                    .robust(robust)
                    .solve()
                    .expect("converges")
            })
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().without_plots();
    targets = bench
}
criterion_main!(benches);
