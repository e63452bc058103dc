//! The finished motion checked against the limits on a fine sample, independently of the
//! rows the SQP enforced at the knots (`docs/theory.md` (T12.30)).

use sta_core::CartMotion;
use sta_optim::Limits;

use crate::motion::OptimalMotion;

/// Samples per input interval for the check.
const PER_INTERVAL: usize = 8;

/// The largest violation of any limit along `motion` (in the limit's unit; 0 when all hold).
pub(crate) fn violation(motion: &OptimalMotion, limits: &Limits, max_theta_deg: &[f64]) -> f64 {
    let samples = PER_INTERVAL * motion.grid.intervals;
    let tf = motion.duration();
    let mut worst = 0.0_f64;
    let over = |v: f64, bound: Option<f64>| bound.map_or(0.0, |b| (v.abs() - b).max(0.0));
    for k in 0..=samples {
        let c = motion.cart(tf * k as f64 / samples as f64);
        worst = worst
            .max(over(c.velocity, limits.v_max))
            .max(over(c.acceleration, limits.a_max))
            .max(over(c.jerk, limits.j_max))
            .max(limits.x_max.map_or(0.0, |x| (c.position - x).max(0.0)))
            .max(limits.x_min.map_or(0.0, |x| (x - c.position).max(0.0)));
    }
    if limits.f_max.is_some() {
        let plant = motion.plant_arc();
        let n = plant.coordinates();
        let mut r = vec![[0.0; 3]; n];
        for k in 0..=samples {
            let t = tf * k as f64 / samples as f64;
            let c = motion.cart(t);
            motion.reference(t, &mut r);
            let q: Vec<f64> = r.iter().map(|v| v[0]).collect();
            let qd: Vec<f64> = r.iter().map(|v| v[1]).collect();
            let qdd: Vec<f64> = r.iter().map(|v| v[2]).collect();
            if let Some(f) = plant.cart_force(&q, &qd, &qdd, c.velocity, c.acceleration) {
                worst = worst.max(over(f, limits.f_max));
            }
        }
    }
    for &t in max_theta_deg {
        worst = worst.max(over(t, limits.theta_max_deg));
    }
    worst
}
