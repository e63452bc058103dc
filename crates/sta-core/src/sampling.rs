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
use crate::motion::CartMotion;

/// The most samples a grid may have (10⁷: about 1 GB of CSV, 10 s at 1 MHz). A grid is a
/// formula and a sampled move is evaluated row by row, so the count bounds the time and the
/// size of the output, not the memory.
pub const MAX_SAMPLES: usize = 10_000_000;

/// How the instants before `tf` are spaced.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
enum Spacing {
    /// `i / rate` (short decimals for a whole rate: `3 / 1000` prints `0.003`).
    Rate(f64),
    /// `i · dt`.
    Step(f64),
    /// `tf · i / (n − 1)`.
    Even,
}

/// Evenly spaced instants of `[0, tf]` whose last one is exactly `tf`. The instants are
/// computed when asked for ([`TimeGrid::at`]), never stored: a grid of 10⁷ instants takes no
/// more memory than one of ten.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TimeGrid {
    /// Instants before the last one (`tf`).
    steps: usize,
    /// Duration, s.
    tf: f64,
    spacing: Spacing,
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
                "gives more than 10^7 samples over the move: use a lower rate",
            ));
        }
        Self::build(tf, 1.0 / rate_hz, Spacing::Rate(rate_hz))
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
            return Self::build(tf, dt, Spacing::Rate(rate.round()));
        }
        Self::build(tf, dt, Spacing::Step(dt))
    }

    /// `n ≥ 2` instants evenly spaced over `[0, tf]`, ends included.
    pub fn evenly(tf: f64, n: usize) -> Result<Self, CoreError> {
        check_tf(tf)?;
        if !(2..=MAX_SAMPLES).contains(&n) {
            return Err(invalid("samples", n as f64, "must be between 2 and 10^7"));
        }
        Ok(Self {
            steps: n - 1,
            tf,
            spacing: Spacing::Even,
            dt: tf / (n - 1) as f64,
            short_last_step: false,
        })
    }

    fn build(tf: f64, dt: f64, spacing: Spacing) -> Result<Self, CoreError> {
        check_tf(tf)?;
        let steps = tf / dt;
        if !steps.is_finite() || steps >= MAX_SAMPLES as f64 {
            return Err(invalid(
                "dt",
                dt,
                "gives more than 10^7 samples over the move: use a larger step",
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
        Ok(Self {
            steps: n_steps,
            tf,
            spacing,
            dt,
            short_last_step: short,
        })
    }

    /// Instant `i`, s (the last one, `i = len() − 1`, and any beyond is `tf`).
    pub fn at(&self, i: usize) -> f64 {
        if i >= self.steps {
            return self.tf;
        }
        match self.spacing {
            Spacing::Rate(rate) => i as f64 / rate,
            Spacing::Step(dt) => i as f64 * dt,
            Spacing::Even => self.tf * i as f64 / self.steps as f64,
        }
    }

    /// The instants in order.
    pub fn instants(&self) -> impl ExactSizeIterator<Item = f64> + '_ {
        (0..self.len()).map(|i| self.at(i))
    }

    /// The last instant, `tf`, s.
    pub fn tf(&self) -> f64 {
        self.tf
    }

    /// The last interval, s: `dt`, or less when tf is not a multiple of it.
    pub fn last_interval(&self) -> f64 {
        self.tf - self.at(self.steps - 1)
    }

    /// Number of instants.
    pub fn len(&self) -> usize {
        self.steps + 1
    }

    /// Whether there are no instants (never: a grid has at least 0 and tf).
    pub fn is_empty(&self) -> bool {
        false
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

/// The columns of a [`SampledMove`] before the angles.
const CART_COLUMNS: [&str; 5] = ["t_s", "x_m", "v_m_s", "a_m_s2", "j_m_s3"];
/// The rope's columns of a hoisting move: its length and the length's first two derivatives
/// (`docs/theory.md` (T11.8)).
pub const ROPE_COLUMNS: [&str; 3] = ["l_m", "l_dot_m_s", "l_ddot_m_s2"];

/// A cart motion and its designed angles on a [`TimeGrid`], evaluated row by row (or column
/// by column) as it is read and never stored, so that an output of any accepted length is
/// written in constant memory.
///
/// The jerk x0''' of a rest-to-rest design may step at `t = 0` and `t = tf` (the paper's
/// `poly7`: the cart rests outside the move, and its jerk inside does not vanish at the ends).
/// The first and last rows give the **one-sided** jerk there, the limit from inside the move
/// (evaluated at the first instant after 0 and the last before tf that an `f64` can hold),
/// which is what a drive must apply to start and to stop; the other columns are continuous.
pub struct SampledMove<'a, M: CartMotion + ?Sized> {
    motion: &'a M,
    grid: &'a TimeGrid,
    links: usize,
    /// The one-sided jerk at 0⁺ and at tf⁻, m/s³.
    jerk_ends: [f64; 2],
}

impl<'a, M: CartMotion + ?Sized> SampledMove<'a, M> {
    /// `motion` on `grid`: the cart state and the design's own angle of every link.
    pub fn new(motion: &'a M, grid: &'a TimeGrid) -> Self {
        let tf = grid.tf();
        // the largest f64 below tf (tf is positive and finite: one step down its bits)
        let last_inside = f64::from_bits(tf.to_bits() - 1);
        let first_inside = (tf * f64::MIN_POSITIVE)
            .max(f64::from_bits(1))
            .min(last_inside);
        Self {
            motion,
            grid,
            links: motion.plant().coordinates(),
            jerk_ends: [
                motion.cart(first_inside).jerk,
                motion.cart(last_inside).jerk,
            ],
        }
    }

    /// Column names with units: `t_s,x_m,v_m_s,a_m_s2,j_m_s3`, then `theta_rad` for one link
    /// or `theta1_rad, theta2_rad, …` for a chain, then for a hoisting move the rope's
    /// [`ROPE_COLUMNS`].
    pub fn columns(&self) -> Vec<String> {
        let mut c: Vec<String> = CART_COLUMNS.iter().map(|s| s.to_string()).collect();
        if self.links == 1 {
            c.push("theta_rad".into());
        } else {
            c.extend((1..=self.links).map(|k| format!("theta{k}_rad")));
        }
        if self.motion.rope().is_some() {
            c.extend(ROPE_COLUMNS.iter().map(|s| s.to_string()));
        }
        c
    }

    /// The rope's `[l, l', l'']` at row `i` (m, m/s, m/s²), for a hoisting move.
    fn rope_row(&self, i: usize) -> Option<[f64; 3]> {
        let l = self.motion.rope()?.state(self.grid.at(i));
        Some([l.position, l.velocity, l.acceleration])
    }

    /// The one-sided jerk at the start (0⁺) and at the end (tf⁻) of the move, m/s³: the jerk
    /// of the first and of the last row.
    pub fn jerk_at_ends(&self) -> [f64; 2] {
        self.jerk_ends
    }

    /// The cart columns of row `i`: `[t, x0, x0', x0'', x0''']`.
    fn cart_row(&self, i: usize) -> [f64; 5] {
        let t = self.grid.at(i);
        let c = self.motion.cart(t);
        let jerk = if i == 0 {
            self.jerk_ends[0]
        } else if i + 1 == self.len() {
            self.jerk_ends[1]
        } else {
            c.jerk
        };
        [t, c.position, c.velocity, c.acceleration, jerk]
    }

    /// Row `i` in the order of [`SampledMove::columns`], written into `out` (cleared first);
    /// `r` is room for the reference of every link, reused from row to row.
    pub fn row_into(&self, i: usize, out: &mut Vec<f64>, r: &mut Vec<[f64; 3]>) {
        out.clear();
        out.extend_from_slice(&self.cart_row(i));
        r.resize(self.links, [0.0; 3]);
        self.motion.reference(self.grid.at(i), r);
        out.extend(r.iter().map(|q| q[0]));
        if let Some(l) = self.rope_row(i) {
            out.extend_from_slice(&l);
        }
    }

    /// Row `i` in the order of [`SampledMove::columns`].
    pub fn row(&self, i: usize) -> Vec<f64> {
        let mut out = Vec::with_capacity(CART_COLUMNS.len() + self.links);
        self.row_into(i, &mut out, &mut Vec::new());
        out
    }

    /// Column `k` (in the order of [`SampledMove::columns`]) over the grid, evaluated as it
    /// is read.
    pub fn column(&self, k: usize) -> impl Iterator<Item = f64> + '_ {
        let mut r = vec![[0.0; 3]; self.links];
        (0..self.len()).map(move |i| {
            if k == 0 {
                self.grid.at(i)
            } else if k < CART_COLUMNS.len() {
                self.cart_row(i)[k]
            } else if k < CART_COLUMNS.len() + self.links {
                self.motion.reference(self.grid.at(i), &mut r);
                r[k - CART_COLUMNS.len()][0]
            } else {
                let l = self.rope_row(i).unwrap_or([f64::NAN; 3]);
                l[k - CART_COLUMNS.len() - self.links]
            }
        })
    }

    /// The time grid.
    pub fn grid(&self) -> &TimeGrid {
        self.grid
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.grid.len()
    }

    /// Whether there are no samples (never).
    pub fn is_empty(&self) -> bool {
        self.grid.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rate_that_divides_tf_gives_a_uniform_grid_ending_at_tf() {
        let g = TimeGrid::from_rate(6.0, 1000.0).unwrap();
        assert_eq!(g.len(), 6001);
        assert_eq!(g.at(g.len() - 1), 6.0);
        assert_eq!(g.at(3), 0.003);
        assert!(!g.short_last_step);
    }

    #[test]
    fn a_step_that_does_not_divide_tf_appends_tf() {
        let g = TimeGrid::from_step(1.05, 0.1).unwrap();
        assert_eq!(g.len(), 12);
        assert_eq!(g.at(g.len() - 1), 1.05);
        assert!(g.short_last_step);
        let t: Vec<f64> = g.instants().collect();
        assert!(t.windows(2).all(|w| w[1] > w[0]));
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
            let t: Vec<f64> = g.instants().collect();
            proptest::prop_assert_eq!(t[0], 0.0);
            proptest::prop_assert_eq!(*t.last().unwrap(), tf);
            for w in t.windows(2) {
                proptest::prop_assert!(w[1] > w[0] && w[1] - w[0] <= g.dt * (1.0 + 1e-9));
            }
            // uniform unless tf is not a multiple of the step
            if !g.short_last_step {
                let last = g.last_interval();
                proptest::prop_assert!((last - g.dt).abs() <= 1e-9 * g.dt.max(tf));
            }
        }
    }
}
