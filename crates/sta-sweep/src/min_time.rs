//! The shortest move under limits: the least duration tf for which a design meeting every
//! limit exists (`docs/theory.md` §4.6 for the limits, §3 for Θ when a final excitation is
//! limited too).
//!
//! Feasibility is decided by the caller (a design is attempted at tf and checked); this module
//! only searches. [`kinematic_lower_bound`] gives a duration no rest-to-rest move of distance d
//! can beat under the speed, acceleration and jerk limits (the time-optimal bang-bang profile
//! of a triple integrator, (T4.12) of §4.12), so the search starts where infeasibility is
//! proven. From there [`min_time`] grows tf geometrically until a design is feasible, bisects
//! the last step down to `xtol`, and then checks honestly: the design at the returned tf is
//! feasible, and the one at `tf − xtol` is not. Feasibility need not be monotone (Θ(tf) oscillates, for example): when
//! the check below fails, the search goes on below, so the returned tf always has a verified
//! infeasible point `xtol` below it.

use serde::Serialize;
use thiserror::Error;

/// What the search can fail with.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MinTimeError {
    /// A search setting is out of its domain.
    #[error("invalid {name} = {}: {reason}", sta_core::number_text(*.value))]
    InvalidInput {
        /// Setting name as the CLI spells it.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// Why.
        reason: &'static str,
    },
    /// No duration up to `tf_max` gave a feasible design.
    #[error(
        "no solution found up to tf = {} s (last attempt: {last_reason}){advice}",
        sta_core::number_text(*.tf_max)
    )]
    NoSolution {
        /// The longest duration tried, s.
        tf_max: f64,
        /// Why the last attempt was infeasible: the constraint that stopped the search.
        last_reason: String,
        /// The caller's addition (`; the least Θ reached was …`), or empty.
        advice: String,
    },
    /// A design was feasible at the start of the search, so the least tf lies below it.
    #[error(
        "a design is already feasible at the lower end tf = {} s and at every duration \
         down to {} s: lower --tf-min",
        sta_core::number_text(*.tf_lower),
        sta_core::number_text(*.tf_floor)
    )]
    FeasibleAtLowerEnd {
        /// The start of the search, s.
        tf_lower: f64,
        /// The shortest duration tried, s.
        tf_floor: f64,
    },
    /// A design is feasible at the floor of the search (the `--tf-min` asked for, or a bound
    /// no move can beat), so the least tf is not above it and the search may not go lower.
    #[error(
        "a design is already feasible at {what} = {} s, the shortest duration the search may \
         try: the least tf is at or below it{hint}",
        sta_core::number_text(*.floor)
    )]
    FeasibleAtFloor {
        /// The floor, s.
        floor: f64,
        /// What the floor is (`--tf-min`, …).
        what: String,
        /// What to do (`; lower --tf-min`), or empty.
        hint: String,
    },
    /// The search used up its evaluations.
    #[error("the search stopped after {0} design attempts without a verified bracket")]
    Exhausted(usize),
}

/// Whether a design at some tf meets every limit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum Verdict {
    /// A design exists and meets every limit.
    Feasible,
    /// No design was found, or the one found breaks a limit: why.
    Infeasible(String),
}

/// One attempted duration.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Attempt {
    /// Duration, s.
    pub tf: f64,
    /// The verdict there.
    pub verdict: Verdict,
}

/// How to search.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MinTimeSearch {
    /// Start of the search, s: a duration known (or expected) to be infeasible.
    pub tf_lower: f64,
    /// The longest duration tried, s.
    pub tf_max: f64,
    /// Ratio between successive durations of the bracketing scan (> 1).
    pub growth: f64,
    /// Width of the final bracket, s.
    pub xtol: f64,
    /// Most design attempts.
    pub max_attempts: usize,
    /// The shortest duration the search may try, s, and what it is (the user's `--tf-min`, a
    /// proven lower bound): the answer is never below it. `None` when the lower end is only a
    /// guess, from which the search steps down while the design there is feasible.
    pub floor: Option<(f64, &'static str)>,
}

/// The default width of the final bracket, s.
pub const DEFAULT_MIN_TIME_XTOL: f64 = 1e-4;

impl MinTimeSearch {
    /// A search from `tf_lower` up to `tf_max` with growth 1.1 and `xtol` = 1e-4 s.
    pub fn new(tf_lower: f64, tf_max: f64) -> Self {
        Self {
            tf_lower,
            tf_max,
            growth: 1.1,
            xtol: DEFAULT_MIN_TIME_XTOL,
            max_attempts: 400,
            floor: None,
        }
    }

    /// The same search, never below `tf_lower` (named `what` in messages: `--tf-min`, …).
    pub fn with_floor(mut self, what: &'static str) -> Self {
        self.floor = Some((self.tf_lower, what));
        self
    }

    fn validate(&self) -> Result<(), MinTimeError> {
        let bad = |name, value, reason| {
            Err(MinTimeError::InvalidInput {
                name,
                value,
                reason,
            })
        };
        if !(self.tf_lower.is_finite() && self.tf_lower > 0.0) {
            return bad("tf-min", self.tf_lower, "must be positive and finite");
        }
        if !(self.tf_max.is_finite() && self.tf_max > self.tf_lower) {
            return bad(
                "tf-max",
                self.tf_max,
                "must be finite and above the lower end",
            );
        }
        if !(self.growth.is_finite() && self.growth > 1.0 && self.growth <= 10.0) {
            return bad("growth", self.growth, "must be in (1, 10]");
        }
        if !(self.xtol.is_finite() && self.xtol > 0.0 && self.xtol < self.tf_lower) {
            return bad(
                "xtol",
                self.xtol,
                "must be positive and below the lower end",
            );
        }
        Ok(())
    }
}

/// The least feasible duration found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MinTime {
    /// The least duration with a feasible design, s (verified feasible).
    pub tf: f64,
    /// `tf − xtol` (or the search's floor, when that is nearer), s, verified infeasible.
    pub tf_below: f64,
    /// Why the design at `tf_below` is infeasible.
    pub below_reason: String,
    /// Every attempt, in order.
    pub attempts: Vec<Attempt>,
}

/// Searches the least feasible tf (see the module documentation). `feasible(tf)` decides one
/// duration; its errors (bad input, not infeasibility) end the search.
pub fn min_time<E: From<MinTimeError>>(
    search: &MinTimeSearch,
    mut feasible: impl FnMut(f64) -> Result<Verdict, E>,
) -> Result<MinTime, E> {
    search.validate()?;
    let mut attempts: Vec<Attempt> = Vec::new();
    let mut eval = |tf: f64, attempts: &mut Vec<Attempt>| -> Result<bool, E> {
        if attempts.len() >= search.max_attempts {
            return Err(MinTimeError::Exhausted(attempts.len()).into());
        }
        let verdict = feasible(tf)?;
        let ok = verdict == Verdict::Feasible;
        attempts.push(Attempt { tf, verdict });
        Ok(ok)
    };
    // the lower end must be infeasible; if not, step down (a guessed lower end may be too
    // high), unless it is a floor
    let mut lo = search.tf_lower;
    let floor = search.tf_lower / search.growth.powi(20);
    if let Some((tf, what)) = search.floor {
        if eval(lo, &mut attempts)? {
            return Err(MinTimeError::FeasibleAtFloor {
                floor: tf,
                what: what.into(),
                hint: if what == "--tf-min" {
                    "; lower --tf-min".into()
                } else {
                    String::new()
                },
            }
            .into());
        }
    }
    while search.floor.is_none() && eval(lo, &mut attempts)? {
        lo /= search.growth;
        if lo < floor || lo <= search.xtol {
            return Err(MinTimeError::FeasibleAtLowerEnd {
                tf_lower: search.tf_lower,
                tf_floor: lo * search.growth,
            }
            .into());
        }
    }
    // grow until feasible
    let mut hi = None;
    let mut t = lo;
    while t < search.tf_max {
        t = (t * search.growth).min(search.tf_max);
        if eval(t, &mut attempts)? {
            hi = Some(t);
            break;
        }
        lo = t;
    }
    let Some(mut hi) = hi else {
        let last_reason = match attempts.last().map(|a| &a.verdict) {
            Some(Verdict::Infeasible(r)) => r.clone(),
            _ => String::new(),
        };
        return Err(MinTimeError::NoSolution {
            tf_max: search.tf_max,
            last_reason,
            advice: String::new(),
        }
        .into());
    };
    loop {
        // bisect [lo, hi]: lo infeasible, hi feasible
        while hi - lo > 0.5 * search.xtol {
            let mid = 0.5 * (lo + hi);
            if eval(mid, &mut attempts)? {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        // the honest check just below (at the floor, which is infeasible, when that is nearer)
        let below = match search.floor {
            Some((f, _)) => (hi - search.xtol).max(f),
            None => hi - search.xtol,
        };
        if !eval(below, &mut attempts)? {
            let below_reason = match &attempts.last().expect("just pushed").verdict {
                Verdict::Infeasible(r) => r.clone(),
                Verdict::Feasible => unreachable!("checked infeasible"),
            };
            return Ok(MinTime {
                tf: hi,
                tf_below: below,
                below_reason,
                attempts,
            });
        }
        // feasible below: not monotone here; continue from the greatest infeasible duration
        // under `below`
        hi = below;
        lo = attempts
            .iter()
            .filter(|a| a.tf < below && a.verdict != Verdict::Feasible)
            .map(|a| a.tf)
            .fold(f64::NAN, f64::max);
        if lo.is_nan() {
            return Err(MinTimeError::FeasibleAtLowerEnd {
                tf_lower: search.tf_lower,
                tf_floor: below,
            }
            .into());
        }
    }
}

/// The least duration of a rest-to-rest move of distance `|d|` under the given limits on speed,
/// acceleration and jerk (`None`: unlimited): the time-optimal bang-bang profile of a triple
/// integrator. No move meeting the limits is faster, so every smooth design needs more time.
/// `None` when no kinematic limit is given (the bound is 0) or `d = 0`.
///
/// ```
/// use sta_sweep::kinematic_lower_bound;
/// // acceleration only: accelerate half way, brake half way
/// let t = kinematic_lower_bound(2.0, None, Some(1.0), None).unwrap();
/// assert!((t - 2.0 * 2f64.sqrt()).abs() < 1e-12);
/// ```
pub fn kinematic_lower_bound(
    d: f64,
    v_max: Option<f64>,
    a_max: Option<f64>,
    j_max: Option<f64>,
) -> Option<f64> {
    let dist = d.abs();
    let pos = |x: Option<f64>| x.filter(|v| v.is_finite() && *v > 0.0);
    let (v, a, j) = (pos(v_max), pos(a_max), pos(j_max));
    if dist == 0.0 || !dist.is_finite() || (v.is_none() && a.is_none() && j.is_none()) {
        return None;
    }
    // time to reach speed `vp` from rest (and, by symmetry, to stop from it)
    let ramp = |vp: f64| -> f64 {
        match (a, j) {
            (Some(a), Some(j)) if vp >= a * a / j => vp / a + a / j,
            (_, Some(j)) => 2.0 * (vp / j).sqrt(),
            (Some(a), None) => vp / a,
            (None, None) => 0.0,
        }
    };
    // distance covered speeding up to vp and stopping again (symmetric ramps)
    let ramps = |vp: f64| vp * ramp(vp);
    if let Some(v) = v {
        if ramps(v) <= dist {
            return Some(2.0 * ramp(v) + (dist - ramps(v)) / v);
        }
    }
    // the peak speed is below any speed limit: find vp with ramps(vp) = dist
    let (mut lo, mut hi) = (0.0, v.unwrap_or(1.0));
    while ramps(hi) < dist {
        hi *= 2.0;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if ramps(mid) < dist {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(2.0 * ramp(0.5 * (lo + hi)))
}

/// What the least-time optimal control reports as the duration "below" its answer: none was
/// searched, the free-final-time problem (T12.31) has no shorter duration near its optimum.
pub const FREE_FINAL_TIME: &str =
    "the free-final-time optimum on the exact model (docs/theory.md (T12.31)), one solve";

/// The least duration as the free-final-time optimal control on the exact model
/// (`--ansatz optimal`, `docs/theory.md` §12.3) instead of a search over tf: one solve, the
/// design and its duration. `tf_guess` (s) starts the iteration.
pub fn optimal_min_time(
    choice: &sta_design::DesignChoice,
    deadline: sta_core::Deadline,
    plant: &sta_design::PlantSpec,
    d: f64,
    tf_guess: f64,
) -> Result<(MinTime, sta_design::Designed), sta_design::DesignError> {
    let designed = sta_design::optimal::least_time(choice, deadline, plant, d, tf_guess)?;
    let tf = sta_core::CartMotion::duration(designed.motion());
    let found = MinTime {
        tf,
        tf_below: tf,
        below_reason: FREE_FINAL_TIME.into(),
        attempts: vec![Attempt {
            tf,
            verdict: Verdict::Feasible,
        }],
    };
    Ok((found, designed))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug)]
    struct E(MinTimeError);
    impl From<MinTimeError> for E {
        fn from(e: MinTimeError) -> Self {
            E(e)
        }
    }

    fn threshold(t0: f64) -> impl FnMut(f64) -> Result<Verdict, E> {
        move |tf| {
            Ok(if tf >= t0 {
                Verdict::Feasible
            } else {
                Verdict::Infeasible(format!("below {}", sta_core::number_text(t0)))
            })
        }
    }

    #[test]
    fn finds_a_threshold_within_xtol_and_checks_below() {
        let r = min_time(&MinTimeSearch::new(1.0, 100.0), threshold(3.21234)).unwrap();
        assert!(r.tf >= 3.21234 && r.tf - 3.21234 <= 1e-4, "{}", r.tf);
        assert!(r.tf_below < 3.21234);
    }

    #[test]
    fn a_feasible_window_below_the_bisection_is_followed() {
        // feasible on [2, 2.00005) ∪ [3, ∞): the scan lands in [3, ∞); the check below finds
        // nothing, so the result is 3 (the window lies below the scan's last infeasible point)
        let f = |tf: f64| -> Result<Verdict, E> {
            Ok(if tf >= 3.0 || (2.0..2.00005).contains(&tf) {
                Verdict::Feasible
            } else {
                Verdict::Infeasible("no".into())
            })
        };
        let r = min_time(&MinTimeSearch::new(1.0, 100.0), f).unwrap();
        assert!((r.tf - 3.0).abs() <= 1e-4);
        // feasible on [3, 3.00003) ∪ [3.00008, ∞) with a threshold hidden by the xtol check
        let g = |tf: f64| -> Result<Verdict, E> {
            Ok(if tf >= 3.00008 || (3.0..3.00003).contains(&tf) {
                Verdict::Feasible
            } else {
                Verdict::Infeasible("no".into())
            })
        };
        let r = min_time(&MinTimeSearch::new(1.0, 100.0), g).unwrap();
        assert_eq!(g(r.tf).unwrap(), Verdict::Feasible);
        assert_ne!(g(r.tf_below).unwrap(), Verdict::Feasible);
        assert!((r.tf - r.tf_below - 1e-4).abs() < 1e-12);
    }

    #[test]
    fn no_solution_and_bad_settings_are_errors() {
        let e = min_time(&MinTimeSearch::new(1.0, 10.0), threshold(50.0)).unwrap_err();
        assert!(matches!(e.0, MinTimeError::NoSolution { tf_max, .. } if tf_max == 10.0));
        let e = min_time(&MinTimeSearch::new(0.0, 10.0), threshold(5.0)).unwrap_err();
        assert!(matches!(e.0, MinTimeError::InvalidInput { .. }));
        let e = min_time(&MinTimeSearch::new(1.0, 10.0), threshold(1e-9)).unwrap_err();
        assert!(matches!(e.0, MinTimeError::FeasibleAtLowerEnd { .. }));
    }

    #[test]
    fn a_high_guess_of_the_lower_end_steps_down() {
        let r = min_time(&MinTimeSearch::new(4.0, 100.0), threshold(3.0)).unwrap();
        assert!((r.tf - 3.0).abs() <= 1e-4);
    }

    #[test]
    fn the_kinematic_bound_matches_closed_forms() {
        let d = 2.0;
        let close = |a: f64, b: f64| (a - b).abs() < 1e-9 * b;
        assert!(close(
            kinematic_lower_bound(d, Some(0.5), None, None).unwrap(),
            4.0
        ));
        let j = kinematic_lower_bound(d, None, None, Some(3.0)).unwrap();
        assert!(close(j, 4.0 * (d / 6.0f64).cbrt()));
        // v and a: cruise phase when d ≥ v²/a
        assert!(close(
            kinematic_lower_bound(d, Some(1.0), Some(1.0), None).unwrap(),
            3.0
        ));
        assert!(close(
            kinematic_lower_bound(d, Some(10.0), Some(1.0), None).unwrap(),
            2.0 * 2f64.sqrt()
        ));
        // all three: the bound grows as any limit tightens
        let all = kinematic_lower_bound(d, Some(1.0), Some(1.0), Some(2.0)).unwrap();
        assert!(all > 3.0 && all > j);
        assert!(kinematic_lower_bound(d, None, None, None).is_none());
        assert!(kinematic_lower_bound(0.0, Some(1.0), None, None).is_none());
    }

    #[test]
    fn a_floor_is_never_crossed() {
        // feasible from 6.79: a floor at 20 is feasible itself, which is an error, not 6.79
        let s = MinTimeSearch::new(20.0, 1000.0).with_floor("--tf-min");
        let e = min_time(&s, threshold(6.79)).unwrap_err();
        assert!(
            matches!(&e.0, MinTimeError::FeasibleAtFloor { floor, .. } if *floor == 20.0),
            "{e:?}"
        );
        assert!(e.0.to_string().contains("lower --tf-min"), "{}", e.0);
        // a threshold just above the floor: the check below lands on the floor
        let s = MinTimeSearch::new(3.0, 100.0).with_floor("the bound");
        let r = min_time(&s, threshold(3.00003)).unwrap();
        assert!(r.tf >= 3.00003 && r.tf_below == 3.0, "{r:?}");
    }

    proptest::proptest! {
        #[test]
        fn the_answer_is_never_below_the_floor(
            t0 in 0.01f64..50.0, start in 0.05f64..40.0, floored: bool,
        ) {
            let mut s = MinTimeSearch::new(start, 1000.0);
            if floored {
                s = s.with_floor("--tf-min");
            }
            match min_time(&s, threshold(t0)) {
                Ok(r) => {
                    proptest::prop_assert!(r.tf >= t0 && r.tf - t0 <= s.xtol, "{:?}", r);
                    proptest::prop_assert!(r.tf_below < t0);
                    if floored {
                        proptest::prop_assert!(r.tf_below >= start && r.tf > start);
                    }
                }
                Err(E(MinTimeError::FeasibleAtFloor { floor, .. })) => {
                    proptest::prop_assert!(floored && floor == start && t0 <= start);
                }
                Err(E(MinTimeError::FeasibleAtLowerEnd { .. })) => {
                    proptest::prop_assert!(!floored && t0 < start);
                }
                Err(e) => proptest::prop_assert!(false, "{:?}", e),
            }
        }

        #[test]
        fn the_kinematic_bound_grows_with_distance_and_with_tighter_limits(
            d in 0.01f64..100.0, v in 0.1f64..10.0, a in 0.1f64..10.0, j in 0.1f64..100.0,
        ) {
            let t = kinematic_lower_bound(d, Some(v), Some(a), Some(j)).unwrap();
            proptest::prop_assert!(t.is_finite() && t > 0.0);
            // no faster than cruising at v, nor than with any one limit alone
            for alone in [
                kinematic_lower_bound(d, Some(v), None, None),
                kinematic_lower_bound(d, None, Some(a), None),
                kinematic_lower_bound(d, None, None, Some(j)),
            ] {
                proptest::prop_assert!(t >= alone.unwrap() * (1.0 - 1e-9));
            }
            let farther = kinematic_lower_bound(2.0 * d, Some(v), Some(a), Some(j)).unwrap();
            let looser = kinematic_lower_bound(d, Some(2.0 * v), Some(2.0 * a), Some(2.0 * j)).unwrap();
            proptest::prop_assert!(farther > t && looser < t);
        }
    }
}
