use sta_core::{HoistMove, Move};

use super::*;

const G: f64 = 9.81;

fn the_issue_move() -> (HoistMove, HoistProfile) {
    let rope = HoistProfile::new(8.0, 3.0, 0.0, 20.0).unwrap();
    let m = HoistMove::new(Move::new(20.0, 20.0).unwrap(), rope, G).unwrap();
    (m, rope)
}

fn tight() -> SimSettings {
    SimSettings::default().rtol(1e-12).atol(1e-15)
}

/// The rope of the test written out again: l0 + Δ s(u), s = 35u⁴ − 84u⁵ + 70u⁶ − 20u⁷.
fn rope_by_hand(t: f64) -> (f64, f64) {
    let u = t / 20.0;
    let s = 35.0 * u.powi(4) - 84.0 * u.powi(5) + 70.0 * u.powi(6) - 20.0 * u.powi(7);
    let ds = 140.0 * u.powi(3) * (1.0 - u).powi(3) / 20.0;
    (8.0 - 5.0 * s, -5.0 * ds)
}

/// Classical RK4 of the exact model (T11.1) in θ itself, with `n` fixed steps.
fn rk4_exact(m: &HoistMove, n: usize) -> [f64; 2] {
    let f = |t: f64, y: [f64; 2]| {
        let (l, ld) = rope_by_hand(t);
        let u = m.cart(t).acceleration;
        [
            y[1],
            (-u * y[0].cos() - 2.0 * ld * y[1] - G * y[0].sin()) / l,
        ]
    };
    let h = 20.0 / n as f64;
    let mut y = [0.0f64; 2];
    for i in 0..n {
        let t = i as f64 * h;
        let k1 = f(t, y);
        let k2 = f(
            t + h / 2.0,
            [y[0] + h / 2.0 * k1[0], y[1] + h / 2.0 * k1[1]],
        );
        let k3 = f(
            t + h / 2.0,
            [y[0] + h / 2.0 * k2[0], y[1] + h / 2.0 * k2[1]],
        );
        let k4 = f(t + h, [y[0] + h * k3[0], y[1] + h * k3[1]]);
        y = [0, 1].map(|j| y[j] + h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]));
    }
    y
}

fn theta_of(theta: f64, theta_dot: f64) -> f64 {
    // (T3.2) for the final length 3 m, written out
    let r = 3.0 * theta_dot * theta_dot / (4.0 * G) + (theta / 2.0).sin().powi(2);
    (2.0 * r.sqrt().asin()).to_degrees()
}

#[test]
fn the_hoisting_design_ends_at_rest_on_the_linear_model() {
    let (m, rope) = the_issue_move();
    let (o, _) = simulate_hoist(&m, &rope, G, &tight(), 0).unwrap();
    assert!(
        o.linear_theta_final.abs() < 1e-12,
        "{:e}",
        o.linear_theta_final
    );
    assert!(
        o.linear_theta_dot_final.abs() < 1e-12,
        "{:e}",
        o.linear_theta_dot_final
    );
    assert_eq!(o.rope_length_final, 3.0);
    assert!(o.fell_at.is_none());
}

#[test]
fn the_exact_model_agrees_with_an_independent_rk4() {
    let (m, rope) = the_issue_move();
    let (o, _) = simulate_hoist(&m, &rope, G, &tight(), 0).unwrap();
    let theta = o.fictitious_angle_deg().unwrap();
    // Richardson on two step sizes of RK4 (error h⁴)
    let (a, b) = (rk4_exact(&m, 20_000), rk4_exact(&m, 40_000));
    let (coarse, fine) = (theta_of(a[0], a[1]), theta_of(b[0], b[1]));
    let reference = fine + (fine - coarse) / 15.0;
    let rel = (theta - reference).abs() / reference;
    assert!(
        rel < 1e-8,
        "Θ {theta:e} against {reference:e} (rk4 {coarse:e}, {fine:e}): {rel:e}"
    );
    // the exact model does not end at rest after a linear design: Θ is not zero
    assert!(reference > 1e-6);
}

#[test]
fn the_trace_follows_both_runs_to_the_end() {
    let (m, rope) = the_issue_move();
    let (o, tr) = simulate_hoist(&m, &rope, G, &tight(), 101).unwrap();
    assert_eq!(tr.t.len(), 101);
    assert_eq!(tr.theta[0], 0.0);
    assert!((tr.theta[100] - o.theta_final).abs() < 1e-12);
    assert!((tr.theta_linear[100] - o.linear_theta_final).abs() < 1e-12);
    // the linear run is the designed angle (T11.3) along the way
    for (i, &t) in tr.t.iter().enumerate() {
        assert!((tr.theta_linear[i] - m.designed_angle(t)[0]).abs() < 1e-9);
    }
}

#[test]
fn the_simulator_integrates_a_hoisting_motion_as_the_hoisting_crane() {
    use crate::Simulator;
    let (m, rope) = the_issue_move();
    let (o, _) = simulate_hoist(&m, &rope, G, &tight(), 0).unwrap();
    let sim = Simulator::new(tight()).unwrap();
    let plant = sta_core::Pendulum::new(8.0)
        .unwrap()
        .with_orientation(Orientation::Hanging);
    let out = sim.simulate(&m, &plant).unwrap();
    assert_eq!(out.theta_final, o.theta_final);
    assert_eq!(out.fictitious_angle_deg(), o.fictitious_angle_deg());
    let linear = sim.simulate_linear(&m, &plant).unwrap();
    assert_eq!(linear.theta_final, o.linear_theta_final);
    // (T11.18): the energy of the pendulum of the final length, written out
    let e = 0.5 * 9.0 * o.theta_dot_final.powi(2) + G * 3.0 * (1.0 - o.theta_final.cos());
    assert!((out.excitation_energy - e).abs() <= 1e-15 * e.max(1e-300));
    let (_, _, trace) = sim.trace(&m, &plant, 11).unwrap();
    assert_eq!(trace.t.len(), 11);
    assert_eq!(trace.links.len(), 1);
    // a start away from rest, another integrator or an inverted plant is refused, never
    // integrated as a constant length
    assert!(sim.simulate_from(&m, &plant, &[0.1], &[0.0]).is_err());
    let inverted = sta_core::Pendulum::new(8.0).unwrap();
    assert!(sim.simulate(&m, &inverted).unwrap_err().is_input_error());
    let rk = Simulator::new(tight().method(crate::Method::Dopri5)).unwrap();
    assert!(rk.simulate(&m, &plant).is_err());
}

#[test]
fn a_longer_plant_hangs_the_load_lower_below_the_hook() {
    use crate::Simulator;
    let (m, _) = the_issue_move();
    let longer = sta_core::Pendulum::new(8.5)
        .unwrap()
        .with_orientation(Orientation::Hanging);
    let out = Simulator::new(tight())
        .unwrap()
        .simulate(&m, &longer)
        .unwrap();
    // (T11.17): the same trolley with the rope 8.5 → 3.5 m, built by hand
    let shifted = HoistProfile::new(8.5, 3.5, 0.0, 20.0).unwrap();
    let (o, _) = simulate_hoist(&m, &shifted, G, &tight(), 0).unwrap();
    assert_eq!(out.theta_final, o.theta_final);
    assert_eq!(out.fictitious_angle_deg(), o.fictitious_angle_deg());
    assert!(o.fictitious_angle_deg().unwrap() > 1e-3);
}
