//! The settings of the exact design by shooting (`docs/theory.md` §8: the segments of (T8.2),
//! the tolerances of the defects and of the integrations (T8.3)–(T8.5), continuation (T8.6),
//! robustness (T8.7), limits and a time budget), with their documented defaults and their
//! validation before a solve.

use sta_core::Deadline;

use super::continuation::Continuation;
use super::error::ShootingError;

/// Settings of a [`ShootingDesign`](super::ShootingDesign), with documented defaults (`ShootingSettings::default()`).
#[derive(Debug, Clone, PartialEq)]
pub struct ShootingSettings {
    /// Number of shooting segments `S`; `None` (default) chooses
    /// `max(⌈segments_per_radian · ω_N · tf⌉, m/2 + 3)` with `ω_N` the fastest mode and `m`
    /// the state dimension.
    pub segments: Option<usize>,
    /// Segments per radian of the fastest mode when `segments` is automatic. Default 0.5
    /// (segments of length `2/ω_N`: an unstable mode grows by `e²` at most over one, so
    /// each segment's sensitivities stay well conditioned, and the input keeps few knots).
    pub segments_per_radian: f64,
    /// The linear design's basis (`sta_core::bases::from_name`); `None` (default) is
    /// the unique polynomial of (T7.6) of degree `2·deg P + 3` (`poly:7` for one link, `poly:11`
    /// for two, `poly:15` for three, `bernstein:19` for four: `sta_core::bases::unique_polynomial`); robust, `bernstein:(2·deg P + 11 + 2·modes)`
    /// (`bernstein:23` for two links, `bernstein:29` for three).
    pub linear_basis: Option<String>,
    /// Largest matching/end defect accepted, rad or rad/s. Default 1e-10; once it is met, up
    /// to three least-norm Newton steps polish the defects while each divides them by ten (on
    /// an inverted chain a defect reaches the end state amplified by `e^{ω_N (tf − t_j)}`).
    pub tol_defect: f64,
    /// Largest last step of the spline coefficients, relative to the input's RMS, for
    /// [`ShootingStatus::Solved`](super::ShootingStatus::Solved). Default 1e-6.
    pub tol_step: f64,
    /// SQP iterations per solve (per continuation step). Default 40.
    pub max_iterations: usize,
    /// Largest defect at which the iteration may finish with least-norm Newton steps when the
    /// least-energy steps converge slowly (T8.5); the status is then
    /// [`ShootingStatus::Feasible`](super::ShootingStatus::Feasible) unless the last least-energy step met `tol_step`. Default
    /// 1e-7.
    pub restore_defect: f64,
    /// Relative tolerance of the residual integrations. Default 1e-13.
    pub rtol: f64,
    /// Absolute tolerance of the residual integrations. Default 1e-15.
    pub atol: f64,
    /// Relative (and absolute) tolerance of the sensitivity integrations. Default 1e-8.
    pub sensitivity_rtol: f64,
    /// Continuation in `d`. Default [`Continuation::Auto`].
    pub continuation: Continuation,
    /// Budget of continuation attempts (successful and failed). Default 60.
    pub max_continuation_steps: usize,
    /// Make the final state insensitive to first order to a common relative length error
    /// (T8.7). Default false. The start is then the least-energy robust linear design
    /// (`bernstein:(2·deg P + 3 + 2·modes + 8)` with the robustness conditions (T7.7)) and the
    /// iteration takes least-norm Newton steps from it (status [`ShootingStatus::Feasible`](super::ShootingStatus::Feasible)).
    pub robust: bool,
    /// Largest |θ_i| on every link, radians; `None` (default): only the fall at 90° stops.
    pub theta_max: Option<f64>,
    /// Largest |x0''|, m/s²; `None` (default): no limit.
    pub a_max: Option<f64>,
    /// Smallest cart position, m; `None` (default): no limit.
    pub x_min: Option<f64>,
    /// Largest cart position, m; `None` (default): no limit.
    pub x_max: Option<f64>,
    /// Wall-time budget; default none. Checked between SQP iterations, line-search trials and
    /// continuation attempts: when it runs out the solve stops with
    /// [`ShootingFailure::TimeBudget`](super::ShootingFailure::TimeBudget), naming the iterations and the defect it reached.
    pub deadline: Deadline,
}

impl Default for ShootingSettings {
    fn default() -> Self {
        Self {
            segments: None,
            segments_per_radian: 0.5,
            linear_basis: None,
            tol_defect: 1e-10,
            tol_step: 1e-4,
            max_iterations: 40,
            restore_defect: 1e-7,
            rtol: 1e-13,
            atol: 1e-15,
            sensitivity_rtol: 1e-8,
            continuation: Continuation::Auto,
            max_continuation_steps: 60,
            robust: false,
            theta_max: None,
            a_max: None,
            x_min: None,
            x_max: None,
            deadline: Deadline::none(),
        }
    }
}

impl ShootingSettings {
    pub(super) fn validate(&self) -> Result<(), ShootingError> {
        let bad = |name, value, reason| {
            Err(ShootingError::InvalidInput {
                name,
                value,
                reason,
            })
        };
        let positive = |x: f64| x.is_finite() && x > 0.0;
        if let Some(s) = self.segments {
            if s < 2 {
                return bad("segments", s as f64, "needs at least 2 segments");
            }
        }
        for (name, v) in [
            ("segments_per_radian", self.segments_per_radian),
            ("tol_defect", self.tol_defect),
            ("tol_step", self.tol_step),
            ("restore_defect", self.restore_defect),
            ("rtol", self.rtol),
            ("atol", self.atol),
            ("sensitivity_rtol", self.sensitivity_rtol),
        ] {
            if !positive(v) {
                return bad(name, v, "must be positive and finite");
            }
        }
        if self.max_iterations == 0 {
            return bad("max_iterations", 0.0, "must be at least 1");
        }
        if let Continuation::Steps(0) = self.continuation {
            return bad("continuation", 0.0, "needs at least one step");
        }
        if let Some(t) = self.theta_max {
            if !(positive(t) && t <= std::f64::consts::FRAC_PI_2) {
                return bad("theta_max", t.to_degrees(), "must lie in (0, 90] degrees");
            }
        }
        if let Some(a) = self.a_max {
            if !positive(a) {
                return bad("a_max", a, "must be positive and finite");
            }
        }
        for (name, v) in [("x_min", self.x_min), ("x_max", self.x_max)] {
            if let Some(v) = v {
                if !v.is_finite() {
                    return bad(name, v, "must be finite");
                }
            }
        }
        if let (Some(lo), Some(hi)) = (self.x_min, self.x_max) {
            if lo >= hi {
                return bad("x_min", lo, "must be below x_max");
            }
        }
        Ok(())
    }
}
