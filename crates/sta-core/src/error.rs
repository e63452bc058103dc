//! Typed errors of the core crate.
//!
//! Every fallible operation on user input returns [`CoreError`]; nothing in the crate panics on a
//! bad length, a non-finite number or a singular design.

use thiserror::Error;

/// What can go wrong while setting up or solving a linear design.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CoreError {
    /// A physical or numerical parameter is out of its domain (`l ≤ 0`, `tf ≤ 0`, NaN, …).
    #[error("invalid {name} = {}: {reason}", number_text(*.value))]
    InvalidInput {
        /// Parameter name as the user spells it (`l`, `tf`, …).
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// An ansatz name or parameter that does not describe a known basis.
    #[error("invalid ansatz '{name}': {reason}")]
    InvalidAnsatz {
        /// The name given.
        name: String,
        /// Why it is rejected.
        reason: String,
    },
    /// Some conditions contradict the others: no coefficients meet them all.
    #[error(
        "inconsistent conditions: '{condition}' conflicts with {} (residual {residual:.3e})",
        conflicts_with.join(", ")
    )]
    InconsistentConditions {
        /// The condition that cannot be met once the earlier ones are.
        condition: String,
        /// The earlier conditions it depends on.
        conflicts_with: Vec<String>,
        /// Its residual at the best solution of the others.
        residual: f64,
    },
    /// Fewer coefficients than independent conditions: the ansatz has no room for them.
    #[error(
        "the ansatz '{ansatz}' has {coefficients} coefficients but {conditions} independent conditions \
         ({extra}); use a basis with room, e.g. {suggestion}"
    )]
    NotEnoughFreedom {
        /// Ansatz name.
        ansatz: String,
        /// Number of coefficients of the ansatz.
        coefficients: usize,
        /// Number of independent conditions asked for.
        conditions: usize,
        /// The conditions that do not fit.
        extra: String,
        /// A basis that has room.
        suggestion: String,
    },
    /// A numerical step failed (a non-finite result, a singular reduced problem).
    #[error("numerical failure: {0}")]
    Numerical(String),
    /// The finished motion does not meet one of its own end conditions to
    /// [`crate::motion::END_CONDITION_TOLERANCE`]: the design is not what it claims to be
    /// (rounding beyond repair, e.g. α ≫ d when ω tf ≪ 1).
    #[error(
        "the finished motion misses its end condition {condition}: {value:e} {unit} against {target:e} {unit} \
         (error {relative:e} relative to {scale:e} {unit}, tolerance {tolerance:e})"
    )]
    EndCondition {
        /// Which condition, e.g. `x0(tf) = d`.
        condition: &'static str,
        /// The value on the finished motion.
        value: f64,
        /// Its target.
        target: f64,
        /// The scale the error is measured against.
        scale: f64,
        /// `|value − target| / scale` (NaN when the value is not finite).
        relative: f64,
        /// The tolerance.
        tolerance: f64,
        /// Unit of value, target and scale.
        unit: &'static str,
    },
}

impl CoreError {
    /// What the error says about the input: conditions that contradict each other or leave
    /// the ansatz no room are the description's fault, like a bad value (exit 2); a failed
    /// numerical step is the computation's (exit 4).
    pub fn verdict(&self) -> crate::Verdict {
        match self {
            CoreError::InvalidInput { .. }
            | CoreError::InvalidAnsatz { .. }
            | CoreError::InconsistentConditions { .. }
            | CoreError::NotEnoughFreedom { .. } => crate::Verdict::Input,
            CoreError::Numerical(_) | CoreError::EndCondition { .. } => crate::Verdict::Numerical,
        }
    }

    /// Whether the error is a numerical failure (the input was acceptable, the computation was
    /// not) rather than an input that cannot be designed as asked.
    pub fn is_numerical(&self) -> bool {
        !self.verdict().is_input()
    }
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, CoreError> {
    if !value.is_finite() {
        return Err(CoreError::InvalidInput {
            name,
            value,
            reason: "must be a finite number",
        });
    }
    if value <= 0.0 {
        return Err(CoreError::InvalidInput {
            name,
            value,
            reason: "must be positive",
        });
    }
    Ok(value)
}

/// Checks that `value` is finite and not negative.
pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<f64, CoreError> {
    if value < 0.0 {
        return Err(CoreError::InvalidInput {
            name,
            value,
            reason: "must not be negative",
        });
    }
    finite(name, value)
}

/// Checks that `value` is finite.
pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64, CoreError> {
    if !value.is_finite() {
        return Err(CoreError::InvalidInput {
            name,
            value,
            reason: "must be a finite number",
        });
    }
    Ok(value)
}

/// A number as messages and descriptions show it: as written (`9.81`, `0.5`) where that is
/// short, in exponent form (`1e308`, `5e-324`) otherwise, so that no message spells out the
/// 309 digits of `1e308`'s plain form.
pub fn number_text(x: f64) -> String {
    let a = x.abs();
    if a == 0.0 || !a.is_finite() || (1e-4..1e6).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// A number as headers and labels show it: [`number_text`] of the value rounded to six
/// significant digits, so that a derived value reads `0.166667` where its full form would be
/// `0.16666666666666666`, and a value as written (`9.81`, `10`) stays as written.
pub fn header_number_text(x: f64) -> String {
    if !x.is_finite() || x == 0.0 {
        return number_text(x);
    }
    // the exponent form rounds to significant digits; parsed back, it prints as written
    let rounded: f64 = format!("{x:.5e}").parse().unwrap_or(x);
    number_text(rounded)
}

#[cfg(test)]
mod number_text_tests {
    use super::{header_number_text, number_text};

    #[test]
    fn header_numbers_have_six_significant_digits_at_most() {
        assert_eq!(header_number_text(1.0 / 6.0), "0.166667");
        assert_eq!(header_number_text(9.81), "9.81");
        assert_eq!(header_number_text(10.0), "10");
        assert_eq!(header_number_text(-2.0 / 3.0 * 1e-7), "-6.66667e-8");
        assert_eq!(header_number_text(123456789.0), "1.23457e8");
        assert_eq!(header_number_text(0.0), "0");
        assert_eq!(header_number_text(f64::NAN), "NaN");
    }

    #[test]
    fn short_numbers_as_written_and_extremes_in_exponent_form() {
        assert_eq!(number_text(9.81), "9.81");
        assert_eq!(number_text(-0.5), "-0.5");
        assert_eq!(number_text(0.0), "0");
        assert_eq!(number_text(1e308), "1e308");
        assert_eq!(number_text(1e-308), "1e-308");
        assert_eq!(number_text(18446744073709551615.0), "1.8446744073709552e19");
        assert_eq!(number_text(f64::INFINITY), "inf");
    }
}
