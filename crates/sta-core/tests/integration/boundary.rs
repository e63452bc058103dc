//! Linear designs between any start and end states (`docs/theory.md` §12.1): the design is
//! integrated here on the linear model by a classical Runge–Kutta of its own, from the start
//! state, and must arrive at the end state.

use proptest::prelude::*;
use sta_core::bases::Polynomial;
use sta_core::{Boundary, CartMotion, EndState, LinearDesign, Move, Orientation, Pendulum};

/// `[x, v, θ, θ']` at tf of the linear pendulum `l θ'' = σ g θ − x0''` driven by `motion`,
/// from `[x, v, θ, θ']` at 0, by RK4 on `steps` equal steps.
fn linear_run(p: &Pendulum, motion: &dyn CartMotion, start: [f64; 4], steps: usize) -> [f64; 4] {
    let tf = motion.duration();
    let h = tf / steps as f64;
    let (sg, l) = (p.sigma() * p.g(), p.l());
    let f = |t: f64, s: [f64; 4]| {
        let a = motion.acceleration(t);
        [s[1], a, s[3], (sg * s[2] - a) / l]
    };
    let mut s = start;
    for k in 0..steps {
        let t = k as f64 * h;
        let add = |s: [f64; 4], k: [f64; 4], c: f64| std::array::from_fn(|i| s[i] + c * k[i]);
        let k1 = f(t, s);
        let k2 = f(t + h / 2.0, add(s, k1, h / 2.0));
        let k3 = f(t + h / 2.0, add(s, k2, h / 2.0));
        let k4 = f(t + h, add(s, k3, h));
        s = std::array::from_fn(|i| s[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
    }
    s
}

fn swinging(theta_deg: f64, omega_deg_s: f64, d: f64, end_v: f64) -> Boundary {
    Boundary {
        start: EndState {
            theta: vec![theta_deg.to_radians()],
            omega: vec![omega_deg_s.to_radians()],
            ..EndState::default()
        },
        end: EndState {
            v: end_v,
            ..EndState::rest(d)
        },
    }
}

#[test]
fn a_swinging_start_ends_at_rest_on_the_linear_model() {
    let p = Pendulum::new(5.0).unwrap();
    let mv = Move::new(10.0, 8.0).unwrap();
    let b = swinging(5.0, -3.0, 10.0, 0.0);
    let design = LinearDesign::new(p, mv, Polynomial::paper())
        .with_boundary(b.clone())
        .unwrap()
        .solve()
        .unwrap();
    let start = [0.0, 0.0, b.start.theta(0), b.start.omega(0)];
    let [x, v, th, om] = linear_run(&p, &design, start, 40_000);
    assert!((x - 10.0).abs() < 1e-11, "x(tf) = {x}");
    assert!(v.abs() < 1e-12, "v(tf) = {v}");
    assert!(th.abs() < 1e-12, "theta(tf) = {th}");
    assert!(om.abs() < 1e-12, "theta'(tf) = {om}");
    // the designed angle starts where the load is
    let mut r = [[0.0; 3]];
    design.reference(1e-12, &mut r);
    assert!((r[0][0] - b.start.theta(0)).abs() < 1e-9);
}

#[test]
fn the_rest_boundary_is_the_paper_move() {
    let p = Pendulum::new(10.0).unwrap();
    let mv = Move::new(2.0, 6.0).unwrap();
    let plain = LinearDesign::new(p, mv, Polynomial::paper())
        .solve()
        .unwrap();
    let between = LinearDesign::new(p, mv, Polynomial::paper())
        .with_boundary(Boundary::rest_to_rest(&mv))
        .unwrap()
        .solve()
        .unwrap();
    for (a, b) in plain.coefficients().iter().zip(between.coefficients()) {
        assert!((a - b).abs() <= 1e-14 * a.abs().max(1e-3));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]
    #[test]
    fn any_start_reaches_any_cruise_on_the_linear_model(
        theta_deg in -10.0f64..10.0,
        omega_deg_s in -10.0f64..10.0,
        x0 in -3.0f64..3.0,
        v0 in -1.0f64..1.0,
        a0 in -0.5f64..0.5,
        end_v in -1.0f64..1.0,
        inverted in any::<bool>(),
    ) {
        let orientation = if inverted { Orientation::Inverted } else { Orientation::Hanging };
        let p = Pendulum::new(5.0).unwrap().with_orientation(orientation);
        let mv = Move::new(10.0, 8.0).unwrap();
        let mut b = swinging(theta_deg, omega_deg_s, 10.0 + x0, end_v);
        b.start.x = x0;
        b.start.v = v0;
        b.start.a = a0;
        let design = LinearDesign::new(p, mv, Polynomial::new(11).unwrap())
            .with_boundary(b.clone())
            .unwrap()
            .solve()
            .unwrap();
        prop_assert!((design.acceleration(1e-9) - a0).abs() < 1e-6);
        let start = [x0, v0, b.start.theta(0), b.start.omega(0)];
        let [x, v, th, om] = linear_run(&p, &design, start, 20_000);
        // the inverted pendulum amplifies the integrator's own error by e^{ω tf} ≈ 1e5
        let tol = if inverted { 1e-7 } else { 1e-9 };
        prop_assert!((x - b.end.x).abs() < tol * 10.0, "x(tf) = {x}");
        prop_assert!((v - end_v).abs() < tol, "v(tf) = {v}");
        prop_assert!(th.abs() < tol, "theta(tf) = {th}");
        prop_assert!(om.abs() < tol, "theta'(tf) = {om}");
    }
}
