//! The figures of a run (`docs/theory.md` §3, (T7.8)): the exact model's [`Outcome`] — per
//! coordinate ([`LinkOutcome`]) the final state, max |q_i| between steps and the fall; the
//! fictitious angle Θ (T3.2) / (T7.8) and the excitation energy — the linear model's (T1.2) /
//! (T7.3) [`LinearOutcome`], the integrator's [`Stats`], and the sampled [`Trace`] of both models.

use serde::Serialize;

use crate::ends::EndStateError;
use crate::fictitious::FictitiousAngle;
use crate::settings::{ErrorControl, Formulation};

/// Integrator statistics.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
pub struct Stats {
    /// Right-hand-side evaluations.
    pub evaluations: u32,
    /// Accepted steps.
    pub accepted_steps: u32,
    /// Rejected steps.
    pub rejected_steps: u32,
}

/// The figures of one coordinate (link i of a chain, cart outward).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LinkOutcome {
    /// q_i at the end (rad for an angle): at `tf`, or at the fall.
    pub theta_final: f64,
    /// q_i' at the end (rad/s).
    pub theta_dot_final: f64,
    /// max |q_i| over the run (rad), between steps included (up to the fall).
    pub max_abs_theta: f64,
}

/// Final figures of an exact simulation (`docs/theory.md` §3, (T7.8)).
///
/// The top-level `theta_final`, `theta_dot_final` are those of coordinate 1 (the link at the
/// cart), `max_abs_theta` the largest over all coordinates; `links` has every coordinate.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Outcome {
    /// θ_1 at the end (rad): at `tf`, or at the fall.
    pub theta_final: f64,
    /// θ_1' at the end (rad/s).
    pub theta_dot_final: f64,
    /// Θ (T3.2) / (T7.8) from the final state; out of range when the excitation exceeds the
    /// measure's range. `None` when the plant fell, or when the plant has no fictitious angle
    /// ([`Plant::excitation_range`](sta_core::Plant::excitation_range) infinite).
    pub fictitious: Option<FictitiousAngle>,
    /// max |θ_i| over the whole run and every coordinate (rad), between steps included.
    pub max_abs_theta: f64,
    /// Time at which the plant fell ([`Plant::fallen`](sta_core::Plant::fallen): some |θ_i|
    /// reached π/2 for a pendulum or chain), if it did; the run stops there.
    pub fell_at: Option<f64>,
    /// Integrator statistics (of the run whose figures are reported).
    pub stats: Stats,
    /// Every coordinate, cart outward.
    pub links: Vec<LinkOutcome>,
    /// The energy left above the rest state at the end, per unit of total mass (J/kg): ΔE of
    /// (T7.8) divided by the total mass (for the single pendulum ½ l² θ'² + g l (1 − cos θ)).
    pub excitation_energy: f64,
    /// The formulation that was integrated ([`Formulation::Auto`] resolved).
    pub formulation: Formulation,
    /// What the tolerances bounded ([`ErrorControl::Auto`] resolved).
    pub error_control: ErrorControl,
    /// `|Θ(rtol) − Θ(rtol/100)|` in degrees, from a second run at the tighter tolerance, when
    /// [`SimSettings::error_estimate`](crate::SimSettings::error_estimate) is set and Θ is
    /// defined in both runs; a Θ below it is at the run's accuracy floor. It is the tolerances'
    /// share of the error, a lower bound of the whole: the rounding of the motion's own
    /// evaluation, which no tolerance moves and an inverted chain amplifies by about
    /// `e^{ω_N tf}`, it cannot see (the inverted double chain of l = (10, 10) m, d = 0.2 m in
    /// 6 s is 4.1e-10° from a 40-digit reference at rtol 1e-12, the estimate 5.6e-11°).
    pub theta_error_estimate_deg: Option<f64>,
    /// The force on the cart that realises the move on the exact model, when the plant has a
    /// cart with a mass ([`Plant::cart_force`](sta_core::Plant::cart_force)); its keys are
    /// flattened into the report.
    #[serde(flatten)]
    pub force: Option<ForceFigures>,
    /// How far the run ended from the end state, when the simulator was given a boundary
    /// ([`Simulator::between`](crate::Simulator::between)); Θ and the excitation are then
    /// measured relative to that end state (T12.9).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub end_state_error: Option<EndStateError>,
}

/// The force on the cart over a run (`docs/theory.md` §10), for a plant whose cart has a mass.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ForceFigures {
    /// max |F(t)| over the run, N.
    pub peak_force_n: f64,
    /// `√(∫F² dt / tf)`, N.
    pub force_rms_n: f64,
    /// `∫ max(F x0', 0) dt`, J: the work the drive puts in.
    pub positive_work_j: f64,
    /// `∫ F² dt`, N² s (what a motor's copper loss follows).
    pub force_energy_n2_s: f64,
}

impl ForceFigures {
    /// How far the peak force exceeds `f_max` (N), if it does: a force limit is imposed on
    /// the linear model (T10.24), and this is its check on the model these figures are of.
    ///
    /// ```
    /// let f = sta_sim::ForceFigures {
    ///     peak_force_n: 12.0,
    ///     force_rms_n: 5.0,
    ///     positive_work_j: 3.0,
    ///     force_energy_n2_s: 50.0,
    /// };
    /// assert_eq!(f.excess_over(10.0), Some(2.0));
    /// assert_eq!(f.excess_over(12.5), None);
    /// ```
    pub fn excess_over(&self, f_max: f64) -> Option<f64> {
        (self.peak_force_n > f_max).then_some(self.peak_force_n - f_max)
    }
}

impl Outcome {
    /// Θ in degrees when defined.
    pub fn fictitious_angle_deg(&self) -> Option<f64> {
        self.fictitious.and_then(|f| f.degrees())
    }

    /// Whether the plant fell.
    pub fn fell(&self) -> bool {
        self.fell_at.is_some()
    }

    /// Whether the excitation exceeds the range of Θ.
    pub fn out_of_range(&self) -> bool {
        matches!(self.fictitious, Some(FictitiousAngle::OutOfRange { .. }))
    }
}

/// Final state of the linear model (T1.2) / (T7.3).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinearOutcome {
    /// θ_1,lin(tf), rad.
    pub theta_final: f64,
    /// θ_1,lin'(tf), rad/s.
    pub theta_dot_final: f64,
    /// Θ of that final state (measured with the plant's exact energy (T7.8)), degrees or out of
    /// range; `None` when the plant has no fictitious angle.
    pub fictitious: Option<FictitiousAngle>,
    /// Every coordinate, cart outward (`max_abs_theta` over the run).
    pub links: Vec<LinkOutcome>,
    /// Energy above rest at tf per unit of total mass (J/kg), of the linear model's final state.
    pub excitation_energy: f64,
    /// The force on the cart on the linear model (`F ≈ mass·x0'' + friction·x0' + Σ h_i q_i''`,
    /// [`Plant::cart_force_model`](sta_core::Plant::cart_force_model)), when the cart has a mass.
    #[serde(flatten)]
    pub force: Option<ForceFigures>,
    /// How far the linear model ended from the end state, when the simulator was given a
    /// boundary (T12.9).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub end_state_error: Option<EndStateError>,
}

/// The sampled series of one coordinate.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct LinkTrace {
    /// θ_i(t), rad (exact model).
    pub theta: Vec<f64>,
    /// θ_i'(t), rad/s.
    pub theta_dot: Vec<f64>,
    /// θ_i,lin(t), rad (linear model).
    pub theta_linear: Vec<f64>,
    /// θ_i,lin'(t), rad/s.
    pub theta_linear_dot: Vec<f64>,
}

/// A sampled trajectory of the exact and linear models.
///
/// `theta`, `theta_dot`, `theta_linear`, `theta_linear_dot` are coordinate 1 (the only one of
/// the single pendulum); `links[i]` has coordinate `i + 1` (so `links[0]` repeats them). When the
/// plant falls the series stop at the fall.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct Trace {
    /// Sample times, s.
    pub t: Vec<f64>,
    /// θ_1(t), rad (exact model).
    pub theta: Vec<f64>,
    /// θ_1'(t), rad/s.
    pub theta_dot: Vec<f64>,
    /// θ_1,lin(t), rad (linear model).
    pub theta_linear: Vec<f64>,
    /// θ_1,lin'(t), rad/s.
    pub theta_linear_dot: Vec<f64>,
    /// Every coordinate, cart outward.
    pub links: Vec<LinkTrace>,
    /// The force on the cart F(t), N, on the exact model (inverse dynamics (T10.20)); empty
    /// when the plant has no cart mass.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub force_n: Vec<f64>,
    /// The force on the cart on the linear model (T10.21), N; empty without a cart mass.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub force_linear_n: Vec<f64>,
}
