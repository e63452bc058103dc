//! The optimal designs re-simulated by the simulator, which knows nothing of how they were
//! made, and the optimum checked against an independent computation.

// Index loops over the small matrices read as the formulas they implement.
#![allow(clippy::needless_range_loop)]

use std::sync::Arc;

use sta_core::{Boundary, CartMotion, Chain, EndState, Move, Orientation, Pendulum, Plant};
use sta_ocp::{EndAcceleration, OcpError, OcpObjective, OcpSettings, OptimalControl};
use sta_optim::Limits;
use sta_sim::{SimSettings, Simulator};

fn end_state(motion: &dyn CartMotion, plant: &(dyn Plant + 'static)) -> f64 {
    let sim = Simulator::new(SimSettings::default().rtol(1e-12).atol(1e-14)).unwrap();
    let out = sim.simulate(motion, plant).unwrap();
    out.links.iter().fold(0.0_f64, |a, l| {
        a.max(l.theta_final.abs()).max(l.theta_dot_final.abs())
    })
}

fn hanging_double() -> Arc<dyn Plant> {
    Arc::new(
        Chain::new(vec![2.0, 1.0], vec![1.0, 1.0])
            .unwrap()
            .with_orientation(Orientation::Hanging),
    )
}

#[test]
fn a_hanging_double_ends_at_rest_on_the_simulator_and_meets_the_cart_conditions() {
    let plant = hanging_double();
    let m = OptimalControl::new(plant.clone(), Move::new(1.0, 4.0).unwrap())
        .solve()
        .unwrap();
    let r = m.report();
    eprintln!("{r:?}");
    assert!(r.intervals >= 100, "refined at least once");
    assert!(end_state(&m, &*plant) < 1e-9);
    let end = m.cart(4.0);
    assert!((end.position - 1.0).abs() < 1e-10 && end.velocity.abs() < 1e-10);
    assert!(end.acceleration.abs() < 1e-12 && m.cart(0.0).acceleration.abs() < 1e-12);
    // zero end accelerations: each refinement lowers the objective (the finer grid holds the
    // coarser input exactly) towards the free-end optimum, which it never goes below
    let h = &r.refinements;
    assert!(h
        .windows(2)
        .all(|w| w[1].objective <= w[0].objective * (1.0 + 1e-9)));
    let free = OptimalControl::new(plant.clone(), Move::new(1.0, 4.0).unwrap())
        .end_acceleration(EndAcceleration::Free)
        .solve()
        .unwrap();
    let fr = free.report();
    assert_eq!(fr.status, sta_ocp::OcpStatus::Converged);
    let (a, b) = (
        fr.refinements[fr.refinements.len() - 2].objective,
        fr.objective,
    );
    assert!((a - b).abs() <= 1e-4 * b);
    assert!(fr.objective < r.objective && r.objective < 1.02 * fr.objective);
    assert!(end_state(&free, &*plant) < 1e-9);
}

/// The minimum of `∫u² dt` for the linear model `x'' = u`, `θ'' = −ω²θ − u/l` from rest to
/// rest at `d` with free end accelerations: `rᵀ W⁻¹ r`, `W = ∫_0^tf g gᵀ`, with
/// `g(τ) = (τ, 1, −sin ωτ/(lω), −cos ωτ/l)` the response to a unit impulse of `u` and
/// `r = (d, 0, 0, 0)` (the controllability Gramian, minimum-energy control).
fn linear_minimum(l: f64, omega: f64, d: f64, tf: f64) -> f64 {
    let g = |t: f64| {
        [
            t,
            1.0,
            -(omega * t).sin() / (l * omega),
            -(omega * t).cos() / l,
        ]
    };
    let n = 20_000;
    let mut w = [[0.0; 4]; 4];
    for k in 0..=n {
        let t = tf * k as f64 / n as f64;
        let weight = if k == 0 || k == n {
            1.0
        } else if k % 2 == 1 {
            4.0
        } else {
            2.0
        } * tf
            / (3.0 * n as f64);
        let v = g(t);
        for i in 0..4 {
            for j in 0..4 {
                w[i][j] += weight * v[i] * v[j];
            }
        }
    }
    // W y = r by Gaussian elimination with partial pivoting
    let mut a = w;
    let mut y = [d, 0.0, 0.0, 0.0];
    for col in 0..4 {
        let p = (col..4)
            .max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))
            .unwrap();
        a.swap(col, p);
        y.swap(col, p);
        for row in col + 1..4 {
            let f = a[row][col] / a[col][col];
            for k in col..4 {
                a[row][k] -= f * a[col][k];
            }
            y[row] -= f * y[col];
        }
    }
    for col in (0..4).rev() {
        for k in col + 1..4 {
            y[col] -= a[col][k] * y[k];
        }
        y[col] /= a[col][col];
    }
    d * y[0]
}

#[test]
fn a_small_move_of_the_single_pendulum_is_the_minimum_energy_control_of_its_linear_model() {
    // at d = 1 mm the angles are 1e-4 rad: the exact model is the linear one to 1e-8
    let (l, d, tf) = (5.0, 1e-3, 4.0);
    let p = Pendulum::new(l)
        .unwrap()
        .with_orientation(Orientation::Hanging);
    let omega = p.flat().modes[0].omega();
    let plant: Arc<dyn Plant> = Arc::new(p);
    let m = OptimalControl::new(plant, Move::new(d, tf).unwrap())
        .end_acceleration(EndAcceleration::Free)
        .solve()
        .unwrap();
    let expected = linear_minimum(l, omega, d, tf);
    let got = m.report().objective;
    assert!(
        (got - expected).abs() <= 2e-4 * expected,
        "{got} against {expected}"
    );
    // zero end accelerations cost more
    let fixed = OptimalControl::new(m.plant_arc(), Move::new(d, tf).unwrap())
        .solve()
        .unwrap();
    assert!(fixed.report().objective > got);
}

#[test]
fn the_acceleration_limit_holds_and_an_impossible_one_is_certified() {
    let plant = hanging_double();
    let mv = Move::new(1.0, 4.0).unwrap();
    let free = OptimalControl::new(plant.clone(), mv).solve().unwrap();
    let peak = (0..=400)
        .map(|k| free.cart(4.0 * k as f64 / 400.0).acceleration.abs())
        .fold(0.0, f64::max);
    let a_max = 0.8 * peak;
    let m = OptimalControl::new(plant.clone(), mv)
        .limits(Limits::none().with_a_max(a_max))
        .solve()
        .unwrap();
    assert!(m.report().max_limit_violation < 1e-6 * a_max);
    assert!(m.report().objective >= free.report().objective);
    assert!(end_state(&m, &*plant) < 1e-9);
    // 1 m in 4 s needs at least 4 d / tf² = 0.25 m/s²
    let err = OptimalControl::new(plant, mv)
        .limits(Limits::none().with_a_max(0.2))
        .solve()
        .unwrap_err();
    assert!(matches!(err, OcpError::Infeasible(_)), "{err}");
    assert_eq!(err.exit_code(), 2);
}

#[test]
fn a_swinging_start_ends_at_rest() {
    let plant: Arc<dyn Plant> = Arc::new(
        Pendulum::new(5.0)
            .unwrap()
            .with_orientation(Orientation::Hanging),
    );
    let b = Boundary {
        start: EndState {
            theta: vec![5f64.to_radians()],
            omega: vec![-3f64.to_radians()],
            ..EndState::rest(0.0)
        },
        end: EndState::rest(10.0),
    };
    let m = OptimalControl::new(plant.clone(), Move::new(10.0, 8.0).unwrap())
        .boundary(b)
        .solve()
        .unwrap();
    let sim = Simulator::new(SimSettings::default().rtol(1e-12).atol(1e-14)).unwrap();
    let out = sim
        .simulate_from(&m, &*plant, &[5f64.to_radians()], &[-3f64.to_radians()])
        .unwrap();
    assert!(out.theta_final.abs() < 1e-9 && out.theta_dot_final.abs() < 1e-9);
}

#[test]
fn least_time_meets_the_limit_and_beats_the_same_move_slower() {
    let plant: Arc<dyn Plant> = Arc::new(Pendulum::new(10.0).unwrap());
    let limits = Limits::none().with_a_max(1.0);
    let settings = OcpSettings {
        max_intervals: 200,
        ..OcpSettings::default()
    };
    let m = OptimalControl::new(plant.clone(), Move::new(2.0, 7.0).unwrap())
        .limits(limits)
        .objective(OcpObjective::MinimumTime)
        .settings(settings)
        .solve()
        .unwrap();
    let tf = m.report().tf;
    eprintln!("{:?}", m.report());
    // a cart alone needs 2 √(d/a) = 2.83 s; the inverted pendulum needs more
    assert!(tf > 2.0 * 2f64.sqrt() && tf < 6.692);
    assert!(m.report().max_limit_violation < 1e-6);
    // the grids' least times fall as the grid is refined
    let h = &m.report().refinements;
    assert!(h.windows(2).all(|w| w[1].objective < w[0].objective));
    // and the fixed-duration problem a little slower is feasible under the same limit
    let slower = OptimalControl::new(plant.clone(), Move::new(2.0, 1.01 * tf).unwrap())
        .limits(limits)
        .settings(OcpSettings {
            intervals: 200,
            ..settings
        })
        .solve()
        .unwrap();
    assert!(slower.report().max_limit_violation == 0.0);
    assert!(end_state(&slower, &*plant) < 1e-7);
}
