//! The one integrator call of the shooting design: DOP853 (Hairer's order-8 Runge–Kutta with
//! step-size control) on a state of any size, for the segment trajectories and their
//! variational equations (`docs/theory.md` (T8.3)).
//!
//! Backed by `ode_solvers`' `Dop853`, whose stage 12 is evaluated at the wrong time for a
//! right-hand side that depends on `t` (0.6.2): time is carried as the first state component
//! (`t' = 1`) so the cart's acceleration `u(t)` is always read at the right instant.

use std::cell::Cell;

use ode_solvers::{DVector, Dop853, OutputType, System};

/// Step budget of one segment (a segment normally takes tens of steps: a trial that needs
/// more has gone wild and is rejected).
const MAX_STEPS: u32 = 20_000;

/// Tolerances of one integration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Tolerance {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Largest step, s.
    pub h_max: f64,
}

/// Why an integration stopped early.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Stop {
    /// The `stop` predicate held at time `t` (a fall).
    Predicate(f64),
    /// The integrator failed.
    Failed(String),
}

struct Rhs<'a, F, S> {
    f: &'a F,
    stop: &'a S,
    stopped: &'a Cell<Option<f64>>,
}

impl<F, S> System<f64, DVector<f64>> for Rhs<'_, F, S>
where
    F: Fn(f64, &[f64], &mut [f64]),
    S: Fn(&[f64]) -> bool,
{
    fn system(&self, _x: f64, y: &DVector<f64>, dy: &mut DVector<f64>) {
        let y = y.as_slice();
        let dy = dy.as_mut_slice();
        dy[0] = 1.0;
        (self.f)(y[0], &y[1..], &mut dy[1..]);
    }

    fn solout(&mut self, x: f64, y: &DVector<f64>, _dy: &DVector<f64>) -> bool {
        if (self.stop)(&y.as_slice()[1..]) {
            self.stopped.set(Some(x));
            return true;
        }
        false
    }
}

/// Integrates `y' = f(t, y)` from `(t0, y0)` to `t1` and writes `y(t1)` into `y1`; stops with
/// [`Stop::Predicate`] after the first accepted step where `stop(y)` holds. With `record`, every
/// accepted step's `(t, y)` is appended (the first entry is `(t0, y0)`).
#[allow(clippy::too_many_arguments)]
pub(crate) fn dop853<F, S>(
    f: &F,
    t0: f64,
    t1: f64,
    y0: &[f64],
    tol: Tolerance,
    stop: &S,
    y1: &mut [f64],
    record: Option<&mut Vec<(f64, Vec<f64>)>>,
) -> Result<usize, Stop>
where
    F: Fn(f64, &[f64], &mut [f64]),
    S: Fn(&[f64]) -> bool,
{
    let mut y = DVector::zeros(y0.len() + 1);
    y[0] = t0;
    y.as_mut_slice()[1..].copy_from_slice(y0);
    let stopped = Cell::new(None);
    let rhs = Rhs {
        f,
        stop,
        stopped: &stopped,
    };
    let mut solver = Dop853::from_param(
        rhs,
        t0,
        t1,
        t1 - t0,
        y,
        tol.rtol,
        tol.atol,
        0.9,
        0.0,
        0.333,
        6.0,
        tol.h_max,
        0.0,
        MAX_STEPS,
        1000,
        OutputType::Sparse,
    );
    let stats = solver
        .integrate()
        .map_err(|e| Stop::Failed(e.to_string()))?;
    if let Some(t) = stopped.get() {
        return Err(Stop::Predicate(t));
    }
    let (ts, ys) = (solver.x_out(), solver.y_out());
    let last = match (ts.last(), ys.last()) {
        (Some(&t), Some(y)) if (t - t1).abs() <= 1e-9 * t1.abs().max(1.0) => y,
        _ => return Err(Stop::Failed("the integration did not reach its end".into())),
    };
    y1.copy_from_slice(&last.as_slice()[1..]);
    if let Some(out) = record {
        for (t, y) in ts.iter().zip(ys) {
            out.push((*t, y.as_slice()[1..].to_vec()));
        }
    }
    Ok(stats.accepted_steps as usize)
}
