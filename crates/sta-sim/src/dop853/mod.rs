//! The crate's own DOP853 stepper, for a state of any dimension: the explicit Runge–Kutta
//! method of Dormand and Prince of order 8 with embedded error estimators of orders 5 and 3, its
//! step-size controller and initial-step heuristic, as in Hairer's Fortran code `DOP853`
//! (E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential Equations I*, 2nd ed.,
//! Springer 1993, §II.5 and §II.10; `docs/theory.md` §6, the integrator behind (T1.1), (T6.1)
//! and (T7.1)).
//!
//! Time is the true independent variable (stage 12 is evaluated at `t + h`, c₁₂ = 1) and every
//! coefficient is a `const`. The state is any [`State`]: a fixed-size `[f64; D]` (kept on the
//! stack, the loops unrolled: the simulator's pendulum and chains) or a `Vec<f64>` of any
//! length (variational equations, closed-loop systems), whose stage buffers are allocated once
//! per integration. Nothing is allocated per step. After every accepted step the caller's
//! callback receives a [`Step`]: both ends of the step with their derivatives, and the
//! interpolants built from them (cubic Hermite for any component, quintic Hermite for a
//! second-order system), so that values between steps cost no extra evaluation.
//!
//! ```
//! use sta_sim::dop853::{integrate_steps, Settings};
//! // a dynamic-size state: three uncoupled oscillators y_i'' = −i² y_i, written [y, y']
//! let n = 3;
//! let s = Settings { rtol: 1e-12, atol: 1e-14, h_max: 1.0, max_steps: 10_000, growth: 0.0 };
//! let y0: Vec<f64> = (0..2 * n).map(|i| if i < n { 0.0 } else { 1.0 }).collect();
//! let mut at_half = vec![0.0; 2 * n];
//! integrate_steps(
//!     |_t, y: &Vec<f64>, dy: &mut Vec<f64>| {
//!         for i in 0..n {
//!             let w = (i + 1) as f64;
//!             dy[i] = y[n + i];
//!             dy[n + i] = -w * w * y[i];
//!         }
//!     },
//!     0.0, 1.0, y0, &s,
//!     |step| {
//!         if step.t0 <= 0.5 && 0.5 <= step.t {
//!             for i in 0..n {
//!                 // dense output between the step's ends
//!                 at_half[i] = step.second_order(i).value(0.5);
//!             }
//!         }
//!         false
//!     },
//! )?;
//! for i in 0..n {
//!     let w = (i + 1) as f64;
//!     assert!((at_half[i] - (0.5 * w).sin() / w).abs() < 1e-6);
//! }
//! # Ok::<(), sta_sim::dop853::Failure>(())
//! ```

use std::fmt;

mod tableau;
pub use tableau::*;

/// Settings of one integration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Largest step.
    pub h_max: f64,
    /// Budget of steps (accepted and rejected).
    pub max_steps: u32,
    /// Growth rate λ ≥ 0 (1/s) of errors between a step and `tf`: the tolerances of a step
    /// ending at `t` are multiplied by [`tolerance_weight`]`(λ, tf − t, rtol)`, so that an
    /// error made early, amplified by about `e^{λ(tf − t)}` by the end (an unstable system),
    /// reaches `tf` near the tolerances rather than `e^{λ tf}` times them: control of the
    /// final state's error instead of each step's. `0` (per-step tolerances, Hairer's) is the
    /// usual choice.
    pub growth: f64,
}

/// Smallest effective relative tolerance [`tolerance_weight`] allows: a few units of round-off,
/// below which no step can meet its tolerance.
pub const MIN_WEIGHTED_RTOL: f64 = 1e-15;

/// The factor `max(e^{−λ r}, MIN_WEIGHTED_RTOL / rtol)` (at most 1) by which a step's
/// tolerances are multiplied when errors grow at the rate `λ` (1/s) over the time `r` (s) left
/// until the end.
///
/// ```
/// use sta_sim::dop853::tolerance_weight;
/// assert_eq!(tolerance_weight(0.0, 2.0, 1e-12), 1.0);
/// assert!((tolerance_weight(2.0, 1.0, 1e-12) - (-2.0f64).exp()).abs() < 1e-15);
/// // never below what double precision can deliver
/// assert_eq!(tolerance_weight(50.0, 2.0, 1e-12), 1e-3);
/// ```
pub fn tolerance_weight(growth: f64, remaining: f64, rtol: f64) -> f64 {
    let floor = (MIN_WEIGHTED_RTOL / rtol).min(1.0);
    if growth > 0.0 && remaining > 0.0 {
        (-growth * remaining).exp().max(floor)
    } else {
        1.0
    }
}

/// Counters of one integration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Counts {
    /// Right-hand-side evaluations.
    pub evaluations: u32,
    /// Accepted steps.
    pub accepted: u32,
    /// Rejected steps (the first step's rejections are not counted, as in Hairer's code).
    pub rejected: u32,
}

/// Why an integration stopped early.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Failure {
    /// The step budget was spent before the end.
    TooManySteps {
        /// Time reached.
        t: f64,
        /// Steps taken.
        steps: u32,
    },
    /// The step became negligible against `t`.
    StepSizeUnderflow {
        /// Time reached.
        t: f64,
    },
    /// The stiffness test failed 15 times in a row.
    Stiff {
        /// Time reached.
        t: f64,
    },
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            // the time is part of the error that wraps this one; "x" in ode_solvers' wording
            // is the independent variable, which here is time
            Failure::TooManySteps { t, steps } => {
                write!(f, "needs more than {steps} steps (stopped at t = {t:e} s)")
            }
            Failure::StepSizeUnderflow { t } => {
                write!(f, "the step size underflowed at t = {t:e} s")
            }
            Failure::Stiff { t } => write!(f, "the problem became stiff at t = {t:e} s"),
        }
    }
}

impl std::error::Error for Failure {}

/// The step-size controller of `DOP853` with β = 0: `h_new = h / clamp(err^(1/8) / 0.9)`,
/// the factor limited to [1/6, 1/0.333].
const SAFETY: f64 = 0.9;
const FACC1: f64 = 1.0 / 0.333;
const FACC2: f64 = 1.0 / 6.0;
const UROUND: f64 = f64::EPSILON;
/// Stiffness test every `NSTIFF` accepted steps, threshold on |h λ|.
const NSTIFF: u32 = 1000;
const STIFF_HLAMB: f64 = 6.1;

/// A state vector the stepper can integrate: a fixed-size array or a `Vec<f64>`.
///
/// Implemented for `[f64; D]` (any `D`, kept on the stack) and `Vec<f64>` (any length, fixed
/// for the whole integration).
pub trait State: Clone {
    /// The components.
    fn as_slice(&self) -> &[f64];
    /// The components, mutably.
    fn as_mut_slice(&mut self) -> &mut [f64];
    /// A state of the same dimension with every component zero.
    fn zeros_like(&self) -> Self;
}

impl<const D: usize> State for [f64; D] {
    #[inline(always)]
    fn as_slice(&self) -> &[f64] {
        self
    }
    #[inline(always)]
    fn as_mut_slice(&mut self) -> &mut [f64] {
        self
    }
    #[inline(always)]
    fn zeros_like(&self) -> Self {
        [0.0; D]
    }
}

impl State for Vec<f64> {
    #[inline(always)]
    fn as_slice(&self) -> &[f64] {
        self
    }
    #[inline(always)]
    fn as_mut_slice(&mut self) -> &mut [f64] {
        self
    }
    fn zeros_like(&self) -> Self {
        vec![0.0; self.len()]
    }
}

/// One accepted step `[t0, t]`, as the callback of [`integrate_steps`] sees it: the state and
/// its derivative `f(t, y)` at both ends (`f` at the end is the next step's first stage, so it
/// costs nothing), and the interpolants they define.
#[derive(Debug, Clone, Copy)]
pub struct Step<'a, S> {
    /// Start of the step.
    pub t0: f64,
    /// End of the step (the new current time).
    pub t: f64,
    /// State at `t0`.
    pub y0: &'a S,
    /// State at `t`.
    pub y: &'a S,
    /// `f(t0, y0)`.
    pub f0: &'a S,
    /// `f(t, y)`.
    pub f: &'a S,
}

impl<S: State> Step<'_, S> {
    /// The step size `t − t0`.
    pub fn h(&self) -> f64 {
        self.t - self.t0
    }

    /// Component `i` at `s ∈ [t0, t]` by cubic Hermite interpolation of the values and
    /// derivatives at both ends (error O(h⁴); works for any system).
    pub fn cubic(&self, i: usize, s: f64) -> f64 {
        let h = self.h();
        let (y0, y1) = (self.y0.as_slice()[i], self.y.as_slice()[i]);
        let (f0, f1) = (self.f0.as_slice()[i] * h, self.f.as_slice()[i] * h);
        let x = if h != 0.0 { (s - self.t0) / h } else { 1.0 };
        let d = y1 - y0;
        // y0 + x (f0 + x ((3d − 2f0 − f1) + x (f0 + f1 − 2d)))
        y0 + x * (f0 + x * ((3.0 * d - 2.0 * f0 - f1) + x * (f0 + f1 - 2.0 * d)))
    }

    /// Every component at `s ∈ [t0, t]` by cubic Hermite interpolation, into `out`.
    pub fn cubic_into(&self, s: f64, out: &mut [f64]) {
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.cubic(i, s);
        }
    }

    /// For a second-order system laid out as `y = [q, q']` (`n` = half the dimension,
    /// `f = [q', q'']`): the quintic Hermite interpolant of `q_i` from `q_i, q_i', q_i''` at
    /// both ends (error O(h⁶)), with its rate, its maximum and level crossings.
    pub fn second_order(&self, i: usize) -> crate::Quintic {
        let n = self.y.as_slice().len() / 2;
        let (y0, y1) = (self.y0.as_slice(), self.y.as_slice());
        let (f0, f1) = (self.f0.as_slice(), self.f.as_slice());
        crate::Quintic::new(
            self.t0,
            self.h(),
            [y0[i], y0[n + i], f0[n + i]],
            [y1[i], y1[n + i], f1[n + i]],
        )
    }
}

/// `out = y + Σ (h c_j)·k_j` component-wise, summed oldest stage first: the newest stage, on
/// which the next evaluation waits, enters last through one multiply and one add (the products
/// `h c` and the older partial sums are ready before it).
#[inline(always)]
#[allow(clippy::needless_range_loop)]
fn stage<const M: usize>(out: &mut [f64], y: &[f64], h: f64, c: [f64; M], k: [&[f64]; M]) {
    let n = out.len();
    let mut hc = [0.0; M];
    for j in 0..M {
        hc[j] = h * c[j];
    }
    out.copy_from_slice(&y[..n]);
    // the same sum per component, oldest stage first; each stage slice is cut to `n` once, so
    // the inner loop has no bounds check (and, for a fixed-size state, is fully unrolled)
    for j in 0..M {
        let kj = &k[j][..n];
        for i in 0..n {
            out[i] += hc[j] * kj[i];
        }
    }
}

/// Integrates `y' = f(t, y)` from `(t0, y0)` to `tf > t0`, calling `solout(t, y, f(t, y))`
/// after every accepted step; `solout` returning `true` stops the run (successfully). `f`
/// writes `y'` into its last argument.
///
/// The step-size control is `DOP853`'s: the error norm mixes the 5th- and 3rd-order estimates
/// (`err₅² / (err₅² + 0.01 err₃²)` weighting), safety factor 0.9, step ratio within
/// [0.333, 6], no PI term (β = 0), the initial step from Hairer's `HINIT`, and the stiffness
/// test every 1000 accepted steps. Returns the counters, or why it stopped early. See
/// [`integrate_steps`] for a callback that sees the whole step (dense output).
///
/// ```
/// use sta_sim::dop853::{integrate, Settings};
/// // y'' = −y from (0, 1): y(π) = 0, y'(π) = −1
/// let s = Settings { rtol: 1e-12, atol: 1e-14, h_max: 1.0, max_steps: 1000, growth: 0.0 };
/// let mut end = [0.0; 2];
/// integrate(
///     |_t, y: &[f64; 2], dy: &mut [f64; 2]| *dy = [y[1], -y[0]],
///     0.0, std::f64::consts::PI, [0.0, 1.0], &s,
///     |_t, y, _dy| {
///         end = *y;
///         false
///     },
/// )?;
/// assert!(end[0].abs() < 1e-11 && (end[1] + 1.0).abs() < 1e-11);
/// # Ok::<(), sta_sim::dop853::Failure>(())
/// ```
#[inline]
pub fn integrate<S, F, O>(
    f: F,
    t0: f64,
    tf: f64,
    y0: S,
    settings: &Settings,
    mut solout: O,
) -> Result<Counts, Failure>
where
    S: State,
    F: FnMut(f64, &S, &mut S),
    O: FnMut(f64, &S, &S) -> bool,
{
    integrate_steps(f, t0, tf, y0, settings, |step| {
        solout(step.t, step.y, step.f)
    })
}

/// [`integrate`] with a callback that receives each accepted [`Step`] whole: both ends, their
/// derivatives and the interpolants between them. Returning `true` stops the run.
///
/// The state's dimension is fixed by `y0`; a `Vec<f64>` state has its 14 stage buffers
/// allocated here once, a `[f64; D]` keeps them on the stack.
#[inline]
pub fn integrate_steps<S, F, O>(
    mut f: F,
    t0: f64,
    tf: f64,
    y0: S,
    settings: &Settings,
    mut solout: O,
) -> Result<Counts, Failure>
where
    S: State,
    F: FnMut(f64, &S, &mut S),
    O: FnMut(&Step<'_, S>) -> bool,
{
    let Settings {
        rtol,
        atol,
        h_max,
        max_steps,
        growth,
    } = *settings;
    let h_max = h_max.abs();
    let mut counts = Counts::default();
    let mut t = t0;
    let mut y = y0;
    let z = y.zeros_like();
    let (mut k1, mut k2, mut k3, mut k4) = (z.clone(), z.clone(), z.clone(), z.clone());
    let (mut k5, mut k6, mut k7, mut k8) = (z.clone(), z.clone(), z.clone(), z.clone());
    let (mut k9, mut k10, mut k11, mut k12) = (z.clone(), z.clone(), z.clone(), z.clone());
    let (mut k13, mut y_new, mut y12) = (z.clone(), z.clone(), z.clone());
    let mut ys = z;
    f(t, &y, &mut k1);
    let w0 = tolerance_weight(growth, tf - t, rtol);
    let mut h = hinit(
        &mut f,
        t,
        &y,
        &k1,
        &mut ys,
        &mut k2,
        h_max,
        rtol * w0,
        atol * w0,
    );
    counts.evaluations += 2;

    let (mut reject, mut last) = (false, false);
    let mut n_step = 0u32;
    let (mut iasti, mut nonsti) = (0u32, 0u32);
    loop {
        if n_step >= max_steps {
            return Err(Failure::TooManySteps { t, steps: n_step });
        }
        if 0.1 * h.abs() <= UROUND * t.abs() {
            return Err(Failure::StepSizeUnderflow { t });
        }
        if t + 1.01 * h - tf > 0.0 {
            h = tf - t;
            last = true;
        }
        n_step += 1;

        macro_rules! eval {
            ($k:ident, $c:expr; $($a:expr, $kk:ident);+) => {{
                stage(ys.as_mut_slice(), y.as_slice(), h, [$($a),+], [$($kk.as_slice()),+]);
                f(t + $c * h, &ys, &mut $k);
            }};
        }
        eval!(k2, C[1]; A21, k1);
        eval!(k3, C[2]; A31, k1; A32, k2);
        eval!(k4, C[3]; A41, k1; A43, k3);
        eval!(k5, C[4]; A51, k1; A53, k3; A54, k4);
        eval!(k6, C[5]; A61, k1; A64, k4; A65, k5);
        eval!(k7, C[6]; A71, k1; A74, k4; A75, k5; A76, k6);
        eval!(k8, C[7]; A81, k1; A84, k4; A85, k5; A86, k6; A87, k7);
        eval!(k9, C[8]; A91, k1; A94, k4; A95, k5; A96, k6; A97, k7; A98, k8);
        eval!(k10, C[9]; A101, k1; A104, k4; A105, k5; A106, k6; A107, k7; A108, k8; A109, k9);
        eval!(k11, C[10]; A111, k1; A114, k4; A115, k5; A116, k6; A117, k7; A118, k8; A119, k9;
            A1110, k10);
        let t_new = t + h;
        stage(
            y12.as_mut_slice(),
            y.as_slice(),
            h,
            [A121, A124, A125, A126, A127, A128, A129, A1210, A1211],
            [
                k1.as_slice(),
                k4.as_slice(),
                k5.as_slice(),
                k6.as_slice(),
                k7.as_slice(),
                k8.as_slice(),
                k9.as_slice(),
                k10.as_slice(),
                k11.as_slice(),
            ],
        );
        f(t_new, &y12, &mut k12);
        counts.evaluations += 11;

        let (mut err5, mut err3) = (0.0, 0.0);
        {
            let w = tolerance_weight(growth, tf - t_new, rtol);
            let (rtol, atol) = (rtol * w, atol * w);
            let n = y.as_slice().len();
            let (yv, yn) = (&y.as_slice()[..n], &mut y_new.as_mut_slice()[..n]);
            let (k1, k6, k7, k8) = (
                &k1.as_slice()[..n],
                &k6.as_slice()[..n],
                &k7.as_slice()[..n],
                &k8.as_slice()[..n],
            );
            let (k9, k10, k11, k12) = (
                &k9.as_slice()[..n],
                &k10.as_slice()[..n],
                &k11.as_slice()[..n],
                &k12.as_slice()[..n],
            );
            for i in 0..n {
                let incr = B[0] * k1[i]
                    + B[5] * k6[i]
                    + B[6] * k7[i]
                    + B[7] * k8[i]
                    + B[8] * k9[i]
                    + B[9] * k10[i]
                    + B[10] * k11[i]
                    + B[11] * k12[i];
                let y_i = yv[i] + h * incr;
                yn[i] = y_i;
                let sk = atol + rtol * yv[i].abs().max(y_i.abs());
                let e3 = incr - BHH[0] * k1[i] - BHH[1] * k9[i] - BHH[2] * k12[i];
                let e5 = E5[0] * k1[i]
                    + E5[5] * k6[i]
                    + E5[6] * k7[i]
                    + E5[7] * k8[i]
                    + E5[8] * k9[i]
                    + E5[9] * k10[i]
                    + E5[10] * k11[i]
                    + E5[11] * k12[i];
                err3 += (e3 / sk) * (e3 / sk);
                err5 += (e5 / sk) * (e5 / sk);
            }
        }
        let mut deno = err5 + 0.01 * err3;
        if deno <= 0.0 {
            deno = 1.0;
        }
        let err = h.abs() * err5 * (1.0 / (deno * 2.0)).sqrt();

        // err^(1/8)
        let fac11 = err.sqrt().sqrt().sqrt();
        let fac = FACC2.max(FACC1.min(fac11 / SAFETY));
        let mut h_new = h / fac;
        if err <= 1.0 {
            counts.accepted += 1;
            f(t_new, &y_new, &mut k13);
            counts.evaluations += 1;
            if counts.accepted % NSTIFF == 0 || iasti > 0 {
                let (mut num, mut den) = (0.0, 0.0);
                for (((a, b), c), d) in k13
                    .as_slice()
                    .iter()
                    .zip(k12.as_slice())
                    .zip(y_new.as_slice())
                    .zip(y12.as_slice())
                {
                    num += (a - b).powi(2);
                    den += (c - d).powi(2);
                }
                let hlamb = if den > 0.0 {
                    h.abs() * (num / den).sqrt()
                } else {
                    0.0
                };
                if hlamb > STIFF_HLAMB {
                    nonsti = 0;
                    iasti += 1;
                    if iasti == 15 {
                        return Err(Failure::Stiff { t });
                    }
                } else {
                    nonsti += 1;
                    if nonsti == 6 {
                        iasti = 0;
                    }
                }
            }
            if h_new.abs() > h_max {
                h_new = h_max;
            }
            if reject {
                h_new = h_new.min(h);
            }
            reject = false;
            let stop = solout(&Step {
                t0: t,
                t: t_new,
                y0: &y,
                y: &y_new,
                f0: &k1,
                f: &k13,
            });
            std::mem::swap(&mut k1, &mut k13);
            std::mem::swap(&mut y, &mut y_new);
            t = t_new;
            if stop || last {
                return Ok(counts);
            }
        } else {
            h_new = h / FACC1.min(fac11 / SAFETY);
            reject = true;
            last = false;
            if counts.accepted >= 1 {
                counts.rejected += 1;
            }
        }
        h = h_new;
    }
}

/// Hairer's `HINIT`: a step with `h⁸ max(‖f₀‖, ‖f'‖) = 0.01` from one explicit Euler step,
/// at most `100 h₀` and `h_max`. Costs one evaluation of `f` (into `f1`, with `y1` as scratch).
#[allow(clippy::too_many_arguments)]
fn hinit<S: State, F: FnMut(f64, &S, &mut S)>(
    f: &mut F,
    t: f64,
    y: &S,
    f0: &S,
    y1: &mut S,
    f1: &mut S,
    h_max: f64,
    rtol: f64,
    atol: f64,
) -> f64 {
    let (yv, f0v) = (y.as_slice(), f0.as_slice());
    let sk = |i: usize| atol + rtol * yv[i].abs();
    let (mut dnf, mut dny) = (0.0, 0.0);
    for i in 0..yv.len() {
        dnf += (f0v[i] / sk(i)).powi(2);
        dny += (yv[i] / sk(i)).powi(2);
    }
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        (dny / dnf).sqrt() * 0.01
    };
    h = h.min(h_max);
    for (i, o) in y1.as_mut_slice().iter_mut().enumerate() {
        *o = yv[i] + h * f0v[i];
    }
    f(t + h, y1, f1);
    let mut der2 = 0.0;
    for (i, &g) in f1.as_slice().iter().enumerate() {
        der2 += ((g - f0v[i]) / sk(i)).powi(2);
    }
    let der2 = der2.sqrt() / h;
    let der12 = der2.abs().max(dnf.sqrt());
    let h1 = if der12 <= 1e-15 {
        (1e-6f64).max(h.abs() * 1e-3)
    } else {
        (0.01 / der12).powf(1.0 / 8.0)
    };
    (100.0 * h.abs()).min(h1).min(h_max)
}

#[cfg(test)]
mod tests;
