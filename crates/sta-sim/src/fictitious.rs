//! The fictitious angle Θ: the final excitation expressed as the angle of a pendulum at rest
//! with the same energy (`docs/theory.md` (T3.1)–(T3.2) for the single pendulum, (T7.8) for any
//! plant: `Θ = 2 arcsin √(ΔE / range)`, ΔE and the range per unit of total mass).

use serde::{Deserialize, Serialize};
use sta_core::{Pendulum, Plant};

/// Θ, or the fact that the excitation exceeds the measure's range `2 m g l`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum FictitiousAngle {
    /// Θ in degrees, in [0, 180].
    Degrees(f64),
    /// `l θ'²/(4g) + sin²(θ/2) > 1`: Θ is undefined; the radicand is kept.
    OutOfRange {
        /// The radicand of (T3.2).
        radicand: f64,
    },
}

impl FictitiousAngle {
    /// Θ from the final state `(θ, θ')` (rad, rad/s) of `plant` (T3.2).
    ///
    /// ```
    /// use sta_core::Pendulum;
    /// use sta_sim::FictitiousAngle;
    /// let p = Pendulum::new(10.0)?;
    /// // at rest at 0.1 rad: Θ is that angle
    /// let a = FictitiousAngle::from_state(&p, 0.1, 0.0).degrees().unwrap();
    /// assert!((a - 0.1f64.to_degrees()).abs() < 1e-12);
    /// # Ok::<(), sta_core::CoreError>(())
    /// ```
    pub fn from_state(plant: &Pendulum, theta: f64, theta_dot: f64) -> Self {
        let s = (0.5 * theta).sin();
        let radicand = plant.l() * theta_dot * theta_dot / (4.0 * plant.g()) + s * s;
        if radicand > 1.0 || !radicand.is_finite() {
            FictitiousAngle::OutOfRange { radicand }
        } else {
            FictitiousAngle::Degrees((2.0 * radicand.sqrt().asin()).to_degrees())
        }
    }

    /// Θ from an excitation energy and the plant's range (both J/kg, (T7.8)):
    /// `Θ = 2 arcsin √(energy / range)`; `None` when the range is not a finite positive number
    /// (a plant without a fictitious angle) or the energy is not finite.
    ///
    /// ```
    /// use sta_sim::FictitiousAngle;
    /// // a quarter of the range: sin²(Θ/2) = 1/4, Θ = 60°
    /// let a = FictitiousAngle::from_energy(0.25, 1.0).unwrap().degrees().unwrap();
    /// assert!((a - 60.0).abs() < 1e-12);
    /// assert!(FictitiousAngle::from_energy(2.0, 1.0).unwrap().degrees().is_none());
    /// assert!(FictitiousAngle::from_energy(1.0, f64::INFINITY).is_none());
    /// ```
    pub fn from_energy(energy: f64, range: f64) -> Option<Self> {
        if !(range.is_finite() && range > 0.0 && energy.is_finite()) {
            return None;
        }
        let radicand = (energy / range).max(0.0);
        Some(if radicand > 1.0 {
            FictitiousAngle::OutOfRange { radicand }
        } else {
            FictitiousAngle::Degrees((2.0 * radicand.sqrt().asin()).to_degrees())
        })
    }

    /// Θ of `plant` at the state `(q, q')` with the cart at rest (T7.8): from
    /// [`Plant::excitation_energy`] and [`Plant::excitation_range`]. For a
    /// [`Pendulum`] this is (T3.2), [`from_state`](FictitiousAngle::from_state), to rounding.
    pub fn of_plant(plant: &(impl Plant + ?Sized), q: &[f64], qd: &[f64]) -> Option<Self> {
        Self::from_energy(plant.excitation_energy(q, qd), plant.excitation_range())
    }

    /// Θ in degrees, or `None` when out of range.
    pub fn degrees(&self) -> Option<f64> {
        match self {
            FictitiousAngle::Degrees(d) => Some(*d),
            FictitiousAngle::OutOfRange { .. } => None,
        }
    }

    /// `ΔE / (m g l) = 2 sin²(Θ/2)` (T3.1), defined in and out of range; for any plant
    /// `2 ΔE / range`.
    pub fn energy_ratio(&self) -> f64 {
        match self {
            FictitiousAngle::Degrees(d) => 2.0 * (0.5 * d.to_radians()).sin().powi(2),
            FictitiousAngle::OutOfRange { radicand } => 2.0 * radicand,
        }
    }
}
