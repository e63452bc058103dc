//! The peak of sampled figures (`sta_core::motion::refined_max`, the report's peaks of
//! `CartFigures`): a smooth peak between samples is found by the parabola through the largest
//! sample and its neighbours, and a plateau that ends (an input leaving its bound, as the
//! bang-bang least time's does, `docs/theory.md` (T12.31)) is reported at its height, not
//! above it.

use proptest::prelude::*;
use sta_core::motion::refined_max;

proptest! {
    #[test]
    fn a_smooth_peak_between_samples_is_found(
        offset in -0.5f64..0.5,
        step in 1e-4f64..1e-2,
        height in 0.1f64..10.0,
    ) {
        // cos about its top, the top `offset` steps from a sample
        let f: Vec<f64> = (-50..=50)
            .map(|i| height * ((i as f64 - offset) * step).cos())
            .collect();
        let top = refined_max(&f);
        let sampled = f.iter().copied().fold(f64::MIN, f64::max);
        prop_assert!(top >= sampled);
        // the parabola's error is of the fourth order in the step
        prop_assert!((top - height).abs() <= height * (step.powi(4) + 1e-15), "{top} vs {height}");
    }

    #[test]
    fn a_lopsided_smooth_peak_keeps_its_parabola(
        offset in -0.5f64..0.5,
        step in 1e-4f64..1e-2,
        k in 0.1f64..2.0,
    ) {
        // e^(−s²)(1 + k s): its third derivative at the top is not zero, so the parabola misses
        // the samples two steps out by O(h³) — which must not make it fall back to the sample
        let g = |s: f64| (-s * s).exp() * (1.0 + k * s);
        // the top: g' = 0, 2k s² + 2s − k = 0
        let s0 = (-2.0 + (4.0 + 8.0 * k * k).sqrt()) / (4.0 * k);
        let f: Vec<f64> = (-50..=50)
            .map(|i| g(s0 + (i as f64 - offset) * step))
            .collect();
        let top = refined_max(&f);
        prop_assert!((top - g(s0)).abs() <= 0.5 * step.powi(3) + 1e-15, "{top} vs {}", g(s0));
    }

    #[test]
    fn a_plateau_that_ends_is_reported_at_its_height(
        phase in 0.0f64..1.0,
        step in 0.01f64..0.3,
        power in 1i32..4,
        fall in 0.1f64..5.0,
    ) {
        // flat at 1 up to s = 0, then 1 − fall·s^power (a corner, a C¹ or a C² roll-off);
        // the samples at (i + phase) steps
        let u = |s: f64| if s <= 0.0 { 1.0 } else { 1.0 - fall * s.powi(power) };
        let f: Vec<f64> = (-40..40).map(|i| u((i as f64 + phase) * step)).collect();
        prop_assert!(refined_max(&f) <= 1.0, "{}", refined_max(&f));
    }
}

#[test]
fn the_least_times_last_interval_is_not_reported_above_its_bound() {
    // the samples of the input at the end of `sta min-time --l 10 --d 2 --a-max 1 --ansatz
    // optimal` (800 intervals, 4001 samples: five per interval): on the bound, then
    // 1 − s³ over the last interval; the parabola through the last three would put its top
    // at 1 + 0.2³/8 = 1.001
    let f = [1.0, 1.0, 1.0, 1.0 - 0.2f64.powi(3), 1.0 - 0.4f64.powi(3)];
    assert_eq!(refined_max(&f), 1.0);
}
