//! Prescribed cart motions: the [`CartMotion`] trait every design implements, and the cart
//! figures measured on it (peaks and excursion, `docs/theory.md` §6).
//!
//! The simulators only see this trait, so a protocol from any design method — the linear
//! invariant-based designs (T2.1), the exact-model designs (T5.1) — is validated the same way.

use serde::{Deserialize, Serialize};

use crate::error::CoreError;
use crate::plant::Plant;

/// Relative tolerance of [`verify_end_conditions`].
pub const END_CONDITION_TOLERANCE: f64 = 1e-9;

/// Checks a finished motion against the end conditions every rest-to-rest design claims:
/// `x0(tf) = d` (relative to `|d|`), `x0'(tf) = 0` (relative to the larger of `|d|/tf` and
/// the peak |x0'|) and `x0'' = 0` at both ends (relative to the larger of `|d|/tf²` and the
/// peak |x0''|), each to [`END_CONDITION_TOLERANCE`], on the motion as it
/// is evaluated — not on the conditions' residuals in the solve, which rounding in the
/// evaluation can hide. A value that is not finite fails too.
pub fn verify_end_conditions(motion: &(impl CartMotion + ?Sized), d: f64) -> Result<(), CoreError> {
    let tf = motion.duration();
    // x0'' at the ends is measured against the move's own acceleration scale (a step in x0''
    // is small or large relative to its peak), at least d/tf²: when α ≫ d the peak is
    // α-sized and an instant one ulp from the end already carries jerk·ulp
    let accel_scale = (0..=64)
        .map(|i| motion.acceleration(tf * i as f64 / 64.0).abs())
        .fold(d.abs() / (tf * tf), f64::max);
    // likewise the end velocity against the move's own speed: a chain's fast mode can make
    // the cart swing at many times d/tf on the way
    let speed_scale = (0..=64)
        .map(|i| motion.cart(tf * i as f64 / 64.0).velocity.abs())
        .fold(d.abs() / tf, f64::max);
    verify_end_conditions_at_scales(motion, d, accel_scale, speed_scale)
}

/// [`verify_end_conditions`] with the move's scales given: `accel_scale` (m/s²) and
/// `speed_scale` (m/s), each at least `|d|/tf²` and `|d|/tf` and about the peak |x0''| and
/// |x0'|, for a motion that knows them from its own construction (an exact design's panels)
/// more cheaply than by the 65 samples of each that [`verify_end_conditions`] takes.
pub fn verify_end_conditions_at_scales(
    motion: &(impl CartMotion + ?Sized),
    d: f64,
    accel_scale: f64,
    speed_scale: f64,
) -> Result<(), CoreError> {
    let tf = motion.duration();
    // the nearest instants inside the ends: outside [0, tf] a motion is clamped to rest by
    // definition, and a step further in would add jerk·δ to the accelerations checked
    let start = (tf * 1e-300).max(f64::MIN_POSITIVE);
    let end = if tf > 0.0 && tf.is_finite() {
        f64::from_bits(tf.to_bits() - 1)
    } else {
        tf
    };
    let last = motion.cart(tf);
    let (before, first) = (motion.cart(end), motion.cart(start));
    // the one-sided limits at the ends, by one Taylor step from those instants: the jerk of a
    // move with α ≫ d is large enough that even one ulp of time would show in x0''
    let (to_end, from_start) = (tf - end, start);
    let checks = [
        ("x0(tf) = d", last.position, d, d.abs(), "m"),
        (
            "x0'(tf) = 0",
            before.velocity + before.acceleration * to_end,
            0.0,
            speed_scale,
            "m/s",
        ),
        (
            "x0''(0) = 0",
            first.acceleration - first.jerk * from_start,
            0.0,
            accel_scale,
            "m/s^2",
        ),
        (
            "x0''(tf) = 0",
            before.acceleration + before.jerk * to_end,
            0.0,
            accel_scale,
            "m/s^2",
        ),
    ];
    for (condition, value, target, scale, unit) in checks {
        let err = (value - target).abs();
        let ok = value.is_finite() && scale.is_finite() && err <= END_CONDITION_TOLERANCE * scale;
        if !ok {
            return Err(CoreError::EndCondition {
                condition,
                value,
                target,
                scale,
                relative: err / scale,
                tolerance: END_CONDITION_TOLERANCE,
                unit,
            });
        }
    }
    Ok(())
}

/// The cart's state at one instant, SI units.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct CartState {
    /// Position x0, m.
    pub position: f64,
    /// Velocity x0', m/s.
    pub velocity: f64,
    /// Acceleration x0'', m/s².
    pub acceleration: f64,
    /// Jerk x0''', m/s³.
    pub jerk: f64,
}

/// The view of any motion, sized or not, as a trait object: what lets a generic entry point
/// hand the work to one compiled body (the simulators take `&dyn CartMotion` inside, so their
/// integrators are built once in their own crate, not again for every caller's motion type).
/// Implemented for every [`CartMotion`]; nothing to write by hand.
pub trait AsCartMotion {
    /// `self` as `&dyn CartMotion`.
    fn as_cart_motion(&self) -> &dyn CartMotion;
}

impl<T: CartMotion> AsCartMotion for T {
    fn as_cart_motion(&self) -> &dyn CartMotion {
        self
    }
}

/// A prescribed cart trajectory on `[0, tf]`, at rest at `0` before and at `x0(tf)` after.
pub trait CartMotion: Send + Sync + AsCartMotion {
    /// Duration `tf`, s.
    fn duration(&self) -> f64;

    /// The cart state at time `t` (s); clamped to rest outside `[0, tf]`.
    fn cart(&self, t: f64) -> CartState;

    /// x0''(t), m/s²: the hot path of the simulators.
    fn acceleration(&self, t: f64) -> f64 {
        self.cart(t).acceleration
    }

    /// The coordinates the design predicts on its own model, with their first two time
    /// derivatives: `out[i] = [q_i, q_i', q_i'']` (rad, rad/s, rad/s² for an angle), one entry
    /// per coordinate of [`plant`](CartMotion::plant). For a linear design `q_i = Σ_j c_ij y^(j)`
    /// (T7.5) (`θ = α/l` for the single pendulum (T1.3)); for an exact design the designed
    /// angles themselves. Used by the deviation integrator (T6.1), by tracking controllers and
    /// for comparison plots. Zero outside `[0, tf]`.
    fn reference(&self, t: f64, out: &mut [[f64; 3]]);

    /// [`reference`](CartMotion::reference) into `out` and
    /// [`acceleration`](CartMotion::acceleration) returned, at one instant: a right-hand side in
    /// the deviation form needs both, and a motion that computes them from common parts (the
    /// hoisting crane's jets of the load path and the rope) overrides this to compute those
    /// once. The figures must be those of the two calls, to the bit.
    fn reference_and_acceleration(&self, t: f64, out: &mut [[f64; 3]]) -> f64 {
        self.reference(t, out);
        self.acceleration(t)
    }

    /// Whether [`reference`](CartMotion::reference) is the exact model's own response to this
    /// motion (an exact-model design), rather than the linear model's (a linear design). The
    /// simulator then integrates the deviation from it by default, which is more accurate.
    /// Default: `false`.
    fn reference_is_exact(&self) -> bool {
        false
    }

    /// Whether [`reference`](CartMotion::reference) is interpolated between samples of an
    /// integration (a shooting design's angles) rather than evaluated from a formula: its
    /// second derivative then has a kink at every sample, which an adaptive integrator of the
    /// deviation from it must resolve step by step, so the simulator integrates the
    /// coordinates themselves by default. Default: `false`.
    fn reference_is_sampled(&self) -> bool {
        false
    }

    /// The plant the motion was designed for.
    fn plant(&self) -> &dyn Plant;

    /// The rope's length as a second input channel, when the motion hoists the load
    /// (`docs/theory.md` §11.1): the simulators then integrate the crane with l(t) prescribed
    /// instead of the plant's constant length. Default `None`.
    fn rope(&self) -> Option<&crate::hoist::HoistProfile> {
        None
    }

    /// A short label for reports (the ansatz name).
    fn label(&self) -> String;

    /// The report's cart figures: by default [`CartFigures::measure`] on
    /// [`CartFigures::DEFAULT_POINTS`] instants; a motion that can find each peak's top on
    /// itself (an exact design, from its angle and its panels) overrides this with the true
    /// extrema, which no grid of samples undershoots.
    fn cart_figures(&self) -> CartFigures {
        CartFigures::measure(self, CartFigures::DEFAULT_POINTS)
    }
}

/// Peak and range figures of a cart motion, measured on a dense grid with parabolic
/// refinement of each peak.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CartFigures {
    /// max |x0'|, m/s.
    pub peak_velocity: f64,
    /// max |x0''|, m/s².
    pub peak_acceleration: f64,
    /// max |x0'''|, m/s³.
    pub peak_jerk: f64,
    /// min x0, m (negative when the cart first backs up).
    pub min_position: f64,
    /// max x0, m (above d when it overshoots).
    pub max_position: f64,
    /// x0(tf), m.
    pub final_position: f64,
    /// x0'(tf), m/s.
    pub final_velocity: f64,
}

impl CartFigures {
    /// Grid used by [`CartFigures::measure`] when none is given.
    pub const DEFAULT_POINTS: usize = 4001;

    /// Measures `motion` on `points` evenly spaced instants of `[0, tf]` (at least 3).
    pub fn measure(motion: &(impl CartMotion + ?Sized), points: usize) -> Self {
        let points = points.max(3);
        let tf = motion.duration();
        // The end samples are taken just inside [0, tf]: a motion is at rest outside, and a
        // design whose jerk (or acceleration) steps at the ends must report the one-sided value
        // there, not a zero that would also bend the parabolic refinement of its neighbours.
        let inside = tf * 1e-12;
        // each figure's largest sample and its neighbours are kept as the samples stream by:
        // the report's thousands of states need no buffer (and none of its page faults)
        let mut peaks = [RunningMax::default(); 5];
        for i in 0..points {
            let t = tf * i as f64 / (points - 1) as f64;
            let s = motion.cart(t.clamp(inside, tf - inside));
            let values = [
                s.velocity.abs(),
                s.acceleration.abs(),
                s.jerk.abs(),
                -s.position,
                s.position,
            ];
            for (peak, v) in peaks.iter_mut().zip(values) {
                peak.push(v);
            }
        }
        Self::from_peaks(peaks.map(|p| p.refined()), &motion.cart(tf))
    }

    /// The figures from the peaks of |x0'|, |x0''|, |x0'''|, −x0 and x0 (in that order, SI
    /// units) and the motion's state at tf.
    pub fn from_peaks(peaks: [f64; 5], last: &CartState) -> Self {
        let [v, a, j, back, ahead] = peaks;
        Self {
            peak_velocity: v,
            peak_acceleration: a,
            peak_jerk: j,
            min_position: -back,
            max_position: ahead,
            final_position: last.position,
            final_velocity: last.velocity,
        }
    }
}

/// [`refined_max`] of a sequence seen one value at a time: its largest value (the last of
/// equals, as `Iterator::max_by` picks), the values beside it, and whether it was the first
/// or, so far, the last.
#[derive(Debug, Clone, Copy, Default)]
struct RunningMax {
    /// Values seen.
    seen: usize,
    /// The largest so far, its index, and its neighbours (the one after only once seen).
    max: f64,
    at: usize,
    before: f64,
    after: Option<f64>,
    /// The values two before and two after the largest (when there are).
    before2: Option<f64>,
    after2: Option<f64>,
    /// The value seen last and the one before it.
    previous: f64,
    previous2: Option<f64>,
}

impl RunningMax {
    fn push(&mut self, v: f64) {
        let i = self.seen;
        if i > 0 && self.at + 1 == i {
            self.after = Some(v);
        }
        if i > 1 && self.at + 2 == i {
            self.after2 = Some(v);
        }
        // as max_by with partial_cmp: a later value replaces the best unless the best is
        // strictly greater (incomparable counts as equal)
        let keep = i > 0 && self.max.partial_cmp(&v) == Some(std::cmp::Ordering::Greater);
        if !keep {
            (self.max, self.at, self.before, self.after) = (v, i, self.previous, None);
            (self.before2, self.after2) = (self.previous2.filter(|_| i > 1), None);
        }
        self.previous2 = (i > 0).then_some(self.previous);
        self.previous = v;
        self.seen += 1;
    }

    /// As [`refined_max`] of the values seen (at least one).
    fn refined(&self) -> f64 {
        let m = self.max;
        let Some(c) = self.after.filter(|_| self.at > 0) else {
            return m;
        };
        parabola_top([
            self.before2,
            Some(self.before),
            Some(m),
            Some(c),
            self.after2,
        ])
    }
}

/// The top of the parabola through the middle three of five samples `f` at equal steps (the
/// outer two, where there are, check it), never below the middle one; the middle one itself
/// when the three do not bend down, or when the parabola misses the outer sample on its top's
/// side by more than a quarter of its own bend there (`|γ| x²`): there the samples do not bend
/// like a parabola (a plateau ending, as an input that leaves its bound, or a corner) and its
/// top would be an artefact of the sampling. A smooth peak misses by `O(h)` of its bend, so
/// its parabola is kept even where the top is close to a sample.
fn parabola_top(f: [Option<f64>; 5]) -> f64 {
    let [far_before, Some(a), Some(b), Some(c), far_after] = f else {
        unreachable!("the middle three samples are given")
    };
    let denom = a - 2.0 * b + c;
    if denom >= 0.0 {
        return b;
    }
    let v = b - (a - c) * (a - c) / (8.0 * denom);
    // p(x) = b + β x + γ x², x in steps from the middle sample, its top at x = −β / 2γ
    let (beta, gamma) = (0.5 * (c - a), 0.5 * denom);
    let (x, far) = if beta > 0.0 {
        (2.0, far_after)
    } else {
        (-2.0, far_before)
    };
    if let Some(far) = far {
        if (b + beta * x + gamma * x * x - far).abs() > 0.25 * gamma.abs() * x * x {
            return b;
        }
    }
    v.max(b)
}

/// max |f_i| with a parabola through the largest sample and its neighbours.
pub fn refined_peak(f: &[f64]) -> f64 {
    let abs: Vec<f64> = f.iter().map(|v| v.abs()).collect();
    refined_max(&abs)
}

/// max f_i with a parabola through the largest sample and its neighbours (never below the
/// largest sample, and the largest sample itself where the samples beside do not bend like a
/// parabola: a plateau's end or a corner).
pub fn refined_max(f: &[f64]) -> f64 {
    let (i, &m) = f
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.partial_cmp(b.1).unwrap_or(std::cmp::Ordering::Equal))
        .expect("non-empty");
    if i == 0 || i + 1 == f.len() {
        return m;
    }
    parabola_top([
        i.checked_sub(2).map(|k| f[k]),
        Some(f[i - 1]),
        Some(m),
        Some(f[i + 1]),
        f.get(i + 2).copied(),
    ])
}
