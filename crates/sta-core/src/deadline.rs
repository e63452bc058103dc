//! A wall-time budget for the iterative designs (the exact designs' Newton and SQP iterations
//! of `docs/theory.md` §5 and §8, and the sweeps that call them many times).
//!
//! Every loop of a design is bounded by a count; this bounds the product of the counts, which
//! for a plant with a fast mode or a long sweep can still be hours. A [`Deadline`] is made once
//! per command and shared by every design it makes (it is `Copy`); the loops ask
//! [`Deadline::expired`] between iterations and stop with a typed error that names what they
//! reached, never a partial answer passed off as a finished one.

use std::time::{Duration, Instant};

use crate::error::CoreError;

/// Largest budget accepted, s (a day: beyond it a budget is no bound).
pub const MAX_SECONDS: f64 = 86_400.0;

/// A point in wall time after which the iterations of a design stop (or none).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Deadline {
    /// The instant the budget started and its length; `None`: no budget.
    budget: Option<(Instant, Duration)>,
}

impl Deadline {
    /// No budget: [`expired`](Deadline::expired) is never true.
    pub fn none() -> Self {
        Self { budget: None }
    }

    /// A budget of `seconds` (s, in `(0, MAX_SECONDS]`) from now.
    pub fn after(seconds: f64) -> Result<Self, CoreError> {
        if !(seconds.is_finite() && seconds > 0.0 && seconds <= MAX_SECONDS) {
            return Err(CoreError::InvalidInput {
                name: "max_seconds",
                value: seconds,
                reason: "the time budget must be positive and at most 86400 s",
            });
        }
        Ok(Self {
            budget: Some((Instant::now(), Duration::from_secs_f64(seconds))),
        })
    }

    /// Whether the budget has run out.
    pub fn expired(&self) -> bool {
        self.budget
            .is_some_and(|(start, length)| start.elapsed() >= length)
    }

    /// The budget's length, s (`None` without one).
    pub fn seconds(&self) -> Option<f64> {
        self.budget.map(|(_, length)| length.as_secs_f64())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_budget_never_expires_and_a_spent_one_does() {
        assert!(!Deadline::none().expired());
        assert_eq!(Deadline::none().seconds(), None);
        let d = Deadline::after(1e-9).unwrap();
        std::thread::sleep(Duration::from_millis(1));
        assert!(d.expired());
        assert!(!Deadline::after(3600.0).unwrap().expired());
        assert_eq!(Deadline::after(60.0).unwrap().seconds(), Some(60.0));
    }

    #[test]
    fn budgets_out_of_range_are_refused() {
        for s in [0.0, -1.0, f64::NAN, f64::INFINITY, 1e6] {
            assert!(Deadline::after(s).is_err(), "{s}");
        }
    }
}
