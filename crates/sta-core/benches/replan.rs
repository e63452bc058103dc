//! Speed of a re-plan (`docs/theory.md` §12.2): the right-hand side from a measured state and
//! the factored solve, for a single pendulum (poly7, 8 coefficients) and a double (poly:11,
//! 12 coefficients), plus the plan's acceleration at the next control instant.
//!
//! ```text
//! cargo bench -p sta-core --bench replan
//! ```

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use sta_core::bases::Polynomial;
use sta_core::{Chain, EndState, LinearDesign, Move, Orientation, Pendulum, Replanner};

fn replan(c: &mut Criterion) {
    let single = LinearDesign::new(
        Pendulum::new(10.0)
            .unwrap()
            .with_orientation(Orientation::Inverted),
        Move::new(2.0, 6.0).unwrap(),
        Polynomial::paper(),
    );
    let double = LinearDesign::new(
        Chain::new(vec![1.0, 1.0], vec![1.0, 1.0]).unwrap(),
        Move::new(2.0, 6.0).unwrap(),
        Polynomial::new(11).unwrap(),
    );
    for (name, design, links) in [("single", single, 1), ("double", double, 2)] {
        let replanner = Replanner::new(&design).unwrap();
        let mut plan = replanner.plan();
        let state = EndState {
            x: 0.7,
            v: 0.4,
            a: 0.1,
            theta: vec![0.01; links],
            omega: vec![-0.02; links],
        };
        c.bench_function(&format!("replan {name}"), |b| {
            b.iter(|| {
                replanner
                    .replan(black_box(2.0), black_box(&state), &mut plan)
                    .unwrap();
                black_box(plan.coefficients()[0])
            })
        });
        c.bench_function(&format!("replan {name} + acceleration"), |b| {
            b.iter(|| {
                replanner
                    .replan(black_box(2.0), black_box(&state), &mut plan)
                    .unwrap();
                black_box(plan.acceleration(&replanner, 2.001))
            })
        });
    }
}

criterion_group!(benches, replan);
criterion_main!(benches);
