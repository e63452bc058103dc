//! The closed-loop simulator (`docs/theory.md` (T9.1)): the cart's own state `(x0, x0')` and the
//! exact plant ([`Plant::acceleration`]) integrated together by DOP853 under a [`Controller`],
//! with the realistic errors of a [`Trial`] — a sampled controller (zero-order hold, optional
//! delay), input saturation, Gaussian sensor noise on the angles (seeded), initial-state
//! errors per link, a push on the last link, and a settle phase after `tf`. The true plant is
//! any [`Plant`], so parameter errors are a different plant from the design's.

use std::collections::VecDeque;

use rand_core::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use serde::{Deserialize, Serialize};
use sta_core::Plant;

use crate::controller::{check_state, Controller};
use crate::error::{non_negative, positive, TrackError};
use crate::model::MAX_STATE;
use crate::ode::{integrate, Tolerances};

/// An angular-velocity kick on the last link (link N) at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Push {
    /// When, s.
    pub at: f64,
    /// The change of link N's rate, rad/s.
    pub rate: f64,
}

/// The conditions of one closed-loop run: the controller's implementation and the errors it
/// meets. Every setting has a documented default and a builder method.
///
/// ```
/// use sta_track::Trial;
/// let t = Trial::default().rate_hz(200.0).delay_ms(5.0).a_max(3.0).noise_deg(0.05).seed(7)
///     .theta0_deg(vec![1.5, 0.0]).push(3.0, 0.05).settle(2.0);
/// assert_eq!(t.settle_value(), 2.0);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Trial {
    settle: f64,
    rate_hz: Option<f64>,
    delay: f64,
    a_max: Option<f64>,
    noise_std: f64,
    seed: u64,
    theta0: Vec<f64>,
    push: Option<Push>,
    rtol: f64,
    record: bool,
}

impl Default for Trial {
    /// Settle 2 s; a continuous controller (no sampling, no delay); no saturation; no noise
    /// (seed 0); no initial error; no push; integrator tolerance 1e-10; no trajectory recorded.
    fn default() -> Self {
        Self {
            settle: 2.0,
            rate_hz: None,
            delay: 0.0,
            a_max: None,
            noise_std: 0.0,
            seed: 0,
            theta0: Vec::new(),
            push: None,
            rtol: 1e-10,
            record: false,
        }
    }
}

impl Trial {
    /// Time simulated after `tf`, s (default 2; `--settle`).
    pub fn settle(mut self, seconds: f64) -> Self {
        self.settle = seconds;
        self
    }

    /// Samples the controller at `hz` with a zero-order hold (default: continuous; `--rate`).
    pub fn rate_hz(mut self, hz: f64) -> Self {
        self.rate_hz = Some(hz);
        self
    }

    /// A continuous controller (the law evaluated wherever the integrator asks).
    pub fn continuous(mut self) -> Self {
        self.rate_hz = None;
        self
    }

    /// Delay between a measurement and the input it produces, s (default 0; needs a rate).
    pub fn delay(mut self, seconds: f64) -> Self {
        self.delay = seconds;
        self
    }

    /// [`delay`](Trial::delay) in milliseconds (`--delay-ms`).
    pub fn delay_ms(self, ms: f64) -> Self {
        self.delay(ms * 1e-3)
    }

    /// Limits the commanded acceleration to `|u| ≤ a_max` (m/s²; default none; `--a-max`).
    pub fn a_max(mut self, a_max: f64) -> Self {
        self.a_max = Some(a_max);
        self
    }

    /// Standard deviation of the Gaussian noise added to every measured angle, rad (default 0;
    /// drawn once per sample: needs a rate). The rates are measured without noise.
    pub fn noise_std(mut self, rad: f64) -> Self {
        self.noise_std = rad;
        self
    }

    /// [`noise_std`](Trial::noise_std) in degrees (`--noise-deg`).
    pub fn noise_deg(self, deg: f64) -> Self {
        self.noise_std(deg.to_radians())
    }

    /// Seed of the noise (default 0; `--seed`): the same seed gives the same run, bit for bit.
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// Initial angles, rad, link 1 first (missing links start at 0; default all 0).
    pub fn theta0(mut self, rad: Vec<f64>) -> Self {
        self.theta0 = rad;
        self
    }

    /// [`theta0`](Trial::theta0) in degrees (`--theta0-deg`).
    pub fn theta0_deg(self, deg: Vec<f64>) -> Self {
        self.theta0(deg.into_iter().map(f64::to_radians).collect())
    }

    /// A kick of `rate` rad/s on the last link's rate at `at` s (`--push-at`, `--push-rad-s`).
    pub fn push(mut self, at: f64, rate: f64) -> Self {
        self.push = Some(Push { at, rate });
        self
    }

    /// Relative tolerance of the integration (default 1e-10; absolute 1e-12).
    pub fn rtol(mut self, rtol: f64) -> Self {
        self.rtol = rtol;
        self
    }

    /// Keeps the trajectory (the start and every accepted step, at most `(tf + settle)/400`
    /// apart) in [`Run::samples`] (default off).
    pub fn record(mut self, on: bool) -> Self {
        self.record = on;
        self
    }

    /// The settle time, s.
    pub fn settle_value(&self) -> f64 {
        self.settle
    }

    /// The sampling rate, Hz (`None`: continuous).
    pub fn rate_value(&self) -> Option<f64> {
        self.rate_hz
    }

    /// The noise standard deviation, rad.
    pub fn noise_value(&self) -> f64 {
        self.noise_std
    }

    /// The seed.
    pub fn seed_value(&self) -> u64 {
        self.seed
    }

    /// The initial angles, rad.
    pub fn theta0_value(&self) -> &[f64] {
        &self.theta0
    }

    fn check(&self, n: usize) -> Result<(), TrackError> {
        non_negative("settle", self.settle)?;
        if let Some(hz) = self.rate_hz {
            positive("rate", hz)?;
        }
        non_negative("delay", self.delay)?;
        if let Some(a) = self.a_max {
            positive("a_max", a)?;
        }
        non_negative("noise", self.noise_std)?;
        positive("rtol", self.rtol)?;
        if self.rate_hz.is_none() && self.delay > 0.0 {
            return Err(TrackError::InvalidInput {
                name: "delay",
                value: self.delay,
                reason: "a delay needs a sampled controller (a rate)",
            });
        }
        if self.rate_hz.is_none() && self.noise_std > 0.0 {
            return Err(TrackError::InvalidInput {
                name: "noise",
                value: self.noise_std,
                reason: "sensor noise is drawn once per sample: it needs a rate",
            });
        }
        if self.theta0.len() > n {
            return Err(TrackError::Dimension(format!(
                "{} initial angles for {n} links",
                self.theta0.len()
            )));
        }
        for &t in &self.theta0 {
            if !t.is_finite() {
                return Err(TrackError::InvalidInput {
                    name: "theta0",
                    value: t,
                    reason: "must be finite",
                });
            }
        }
        if let Some(p) = self.push {
            non_negative("push_at", p.at)?;
            if !p.rate.is_finite() {
                return Err(TrackError::InvalidInput {
                    name: "push_rad_s",
                    value: p.rate,
                    reason: "must be finite",
                });
            }
        }
        Ok(())
    }
}

/// One recorded instant of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSample {
    /// Time, s.
    pub t: f64,
    /// The true state `(x0, x0', q, q')`.
    pub x: Vec<f64>,
    /// The input applied, m/s² (after saturation).
    pub u: f64,
}

/// The outcome of one closed-loop run: what the figures of [`crate::TrackReport`] are read from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Run {
    /// The move's duration `tf`, s.
    pub tf: f64,
    /// The true state at `tf` (`None` when it fell before).
    pub state_tf: Option<Vec<f64>>,
    /// The true state where the run ended (`tf + settle`, or the fall).
    pub state_end: Vec<f64>,
    /// Time where the run ended, s.
    pub t_end: f64,
    /// Whether the plant fell ([`Plant::fallen`]).
    pub fell: bool,
    /// When (the first accepted step past the fall), s.
    pub fell_at: Option<f64>,
    /// max |u| commanded by the controller (before saturation), m/s².
    pub peak_command: f64,
    /// min x0, m.
    pub cart_min: f64,
    /// max x0, m.
    pub cart_max: f64,
    /// max over time and links of |q_i|, rad.
    pub max_abs_theta: f64,
    /// Time with the command beyond `a_max`, s.
    pub saturated_time: f64,
    /// Right-hand-side evaluations.
    pub evaluations: u64,
    /// The trajectory, when [`Trial::record`] is on.
    pub samples: Vec<RunSample>,
}

impl Run {
    /// Fraction of the run's time with the command beyond `a_max`.
    pub fn saturated_fraction(&self) -> f64 {
        if self.t_end > 0.0 {
            (self.saturated_time / self.t_end).clamp(0.0, 1.0)
        } else {
            0.0
        }
    }
}

/// A standard normal deviate from two uniforms (Box–Muller), reproducible for a given stream.
pub(crate) fn gaussian(rng: &mut Pcg64) -> f64 {
    let uniform = |rng: &mut Pcg64| ((rng.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64;
    let (u1, u2) = (uniform(rng), uniform(rng));
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// Everything the observer of the integration keeps.
struct Monitor<'p, P: Plant + ?Sized> {
    plant: &'p P,
    n: usize,
    fell_at: Option<f64>,
    cart_min: f64,
    cart_max: f64,
    max_abs_theta: f64,
    record: bool,
    samples: Vec<RunSample>,
}

impl<P: Plant + ?Sized> Monitor<'_, P> {
    /// Records an accepted state; `true` when the plant has fallen.
    fn observe(&mut self, t: f64, y: &[f64], u: f64) -> bool {
        let n = self.n;
        self.cart_min = self.cart_min.min(y[0]);
        self.cart_max = self.cart_max.max(y[0]);
        for q in &y[2..2 + n] {
            self.max_abs_theta = self.max_abs_theta.max(q.abs());
        }
        if self.record {
            self.samples.push(RunSample {
                t,
                x: y.to_vec(),
                u,
            });
        }
        if self.plant.fallen(&y[2..2 + n]) {
            self.fell_at = Some(t);
            return true;
        }
        false
    }
}

/// `(x0', u, q', q'')` of the cart plus exact plant (T9.1).
#[inline]
fn dynamics<P: Plant + ?Sized>(plant: &P, n: usize, y: &[f64], u: f64, dy: &mut [f64]) {
    dy[0] = y[1];
    dy[1] = u;
    dy[2..2 + n].copy_from_slice(&y[2 + n..2 + 2 * n]);
    let (q, qd) = y[2..2 + 2 * n].split_at(n);
    plant.acceleration(q, qd, u, &mut dy[2 + n..2 + 2 * n]);
}

/// Simulates `true_plant` on the cart under `controller` for a move of duration `tf` (s) that
/// should end with the cart at `target` (m), under the errors of `trial`; the cart starts at rest
/// at 0, the plant at rest at `trial`'s initial angles. Runs to `tf + settle` or the fall.
pub fn simulate<P, C>(
    true_plant: &P,
    controller: &C,
    tf: f64,
    target: f64,
    trial: &Trial,
) -> Result<Run, TrackError>
where
    P: Plant + ?Sized,
    C: Controller + ?Sized,
{
    let m = check_state(true_plant)?;
    let n = true_plant.coordinates();
    positive("tf", tf)?;
    if !target.is_finite() {
        return Err(TrackError::InvalidInput {
            name: "target",
            value: target,
            reason: "must be finite",
        });
    }
    trial.check(n)?;
    let t_end = tf + trial.settle;
    let mut y = vec![0.0; m];
    for (i, &t) in trial.theta0.iter().enumerate() {
        y[2 + i] = t;
    }
    let tol = Tolerances {
        rtol: trial.rtol,
        atol: trial.rtol * 1e-2,
        h_max: if trial.record { t_end / 400.0 } else { t_end },
        max_steps: 200_000,
    };
    let mut monitor = Monitor {
        plant: true_plant,
        n,
        fell_at: None,
        cart_min: 0.0,
        cart_max: 0.0,
        max_abs_theta: y[2..2 + n].iter().fold(0.0f64, |a, q| a.max(q.abs())),
        record: trial.record,
        samples: Vec::new(),
    };
    let saturate = |u: f64| match trial.a_max {
        Some(a) => u.clamp(-a, a),
        None => u,
    };
    let fail = |e: crate::ode::Failure| TrackError::Integration {
        what: "closed loop",
        reason: e.to_string(),
    };
    let mut state_tf = None;
    let mut peak = 0.0f64;
    let mut saturated_time = 0.0;
    let mut evaluations = 0u64;
    let mut t = 0.0;
    // the instants where something happens besides the controller's samples
    let mut marks: Vec<f64> = vec![tf, t_end];
    if let Some(p) = trial.push.filter(|p| p.at < t_end) {
        marks.push(p.at);
    }
    marks.sort_by(f64::total_cmp);
    let mut pushed = false;
    let at_mark = |t: f64, mark: f64| (t - mark).abs() <= 1e-12 * mark.abs().max(1.0);

    let sampled = controller.feedback() && trial.rate_hz.is_some();
    if monitor.plant.fallen(&y[2..2 + n]) {
        monitor.fell_at = Some(0.0);
    }
    if !sampled {
        // continuous law: evaluated in the right-hand side
        if let Some(p) = trial.push.filter(|p| p.at == 0.0) {
            y[2 + 2 * n - 1] += p.rate;
            pushed = true;
        }
        let mut u_last = saturate(controller.control(0.0, &y));
        if monitor.record {
            monitor.samples.push(RunSample {
                t: 0.0,
                x: y.clone(),
                u: u_last,
            });
        }
        let mut rhs = |tt: f64, yy: &[f64], dy: &mut [f64]| {
            let u = controller.control(tt, yy);
            peak = peak.max(if u.is_finite() { u.abs() } else { 0.0 });
            dynamics(true_plant, n, yy, saturate(u), dy);
        };
        for &mark in &marks {
            if monitor.fell_at.is_some() || mark <= t {
                continue;
            }
            let mut t_prev = t;
            let evals = integrate(&mut rhs, t, mark, &mut y, &tol, &mut |tt, yy, dy| {
                let u = dy[1];
                if let Some(a) = trial.a_max {
                    if u.abs() >= a * (1.0 - 1e-12) {
                        saturated_time += tt - t_prev;
                    }
                }
                u_last = u;
                t_prev = tt;
                monitor.observe(tt, yy, u)
            })
            .map_err(fail)?;
            evaluations += evals as u64;
            if monitor.fell_at.is_some() {
                break;
            }
            t = mark;
            if at_mark(t, tf) {
                state_tf = Some(y.clone());
            }
            if let Some(p) = trial.push {
                if !pushed && at_mark(t, p.at) {
                    y[2 + 2 * n - 1] += p.rate;
                    pushed = true;
                }
            }
        }
        let _ = u_last;
    } else {
        let rate = trial.rate_hz.unwrap_or(1.0);
        let mut rng = Pcg64::seed_from_u64(trial.seed);
        let mut pending: VecDeque<(f64, f64)> = VecDeque::new();
        let mut held = 0.0; // nothing applied before the first command arrives
        let mut held_cmd = 0.0;
        let mut k: u64 = 0;
        let mut measured = [0.0; MAX_STATE];
        let mut mark_index = 0;
        let sample_time = |k: u64| k as f64 / rate;
        if let Some(p) = trial.push.filter(|p| p.at == 0.0) {
            y[2 + 2 * n - 1] += p.rate;
            pushed = true;
        }
        while t < t_end && monitor.fell_at.is_none() {
            // a sample at t: measure (angles with noise) and command
            if sample_time(k) <= t + 1e-12 {
                measured[..m].copy_from_slice(&y);
                if trial.noise_std > 0.0 {
                    for v in &mut measured[2..2 + n] {
                        *v += trial.noise_std * gaussian(&mut rng);
                    }
                }
                let mut u = controller.control(sample_time(k), &measured[..m]);
                if !u.is_finite() {
                    u = 0.0;
                }
                peak = peak.max(u.abs());
                pending.push_back((sample_time(k) + trial.delay, u));
                k += 1;
            }
            while let Some(&(at, u)) = pending.front() {
                if at <= t + 1e-12 {
                    held_cmd = u;
                    held = saturate(u);
                    pending.pop_front();
                } else {
                    break;
                }
            }
            if monitor.record && monitor.samples.is_empty() {
                // the start, with the command held from it (as the continuous branch records)
                monitor.samples.push(RunSample {
                    t,
                    x: y.clone(),
                    u: held,
                });
            }
            while mark_index < marks.len() && marks[mark_index] <= t + 1e-12 {
                mark_index += 1;
            }
            let mut next = sample_time(k);
            if let Some(&(at, _)) = pending.front() {
                next = next.min(at);
            }
            if mark_index < marks.len() {
                next = next.min(marks[mark_index]);
            }
            let next = next.min(t_end);
            if next > t {
                let u = held;
                let evals = integrate(
                    &mut |_tt, yy: &[f64], dy: &mut [f64]| dynamics(true_plant, n, yy, u, dy),
                    t,
                    next,
                    &mut y,
                    &tol,
                    &mut |tt, yy, _dy| monitor.observe(tt, yy, u),
                )
                .map_err(fail)?;
                evaluations += evals as u64;
                if let Some(a) = trial.a_max {
                    if held_cmd.abs() > a {
                        let reached = monitor.fell_at.unwrap_or(next);
                        saturated_time += reached - t;
                    }
                }
                t = next;
            } else {
                t = next.max(t);
            }
            if monitor.fell_at.is_some() {
                break;
            }
            if at_mark(t, tf) && state_tf.is_none() {
                state_tf = Some(y.clone());
            }
            if let Some(p) = trial.push {
                if !pushed && at_mark(t, p.at) {
                    y[2 + 2 * n - 1] += p.rate;
                    pushed = true;
                }
            }
            if at_mark(t, t_end) {
                break;
            }
        }
    }
    let fell_at = monitor.fell_at;
    let t_reached = fell_at.unwrap_or(t_end);
    if fell_at.is_some_and(|f| f <= tf) {
        state_tf = None;
    }
    Ok(Run {
        tf,
        state_tf,
        state_end: y,
        t_end: t_reached,
        fell: fell_at.is_some(),
        fell_at,
        peak_command: peak,
        cart_min: monitor.cart_min,
        cart_max: monitor.cart_max,
        max_abs_theta: monitor.max_abs_theta,
        saturated_time,
        evaluations,
        samples: monitor.samples,
    })
}
