//! Hoisting during the move: the rope's length l(t) is a second input, prescribed by a
//! [`HoistProfile`], and the trolley's motion follows from the load's path taken as the flat
//! output (`docs/theory.md` §11.1, (T11.1)–(T11.12)).
//!
//! With the load's horizontal position `x_L = x0 + l θ`, the linear model
//! `l θ'' + 2 l' θ' + g θ = −x0''` (T11.2) becomes `x_L'' = −(g − l'') θ`, so any load path gives
//! the trolley `x0 = x_L + l x_L'' / (g − l'')` (T11.4): linear in the path, with coefficients
//! that vary in time through l. Rest at both ends asks `x_L^(k) = 0`, k = 1..4, at both ends
//! and `x_L(0) = 0`, `x_L(tf) = d` (T11.5), whose unique degree-9 polynomial is `d·a1(τ)` (T11.6)
//! — at constant length the hanging degree-7 design of §2, as (T11.7) shows.

use thiserror::Error;

use crate::channel::{Channel, MultiChannelMotion};
use crate::error::CoreError;
use crate::motion::{CartMotion, CartState};
use crate::movement::Move;
use crate::pendulum::{Orientation, Pendulum};
use crate::plant::Plant;

/// Why a hoist profile or a hoisting move is refused.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum HoistError {
    /// A parameter out of its domain.
    #[error("invalid {name} = {value}: {reason}")]
    InvalidInput {
        /// The parameter as the user spells it.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// Why.
        reason: &'static str,
    },
    /// The profile's rope acceleration reaches g somewhere: the rope would go slack (T11.9).
    #[error(
        "the hoist profile makes the rope slack: peak l'' = {peak:.6} m/s^2 reaches g = {g} m/s^2 \
         (hoist over a longer interval or a smaller change of length)"
    )]
    Slack {
        /// max l'', m/s².
        peak: f64,
        /// Gravity, m/s².
        g: f64,
    },
    /// The profile breaks a limit of the hoist.
    #[error(
        "the hoist profile breaks --hoist-{limit}: its peak is {peak:.6} {unit} > {max} {unit} \
         (hoist over a longer interval)"
    )]
    Limit {
        /// `v-max` or `a-max`.
        limit: &'static str,
        /// The profile's peak.
        peak: f64,
        /// The limit.
        max: f64,
        /// Unit of both.
        unit: &'static str,
    },
    /// The move itself is invalid.
    #[error(transparent)]
    Core(#[from] CoreError),
}

impl HoistError {
    /// What kind of failure this is: a slack rope or a broken hoist limit is certified
    /// infeasible at this move's duration (a search over tf goes on past it), a value out of
    /// its domain is the input's.
    pub fn verdict(&self) -> crate::Verdict {
        match self {
            HoistError::Core(e) => e.verdict(),
            HoistError::Slack { .. } | HoistError::Limit { .. } => crate::Verdict::Infeasible,
            HoistError::InvalidInput { .. } => crate::Verdict::Input,
        }
    }
}

/// Coefficients of the degree-7 rest-to-rest step `s(u) = 35u⁴ − 84u⁵ + 70u⁶ − 20u⁷` (T11.8).
const STEP: [f64; 8] = [0.0, 0.0, 0.0, 0.0, 35.0, -84.0, 70.0, -20.0];
/// Coefficients of `a1(τ) = 126τ⁵ − 420τ⁶ + 540τ⁷ − 315τ⁸ + 70τ⁹` (T11.6).
const LOAD_PATH: [f64; 10] = [0.0, 0.0, 0.0, 0.0, 0.0, 126.0, -420.0, 540.0, -315.0, 70.0];
/// max |s'| = 35/16, at u = 1/2 (T11.10).
const STEP_PEAK_RATE: f64 = 35.0 / 16.0;

/// max |s''| = 420 / (25 √5), at u = 1/2 ± 1/√20 (T11.10).
fn step_peak_acceleration() -> f64 {
    420.0 / (25.0 * 5f64.sqrt())
}

/// Degrees below which the falling factorials `i!/(i−k)!` are tabulated.
const TABULATED: usize = 16;

/// `FALLING[i][k] = i!/(i−k)!` (0 for k > i): exact integers (15! < 2⁵³), so the table gives
/// the very values a product computed at each call would.
const FALLING: [[f64; TABULATED]; TABULATED] = {
    let mut t = [[0.0; TABULATED]; TABULATED];
    let mut i = 0;
    while i < TABULATED {
        let (mut k, mut f) = (0, 1u64);
        while k <= i {
            t[i][k] = f as f64;
            f *= (i - k) as u64;
            k += 1;
        }
        i += 1;
    }
    t
};

/// The value and the derivatives `out[k] = p^(k)(u)` of the polynomial `Σ c_i u^i`
/// (monomial coefficients, lowest degree first).
pub fn polynomial_derivatives(c: &[f64], u: f64, out: &mut [f64]) {
    for (k, o) in out.iter_mut().enumerate() {
        // Horner on the k-th derivative's coefficients i!/(i−k)! c_i; the simulators call
        // this at every right-hand side, so the factorials come from the table
        let mut acc = 0.0;
        for i in (k..c.len()).rev() {
            let falling: f64 = if i < TABULATED {
                FALLING[i][k]
            } else {
                ((i - k + 1)..=i).map(|j| j as f64).product()
            };
            acc = acc * u + falling * c[i];
        }
        *o = acc;
    }
}

/// The rope's length: `l0` until `start`, the degree-7 step to `l1` over `[start, end]` (T11.8),
/// `l1` after; starts and ends at rest, so the trolley's rest conditions are unchanged.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HoistProfile {
    l0: f64,
    l1: f64,
    start: f64,
    end: f64,
}

/// The hoist's peaks over its profile (T11.10).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HoistPeaks {
    /// max |l'|, m/s.
    pub velocity: f64,
    /// max |l''|, m/s² (also the largest l'' itself: the step is antisymmetric in l'').
    pub acceleration: f64,
}

impl HoistProfile {
    /// A change of length from `l0` to `l1` (m, both > 0) over `[start, end]` (s,
    /// `0 ≤ start < end`).
    pub fn new(l0: f64, l1: f64, start: f64, end: f64) -> Result<Self, HoistError> {
        let positive = |name, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(HoistError::InvalidInput {
                    name,
                    value: v,
                    reason: "a rope length must be positive and finite",
                })
            }
        };
        positive("l", l0)?;
        positive("l-final", l1)?;
        if !(start.is_finite() && start >= 0.0) {
            return Err(HoistError::InvalidInput {
                name: "hoist-start",
                value: start,
                reason: "must be finite and at least 0 s",
            });
        }
        if !(end.is_finite() && end > start) {
            return Err(HoistError::InvalidInput {
                name: "hoist-end",
                value: end,
                reason: "must be finite and after --hoist-start",
            });
        }
        Ok(Self { l0, l1, start, end })
    }

    /// The length at the start, m.
    pub fn initial(&self) -> f64 {
        self.l0
    }

    /// The length at the end, m.
    pub fn final_length(&self) -> f64 {
        self.l1
    }

    /// Start and end of the hoisting, s.
    pub fn interval(&self) -> (f64, f64) {
        (self.start, self.end)
    }

    /// Whether the length changes at all.
    pub fn is_constant(&self) -> bool {
        self.l0 == self.l1
    }

    /// `out[k] = l^(k)(t)` (m/s^k) for k = 0..out.len() (at most 8).
    pub fn derivatives(&self, t: f64, out: &mut [f64]) {
        let span = self.end - self.start;
        let u = ((t - self.start) / span).clamp(0.0, 1.0);
        if t <= self.start || t >= self.end {
            out.iter_mut().for_each(|o| *o = 0.0);
            out[0] = if t <= self.start { self.l0 } else { self.l1 };
            return;
        }
        polynomial_derivatives(&STEP, u, out);
        let delta = self.l1 - self.l0;
        let mut scale = delta;
        for (k, o) in out.iter_mut().enumerate() {
            *o *= scale;
            if k == 0 {
                *o += self.l0;
            }
            scale /= span;
        }
    }

    /// The rope as a channel: l, l', l'', l''' (m, m/s, m/s², m/s³).
    pub fn state(&self, t: f64) -> CartState {
        let mut l = [0.0; 4];
        self.derivatives(t, &mut l);
        CartState {
            position: l[0],
            velocity: l[1],
            acceleration: l[2],
            jerk: l[3],
        }
    }

    /// The profile's peaks, in closed form (T11.10).
    pub fn peaks(&self) -> HoistPeaks {
        let (delta, span) = ((self.l1 - self.l0).abs(), self.end - self.start);
        HoistPeaks {
            velocity: delta * STEP_PEAK_RATE / span,
            acceleration: delta * step_peak_acceleration() / (span * span),
        }
    }

    /// Refuses a profile that makes the rope slack (`l'' ≥ g` somewhere, (T11.9)) or breaks
    /// the hoist's limits `|l'| ≤ v_max` (m/s), `|l''| ≤ a_max` (m/s²).
    pub fn check(&self, g: f64, v_max: Option<f64>, a_max: Option<f64>) -> Result<(), HoistError> {
        let peaks = self.peaks();
        if peaks.acceleration >= g {
            return Err(HoistError::Slack {
                peak: peaks.acceleration,
                g,
            });
        }
        for (limit, max, peak, unit) in [
            ("v-max", v_max, peaks.velocity, "m/s"),
            ("a-max", a_max, peaks.acceleration, "m/s^2"),
        ] {
            let Some(max) = max else { continue };
            if !(max.is_finite() && max > 0.0) {
                return Err(HoistError::InvalidInput {
                    name: if limit == "v-max" {
                        "hoist-v-max"
                    } else {
                        "hoist-a-max"
                    },
                    value: max,
                    reason: "a limit must be positive and finite",
                });
            }
            if peak > max {
                return Err(HoistError::Limit {
                    limit,
                    peak,
                    max,
                    unit,
                });
            }
        }
        Ok(())
    }
}

/// A truncated Taylor jet `[f, f', f'', f''']` in time.
type Jet = [f64; 4];

fn jet_mul(a: Jet, b: Jet) -> Jet {
    [
        a[0] * b[0],
        a[1] * b[0] + a[0] * b[1],
        a[2] * b[0] + 2.0 * a[1] * b[1] + a[0] * b[2],
        a[3] * b[0] + 3.0 * a[2] * b[1] + 3.0 * a[1] * b[2] + a[0] * b[3],
    ]
}

fn jet_recip(h: Jet) -> Jet {
    let r = 1.0 / h[0];
    let (r2, r3) = (r * r, r * r * r);
    [
        r,
        -h[1] * r2,
        -h[2] * r2 + 2.0 * h[1] * h[1] * r3,
        -h[3] * r2 + 6.0 * h[1] * h[2] * r3 - 6.0 * h[1] * h[1] * h[1] * r3 * r,
    ]
}

/// A hoisting move: the load's path `x_L = d·a1(t/tf)` (T11.6) with the rope's length given by a
/// [`HoistProfile`], and the trolley's motion it implies (T11.4). As a [`CartMotion`] it is the
/// trolley's channel; as a [`MultiChannelMotion`] the trolley's and the rope's.
#[derive(Debug, Clone)]
pub struct HoistMove {
    mv: Move,
    rope: HoistProfile,
    g: f64,
    plant: Pendulum,
    /// The ansatz's part of the load path (T11.21), added to `d·a1`; `None` for `d·a1` alone.
    shape: Option<std::sync::Arc<path::PathShape>>,
}

impl HoistMove {
    /// The move of `mv` with the rope following `rope` under gravity `g` (m/s²): the hanging
    /// load on the rope; the profile is checked for slack (T11.9) and must end by `tf`.
    pub fn new(mv: Move, rope: HoistProfile, g: f64) -> Result<Self, HoistError> {
        let plant = Pendulum::new(rope.l0)?
            .with_gravity(g)?
            .with_orientation(Orientation::Hanging);
        if rope.end > mv.tf() * (1.0 + 1e-12) {
            return Err(HoistError::InvalidInput {
                name: "hoist-end",
                value: rope.end,
                reason: "the hoisting must end by tf",
            });
        }
        rope.check(g, None, None)?;
        Ok(Self {
            mv,
            rope,
            g,
            plant,
            shape: None,
        })
    }

    /// The move (d, tf).
    pub fn movement(&self) -> Move {
        self.mv
    }

    /// The rope's profile.
    pub fn rope(&self) -> &HoistProfile {
        &self.rope
    }

    /// Gravity, m/s².
    pub fn g(&self) -> f64 {
        self.g
    }

    /// The load's path in powers of τ = t/tf, m: `d·a1(τ)` (T11.6), plus a shaped path's y
    /// (T11.21) when its ansatz has a faithful monomial form; `None` when it has not.
    pub fn load_path_monomials(&self) -> Option<Vec<f64>> {
        let mut a: Vec<f64> = LOAD_PATH.iter().map(|c| c * self.mv.d()).collect();
        if let Some((ansatz, c)) = self.shape() {
            let y = ansatz.monomial_coefficients(c)?;
            a.resize(a.len().max(y.len()), 0.0);
            a.iter_mut().zip(&y).for_each(|(a, y)| *a += y);
        }
        Some(a)
    }

    /// `out[k] = x_L^(k)(t)` (m/s^k) of the load's path, k < out.len() ≤ 10.
    pub fn load_path(&self, t: f64, out: &mut [f64]) {
        let tf = self.mv.tf();
        let tau = (t / tf).clamp(0.0, 1.0);
        polynomial_derivatives(&LOAD_PATH, tau, out);
        let mut scale = self.mv.d();
        for o in out.iter_mut() {
            *o *= scale;
            scale /= tf;
        }
        self.add_shape(tau, out);
    }

    /// The jets of `x_L''` and of `1/(g − l'')` at `t`, with the rope's and the path's
    /// derivatives, from the first `orders` (5 or 6) derivatives of both: 5 give the jets'
    /// first three entries (all the angle and the acceleration need, on the simulators' hot
    /// path), 6 the fourth too; the entries computed are the same either way.
    fn jets(&self, t: f64, orders: usize) -> (Jet, Jet, Jet, [f64; 6]) {
        let mut xl = [0.0; 6];
        self.load_path(t, &mut xl[..orders]);
        let mut l = [0.0; 6];
        self.rope.derivatives(t, &mut l[..orders]);
        let a: Jet = [xl[2], xl[3], xl[4], xl[5]];
        let w = jet_recip([self.g - l[2], -l[3], -l[4], -l[5]]);
        (a, w, [l[0], l[1], l[2], l[3]], xl)
    }

    /// The designed angle on the linear model, `θ = −x_L''/(g − l'')` (T11.3), with its first
    /// two derivatives (rad, rad/s, rad/s²).
    pub fn designed_angle(&self, t: f64) -> [f64; 3] {
        let th = self.angle_jet(t, 5);
        [th[0], th[1], th[2]]
    }

    /// [`designed_angle`](Self::designed_angle) with its third derivative (rad/s³).
    pub fn designed_angle_jet(&self, t: f64) -> [f64; 4] {
        self.angle_jet(t, 6)
    }

    /// The angle's jet from `orders` derivatives of the path and the rope ([`Self::jets`]).
    fn angle_jet(&self, t: f64, orders: usize) -> [f64; 4] {
        if t <= 0.0 || t >= self.mv.tf() {
            return [0.0; 4];
        }
        let (a, w, _, _) = self.jets(t, orders);
        let th = jet_mul(a, w);
        [-th[0], -th[1], -th[2], -th[3]]
    }
}

impl CartMotion for HoistMove {
    fn duration(&self) -> f64 {
        self.mv.tf()
    }

    fn cart(&self, t: f64) -> CartState {
        if t <= 0.0 {
            return CartState::default();
        }
        if t >= self.mv.tf() {
            return CartState {
                position: self.mv.d(),
                ..CartState::default()
            };
        }
        let (a, w, l, xl) = self.jets(t, 6);
        let p = jet_mul(jet_mul(l, a), w);
        CartState {
            position: xl[0] + p[0],
            velocity: xl[1] + p[1],
            acceleration: xl[2] + p[2],
            jerk: xl[3] + p[3],
        }
    }

    /// [`cart`](CartMotion::cart)'s acceleration to the bit, from one derivative fewer.
    fn acceleration(&self, t: f64) -> f64 {
        if t <= 0.0 || t >= self.mv.tf() {
            return 0.0;
        }
        let (a, w, l, xl) = self.jets(t, 5);
        xl[2] + jet_mul(jet_mul(l, a), w)[2]
    }

    fn reference(&self, t: f64, out: &mut [[f64; 3]]) {
        out[0] = self.designed_angle(t);
    }

    /// The angle and the acceleration from one evaluation of the jets.
    fn reference_and_acceleration(&self, t: f64, out: &mut [[f64; 3]]) -> f64 {
        if t <= 0.0 || t >= self.mv.tf() {
            out[0] = [0.0; 3];
            return 0.0;
        }
        let (a, w, l, xl) = self.jets(t, 5);
        let th = jet_mul(a, w);
        out[0] = [-th[0], -th[1], -th[2]];
        xl[2] + jet_mul(jet_mul(l, a), w)[2]
    }

    /// The hanging pendulum at the rope's initial length (the length is the rope's channel).
    fn plant(&self) -> &dyn Plant {
        &self.plant
    }

    fn rope(&self) -> Option<&HoistProfile> {
        Some(&self.rope)
    }

    fn label(&self) -> String {
        match self.shape() {
            Some((ansatz, _)) => format!("hoist {}", ansatz.name()),
            None => "hoist".into(),
        }
    }
}

impl MultiChannelMotion for HoistMove {
    fn channels(&self) -> &[Channel] {
        &[Channel::CartX, Channel::RopeLength]
    }

    fn duration(&self) -> f64 {
        self.mv.tf()
    }

    fn channel(&self, channel: Channel, t: f64) -> Option<CartState> {
        match channel {
            Channel::CartX => Some(self.cart(t)),
            Channel::RopeLength => Some(self.rope.state(t)),
            Channel::CartY => None,
        }
    }
}

mod path;
#[cfg(test)]
mod tests;
