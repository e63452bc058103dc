//! Infeasible limits, proved and named (`docs/theory.md` (T4.6)–(T4.7)).
//!
//! Two kinds of proof: the identities (T4.7) — for any plant with an unstable mode `ω`
//! (an inverted pendulum or chain), a rest-to-rest move of the linear model has
//! `∫₀^tf e^{−ωt} x0 dt = −e^{−ω tf} d/ω` and `∫₀^tf e^{ω(t−tf)} (x0 − d) dt = e^{−ω tf} d/ω`
//! (the mode's final state vanishes, integrate by parts), so the cart must back up and
//! overshoot whatever the ansatz: `x_min ≥ min(0, d)` or `x_max ≤ max(0, d)` is infeasible —
//! and Clarabel's primal-infeasibility certificate, after which feasibility problems with each
//! limit on its own and with each one dropped name the limits responsible.

use sta_core::{Mode, Plant};

use crate::error::OptimError;
use crate::limits::{LimitKind, Limits};
use crate::problem::{Problem, Refinement};
use crate::solver::Outcome;

/// Whether `plant` has an unstable mode, for which (T4.7) holds.
fn has_unstable_mode(plant: &dyn Plant) -> bool {
    plant
        .flat()
        .modes
        .iter()
        .any(|m| matches!(m, Mode::Unstable { .. }))
}

/// The track limits (T4.7) proves infeasible for a move of `d` on `plant`.
fn track_blocked(limits: &Limits, d: f64, plant: &dyn Plant) -> Vec<LimitKind> {
    if d == 0.0 || !has_unstable_mode(plant) {
        return Vec::new();
    }
    let (lo, hi) = (d.min(0.0), d.max(0.0));
    let mut out = Vec::new();
    if limits.x_min.is_some_and(|x| x >= lo) {
        out.push(LimitKind::XMin);
    }
    if limits.x_max.is_some_and(|x| x <= hi) {
        out.push(LimitKind::XMax);
    }
    out
}

const TRACK_HINT: &str = " (with an unstable mode, as on an inverted pendulum or chain, the \
    cart must first move against the direction of travel and overshoot the target: the track \
    must extend beyond [0, d])";

/// The error (T4.7) proves before any solve, if any.
pub(crate) fn track_certificate(limits: &Limits, d: f64, plant: &dyn Plant) -> Option<OptimError> {
    let blocked = track_blocked(limits, d, plant);
    (!blocked.is_empty()).then(|| OptimError::Infeasible {
        detail: format!(
            "{} cannot be met by any rest-to-rest move{TRACK_HINT}",
            describe(limits, &blocked)
        ),
        limits: blocked,
        alone: true,
    })
}

/// `v_max = 1 m/s, …` for the user.
pub(crate) fn describe(limits: &Limits, kinds: &[LimitKind]) -> String {
    kinds
        .iter()
        .map(|k| {
            let v = limits.get(*k).unwrap_or(0.0);
            let unit = match k {
                LimitKind::VMax => "m/s",
                LimitKind::AMax => "m/s²",
                LimitKind::JMax => "m/s³",
                LimitKind::ThetaMax => "deg",
                LimitKind::FMax => "N",
                _ => "m",
            };
            format!("{k} = {} {unit}", sta_core::number_text(v))
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// Names the limits responsible for an infeasible problem: those infeasible on their own, or
/// else those whose removal makes the rest feasible.
pub(crate) fn diagnose(
    problem: &Problem<'_>,
    limits: &Limits,
    extra: &Refinement,
) -> Result<OptimError, OptimError> {
    let kinds = limits.kinds();
    let name = problem.ansatz.name();
    let all = |detail: String| OptimError::Infeasible {
        limits: kinds.clone(),
        alone: kinds.len() == 1,
        detail,
    };
    match name_responsible(problem, limits, extra) {
        Ok(Some(e)) => Ok(e),
        Ok(None) => Ok(all(format!(
            "{} cannot be met in '{name}'",
            describe(limits, &kinds)
        ))),
        // the whole set is proved infeasible; only naming the culprits failed
        Err(OptimError::NoSolution { .. }) => Ok(all(format!(
            "{} cannot all be met in '{name}' (which of them is to blame could not be decided)",
            describe(limits, &kinds)
        ))),
        Err(e) => Err(e),
    }
}

/// The limits infeasible on their own, or else those whose removal makes the rest feasible;
/// `None` for a single limit.
fn name_responsible(
    problem: &Problem<'_>,
    limits: &Limits,
    extra: &Refinement,
) -> Result<Option<OptimError>, OptimError> {
    let kinds = limits.kinds();
    if kinds.len() < 2 {
        return Ok(None);
    }
    let feasible = |l: &Limits| -> Result<bool, OptimError> {
        Ok(matches!(problem.solve(l, None, extra)?, Outcome::Solved(_)))
    };
    let name = problem.ansatz.name();
    let mut alone = Vec::new();
    for &k in &kinds {
        if !feasible(&limits.only(|j| j == k))? {
            alone.push(k);
        }
    }
    if !alone.is_empty() {
        return Ok(Some(OptimError::Infeasible {
            detail: format!(
                "{} cannot be met in '{name}'{}",
                describe(limits, &alone),
                if alone.len() == 1 {
                    " even on its own"
                } else {
                    ", each even on its own"
                }
            ),
            limits: alone,
            alone: true,
        }));
    }
    let mut needed = Vec::new();
    for &k in &kinds {
        if feasible(&limits.only(|j| j != k))? {
            needed.push(k);
        }
    }
    let (blamed, detail) = if needed.is_empty() {
        (
            kinds.clone(),
            format!(
                "{} cannot all be met in '{name}'; no single one is to blame",
                describe(limits, &kinds),
            ),
        )
    } else {
        (
            needed.clone(),
            format!(
                "{} conflict in '{name}': relaxing or dropping any one of them makes the \
                 rest feasible",
                describe(limits, &needed),
            ),
        )
    };
    Ok(Some(OptimError::Infeasible {
        limits: blamed,
        alone: false,
        detail,
    }))
}
