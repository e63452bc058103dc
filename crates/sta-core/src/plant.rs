//! The [`Plant`] trait: what a cart carries, as the design, the simulator and the figures
//! need it (`docs/theory.md` §7, (T7.1)–(T7.8)).
//!
//! A plant is driven by the cart's acceleration `u = x0''` (the input) and has `n`
//! generalised coordinates `q` (the link angles of a pendulum or chain, a mode's deflection).
//! Three things are asked of it:
//!
//! - **the linear design** ([`Plant::flat`]): the plant's linear model is *flat*, so every
//!   rest-to-rest move is read off one function `y(t)` (the paper's α for the single
//!   pendulum, the second derivative `z` of the flat output for a chain) through
//!   `x0'' = Σ_j a_j y^(j)` (T7.4) and `q_i = Σ_j c_ij y^(j)` (T7.5), with the modes that
//!   robust designs make insensitive (T7.7);
//! - **the exact simulation** ([`Plant::acceleration`], [`Plant::linear_acceleration`],
//!   [`Plant::fallen`]): the nonlinear and the linear equations of motion;
//! - **the figures** ([`Plant::excitation_energy`], [`Plant::excitation_range`]): the energy
//!   left at `tf` above the rest state, and the scale that turns it into the fictitious angle Θ
//!   (T7.8).
//!
//! A new plant in a few lines — a cart carrying a lightly damped mode, the vibration a stage or a
//! printer head leaves after a move (`e'' + 2ζω e' + ω² e = −x0''`, with `y = z = −ω² e`,
//! `x0'' = z + (2ζ/ω) z' + z''/ω²`):
//!
//! ```
//! use sta_core::{bases::Polynomial, FlatModel, LinearDesign, Mode, Move, Plant};
//!
//! #[derive(Debug)]
//! struct Flexure { omega: f64, zeta: f64 }
//!
//! impl Plant for Flexure {
//!     fn name(&self) -> String { "flexure".into() }
//!     fn coordinates(&self) -> usize { 1 }
//!     fn flat(&self) -> FlatModel {
//!         let w = self.omega;
//!         FlatModel {
//!             accel: vec![1.0, 2.0 * self.zeta / w, 1.0 / (w * w)],
//!             coordinates: vec![vec![-1.0 / (w * w)]],
//!             modes: vec![Mode::Oscillatory { omega: w, zeta: self.zeta }],
//!             output: "z",
//!         }
//!     }
//!     fn acceleration(&self, q: &[f64], qd: &[f64], u: f64, qdd: &mut [f64]) {
//!         self.linear_acceleration(q, qd, u, qdd) // a linear plant is its own exact model
//!     }
//!     fn linear_acceleration(&self, q: &[f64], qd: &[f64], u: f64, qdd: &mut [f64]) {
//!         let w = self.omega;
//!         qdd[0] = -u - 2.0 * self.zeta * w * qd[0] - w * w * q[0];
//!     }
//!     fn excitation_energy(&self, q: &[f64], qd: &[f64]) -> f64 {
//!         0.5 * qd[0] * qd[0] + 0.5 * self.omega * self.omega * q[0] * q[0]
//!     }
//!     fn excitation_range(&self) -> f64 { f64::INFINITY }
//! }
//!
//! let plant = Flexure { omega: 2.0 * std::f64::consts::PI * 20.0, zeta: 0.02 };
//! let p = LinearDesign::new(plant, Move::new(0.1, 0.05)?, Polynomial::paper()).solve()?;
//! assert!((sta_core::CartMotion::cart(&p, 0.05).position - 0.1).abs() < 1e-12);
//! # Ok::<(), sta_core::CoreError>(())
//! ```

use std::fmt;
use std::sync::Arc;

use serde::Serialize;

use crate::chain::ChainDynamics;
use crate::pendulum::{Pendulum, PendulumDynamics};

/// A mode of a plant's linear model: the roots `s` of `P(s) = 0` in (T7.4), one pair each.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Mode {
    /// Roots `±ω` (an inverted pendulum's mode: grows as `e^{ωt}`).
    Unstable {
        /// ω, rad/s.
        omega: f64,
    },
    /// Roots `−ζω ± iω√(1 − ζ²)`, `0 ≤ ζ < 1` (a hanging pendulum's mode: ζ = 0).
    Oscillatory {
        /// Natural frequency ω, rad/s.
        omega: f64,
        /// Damping ratio ζ.
        zeta: f64,
    },
    /// Two real roots `s_1 ≥ s_2` (a damped inverted link's mode: `±ω` moved apart by the
    /// damping, `docs/theory.md` (T10.8); or an overdamped hanging one).
    Real {
        /// `[s_1, s_2]`, rad/s.
        roots: [f64; 2],
    },
}

impl Mode {
    /// The natural frequency ω, rad/s: `√|s_1 s_2|` of a real pair (the undamped ω of a damped
    /// single link).
    pub fn omega(&self) -> f64 {
        match *self {
            Mode::Unstable { omega } | Mode::Oscillatory { omega, .. } => omega,
            Mode::Real { roots: [a, b] } => (a * b).abs().sqrt(),
        }
    }

    /// One root `(re, im)` of the pair, rad/s: the one with `im ≥ 0`, or the larger real one
    /// (`+ω`, `s_1`).
    pub fn root(&self) -> (f64, f64) {
        match *self {
            Mode::Unstable { omega } => (omega, 0.0),
            Mode::Oscillatory { omega, zeta } => {
                (-zeta * omega, omega * (1.0 - zeta * zeta).max(0.0).sqrt())
            }
            Mode::Real { roots: [a, b] } => (a.max(b), 0.0),
        }
    }

    /// Whether the mode grows (a root with a positive real part).
    pub fn is_unstable(&self) -> bool {
        self.root().0 > 0.0
    }
}

/// The flat form of a plant's linear model (T7.4)–(T7.7): everything the linear design needs.
///
/// `y(t)` is the function the ansatz represents. Time derivatives are `y^(j) = d^j y/dt^j`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlatModel {
    /// `a_j` with `x0'' = Σ_j a_j y^(j)` (T7.4), SI: `a_j y^(j)` in m/s². `accel[0] ≠ 0`; the
    /// degree `accel.len() − 1` fixes how many end derivatives of `y` must vanish (T7.6).
    pub accel: Vec<f64>,
    /// `c_ij` with `q_i = Σ_j c_ij y^(j)` (T7.5): one row per coordinate, in the coordinate's
    /// units (rad for an angle).
    pub coordinates: Vec<Vec<f64>>,
    /// The modes, slowest first: each gives the pair of robustness conditions (T7.7).
    pub modes: Vec<Mode>,
    /// What `y` is called in reports and condition names (`alpha`, `z`).
    pub output: &'static str,
}

impl FlatModel {
    /// The degree of `P` in (T7.4): end derivatives `y^(j)`, `j = 0..=degree`, vanish in a
    /// rest-to-rest move (T7.6).
    pub fn degree(&self) -> usize {
        self.accel.len().saturating_sub(1)
    }
}

/// The view of any plant, sized or not, as a trait object (as [`AsCartMotion`] for motions:
/// the simulators' integrators are compiled once, for `&dyn Plant`). Implemented for every
/// [`Plant`]; nothing to write by hand.
///
/// [`AsCartMotion`]: crate::AsCartMotion
pub trait AsPlant {
    /// `self` as `&dyn Plant`.
    fn as_plant(&self) -> &dyn Plant;
}

impl<T: Plant> AsPlant for T {
    fn as_plant(&self) -> &dyn Plant {
        self
    }
}

/// A plant on the cart (`docs/theory.md` §7): see the module documentation for a complete
/// implementation.
///
/// Required: [`name`](Plant::name), [`coordinates`](Plant::coordinates),
/// [`flat`](Plant::flat), [`acceleration`](Plant::acceleration),
/// [`linear_acceleration`](Plant::linear_acceleration),
/// [`excitation_energy`](Plant::excitation_energy) and
/// [`excitation_range`](Plant::excitation_range). The fall test and the deviation form of the
/// simulator have defaults.
pub trait Plant: Send + Sync + fmt::Debug + AsPlant {
    /// Short name for reports (`pendulum`, `chain:2`).
    fn name(&self) -> String;

    /// Number of generalised coordinates `n` (the state has `2n` components).
    fn coordinates(&self) -> usize;

    /// The linear model in flat form (T7.4)–(T7.7).
    fn flat(&self) -> FlatModel;

    /// The exact equation of motion: writes `q''` for state `(q, q')` under cart acceleration
    /// `u` (m/s²) into `qdd` (each slice of length [`coordinates`](Plant::coordinates)).
    fn acceleration(&self, q: &[f64], qd: &[f64], u: f64, qdd: &mut [f64]);

    /// The exact equation of motion in the deviation `η = q − q_r` from a reference
    /// `reference[i] = [q_r, q_r', q_r'']` (T6.1): writes `η''`. The default forms
    /// `q''(q_r + η) − q_r''`; a plant overrides it with a form whose terms vanish with `η`
    /// where cancellation matters.
    fn deviation_acceleration(
        &self,
        reference: &[[f64; 3]],
        eta: &[f64],
        eta_dot: &[f64],
        u: f64,
        out: &mut [f64],
    ) {
        let n = self.coordinates();
        let mut q = [0.0; MAX_COORDINATES];
        let mut qd = [0.0; MAX_COORDINATES];
        for i in 0..n {
            q[i] = reference[i][0] + eta[i];
            qd[i] = reference[i][1] + eta_dot[i];
        }
        self.acceleration(&q[..n], &qd[..n], u, out);
        for i in 0..n {
            out[i] -= reference[i][2];
        }
    }

    /// The Jacobian of the exact model at `(q, q', u)`: `∂q''/∂q` into `dq` and `∂q''/∂q'`
    /// into `dqd` (row-major `n×n`, row `i` is `q_i''`), `∂q''/∂u` into `du` (length `n`). Used by
    /// variational equations (shooting) and by linearisations along a motion (tracking).
    ///
    /// Default: central differences of [`acceleration`](Plant::acceleration) with steps
    /// `ε^{1/3}·max(1, |x|)` (truncation and rounding balanced: about 1e-10 relative for a
    /// smooth model). A plant overrides it with its analytic Jacobian where that matters.
    fn jacobian(
        &self,
        q: &[f64],
        qd: &[f64],
        u: f64,
        dq: &mut [f64],
        dqd: &mut [f64],
        du: &mut [f64],
    ) {
        let n = self.coordinates();
        let h = |x: f64| f64::EPSILON.cbrt() * x.abs().max(1.0);
        let (mut x, mut v) = ([0.0; MAX_COORDINATES], [0.0; MAX_COORDINATES]);
        x[..n].copy_from_slice(&q[..n]);
        v[..n].copy_from_slice(&qd[..n]);
        let (mut plus, mut minus) = ([0.0; MAX_COORDINATES], [0.0; MAX_COORDINATES]);
        for j in 0..n {
            for (state, out) in [(0usize, &mut *dq), (1, &mut *dqd)] {
                let s = if state == 0 { &mut x } else { &mut v };
                let (x0, step) = (s[j], h(s[j]));
                s[j] = x0 + step;
                self.acceleration(&x[..n], &v[..n], u, &mut plus[..n]);
                let s = if state == 0 { &mut x } else { &mut v };
                s[j] = x0 - step;
                self.acceleration(&x[..n], &v[..n], u, &mut minus[..n]);
                let s = if state == 0 { &mut x } else { &mut v };
                s[j] = x0;
                for i in 0..n {
                    out[i * n + j] = (plus[i] - minus[i]) / (2.0 * step);
                }
            }
        }
        let step = h(u);
        self.acceleration(&x[..n], &v[..n], u + step, &mut plus[..n]);
        self.acceleration(&x[..n], &v[..n], u - step, &mut minus[..n]);
        for i in 0..n {
            du[i] = (plus[i] - minus[i]) / (2.0 * step);
        }
    }

    /// The linear model (T7.3): writes `q''` for state `(q, q')` under `u` into `qdd`.
    fn linear_acceleration(&self, q: &[f64], qd: &[f64], u: f64, qdd: &mut [f64]);

    /// Whether the state counts as fallen (the run stops there). Default: never.
    fn fallen(&self, _q: &[f64]) -> bool {
        false
    }

    /// Energy above the rest state per unit of total mass (J/kg) at `(q, q')` with the cart at
    /// rest (T7.8), in the positive form for both orientations.
    fn excitation_energy(&self, q: &[f64], qd: &[f64]) -> f64;

    /// The energy per unit mass (J/kg) at which the fictitious angle Θ reaches 180°:
    /// `Θ = 2 arcsin √(ΔE / range)` (T7.8). `f64::INFINITY` when Θ is not meaningful.
    fn excitation_range(&self) -> f64;

    /// The same plant with every length multiplied by `factor` (a common relative length
    /// error), for sensitivity reports; `None` when the plant has no lengths.
    fn with_length_factor(&self, _factor: f64) -> Option<Arc<dyn Plant>> {
        None
    }

    /// A short description of the plant's parameters for reports (`l = 10 m, hanging`).
    fn describe(&self) -> String {
        self.name()
    }

    /// The simulator's compiled right-hand side for this plant, when its exact model is one the
    /// core has a kernel for ([`Kernel`]): a plant whose equations are a point pendulum's or a
    /// 2- or 3-link chain's (any bodies) offers it and is integrated on it, behind any pointer.
    /// The default, `None`, is always correct; it only forgoes the fast path.
    fn kernel(&self) -> Option<Kernel> {
        None
    }

    /// The point pendulum whose exact angle equation is this plant's (`docs/theory.md` §10: a
    /// single undamped rigid link is the point pendulum of length `(J + m c²)/(m c)`), for the
    /// designs that invert a single pendulum's equation (T5.1). Default `None`.
    fn point_pendulum(&self) -> Option<Pendulum> {
        None
    }

    /// The linear model of the force on the cart (`docs/theory.md` §10), when the plant has a
    /// cart with a mass: `F ≈ mass·x0'' + friction·x0' + Σ_i coupling_i q_i''`. Default `None`
    /// (the cart follows any acceleration and no force is reported).
    fn cart_force_model(&self) -> Option<CartForceModel> {
        None
    }

    /// The exact force on the cart (N) that realises cart acceleration `u` (m/s²) at cart
    /// velocity `v` (m/s) while the plant is at `(q, q', q'')` (inverse dynamics,
    /// `docs/theory.md` §10). `None` when the plant has no cart mass (see
    /// [`cart_force_model`](Plant::cart_force_model)).
    fn cart_force(&self, _q: &[f64], _qd: &[f64], _qdd: &[f64], _v: f64, _u: f64) -> Option<f64> {
        None
    }
}

/// A compiled right-hand side the simulator has for a plant's exact model ([`Plant::kernel`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Kernel {
    /// The point pendulum (T1.1).
    Pendulum(PendulumDynamics),
    /// A 2-link chain (T7.1).
    Chain2(ChainDynamics<2>),
    /// A 3-link chain (T7.1).
    Chain3(ChainDynamics<3>),
}

/// The linear model of the force on a cart with mass (`docs/theory.md` §10):
/// `F ≈ mass·x0'' + friction·x0' + Σ_i coupling_i q_i''`, linear in a design's coefficients.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CartForceModel {
    /// The cart's and the plant's whole mass `M_c + Σ m_k`, kg.
    pub mass: f64,
    /// Viscous friction on the cart `b_x`, N s/m.
    pub friction: f64,
    /// `h_i` per coordinate (kg m for a link angle): the first moment of what link i carries.
    pub coupling: Vec<f64>,
}

/// The most coordinates a plant may have: simulators keep scratch state on the stack.
pub const MAX_COORDINATES: usize = 8;

macro_rules! forward_plant {
    ($($ty:ty),*) => {$(
        impl<P: Plant + ?Sized> Plant for $ty {
            fn name(&self) -> String { (**self).name() }
            fn coordinates(&self) -> usize { (**self).coordinates() }
            fn flat(&self) -> FlatModel { (**self).flat() }
            #[inline]
            fn acceleration(&self, q: &[f64], qd: &[f64], u: f64, qdd: &mut [f64]) {
                (**self).acceleration(q, qd, u, qdd)
            }
            #[inline]
            fn deviation_acceleration(&self, r: &[[f64; 3]], e: &[f64], ed: &[f64], u: f64, out: &mut [f64]) {
                (**self).deviation_acceleration(r, e, ed, u, out)
            }
            #[inline]
            fn linear_acceleration(&self, q: &[f64], qd: &[f64], u: f64, qdd: &mut [f64]) {
                (**self).linear_acceleration(q, qd, u, qdd)
            }
            fn jacobian(&self, q: &[f64], qd: &[f64], u: f64, dq: &mut [f64], dqd: &mut [f64], du: &mut [f64]) {
                (**self).jacobian(q, qd, u, dq, dqd, du)
            }
            fn fallen(&self, q: &[f64]) -> bool { (**self).fallen(q) }
            fn excitation_energy(&self, q: &[f64], qd: &[f64]) -> f64 { (**self).excitation_energy(q, qd) }
            fn excitation_range(&self) -> f64 { (**self).excitation_range() }
            fn with_length_factor(&self, f: f64) -> Option<Arc<dyn Plant>> { (**self).with_length_factor(f) }
            fn describe(&self) -> String { (**self).describe() }
            fn kernel(&self) -> Option<Kernel> { (**self).kernel() }
            fn point_pendulum(&self) -> Option<Pendulum> { (**self).point_pendulum() }
            fn cart_force_model(&self) -> Option<CartForceModel> { (**self).cart_force_model() }
            fn cart_force(&self, q: &[f64], qd: &[f64], qdd: &[f64], v: f64, u: f64) -> Option<f64> {
                (**self).cart_force(q, qd, qdd, v, u)
            }
        }
    )*};
}

forward_plant!(Box<P>, Arc<P>, &P);

/// `2 sin²(x/2) = 1 − cos x` without cancellation for small `x`.
#[inline]
pub fn one_minus_cos(x: f64) -> f64 {
    let s = (0.5 * x).sin();
    2.0 * s * s
}
