//! The closed-loop simulator (`docs/theory.md` (T9.1)): the cart's own state `(x0, x0')` and the
//! exact plant ([`Plant::acceleration`]) integrated together by DOP853 under a [`Controller`],
//! with the realistic errors of a [`Trial`] — a sampled controller (zero-order hold, optional
//! delay), input saturation, Gaussian sensor noise on the angles (seeded), initial-state
//! errors per link, a push on the last link, and a settle phase after `tf`. The true plant is
//! any [`Plant`], so parameter errors are a different plant from the design's.
//!
//! The drive ([`Drive`]) is the machine's, not the design's: it clips the commanded
//! acceleration to `±a_max` and refuses to accelerate beyond `±v_max`. The figures are read on
//! the dense output of every accepted step, as `sta_sim`'s simulator reads them (`docs/theory.md`
//! §6): max |θ_i| and the cart's range on the quintic Hermite interpolant of the step, the fall
//! located by bisection on it. When the input ignores the measurement and the drive never
//! clipped it, the cart is the design's own trajectory ([`Controller::prescribed_cart`]), not
//! its integral.

use std::collections::VecDeque;

use rand_core::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use serde::{Deserialize, Serialize};
use sta_core::{Plant, MAX_COORDINATES};

use crate::controller::{check_state, Controller};
use crate::error::{positive, TrackError};
use crate::hoist::Rope;
use crate::model::MAX_STATE;
use crate::monitor::Monitor;
use crate::ode::{integrate_steps, Step, Tolerances};
pub use crate::trial::{Drive, Push, Trial};

/// Most controller samples of one run, `rate × (tf + settle)` (`--rate`, `--settle`): each is
/// one integration of the held interval, so the work of a run is linear in it.
pub const MAX_CONTROL_STEPS: f64 = 1e6;

/// Longest settle phase, in periods `2π/ω` of the true plant's slowest mode (`--settle`).
pub const MAX_SETTLE_PERIODS: f64 = 100.0;

/// One recorded instant of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSample {
    /// Time, s.
    pub t: f64,
    /// The true state `(x0, x0', q, q')`.
    pub x: Vec<f64>,
    /// The input applied, m/s² (after the drive's saturation).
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
    /// When, s: the first instant of the interpolated trajectory at which it has fallen.
    pub fell_at: Option<f64>,
    /// max |u| commanded by the controller (before the drive's saturation), m/s².
    pub peak_command: f64,
    /// max |x0''| the drive applied, m/s².
    pub peak_applied: f64,
    /// max |x0'|, m/s.
    pub peak_speed: f64,
    /// min x0, m.
    pub cart_min: f64,
    /// max x0, m.
    pub cart_max: f64,
    /// max over time and links of |q_i|, rad.
    pub max_abs_theta: f64,
    /// Time with the applied input differing from the command (the drive saturated), s.
    pub saturated_time: f64,
    /// Right-hand-side evaluations.
    pub evaluations: u64,
    /// max |F| applied to the cart, N, when the run was driven by a force
    /// ([`simulate_force_driven`]); `None` when the input was the cart's acceleration.
    #[serde(default)]
    pub peak_force: Option<f64>,
    /// The trajectory, when [`Trial::record`] is on.
    pub samples: Vec<RunSample>,
}

impl Run {
    /// Fraction of the run's time with the drive saturated.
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

/// `(x0', u, q', q'')` at `t` of the cart plus exact plant (T9.1), or of the hoisting crane
/// (T11.1) when the rope is given.
#[inline]
fn dynamics<P: Plant + ?Sized>(
    plant: &P,
    rope: Option<&Rope>,
    n: usize,
    t: f64,
    y: &[f64],
    u: f64,
    dy: &mut [f64],
) {
    dy[0] = y[1];
    dy[1] = u;
    dy[2..2 + n].copy_from_slice(&y[2 + n..2 + 2 * n]);
    match rope {
        Some(r) => dy[3] = r.acceleration(t, y[2], y[3], u),
        None => {
            let (q, qd) = y[2..2 + 2 * n].split_at(n);
            plant.acceleration(q, qd, u, &mut dy[2 + n..2 + 2 * n]);
        }
    }
}

/// The cart driven by a force (`docs/theory.md` §10.3): the controller's acceleration command
/// becomes a force through the exact inverse dynamics (T10.20) of the controller's `model` at
/// the measured state, clipped to `±f_max` (N), and the true plant's cart acceleration is
/// solved from that force (it is affine in the acceleration, as in `sta_sim`'s force-driven
/// model (T10.22)).
#[derive(Clone, Copy)]
struct ForceInput<'a> {
    model: &'a dyn Plant,
    f_max: Option<f64>,
}

/// `(F(0), F(1) − F(0))` of `plant` at `(q, q', v)`: the force for zero acceleration and the
/// effective mass (kg), from two evaluations of the exact inverse dynamics.
fn force_affine<P: Plant + ?Sized>(plant: &P, n: usize, y: &[f64]) -> (f64, f64) {
    let (q, qd, v) = (&y[2..2 + n], &y[2 + n..2 + 2 * n], y[1]);
    let (mut a0, mut a1) = ([0.0; MAX_COORDINATES], [0.0; MAX_COORDINATES]);
    plant.acceleration(q, qd, 0.0, &mut a0[..n]);
    plant.acceleration(q, qd, 1.0, &mut a1[..n]);
    let f0 = plant
        .cart_force(q, qd, &a0[..n], v, 0.0)
        .unwrap_or(f64::NAN);
    let f1 = plant
        .cart_force(q, qd, &a1[..n], v, 1.0)
        .unwrap_or(f64::NAN);
    (f0, f1 - f0)
}

/// The acceleration applied to the true plant for the command `u` at the state `y`, the force
/// (N, with a force input) and whether a limit changed the input.
#[inline]
fn apply_input<P: Plant + ?Sized>(
    true_plant: &P,
    n: usize,
    drive: &Drive,
    force: Option<ForceInput<'_>>,
    u: f64,
    y: &[f64],
) -> (f64, Option<f64>, bool) {
    let a = drive.apply(u, y[1]);
    let Some(fi) = force else {
        return (a, None, a != u);
    };
    let (f0, mass) = force_affine(fi.model, n, y);
    let wanted = f0 + mass * a;
    let f = match fi.f_max {
        Some(fm) => wanted.clamp(-fm, fm),
        None => wanted,
    };
    let (t0, t_mass) = force_affine(true_plant, n, y);
    let applied = (f - t0) / t_mass;
    let applied = if applied.is_finite() { applied } else { 0.0 };
    (applied, Some(f), a != u || f != wanted)
}

/// [`simulate`] with the cart driven by a force (`sta track --input force`, `docs/theory.md`
/// §10.3): the controller's command `u` (m/s²) is turned into the force
/// `F = cart_force(q, q', q''(u), x0', u)` of the controller's `model` at the measured state
/// (T10.20) — on the reference that is the designed force —, clipped to `±f_max` (N), and the
/// cart of `true_plant` moves freely under it: its acceleration is solved from F at every
/// evaluation of the coupled cart-and-chain model (T10.22). With `true_plant` the model and no
/// limit the run is [`simulate`]'s. [`TrackError::NoCartMass`] when either plant's cart has no
/// mass.
pub fn simulate_force_driven<P, C>(
    true_plant: &P,
    model: &dyn Plant,
    f_max: Option<f64>,
    controller: &C,
    tf: f64,
    target: f64,
    trial: &Trial,
) -> Result<Run, TrackError>
where
    P: Plant + ?Sized,
    C: Controller + ?Sized,
{
    if true_plant.cart_force_model().is_none() || model.cart_force_model().is_none() {
        return Err(TrackError::NoCartMass);
    }
    if model.coordinates() != true_plant.coordinates() {
        return Err(TrackError::Dimension(format!(
            "a model of {} links for a plant of {}",
            model.coordinates(),
            true_plant.coordinates()
        )));
    }
    if let Some(f) = f_max {
        positive("drive_f_max", f)?;
    }
    run(
        true_plant.as_plant(),
        None,
        Some(ForceInput { model, f_max }),
        controller.as_controller(),
        tf,
        target,
        trial,
    )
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
    run(
        true_plant.as_plant(),
        None,
        None,
        controller.as_controller(),
        tf,
        target,
        trial,
    )
}

/// [`simulate`] of the hoisting crane: `true_plant` is the load, and `rope` the rope it hangs
/// on (its length at t), commanded as designed (`docs/theory.md` §11.1).
pub(crate) fn simulate_hoisting<P, C>(
    true_plant: &P,
    rope: &Rope,
    controller: &C,
    tf: f64,
    target: f64,
    trial: &Trial,
) -> Result<Run, TrackError>
where
    P: Plant + ?Sized,
    C: Controller + ?Sized,
{
    run(
        true_plant.as_plant(),
        Some(rope),
        None,
        controller.as_controller(),
        tf,
        target,
        trial,
    )
}

/// The one compiled body of the closed-loop runs, on trait objects.
fn run(
    true_plant: &dyn Plant,
    rope: Option<&Rope>,
    force: Option<ForceInput<'_>>,
    controller: &dyn Controller,
    tf: f64,
    target: f64,
    trial: &Trial,
) -> Result<Run, TrackError> {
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
    trial.check(true_plant, tf)?;
    let t_end = tf + trial.settle;
    let mut y = vec![0.0; m];
    y[..2].copy_from_slice(&trial.cart0);
    for (i, &t) in trial.theta0.iter().enumerate() {
        y[2 + i] = t;
    }
    for (i, &w) in trial.omega0.iter().enumerate() {
        y[2 + n + i] = w;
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
        fall_state: None,
        cart_min: trial.cart0[0],
        cart_max: trial.cart0[0],
        peak_speed: trial.cart0[1].abs(),
        peak_applied: 0.0,
        max_abs_theta: y[2..2 + n].iter().fold(0.0f64, |a, q| a.max(q.abs())),
        record: trial.record,
        samples: Vec::new(),
    };
    let drive = trial.drive;
    let peak_force = std::cell::Cell::new(0.0f64);
    let apply = |u: f64, y: &[f64]| {
        let (a, f, limited) = apply_input(true_plant, n, &drive, force, u, y);
        if let Some(f) = f {
            peak_force.set(peak_force.get().max(f.abs()));
        }
        (a, limited)
    };
    let fail = |e: crate::ode::Failure| TrackError::Integration {
        what: "closed loop",
        reason: e.to_string(),
    };
    // the cart in closed form while the drive has applied the command unchanged
    let clipped = std::cell::Cell::new(false);
    let cart_at = |t: f64| controller.prescribed_cart(t);
    let exact_cart = |step: &Step<'_>| -> Option<[[f64; 3]; 2]> {
        if clipped.get() {
            return None;
        }
        Some([cart_at(step.t0)?, cart_at(step.t)?])
    };
    let mut state_tf = None;
    let mut peak = 0.0f64;
    let mut peak_applied = 0.0f64;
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
    // the state at a mark, with the cart in closed form when it is known
    let exact_state = |y: &[f64], t: f64| -> Vec<f64> {
        let mut y = y.to_vec();
        if let (false, Some(c)) = (clipped.get(), cart_at(t)) {
            (y[0], y[1]) = (c[0], c[1]);
        }
        y
    };

    let sampled =
        controller.feedback() && (trial.rate_hz.is_some() || controller.rate_hz().is_some());
    if monitor.plant.fallen(&y[2..2 + n]) {
        monitor.fell_at = Some(0.0);
        monitor.fall_state = Some(y.clone());
    }
    if let Some(p) = trial.push.filter(|p| p.at == 0.0) {
        y[2 + 2 * n - 1] += p.rate;
        pushed = true;
    }
    if !sampled {
        // continuous law: evaluated in the right-hand side
        let u0 = controller.control(0.0, &y);
        if monitor.record {
            monitor.samples.push(RunSample {
                t: 0.0,
                x: y.clone(),
                u: apply(u0, &y).0,
            });
        }
        let mut rhs = |tt: f64, yy: &[f64], dy: &mut [f64]| {
            let u = controller.control(tt, yy);
            let u = if u.is_finite() { u } else { 0.0 };
            peak = peak.max(u.abs());
            let (applied, limited) = apply(u, yy);
            // read where the command is, so that both peaks are over the same instants
            peak_applied = peak_applied.max(applied.abs());
            if limited || force.is_some() {
                // a force moves the true cart off the design's closed form
                clipped.set(true);
            }
            dynamics(true_plant, rope, n, tt, yy, applied, dy);
        };
        for &mark in &marks {
            if monitor.fell_at.is_some() || mark <= t {
                continue;
            }
            let evals = integrate_steps(&mut rhs, t, mark, &mut y, &tol, &mut |step| {
                let applied = step.f[1];
                if drive.limits() || force.is_some_and(|f| f.f_max.is_some()) {
                    let u = controller.control(step.t, step.y);
                    if u.is_finite() && apply(u, step.y).1 {
                        saturated_time += step.t - step.t0;
                    }
                }
                let cart = exact_cart(step);
                monitor.observe(step, applied, cart)
            })
            .map_err(fail)?;
            evaluations += evals as u64;
            if monitor.fell_at.is_some() {
                break;
            }
            t = mark;
            if at_mark(t, tf) {
                state_tf = Some(exact_state(&y, t));
            }
            if let Some(p) = trial.push {
                if !pushed && at_mark(t, p.at) {
                    y[2 + 2 * n - 1] += p.rate;
                    pushed = true;
                }
            }
        }
    } else {
        let rate = trial.rate_hz.or(controller.rate_hz()).unwrap_or(1.0);
        let mut rng = Pcg64::seed_from_u64(trial.seed);
        // (arrival, command, the sample it was computed at)
        let mut pending: VecDeque<(f64, f64, f64)> = VecDeque::new();
        let mut held = 0.0; // nothing commanded before the first command arrives
        let mut held_from = f64::NEG_INFINITY;
        let mut k: u64 = 0;
        let mut measured = [0.0; MAX_STATE];
        let mut mark_index = 0;
        let sample_time = |k: u64| k as f64 / rate;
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
                pending.push_back((sample_time(k) + trial.delay, u, sample_time(k)));
                k += 1;
            }
            while let Some(&(at, u, from)) = pending.front() {
                if at <= t + 1e-12 {
                    (held, held_from) = (u, from);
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
                    u: apply(held, &y).0,
                });
            }
            while mark_index < marks.len() && marks[mark_index] <= t + 1e-12 {
                mark_index += 1;
            }
            let mut next = sample_time(k);
            if let Some(&(at, _, _)) = pending.front() {
                next = next.min(at);
            }
            if mark_index < marks.len() {
                next = next.min(marks[mark_index]);
            }
            let next = next.min(t_end);
            if next > t {
                let u = |tt: f64| controller.between_samples(held_from, held, tt);
                let evals = integrate_steps(
                    &mut |tt, yy: &[f64], dy: &mut [f64]| {
                        dynamics(true_plant, rope, n, tt, yy, apply(u(tt), yy).0, dy)
                    },
                    t,
                    next,
                    &mut y,
                    &tol,
                    &mut |step| {
                        let applied = step.f[1];
                        if force.is_some() {
                            clipped.set(true);
                        }
                        if apply(u(step.t), step.y).1 {
                            clipped.set(true);
                            saturated_time += step.t - step.t0;
                        }
                        monitor.observe(step, applied, None)
                    },
                )
                .map_err(fail)?;
                evaluations += evals as u64;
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
    let state_end = match monitor.fall_state.take() {
        Some(s) => s,
        None => exact_state(&y, t_reached),
    };
    Ok(Run {
        tf,
        state_tf,
        state_end,
        t_end: t_reached,
        fell: fell_at.is_some(),
        fell_at,
        peak_command: peak,
        peak_applied: monitor.peak_applied.max(peak_applied),
        peak_speed: monitor.peak_speed,
        cart_min: monitor.cart_min,
        cart_max: monitor.cart_max,
        max_abs_theta: monitor.max_abs_theta,
        saturated_time,
        evaluations,
        peak_force: force.map(|_| peak_force.get()),
        samples: monitor.samples,
    })
}
