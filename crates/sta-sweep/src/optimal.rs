//! The duration of least final excitation: scan Θ(tf), refine every local minimum to a
//! tolerance in tf, return the global one with the others (`docs/theory.md` §3, "Two
//! mechanisms"; Θ from (T3.2)). The search minimises ΔE/(m g l) = 2 sin²(Θ/2), which is
//! monotone in Θ and stays defined where Θ is out of range; falls count as +∞.

use rayon::prelude::*;
use serde::Serialize;
use sta_sim::Simulator;

use crate::design::Design;
use crate::error::SweepError;
use crate::grid::Grid;
use crate::search::{refine_scan, Minimum};
use crate::sweep::{evaluate, Case, Status, SweepPoint};

/// Where to look for the optimal tf.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TfSearch {
    /// Scan grid of durations, s.
    pub grid: Grid,
    /// Absolute tolerance of the refinement in tf, s.
    pub xtol: f64,
}

/// Default tolerance of the refinement, s.
pub const DEFAULT_XTOL: f64 = 1e-6;

/// Default scan density: points per unit of ω tf.
pub const DEFAULT_SCAN_PER_OMEGA_TF: f64 = 4.0;

impl TfSearch {
    /// A search over `[tf_min, tf_max]` (s) with `points` scan points and tolerance `xtol` (s).
    pub fn new(tf_min: f64, tf_max: f64, points: usize, xtol: f64) -> Result<Self, SweepError> {
        if tf_min.is_nan() || tf_min <= 0.0 {
            return Err(SweepError::InvalidInput {
                name: "tf_min",
                value: tf_min,
                reason: "must be positive",
            });
        }
        if points < 2 {
            return Err(SweepError::InvalidInput {
                name: "scan_points",
                value: points as f64,
                reason: "the scan needs at least 2 points",
            });
        }
        if !(xtol.is_finite() && xtol > 0.0) {
            return Err(SweepError::InvalidInput {
                name: "xtol",
                value: xtol,
                reason: "must be a positive finite number",
            });
        }
        Ok(Self {
            grid: Grid::new("tf", tf_min, tf_max, points)?,
            xtol,
        })
    }

    /// The search over `ω tf ∈ [u_min, u_max]` for a model of frequency `omega` (1/s), i.e.
    /// `tf = u/ω`, with [`DEFAULT_SCAN_PER_OMEGA_TF`] scan points per unit of `u` and
    /// [`DEFAULT_XTOL`].
    pub fn omega_range(omega: f64, u_min: f64, u_max: f64) -> Result<Self, SweepError> {
        let g = Grid::new("omega_tf", u_min, u_max, 2)?;
        let points = ((g.end() - g.start()) * DEFAULT_SCAN_PER_OMEGA_TF).ceil() as usize + 1;
        Self::new(u_min / omega, u_max / omega, points.max(2), DEFAULT_XTOL)
    }
}

/// The result of [`optimal_tf`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OptimalTf {
    /// The duration of least Θ, s; `None` when no duration of the range gives a defined Θ.
    pub tf_opt: Option<f64>,
    /// Θ there, degrees.
    pub theta: Option<f64>,
    /// The full figures of the run at `tf_opt` (or at the least-bad duration, when Θ is
    /// nowhere defined but some run reached tf).
    pub best: Option<SweepPoint>,
    /// Every local minimum found (the global one first), each refined to the tolerance. An
    /// end of the range is never listed: Θ may keep falling beyond it.
    pub local_minima: Vec<LocalMinimum>,
    /// Whether `tf_opt` is an end of the search range (no interior minimum is lower): the
    /// least Θ on the range, not a minimum of Θ(tf).
    pub at_range_end: bool,
    /// Simulations spent.
    pub evaluations: usize,
    /// Of the simulations asked for, those not run because the design's time budget had run
    /// out (then [`optimal_tf`] fails with [`SweepError::TimeBudget`]).
    #[serde(skip)]
    pub skipped: usize,
}

/// One local minimum of Θ(tf).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LocalMinimum {
    /// Its duration, s.
    pub tf: f64,
    /// Θ there, degrees (`None` when out of range).
    pub theta: Option<f64>,
    /// ΔE/(m g l) there.
    pub energy_ratio: f64,
}

fn theta_of_ratio(r: f64) -> Option<f64> {
    (r.is_finite() && (0.0..=2.0).contains(&r))
        .then(|| (2.0 * (0.5 * r).sqrt().min(1.0).asin()).to_degrees())
}

/// The tf of least Θ for `case` over `search`, with every local minimum. The scan runs in
/// parallel (rayon); the refinements follow sequentially.
///
/// ```
/// use sta_core::Pendulum;
/// use sta_sim::{SimSettings, Simulator};
/// use sta_sweep::{optimal_tf, Case, Designer, TfSearch};
/// let p = Pendulum::new(16.0)?;
/// let case = Case::new(p, 4.0)?;
/// let sim = Simulator::new(SimSettings::default())?;
/// let best = optimal_tf(&Designer::paper(), &case, &TfSearch::omega_range(p.omega(), 1.0, 25.0)?, &sim)?;
/// let u = best.tf_opt.unwrap() * p.omega();
/// assert!(u > 6.0 && u < 11.0, "ω tf = {u}");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn optimal_tf(
    design: &dyn Design,
    case: &Case,
    search: &TfSearch,
    sim: &Simulator,
) -> Result<OptimalTf, SweepError> {
    if !case.plant.excitation_range().is_finite() {
        // the search minimises Θ: a plant kind without one has nothing to minimise
        return Err(SweepError::Plant(format!(
            "the optimal duration minimises the fictitious angle Θ, which the {} plant does not \
             have (sta sweep gives its final state against tf)",
            case.plant.name()
        )));
    }
    let r = optimal_tf_with(design, case, search, sim, true);
    if r.skipped > 0 {
        return Err(SweepError::TimeBudget {
            seconds: design.deadline().seconds().unwrap_or(0.0),
            done: r.evaluations.saturating_sub(r.skipped),
            total: r.evaluations,
        });
    }
    Ok(r)
}

/// [`optimal_tf`] with the scan run sequentially or in parallel (maps parallelise over cells).
pub(crate) fn optimal_tf_with(
    design: &dyn Design,
    case: &Case,
    search: &TfSearch,
    sim: &Simulator,
    parallel: bool,
) -> OptimalTf {
    let xs = search.grid.values();
    let scan: Vec<SweepPoint> = if parallel {
        xs.par_iter()
            .map(|&tf| evaluate(design, case, tf, sim))
            .collect()
    } else {
        xs.iter()
            .map(|&tf| evaluate(design, case, tf, sim))
            .collect()
    };
    let fs: Vec<f64> = scan.iter().map(|p| p.energy_ratio).collect();
    let mut best_point: Option<SweepPoint> = None;
    let mut consider = |p: SweepPoint| {
        let better = match &best_point {
            None => p.energy_ratio.is_finite(),
            Some(b) => p.energy_ratio < b.energy_ratio,
        };
        if better {
            best_point = Some(p);
        }
    };
    let mut skipped = scan
        .iter()
        .filter(|p| p.status == Status::TimeBudget)
        .count();
    let mut refine_points = Vec::new();
    let minima = refine_scan(&xs, &fs, search.xtol, |tf| {
        let p = evaluate(design, case, tf, sim);
        let r = p.energy_ratio;
        refine_points.push(p);
        r
    });
    skipped += refine_points
        .iter()
        .filter(|p| p.status == Status::TimeBudget)
        .count();
    for p in scan.into_iter().chain(refine_points) {
        consider(p);
    }
    let mut local_minima: Vec<LocalMinimum> = minima
        .minima
        .iter()
        .map(|&Minimum { x, f }| LocalMinimum {
            tf: x,
            theta: theta_of_ratio(f),
            energy_ratio: f,
        })
        .collect();
    let mut evaluations = xs.len() + minima.evaluations;
    let (mut tf_opt, mut theta) = match &best_point {
        Some(p) if p.fictitious_angle_deg.is_some() => (Some(p.tf), p.fictitious_angle_deg),
        _ => (None, None),
    };
    // several minima: those whose Θ differ by less than their accuracy floor are ties, and
    // the shortest of them is the answer (noise must not pick the "global" one)
    if local_minima.len() > 1 {
        let floors: Vec<f64> = local_minima
            .iter()
            .map(|m| {
                evaluations += 1;
                accuracy_floor(design, case, m.tf, sim, m.theta)
            })
            .collect();
        let lowest = local_minima[0].theta;
        if let Some(low) = lowest {
            let reach = low + floors[0];
            let tie = local_minima
                .iter()
                .zip(&floors)
                .filter(|(m, fl)| m.theta.is_some_and(|t| t - *fl <= reach))
                .min_by(|a, b| a.0.tf.total_cmp(&b.0.tf))
                .map(|(m, fl)| (*m, *fl));
            if let Some((m, floor)) = tie {
                let best_theta = theta.unwrap_or(f64::INFINITY);
                // the scan's best point (which can lie below every refined minimum only at an
                // end of the range) wins unless the tie is within its floor of it
                if m.theta.is_some_and(|t| t - floor - floors[0] <= best_theta) {
                    tf_opt = Some(m.tf);
                    theta = m.theta;
                }
                // the tie goes first in the list
                if let Some(k) = local_minima.iter().position(|x| x.tf == m.tf) {
                    let chosen = local_minima.remove(k);
                    local_minima.insert(0, chosen);
                }
            }
        }
    }
    let at_range_end = tf_opt.is_some_and(|t| t == search.grid.start() || t == search.grid.end());
    let best = match (&best_point, tf_opt) {
        (Some(b), Some(t)) if b.tf != t => Some(evaluate(design, case, t, sim)),
        _ => best_point,
    };
    OptimalTf {
        tf_opt,
        theta,
        best,
        local_minima,
        at_range_end,
        evaluations,
        skipped,
    }
}

/// The accuracy floor of Θ at `tf`, degrees: the change of Θ when the run is repeated at 100×
/// tighter tolerances (rtol at least 1e-15), or 0 when it cannot be told.
fn accuracy_floor(
    design: &dyn Design,
    case: &Case,
    tf: f64,
    sim: &Simulator,
    theta: Option<f64>,
) -> f64 {
    let s = *sim.settings();
    let rtol = (s.rtol / 100.0).max(1e-15);
    let Ok(tight) = Simulator::new(s.rtol(rtol).atol(s.atol / 100.0)) else {
        return 0.0;
    };
    match (
        theta,
        evaluate(design, case, tf, &tight).fictitious_angle_deg,
    ) {
        (Some(a), Some(b)) if (a - b).is_finite() => (a - b).abs(),
        _ => 0.0,
    }
}
