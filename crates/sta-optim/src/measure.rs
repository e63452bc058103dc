//! True peaks on the fine check grid (`docs/theory.md` (T4.5)–(T4.6)).
//!
//! The optimisation imposes its bounds on a grid; what the cart really does is measured here
//! on a grid at least ten times finer, through the protocol's own evaluation (monomials by
//! Horner's rule, or the Chebyshev series `sta_core::Protocol` fits for other smooth bases, or
//! the basis point by point).

use serde::Serialize;
use sta_core::motion::{refined_max, refined_peak};
use sta_core::{CartMotion, Protocol};

/// The true figures of a design, measured on the check grid with parabolic refinement of
/// each peak.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Peaks {
    /// max |x0'|, m/s.
    pub peak_velocity: f64,
    /// max |x0''|, m/s².
    pub peak_acceleration: f64,
    /// max |x0'''|, m/s³.
    pub peak_jerk: f64,
    /// min x0, m.
    pub min_position: f64,
    /// max x0, m.
    pub max_position: f64,
    /// max |α|, m.
    pub peak_alpha: f64,
    /// max |θ| of the linear model, `asin(max|α|/l)` in degrees; `None` when |α| reaches `l`.
    pub peak_theta_deg: Option<f64>,
    /// Points of the check grid.
    pub points: usize,
}

/// Samples of the five quantities on an even grid of `[0, 1]`.
pub(crate) struct Samples {
    pub taus: Vec<f64>,
    /// `[quantity][point]`: position, velocity, acceleration, jerk, α.
    pub values: [Vec<f64>; 5],
}

impl Samples {
    /// Samples `protocol` at `points` evenly spaced τ. The end samples are taken just inside
    /// [0, tf], so that a quantity that steps at an end (poly7's jerk) counts with its
    /// one-sided value, not the rest outside.
    pub(crate) fn take(protocol: &Protocol, points: usize) -> Self {
        let points = points.max(3);
        let tf = protocol.duration();
        let inside = 1e-12;
        let taus: Vec<f64> = (0..points)
            .map(|i| i as f64 / (points - 1) as f64)
            .collect();
        let mut values: [Vec<f64>; 5] = Default::default();
        for v in values.iter_mut() {
            v.reserve(points);
        }
        for &tau in &taus {
            let tau_in = tau.clamp(inside, 1.0 - inside);
            let c = protocol.cart(tau_in * tf);
            let q = [
                c.position,
                c.velocity,
                c.acceleration,
                c.jerk,
                protocol.alpha(tau_in, 0),
            ];
            for (v, x) in values.iter_mut().zip(q) {
                v.push(x);
            }
        }
        Self { taus, values }
    }

    pub(crate) fn peaks(&self, l: f64) -> Peaks {
        let neg: Vec<f64> = self.values[0].iter().map(|v| -v).collect();
        let peak_alpha = refined_peak(&self.values[4]);
        Peaks {
            peak_velocity: refined_peak(&self.values[1]),
            peak_acceleration: refined_peak(&self.values[2]),
            peak_jerk: refined_peak(&self.values[3]),
            min_position: -refined_max(&neg),
            max_position: refined_max(&self.values[0]),
            peak_alpha,
            peak_theta_deg: (peak_alpha < l).then(|| (peak_alpha / l).asin().to_degrees()),
            points: self.taus.len(),
        }
    }
}
