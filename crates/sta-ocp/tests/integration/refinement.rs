//! The grid refinement (`docs/theory.md` (T12.28)–(T12.30), (T12.37)–(T12.39)): refined grids
//! start at the coarser optimum with its multipliers and the constraints' curvature and take
//! Newton steps, an intermediate grid stops once its objective has settled, and the grid that
//! ends the refinement is solved to the full tolerances; checked on Kelly's swing-up against
//! the test's own RK4 re-run.

use std::f64::consts::PI;
use std::sync::Arc;

use sta_core::Plant;

use crate::swing_up::{kelly, kelly_problem, rerun};

/// Kelly's swing-up (SIAM Review 59(4), 2017) refined to `max_intervals`.
fn kelly_refined(max_intervals: usize) -> (Arc<dyn Plant>, sta_ocp::OptimalMotion) {
    let plant = kelly();
    let m = kelly_problem(&plant, max_intervals).solve().unwrap();
    (plant, m)
}

#[test]
fn the_swing_ups_refined_grids_take_a_handful_of_iterations() {
    let (plant, m) = kelly_refined(200);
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
    let end = rerun(&m, &*plant, &[PI, 0.0], 20_000).end_error;
    assert!(end < 1e-8, "{end:e} {r:?}");
}
