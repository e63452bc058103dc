//! Sensitivity of a design to a wrong model, on the linear model (`docs/theory.md` (T4.8)).
//!
//! A design made for length `l` runs on a pendulum of length `l'`: the linear model's final
//! state (`sta_core::robust::linear_final_state`, by Duhamel's integral) is the cheap first
//! check of a robust design; the exact simulator gives Θ of the full model.

use sta_core::{CartMotion, Pendulum};

pub use sta_core::robust::linear_final_state;

/// The fictitious angle Θ (degrees) of the linear model's final state: the pendulum energy
/// left, `2 m g l sin²(Θ/2)`, with θ = q/l. `None` when it exceeds the measure's range.
pub fn linear_excitation_deg(motion: &(impl CartMotion + ?Sized), truth: &Pendulum) -> Option<f64> {
    let (q, v) = linear_final_state(motion, truth);
    let (th, thd) = (q / truth.l(), v / truth.l());
    let s = (truth.l() * thd * thd / (4.0 * truth.g()) + (th / 2.0).sin().powi(2)).sqrt();
    (s <= 1.0).then(|| (2.0 * s.asin()).to_degrees())
}
