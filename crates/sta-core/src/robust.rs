//! Robustness conditions: first-order insensitivity to an error in ω² (`docs/theory.md` (T4.8)).
//!
//! If the true frequency is Ω² = ω² + δ (a wrong length `l` or gravity `g`), the deviation
//! e = q − α of the linear model obeys `e'' − σΩ² e = σ δ α` from rest. Its final state is, to
//! first order in δ, proportional to
//!
//! ```text
//! ∫₀¹ sinh(ω tf (1 − τ)) α(τ) dτ   and   ∫₀¹ cosh(ω tf (1 − τ)) α(τ) dτ    (inverted)
//! ∫₀¹ sin(ω tf (1 − τ)) α(τ) dτ    and   ∫₀¹ cos(ω tf (1 − τ)) α(τ) dτ     (hanging)
//! ```
//!
//! so asking both to vanish makes the pendulum end at rest for a slightly wrong model too. They
//! are two more weighted-integral [`Condition`]s for the generic builder; a basis needs two
//! coefficients of spare freedom for them. A plant with several modes gets one pair per mode,
//! the kernels `e^{s_k tf (1 − τ)}` at each root `s_k` of `P` (T7.7).

use crate::condition::{Condition, Weight};
use crate::motion::CartMotion;
use crate::movement::Move;
use crate::pendulum::{Orientation, Pendulum};
use crate::plant::{Mode, Plant};
use crate::quadrature::GaussLegendre;

/// The robustness conditions (T4.8), (T7.7) of `mv` designed on `plant`, target 0, a pair per
/// mode: `robust_sinh` and `robust_cosh` for an unstable mode (inverted), `robust_sin` and
/// `robust_cos` for an undamped one (hanging), `robust_exp_cos` and `robust_exp_sin` for a
/// damped one, `robust_exp_s1` and `robust_exp_s2` (the kernels `e^{s tf (1 − τ)}` at its two
/// roots) for a pair of real roots (a damped inverted link, T10.8); suffixed `_k` (k = 1 slowest) when the plant has several modes.
///
/// ```
/// use sta_core::{bases::Bernstein, robust::robustness_conditions, LinearDesign, Move, Pendulum};
/// let (pendulum, mv) = (Pendulum::new(10.0)?, Move::new(2.0, 6.0)?);
/// let design = LinearDesign::new(pendulum, mv, Bernstein::new(16)?)
///     .with_conditions(robustness_conditions(&pendulum, &mv));
/// let p = design.solve()?;
/// assert_eq!(p.report().rank, 10);
/// # Ok::<(), sta_core::CoreError>(())
/// ```
pub fn robustness_conditions(plant: &(impl Plant + ?Sized), mv: &Move) -> Vec<Condition> {
    let modes = plant.flat().modes;
    let several = modes.len() > 1;
    let mut out = Vec::with_capacity(2 * modes.len());
    for (i, mode) in modes.iter().enumerate() {
        let name = |base: &str| {
            if several {
                format!("{base}_{}", i + 1)
            } else {
                base.to_string()
            }
        };
        let tf = mv.tf();
        let (re, im) = mode.root();
        let pair = match *mode {
            Mode::Unstable { omega } => [
                ("robust_sinh", Weight::Sinh(omega * tf)),
                ("robust_cosh", Weight::Cosh(omega * tf)),
            ],
            Mode::Oscillatory { omega, zeta: 0.0 } => [
                ("robust_sin", Weight::Sin(omega * tf)),
                ("robust_cos", Weight::Cos(omega * tf)),
            ],
            Mode::Oscillatory { .. } => [
                ("robust_exp_sin", Weight::DampedSin(re * tf, im * tf)),
                ("robust_exp_cos", Weight::DampedCos(re * tf, im * tf)),
            ],
            // the transforms `∫ e^{s(tf−t)} z dt` at both real roots (T10.8)
            Mode::Real { roots: [s1, s2] } => [
                ("robust_exp_s1", Weight::DampedCos(s1 * tf, 0.0)),
                ("robust_exp_s2", Weight::DampedCos(s2 * tf, 0.0)),
            ],
        };
        for (base, w) in pair {
            out.push(Condition::integral(name(base), w, 0, 0.0));
        }
    }
    out
}

/// `(q(tf), q'(tf))` of the linear model `q'' − σΩ²q = −x0''` of `truth` under `motion`, from
/// rest, by Duhamel's integral `q(tf) = ∫₀^tf G(tf − s)(−x0''(s)) ds` with `G = sinh(Ω·)/Ω`
/// (inverted) or `sin(Ω·)/Ω` (hanging), on a 400-node Gauss–Legendre rule (the kernels and
/// x0'' are smooth on [0, tf]). Independent of the conditions (T4.8): the check that a robust
/// design is insensitive to the length, by finite differences in `truth`'s length.
pub fn linear_final_state(motion: &(impl CartMotion + ?Sized), truth: &Pendulum) -> (f64, f64) {
    let tf = motion.duration();
    let w = truth.omega();
    let rule = GaussLegendre::new(400);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bases::{Bernstein, Polynomial};
    use crate::{CoreError, LinearDesign};

    #[test]
    fn robust_design_is_insensitive_to_length_to_first_order() {
        for orientation in [Orientation::Inverted, Orientation::Hanging] {
            let pend = Pendulum::new(10.0).unwrap().with_orientation(orientation);
            let mv = Move::new(2.0, 6.0).unwrap();
            let plain = LinearDesign::new(pend, mv, Bernstein::new(16).unwrap())
                .solve()
                .unwrap();
            let robust = LinearDesign::new(pend, mv, Bernstein::new(16).unwrap())
                .with_conditions(robustness_conditions(&pend, &mv))
                .solve()
                .unwrap();
            let h = 1e-4 * pend.l();
            let deriv = |p: &crate::Protocol| {
                let plus = linear_final_state(p, &pend.with_length(pend.l() + h).unwrap());
                let minus = linear_final_state(p, &pend.with_length(pend.l() - h).unwrap());
                (
                    ((plus.0 - minus.0) / (2.0 * h)).abs(),
                    ((plus.1 - minus.1) / (2.0 * h)).abs(),
                )
            };
            let (dp, dpv) = deriv(&plain);
            let (dr, drv) = deriv(&robust);
            assert!(
                dr < 1e-6 * dp && drv < 1e-6 * dpv,
                "{orientation}: {dr} vs {dp}"
            );
            // and at the nominal length both end at rest
            let (q, v) = linear_final_state(&robust, &pend);
            assert!(q.abs() < 1e-9 && v.abs() < 1e-9);
        }
    }

    #[test]
    fn no_room_names_a_roomy_basis() {
        let pend = Pendulum::new(10.0).unwrap();
        let mv = Move::new(2.0, 6.0).unwrap();
        for a in [Polynomial::paper(), Polynomial::new(9).unwrap()] {
            let e = LinearDesign::new(pend, mv, a)
                .with_conditions(robustness_conditions(&pend, &mv))
                .solve()
                .unwrap_err();
            match e {
                CoreError::NotEnoughFreedom { suggestion, .. } => {
                    assert!(crate::bases::from_name(&suggestion).is_ok())
                }
                other => panic!("{other}"),
            }
        }
    }
}
