//! The weighted integrals of every basis against fast kernels (a crane's second mode has
//! ω tf ≈ 230 in its robustness conditions, (T4.8), (T7.7)), checked against composite
//! Simpson's rule on a fine grid: an independent quadrature that resolves the oscillation by
//! brute force.

use proptest::prelude::*;
use sta_core::condition::Weight;
use sta_core::{bases, Ansatz};

/// `∫₀¹ w(τ) φ_k(τ) dτ` for every k by composite Simpson with `2m` intervals.
fn simpson(ansatz: &dyn Ansatz, w: &Weight, m: usize) -> Vec<f64> {
    let n = ansatz.len();
    let mut out = vec![0.0; n];
    let mut buf = vec![0.0; n];
    let h = 1.0 / (2 * m) as f64;
    for i in 0..=2 * m {
        let t = i as f64 * h;
        let c = if i == 0 || i == 2 * m {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        ansatz.basis(t, 0, &mut buf);
        let ww = c * h / 3.0 * w.eval(t);
        for (o, b) in out.iter_mut().zip(&buf) {
            *o += ww * b;
        }
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    #[test]
    fn fast_kernels_are_integrated_to_rounding(
        k in 1.0f64..400.0,
        name in prop_oneof![
            Just("bernstein:24"), Just("bernstein:30"), Just("bernstein:60"),
            Just("poly:11"), Just("fourier:40"),
        ],
        cos: bool,
    ) {
        let ansatz = bases::from_name(name).unwrap();
        let w = if cos { Weight::Cos(k) } else { Weight::Sin(k) };
        let mut got = vec![0.0; ansatz.len()];
        ansatz.integrals(&w, 0, &mut got);
        let want = simpson(&*ansatz, &w, 20_000);
        let scale = want.iter().fold(1e-300f64, |a, v| a.max(v.abs()));
        for (g, r) in got.iter().zip(&want) {
            prop_assert!((g - r).abs() <= 1e-9 * scale.max(1.0 / ansatz.len() as f64),
                "{} {:?}: {} vs {}", name, w, g, r);
        }
    }
}
