//! The force on the cart over a run (`docs/theory.md` §10.3, (T10.20)–(T10.23)): for a plant
//! whose cart has a mass ([`Plant::cart_force_model`]), the force that realises the motion on the
//! exact model (inverse dynamics (T10.20): θ'' from the plant's own equation at the interpolated
//! state, x0', x0'' from the motion) and on the linear model (T10.21), and its figures (T10.23):
//! peak |F|, rms, positive work `∫ max(F x0', 0) dt` and `∫ F² dt`.
//!
//! The integrals are Gauss–Legendre quadratures on every accepted step of the integrator, on the
//! step's quintic Hermite interpolant (error O(h⁶)); the positive work is split at the zeros of
//! the power inside a step, so its kink costs no accuracy; the peak is refined by golden-section
//! search about the largest of 17 samples of each piece (a step, cut to at most 1/128 of the
//! duration: a step of the deviation form can span the whole move). Nothing of this runs for a plant without a
//! cart mass: the tracker then records no steps.

use sta_core::quadrature::GaussLegendre;
use sta_core::{CartMotion, Plant, MAX_COORDINATES};

use crate::hermite::Quintic;
use crate::outcome::ForceFigures;

/// Nodes of the Gauss–Legendre rule on each step (exact for degree 15).
const NODES: usize = 8;
/// Uniform samples per step for the peak (and to bracket the zeros of the power).
const SAMPLES: usize = 16;
/// The most of the duration one piece of quadrature spans, as a fraction 1/PIECES.
const PIECES: usize = 128;

/// The accepted steps of one run: per step `t0, h`, then per coordinate the integrated
/// coordinate's value, rate and acceleration at both ends.
#[derive(Debug, Default)]
pub(crate) struct StepLog {
    n: usize,
    data: Vec<f64>,
}

impl StepLog {
    /// An empty log of a state with `n` coordinates.
    pub(crate) fn new(n: usize) -> Self {
        Self {
            n,
            data: Vec::new(),
        }
    }

    /// Records the step on `[t0, t0 + h]` from `[v, v', v'']` per coordinate at both ends.
    pub(crate) fn push(&mut self, t0: f64, h: f64, start: &[[f64; 3]], end: &[[f64; 3]]) {
        self.data.push(t0);
        self.data.push(h);
        for i in 0..self.n {
            self.data.extend_from_slice(&start[i]);
            self.data.extend_from_slice(&end[i]);
        }
    }

    /// The number of coordinates.
    pub(crate) fn coordinates(&self) -> usize {
        self.n
    }

    /// The logged coordinates and rates at `t` on the step that holds it (binary search);
    /// `false` when no step does.
    pub(crate) fn state(&self, t: f64, q: &mut [f64], qd: &mut [f64]) -> bool {
        let n = self.n;
        let stride = 2 + 6 * n;
        let count = self.data.len() / stride;
        if count == 0 {
            return false;
        }
        let start = |k: usize| self.data[k * stride];
        // the last step that starts at or before t
        let (mut lo, mut hi) = (0, count);
        while hi - lo > 1 {
            let mid = (lo + hi) / 2;
            if start(mid) <= t {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let c = &self.data[lo * stride..(lo + 1) * stride];
        if t > c[0] + c[1] * (1.0 + 1e-12) {
            return false;
        }
        for i in 0..n {
            let s = &c[2 + 6 * i..];
            let p = Quintic::new(c[0], c[1], [s[0], s[1], s[2]], [s[3], s[4], s[5]]);
            q[i] = p.value(t);
            qd[i] = p.rate(t);
        }
        true
    }

    /// The steps, each as its interpolants (one per coordinate).
    fn steps(&self) -> impl Iterator<Item = (f64, f64, [Quintic; MAX_COORDINATES])> + '_ {
        let n = self.n;
        self.data.chunks_exact(2 + 6 * n).map(move |c| {
            let (t0, h) = (c[0], c[1]);
            let mut q = [Quintic::ZERO; MAX_COORDINATES];
            for i in 0..n {
                let s = &c[2 + 6 * i..];
                q[i] = Quintic::new(t0, h, [s[0], s[1], s[2]], [s[3], s[4], s[5]]);
            }
            (t0, h, q)
        })
    }
}

/// Which model's force is measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum ForceOf {
    /// The exact inverse dynamics (T10.20); `deviation` when the log holds η = q − q_r.
    Exact { deviation: bool },
    /// The linear force model (T10.21).
    Linear,
}

/// The force (N) and the cart velocity (m/s) at `t` for the total state `(q, q')`.
pub(crate) fn force_at<M, P>(
    plant: &P,
    motion: &M,
    of: ForceOf,
    t: f64,
    q: &[f64],
    qd: &[f64],
) -> (f64, f64)
where
    M: CartMotion + ?Sized,
    P: Plant + ?Sized,
{
    let n = q.len();
    let cart = motion.cart(t);
    let (u, v) = (cart.acceleration, cart.velocity);
    let mut qdd = [0.0; MAX_COORDINATES];
    let f = match of {
        ForceOf::Exact { .. } => {
            plant.acceleration(q, qd, u, &mut qdd[..n]);
            plant.cart_force(q, qd, &qdd[..n], v, u)
        }
        ForceOf::Linear => plant.cart_force_model().map(|m| {
            plant.linear_acceleration(q, qd, u, &mut qdd[..n]);
            let chain: f64 = m.coupling.iter().zip(&qdd[..n]).map(|(h, a)| h * a).sum();
            m.mass * u + m.friction * v + chain
        }),
    };
    (f.unwrap_or(f64::NAN), v)
}

/// The force figures (T10.23) of the run logged in `log` up to `t_end` (s: `tf`, or the fall),
/// `None` when the plant has no cart mass or the force is not finite somewhere.
pub(crate) fn figures<M, P>(
    plant: &P,
    motion: &M,
    of: ForceOf,
    log: &StepLog,
    t_end: f64,
) -> Option<ForceFigures>
where
    M: CartMotion + ?Sized,
    P: Plant + ?Sized,
{
    let n = log.n;
    let deviation = matches!(of, ForceOf::Exact { deviation: true });
    let rule = GaussLegendre::new(NODES);
    let (mut peak, mut energy, mut work) = (0.0_f64, 0.0, 0.0);
    for (t0, h, quintics) in log.steps() {
        let t1 = (t0 + h).min(t_end);
        if t1 <= t0 {
            break;
        }
        // (F, F x0') at t on this step's interpolant, the total formed at t
        let at = |t: f64| {
            let (mut q, mut qd) = ([0.0; MAX_COORDINATES], [0.0; MAX_COORDINATES]);
            for i in 0..n {
                q[i] = quintics[i].value(t);
                qd[i] = quintics[i].rate(t);
            }
            if deviation {
                let mut r = [[0.0; 3]; MAX_COORDINATES];
                motion.reference(t, &mut r[..n]);
                for i in 0..n {
                    q[i] += r[i][0];
                    qd[i] += r[i][1];
                }
            }
            let (f, v) = force_at(plant, motion, of, t, &q[..n], &qd[..n]);
            (f, f * v)
        };
        // a step of the deviation form can span the whole move (η ≈ 0): the force, a function
        // of the reference too, is integrated on pieces of at most 1/PIECES of the duration
        let pieces = ((t1 - t0) / (t_end / PIECES as f64)).ceil().max(1.0) as usize;
        for p in 0..pieces {
            let a = t0 + (t1 - t0) * p as f64 / pieces as f64;
            let b = if p + 1 == pieces {
                t1
            } else {
                t0 + (t1 - t0) * (p + 1) as f64 / pieces as f64
            };
            let piece = measure_piece(&at, rule, a, b);
            peak = peak.max(piece.0);
            energy += piece.1;
            work += piece.2;
        }
    }
    let figures = ForceFigures {
        peak_force_n: peak,
        force_rms_n: (energy / t_end).sqrt(),
        positive_work_j: work,
        force_energy_n2_s: energy,
    };
    let all = [peak, energy, work, figures.force_rms_n];
    all.iter().all(|x| x.is_finite()).then_some(figures)
}

/// `(max |F|, ∫ F² dt, ∫ max(F x0', 0) dt)` on `[t0, t1]`, from `at(t) = (F, F x0')`.
fn measure_piece(
    at: &impl Fn(f64) -> (f64, f64),
    rule: &GaussLegendre,
    t0: f64,
    t1: f64,
) -> (f64, f64, f64) {
    let span = t1 - t0;
    let mut samples = [(0.0, 0.0); SAMPLES + 1];
    for (j, s) in samples.iter_mut().enumerate() {
        *s = at(t0 + span * j as f64 / SAMPLES as f64);
    }
    let best = (0..=SAMPLES)
        .max_by(|&i, &j| samples[i].0.abs().total_cmp(&samples[j].0.abs()))
        .unwrap_or(0);
    let step = span / SAMPLES as f64;
    let (lo, hi) = (
        t0 + step * best.saturating_sub(1) as f64,
        (t0 + step * (best + 1) as f64).min(t1),
    );
    let peak = samples[best]
        .0
        .abs()
        .max(golden_max(|t| at(t).0.abs(), lo, hi));
    let energy = span * rule.integrate(|s| at(t0 + span * s).0.powi(2));
    // the positive part of the power, between its zeros on the piece
    let (mut work, mut a) = (0.0, t0);
    for j in 1..=SAMPLES {
        let (p0, p1) = (samples[j - 1].1, samples[j].1);
        if (p0 > 0.0) != (p1 > 0.0) {
            let tz = zero(
                |t| at(t).1,
                t0 + span * (j - 1) as f64 / SAMPLES as f64,
                t0 + span * j as f64 / SAMPLES as f64,
            );
            work += positive_part(at, rule, a, tz);
            a = tz;
        }
    }
    work += positive_part(at, rule, a, t1);
    (peak, energy, work)
}

/// `∫ max(F x0', 0) dt` on `[a, b]`, on which the power keeps one sign.
fn positive_part(at: &impl Fn(f64) -> (f64, f64), rule: &GaussLegendre, a: f64, b: f64) -> f64 {
    if b <= a {
        return 0.0;
    }
    let p = (b - a) * rule.integrate(|s| at(a + (b - a) * s).1);
    p.max(0.0)
}

/// The largest value of `f` on `[a, b]`, where it is unimodal (golden-section search).
fn golden_max(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    const G: f64 = 0.618_033_988_749_894_9;
    let (mut c, mut d) = (b - G * (b - a), a + G * (b - a));
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..60 {
        if b - a <= 1e-14 * b.abs().max(1.0) {
            break;
        }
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
    }
    fc.max(fd).max(f(a)).max(f(b))
}

/// A zero of `f` on `[a, b]`, where it changes sign (bisection to the last bit).
fn zero(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let fa = f(a) > 0.0;
    for _ in 0..64 {
        let m = 0.5 * (a + b);
        if m <= a || m >= b {
            break;
        }
        if (f(m) > 0.0) == fa {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}
