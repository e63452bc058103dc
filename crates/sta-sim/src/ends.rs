//! The states a run starts from and is judged against (`docs/theory.md` §12.1, (T12.8)–(T12.9)):
//! a move that starts swinging starts the exact and the linear model at the boundary's start
//! angles and rates, and its end is measured against the boundary's end state — each link's
//! angle and rate and the cart's position, velocity and acceleration at tf — instead of rest.

use serde::Serialize;
use sta_core::{Boundary, CartMotion, MAX_COORDINATES};

use crate::error::SimError;

/// A run's start and end states in the fixed-size form the simulator carries (so that a
/// [`Simulator`](crate::Simulator) stays `Copy`): rad and rad/s per coordinate, cart in m, m/s,
/// m/s².
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Ends {
    /// Whether a boundary was given (a rest-to-rest run reports no end-state error).
    pub given: bool,
    pub q0: [f64; MAX_COORDINATES],
    pub qd0: [f64; MAX_COORDINATES],
    pub q1: [f64; MAX_COORDINATES],
    pub qd1: [f64; MAX_COORDINATES],
    /// The cart's end position, velocity and acceleration.
    pub cart1: [f64; 3],
}

impl Default for Ends {
    fn default() -> Self {
        Self {
            given: false,
            q0: [0.0; MAX_COORDINATES],
            qd0: [0.0; MAX_COORDINATES],
            q1: [0.0; MAX_COORDINATES],
            qd1: [0.0; MAX_COORDINATES],
            cart1: [0.0; 3],
        }
    }
}

impl Ends {
    /// The fixed-size form of `boundary`; an error when a state has more links than the
    /// simulator holds or a value is not finite.
    pub fn of(boundary: &Boundary) -> Result<Self, SimError> {
        boundary
            .validate(MAX_COORDINATES)
            .map_err(|_| SimError::InvalidInput {
                name: "boundary",
                value: MAX_COORDINATES as f64,
                reason: "needs finite values and at most one angle and rate per coordinate",
            })?;
        let mut e = Self {
            given: true,
            cart1: [boundary.end.x, boundary.end.v, boundary.end.a],
            ..Self::default()
        };
        for i in 0..MAX_COORDINATES {
            e.q0[i] = boundary.start.theta(i);
            e.qd0[i] = boundary.start.omega(i);
            e.q1[i] = boundary.end.theta(i);
            e.qd1[i] = boundary.end.omega(i);
        }
        Ok(e)
    }

    /// Whether a state has more nonzero links than a plant of `n` coordinates.
    pub fn fits(&self, n: usize) -> bool {
        let n = n.min(MAX_COORDINATES);
        [&self.q0, &self.qd0, &self.q1, &self.qd1]
            .iter()
            .all(|a| a[n..].iter().all(|&v| v == 0.0))
    }

    /// The final state's deviation from the end state (T12.9): the state Θ and the
    /// excitation are measured of.
    pub fn relative(
        &self,
        q: &[f64],
        qd: &[f64],
    ) -> ([f64; MAX_COORDINATES], [f64; MAX_COORDINATES]) {
        let (mut dq, mut dqd) = ([0.0; MAX_COORDINATES], [0.0; MAX_COORDINATES]);
        for i in 0..q.len().min(MAX_COORDINATES) {
            dq[i] = q[i] - self.q1[i];
            dqd[i] = qd[i] - self.qd1[i];
        }
        (dq, dqd)
    }

    /// The end-state error of a run that ended at `(q, qd)` under `motion`, when a boundary
    /// was given.
    pub fn error(
        &self,
        motion: &(impl CartMotion + ?Sized),
        q: &[f64],
        qd: &[f64],
    ) -> Option<EndStateError> {
        if !self.given {
            return None;
        }
        let (dq, dqd) = self.relative(q, qd);
        let n = q.len().min(MAX_COORDINATES);
        let tf = motion.duration();
        // the motion's own value just before tf: after it the cart holds (or cruises)
        let cart = motion.cart(f64::from_bits(tf.to_bits() - 1));
        Some(EndStateError {
            theta_rad: dq[..n].iter().map(|v| v.abs()).collect(),
            theta_dot_rad_s: dqd[..n].iter().map(|v| v.abs()).collect(),
            cart_position_m: (cart.position - self.cart1[0]).abs(),
            cart_velocity_m_s: (cart.velocity - self.cart1[1]).abs(),
            cart_acceleration_m_s2: (cart.acceleration - self.cart1[2]).abs(),
        })
    }
}

/// How far a run ended from the boundary's end state (`docs/theory.md` (T12.9)): per link
/// `|θ_i(tf) − θ_i,end|` and `|θ_i'(tf) − ω_i,end|`, and the cart's `|x0(tf) − x_end|`,
/// `|x0'(tf) − v_end|`, `|x0''(tf) − a_end|` (the cart's from the motion itself).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EndStateError {
    /// Per link, `|θ_i(tf) − θ_i,end|`, rad.
    pub theta_rad: Vec<f64>,
    /// Per link, `|θ_i'(tf) − ω_i,end|`, rad/s.
    pub theta_dot_rad_s: Vec<f64>,
    /// `|x0(tf) − x_end|`, m.
    pub cart_position_m: f64,
    /// `|x0'(tf) − v_end|`, m/s.
    pub cart_velocity_m_s: f64,
    /// `|x0''(tf) − a_end|`, m/s².
    pub cart_acceleration_m_s2: f64,
}

impl EndStateError {
    /// The largest link error, angle or rate (rad, rad/s).
    pub fn max_link(&self) -> f64 {
        self.theta_rad
            .iter()
            .chain(&self.theta_dot_rad_s)
            .fold(0.0, |m, v| m.max(*v))
    }
}
