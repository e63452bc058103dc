//! One shooting interval of the exact model and its sensitivities (`docs/theory.md` (T12.23)).
//!
//! In scaled time the plant's state `x = (q, q')` obeys `dx/dτ = T f(x, u(τ))`. On interval `j`
//! the end state `F_j(s_j, c, T)` and its derivatives
//!
//! ```text
//! Φ' = T A Φ,   Φ(τ_j) = I           (∂F_j/∂s_j)
//! Ψ' = T A Ψ + T b Hᵀ,   Ψ(τ_j) = 0  (∂F_j/∂c_j, the interval's four coefficients)
//! Z' = T A Z + f,   Z(τ_j) = 0       (∂F_j/∂T)
//! ```
//!
//! (`A = ∂f/∂x`, `b = ∂f/∂u`) are integrated together by the project's DOP853
//! (`sta_sim::dop853`); the end state alone is integrated again at the tight tolerance for the
//! defects.

// Index loops over block structure read as the formulas they implement.
#![allow(clippy::needless_range_loop)]

use std::cell::RefCell;

use sta_core::Plant;
use sta_sim::dop853::{integrate, integrate_steps, Settings};
use sta_sim::Quintic;

use crate::input::{hermite, Grid};

/// Step budget of one interval: a trial that needs more has gone wild and is rejected.
const MAX_STEPS: u32 = 20_000;

/// The points inside an interval (local `s`) where the force is sampled besides the knots:
/// with them a cubic input that vanishes at all four is zero, so no input hides between the
/// samples of `∫F² dt` (Simpson's 3/8 rule, `docs/theory.md` (T12.33)).
pub(crate) const INNER: [f64; 2] = [1.0 / 3.0, 2.0 / 3.0];

/// The plant's exact model as a first-order system of dimension `2n`.
pub(crate) struct Model<'a> {
    pub plant: &'a dyn Plant,
    pub n: usize,
}

impl Model<'_> {
    pub fn dim(&self) -> usize {
        2 * self.n
    }

    #[inline]
    fn rhs(&self, x: &[f64], u: f64, dx: &mut [f64]) {
        let n = self.n;
        dx[..n].copy_from_slice(&x[n..2 * n]);
        self.plant
            .acceleration(&x[..n], &x[n..2 * n], u, &mut dx[n..2 * n]);
    }

    /// `A = ∂f/∂x` (row-major `m×m`) and `b = ∂f/∂u`; `scratch` holds the plant's blocks,
    /// `2n² + n` long (the right-hand side of the sensitivities runs this at every stage, so
    /// it allocates nothing).
    fn jacobian(&self, x: &[f64], u: f64, a: &mut [f64], b: &mut [f64], scratch: &mut [f64]) {
        let n = self.n;
        let m = 2 * n;
        let (dq, rest) = scratch.split_at_mut(n * n);
        let (dqd, du) = rest.split_at_mut(n * n);
        self.plant
            .jacobian(&x[..n], &x[n..m], u, dq, dqd, &mut du[..n]);
        a.fill(0.0);
        b.fill(0.0);
        for i in 0..n {
            a[i * m + n + i] = 1.0;
            for j in 0..n {
                a[(n + i) * m + j] = dq[i * n + j];
                a[(n + i) * m + n + j] = dqd[i * n + j];
            }
            b[n + i] = du[i];
        }
    }
}

/// The end state of an interval and its sensitivities.
#[derive(Debug, Clone)]
pub(crate) struct Sensitivity {
    /// `F_j` at the sensitivities' tolerance, length `m` (the defects use [`Shooter::end`]).
    #[allow(dead_code)]
    pub end: Vec<f64>,
    /// `∂F_j/∂s_j`, row-major `m×m`.
    pub a: Vec<f64>,
    /// `∂F_j/∂c_j`, row-major `m×4`.
    pub b: Vec<f64>,
    /// `∂F_j/∂T`, length `m`.
    pub t: Vec<f64>,
}

/// Integrates one interval at a time.
pub(crate) struct Shooter<'a> {
    pub model: Model<'a>,
    pub grid: Grid,
    /// Tolerance (relative and absolute) of the defect integrations.
    pub tight: f64,
    /// Tolerance of the sensitivity integrations (they only steer the iteration).
    pub loose: f64,
}

fn settings(tol: f64, h_max: f64) -> Settings {
    Settings {
        rtol: tol,
        atol: tol,
        h_max,
        max_steps: MAX_STEPS,
        growth: 0.0,
    }
}

impl Shooter<'_> {
    /// `F_j(start, c, T)`, or `None` when the integration fails. With `record`, the quintic
    /// Hermite pieces of every accepted step are appended, in real time `t = T τ`: `(t0, one
    /// quintic per coordinate)`.
    pub fn end(
        &self,
        c: &[f64],
        big_t: f64,
        j: usize,
        start: &[f64],
        record: Option<&mut Vec<(f64, Vec<Quintic>)>>,
    ) -> Option<Vec<f64>> {
        self.leg(c, big_t, j, (0.0, 1.0), start, record)
    }

    /// `F_j` and the states at the interval's [`INNER`] points, or `None` when an integration
    /// fails.
    pub fn end_and_inner(
        &self,
        c: &[f64],
        big_t: f64,
        j: usize,
        start: &[f64],
    ) -> Option<(Vec<f64>, Vec<Vec<f64>>)> {
        let mut inner = Vec::with_capacity(INNER.len());
        let mut at = (0.0, start.to_vec());
        for &s in &INNER {
            let x = self.leg(c, big_t, j, (at.0, s), &at.1, None)?;
            inner.push(x.clone());
            at = (s, x);
        }
        let end = self.leg(c, big_t, j, (at.0, 1.0), &at.1, None)?;
        Some((end, inner))
    }

    /// The state at local `s = part.1` of interval `j` from `start` at `s = part.0`.
    fn leg(
        &self,
        c: &[f64],
        big_t: f64,
        j: usize,
        part: (f64, f64),
        start: &[f64],
        mut record: Option<&mut Vec<(f64, Vec<Quintic>)>>,
    ) -> Option<Vec<f64>> {
        let (g, model) = (self.grid, &self.model);
        let (t0, h) = (g.knot(j), g.h());
        let (from, to) = (t0 + part.0 * h, t0 + part.1 * h);
        let f = |tau: f64, x: &Vec<f64>, dx: &mut Vec<f64>| {
            model.rhs(x, g.input(c, j, (tau - t0) / h), dx);
            dx.iter_mut().for_each(|v| *v *= big_t);
        };
        let mut end = start.to_vec();
        let mut reached = from;
        integrate_steps(
            f,
            from,
            to,
            start.to_vec(),
            &settings(self.tight, h),
            |step| {
                reached = step.t;
                end.copy_from_slice(step.y);
                if let Some(out) = record.as_deref_mut() {
                    // in real time t = T τ: the state's rates are q' itself and q'' = (T f)/T
                    let n = self.model.n;
                    let (y0, y1, f0, f1) = (step.y0, step.y, step.f0, step.f);
                    let pieces = (0..n)
                        .map(|i| {
                            Quintic::new(
                                big_t * step.t0,
                                big_t * step.h(),
                                [y0[i], y0[n + i], f0[n + i] / big_t],
                                [y1[i], y1[n + i], f1[n + i] / big_t],
                            )
                        })
                        .collect();
                    out.push((big_t * step.t0, pieces));
                }
                false
            },
        )
        .ok()?;
        let finite = end.iter().all(|v| v.is_finite());
        (finite && (reached - to).abs() <= 1e-12).then_some(end)
    }

    /// `F_j` with its sensitivities and, with `split`, the same at the interval's [`INNER`]
    /// points; `None` when the integration fails.
    pub fn sensitivity(
        &self,
        c: &[f64],
        big_t: f64,
        j: usize,
        start: &[f64],
        split: bool,
    ) -> Option<(Sensitivity, Vec<Sensitivity>)> {
        let (g, model) = (self.grid, &self.model);
        let m = model.dim();
        let cols = m + 5;
        let (t0, h) = (g.knot(j), g.h());
        let n = model.n;
        let scratch = RefCell::new((
            vec![0.0; m * m],
            vec![0.0; m],
            vec![0.0; m],
            vec![0.0; 2 * n * n + n],
        ));
        let f = |tau: f64, y: &Vec<f64>, dy: &mut Vec<f64>| {
            let s = (tau - t0) / h;
            let u = g.input(c, j, s);
            let phi = hermite(s);
            let mut guard = scratch.borrow_mut();
            let (a, b, fx, blocks) = &mut *guard;
            model.rhs(&y[..m], u, fx);
            model.jacobian(&y[..m], u, a, b, blocks);
            for i in 0..m {
                dy[i] = big_t * fx[i];
            }
            for col in 0..cols {
                let v = &y[m + col * m..m + (col + 1) * m];
                for i in 0..m {
                    // A's upper half is [0 I]: its rows pick the rates
                    let mut acc = if i < n {
                        v[n + i]
                    } else {
                        let row = &a[i * m..(i + 1) * m];
                        let mut acc = 0.0;
                        for (aik, vk) in row.iter().zip(v) {
                            acc += aik * vk;
                        }
                        acc
                    };
                    acc *= big_t;
                    if col >= m && col < m + 4 {
                        acc += big_t * b[i] * phi[col - m];
                    } else if col == m + 4 {
                        acc += fx[i];
                    }
                    dy[m + col * m + i] = acc;
                }
            }
        };
        let mut y0 = vec![0.0; m * (1 + cols)];
        y0[..m].copy_from_slice(start);
        for k in 0..m {
            y0[m + k * m + k] = 1.0;
        }
        let leg = |from: f64, to: f64, y0: Vec<f64>| {
            let mut y1 = y0.clone();
            let mut reached = from;
            integrate(&f, from, to, y0, &settings(self.loose, h), |t, y, _| {
                reached = t;
                y1.copy_from_slice(y);
                false
            })
            .ok()?;
            ((reached - to).abs() <= 1e-12 && y1.iter().all(|v| v.is_finite())).then_some(y1)
        };
        if split {
            let mut inner = Vec::with_capacity(INNER.len());
            let mut at = (t0, y0);
            for &s in &INNER {
                let y = leg(at.0, t0 + s * h, at.1)?;
                inner.push(unpack(&y, m));
                at = (t0 + s * h, y);
            }
            let end = leg(at.0, t0 + h, at.1)?;
            Some((unpack(&end, m), inner))
        } else {
            Some((unpack(&leg(t0, t0 + h, y0)?, m), Vec::new()))
        }
    }
}

/// The state and its sensitivities out of the integrated block vector `y1`.
fn unpack(y1: &[f64], m: usize) -> Sensitivity {
    let cols = m + 5;
    {
        let mut out = Sensitivity {
            end: y1[..m].to_vec(),
            a: vec![0.0; m * m],
            b: vec![0.0; m * 4],
            t: vec![0.0; m],
        };
        for col in 0..cols {
            for i in 0..m {
                let v = y1[m + col * m + i];
                if col < m {
                    out.a[i * m + col] = v;
                } else if col < m + 4 {
                    out.b[i * 4 + col - m] = v;
                } else {
                    out.t[i] = v;
                }
            }
        }
        out
    }
}
