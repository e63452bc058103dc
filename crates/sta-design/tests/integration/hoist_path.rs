//! The hoisting crane's load path in other ansätze (`docs/theory.md` §11.1, (T11.21)–(T11.23)),
//! checked by computations of this test's own: the load path written out as `d·a1` plus the
//! ansatz's part, the rest conditions (T11.5) on it, the trolley at rest at both ends, the
//! acceleration energy by Simpson's rule on the design's trolley, a limit sampled, and a
//! classical RK4 of the linear model (T11.2) with the rope written out from (T11.8).

use proptest::prelude::*;
use sta_core::{CartMotion, Move};
use sta_design::hoist::{design_hoist, HoistDesignError, HoistDesigned, HoistPath};
use sta_optim::{Limits, Objective};

use crate::hoist_reference::{a1, rk4, spec, G};

fn design(
    ansatz: Option<&str>,
    (l0, l1, d, tf): (f64, f64, f64, f64),
    limits: Limits,
) -> Result<HoistDesigned, HoistDesignError> {
    let path = HoistPath::from_name(ansatz)?;
    design_hoist(
        Move::new(d, tf).unwrap(),
        &spec(l0, l1, tf),
        G,
        &path,
        limits,
        Objective::AccelerationEnergy,
    )
}

/// `∫₀^tf x0''² dt` by Simpson's rule on `n` (even) panels of the design's trolley.
fn acceleration_energy(motion: &dyn CartMotion, n: usize) -> f64 {
    let tf = motion.duration();
    let h = tf / n as f64;
    let a2 = |i: usize| {
        let t = (i as f64 * h).clamp(1e-300, tf * (1.0 - f64::EPSILON));
        motion.acceleration(t).powi(2)
    };
    let mut s = a2(0) + a2(n);
    for i in 1..n {
        s += if i % 2 == 1 { 4.0 } else { 2.0 } * a2(i);
    }
    s * h / 3.0
}

pub(crate) const ISSUE: (f64, f64, f64, f64) = (8.0, 3.0, 20.0, 20.0);
/// The ansätze and the relative size to which their end conditions hold: the monomials of
/// `poly:11` carry y in coefficients of up to 1e6 m that cancel at τ = 1.
const ANSATZE: [(&str, f64); 4] = [
    ("bernstein:16", 1e-12),
    ("fourier:12", 1e-12),
    ("bernstein:12", 1e-12),
    ("poly:11", 1e-8),
];

#[test]
fn the_load_path_meets_the_ten_rest_conditions_in_every_ansatz() {
    let (_, _, d, _) = ISSUE;
    for (name, tol) in ANSATZE {
        let designed = design(Some(name), ISSUE, Limits::none()).unwrap();
        let HoistDesigned::Linear(m) = &designed else {
            panic!("{name}: a linear design")
        };
        let (ansatz, c) = m.shape().expect("a shaped path");
        for (tau, target) in [(0.0, 0.0), (1.0, d)] {
            // the path as this test writes it: d·a1 plus the ansatz's part
            let base = a1(d, tau);
            for (k, b) in base.iter().enumerate() {
                let y = ansatz.eval(c, tau, k);
                let want = if k == 0 { target } else { 0.0 };
                assert!(
                    (b + y - want).abs() < tol * d,
                    "{name}: x_L^({k})({tau}) = {}",
                    b + y
                );
            }
        }
        assert_eq!(designed.motion().label(), format!("hoist {name}"));
    }
}

#[test]
fn the_trolley_starts_and_ends_at_rest_and_the_linear_model_too() {
    let (l0, l1, d, tf) = ISSUE;
    for (name, tol) in ANSATZE {
        let designed = design(Some(name), ISSUE, Limits::none()).unwrap();
        let m = designed.motion();
        // just inside the ends, where the formula (T11.4) is evaluated
        for (t, x) in [(1e-300, 0.0), (tf * (1.0 - f64::EPSILON), d)] {
            let s = m.cart(t);
            assert!((s.position - x).abs() < tol * d, "{name} {t}: {s:?}");
            assert!(s.velocity.abs() < tol, "{name} {t}: {s:?}");
            assert!(s.acceleration.abs() < tol, "{name} {t}: {s:?}");
        }
        let y = rk4(m, l0, l1, false, 40_000);
        let rest = tol.max(1e-12);
        assert!(y[2].abs() < rest && y[3].abs() < rest, "{name}: {y:?}");
        assert!(
            (y[0] - d).abs() < 1e-9 && y[1].abs() < tol.max(1e-11),
            "{name}: {y:?}"
        );
    }
}

#[test]
fn a_basis_with_room_spends_it_on_less_acceleration_energy_than_d_a1() {
    let unique = design(None, ISSUE, Limits::none()).unwrap();
    let e_unique = acceleration_energy(unique.motion(), 20_000);
    for (name, _) in ANSATZE {
        let shaped = design(Some(name), ISSUE, Limits::none()).unwrap();
        let e = acceleration_energy(shaped.motion(), 20_000);
        assert!(e <= e_unique * (1.0 + 1e-9), "{name}: {e} > {e_unique}");
        // the design's own figure is the integral this test takes
        let HoistDesigned::Linear(m) = &shaped else {
            panic!("{name}")
        };
        let (reached, base) = m.acceleration_energy().unwrap();
        assert!((reached - e).abs() < 1e-8 * e, "{name}: {reached} vs {e}");
        assert!((base - e_unique).abs() < 1e-8 * e_unique, "{name}: {base}");
    }
    // room enough to matter: bernstein:16 is strictly better on the issue's move
    let e = acceleration_energy(
        design(Some("bernstein:16"), ISSUE, Limits::none())
            .unwrap()
            .motion(),
        20_000,
    );
    assert!(e < 0.99 * e_unique, "{e} vs {e_unique}");
}

#[test]
fn a_basis_without_room_is_the_load_path_d_a1() {
    // poly7 and poly:9 have no freedom beyond the ten conditions: y = 0
    let unique = design(None, ISSUE, Limits::none()).unwrap();
    let poly9 = design(Some("poly:9"), ISSUE, Limits::none()).unwrap();
    for i in 0..=100 {
        let t = 20.0 * i as f64 / 100.0;
        let (a, b) = (unique.motion().cart(t), poly9.motion().cart(t));
        assert!((a.position - b.position).abs() < 1e-12 * 20.0, "{t}");
        assert!((a.acceleration - b.acceleration).abs() < 1e-12, "{t}");
    }
}

#[test]
fn names_that_are_no_basis_are_refused_by_name() {
    for name in ["shooting", "exact:bernstein:16", "spline:4"] {
        let e = design(Some(name), ISSUE, Limits::none()).unwrap_err();
        assert!(e.to_string().contains(name), "{e}");
        assert_eq!(e.exit_code(), 2);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4))]

    /// Lifting or lowering, short or long moves: the shaped path ends at rest on the linear
    /// model and spends no more acceleration energy than `d·a1`.
    #[test]
    fn shaped_paths_end_at_rest_with_no_more_energy(
        l0 in 2.0f64..10.0,
        ratio in 0.3f64..2.0,
        d in 2.0f64..25.0,
        tf in 10.0f64..25.0,
    ) {
        let l1 = l0 * ratio;
        let shaped = design(Some("bernstein:14"), (l0, l1, d, tf), Limits::none())
            .unwrap();
        let y = rk4(shaped.motion(), l0, l1, false, 20_000);
        prop_assert!(y[2].abs() < 1e-11 && y[3].abs() < 1e-11, "{:?}", y);
        prop_assert!((y[0] - d).abs() < 1e-8 * d && y[1].abs() < 1e-9, "{:?}", y);
        let unique = design(None, (l0, l1, d, tf), Limits::none()).unwrap();
        let (e, e0) = (
            acceleration_energy(shaped.motion(), 8_000),
            acceleration_energy(unique.motion(), 8_000),
        );
        prop_assert!(e <= e0 * (1.0 + 1e-9), "{} > {}", e, e0);
    }
}
