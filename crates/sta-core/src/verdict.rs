//! What a failure says about the input: every crate's error classifies itself into a
//! [`Verdict`], and the front ends (the exit code of the command line, the Python exception,
//! the status of a design's outcome) read the verdict alone, never another crate's variants.
//! Modelled on an interior-point solver's status: infeasible, out of iterations and numerical
//! trouble are outcomes of a well-posed problem; only a bad setup is an input error.

use serde::Serialize;

/// The class of a failure, and with it the exit code of every front end: 2 when the input
/// cannot be designed or simulated as asked, 4 when the computation failed (which proves
/// nothing about the input).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// A value, a name or an option that cannot be used as given (exit 2).
    Input,
    /// The asked limits or conditions provably cannot be met: a certificate or a
    /// contradiction (exit 2).
    Infeasible,
    /// A search (Newton's method, the optimiser, a bracket of durations) found no solution,
    /// which proves nothing (exit 4).
    NoSolution,
    /// A numerical step failed: a non-finite value, an integrator that gave up, a lost accuracy
    /// (exit 4).
    Numerical,
    /// The wall-time budget ran out before the computation finished (exit 4).
    TimeBudget,
    /// A figure, a file or a stream could not be written (exit 4).
    Output,
}

impl Verdict {
    /// Whether the input is at fault (bad or provably infeasible) rather than the computation.
    pub fn is_input(self) -> bool {
        matches!(self, Verdict::Input | Verdict::Infeasible)
    }

    /// The process exit code of the rule: 2 for the input, 4 for the computation.
    pub fn exit_code(self) -> i32 {
        if self.is_input() {
            2
        } else {
            4
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Verdict;

    #[test]
    fn input_and_certified_infeasibility_exit_2_the_rest_4() {
        for v in [Verdict::Input, Verdict::Infeasible] {
            assert!(v.is_input());
            assert_eq!(v.exit_code(), 2);
        }
        for v in [
            Verdict::NoSolution,
            Verdict::Numerical,
            Verdict::TimeBudget,
            Verdict::Output,
        ] {
            assert!(!v.is_input());
            assert_eq!(v.exit_code(), 4);
        }
    }
}
