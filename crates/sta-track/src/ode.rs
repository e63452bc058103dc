//! The integrator behind every simulation of this crate (`docs/theory.md` §6 for the method,
//! §9 for its uses: the closed loop (T9.1) and the Riccati equation (T9.3)): `sta-sim`'s
//! DOP853 on a state of any size (`Vec<f64>`), behind one small internal function.

/// Tolerances and limits of one integration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Tolerances {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance (one for every component).
    pub atol: f64,
    /// Largest step.
    pub h_max: f64,
    /// Budget of steps (accepted and rejected) for one call.
    pub max_steps: u32,
}

pub(crate) use sta_sim::dop853::Failure;
use sta_sim::dop853::State;

/// One accepted step `[t0, t]` as the observers of this crate see it: the state and its
/// derivative at both ends, from which the quintic Hermite interpolant of every second-order
/// pair is built (`sta_sim::Quintic`).
pub(crate) struct Step<'a> {
    /// Start of the step, s.
    pub t0: f64,
    /// End of the step, s.
    pub t: f64,
    /// State at `t0`.
    pub y0: &'a [f64],
    /// State at `t`.
    pub y: &'a [f64],
    /// `f(t0, y0)`.
    pub f0: &'a [f64],
    /// `f(t, y)`.
    pub f: &'a [f64],
}

impl Step<'_> {
    /// The quintic Hermite interpolant of the coordinate at index `i` whose rate is at index
    /// `j` (`y[j] = y[i]'`, `f[j] = y[i]''`), error O(h⁶).
    pub fn quintic(&self, i: usize, j: usize) -> sta_sim::Quintic {
        sta_sim::Quintic::new(
            self.t0,
            self.t - self.t0,
            [self.y0[i], self.y0[j], self.f0[j]],
            [self.y[i], self.y[j], self.f[j]],
        )
    }
}

/// Integrates `y' = f(t, y)` from `t0` to `t1 > t0` in place, calling `observe(t, y, y')` after
/// every accepted step (`true` stops the run, as a success). Returns the right-hand-side
/// evaluations.
pub(crate) fn integrate<F, O>(
    f: &mut F,
    t0: f64,
    t1: f64,
    y: &mut [f64],
    tol: &Tolerances,
    observe: &mut O,
) -> Result<u32, Failure>
where
    F: FnMut(f64, &[f64], &mut [f64]),
    O: FnMut(f64, &[f64], &[f64]) -> bool,
{
    integrate_steps(f, t0, t1, y, tol, &mut |step: &Step<'_>| {
        observe(step.t, step.y, step.f)
    })
}

/// [`integrate`] with an observer that sees each accepted [`Step`] whole (dense output).
pub(crate) fn integrate_steps<F, O>(
    f: &mut F,
    t0: f64,
    t1: f64,
    y: &mut [f64],
    tol: &Tolerances,
    observe: &mut O,
) -> Result<u32, Failure>
where
    F: FnMut(f64, &[f64], &mut [f64]),
    O: FnMut(&Step<'_>) -> bool,
{
    if t1 <= t0 {
        return Ok(0);
    }
    // the closed loops of one to three links on the stack, anything else in a Vec
    match y.len() {
        4 => integrate_as::<[f64; 4], _, _>(f, t0, t1, y, tol, observe),
        6 => integrate_as::<[f64; 6], _, _>(f, t0, t1, y, tol, observe),
        8 => integrate_as::<[f64; 8], _, _>(f, t0, t1, y, tol, observe),
        _ => integrate_as::<Vec<f64>, _, _>(f, t0, t1, y, tol, observe),
    }
}

/// A state type built from a slice.
trait FromSlice: State {
    fn from_slice(y: &[f64]) -> Self;
}

impl<const D: usize> FromSlice for [f64; D] {
    fn from_slice(y: &[f64]) -> Self {
        let mut a = [0.0; D];
        a.copy_from_slice(y);
        a
    }
}

impl FromSlice for Vec<f64> {
    fn from_slice(y: &[f64]) -> Self {
        y.to_vec()
    }
}

fn integrate_as<S, F, O>(
    f: &mut F,
    t0: f64,
    t1: f64,
    y: &mut [f64],
    tol: &Tolerances,
    observe: &mut O,
) -> Result<u32, Failure>
where
    S: FromSlice,
    F: FnMut(f64, &[f64], &mut [f64]),
    O: FnMut(&Step<'_>) -> bool,
{
    let settings = sta_sim::dop853::Settings {
        rtol: tol.rtol,
        atol: tol.atol,
        h_max: tol.h_max.min(t1 - t0),
        max_steps: tol.max_steps,
        growth: 0.0,
    };
    let counts = sta_sim::dop853::integrate_steps(
        |t, y: &S, dy: &mut S| f(t, y.as_slice(), dy.as_mut_slice()),
        t0,
        t1,
        S::from_slice(y),
        &settings,
        |step| {
            y.copy_from_slice(step.y.as_slice());
            observe(&Step {
                t0: step.t0,
                t: step.t,
                y0: step.y0.as_slice(),
                y: step.y.as_slice(),
                f0: step.f0.as_slice(),
                f: step.f.as_slice(),
            })
        },
    )?;
    Ok(counts.evaluations)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segments_continue_a_time_dependent_right_hand_side() {
        let tol = Tolerances {
            rtol: 1e-12,
            atol: 1e-14,
            h_max: 10.0,
            max_steps: 10_000,
        };
        // y' = cos t in three segments
        let mut y = [0.0];
        for (a, b) in [(0.0, 1.0), (1.0, 2.5), (2.5, 7.0)] {
            integrate(
                &mut |t, _y: &[f64], d: &mut [f64]| d[0] = t.cos(),
                a,
                b,
                &mut y,
                &tol,
                &mut |_, _, _| false,
            )
            .unwrap();
        }
        assert!((y[0] - 7.0f64.sin()).abs() < 1e-12);
        // a stop leaves the state where it stopped
        let mut y = [1.0];
        let mut stopped_at = 0.0;
        integrate(
            &mut |_t, y: &[f64], d: &mut [f64]| d[0] = -y[0],
            0.0,
            10.0,
            &mut y,
            &Tolerances { h_max: 0.01, ..tol },
            &mut |t, _, _| {
                stopped_at = t;
                t > 0.1
            },
        )
        .unwrap();
        assert!(stopped_at > 0.1 && stopped_at < 0.12);
        assert!((y[0] - (-stopped_at).exp()).abs() < 1e-10);
    }
}
