//! The pendulum on the cart: length, gravity and orientation (`docs/theory.md` §1,
//! equations (T1.1)–(T1.3)).
//!
//! Both orientations share one sign `σ`: `σ = +1` for the inverted pendulum of the paper
//! (θ = 0 upright, unstable) and `σ = −1` for the hanging load of an overhead crane
//! (θ = 0 down, stable). The linear model is `q'' − σω²q = −x0''` with `ω² = g/l`.

use serde::{Deserialize, Serialize};

use std::sync::Arc;

use crate::error::{positive, CoreError};
use crate::plant::{one_minus_cos, FlatModel, Mode, Plant};

/// Standard gravity used when none is given, m/s².
pub const STANDARD_GRAVITY: f64 = 9.81;

/// Which equilibrium the pendulum is balanced about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Orientation {
    /// Inverted pendulum (cart-pole), θ = 0 upright: `l θ'' − g sin θ = −x0'' cos θ`.
    #[default]
    Inverted,
    /// Hanging pendulum (overhead crane), θ = 0 down: `l θ'' + g sin θ = −x0'' cos θ`.
    Hanging,
}

impl Orientation {
    /// The sign σ of (T1.1): +1 inverted, −1 hanging.
    pub fn sigma(self) -> f64 {
        match self {
            Orientation::Inverted => 1.0,
            Orientation::Hanging => -1.0,
        }
    }

    /// The name the CLI and JSON use (`inverted`, `hanging`).
    pub fn as_str(self) -> &'static str {
        match self {
            Orientation::Inverted => "inverted",
            Orientation::Hanging => "hanging",
        }
    }
}

impl std::str::FromStr for Orientation {
    type Err = CoreError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "inverted" => Ok(Orientation::Inverted),
            "hanging" => Ok(Orientation::Hanging),
            _ => Err(CoreError::InvalidAnsatz {
                name: s.to_string(),
                reason: "system must be 'inverted' or 'hanging'".into(),
            }),
        }
    }
}

impl std::fmt::Display for Orientation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A point mass on a massless rod of length `l` (m) under gravity `g` (m/s²).
///
/// Construct it with [`Pendulum::new`], which rejects non-positive or non-finite values, so a
/// `Pendulum` in hand always has `ω² = g/l` finite and positive.
///
/// ```
/// use sta_core::{Orientation, Pendulum};
/// let p = Pendulum::new(10.0)?.with_orientation(Orientation::Hanging);
/// assert!((p.omega2() - 0.981).abs() < 1e-15);
/// assert_eq!(p.sigma(), -1.0);
/// assert!(Pendulum::new(-1.0).is_err());
/// # Ok::<(), sta_core::CoreError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Pendulum {
    l: f64,
    g: f64,
    orientation: Orientation,
}

impl Pendulum {
    /// An inverted pendulum of length `l` (m) under standard gravity.
    pub fn new(l: f64) -> Result<Self, CoreError> {
        Ok(Self {
            l: positive("l", l)?,
            g: STANDARD_GRAVITY,
            orientation: Orientation::Inverted,
        })
    }

    /// The same pendulum under gravity `g` (m/s²).
    pub fn with_gravity(self, g: f64) -> Result<Self, CoreError> {
        Ok(Self {
            g: positive("g", g)?,
            ..self
        })
    }

    /// The same pendulum with length `l` (m).
    pub fn with_length(self, l: f64) -> Result<Self, CoreError> {
        Ok(Self {
            l: positive("l", l)?,
            ..self
        })
    }

    /// The same pendulum balanced about another equilibrium.
    pub fn with_orientation(self, orientation: Orientation) -> Self {
        Self {
            orientation,
            ..self
        }
    }

    /// Rod length `l`, m.
    pub fn l(&self) -> f64 {
        self.l
    }

    /// Gravity `g`, m/s².
    pub fn g(&self) -> f64 {
        self.g
    }

    /// Orientation (inverted or hanging).
    pub fn orientation(&self) -> Orientation {
        self.orientation
    }

    /// σ of (T1.1): +1 inverted, −1 hanging.
    pub fn sigma(&self) -> f64 {
        self.orientation.sigma()
    }

    /// `ω² = g/l`, 1/s².
    pub fn omega2(&self) -> f64 {
        self.g / self.l
    }

    /// `ω = √(g/l)`, 1/s.
    pub fn omega(&self) -> f64 {
        self.omega2().sqrt()
    }

    /// Angular acceleration θ'' of the exact model (T1.1) at angle `theta` (rad) under cart
    /// acceleration `accel` (m/s²): `θ'' = (σ g sin θ − x0'' cos θ)/l`.
    #[inline]
    pub fn angular_acceleration(&self, theta: f64, accel: f64) -> f64 {
        self.dynamics().angular_acceleration(theta, accel)
    }

    /// The exact equations with their constants formed once (a simulator's hot path).
    #[inline]
    pub fn dynamics(&self) -> PendulumDynamics {
        let inv_l = 1.0 / self.l;
        PendulumDynamics {
            sg: self.sigma() * self.g,
            inv_l,
            sg_over_l: self.sigma() * self.g * inv_l,
        }
    }
}

/// (T1.1) and (T6.1) of a [`Pendulum`] with σg/l and 1/l formed once and a short-latency sine
/// and cosine ([`crate::trig::sin_cos`]): the pendulum's only statement of its equations, which
/// its [`Plant`] implementation and the simulator's dedicated kernel both call.
///
/// ```
/// use sta_core::Pendulum;
/// let d = Pendulum::new(1.0).unwrap().dynamics(); // inverted by default
/// // at rest upright a cart pushed forward tips the pendulum back
/// assert!(d.angular_acceleration(0.0, 1.0) < 0.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PendulumDynamics {
    /// σ g, m/s².
    sg: f64,
    /// 1/l, 1/m.
    inv_l: f64,
    /// σ g / l, 1/s².
    sg_over_l: f64,
}

impl PendulumDynamics {
    /// θ'' (rad/s²) at `theta` (rad) under the cart acceleration `accel` (m/s²), (T1.1);
    /// `accel / l` is formed off the θ dependency chain.
    #[inline(always)]
    pub fn angular_acceleration(&self, theta: f64, accel: f64) -> f64 {
        let (s, c) = crate::trig::sin_cos(theta);
        self.sg_over_l * s - (accel * self.inv_l) * c
    }

    /// (T6.1): `η'' = (2 sin(η/2)/l)[σ g cos(θ_r + η/2) + u sin(θ_r + η/2)] + R`, with
    /// `R = (σ g sin θ_r − u cos θ_r)/l − θ_r''`: exact differences that vanish with η.
    /// `reference = [θ_r, θ_r', θ_r'']`.
    #[inline(always)]
    pub fn deviation_acceleration(&self, reference: [f64; 3], eta: f64, accel: f64) -> f64 {
        let [tr, _, tr2] = reference;
        let (sm, cm) = crate::trig::sin_cos(tr + 0.5 * eta);
        let diff =
            2.0 * crate::trig::sin_cos(0.5 * eta).0 * self.inv_l * (self.sg * cm + accel * sm);
        diff + self.angular_acceleration(tr, accel) - tr2
    }
}

/// The single pendulum as a [`Plant`]: `y = α` (T2.1), `x0'' = σω²α − α''`, `θ = α/l` (T1.3).
impl Plant for Pendulum {
    fn name(&self) -> String {
        "pendulum".into()
    }

    fn coordinates(&self) -> usize {
        1
    }

    fn flat(&self) -> FlatModel {
        let omega = self.omega();
        FlatModel {
            accel: vec![self.sigma() * self.omega2(), 0.0, -1.0],
            coordinates: vec![vec![1.0 / self.l]],
            modes: vec![match self.orientation {
                Orientation::Inverted => Mode::Unstable { omega },
                Orientation::Hanging => Mode::Oscillatory { omega, zeta: 0.0 },
            }],
            output: "alpha",
        }
    }

    #[inline]
    fn acceleration(&self, q: &[f64], _qd: &[f64], u: f64, qdd: &mut [f64]) {
        qdd[0] = self.angular_acceleration(q[0], u);
    }

    /// (T6.1), by [`PendulumDynamics::deviation_acceleration`].
    #[inline]
    fn deviation_acceleration(
        &self,
        reference: &[[f64; 3]],
        eta: &[f64],
        _eta_dot: &[f64],
        u: f64,
        out: &mut [f64],
    ) {
        out[0] = self
            .dynamics()
            .deviation_acceleration(reference[0], eta[0], u);
    }

    #[inline]
    fn linear_acceleration(&self, q: &[f64], _qd: &[f64], u: f64, qdd: &mut [f64]) {
        qdd[0] = self.sigma() * self.omega2() * q[0] - u / self.l;
    }

    fn fallen(&self, q: &[f64]) -> bool {
        q[0].abs() >= std::f64::consts::FRAC_PI_2
    }

    /// `½ l² θ'² + g l (1 − cos θ)` (T3.1), per kg.
    fn excitation_energy(&self, q: &[f64], qd: &[f64]) -> f64 {
        0.5 * self.l * self.l * qd[0] * qd[0] + self.g * self.l * one_minus_cos(q[0])
    }

    fn excitation_range(&self) -> f64 {
        2.0 * self.g * self.l
    }

    fn with_length_factor(&self, factor: f64) -> Option<Arc<dyn Plant>> {
        self.with_length(self.l * factor)
            .ok()
            .map(|p| Arc::new(p) as Arc<dyn Plant>)
    }

    fn describe(&self) -> String {
        format!(
            "l = {} m, g = {} m/s², {}",
            crate::number_text(self.l),
            crate::number_text(self.g),
            self.orientation
        )
    }

    fn kernel(&self) -> Option<crate::Kernel> {
        Some(crate::Kernel::Pendulum(self.dynamics()))
    }

    fn point_pendulum(&self) -> Option<Pendulum> {
        Some(*self)
    }
}
