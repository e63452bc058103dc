//! The running figures of one integration, from its accepted steps (`docs/theory.md` §3, §6,
//! (T7.8)).
//!
//! Only final figures are kept — per coordinate a running maximum of |q_i| between steps, the
//! fall instant, the final state — no trajectory unless a trace is asked for. Between steps each
//! integrated coordinate is the quintic Hermite interpolant of the step (from q, q', q'' at both
//! ends). In the deviation form every reported coordinate is the total `q_r(t) + η(t)` formed at
//! its own instant (η from the interpolant, q_r from the design), never an interpolant of the
//! total across a step; its maximum on a step is found on 16 samples refined by golden-section
//! search. A fall ([`Plant::fallen`](sta_core::Plant::fallen)) is located by bisection on the
//! interpolated state.

// index loops over the coordinates, as in the equations (several arrays per index)
#![allow(clippy::needless_range_loop)]

use sta_core::MAX_COORDINATES;

use crate::force::StepLog;
use crate::hermite::Quintic;
use crate::models::{Model, FALL_ANGLE};
use crate::outcome::LinkOutcome;

/// Twice [`MAX_COORDINATES`]: the largest state `[q, q']`.
const MAX_STATE: usize = 2 * MAX_COORDINATES;

/// Sampled series of one run: times and, per coordinate, q and q'.
#[derive(Debug, Default)]
pub(crate) struct Samples {
    pub(crate) t: Vec<f64>,
    pub(crate) q: Vec<Vec<f64>>,
    pub(crate) qd: Vec<Vec<f64>>,
}

/// One accepted step as the tracker evaluates it: the interpolant of each integrated
/// coordinate, and the reference in the deviation form.
struct StepView<'a, R> {
    model: &'a R,
    n: usize,
    q: &'a [Quintic],
}

impl<R: Model> StepView<'_, R> {
    /// The total state `(q, q')` at `t` (the reference added at `t` in the deviation form).
    #[inline]
    fn state(&self, t: f64, q: &mut [f64; MAX_COORDINATES], qd: &mut [f64; MAX_COORDINATES]) {
        for i in 0..self.n {
            q[i] = self.q[i].value(t);
            qd[i] = self.q[i].rate(t);
        }
        if self.model.deviation() {
            let mut r = [[0.0; 3]; MAX_COORDINATES];
            self.model.reference(t, &mut r[..self.n]);
            for i in 0..self.n {
                q[i] += r[i][0];
                qd[i] += r[i][1];
            }
        }
    }

    /// `(t, |q_i(t)|)` at the largest |q_i| on `[t0, t1]`, for every coordinate; with
    /// `below = Some(m)`, a coordinate whose interpolant is bounded by `m_i` (and by
    /// [`FALL_ANGLE`]) is not searched and gets `(t0, 0)` instead (its maximum could neither
    /// raise `m_i` nor signal a fall). Returns whether one was skipped so.
    #[inline]
    fn maxima(
        &self,
        t0: f64,
        t1: f64,
        out: &mut [(f64, f64); MAX_COORDINATES],
        below: Option<&[f64; MAX_COORDINATES]>,
    ) -> bool {
        let n = self.n;
        if !self.model.deviation() {
            let mut skipped = false;
            for i in 0..n {
                let q = &self.q[i];
                if let Some(m) = below {
                    let b = q.bound();
                    if b <= m[i] && b < FALL_ANGLE {
                        out[i] = (t0, 0.0);
                        skipped = true;
                        continue;
                    }
                }
                out[i] = q.max_abs();
            }
            return skipped;
        }
        self.maxima_of_totals(t0, t1, out);
        false
    }

    /// [`maxima`](Self::maxima) in the deviation form, out of line: its scratch (17 samples
    /// of every coordinate) would otherwise be cleared on every step of the direct form too.
    #[inline(never)]
    fn maxima_of_totals(&self, t0: f64, t1: f64, out: &mut [(f64, f64); MAX_COORDINATES]) {
        let n = self.n;
        // the total is not a quintic: sample it, then refine the best sample of each
        // coordinate by golden-section search on its neighbouring intervals (one at an end of
        // the step: the maximum may lie just inside)
        const K: usize = 16;
        let mut v = [[0.0; MAX_COORDINATES]; K + 1];
        let mut r = [[0.0; 3]; MAX_COORDINATES];
        let h = t1 - t0;
        let at = |j: usize| {
            if j == K {
                t1
            } else {
                t0 + h * j as f64 / K as f64
            }
        };
        for (j, row) in v.iter_mut().enumerate() {
            let t = at(j);
            self.model.reference(t, &mut r[..n]);
            for i in 0..n {
                row[i] = (r[i][0] + self.q[i].value(t)).abs();
            }
        }
        for i in 0..n {
            let mut best = 0;
            for j in 1..=K {
                if v[j][i] > v[best][i] {
                    best = j;
                }
            }
            out[i] = (at(best), v[best][i]);
            if h <= 0.0 {
                continue;
            }
            let f = |t: f64| {
                let mut r = [[0.0; 3]; MAX_COORDINATES];
                self.model.reference(t, &mut r[..n]);
                (r[i][0] + self.q[i].value(t)).abs()
            };
            const G: f64 = 0.618_033_988_749_894_9;
            let (mut a, mut b) = (at(best.saturating_sub(1)), at((best + 1).min(K)));
            let (mut c, mut d) = (b - G * (b - a), a + G * (b - a));
            let (mut fc, mut fd) = (f(c), f(d));
            for _ in 0..40 {
                if fc >= fd {
                    b = d;
                    d = c;
                    fd = fc;
                    c = b - G * (b - a);
                    fc = f(c);
                } else {
                    a = c;
                    c = d;
                    fc = fd;
                    d = a + G * (b - a);
                    fd = f(d);
                }
                if b - a <= 1e-13 * t1.abs().max(h) {
                    break;
                }
            }
            for (t, fv) in [(c, fc), (d, fd)] {
                if fv > out[i].1 {
                    out[i] = (t, fv);
                }
            }
        }
    }

    /// Whether the total state has fallen at `t`.
    fn fallen_at(&self, t: f64) -> bool {
        let (mut q, mut qd) = ([0.0; MAX_COORDINATES], [0.0; MAX_COORDINATES]);
        self.state(t, &mut q, &mut qd);
        self.model.fallen(&q[..self.n])
    }

    /// The first instant in `[t0, t_hit]` at which the state has fallen, given that it has at
    /// `t_hit`: the first of 24 samples that has, refined by bisection.
    fn first_fall(&self, t0: f64, t_hit: f64) -> f64 {
        const N: usize = 24;
        let mut prev = t0;
        let mut hit = t_hit;
        for i in 1..=N {
            let t = t0 + (t_hit - t0) * i as f64 / N as f64;
            if self.fallen_at(t) {
                hit = t;
                break;
            }
            prev = t;
        }
        let (mut a, mut b) = (prev, hit);
        for _ in 0..60 {
            let m = 0.5 * (a + b);
            if self.fallen_at(m) {
                b = m;
            } else {
                a = m;
            }
        }
        b
    }
}

/// The running figures of one integration.
pub(crate) struct Tracker {
    n: usize,
    /// Whether a fall ends the run (the model can fall and the fall rule applies).
    pub(crate) detect_fall: bool,
    /// Last accepted time, integrated state `[v, v']` and its derivative `[v', v'']`.
    pub(crate) last_t: f64,
    pub(crate) last_y: [f64; MAX_STATE],
    last_f: [f64; MAX_STATE],
    max_abs: [f64; MAX_COORDINATES],
    pub(crate) fell_at: Option<f64>,
    fall_q: [f64; MAX_COORDINATES],
    fall_qd: [f64; MAX_COORDINATES],
    /// Total state at `last_t`.
    end_q: [f64; MAX_COORDINATES],
    end_qd: [f64; MAX_COORDINATES],
    pub(crate) non_finite: bool,
    grid: Option<Vec<f64>>,
    next_sample: usize,
    pub(crate) samples: Option<Samples>,
    /// Every accepted step, when the force on the cart is measured ([`StepLog`]).
    pub(crate) log: Option<StepLog>,
}

impl Tracker {
    pub(crate) fn new<R: Model>(model: &R, q0: &[f64], qd0: &[f64], grid: Option<&[f64]>) -> Self {
        let n = model.n();
        let mut r = [[0.0; 3]; MAX_COORDINATES];
        if model.deviation() {
            model.reference(0.0, &mut r[..n]);
        }
        let mut y = [0.0; MAX_STATE];
        for i in 0..n {
            y[i] = q0[i] - r[i][0];
            y[n + i] = qd0[i] - r[i][1];
        }
        let mut f = [0.0; MAX_STATE];
        f[..n].copy_from_slice(&y[n..2 * n]);
        let (v, rest) = y.split_at(n);
        model.accel(0.0, v, &rest[..n], &mut f[n..2 * n]);
        let mut end_q = [0.0; MAX_COORDINATES];
        let mut end_qd = [0.0; MAX_COORDINATES];
        end_q[..n].copy_from_slice(q0);
        end_qd[..n].copy_from_slice(qd0);
        let mut max_abs = [0.0; MAX_COORDINATES];
        for i in 0..n {
            max_abs[i] = q0[i].abs();
        }
        let mut tracker = Self {
            n,
            detect_fall: R::FALLS,
            last_t: 0.0,
            last_y: y,
            last_f: f,
            max_abs,
            fell_at: None,
            fall_q: [0.0; MAX_COORDINATES],
            fall_qd: [0.0; MAX_COORDINATES],
            end_q,
            end_qd,
            non_finite: false,
            grid: grid.map(<[f64]>::to_vec),
            next_sample: 0,
            samples: grid.map(|g| Samples {
                t: Vec::with_capacity(g.len()),
                q: vec![Vec::with_capacity(g.len()); n],
                qd: vec![Vec::with_capacity(g.len()); n],
            }),
            log: None,
        };
        if let (Some(g), Some(s)) = (&tracker.grid, &mut tracker.samples) {
            if g.first() == Some(&0.0) {
                s.t.push(0.0);
                for i in 0..n {
                    s.q[i].push(q0[i]);
                    s.qd[i].push(qd0[i]);
                }
                tracker.next_sample = 1;
            }
        }
        tracker
    }

    /// The total state at the end: at the fall, or at the last accepted step.
    pub(crate) fn final_state(&self) -> ([f64; MAX_COORDINATES], [f64; MAX_COORDINATES]) {
        match self.fell_at {
            Some(_) => (self.fall_q, self.fall_qd),
            None => (self.end_q, self.end_qd),
        }
    }

    pub(crate) fn links(&self, q: &[f64], qd: &[f64]) -> Vec<LinkOutcome> {
        (0..self.n)
            .map(|i| LinkOutcome {
                theta_final: q[i],
                theta_dot_final: qd[i],
                max_abs_theta: self.max_abs[i],
            })
            .collect()
    }

    /// Called after every accepted step with `(t, [v, v'], [v', v''])`: interpolate, track,
    /// sample; `true` stops the run.
    #[inline]
    pub(crate) fn step<const D: usize, R: Model>(
        &mut self,
        model: &R,
        t: f64,
        y: &[f64],
        f: &[f64],
    ) -> bool {
        let n = D / 2;
        let (y, f) = (&y[..D], &f[..D]);
        if !(t.is_finite()
            && y[..2 * n].iter().all(|v| v.is_finite())
            && f[n..2 * n].iter().all(|v| v.is_finite()))
        {
            self.non_finite = true;
            return true;
        }
        let t0 = self.last_t;
        let h = t - t0;
        let mut stop = false;
        if h > 0.0 {
            // `D` = 2n interpolants, of which the first n are used: an array of the state's
            // own size, not [`MAX_COORDINATES`] of them (filled and copied at every step)
            let mut q = [Quintic::ZERO; D];
            for (i, qi) in q.iter_mut().enumerate().take(n) {
                *qi = Quintic::new(
                    t0,
                    h,
                    [self.last_y[i], self.last_y[n + i], self.last_f[n + i]],
                    [y[i], y[n + i], f[n + i]],
                );
            }
            if let Some(log) = &mut self.log {
                let (mut start, mut end) =
                    ([[0.0; 3]; MAX_COORDINATES], [[0.0; 3]; MAX_COORDINATES]);
                for i in 0..n {
                    start[i] = [self.last_y[i], self.last_y[n + i], self.last_f[n + i]];
                    end[i] = [y[i], y[n + i], f[n + i]];
                }
                log.push(t0, h, &start[..n], &end[..n]);
            }
            let view = StepView {
                model,
                n,
                q: &q[..n],
            };
            let mut maxima = [(0.0, 0.0); MAX_COORDINATES];
            let skipped = view.maxima(t0, t, &mut maxima, Some(&self.max_abs));
            // a fall: at some coordinate's largest excursion on the step, or at its end
            let mut t_hit = None;
            if self.detect_fall && model.may_fall(&maxima[..n]) {
                if skipped {
                    // the candidates are every coordinate's own maximum
                    view.maxima(t0, t, &mut maxima, None);
                }
                let mut candidates = [0.0; MAX_COORDINATES + 1];
                for i in 0..n {
                    candidates[i] = maxima[i].0;
                }
                candidates[n] = t;
                for &tc in &candidates[..=n] {
                    let earlier = match t_hit {
                        Some(th) => tc < th,
                        None => true,
                    };
                    if earlier && view.fallen_at(tc) {
                        t_hit = Some(tc);
                    }
                }
            }
            let t_stop = t_hit.map(|th| view.first_fall(t0, th));
            if let (Some(grid), Some(samples)) = (&self.grid, &mut self.samples) {
                let (mut sq, mut sqd) = ([0.0; MAX_COORDINATES], [0.0; MAX_COORDINATES]);
                while self.next_sample < grid.len() && grid[self.next_sample] <= t {
                    let ts = grid[self.next_sample];
                    if t_stop.is_some_and(|tc| ts > tc) {
                        break;
                    }
                    view.state(ts, &mut sq, &mut sqd);
                    samples.t.push(ts);
                    for i in 0..n {
                        samples.q[i].push(sq[i]);
                        samples.qd[i].push(sqd[i]);
                    }
                    self.next_sample += 1;
                }
            }
            if let Some(tc) = t_stop {
                let (mut fq, mut fqd) = ([0.0; MAX_COORDINATES], [0.0; MAX_COORDINATES]);
                view.state(tc, &mut fq, &mut fqd);
                for i in 0..n {
                    let before = if maxima[i].0 <= tc { maxima[i].1 } else { 0.0 };
                    self.max_abs[i] = self.max_abs[i].max(before).max(fq[i].abs());
                }
                self.fell_at = Some(tc);
                self.fall_q = fq;
                self.fall_qd = fqd;
                stop = true;
            } else {
                for (m, x) in self.max_abs.iter_mut().zip(&maxima).take(n) {
                    *m = m.max(x.1);
                }
            }
        }
        self.last_t = t;
        self.last_y[..D].copy_from_slice(y);
        self.last_f[..D].copy_from_slice(f);
        self.end_q[..n].copy_from_slice(&y[..n]);
        self.end_qd[..n].copy_from_slice(&y[n..]);
        if model.deviation() {
            let mut r = [[0.0; 3]; MAX_COORDINATES];
            model.reference(t, &mut r[..n]);
            for (i, ri) in r.iter().enumerate().take(n) {
                self.end_q[i] += ri[0];
                self.end_qd[i] += ri[1];
            }
        }
        stop
    }
}
