//! The hoisting designs (`docs/theory.md` §11.1) checked by an integrator of this test's own:
//! a classical RK4 of the trolley, the rope written out again from (T11.8) and the load's
//! angle on the exact model (T11.1) or the linear one (T11.2), driven only by the design's
//! trolley acceleration. The exact design (T11.13)–(T11.16) must end with the load at rest on
//! the exact model and the trolley at rest at d; the linear design at rest on the linear model.

use proptest::prelude::*;
use sta_core::{CartMotion, Move};
use sta_design::hoist::{design_hoist, HoistPath, HoistSpec, TrolleyLimits};

const G: f64 = 9.81;

/// The rope (T11.8) over the whole move, written out: `(l, l')`.
fn rope(l0: f64, l1: f64, tf: f64, t: f64) -> (f64, f64) {
    let u = (t / tf).clamp(0.0, 1.0);
    let s = 35.0 * u.powi(4) - 84.0 * u.powi(5) + 70.0 * u.powi(6) - 20.0 * u.powi(7);
    let ds = 140.0 * u.powi(3) * (1.0 - u).powi(3) / tf;
    (l0 + (l1 - l0) * s, (l1 - l0) * ds)
}

/// RK4 with `n` fixed steps of `(x0, x0', θ, θ')` under the design's trolley acceleration, on
/// the exact model (`exact`) or the linear one.
fn rk4(motion: &dyn CartMotion, l0: f64, l1: f64, exact: bool, n: usize) -> [f64; 4] {
    let tf = motion.duration();
    let f = |t: f64, y: [f64; 4]| {
        let (l, ld) = rope(l0, l1, tf, t);
        let u = motion.acceleration(t);
        let dd = if exact {
            (-u * y[2].cos() - 2.0 * ld * y[3] - G * y[2].sin()) / l
        } else {
            (-u - 2.0 * ld * y[3] - G * y[2]) / l
        };
        [y[1], u, y[3], dd]
    };
    let h = tf / n as f64;
    let mut y = [0.0f64; 4];
    let add = |y: [f64; 4], k: [f64; 4], s: f64| [0, 1, 2, 3].map(|j| y[j] + s * k[j]);
    for i in 0..n {
        let t = i as f64 * h;
        let k1 = f(t, y);
        let k2 = f(t + h / 2.0, add(y, k1, h / 2.0));
        let k3 = f(t + h / 2.0, add(y, k2, h / 2.0));
        let k4 = f(t + h, add(y, k3, h));
        y = [0, 1, 2, 3].map(|j| y[j] + h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]));
    }
    y
}

fn spec(l0: f64, l1: f64, tf: f64) -> HoistSpec {
    HoistSpec {
        l0,
        l1,
        start: 0.0,
        end: tf,
        v_max: None,
        a_max: None,
    }
}

fn design(l0: f64, l1: f64, d: f64, tf: f64, exact: bool) -> sta_design::hoist::HoistDesigned {
    design_hoist(
        Move::new(d, tf).unwrap(),
        &spec(l0, l1, tf),
        G,
        if exact {
            &HoistPath::Exact
        } else {
            &HoistPath::Unique
        },
        TrolleyLimits::default(),
    )
    .unwrap()
}

#[test]
fn the_issue_moves_designs_end_at_rest_on_their_models() {
    // --l 8 --l-final 3 --d 20 --tf 20 --system hanging
    let linear = design(8.0, 3.0, 20.0, 20.0, false);
    let y = rk4(linear.motion(), 8.0, 3.0, false, 40_000);
    assert!(y[2].abs() < 1e-12 && y[3].abs() < 1e-12, "linear {y:?}");
    assert!((y[0] - 20.0).abs() < 1e-9 && y[1].abs() < 1e-11, "{y:?}");
    // on the exact model the linear design leaves a swing the exact design removes
    let swing = rk4(linear.motion(), 8.0, 3.0, true, 40_000);
    assert!(swing[2].abs() > 1e-6, "{swing:?}");
    let exact = design(8.0, 3.0, 20.0, 20.0, true);
    let y = rk4(exact.motion(), 8.0, 3.0, true, 40_000);
    assert!(y[2].abs() <= 1e-9 && y[3].abs() <= 1e-9, "exact {y:?}");
    assert!((y[0] - 20.0).abs() < 1e-9 && y[1].abs() < 1e-10, "{y:?}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4))]

    /// Lifting or lowering, short or long moves: the exact design ends at rest on the exact
    /// model, the linear one on the linear model, as this test's own RK4 measures them.
    #[test]
    fn hoisting_designs_end_at_rest(
        l0 in 2.0f64..10.0,
        ratio in 0.3f64..2.0,
        d in 2.0f64..25.0,
        tf in 10.0f64..25.0,
    ) {
        let l1 = l0 * ratio;
        let n = 20_000;
        let linear = design(l0, l1, d, tf, false);
        let y = rk4(linear.motion(), l0, l1, false, n);
        prop_assert!(y[2].abs() < 1e-11 && y[3].abs() < 1e-11, "linear {:?}", y);
        let exact = design(l0, l1, d, tf, true);
        let y = rk4(exact.motion(), l0, l1, true, n);
        prop_assert!(y[2].abs() <= 1e-9 && y[3].abs() <= 1e-9, "exact {:?}", y);
        prop_assert!((y[0] - d).abs() < 1e-8 * d && y[1].abs() < 1e-9, "{:?}", y);
    }
}
