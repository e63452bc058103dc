//! Sensitivity of a design to a wrong model, on the linear model (`docs/theory.md` (T4.8)).
//!
//! A design made for length `l` runs on a pendulum of length `l'`: the linear model
//! `q'' − σΩ² q = −x0''` from rest gives, by Duhamel's integral,
//! `q(tf) = ∫ G(tf − s)(−x0''(s)) ds` with `G = sinh(Ω·)/Ω` (inverted) or `sin(Ω·)/Ω`
//! (hanging). This is the cheap first check of a robust design; the exact simulator gives Θ
//! of the full model.

use sta_core::quadrature::GaussLegendre;
use sta_core::{CartMotion, Orientation, Pendulum};

/// `(q(tf), q'(tf))` of the linear model of `truth` under `motion`, from rest.
pub fn linear_final_state(motion: &(impl CartMotion + ?Sized), truth: &Pendulum) -> (f64, f64) {
    let tf = motion.duration();
    let w = truth.omega();
    // the kernels and x0'' are smooth on [0, tf]: a 256-node rule is exact to rounding
    let rule = GaussLegendre::new(256);
    let (mut q, mut v) = (0.0, 0.0);
    for (&u, &wt) in rule.nodes().iter().zip(rule.weights()) {
        let s = u * tf;
        let a = -motion.acceleration(s);
        let r = w * (tf - s);
        let (g, gd) = match truth.orientation() {
            Orientation::Inverted => (r.sinh() / w, r.cosh()),
            Orientation::Hanging => (r.sin() / w, r.cos()),
        };
        q += wt * tf * g * a;
        v += wt * tf * gd * a;
    }
    (q, v)
}

/// The fictitious angle Θ (degrees) of the linear model's final state: the pendulum energy
/// left, `2 m g l sin²(Θ/2)`, with θ = q/l. `None` when it exceeds the measure's range.
pub fn linear_excitation_deg(motion: &(impl CartMotion + ?Sized), truth: &Pendulum) -> Option<f64> {
    let (q, v) = linear_final_state(motion, truth);
    let (th, thd) = (q / truth.l(), v / truth.l());
    let s = (truth.l() * thd * thd / (4.0 * truth.g()) + (th / 2.0).sin().powi(2)).sqrt();
    (s <= 1.0).then(|| (2.0 * s.asin()).to_degrees())
}
