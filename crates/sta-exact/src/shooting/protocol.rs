//! The designed motion (`docs/theory.md` (T8.8)): the cart's motion in closed form and the
//! designed angles from the converged trajectory, behind [`CartMotion`].
//!
//! The cart: `x0 = x_lin + x_c`, the linear design's series and its exact integrals plus the
//! correction spline (T8.1) integrated exactly, piece by piece (a cubic in τ per segment, its first and second
//! integrals carried from knot to knot), so `x0(tf) = d` and `x0'(tf) = 0` hold to round-off.
//! The angles: every accepted DOP853 step of a final tight integration of each segment, with
//! `(q, q', q'')` at the step ends, joined by quintic Hermite interpolation (error
//! `O(Δt⁶ q⁽⁶⁾)`, about 1e-12 rad at the steps the tolerance takes).

// Index loops over banded and block structure read as the formulas they implement.
#![allow(clippy::needless_range_loop)]

use std::sync::Arc;

use serde::Serialize;
use sta_core::chebyshev::Chebyshev;
use sta_core::{CartMotion, CartState, Move, Plant};

/// How the iteration ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ShootingStatus {
    /// The defects met their tolerance and the last step was below its tolerance (a KKT point
    /// of the least-energy problem (T8.2)).
    Solved,
    /// The defects met their tolerance (the motion ends at rest) but the least-energy
    /// optimality test did not pass within the iteration budget, or was not attempted (the
    /// robust design (T8.7) takes least-norm Newton steps only).
    Feasible,
}

/// What the design did and what it reached.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ShootingReport {
    /// How the iteration ended.
    pub status: ShootingStatus,
    /// SQP (Newton) iterations, summed over the continuation steps.
    pub newton_iterations: usize,
    /// Continuation steps in `d` (0 when the full move was solved directly).
    pub continuation_steps: usize,
    /// Number of shooting segments `S`.
    pub shooting_segments: usize,
    /// The `2N` end conditions on the design's own integration: `θ_1(tf) … θ_N(tf)`, then
    /// `θ_1'(tf) … θ_N'(tf)` (rad, rad/s).
    pub end_residuals: Vec<f64>,
    /// The robust design's `2N` sensitivity end conditions `∂θ_i/∂ε(tf)`, `∂θ_i'/∂ε(tf)`;
    /// empty when not robust.
    pub robust_residuals: Vec<f64>,
    /// The largest matching defect at the solution (rad or rad/s).
    pub max_defect: f64,
    /// The last least-energy SQP step relative to the input's RMS: how far from the least
    /// `∫ u² dt` the motion may be in its coefficients (the objective is off by about its
    /// square). `None` (absent from JSON) when no least-energy step was taken: the robust
    /// design (T8.7) takes least-norm Newton steps only, and a start already at rest needs
    /// none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub optimality: Option<f64>,
    /// `max_t |θ_i(t)|` per link, degrees.
    pub max_theta_deg: Vec<f64>,
    /// `∫ u² dt`, m²/s³.
    pub objective: f64,
    /// `∫ u_lin² dt` of the linear design it started from, m²/s³.
    pub linear_objective: f64,
    /// The linear design's basis.
    pub linear_basis: String,
    /// Whether the robust variant (T8.7) was solved.
    pub robust: bool,
}

impl ShootingReport {
    /// The largest |θ_i| over all links, degrees.
    pub fn max_abs_theta_deg(&self) -> f64 {
        self.max_theta_deg.iter().fold(0.0, |a, &b| a.max(b))
    }

    /// The largest |end residual| (rad or rad/s).
    pub fn max_end_residual(&self) -> f64 {
        self.end_residuals.iter().fold(0.0, |a, &b| a.max(b.abs()))
    }
}

/// A serialisable summary of a [`ShootingProtocol`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ShootingSummary {
    /// The plant's description.
    pub plant: String,
    /// Displacement, m.
    pub d: f64,
    /// Duration, s.
    pub tf: f64,
    /// The label (`exact-shooting`, `exact-shooting-robust`).
    pub label: String,
    /// The design report.
    pub report: ShootingReport,
}

/// One segment of the correction spline: `u_c = Σ_p a_p τ^p` and its integrals at the knot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct CartPiece {
    pub accel: [f64; 4],
    pub velocity: f64,
    pub position: f64,
}

/// The designed angles: knots `(t, [q, q', q''] per coordinate)` per segment.
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct DenseAngles {
    pub n: usize,
    pub times: Vec<f64>,
    pub values: Vec<f64>,
    /// `ranges[j] = (first, end)` knots of segment `j`.
    pub ranges: Vec<(usize, usize)>,
}

impl DenseAngles {
    fn eval(&self, j: usize, t: f64, out: &mut [[f64; 3]]) {
        let (first, end) = self.ranges[j];
        let times = &self.times[first..end];
        // the interval [times[i], times[i+1]] that holds t
        let i = match times.partition_point(|&x| x <= t) {
            0 => 0,
            p => (p - 1).min(times.len().saturating_sub(2)),
        };
        let (k0, k1) = (first + i, first + i + 1);
        let dt = self.times[k1] - self.times[k0];
        let s = if dt > 0.0 {
            (t - self.times[k0]) / dt
        } else {
            0.0
        };
        let stride = 3 * self.n;
        for (c, o) in out.iter_mut().enumerate().take(self.n) {
            let v0 = &self.values[k0 * stride + 3 * c..k0 * stride + 3 * c + 3];
            let v1 = &self.values[k1 * stride + 3 * c..k1 * stride + 3 * c + 3];
            *o = quintic(v0, v1, dt, s);
        }
    }
}

/// Quintic Hermite interpolation of `(p, p', p'')` between two knots `dt` apart, at `s ∈ [0,
/// 1]`: returns `[p, p', p'']`.
fn quintic(v0: &[f64], v1: &[f64], dt: f64, s: f64) -> [f64; 3] {
    let c0 = v0[0];
    let c1 = dt * v0[1];
    let c2 = 0.5 * dt * dt * v0[2];
    let p = v1[0] - (c0 + c1 + c2);
    let v = dt * v1[1] - (c1 + 2.0 * c2);
    let a = dt * dt * v1[2] - 2.0 * c2;
    let c3 = 10.0 * p - 4.0 * v + 0.5 * a;
    let c4 = -15.0 * p + 7.0 * v - a;
    let c5 = 6.0 * p - 3.0 * v + 0.5 * a;
    let val = c0 + s * (c1 + s * (c2 + s * (c3 + s * (c4 + s * c5))));
    let d1 = c1 + s * (2.0 * c2 + s * (3.0 * c3 + s * (4.0 * c4 + s * 5.0 * c5)));
    let d2 = 2.0 * c2 + s * (6.0 * c3 + s * (12.0 * c4 + s * 20.0 * c5));
    if dt > 0.0 {
        [val, d1 / dt, d2 / (dt * dt)]
    } else {
        [v0[0], v0[1], v0[2]]
    }
}

/// An exact-model design by shooting: the cart's motion, the designed angles and the report.
///
/// ```
/// use sta_core::{CartMotion, Chain, Move, Orientation};
/// use sta_exact::shooting::ShootingDesign;
///
/// let crane = Chain::new(vec![1.0, 1.0], vec![1.0, 1.0])?.with_orientation(Orientation::Hanging);
/// let p = ShootingDesign::new(crane, Move::new(2.0, 3.0)?).solve()?;
/// assert!(p.report().max_end_residual() < 1e-9);
/// assert!((p.cart(3.0).position - 2.0).abs() < 1e-12);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone)]
pub struct ShootingProtocol {
    pub(crate) plant: Arc<dyn Plant>,
    pub(crate) mv: Move,
    /// `[x_lin, x_lin', x_lin'', x_lin''']` (scaled to the move) as series in τ.
    pub(crate) linear: [Chebyshev; 4],
    pub(crate) h: f64,
    pub(crate) pieces: Vec<CartPiece>,
    pub(crate) dense: DenseAngles,
    pub(crate) report: ShootingReport,
    pub(crate) label: String,
    /// Whether the move is between two states other than rest (`docs/theory.md` (T12.11)):
    /// the cart is then the series' own value at the ends, not at rest outside the move.
    pub(crate) between: bool,
}

impl std::fmt::Debug for ShootingProtocol {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ShootingProtocol")
            .field("plant", &self.plant.describe())
            .field("move", &self.mv)
            .field("report", &self.report)
            .finish()
    }
}

impl ShootingProtocol {
    /// The design report.
    pub fn report(&self) -> &ShootingReport {
        &self.report
    }

    /// The move.
    pub fn movement(&self) -> &Move {
        &self.mv
    }

    /// The design plant, shared.
    pub fn design_plant(&self) -> &Arc<dyn Plant> {
        &self.plant
    }

    /// A serialisable summary (plant, move, report).
    pub fn summary(&self) -> ShootingSummary {
        ShootingSummary {
            plant: self.plant.describe(),
            d: self.mv.d(),
            tf: self.mv.tf(),
            label: self.label.clone(),
            report: self.report.clone(),
        }
    }

    /// The correction spline's cubic (`x_c''`) coefficients in τ per segment, m/s².
    pub fn correction_coefficients(&self) -> Vec<[f64; 4]> {
        self.pieces.iter().map(|p| p.accel).collect()
    }

    fn segment(&self, t: f64) -> (usize, f64) {
        let segs = self.pieces.len();
        let j = ((t / self.h).floor().max(0.0) as usize).min(segs - 1);
        (j, (t - j as f64 * self.h) / self.h)
    }

    fn correction(&self, t: f64) -> CartState {
        let (j, tau) = self.segment(t);
        let p = &self.pieces[j];
        let a = p.accel;
        let h = self.h;
        let acc = a[0] + tau * (a[1] + tau * (a[2] + tau * a[3]));
        let jerk = (a[1] + tau * (2.0 * a[2] + tau * 3.0 * a[3])) / h;
        let vel = p.velocity
            + h * tau * (a[0] + tau * (a[1] / 2.0 + tau * (a[2] / 3.0 + tau * a[3] / 4.0)));
        let pos = p.position
            + p.velocity * h * tau
            + h * h
                * tau
                * tau
                * (a[0] / 2.0 + tau * (a[1] / 6.0 + tau * (a[2] / 12.0 + tau * a[3] / 20.0)));
        CartState {
            position: pos,
            velocity: vel,
            acceleration: acc,
            jerk,
        }
    }
}

/// The correction spline's pieces from the coefficients `c` (T8.1).
pub(crate) fn cart_pieces(c: &[f64], segments: usize, h: f64) -> Vec<CartPiece> {
    use super::segments::HERMITE_POWERS;
    let mut pieces = Vec::with_capacity(segments);
    let (mut vel, mut pos) = (0.0, 0.0);
    for j in 0..segments {
        let mut accel = [0.0; 4];
        for (k, powers) in HERMITE_POWERS.iter().enumerate() {
            for p in 0..4 {
                accel[p] += c[2 * j + k] * powers[p];
            }
        }
        pieces.push(CartPiece {
            accel,
            velocity: vel,
            position: pos,
        });
        let a = accel;
        let dv = h * (a[0] + a[1] / 2.0 + a[2] / 3.0 + a[3] / 4.0);
        let dx = vel * h + h * h * (a[0] / 2.0 + a[1] / 6.0 + a[2] / 12.0 + a[3] / 20.0);
        vel += dv;
        pos += dx;
    }
    pieces
}

impl CartMotion for ShootingProtocol {
    fn duration(&self) -> f64 {
        self.mv.tf()
    }

    fn cart(&self, t: f64) -> CartState {
        let tf = self.mv.tf();
        if t <= 0.0 && !self.between {
            return CartState::default();
        }
        let tau = (t / tf).clamp(0.0, 1.0);
        let lin = CartState {
            position: self.linear[0].eval(tau),
            velocity: self.linear[1].eval(tau),
            acceleration: self.linear[2].eval(tau),
            jerk: self.linear[3].eval(tau),
        };
        let cor = self.correction(t.clamp(0.0, tf));
        let position = lin.position + cor.position;
        if self.between && (t <= 0.0 || t >= tf) {
            // the boundary's state: a start or an arrival that moves keeps its velocity
            return CartState {
                position,
                velocity: lin.velocity + cor.velocity,
                acceleration: lin.acceleration + cor.acceleration,
                jerk: 0.0,
            };
        }
        if t >= tf {
            return CartState {
                position,
                ..Default::default()
            };
        }
        CartState {
            position,
            velocity: lin.velocity + cor.velocity,
            acceleration: lin.acceleration + cor.acceleration,
            jerk: lin.jerk + cor.jerk,
        }
    }

    #[inline]
    fn acceleration(&self, t: f64) -> f64 {
        if t <= 0.0 || t >= self.mv.tf() {
            return if self.between {
                self.cart(t).acceleration
            } else {
                0.0
            };
        }
        let (j, tau) = self.segment(t);
        let a = self.pieces[j].accel;
        self.linear[2].eval(t / self.mv.tf()) + a[0] + tau * (a[1] + tau * (a[2] + tau * a[3]))
    }

    fn reference(&self, t: f64, out: &mut [[f64; 3]]) {
        let n = self.dense.n.min(out.len());
        if t <= 0.0 || t > self.mv.tf() || self.dense.ranges.is_empty() {
            out[..n].fill([0.0; 3]);
            return;
        }
        let (j, _) = self.segment(t);
        self.dense.eval(j, t, &mut out[..n]);
    }

    /// The designed angles are the exact model's response (to the design's tolerance).
    fn reference_is_exact(&self) -> bool {
        true
    }

    /// The designed angles are quintic Hermite pieces between the steps of an integration.
    fn reference_is_sampled(&self) -> bool {
        true
    }

    fn plant(&self) -> &dyn Plant {
        &*self.plant
    }

    fn label(&self) -> String {
        self.label.clone()
    }
}

impl Serialize for ShootingProtocol {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.summary().serialize(s)
    }
}
