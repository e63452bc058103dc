//! A designed move sampled on a time grid, for a motor drive or a plot: the cart's position,
//! velocity, acceleration and jerk (x0 and its derivatives, `docs/theory.md` (T2.3)) and the
//! angles the design prescribes (θ_r = α/l of the linear model, (T1.3); θ itself for an
//! exact-model design, §5), at evenly spaced instants whose last one is exactly `tf`.
//!
//! [`TimeGrid`] builds the instants from a rate or a step; [`SampledMove`] evaluates any
//! [`CartMotion`] on them. The angles are a list per sample, one entry per link, so a chain of
//! links fits the same type.

use serde::Serialize;

use crate::error::CoreError;
use crate::motion::{CartMotion, CartState};

/// The most samples a grid may have (10⁸: about 5 GB of CSV).
pub const MAX_SAMPLES: usize = 100_000_000;

/// Evenly spaced instants of `[0, tf]` whose last one is exactly `tf`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TimeGrid {
    /// The instants, s; `t[0] = 0`, `t[last] = tf`.
    pub t: Vec<f64>,
    /// The step between instants, s.
    pub dt: f64,
    /// Whether the last interval is shorter than `dt` (tf is not a multiple of dt).
    pub short_last_step: bool,
}

impl TimeGrid {
    /// Instants `i / rate` for `i = 0, 1, …` up to `tf`, with `tf` itself last.
    pub fn from_rate(tf: f64, rate_hz: f64) -> Result<Self, CoreError> {
        if !(rate_hz.is_finite() && rate_hz > 0.0) {
            return Err(invalid(
                "rate",
                rate_hz,
                "must be a positive number of samples per second",
            ));
        }
        check_tf(tf)?;
        // named for what the user gave: the step 1/rate only restates it
        let samples = tf * rate_hz;
        if !samples.is_finite() || samples >= MAX_SAMPLES as f64 {
            return Err(invalid(
                "rate",
                rate_hz,
                "gives more than 10^8 samples over the move: use a lower rate",
            ));
        }
        Self::build(tf, 1.0 / rate_hz, |i| i as f64 / rate_hz)
    }

    /// Instants `i · dt` for `i = 0, 1, …` up to `tf`, with `tf` itself last. A step whose
    /// inverse is a whole rate (`0.001` s: 1000 Hz) gives the same instants as that rate
    /// (`i / 1000`, which print as short decimals).
    pub fn from_step(tf: f64, dt: f64) -> Result<Self, CoreError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(invalid("dt", dt, "must be a positive number of seconds"));
        }
        let rate = 1.0 / dt;
        if rate >= 1.0 && (rate - rate.round()).abs() <= 1e-9 * rate {
            let rate = rate.round();
            return Self::build(tf, dt, |i| i as f64 / rate);
        }
        Self::build(tf, dt, |i| i as f64 * dt)
    }

    /// `n ≥ 2` instants evenly spaced over `[0, tf]`, ends included.
    pub fn evenly(tf: f64, n: usize) -> Result<Self, CoreError> {
        check_tf(tf)?;
        if !(2..=MAX_SAMPLES).contains(&n) {
            return Err(invalid("samples", n as f64, "must be between 2 and 10^8"));
        }
        let t = (0..n)
            .map(|i| {
                if i + 1 == n {
                    tf
                } else {
                    tf * i as f64 / (n - 1) as f64
                }
            })
            .collect();
        Ok(Self {
            t,
            dt: tf / (n - 1) as f64,
            short_last_step: false,
        })
    }

    fn build(tf: f64, dt: f64, at: impl Fn(usize) -> f64) -> Result<Self, CoreError> {
        check_tf(tf)?;
        let steps = tf / dt;
        if !steps.is_finite() || steps >= MAX_SAMPLES as f64 {
            return Err(invalid(
                "dt",
                dt,
                "gives more than 10^8 samples over the move: use a lower rate",
            ));
        }
        // a grid that lands on tf within rounding ends on it; otherwise tf is appended. The
        // rounding of tf/dt is a few ulps of the step count, and the last step may be longer
        // than dt by as much as this tolerance (in steps), so it is 1e-9 of one step, widened
        // only as far as the rounding of very long grids needs
        let whole = steps.round();
        let tolerance = 1e-9f64.max(8.0 * f64::EPSILON * steps);
        let (n_steps, short) = if (steps - whole).abs() <= tolerance && whole >= 1.0 {
            (whole as usize, false)
        } else {
            (steps.ceil().max(1.0) as usize, true)
        };
        let mut t: Vec<f64> = (0..n_steps).map(at).collect();
        t.push(tf);
        Ok(Self {
            t,
            dt,
            short_last_step: short,
        })
    }

    /// Number of instants.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether there are no instants (never, for a grid built here).
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }
}

fn check_tf(tf: f64) -> Result<(), CoreError> {
    if tf.is_finite() && tf > 0.0 {
        Ok(())
    } else {
        Err(invalid("tf", tf, "must be positive and finite"))
    }
}

fn invalid(name: &'static str, value: f64, reason: &'static str) -> CoreError {
    CoreError::InvalidInput {
        name,
        value,
        reason,
    }
}

/// A cart motion and its designed angles on a [`TimeGrid`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SampledMove {
    /// The instants, s.
    pub t: Vec<f64>,
    /// The cart at each instant.
    pub cart: Vec<CartState>,
    /// The designed angle of each link at each instant, rad (`angles[i][k]`: sample i, link k).
    pub angles: Vec<Vec<f64>>,
    /// The number of links.
    pub links: usize,
}

impl SampledMove {
    /// Samples `motion` on `grid`: the cart state and the design's own angle of every link.
    pub fn sample(motion: &(impl CartMotion + ?Sized), grid: &TimeGrid) -> Self {
        let cart = grid.t.iter().map(|&t| motion.cart(t)).collect();
        let links = motion.plant().coordinates();
        let mut r = vec![[0.0; 3]; links];
        let angles = grid
            .t
            .iter()
            .map(|&t| {
                motion.reference(t, &mut r);
                r.iter().map(|q| q[0]).collect()
            })
            .collect();
        Self {
            t: grid.t.clone(),
            cart,
            angles,
            links,
        }
    }

    /// Column names with units: `t_s,x_m,v_m_s,a_m_s2,j_m_s3`, then `theta_rad` for one link
    /// or `theta1_rad, theta2_rad, …` for a chain.
    pub fn columns(&self) -> Vec<String> {
        let mut c: Vec<String> = ["t_s", "x_m", "v_m_s", "a_m_s2", "j_m_s3"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        if self.links == 1 {
            c.push("theta_rad".into());
        } else {
            c.extend((1..=self.links).map(|k| format!("theta{k}_rad")));
        }
        c
    }

    /// Row `i` in the order of [`SampledMove::columns`].
    pub fn row(&self, i: usize) -> Vec<f64> {
        let c = &self.cart[i];
        let mut r = vec![self.t[i], c.position, c.velocity, c.acceleration, c.jerk];
        r.extend_from_slice(&self.angles[i]);
        r
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rate_that_divides_tf_gives_a_uniform_grid_ending_at_tf() {
        let g = TimeGrid::from_rate(6.0, 1000.0).unwrap();
        assert_eq!(g.len(), 6001);
        assert_eq!(*g.t.last().unwrap(), 6.0);
        assert_eq!(g.t[3], 0.003);
        assert!(!g.short_last_step);
    }

    #[test]
    fn a_step_that_does_not_divide_tf_appends_tf() {
        let g = TimeGrid::from_step(1.05, 0.1).unwrap();
        assert_eq!(g.len(), 12);
        assert_eq!(*g.t.last().unwrap(), 1.05);
        assert!(g.short_last_step);
        assert!(g.t.windows(2).all(|w| w[1] > w[0]));
    }

    #[test]
    fn bad_grids_are_errors() {
        assert!(TimeGrid::from_rate(6.0, 0.0).is_err());
        assert!(TimeGrid::from_rate(6.0, f64::NAN).is_err());
        assert!(TimeGrid::from_step(6.0, -1.0).is_err());
        assert!(TimeGrid::from_rate(-1.0, 10.0).is_err());
        assert!(TimeGrid::from_rate(1e6, 1e6).is_err());
        assert!(TimeGrid::evenly(1.0, 1).is_err());
        // too many samples is said of the rate the user gave, not of the step it implies
        let e = TimeGrid::from_rate(6.0, u64::MAX as f64)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("invalid rate = 1.8446744073709552e19"), "{e}");
    }

    proptest::proptest! {
        #[test]
        fn every_grid_starts_at_0_ends_at_tf_and_steps_by_at_most_dt(
            tf in 0.01f64..100.0, rate in 1.0f64..2000.0,
        ) {
            let g = TimeGrid::from_rate(tf, rate).unwrap();
            proptest::prop_assert_eq!(g.t[0], 0.0);
            proptest::prop_assert_eq!(*g.t.last().unwrap(), tf);
            for w in g.t.windows(2) {
                proptest::prop_assert!(w[1] > w[0] && w[1] - w[0] <= g.dt * (1.0 + 1e-9));
            }
            // uniform unless tf is not a multiple of the step
            if !g.short_last_step {
                let last = g.t[g.len() - 1] - g.t[g.len() - 2];
                proptest::prop_assert!((last - g.dt).abs() <= 1e-9 * g.dt.max(tf));
            }
        }
    }
}
