//! The check of an answer on the exact model (`sta_design::ExactCheck`, `docs/theory.md`
//! (T3.2), (T7.8)) as the commands print it: rows of a table, and one line on stderr when Θ is
//! beyond the tolerance.

use sta_design::{Designed, ExactCheck, PlantSpec};
use sta_sim::Simulator;

use crate::error::CliError;
use crate::output::{num, say};

/// Θ of `designed` on the exact model of `model` and, when it differs, on `truth`, against
/// `tolerance_deg` (validated here: a positive number of degrees), and the exact model's peak
/// force against the design's force limit `f_max` (N), when both are there.
pub fn check(
    designed: &Designed,
    model: &PlantSpec,
    truth: Option<&PlantSpec>,
    sim: &Simulator,
    tolerance_deg: f64,
    f_max: Option<f64>,
) -> Result<ExactCheck, CliError> {
    validate_tolerance(tolerance_deg)?;
    let model_plant = model.build()?;
    let truth_plant = match truth.filter(|t| *t != model) {
        Some(t) => Some(t.build()?),
        None => None,
    };
    Ok(ExactCheck::run(
        designed.motion(),
        &*model_plant,
        truth_plant.as_deref(),
        sim,
        tolerance_deg,
    )?
    .with_force_limit(f_max))
}

/// A `--theta-final-max` must be a positive, finite number of degrees.
pub fn validate_tolerance(deg: f64) -> Result<(), CliError> {
    if deg.is_finite() && deg > 0.0 {
        Ok(())
    } else {
        Err(CliError::Usage(format!(
            "invalid theta-final-max = {}: must be a positive number of degrees",
            sta_core::number_text(deg)
        )))
    }
}

/// Writes the check's advice as one warning line on stderr when Θ is beyond the tolerance.
pub fn warn(check: &ExactCheck, designed: &Designed) {
    if let Some(line) = check.advice(designed.is_exact()) {
        say(&format!("warning: {line}"));
    }
    if let Some(line) = check.force_advice() {
        say(&format!("warning: {line}"));
    }
}

/// The check as table rows.
pub fn rows(check: &ExactCheck) -> Vec<(String, String, &'static str)> {
    let theta = |t: Option<f64>, fell: Option<f64>| match (t, fell) {
        (_, Some(at)) => (format!("falls at t = {}", num(at)), "s"),
        (Some(t), None) => (num(t), "deg"),
        (None, None) if !check.theta_defined => ("not defined for this plant".to_string(), ""),
        (None, None) => ("out of range".to_string(), ""),
    };
    let (v, u) = theta(check.fictitious_angle_deg, check.fell_at_s);
    let mut out = vec![("Θ on the exact model".to_string(), v, u)];
    if check.plant_fictitious_angle_deg.is_some() || check.plant_fell_at_s.is_some() {
        let (v, u) = theta(check.plant_fictitious_angle_deg, check.plant_fell_at_s);
        out.push(("Θ on the true plant".to_string(), v, u));
    }
    if let Some(peak) = check.peak_force_n {
        let verdict = match (check.force_within, check.f_max_n) {
            (Some(true), Some(limit)) => format!(" (--f-max {} N met)", num(limit)),
            (Some(false), Some(limit)) => format!(" (--f-max {} N NOT met)", num(limit)),
            _ => String::new(),
        };
        // the verdict in the label, so that the value stands next to its unit
        out.push((
            format!("peak force on the exact model{verdict}"),
            num(peak),
            "N",
        ));
    }
    out.push((
        "tolerance".to_string(),
        format!(
            "{} deg ({})",
            num(check.theta_final_max_deg),
            match (check.theta_defined, check.within) {
                (false, _) => "does not apply",
                (true, true) => "met",
                (true, false) => "NOT met",
            }
        ),
        "",
    ));
    out
}
