//! Sensitivity of a design to a wrong model, on the linear model (`docs/theory.md` (T4.8),
//! (T7.3), (T7.7)–(T7.8)).
//!
//! A design made for length `l` runs on a pendulum of length `l'`: the linear model's final
//! state (`sta_core::robust::linear_final_state`, by Duhamel's integral) is the cheap first
//! check of a robust design; the exact simulator gives Θ of the full model. For any plant,
//! [`linear_final_state_of`] integrates the plant's linear model (T7.3) and
//! [`linear_excitation_energy`] measures what it leaves (T7.8).

use sta_core::{CartMotion, Pendulum, Plant};

pub use sta_core::robust::linear_final_state;

/// The fictitious angle Θ (degrees) of the linear model's final state: the pendulum energy
/// left, `2 m g l sin²(Θ/2)`, with θ = q/l. `None` when it exceeds the measure's range.
pub fn linear_excitation_deg(motion: &(impl CartMotion + ?Sized), truth: &Pendulum) -> Option<f64> {
    let (q, v) = linear_final_state(motion, truth);
    let (th, thd) = (q / truth.l(), v / truth.l());
    let s = (truth.l() * thd * thd / (4.0 * truth.g()) + (th / 2.0).sin().powi(2)).sqrt();
    (s <= 1.0).then(|| (2.0 * s.asin()).to_degrees())
}

/// `(q(tf), q'(tf))` of the linear model of `truth` (T7.3) under `motion`, from rest: a
/// classical RK4 on [`Plant::linear_acceleration`] with `steps` steps (the cart acceleration
/// is smooth on `[0, tf]`; `steps ≥ 100 ω_max tf` keeps the error far below a robust design's
/// residual).
pub fn linear_final_state_of(
    motion: &(impl CartMotion + ?Sized),
    truth: &dyn Plant,
    steps: usize,
) -> (Vec<f64>, Vec<f64>) {
    let n = truth.coordinates();
    let steps = steps.max(1);
    let tf = motion.duration();
    let h = tf / steps as f64;
    let f = |t: f64, y: &[f64]| {
        let mut d = vec![0.0; 2 * n];
        let (q, qd) = y.split_at(n);
        let (dq, dqd) = d.split_at_mut(n);
        dq.copy_from_slice(qd);
        truth.linear_acceleration(q, qd, motion.acceleration(t), dqd);
        d
    };
    let step = |y: &[f64], k: &[f64], s: f64| -> Vec<f64> {
        y.iter().zip(k).map(|(a, b)| a + s * b).collect()
    };
    let mut y = vec![0.0; 2 * n];
    for i in 0..steps {
        let t = i as f64 * h;
        let k1 = f(t, &y);
        let k2 = f(t + 0.5 * h, &step(&y, &k1, 0.5 * h));
        let k3 = f(t + 0.5 * h, &step(&y, &k2, 0.5 * h));
        let k4 = f(t + h, &step(&y, &k3, h));
        for j in 0..2 * n {
            y[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
    }
    let qd = y.split_off(n);
    (y, qd)
}

/// The energy per unit mass (J/kg) the linear model of `truth` is left with at `tf` under
/// `motion` (T7.8, [`Plant::excitation_energy`] of [`linear_final_state_of`]).
pub fn linear_excitation_energy(
    motion: &(impl CartMotion + ?Sized),
    truth: &dyn Plant,
    steps: usize,
) -> f64 {
    let (q, qd) = linear_final_state_of(motion, truth, steps);
    truth.excitation_energy(&q, &qd)
}

#[cfg(test)]
mod tests {
    use super::*;
    use sta_core::{bases::Polynomial, LinearDesign, Move, Orientation};

    /// For the single pendulum the RK4 agrees with the core's Duhamel integral.
    #[test]
    fn rk4_agrees_with_duhamel_for_the_pendulum() {
        for o in [Orientation::Inverted, Orientation::Hanging] {
            let design = Pendulum::new(10.0).unwrap().with_orientation(o);
            let truth = design.with_length(10.3).unwrap();
            let p = LinearDesign::new(design, Move::new(2.0, 6.0).unwrap(), Polynomial::paper())
                .solve()
                .unwrap();
            let (q, v) = linear_final_state(&p, &truth);
            let (qs, vs) = linear_final_state_of(&p, &truth, 4000);
            // the pendulum's coordinate is α/l, Duhamel's q is α
            let l = truth.l();
            assert!(
                (qs[0] * l - q).abs() < 1e-9 * q.abs(),
                "{o}: {} vs {q}",
                qs[0] * l
            );
            assert!(
                (vs[0] * l - v).abs() < 1e-9 * v.abs(),
                "{o}: {} vs {v}",
                vs[0] * l
            );
        }
    }
}
