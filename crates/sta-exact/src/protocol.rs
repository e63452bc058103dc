//! An exact-model design's motion: the designed angle θ(τ) and the cart trajectory read off
//! the exact equation (`docs/theory.md` (T5.1)), behind [`CartMotion`].
//!
//! `x0'' = (σ g sin θ − l θ'')/cos θ` is evaluated from θ and θ'' at each call — the simulator's
//! hot path: Horner's rule on θ's monomials when the ansatz has a faithful monomial form,
//! otherwise the ansatz itself (on a stack buffer), no allocation either way. The velocity and
//! position are the first and second integrals of `x0''` from 0, by Gauss–Legendre on `[0, τ]`
//! per call. [`CartMotion::reference`] returns the designed θ, θ', θ'', so that the
//! deviation integrator (T6.1) integrates only the (zero, for a matching plant) departure
//! from it.

use std::sync::Arc;

use nalgebra::{DMatrix, DVector};
use serde::{Serialize, Serializer};
use sta_core::quadrature::{GaussLegendre, MAX_NODES};
use sta_core::{Ansatz, CartMotion, CartState, ConditionResidual, Move, Pendulum, Plant};

use crate::conditions::Problem;

/// How an exact design was found.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct ExactReport {
    /// Newton iterations, summed over every continuation step and the optimisation.
    pub newton_iterations: usize,
    /// Successful continuation steps in `d` (1 when Newton converged at once).
    pub continuation_steps: usize,
    /// Continuation steps that failed and were retried with a smaller increment.
    pub failed_continuation_steps: usize,
    /// Every condition with its residual: the linear end conditions on θ (rad), then
    /// `cart_velocity(tf)` (m/s), `cart_position(tf)` (m) and, robust, `dtheta(tf)/dl` (rad/m)
    /// and `dtheta'(tf)/dl` (rad/(m s)).
    pub conditions: Vec<ConditionResidual>,
    /// Linear conditions the ansatz meets by itself.
    pub identically_met: Vec<String>,
    /// Conditions of the ansatz's own family left out to make room for the nonlinear ones.
    pub dropped_conditions: Vec<String>,
    /// Free coefficients after the linear conditions.
    pub free_coefficients: usize,
    /// Gauss–Legendre nodes of the conditions (checked against twice as many).
    pub quadrature_nodes: usize,
    /// max |θ| over a fine grid, degrees.
    pub max_theta_deg: f64,
    /// Objective that fixed the spare freedom, if there was any.
    pub objective: Option<String>,
    /// Its value (m²/s³ for the acceleration energy).
    pub objective_value: Option<f64>,
}

impl ExactReport {
    /// The residual of the condition called `name`, if there is one.
    pub fn residual(&self, name: &str) -> Option<f64> {
        self.conditions
            .iter()
            .find(|c| c.name == name)
            .map(|c| c.residual)
    }
}

/// Most panels [`ExactProtocol`]'s cart integrals may use.
const MAX_PANELS: usize = 64;

/// A cart motion designed on the exact model: θ = Σ c_k φ_k(τ) in radians.
#[derive(Clone)]
pub struct ExactProtocol {
    pendulum: Pendulum,
    mv: Move,
    ansatz: Arc<dyn Ansatz>,
    coefficients: Vec<f64>,
    /// θ, θ_τ, θ_ττ, θ_τττ in powers of τ, when available.
    monomials: Option<[Vec<f64>; 4]>,
    robust: bool,
    report: ExactReport,
    final_position: f64,
    nodes: usize,
    /// Equal panels of `nodes` Gauss–Legendre nodes each that the cart integrals use: as many
    /// as it takes for the integral over [0, 1] to stop changing (a steep θ near the fall
    /// limit needs more than one rule can resolve, and a design that misses d by a
    /// quadrature error would report a position its own conditions do not see).
    panels: usize,
}

impl std::fmt::Debug for ExactProtocol {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ExactProtocol")
            .field("ansatz", &self.ansatz.name())
            .field("robust", &self.robust)
            .field("pendulum", &self.pendulum)
            .field("move", &self.mv)
            .field("coefficients", &self.coefficients)
            .finish()
    }
}

fn derivative(p: &[f64]) -> Vec<f64> {
    p.iter()
        .enumerate()
        .skip(1)
        .map(|(k, a)| k as f64 * a)
        .collect()
}

#[inline]
fn horner(p: &[f64], x: f64) -> f64 {
    p.iter().rev().fold(0.0, |acc, &a| acc * x + a)
}

impl ExactProtocol {
    pub(crate) fn new(
        pendulum: Pendulum,
        mv: Move,
        ansatz: Arc<dyn Ansatz>,
        coefficients: Vec<f64>,
        robust: bool,
        report: ExactReport,
    ) -> Self {
        let monomials = ansatz.monomial_coefficients(&coefficients).map(|p0| {
            let p1 = derivative(&p0);
            let p2 = derivative(&p1);
            let p3 = derivative(&p2);
            [p0, p1, p2, p3]
        });
        let nodes = report.quadrature_nodes.clamp(32, 128);
        let mut p = Self {
            pendulum,
            mv,
            ansatz,
            coefficients,
            monomials,
            robust,
            report,
            final_position: 0.0,
            nodes,
            panels: 1,
        };
        let mut last = p.integrals(1.0);
        while p.panels < MAX_PANELS {
            p.panels *= 2;
            let next = p.integrals(1.0);
            let scale = p.mv.d().abs().max(f64::MIN_POSITIVE);
            let converged = (next[1] - last[1]).abs() <= 1e-14 * scale
                && (next[0] - last[0]).abs() <= 1e-14 * scale / p.mv.tf();
            last = next;
            if converged {
                break;
            }
        }
        p.final_position = last[1];
        p
    }

    /// The design model.
    pub fn pendulum(&self) -> &Pendulum {
        &self.pendulum
    }

    /// The move.
    pub fn movement(&self) -> &Move {
        &self.mv
    }

    /// The ansatz of θ.
    pub fn ansatz(&self) -> &Arc<dyn Ansatz> {
        &self.ansatz
    }

    /// θ's coefficients in the ansatz's basis, rad.
    pub fn coefficients(&self) -> &[f64] {
        &self.coefficients
    }

    /// θ in powers of τ, rad (when the ansatz is polynomial).
    pub fn theta_monomials(&self) -> Option<&[f64]> {
        self.monomials.as_ref().map(|m| m[0].as_slice())
    }

    /// Whether the design is the robust one (T5.4).
    pub fn is_robust(&self) -> bool {
        self.robust
    }

    /// How the design was found.
    pub fn report(&self) -> &ExactReport {
        &self.report
    }

    /// `d^order θ/dτ^order` at τ ∈ [0, 1], rad.
    #[inline]
    pub fn theta(&self, tau: f64, order: usize) -> f64 {
        match &self.monomials {
            Some(m) if order < 4 => horner(&m[order], tau),
            _ => self.ansatz.eval(&self.coefficients, tau, order),
        }
    }

    /// x0'' at τ ∈ [0, 1] from (T5.1), m/s².
    #[inline]
    fn accel_tau(&self, tau: f64) -> f64 {
        let tf = self.mv.tf();
        let th = self.theta(tau, 0);
        let th2 = self.theta(tau, 2) / (tf * tf);
        let (s, c) = th.sin_cos();
        (self.pendulum.sigma() * self.pendulum.g() * s - self.pendulum.l() * th2) / c
    }

    /// `[x0'(τ), x0(τ)]` by composite Gauss–Legendre on `[0, τ]` (`panels` equal panels):
    /// `x0'(τ) = tf ∫₀^τ a`, `x0(τ) = tf² ∫₀^τ (τ − s) a(s) ds`.
    fn integrals(&self, tau: f64) -> [f64; 2] {
        let tf = self.mv.tf();
        let rule = GaussLegendre::new(self.nodes);
        let h = tau / self.panels as f64;
        let (mut v, mut x) = (0.0, 0.0);
        for p in 0..self.panels {
            let s0 = h * p as f64;
            for (&u, &w) in rule.nodes().iter().zip(rule.weights()) {
                let s = s0 + h * u;
                let a = self.accel_tau(s);
                v += w * h * a;
                x += w * h * (tau - s) * a;
            }
        }
        [tf * v, tf * tf * x]
    }

    /// The cart's position, velocity and acceleration and the angle at `n ≥ 2` evenly spaced
    /// instants of `[0, tf]`.
    pub fn sample(&self, n: usize) -> Vec<ExactSample> {
        let n = n.max(2);
        let tf = self.mv.tf();
        (0..n)
            .map(|i| {
                let t = tf * i as f64 / (n - 1) as f64;
                let [theta, theta_dot, _] = self.designed_angle(t);
                ExactSample {
                    t,
                    cart: self.cart(t),
                    theta,
                    theta_dot,
                }
            })
            .collect()
    }

    /// The designed `[θ, θ', θ'']` at time `t` (rad, rad/s, rad/s²); zero outside `[0, tf]`.
    pub fn designed_angle(&self, t: f64) -> [f64; 3] {
        let tf = self.mv.tf();
        if t <= 0.0 || t >= tf {
            return [0.0; 3];
        }
        let tau = t / tf;
        [
            self.theta(tau, 0),
            self.theta(tau, 1) / tf,
            self.theta(tau, 2) / (tf * tf),
        ]
    }

    /// The first-order sensitivity of the final state to the plant length along this design,
    /// `[∂θ(tf)/∂l, ∂θ'(tf)/∂l]` in rad/m and rad/(m s), from (T5.4) on `nodes` nodes.
    pub fn length_sensitivity(&self) -> [f64; 2] {
        let ansatz = &self.ansatz;
        let n = ansatz.len();
        let p = self.pendulum();
        let tf = self.movement().tf();
        let nodes = self.report().quadrature_nodes.clamp(16, MAX_NODES);
        let problem = Problem::new(
            &**ansatz,
            &DVector::zeros(n),
            &DMatrix::identity(n, n),
            nodes,
            p.sigma(),
            p.g(),
            p.l(),
            tf,
            true,
        );
        match problem.eval(self.coefficients(), self.movement().d(), false) {
            Ok(e) => [e.r[2] / p.l(), e.r[3] / (p.l() * tf)],
            Err(_) => [f64::INFINITY; 2],
        }
    }
}

/// One sample of an exact protocol.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ExactSample {
    /// Time, s.
    pub t: f64,
    /// Cart state.
    #[serde(flatten)]
    pub cart: CartState,
    /// Designed θ(t), rad.
    pub theta: f64,
    /// Designed θ'(t), rad/s.
    pub theta_dot: f64,
}

impl CartMotion for ExactProtocol {
    fn duration(&self) -> f64 {
        self.mv.tf()
    }

    fn cart(&self, t: f64) -> CartState {
        let tf = self.mv.tf();
        if t <= 0.0 {
            return CartState::default();
        }
        if t >= tf {
            return CartState {
                position: self.final_position,
                ..Default::default()
            };
        }
        let tau = t / tf;
        let [velocity, position] = self.integrals(tau);
        let (sg, l) = (self.pendulum.sigma() * self.pendulum.g(), self.pendulum.l());
        let th = self.theta(tau, 0);
        let th1 = self.theta(tau, 1) / tf;
        let th2 = self.theta(tau, 2) / (tf * tf);
        let th3 = self.theta(tau, 3) / (tf * tf * tf);
        let (s, c) = th.sin_cos();
        let a = (sg * s - l * th2) / c;
        // d/dt of (T5.1): (σ g θ' cos θ − l θ''')/cos θ + x0'' tan θ θ'
        let jerk = (sg * c * th1 - l * th3) / c + a * s / c * th1;
        CartState {
            position,
            velocity,
            acceleration: a,
            jerk,
        }
    }

    #[inline]
    fn acceleration(&self, t: f64) -> f64 {
        let tf = self.mv.tf();
        if t <= 0.0 || t >= tf {
            return 0.0;
        }
        self.accel_tau(t / tf)
    }

    #[inline]
    fn reference(&self, t: f64, out: &mut [[f64; 3]]) {
        out[0] = self.designed_angle(t);
    }

    /// The designed θ is the exact model's response to the cart motion read off (T5.1).
    fn reference_is_exact(&self) -> bool {
        true
    }

    fn plant(&self) -> &dyn Plant {
        &self.pendulum
    }

    fn label(&self) -> String {
        crate::name::design_name(&*self.ansatz, self.robust)
    }
}

impl Serialize for ExactProtocol {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        #[derive(Serialize)]
        struct Record<'a> {
            design: &'static str,
            ansatz: String,
            robust: bool,
            system: &'static str,
            l: f64,
            g: f64,
            d: f64,
            tf: f64,
            basis_coefficients: &'a [f64],
            theta_monomials: Option<&'a [f64]>,
            newton_iterations: usize,
            continuation_steps: usize,
            report: &'a ExactReport,
        }
        Record {
            design: "exact",
            ansatz: self.ansatz.name(),
            robust: self.robust,
            system: self.pendulum.orientation().as_str(),
            l: self.pendulum.l(),
            g: self.pendulum.g(),
            d: self.mv.d(),
            tf: self.mv.tf(),
            basis_coefficients: &self.coefficients,
            theta_monomials: self.theta_monomials(),
            newton_iterations: self.report.newton_iterations,
            continuation_steps: self.report.continuation_steps,
            report: &self.report,
        }
        .serialize(serializer)
    }
}
