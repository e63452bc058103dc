//! True peaks on the fine check grid (`docs/theory.md` (T4.5)–(T4.6), coordinates by (T7.5)).
//!
//! The optimisation imposes its bounds on a grid; what the finished motion really does is
//! measured here on a grid at least ten times finer, through the protocol's own evaluation
//! (monomials by Horner's rule, or the Chebyshev series `sta_core::Protocol` fits for other
//! smooth bases, or the basis point by point): the cart, the output `y` and every coordinate
//! of the plant.

use serde::Serialize;
use sta_core::motion::{refined_max, refined_peak};
use sta_core::{CartMotion, Protocol};

/// The true figures of a design, measured on the check grid with parabolic refinement of
/// each peak.
#[derive(Debug, Clone, PartialEq, Serialize)]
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
    /// max |y| of the designed output (α in m for the single pendulum, z in m/s² for a chain).
    pub peak_output: f64,
    /// max |q_i| of every coordinate of the linear model (T7.5), cart outward (α/l for the
    /// single pendulum, the link angles in rad for a chain).
    pub peak_coordinates: Vec<f64>,
    /// The largest angle `asin(max|q_i|)` over the links, degrees — the quantity a θ-max limit
    /// bounds; `None` when some |q_i| reaches 1.
    pub peak_theta_deg: Option<f64>,
    /// max |F| of the force on the cart on the linear force model (T10.21), N; only for a
    /// plant whose cart has a mass.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub peak_force_n: Option<f64>,
    /// Points of the check grid.
    pub points: usize,
}

/// Samples of the cart, the output and the coordinates on an even grid of `[0, 1]`.
pub(crate) struct Samples {
    pub taus: Vec<f64>,
    /// `[quantity][point]`: position, velocity, acceleration, jerk.
    pub cart: [Vec<f64>; 4],
    /// `y(τ)`.
    pub output: Vec<f64>,
    /// `[coordinate][point]`: `q_i`.
    pub coordinates: Vec<Vec<f64>>,
    /// `F(τ)` on the linear force model (T10.21), N; empty without a cart mass.
    pub force: Vec<f64>,
}

impl Samples {
    /// Samples `protocol` at `points` evenly spaced τ. The end samples are taken just inside
    /// [0, tf], so that a quantity that steps at an end (poly7's jerk) counts with its
    /// one-sided value, not the rest outside.
    pub(crate) fn take(protocol: &Protocol, points: usize) -> Self {
        Self::of_motion(
            protocol,
            &|tau| protocol.output(tau, 0),
            protocol.plant().cart_force_model(),
            points,
        )
    }

    /// Samples any cart `motion` at `points` evenly spaced τ as [`Self::take`] does, with its
    /// designed output `output(τ)` and the force of `model` when given.
    pub(crate) fn of_motion(
        motion: &dyn CartMotion,
        output_of: &dyn Fn(f64) -> f64,
        model: Option<sta_core::CartForceModel>,
        points: usize,
    ) -> Self {
        let points = points.max(3);
        let tf = motion.duration();
        let inside = 1e-12;
        let n = motion.plant().coordinates();
        let taus: Vec<f64> = (0..points)
            .map(|i| i as f64 / (points - 1) as f64)
            .collect();
        let mut cart: [Vec<f64>; 4] = Default::default();
        cart.iter_mut().for_each(|v| v.reserve(points));
        let mut output = Vec::with_capacity(points);
        let mut coordinates = vec![Vec::with_capacity(points); n];
        let mut r = vec![[0.0; 3]; n];
        let mut force = Vec::with_capacity(if model.is_some() { points } else { 0 });
        for &tau in &taus {
            let tau_in = tau.clamp(inside, 1.0 - inside);
            let c = motion.cart(tau_in * tf);
            for (v, x) in cart
                .iter_mut()
                .zip([c.position, c.velocity, c.acceleration, c.jerk])
            {
                v.push(x);
            }
            output.push(output_of(tau_in));
            motion.reference(tau_in * tf, &mut r);
            for (v, q) in coordinates.iter_mut().zip(&r) {
                v.push(q[0]);
            }
            if let Some(m) = &model {
                let chain: f64 = m.coupling.iter().zip(&r).map(|(h, q)| h * q[2]).sum();
                force.push(m.mass * c.acceleration + m.friction * c.velocity + chain);
            }
        }
        Self {
            taus,
            cart,
            output,
            coordinates,
            force,
        }
    }

    pub(crate) fn peaks(&self) -> Peaks {
        let neg: Vec<f64> = self.cart[0].iter().map(|v| -v).collect();
        let peak_coordinates: Vec<f64> = self.coordinates.iter().map(|q| refined_peak(q)).collect();
        let top = peak_coordinates.iter().copied().fold(0.0, f64::max);
        Peaks {
            peak_velocity: refined_peak(&self.cart[1]),
            peak_acceleration: refined_peak(&self.cart[2]),
            peak_jerk: refined_peak(&self.cart[3]),
            min_position: -refined_max(&neg),
            max_position: refined_max(&self.cart[0]),
            peak_output: refined_peak(&self.output),
            peak_theta_deg: (top < 1.0).then(|| top.asin().to_degrees()),
            peak_coordinates,
            peak_force_n: (!self.force.is_empty()).then(|| refined_peak(&self.force)),
            points: self.taus.len(),
        }
    }
}
