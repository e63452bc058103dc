//! What a closed-loop run records of each accepted step (`docs/theory.md` §6, (T9.1)): max
//! |θ_i| and the cart's range and peak speed read on the step's dense output (the quintic
//! Hermite interpolant of the links, the cart's own closed form where it is known), the fall
//! located by bisection on it, and the state at the fall interpolated; the samples of the run
//! when they are asked for.

use sta_core::Plant;

use crate::model::MAX_STATE;
use crate::ode::Step;
use crate::sim::RunSample;

/// The least and largest value of `value` on `[a, b]`, whose derivative is `rate`: the ends
/// and every interior root of the rate found on eight samples, refined by bisection.
fn extremes(value: impl Fn(f64) -> f64, rate: impl Fn(f64) -> f64, a: f64, b: f64) -> (f64, f64) {
    const N: usize = 8;
    let (va, vb) = (value(a), value(b));
    let (mut lo, mut hi) = (va.min(vb), va.max(vb));
    let (mut ta, mut ra) = (a, rate(a));
    for k in 1..=N {
        let tb = if k == N {
            b
        } else {
            a + (b - a) * k as f64 / N as f64
        };
        let rb = rate(tb);
        if ra * rb < 0.0 {
            let (mut l, mut r) = (ta, tb);
            for _ in 0..60 {
                let m = 0.5 * (l + r);
                if rate(m) * ra > 0.0 {
                    l = m;
                } else {
                    r = m;
                }
            }
            let v = value(0.5 * (l + r));
            lo = lo.min(v);
            hi = hi.max(v);
        }
        (ta, ra) = (tb, rb);
    }
    (lo, hi)
}

/// The cubic Hermite interpolant of `v` on `[t0, t1]` from `v` and `v'` at both ends (the
/// cart's speed, whose derivative is the applied input): its value and rate at `t`.
fn cubic(t0: f64, t1: f64, v: [f64; 2], a: [f64; 2], t: f64) -> (f64, f64) {
    let h = t1 - t0;
    if h <= 0.0 {
        return (v[1], a[1]);
    }
    let s = (t - t0) / h;
    let (f0, f1, d) = (a[0] * h, a[1] * h, v[1] - v[0]);
    let (c2, c3) = (3.0 * d - 2.0 * f0 - f1, f0 + f1 - 2.0 * d);
    (
        v[0] + s * (f0 + s * (c2 + s * c3)),
        (f0 + s * (2.0 * c2 + 3.0 * s * c3)) / h,
    )
}

/// Everything the observer of the integration keeps.
pub(crate) struct Monitor<'p, P: Plant + ?Sized> {
    pub(crate) plant: &'p P,
    pub(crate) n: usize,
    pub(crate) fell_at: Option<f64>,
    /// The true state at the fall, interpolated.
    pub(crate) fall_state: Option<Vec<f64>>,
    pub(crate) cart_min: f64,
    pub(crate) cart_max: f64,
    pub(crate) peak_speed: f64,
    pub(crate) peak_applied: f64,
    pub(crate) max_abs_theta: f64,
    pub(crate) record: bool,
    pub(crate) samples: Vec<RunSample>,
}

impl<P: Plant + ?Sized> Monitor<'_, P> {
    /// The first instant of the step at which the interpolated plant has fallen, given that
    /// it has at the step's end: the first of 24 samples that has, refined by bisection.
    fn first_fall(&self, step: &Step<'_>, links: &[sta_sim::Quintic]) -> f64 {
        let n = self.n;
        let fallen = |t: f64| {
            let mut q = [0.0; MAX_STATE];
            for (qi, p) in q[..n].iter_mut().zip(links) {
                *qi = p.value(t);
            }
            self.plant.fallen(&q[..n])
        };
        const N: usize = 24;
        let (mut a, mut b) = (step.t0, step.t);
        for k in 1..=N {
            let t = step.t0 + (step.t - step.t0) * k as f64 / N as f64;
            if fallen(t) {
                b = t;
                break;
            }
            a = t;
        }
        for _ in 0..60 {
            let m = 0.5 * (a + b);
            if fallen(m) {
                b = m;
            } else {
                a = m;
            }
        }
        b
    }

    /// Records an accepted step with the input `u` applied at its end, the cart's own
    /// `(x0, x0', x0'')` at both ends when it is known in closed form; `true` when the plant
    /// has fallen.
    pub(crate) fn observe(&mut self, step: &Step<'_>, u: f64, cart: Option<[[f64; 3]; 2]>) -> bool {
        let n = self.n;
        let mut links = [sta_sim::Quintic::ZERO; MAX_STATE];
        for (i, q) in links[..n].iter_mut().enumerate() {
            *q = step.quintic(2 + i, 2 + n + i);
        }
        let links = &links[..n];
        // a fall ends the figures at its own instant, not at the step past it
        let mut t_stop = step.t;
        if self.plant.fallen(&step.y[2..2 + n]) {
            t_stop = self.first_fall(step, links);
            self.fell_at = Some(t_stop);
        }
        let full = t_stop == step.t;
        for q in links {
            if full && q.bound() <= self.max_abs_theta {
                continue;
            }
            let (at, m) = q.max_abs();
            let m = if at <= t_stop {
                m
            } else {
                let (lo, hi) = extremes(|t| q.value(t), |t| q.rate(t), step.t0, t_stop);
                lo.abs().max(hi.abs())
            };
            self.max_abs_theta = self.max_abs_theta.max(m);
        }
        let [x0, x1] = cart.unwrap_or([
            [step.y0[0], step.y0[1], step.f0[1]],
            [step.y[0], step.y[1], step.f[1]],
        ]);
        let position = sta_sim::Quintic::new(step.t0, step.t - step.t0, x0, x1);
        let (lo, hi) = extremes(|t| position.value(t), |t| position.rate(t), step.t0, t_stop);
        self.cart_min = self.cart_min.min(lo);
        self.cart_max = self.cart_max.max(hi);
        let speed = |t: f64| cubic(step.t0, step.t, [x0[1], x1[1]], [x0[2], x1[2]], t);
        let (lo, hi) = extremes(|t| speed(t).0, |t| speed(t).1, step.t0, t_stop);
        self.peak_speed = self.peak_speed.max(lo.abs()).max(hi.abs());
        self.peak_applied = self.peak_applied.max(x0[2].abs()).max(u.abs());
        if !(self.record || self.fell_at.is_some()) {
            return false;
        }
        let state = if full {
            let mut y = step.y.to_vec();
            (y[0], y[1]) = (x1[0], x1[1]);
            y
        } else {
            let mut y = vec![0.0; 2 + 2 * n];
            (y[0], y[1]) = (position.value(t_stop), speed(t_stop).0);
            for (i, q) in links.iter().enumerate() {
                y[2 + i] = q.value(t_stop);
                y[2 + n + i] = q.rate(t_stop);
            }
            y
        };
        if self.record {
            self.samples.push(RunSample {
                t: t_stop,
                x: state.clone(),
                u,
            });
        }
        if self.fell_at.is_some() {
            self.fall_state = Some(state);
            return true;
        }
        false
    }
}
