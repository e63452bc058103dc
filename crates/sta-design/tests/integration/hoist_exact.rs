//! The hoisting designs (`docs/theory.md` §11.1) checked by an integrator of this test's own:
//! a classical RK4 of the trolley, the rope written out again from (T11.8) and the load's
//! angle on the exact model (T11.1) or the linear one (T11.2), driven only by the design's
//! trolley acceleration. The exact design (T11.13)–(T11.16) must end with the load at rest on
//! the exact model and the trolley at rest at d; the linear design at rest on the linear model.

use proptest::prelude::*;
use sta_core::Move;
use sta_design::hoist::{design_hoist, HoistPath};
use sta_optim::{Limits, Objective};

use crate::hoist_reference::{rk4, spec, G};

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
        Limits::none(),
        Objective::AccelerationEnergy,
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
