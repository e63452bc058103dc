//! Evenly spaced ranges `A:B:N` of a swept parameter (tf, d, l, ω tf), checked on
//! construction so that no sweep starts on a range it cannot sample.

use serde::Serialize;

use crate::error::SweepError;

/// `points` evenly spaced values from `start` to `end` inclusive.
///
/// ```
/// use sta_sweep::Grid;
/// let g: Grid = Grid::parse("d", "1:12:12")?;
/// assert_eq!(g.values()[11], 12.0);
/// assert!(Grid::parse("d", "3:1:5").is_err()); // A > B
/// assert!(Grid::parse("d", "1:3:0").is_err()); // N = 0
/// assert!(Grid::new("l", f64::NAN, 1.0, 3).is_err());
/// # Ok::<(), sta_sweep::SweepError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Grid {
    start: f64,
    end: f64,
    points: usize,
}

impl Grid {
    /// A checked range: finite ends, `start ≤ end`, `points ≥ 1`; `points = 1` requires
    /// `start = end`, and `start = end` requires `points = 1`.
    pub fn new(name: &str, start: f64, end: f64, points: usize) -> Result<Self, SweepError> {
        let spec = format!(
            "{}:{}:{points}",
            sta_core::number_text(start),
            sta_core::number_text(end)
        );
        let bad = |reason: &str| SweepError::InvalidRange {
            name: name.to_string(),
            spec: spec.clone(),
            reason: reason.to_string(),
        };
        if !start.is_finite() || !end.is_finite() {
            return Err(bad("both ends must be finite numbers"));
        }
        if start > end {
            return Err(bad("the start must not exceed the end (A <= B)"));
        }
        if points == 0 {
            return Err(bad("the number of points must be at least 1"));
        }
        if points == 1 && start != end {
            return Err(bad("one point needs A = B (or use N >= 2)"));
        }
        if points > 1 && start == end {
            return Err(bad("A = B gives a single point: use N = 1"));
        }
        Ok(Self { start, end, points })
    }

    /// Parses `A:B:N` (or a single value `A`, meaning `A:A:1`).
    pub fn parse(name: &str, spec: &str) -> Result<Self, SweepError> {
        let bad = |reason: &str| SweepError::InvalidRange {
            name: name.to_string(),
            spec: spec.to_string(),
            reason: reason.to_string(),
        };
        let parts: Vec<&str> = spec.split(':').map(str::trim).collect();
        let num = |s: &str| {
            s.parse::<f64>()
                .map_err(|_| bad(&format!("'{s}' is not a number")))
        };
        match parts.as_slice() {
            [a] => {
                let a = num(a)?;
                Self::new(name, a, a, 1)
            }
            [a, b, n] => {
                let n = n
                    .parse::<usize>()
                    .map_err(|_| bad(&format!("'{n}' is not a non-negative integer count")))?;
                Self::new(name, num(a)?, num(b)?, n).map_err(|e| match e {
                    SweepError::InvalidRange { reason, .. } => bad(&reason),
                    e => e,
                })
            }
            _ => Err(bad("expected A:B:N (start:end:points) or a single value")),
        }
    }

    /// First value.
    pub fn start(&self) -> f64 {
        self.start
    }

    /// Last value.
    pub fn end(&self) -> f64 {
        self.end
    }

    /// Number of values.
    pub fn points(&self) -> usize {
        self.points
    }

    /// The `i`-th value (`i < points`); the last is exactly `end`.
    pub fn value(&self, i: usize) -> f64 {
        if self.points == 1 {
            return self.start;
        }
        if i + 1 == self.points {
            return self.end;
        }
        self.start + (self.end - self.start) * i as f64 / (self.points - 1) as f64
    }

    /// All values.
    pub fn values(&self) -> Vec<f64> {
        (0..self.points).map(|i| self.value(i)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_rejects() {
        let g = Grid::parse("l", "2:20:10").unwrap();
        assert_eq!(
            g.values(),
            (1..=10).map(|k| 2.0 * k as f64).collect::<Vec<_>>()
        );
        assert_eq!(Grid::parse("l", "5").unwrap().values(), vec![5.0]);
        for (spec, needle) in [
            ("3:1:4", "A <= B"),
            ("1:3:0", "at least 1"),
            ("1:3", "A:B:N"),
            ("x:3:2", "not a number"),
            ("1:3:-2", "integer"),
            ("nan:3:2", "finite"),
            ("1:inf:2", "finite"),
            ("1:1:3", "N = 1"),
            ("1:2:1", "A = B"),
        ] {
            let e = Grid::parse("d", spec).unwrap_err().to_string();
            assert!(e.contains(needle), "{spec}: {e}");
            assert!(e.contains("d = "), "{e}");
        }
    }
}
