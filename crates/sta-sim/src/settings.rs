//! Simulator settings: integration method, tolerances, formulation and error control, with
//! documented defaults (`docs/theory.md` §6, (T6.1)–(T6.3)).

use serde::{Deserialize, Serialize};

use crate::error::SimError;

/// Tolerances (rtol, atol) must lie below this.
pub const MAX_TOLERANCE: f64 = 1e-2;

/// Smallest absolute tolerance accepted: the state starts at rest, where an absolute
/// tolerance is all that bounds the steps, and below this DOP853 spends its whole step budget
/// in the first microseconds of the move (measured: `atol` 1e-20 needs more than 400,000
/// steps to reach 0.8 ms on a 3 s move, 1e-30 more than 100,000 to reach 3e-11 s).
pub const MIN_ATOL: f64 = 1e-18;

/// The adaptive Runge–Kutta method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// Dormand–Prince 8(5,3), the crate's own fixed-size stepper ([`crate::dop853`]): the
    /// default; ~3× fewer evaluations than Dopri5 at tight tolerances.
    #[default]
    Dop853,
    /// Dormand–Prince 5(4) from `ode_solvers`.
    Dopri5,
    /// Dormand–Prince 8(5,3) from `ode_solvers` (time carried in the state): a cross-check of
    /// [`Method::Dop853`], with the same controller settings.
    Dop853OdeSolvers,
}

impl Method {
    /// The CLI name (`dop853`, `dopri5`, `dop853-ode-solvers`).
    pub fn as_str(self) -> &'static str {
        match self {
            Method::Dop853 => "dop853",
            Method::Dopri5 => "dopri5",
            Method::Dop853OdeSolvers => "dop853-ode-solvers",
        }
    }
}

impl std::str::FromStr for Method {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "dop853" => Ok(Method::Dop853),
            "dopri5" => Ok(Method::Dopri5),
            "dop853-ode-solvers" => Ok(Method::Dop853OdeSolvers),
            _ => Err(format!(
                "unknown method '{s}' (dop853, dopri5 or dop853-ode-solvers)"
            )),
        }
    }
}

/// Which variable is integrated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Formulation {
    /// [`Deviation`](Formulation::Deviation) when the motion's reference is the exact model's
    /// own response ([`CartMotion::reference_is_exact`](sta_core::CartMotion::reference_is_exact),
    /// an exact-model design) given by a formula (not
    /// [`sampled`](sta_core::CartMotion::reference_is_sampled), as a shooting design's is) and
    /// has one entry per coordinate of the simulated plant; [`Direct`](Formulation::Direct)
    /// otherwise (linear designs: every figure of the direct form is kept). The default.
    #[default]
    Auto,
    /// The coordinates q themselves, (T1.1) / (T7.1).
    Direct,
    /// The deviation η = q − q_r from the design's predicted coordinates, (T6.1): its right-hand
    /// side vanishes with η and the nonlinearity, so relative tolerances act on a small quantity.
    /// Several orders of magnitude more accurate at the same cost. Every reported coordinate
    /// (final state, max |θ|, trace) is the total `q_r(t) + η(t)` evaluated at its instant, η
    /// from the step's interpolant.
    Deviation,
}

/// What the tolerances bound: each step's local error, or the final state's.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum ErrorControl {
    /// [`Final`](ErrorControl::Final) for an exact-model design
    /// ([`CartMotion::reference_is_exact`](sta_core::CartMotion::reference_is_exact)) integrated
    /// in the direct form, whose final state is the figure that matters and is near zero;
    /// [`Step`](ErrorControl::Step) otherwise. The default.
    #[default]
    Auto,
    /// Every step's local error within `atol + rtol |y|` (Hairer's control).
    Step,
    /// The final state's error near `atol + rtol |y|` on an unstable plant: each step's
    /// tolerances are scaled by `e^{−λ(tf − t)}` (λ the plant's fastest growth rate, `t` the
    /// step's end; at least [`MIN_WEIGHTED_RTOL`](crate::dop853::MIN_WEIGHTED_RTOL)` / rtol`),
    /// the growth its error will see by `tf` (`docs/theory.md` (T6.3)). The same as `Step` on a
    /// plant with no unstable mode. The `ode_solvers` methods take the factor of `t = 0` for
    /// the whole run.
    Final,
}

/// When a fall ends an exact run (the fall rule: some |θ_i| reaching 90° on a plant that can
/// fall, [`Plant::fallen`](sta_core::Plant::fallen)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum FallRule {
    /// The rule ends the run, unless the run starts beyond it (a swing-up from θ = 180° on
    /// an inverted plant, `docs/theory.md` (T12.10)): such a run is judged by its end state
    /// only. The default.
    #[default]
    Auto,
    /// No fall ends the run: it is judged by its end state only.
    Off,
}

impl FallRule {
    /// Whether the rule applies to a run whose start state `fallen_at_start` already is
    /// beyond the fall angle.
    pub fn applies(self, fallen_at_start: bool) -> bool {
        self == FallRule::Auto && !fallen_at_start
    }
}

/// Settings of a [`Simulator`](crate::Simulator).
///
/// | setting | default | meaning |
/// |---|---|---|
/// | `method` | [`Method::Dop853`] | integrator |
/// | `rtol` | `1e-10` | relative tolerance |
/// | `atol` | `1e-12` | absolute tolerance (rad, rad/s) |
/// | `formulation` | [`Formulation::Auto`] | q, or η = q − q_r (exact designs) |
/// | `error_control` | [`ErrorControl::Auto`] | tolerances per step, or on the final state |
/// | `max_steps` | `100_000` | accepted-step budget |
/// | `error_estimate` | `false` | also run at `rtol/100`, `atol/100` and report the difference in Θ |
/// | `fall_rule` | [`FallRule::Auto`] | whether a fall ends the run (not one that starts beyond it) |
///
/// ```
/// use sta_sim::{Method, SimSettings};
/// let s = SimSettings::default().method(Method::Dopri5).rtol(1e-12).atol(1e-14);
/// assert_eq!(s.rtol, 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SimSettings {
    /// Integrator.
    pub method: Method,
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Integrated variable.
    pub formulation: Formulation,
    /// What the tolerances bound.
    #[serde(default)]
    pub error_control: ErrorControl,
    /// Maximum number of steps.
    pub max_steps: u32,
    /// When set, every exact simulation is repeated at `rtol/100` and `atol/100` (rtol at least
    /// 1e-15) and [`Outcome::theta_error_estimate_deg`](crate::Outcome::theta_error_estimate_deg)
    /// is `|Θ(rtol) − Θ(rtol/100)|`: a figure below it is below the run's accuracy floor. Doubles
    /// (or more) the cost.
    #[serde(default)]
    pub error_estimate: bool,
    /// Whether a fall ends a run ([`FallRule`]).
    #[serde(default)]
    pub fall_rule: FallRule,
}

impl Default for SimSettings {
    fn default() -> Self {
        Self {
            method: Method::Dop853,
            rtol: 1e-10,
            atol: 1e-12,
            formulation: Formulation::Auto,
            error_control: ErrorControl::Auto,
            max_steps: 100_000,
            error_estimate: false,
            fall_rule: FallRule::Auto,
        }
    }
}

impl SimSettings {
    /// Sets the method.
    pub fn method(mut self, method: Method) -> Self {
        self.method = method;
        self
    }
    /// Sets the relative tolerance.
    pub fn rtol(mut self, rtol: f64) -> Self {
        self.rtol = rtol;
        self
    }
    /// Sets the absolute tolerance.
    pub fn atol(mut self, atol: f64) -> Self {
        self.atol = atol;
        self
    }
    /// Sets the formulation.
    pub fn formulation(mut self, formulation: Formulation) -> Self {
        self.formulation = formulation;
        self
    }
    /// Sets what the tolerances bound.
    pub fn error_control(mut self, control: ErrorControl) -> Self {
        self.error_control = control;
        self
    }
    /// Asks for the error estimate of Θ (a second run at a tighter tolerance).
    pub fn error_estimate(mut self, on: bool) -> Self {
        self.error_estimate = on;
        self
    }
    /// Sets when a fall ends a run.
    pub fn fall_rule(mut self, rule: FallRule) -> Self {
        self.fall_rule = rule;
        self
    }
    /// Sets the step budget.
    pub fn max_steps(mut self, max_steps: u32) -> Self {
        self.max_steps = max_steps;
        self
    }

    /// Checks every setting: tolerances finite, positive and below [`MAX_TOLERANCE`], rtol at
    /// least 1e-15, atol at least [`MIN_ATOL`], a positive step budget.
    pub fn validate(&self) -> Result<(), SimError> {
        for (name, v) in [("rtol", self.rtol), ("atol", self.atol)] {
            if !v.is_finite() {
                return Err(SimError::InvalidInput {
                    name,
                    value: v,
                    reason: "must be a finite number",
                });
            }
            if v <= 0.0 {
                return Err(SimError::InvalidInput {
                    name,
                    value: v,
                    reason: "must be positive",
                });
            }
            // a tolerance of a percent or more leaves figures with no significant digit in
            // the fictitious angle, amplified further by e^{ω tf} in the inverted case
            if v >= MAX_TOLERANCE {
                return Err(SimError::InvalidInput {
                    name,
                    value: v,
                    reason: "must be below 1e-2",
                });
            }
        }
        if self.atol < MIN_ATOL {
            return Err(SimError::InvalidInput {
                name: "atol",
                value: self.atol,
                reason: "below what an integration from rest can deliver in its step budget (use >= 1e-18)",
            });
        }
        if self.rtol < 1e-15 {
            return Err(SimError::InvalidInput {
                name: "rtol",
                value: self.rtol,
                reason: "below what double precision can deliver (use >= 1e-15)",
            });
        }
        if self.max_steps == 0 {
            return Err(SimError::InvalidInput {
                name: "max_steps",
                value: 0.0,
                reason: "must be positive",
            });
        }
        Ok(())
    }
}
