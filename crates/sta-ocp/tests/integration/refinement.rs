//! The grid refinement (`docs/theory.md` (T12.28)–(T12.30), (T12.37)–(T12.39)): refined grids
//! start at the coarser optimum with its multipliers and the constraints' curvature and take
//! Newton steps, an intermediate grid stops once its objective has settled, and the grid that
//! ends the refinement is solved to the full tolerances; checked on Kelly's swing-up against
//! the test's own RK4 re-run.

use std::f64::consts::PI;
use std::sync::Arc;

use sta_core::{Boundary, CartMotion, Chain, EndState, Move, Orientation, Plant};
use sta_ocp::{EndAcceleration, OcpObjective, OptimalControl};
use sta_optim::Limits;

/// The largest |θ|, |θ'| at `tf` when the design's cart acceleration drives the exact plant
/// from `start`, by the test's own RK4 on `steps` steps.
fn end_error(motion: &dyn CartMotion, plant: &dyn Plant, start: [f64; 2], steps: usize) -> f64 {
    let tf = motion.duration();
    let h = tf / steps as f64;
    let rhs = |t: f64, x: [f64; 2]| {
        // just inside [0, tf]: a free end's acceleration steps to zero outside
        let u = motion.cart(t.clamp(1e-12, tf - 1e-12)).acceleration;
        let mut acc = [0.0];
        plant.acceleration(&x[..1], &x[1..], u, &mut acc);
        [x[1], acc[0]]
    };
    let mut x = start;
    for i in 0..steps {
        let t = i as f64 * h;
        let k1 = rhs(t, x);
        let k2 = rhs(
            t + h / 2.0,
            [x[0] + h / 2.0 * k1[0], x[1] + h / 2.0 * k1[1]],
        );
        let k3 = rhs(
            t + h / 2.0,
            [x[0] + h / 2.0 * k2[0], x[1] + h / 2.0 * k2[1]],
        );
        let k4 = rhs(t + h, [x[0] + h * k3[0], x[1] + h * k3[1]]);
        for c in 0..2 {
            x[c] += h / 6.0 * (k1[c] + 2.0 * k2[c] + 2.0 * k3[c] + k4[c]);
        }
    }
    x[0].abs().max(x[1].abs())
}

/// Kelly's swing-up (SIAM Review 59(4), 2017) refined to `max_intervals`.
fn kelly(max_intervals: usize) -> (Arc<dyn Plant>, sta_ocp::OptimalMotion) {
    let plant: Arc<dyn Plant> = Arc::new(
        Chain::new(vec![0.5], vec![0.3])
            .unwrap()
            .with_orientation(Orientation::Inverted)
            .with_cart(1.0, 0.0)
            .unwrap(),
    );
    let boundary = Boundary {
        start: EndState {
            theta: vec![PI],
            ..EndState::rest(0.0)
        },
        end: EndState::rest(1.0),
    };
    let m = OptimalControl::new(plant.clone(), Move::new(1.0, 2.0).unwrap())
        .boundary(boundary)
        .objective(OcpObjective::ForceEnergy)
        .end_acceleration(EndAcceleration::Free)
        .limits(Limits {
            f_max: Some(20.0),
            ..Limits::none()
        })
        .settings(sta_ocp::OcpSettings {
            max_intervals,
            ..Default::default()
        })
        .solve()
        .unwrap();
    (plant, m)
}

#[test]
fn the_swing_ups_refined_grids_take_a_handful_of_iterations() {
    let (plant, m) = kelly(200);
    let r = m.report();
    let grids: Vec<_> = r.refinements.iter().map(|g| g.intervals).collect();
    assert_eq!(grids, [50, 100, 200], "{r:?}");
    // started at the coarser optimum with its multipliers, each refined grid converges in a
    // few Newton steps (the Gauss–Newton Hessian alone took 177 and 156 at α = 1/2)
    for grid in &r.refinements[1..] {
        assert!(grid.iterations <= 6, "{r:?}");
    }
    // the last grid is solved to the full tolerances all the same
    assert!(r.max_defect < 1e-11, "{r:?}");
    // CasADi + IPOPT's optimum on 200 intervals, 58.8077 N² s
    assert!(
        (r.objective - 58.8077).abs() < 1e-3 * 58.8077,
        "{}",
        r.objective
    );
    let end = end_error(&m, &*plant, [PI, 0.0], 20_000);
    assert!(end < 1e-8, "{end:e} {r:?}");
}
