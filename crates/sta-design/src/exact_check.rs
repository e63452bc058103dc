//! Every answer checked where it has to hold: the final excitation Θ of a design on the exact
//! (nonlinear) model, and on the true plant when it differs from the design's model
//! (`docs/theory.md` (T3.2) for the pendulum, (T7.8) for a chain).
//!
//! A linear design is exact only for the linear model; on an inverted pendulum with a short
//! link and a fast move it can leave 15° on the exact one (a lab cart-pole: l = 0.3 m,
//! d = 0.2 m in about 1 s). `design`, `min-time`, `optimal-tf` and `export` report this check,
//! and beyond a tolerance (default [`DEFAULT_THETA_FINAL_MAX_DEG`]) say so in one line that
//! names what holds instead ([`ExactCheck::advice`]).

use serde::Serialize;
use sta_core::{CartMotion, Plant};
use sta_sim::{SimError, Simulator};

/// The default tolerance on Θ after the move, deg.
pub const DEFAULT_THETA_FINAL_MAX_DEG: f64 = 1.0;

/// Θ after the move on the exact model (and on the true plant), against a tolerance.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExactCheck {
    /// Θ on the exact model of the design's plant, deg; `None` when it falls or leaves the
    /// range where Θ is defined.
    pub fictitious_angle_deg: Option<f64>,
    /// When the exact model falls (a link past 90° from upright), s.
    pub fell_at_s: Option<f64>,
    /// Θ on the true plant (`--plant-l`, `--plant-m`, `--plant-g`), deg; `None` (and left
    /// out of JSON) without one or when it falls.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub plant_fictitious_angle_deg: Option<f64>,
    /// When the true plant falls, s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub plant_fell_at_s: Option<f64>,
    /// The tolerance, deg.
    pub theta_final_max_deg: f64,
    /// Whether Θ is within the tolerance on the model and on the true plant (true, with
    /// nothing to check, for a plant without a fictitious angle that does not fall).
    pub within: bool,
    /// Whether the plant has a fictitious angle at all (a plant kind may not: its
    /// [`Plant::excitation_range`] is infinite); left out of JSON when it has.
    #[serde(skip_serializing_if = "is_true")]
    pub theta_defined: bool,
    /// The peak force on the cart on the exact model of the design's plant, N, when its cart
    /// has a mass (`docs/theory.md` §10.3); left out of JSON otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub peak_force_n: Option<f64>,
    /// The force limit the design was made under (`--f-max`, imposed on the linear force
    /// model), N; left out of JSON without one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub f_max_n: Option<f64>,
    /// Whether the exact model's peak force is within `f_max_n` (to 1e-9 relative); left out
    /// of JSON without a limit.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub force_within: Option<bool>,
}

fn is_true(b: &bool) -> bool {
    *b
}

impl ExactCheck {
    /// Simulates `motion` on the exact `model` (and on `truth`, when given) with `sim` and
    /// compares Θ with `tolerance_deg`.
    pub fn run(
        motion: &dyn CartMotion,
        model: &(dyn Plant + 'static),
        truth: Option<&(dyn Plant + 'static)>,
        sim: &Simulator,
        tolerance_deg: f64,
    ) -> Result<Self, SimError> {
        let on = |plant: &(dyn Plant + 'static)| -> Result<_, SimError> {
            let out = sim.simulate(motion, plant)?;
            Ok((
                out.fictitious_angle_deg().filter(|t| t.is_finite()),
                out.fell_at,
                out.force.map(|f| f.peak_force_n),
            ))
        };
        let (theta, fell, peak_force) = on(model)?;
        let (plant_theta, plant_fell, _) = match truth {
            Some(p) => on(p)?,
            None => (None, None, None),
        };
        let defined = model.excitation_range().is_finite()
            && truth.is_none_or(|t| t.excitation_range().is_finite());
        if !defined {
            return Ok(Self {
                fictitious_angle_deg: None,
                fell_at_s: fell,
                plant_fictitious_angle_deg: None,
                plant_fell_at_s: plant_fell,
                theta_final_max_deg: tolerance_deg,
                within: fell.is_none() && plant_fell.is_none(),
                theta_defined: false,
                peak_force_n: peak_force,
                f_max_n: None,
                force_within: None,
            });
        }
        let ok = |t: Option<f64>| t.is_some_and(|t| t <= tolerance_deg);
        Ok(Self {
            fictitious_angle_deg: theta,
            fell_at_s: fell,
            plant_fictitious_angle_deg: plant_theta,
            plant_fell_at_s: plant_fell,
            theta_final_max_deg: tolerance_deg,
            within: ok(theta) && (truth.is_none() || ok(plant_theta)),
            theta_defined: true,
            peak_force_n: peak_force,
            f_max_n: None,
            force_within: None,
        })
    }

    /// The same check with the force limit `f_max` (N) the design was made under, compared
    /// with the exact model's peak force: a limit imposed on the linear force model can be
    /// exceeded on the exact one, and that is reported, not hidden.
    pub fn with_force_limit(mut self, f_max: Option<f64>) -> Self {
        self.f_max_n = f_max;
        self.force_within = match (f_max, self.peak_force_n) {
            (Some(limit), Some(peak)) => Some(peak <= limit * (1.0 + 1e-9)),
            _ => None,
        };
        self
    }

    /// One line when the exact model's peak force exceeds the design's force limit.
    pub fn force_advice(&self) -> Option<String> {
        match (self.force_within, self.peak_force_n, self.f_max_n) {
            (Some(false), Some(peak), Some(limit)) => Some(format!(
                "the exact model needs a peak force of {} N, above --f-max {} N (the limit \
                 holds on the linear force model): lower --f-max or lengthen the move",
                short(peak),
                sta_core::number_text(limit)
            )),
            _ => None,
        }
    }

    /// One line for the user when Θ is beyond the tolerance, naming what holds instead: the
    /// exact design for a linear design that fails on its own exact model, a robust design or
    /// feedback (`sta track`) for a true plant that differs. `None` within the tolerance.
    pub fn advice(&self, exact_design: bool) -> Option<String> {
        if self.within {
            return None;
        }
        let tol = sta_core::number_text(self.theta_final_max_deg);
        let what = |theta: Option<f64>, fell: Option<f64>| match (theta, fell) {
            (_, Some(t)) => format!("falls at t = {} s", short(t)),
            (Some(th), None) => format!("is left with Θ = {} deg", short(th)),
            (None, None) => "ends out of the range where Θ is defined".into(),
        };
        let model_ok = self
            .fictitious_angle_deg
            .is_some_and(|t| t <= self.theta_final_max_deg);
        Some(if !model_ok {
            let fix = if exact_design {
                "feedback (`sta track`) can hold it"
            } else {
                "the exact design (--ansatz exact) ends at rest on it, or feedback (`sta track`) \
                 can hold it"
            };
            format!(
                "the exact model {} after this {} design (tolerance {tol} deg, \
                 --theta-final-max): {fix}",
                what(self.fictitious_angle_deg, self.fell_at_s),
                if exact_design { "exact" } else { "linear" },
            )
        } else {
            format!(
                "the true plant {} after this design (tolerance {tol} deg, --theta-final-max): \
                 a robust design (--robust) or feedback (`sta track`) tolerates the mismatch",
                what(self.plant_fictitious_angle_deg, self.plant_fell_at_s),
            )
        })
    }
}

/// Four significant digits, as a sentence needs.
fn short(v: f64) -> String {
    sta_core::number_text(format!("{v:.3e}").parse::<f64>().unwrap_or(v))
}
