//! The one integrator call of the shooting design: the project's own DOP853 (`sta_sim::dop853`,
//! Hairer's order-8 Runge–Kutta with step-size control, the integrator of the simulator) on a
//! state of any size, for the segment trajectories and their variational equations
//! (`docs/theory.md` (T8.3)).

use sta_sim::dop853::{integrate, Settings};

/// Step budget of one segment (a segment normally takes tens of steps: a trial that needs
/// more has gone wild and is rejected).
const MAX_STEPS: u32 = 20_000;

/// Accepted steps `(t, y, y')` of one integration.
pub(crate) type Record = Vec<(f64, Vec<f64>, Vec<f64>)>;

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

/// Integrates `y' = f(t, y)` from `(t0, y0)` to `t1` and writes `y(t1)` into `y1`; stops with
/// [`Stop::Predicate`] after the first accepted step where `stop(y)` holds. With `record`, every
/// accepted step's `(t, y, y')` is appended (the first entry is `t0`). Returns the number of
/// accepted steps.
#[allow(clippy::too_many_arguments)]
pub(crate) fn dop853<F, S>(
    f: &F,
    t0: f64,
    t1: f64,
    y0: &[f64],
    tol: Tolerance,
    stop: &S,
    y1: &mut [f64],
    mut record: Option<&mut Record>,
) -> Result<usize, Stop>
where
    F: Fn(f64, &[f64], &mut [f64]),
    S: Fn(&[f64]) -> bool,
{
    let settings = Settings {
        rtol: tol.rtol,
        atol: tol.atol,
        h_max: tol.h_max,
        max_steps: MAX_STEPS,
        growth: 0.0,
    };
    if let Some(out) = record.as_deref_mut() {
        let mut dy = vec![0.0; y0.len()];
        f(t0, y0, &mut dy);
        out.push((t0, y0.to_vec(), dy));
    }
    let mut stopped = None;
    let mut reached = t0;
    let mut steps = 0;
    integrate(
        |t, y: &Vec<f64>, dy: &mut Vec<f64>| f(t, y, dy),
        t0,
        t1,
        y0.to_vec(),
        &settings,
        |t, y, dy| {
            steps += 1;
            reached = t;
            y1.copy_from_slice(y);
            if let Some(out) = record.as_deref_mut() {
                out.push((t, y.clone(), dy.clone()));
            }
            if stop(y) {
                stopped = Some(t);
                return true;
            }
            false
        },
    )
    .map_err(|e| Stop::Failed(e.to_string()))?;
    if let Some(t) = stopped {
        return Err(Stop::Predicate(t));
    }
    if (reached - t1).abs() > 1e-9 * t1.abs().max(1.0) {
        return Err(Stop::Failed("the integration did not reach its end".into()));
    }
    Ok(steps)
}
