//! The exact simulator: the pendulum of (T1.1) driven by a prescribed cart motion, integrated
//! by an adaptive Runge–Kutta method (Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.5); and
//! the linear model (T1.2) for comparison (`docs/theory.md` §6).
//!
//! [`Method::Dop853`] runs the crate's own fixed-size DOP853 ([`crate::dop853`]) on the state
//! `[u, u']` with time as the independent variable. [`Method::Dopri5`] and
//! [`Method::Dop853OdeSolvers`] run `ode_solvers` 0.6.2 with time carried as a third state
//! component (`t' = 1`) rather than read from the solver's abscissa: its DOP853 evaluates the
//! twelfth stage at the wrong time for a right-hand side that depends on `t` (the regression
//! test `dop853_time_dependence_upstream` shows it). Only final figures are kept: a running
//! maximum of |θ| over the quintic Hermite interpolant of each step (so the maximum between
//! steps counts), the fall instant, and the final state — no trajectory, unless a trace is
//! asked for.

use ode_solvers::{Dop853, Dopri5, System, Vector3};
use serde::Serialize;
use sta_core::{CartMotion, Pendulum};

use crate::dop853;
use crate::error::SimError;
use crate::fictitious::FictitiousAngle;
use crate::hermite::Quintic;
use crate::settings::{Formulation, Method, SimSettings};

type State = Vector3<f64>;

/// The angle at which the pendulum counts as fallen (|θ| = π/2, rod horizontal).
pub const FALL_ANGLE: f64 = std::f64::consts::FRAC_PI_2;

/// Integrator statistics.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
pub struct Stats {
    /// Right-hand-side evaluations.
    pub evaluations: u32,
    /// Accepted steps.
    pub accepted_steps: u32,
    /// Rejected steps.
    pub rejected_steps: u32,
}

/// Final figures of an exact simulation (`docs/theory.md` §3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Outcome {
    /// θ at the end (rad): at `tf`, or at the fall.
    pub theta_final: f64,
    /// θ' at the end (rad/s).
    pub theta_dot_final: f64,
    /// Θ (T3.2) from the final state; out of range when the excitation exceeds `2mgl`. `None`
    /// when the pendulum fell.
    pub fictitious: Option<FictitiousAngle>,
    /// max |θ| over the whole run (rad), between steps included.
    pub max_abs_theta: f64,
    /// Time at which |θ| reached π/2 (s), if it did; the run stops there.
    pub fell_at: Option<f64>,
    /// Integrator statistics.
    pub stats: Stats,
}

impl Outcome {
    /// Θ in degrees when defined.
    pub fn fictitious_angle_deg(&self) -> Option<f64> {
        self.fictitious.and_then(|f| f.degrees())
    }

    /// Whether the pendulum fell.
    pub fn fell(&self) -> bool {
        self.fell_at.is_some()
    }

    /// Whether the excitation exceeds the range of Θ.
    pub fn out_of_range(&self) -> bool {
        matches!(self.fictitious, Some(FictitiousAngle::OutOfRange { .. }))
    }
}

/// Final state of the linear model (T1.2) with `θ = q/l`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LinearOutcome {
    /// θ_lin(tf) = q(tf)/l, rad.
    pub theta_final: f64,
    /// θ_lin'(tf), rad/s.
    pub theta_dot_final: f64,
    /// Θ of that final state, degrees (or out of range).
    pub fictitious: FictitiousAngle,
}

/// A sampled trajectory of the exact and linear models.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct Trace {
    /// Sample times, s.
    pub t: Vec<f64>,
    /// θ(t), rad (exact model).
    pub theta: Vec<f64>,
    /// θ'(t), rad/s.
    pub theta_dot: Vec<f64>,
    /// θ_lin(t) = q(t)/l, rad (linear model).
    pub theta_linear: Vec<f64>,
    /// θ_lin'(t), rad/s.
    pub theta_linear_dot: Vec<f64>,
}

/// Validates any [`CartMotion`] on a plant pendulum.
///
/// ```
/// use sta_core::{bases::Polynomial, LinearDesign, Move, Pendulum};
/// use sta_sim::{SimSettings, Simulator};
///
/// let pendulum = Pendulum::new(10.0)?;
/// let protocol = LinearDesign::new(pendulum, Move::new(2.0, 6.0)?, Polynomial::paper()).solve()?;
/// let sim = Simulator::new(SimSettings::default().rtol(1e-12))?;
/// let out = sim.simulate(&protocol, &pendulum)?;
/// let theta = out.fictitious_angle_deg().unwrap();
/// assert!((theta - 0.381099).abs() < 1e-5); // the paper's Fig. 3 case
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Simulator {
    settings: SimSettings,
}

impl Simulator {
    /// A simulator with checked settings.
    pub fn new(settings: SimSettings) -> Result<Self, SimError> {
        settings.validate()?;
        Ok(Self { settings })
    }

    /// The settings.
    pub fn settings(&self) -> &SimSettings {
        &self.settings
    }

    /// Simulates the exact model from rest and returns the final figures.
    pub fn simulate(
        &self,
        motion: &(impl CartMotion + ?Sized),
        plant: &Pendulum,
    ) -> Result<Outcome, SimError> {
        self.simulate_from(motion, plant, [0.0, 0.0])
    }

    /// Simulates the exact model from `(θ(0), θ'(0))` (rad, rad/s).
    pub fn simulate_from(
        &self,
        motion: &(impl CartMotion + ?Sized),
        plant: &Pendulum,
        initial: [f64; 2],
    ) -> Result<Outcome, SimError> {
        let rhs = Exact::new(
            motion,
            *plant,
            self.settings.formulation == Formulation::Deviation,
        );
        let mut run = Run::new(rhs, initial, None);
        let stats = self.integrate(&mut run, motion.duration())?;
        Ok(run.tracker.outcome(plant, stats))
    }

    /// Simulates the exact and the linear model and samples both at `samples ≥ 2` evenly spaced
    /// instants of `[0, tf]` (interpolated within each step, error O(h⁶)).
    pub fn trace(
        &self,
        motion: &(impl CartMotion + ?Sized),
        plant: &Pendulum,
        samples: usize,
    ) -> Result<(Outcome, LinearOutcome, Trace), SimError> {
        let tf = motion.duration();
        let grid: Vec<f64> = (0..samples.max(2))
            .map(|i| tf * i as f64 / (samples.max(2) - 1) as f64)
            .collect();
        let rhs = Exact::new(
            motion,
            *plant,
            self.settings.formulation == Formulation::Deviation,
        );
        let mut run = Run::new(rhs, [0.0, 0.0], Some(grid.clone()));
        let stats = self.integrate(&mut run, tf)?;
        let outcome = run.tracker.outcome(plant, stats);
        let exact = run.tracker.samples.take().unwrap_or_default();
        let mut lin = Run::new(
            Linear {
                motion,
                plant: *plant,
            },
            [0.0, 0.0],
            Some(grid.clone()),
        );
        self.integrate(&mut lin, tf)?;
        let linear = lin.tracker.linear_outcome(plant);
        let lsamples = lin.tracker.samples.take().unwrap_or_default();
        let n = exact.len();
        let trace = Trace {
            t: grid[..n].to_vec(),
            theta: exact.iter().map(|s| s.1).collect(),
            theta_dot: exact.iter().map(|s| s.2).collect(),
            theta_linear: lsamples.iter().take(n).map(|s| s.1).collect(),
            theta_linear_dot: lsamples.iter().take(n).map(|s| s.2).collect(),
        };
        Ok((outcome, linear, trace))
    }

    /// Simulates the linear model (T1.2) of `plant` from rest: `q'' − σω²q = −x0''`, `θ = q/l`.
    pub fn simulate_linear(
        &self,
        motion: &(impl CartMotion + ?Sized),
        plant: &Pendulum,
    ) -> Result<LinearOutcome, SimError> {
        let mut run = Run::new(
            Linear {
                motion,
                plant: *plant,
            },
            [0.0, 0.0],
            None,
        );
        self.integrate(&mut run, motion.duration())?;
        Ok(run.tracker.linear_outcome(plant))
    }

    fn integrate<R: Model>(&self, run: &mut Run<R>, tf: f64) -> Result<Stats, SimError> {
        let s = &self.settings;
        if s.method == Method::Dop853 {
            let Run { model, tracker } = run;
            let settings = dop853::Settings {
                rtol: s.rtol,
                atol: s.atol,
                h_max: tf,
                max_steps: s.max_steps,
            };
            let y0 = [tracker.last.1[0], tracker.last.1[1]];
            let result = dop853::integrate(
                |t, y: [f64; 2]| [y[1], model.accel(t, y[0], y[1])],
                0.0,
                tf,
                y0,
                &settings,
                |t, y, dy| tracker.step(&*model, t, *y, dy[1]),
            );
            if tracker.non_finite {
                return Err(SimError::NonFinite { t: tracker.last.0 });
            }
            return result
                .map(|c| Stats {
                    evaluations: c.evaluations,
                    accepted_steps: c.accepted,
                    rejected_steps: c.rejected,
                })
                .map_err(|e| SimError::Integration {
                    t: tracker.last.0,
                    reason: e.to_string(),
                });
        }
        let y0 = State::new(run.tracker.last.1[0], run.tracker.last.1[1], 0.0);
        let h_max = tf;
        macro_rules! go {
            ($solver:ident) => {{
                let mut solver = $solver::from_param(
                    &mut *run,
                    0.0,
                    tf,
                    tf,
                    y0,
                    s.rtol,
                    s.atol,
                    0.9,
                    0.0,
                    if matches!(s.method, Method::Dop853OdeSolvers) {
                        0.333
                    } else {
                        0.2
                    },
                    if matches!(s.method, Method::Dop853OdeSolvers) {
                        6.0
                    } else {
                        10.0
                    },
                    h_max,
                    0.0,
                    s.max_steps,
                    1000,
                    ode_solvers::dop_shared::OutputType::Sparse,
                );
                let r = solver.integrate();
                r.map(|st| Stats {
                    evaluations: st.num_eval,
                    accepted_steps: st.accepted_steps,
                    rejected_steps: st.rejected_steps,
                })
            }};
        }
        let result = match s.method {
            Method::Dop853OdeSolvers => go!(Dop853),
            Method::Dopri5 | Method::Dop853 => go!(Dopri5),
        };
        let t_reached = run.tracker.last.0;
        if run.tracker.non_finite {
            return Err(SimError::NonFinite { t: t_reached });
        }
        result.map_err(|e| SimError::Integration {
            t: t_reached,
            // ode_solvers says "Stopped at x = …", x being its independent variable: time here
            reason: match e {
                ode_solvers::dop_shared::IntegrationError::MaxNumStepReached { n_step, .. } => {
                    format!("needs more than {n_step} steps")
                }
                ode_solvers::dop_shared::IntegrationError::StepSizeUnderflow { .. } => {
                    "the step size underflowed".into()
                }
                ode_solvers::dop_shared::IntegrationError::StiffnessDetected { .. } => {
                    "the problem became stiff".into()
                }
            },
        })
    }
}

/// A right-hand side in the state `(u, u', t)` with the map back to the pendulum angle.
trait Model {
    /// Whether |θ| = π/2 ends the run (the exact model; the linear one has no such limit).
    const FALLS: bool;
    /// `u''` at `(u, u', t)`.
    fn accel(&self, t: f64, u: f64, du: f64) -> f64;
    /// `(θ, θ', θ'')` from `(u, u', u'')` at `t`.
    fn angle(&self, t: f64, u: [f64; 3]) -> [f64; 3];
    /// The reference angle `[θ_r, θ_r', θ_r'']` that `u` deviates from, when the model
    /// integrates a deviation (`None` when `u` is θ itself).
    fn reference(&self, _t: f64) -> Option<[f64; 3]> {
        None
    }
}

/// Sub-intervals per step on which the total angle of a deviation run is evaluated for its
/// maximum and its fall crossing.
const DEVIATION_SUBSTEPS: usize = 16;

/// The exact model, in θ or in η = θ − θ_r.
struct Exact<'a, M: ?Sized> {
    motion: &'a M,
    plant: Pendulum,
    deviation: bool,
    /// σ g/l and 1/l of the plant, so that the right-hand side has no division.
    sg_over_l: f64,
    inv_l: f64,
}

impl<'a, M: CartMotion + ?Sized> Exact<'a, M> {
    fn new(motion: &'a M, plant: Pendulum, deviation: bool) -> Self {
        let inv_l = 1.0 / plant.l();
        Self {
            motion,
            plant,
            deviation,
            sg_over_l: plant.sigma() * plant.g() * inv_l,
            inv_l,
        }
    }

    /// (T1.1) with the precomputed constants; `accel / l` is formed off the θ dependency chain.
    #[inline]
    fn angular_acceleration(&self, theta: f64, accel: f64) -> f64 {
        let (s, c) = sin_cos(theta);
        self.sg_over_l * s - (accel * self.inv_l) * c
    }
}

impl<M: CartMotion + ?Sized> Model for Exact<'_, M> {
    const FALLS: bool = true;
    #[inline]
    fn accel(&self, t: f64, u: f64, _du: f64) -> f64 {
        let a = self.motion.acceleration(t);
        if !self.deviation {
            return self.angular_acceleration(u, a);
        }
        // (T6.1): η'' = (2 sin(η/2)/l)[σ g cos(θ_r + η/2) + a sin(θ_r + η/2)] + R(t),
        // R = (σ g sin θ_r − a cos θ_r)/l − θ_r'', exact differences that vanish with η.
        let [tr, _, tr2] = self.motion.reference_angle(t);
        let (g, l, sg) = (self.plant.g(), self.plant.l(), self.plant.sigma());
        let (sm, cm) = sin_cos(tr + 0.5 * u);
        let diff = 2.0 * sin_cos(0.5 * u).0 / l * (sg * g * cm + a * sm);
        diff + self.angular_acceleration(tr, a) - tr2
    }

    #[inline]
    fn angle(&self, t: f64, u: [f64; 3]) -> [f64; 3] {
        if !self.deviation {
            return u;
        }
        let r = self.motion.reference_angle(t);
        [r[0] + u[0], r[1] + u[1], r[2] + u[2]]
    }

    #[inline]
    fn reference(&self, t: f64) -> Option<[f64; 3]> {
        self.deviation.then(|| self.motion.reference_angle(t))
    }
}

/// `(sin x, cos x)`: for |x| ≤ 1/4 (the angles of a successful move) Taylor polynomials in x²
/// of degrees 13 and 14, truncation error below 1e-20 relative, evaluated by Estrin's scheme
/// so that the latency on the integrator's stage-to-stage dependency chain is a few
/// multiply–adds; libm's `sin_cos` otherwise.
#[inline(always)]
fn sin_cos(x: f64) -> (f64, f64) {
    if x.abs() > 0.25 {
        return x.sin_cos();
    }
    const S: [f64; 6] = [
        -1.0 / 6.0,
        1.0 / 120.0,
        -1.0 / 5040.0,
        1.0 / 362_880.0,
        -1.0 / 39_916_800.0,
        1.0 / 6_227_020_800.0,
    ];
    const C: [f64; 7] = [
        -1.0 / 2.0,
        1.0 / 24.0,
        -1.0 / 720.0,
        1.0 / 40_320.0,
        -1.0 / 3_628_800.0,
        1.0 / 479_001_600.0,
        -1.0 / 87_178_291_200.0,
    ];
    let z = x * x;
    let z2 = z * z;
    let z4 = z2 * z2;
    let ps = (S[0] + S[1] * z) + z2 * (S[2] + S[3] * z) + z4 * (S[4] + S[5] * z);
    let pc = (C[0] + C[1] * z) + z2 * (C[2] + C[3] * z) + z4 * ((C[4] + C[5] * z) + z2 * C[6]);
    (x + (x * z) * ps, 1.0 + z * pc)
}

/// The linear model in q: `q'' = σω²q − x0''`; the angle is `q/l`.
struct Linear<'a, M: ?Sized> {
    motion: &'a M,
    plant: Pendulum,
}

impl<M: CartMotion + ?Sized> Model for Linear<'_, M> {
    const FALLS: bool = false;
    #[inline]
    fn accel(&self, t: f64, u: f64, _du: f64) -> f64 {
        self.plant.sigma() * self.plant.omega2() * u - self.motion.acceleration(t)
    }

    fn angle(&self, _t: f64, u: [f64; 3]) -> [f64; 3] {
        let l = self.plant.l();
        [u[0] / l, u[1] / l, u[2] / l]
    }
}

/// The running figures of one integration.
struct Tracker {
    /// Last accepted `(t, [u, u', u''])`.
    last: (f64, [f64; 3]),
    /// Last angle `(θ, θ', θ'')` at `last.0`.
    last_angle: [f64; 3],
    max_abs: f64,
    fell_at: Option<f64>,
    fall_state: [f64; 2],
    non_finite: bool,
    grid: Option<Vec<f64>>,
    next_sample: usize,
    samples: Option<Vec<(f64, f64, f64)>>,
    detect_fall: bool,
}

impl Tracker {
    fn outcome(&self, plant: &Pendulum, stats: Stats) -> Outcome {
        let (theta, theta_dot) = match self.fell_at {
            Some(_) => (self.fall_state[0], self.fall_state[1]),
            None => (self.last_angle[0], self.last_angle[1]),
        };
        Outcome {
            theta_final: theta,
            theta_dot_final: theta_dot,
            fictitious: self
                .fell_at
                .is_none()
                .then(|| FictitiousAngle::from_state(plant, theta, theta_dot)),
            max_abs_theta: self.max_abs,
            fell_at: self.fell_at,
            stats,
        }
    }

    fn linear_outcome(&self, plant: &Pendulum) -> LinearOutcome {
        let [theta, theta_dot, _] = self.last_angle;
        LinearOutcome {
            theta_final: theta,
            theta_dot_final: theta_dot,
            fictitious: FictitiousAngle::from_state(plant, theta, theta_dot),
        }
    }
}

struct Run<R> {
    model: R,
    tracker: Tracker,
}

impl<R: Model> Run<R> {
    fn new(model: R, initial: [f64; 2], grid: Option<Vec<f64>>) -> Self {
        let u2 = model.accel(0.0, initial[0], initial[1]);
        let angle = model.angle(0.0, [initial[0], initial[1], u2]);
        let samples = grid.as_ref().map(|g| Vec::with_capacity(g.len()));
        let mut tracker = Tracker {
            last: (0.0, [initial[0], initial[1], u2]),
            last_angle: angle,
            max_abs: angle[0].abs(),
            fell_at: None,
            fall_state: [0.0; 2],
            non_finite: false,
            grid,
            next_sample: 0,
            samples,
            detect_fall: R::FALLS,
        };
        if let (Some(g), Some(s)) = (&tracker.grid, &mut tracker.samples) {
            if g.first() == Some(&0.0) {
                s.push((0.0, angle[0], angle[1]));
                tracker.next_sample = 1;
            }
        }
        Self { model, tracker }
    }
}

impl Tracker {
    /// Called after every accepted step with `(t, [u, u'], u'')`: interpolate, track, sample;
    /// `true` stops the run.
    #[inline]
    fn step<R: Model>(&mut self, model: &R, t: f64, y: [f64; 2], ddu: f64) -> bool {
        let tr = self;
        if !(y[0].is_finite() && y[1].is_finite() && ddu.is_finite()) {
            tr.non_finite = true;
            return true;
        }
        let angle = model.angle(t, [y[0], y[1], ddu]);
        let (t0, _) = tr.last;
        let h = t - t0;
        if h > 0.0 && model.reference(t0).is_some() {
            tr.deviation_step(model, t0, h, [y[0], y[1], ddu]);
            tr.last = (t, [y[0], y[1], ddu]);
            tr.last_angle = angle;
            return tr.fell_at.is_some();
        }
        if h > 0.0 {
            let q = Quintic::new(t0, h, tr.last_angle, angle);
            let (_, m) = q.max_abs();
            if let (Some(grid), Some(samples)) = (&tr.grid, &mut tr.samples) {
                while tr.next_sample < grid.len() && grid[tr.next_sample] <= t {
                    let ts = grid[tr.next_sample];
                    if tr.detect_fall && m >= FALL_ANGLE {
                        if let Some(tc) = q.first_crossing(FALL_ANGLE) {
                            if ts > tc {
                                break;
                            }
                        }
                    }
                    samples.push((ts, q.value(ts), q.rate(ts)));
                    tr.next_sample += 1;
                }
            }
            if tr.detect_fall && m >= FALL_ANGLE {
                let tc = q.first_crossing(FALL_ANGLE).unwrap_or(t);
                tr.fell_at = Some(tc);
                tr.fall_state = [q.value(tc), q.rate(tc)];
                tr.max_abs = tr.max_abs.max(FALL_ANGLE);
                tr.last = (t, [y[0], y[1], ddu]);
                tr.last_angle = angle;
                return true;
            }
            tr.max_abs = tr.max_abs.max(m);
        }
        tr.last = (t, [y[0], y[1], ddu]);
        tr.last_angle = angle;
        false
    }
}

impl Tracker {
    /// One step of a deviation run: the deviation is interpolated (a quintic in u, u', u''
    /// is accurate because u is small and smooth) and the designed angle, known everywhere,
    /// is added at each point — never the total angle interpolated across a step, which for an
    /// exact design swings by tens of degrees within one of its few long steps.
    fn deviation_step<R: Model>(&mut self, model: &R, t0: f64, h: f64, now: [f64; 3]) {
        let q = Quintic::new(t0, h, self.last.1, now);
        let total = |s: f64| {
            let r = model.reference(s).unwrap_or([0.0; 3]);
            (q.value(s) + r[0], q.rate(s) + r[1])
        };
        if let (Some(grid), Some(samples)) = (&self.grid, &mut self.samples) {
            while self.next_sample < grid.len() && grid[self.next_sample] <= t0 + h {
                let ts = grid[self.next_sample];
                let (v, r) = total(ts);
                samples.push((ts, v, r));
                self.next_sample += 1;
            }
        }
        let n = DEVIATION_SUBSTEPS;
        let points: Vec<(f64, f64)> = (0..=n)
            .map(|i| {
                let s = t0 + h * i as f64 / n as f64;
                (s, total(s).0.abs())
            })
            .collect();
        let (k, &(_, mut m)) = points
            .iter()
            .enumerate()
            .max_by(|a, b| a.1 .1.total_cmp(&b.1 .1))
            .unwrap_or((0, &(t0, 0.0)));
        if m > self.max_abs {
            // golden-section search around the best point: only steps that may raise the
            // maximum pay for it
            let (mut a, mut b) = (points[k.saturating_sub(1)].0, points[(k + 1).min(n)].0);
            let g = 0.5 * (5f64.sqrt() - 1.0);
            let f = |s: f64| total(s).0.abs();
            let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
            let (mut fc, mut fd) = (f(c), f(d));
            for _ in 0..50 {
                if fc > fd {
                    b = d;
                    (d, fd) = (c, fc);
                    c = b - g * (b - a);
                    fc = f(c);
                } else {
                    a = c;
                    (c, fc) = (d, fd);
                    d = a + g * (b - a);
                    fd = f(d);
                }
            }
            m = m.max(fc).max(fd);
        }
        if self.detect_fall {
            if let Some(k) = points.iter().position(|p| p.1 >= FALL_ANGLE) {
                // bisection for the first crossing between the last point below and this one
                let (mut a, mut b) = (points[k.saturating_sub(1)].0, points[k].0);
                for _ in 0..60 {
                    let mid = 0.5 * (a + b);
                    if total(mid).0.abs() >= FALL_ANGLE {
                        b = mid;
                    } else {
                        a = mid;
                    }
                }
                let (v, r) = total(b);
                self.fell_at = Some(b);
                self.fall_state = [v, r];
                self.max_abs = self.max_abs.max(FALL_ANGLE);
                return;
            }
        }
        self.max_abs = self.max_abs.max(m);
    }
}

impl<R: Model> System<f64, State> for &mut Run<R> {
    #[inline]
    fn system(&self, _x: f64, y: &State, dy: &mut State) {
        let t = y[2];
        dy[0] = y[1];
        dy[1] = self.model.accel(t, y[0], y[1]);
        dy[2] = 1.0;
    }

    fn solout(&mut self, _x: f64, y: &State, dy: &State) -> bool {
        self.tracker.step(&self.model, y[2], [y[0], y[1]], dy[1])
    }
}

#[cfg(test)]
mod tests {
    use super::sin_cos;

    #[test]
    fn small_angle_sin_cos_matches_libm() {
        for i in -1000..=1000 {
            let x = 0.3 * i as f64 / 1000.0;
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            assert!((s - s0).abs() <= 2.0 * f64::EPSILON * s0.abs(), "sin {x}");
            assert!((c - c0).abs() <= 2.0 * f64::EPSILON, "cos {x}");
        }
    }
}
