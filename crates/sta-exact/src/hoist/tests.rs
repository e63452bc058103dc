use sta_core::{verify_end_conditions, HoistProfile, Move};

use super::*;

const G: f64 = 9.81;

fn the_issue_move() -> HoistMove {
    let rope = HoistProfile::new(8.0, 3.0, 0.0, 20.0).unwrap();
    HoistMove::new(Move::new(20.0, 20.0).unwrap(), rope, G).unwrap()
}

/// Classical RK4 of the exact model (T11.1) in θ, the rope written out again.
fn rk4_exact(m: &dyn CartMotion, l0: f64, l1: f64, tf: f64, n: usize) -> [f64; 2] {
    let rope = |t: f64| {
        let u = (t / tf).clamp(0.0, 1.0);
        let s = 35.0 * u.powi(4) - 84.0 * u.powi(5) + 70.0 * u.powi(6) - 20.0 * u.powi(7);
        let ds = 140.0 * u.powi(3) * (1.0 - u).powi(3) / tf;
        (l0 + (l1 - l0) * s, (l1 - l0) * ds)
    };
    let f = |t: f64, y: [f64; 2]| {
        let (l, ld) = rope(t);
        let u = m.acceleration(t);
        [
            y[1],
            (-u * y[0].cos() - 2.0 * ld * y[1] - G * y[0].sin()) / l,
        ]
    };
    crate::rk4::rk4(f, tf, n)
}

#[test]
fn the_exact_hoisting_design_ends_at_rest_on_the_exact_model() {
    let linear = the_issue_move();
    let before = rk4_exact(&linear, 8.0, 3.0, 20.0, 20_000);
    let design = HoistExactDesign::solve(linear).unwrap();
    let after = rk4_exact(&design, 8.0, 3.0, 20.0, 20_000);
    assert!(
        after[0].abs() <= 1e-9 && after[1].abs() <= 1e-9,
        "{after:?}"
    );
    // the linear design does not: the correction is real
    assert!(before[0].abs().max(before[1].abs()) > 1e-6, "{before:?}");
    assert!(design.coefficients().iter().any(|c| c.abs() > 1e-8));
    // the trolley ends at rest at d, on its integrated position and velocity
    verify_end_conditions(&design, 20.0).unwrap();
    // and the simulator, in the deviation form from the designed angle, agrees
    let s = sta_sim::SimSettings::default().rtol(1e-12).atol(1e-15);
    let (o, _) = sta_sim::simulate_hoist(&design, design.linear().rope(), G, &s, 0).unwrap();
    assert!(o.theta_final.abs() <= 1e-9 && o.theta_dot_final.abs() <= 1e-9);
}

#[test]
fn the_position_is_the_twice_integrated_acceleration() {
    let design = HoistExactDesign::solve(the_issue_move()).unwrap();
    // central differences of the integrated position and velocity
    for t in [1.0, 7.3, 12.0, 19.0] {
        let h = 1e-3;
        let (p, c, n) = (design.cart(t - h), design.cart(t), design.cart(t + h));
        assert!(((n.position - p.position) / (2.0 * h) - c.velocity).abs() < 1e-6);
        assert!(((n.velocity - p.velocity) / (2.0 * h) - c.acceleration).abs() < 1e-6);
        assert!(((n.acceleration - p.acceleration) / (2.0 * h) - c.jerk).abs() < 1e-5);
    }
}

#[test]
fn an_impossible_move_is_refused_not_answered() {
    // 200 m in 4 s on a rope of 8 → 3 m: the angle would pass the inversion's bound
    let rope = HoistProfile::new(8.0, 7.0, 0.0, 4.0).unwrap();
    let m = HoistMove::new(Move::new(200.0, 4.0).unwrap(), rope, G).unwrap();
    assert!(matches!(
        HoistExactDesign::solve(m),
        Err(ExactError::NoSolution { .. })
    ));
}
