//! The [`Controller`] trait — the input as a function of time and measured state, `u = f(t, x)`
//! (`docs/theory.md` (T9.1)) — and the two simple controllers: [`OpenLoop`] (the design alone)
//! and [`Lqr`], the time-invariant regulator about a rest state (T9.4)–(T9.5), used after the
//! move and as the classical baseline "LQR only" that regulates from 0 to d with no
//! feedforward. The time-varying tracker is [`crate::Tvlqr`].

use std::sync::Arc;

use nalgebra::DMatrix;
use sta_core::{CartMotion, Plant};

use crate::care::{solve_care, CareSolution};
use crate::error::TrackError;
use crate::model::{linearise, state_size, Weights, MAX_STATE};

/// The view of any controller, sized or not, as a trait object: the closed-loop simulator's
/// integrator is compiled once, for `&dyn Controller`, not again for every controller type of
/// every caller. Implemented for every [`Controller`]; nothing to write by hand.
pub trait AsController {
    /// `self` as `&dyn Controller`.
    fn as_controller(&self) -> &dyn Controller;
}

impl<T: Controller> AsController for T {
    fn as_controller(&self) -> &dyn Controller {
        self
    }
}

/// A control law: the cart's commanded acceleration `u` (m/s²) at time `t` (s) from the measured
/// state `x = (x0, x0', q_1 … q_n, q_1' … q_n')` (the layout of [`crate::model`]).
///
/// Two methods are required, [`control`](Controller::control) and [`name`](Controller::name).
/// A controller that ignores the measurement says so with [`feedback`](Controller::feedback)
/// `= false`: the simulator then applies it continuously, without sampling, noise or delay
/// (open loop is the special case). A complete controller — a proportional-derivative balance
/// law on the angle, run on the exact plant:
///
/// ```
/// use sta_core::Pendulum;
/// use sta_track::{simulate, Controller, Trial};
///
/// struct Balance { kp: f64, kd: f64 }
///
/// impl Controller for Balance {
///     fn name(&self) -> String { "pd".into() }
///     fn control(&self, _t: f64, x: &[f64]) -> f64 {
///         // x = (x0, x0', θ, θ'): push the cart under the pole
///         self.kp * x[2] + self.kd * x[3]
///     }
/// }
///
/// let plant = Pendulum::new(1.0)?;
/// let trial = Trial::default().theta0_deg(vec![2.0]).settle(0.0);
/// let run = simulate(&plant, &Balance { kp: 40.0, kd: 10.0 }, 3.0, 0.0, &trial)?;
/// assert!(!run.fell && run.max_abs_theta < 0.04);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub trait Controller: Send + Sync + AsController {
    /// A short name for reports.
    fn name(&self) -> String;

    /// The commanded cart acceleration at `t` from the measured state `x` (length `2n + 2`).
    fn control(&self, t: f64, x: &[f64]) -> f64;

    /// Whether the input depends on the measurement (default `true`). `false`: applied
    /// continuously, no sampling, noise or delay.
    fn feedback(&self) -> bool {
        true
    }

    /// The cart's `(x0, x0', x0'')` (m, m/s, m/s²) at `t` when the input is a known function
    /// of time (default `None`): the simulator then reports the cart from it while the drive
    /// applies the command unchanged, instead of from the integrated cart state, whose error is
    /// the integrator's tolerance.
    fn prescribed_cart(&self, _t: f64) -> Option<[f64; 3]> {
        None
    }

    /// The rate (Hz) this controller runs at when the trial gives none (default `None`: a
    /// feedback law is then evaluated continuously). A controller that plans at its samples
    /// needs samples.
    fn rate_hz(&self) -> Option<f64> {
        None
    }

    /// The command at `t` (s) between samples, given the command `u` computed at the sample
    /// `sampled_at` (default `u`: a zero-order hold). A controller that plans a trajectory at
    /// its samples returns that plan's acceleration, so the drive follows it.
    fn between_samples(&self, _sampled_at: f64, u: f64, _t: f64) -> f64 {
        u
    }
}

impl<C: Controller + ?Sized> Controller for Arc<C> {
    fn name(&self) -> String {
        (**self).name()
    }
    fn control(&self, t: f64, x: &[f64]) -> f64 {
        (**self).control(t, x)
    }
    fn feedback(&self) -> bool {
        (**self).feedback()
    }
    fn prescribed_cart(&self, t: f64) -> Option<[f64; 3]> {
        (**self).prescribed_cart(t)
    }
    fn rate_hz(&self) -> Option<f64> {
        (**self).rate_hz()
    }
    fn between_samples(&self, sampled_at: f64, u: f64, t: f64) -> f64 {
        (**self).between_samples(sampled_at, u, t)
    }
}

impl<C: Controller + ?Sized> Controller for &C {
    fn name(&self) -> String {
        (**self).name()
    }
    fn control(&self, t: f64, x: &[f64]) -> f64 {
        (**self).control(t, x)
    }
    fn feedback(&self) -> bool {
        (**self).feedback()
    }
    fn prescribed_cart(&self, t: f64) -> Option<[f64; 3]> {
        (**self).prescribed_cart(t)
    }
    fn rate_hz(&self) -> Option<f64> {
        (**self).rate_hz()
    }
    fn between_samples(&self, sampled_at: f64, u: f64, t: f64) -> f64 {
        (**self).between_samples(sampled_at, u, t)
    }
}

/// The design alone: `u(t) = x0''(t)` of the motion, zero after `tf`.
#[derive(Clone)]
pub struct OpenLoop {
    motion: Arc<dyn CartMotion>,
}

impl std::fmt::Debug for OpenLoop {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("OpenLoop")
            .field("motion", &self.motion.label())
            .finish()
    }
}

impl OpenLoop {
    /// The open-loop controller of `motion`.
    pub fn new(motion: Arc<dyn CartMotion>) -> Self {
        Self { motion }
    }
}

impl Controller for OpenLoop {
    fn name(&self) -> String {
        "open loop".into()
    }
    fn control(&self, t: f64, _x: &[f64]) -> f64 {
        if (0.0..=self.motion.duration()).contains(&t) {
            self.motion.acceleration(t)
        } else {
            0.0
        }
    }
    fn feedback(&self) -> bool {
        false
    }
    fn prescribed_cart(&self, t: f64) -> Option<[f64; 3]> {
        let c = self.motion.cart(t.clamp(0.0, self.motion.duration()));
        let a = if (0.0..=self.motion.duration()).contains(&t) {
            c.acceleration
        } else {
            0.0
        };
        Some([c.position, c.velocity, a])
    }
}

/// The time-invariant LQR about the rest state with the cart at `target`:
/// `u = −K (x − x_target)`, `K = R⁻¹BᵀS` from the CARE at rest (T9.4).
#[derive(Debug, Clone)]
pub struct Lqr {
    gain: Vec<f64>,
    target: f64,
    care: CareSolution,
}

impl Lqr {
    /// The regulator of `plant` (the model the controller believes in) with `weights`, holding
    /// the cart at `target` (m) with every coordinate at rest.
    pub fn at_rest(
        plant: &(impl Plant + ?Sized),
        weights: &Weights,
        target: f64,
    ) -> Result<Self, TrackError> {
        if !target.is_finite() {
            return Err(TrackError::InvalidInput {
                name: "target",
                value: target,
                reason: "must be finite",
            });
        }
        let n = plant.coordinates();
        let (a, b) = linearise(plant, &vec![0.0; n], &vec![0.0; n], 0.0);
        let (q, r) = weights.matrices(plant)?;
        let care = solve_care(&a, &b, &q, &DMatrix::from_element(1, 1, r))?;
        Ok(Self {
            gain: care.gain.iter().copied().collect(),
            target,
            care,
        })
    }

    /// The gain row `K` (length `2n + 2`).
    pub fn gain(&self) -> &[f64] {
        &self.gain
    }

    /// The cart position held, m.
    pub fn target(&self) -> f64 {
        self.target
    }

    /// The CARE solution behind the gain (with its residual).
    pub fn care(&self) -> &CareSolution {
        &self.care
    }

    /// `−K (x − x_target)`.
    #[inline]
    pub(crate) fn feedback_at_rest(&self, x: &[f64]) -> f64 {
        let mut u = 0.0;
        for (i, (k, v)) in self.gain.iter().zip(x).enumerate() {
            u -= k * if i == 0 { v - self.target } else { *v };
        }
        u
    }
}

impl Controller for Lqr {
    fn name(&self) -> String {
        "LQR only".into()
    }
    fn control(&self, _t: f64, x: &[f64]) -> f64 {
        self.feedback_at_rest(x)
    }
}

/// `x` checked against the scratch size of a plant with `n` coordinates.
pub(crate) fn check_state(plant: &(impl Plant + ?Sized)) -> Result<usize, TrackError> {
    let m = state_size(plant);
    if m > MAX_STATE {
        return Err(TrackError::Dimension(format!(
            "{m} state components, at most {MAX_STATE}"
        )));
    }
    Ok(m)
}
