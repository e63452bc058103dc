//! Θ against tf and the optimal tf for any plant, on the facade (`sta_design`) and the
//! simulator (`sta_sim`), with the semantics of `sta-sweep` (`sweep_tf`, `optimal_tf`): a
//! point that cannot be designed or integrated is recorded in its status, not raised; the
//! searches minimise the energy ratio ΔE/ΔE_range = 2 sin²(Θ/2), +∞ for a fall or a failure.
//!
//! `sta-sweep` takes a single `Pendulum` in this tree (its plant-aware version is under way),
//! so this module runs the sweep itself; the scan-and-refine search is `sta-sweep`'s own
//! source (`search.rs`, std only), included rather than copied. Once `sta-sweep` takes any
//! plant, these functions become calls to it.

use rayon::prelude::*;
use sta_core::{Move, Plant};
use sta_design::{Designer, PlantSpec};
use sta_sim::{FictitiousAngle, Simulator};

#[allow(dead_code, clippy::all)]
#[path = "../../crates/sta-sweep/src/search.rs"]
mod search;

/// How one duration fared.
#[derive(Debug, Clone, PartialEq)]
pub enum Status {
    /// The run reached tf and Θ is defined.
    Ok,
    /// Some |θ_i| reached π/2 before tf.
    Fell,
    /// The final excitation exceeds the range of Θ.
    OutOfRange,
    /// The design or the integration failed; the reason is kept.
    Failed(String),
}

impl Status {
    /// The CLI's word: `ok`, `fell`, `out_of_range`, `failed: REASON`.
    pub fn as_string(&self) -> String {
        match self {
            Status::Ok => "ok".into(),
            Status::Fell => "fell".into(),
            Status::OutOfRange => "out_of_range".into(),
            Status::Failed(r) => format!("failed: {r}"),
        }
    }
}

/// The final figures of one duration.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// Duration, s.
    pub tf: f64,
    /// Θ, degrees, when defined.
    pub theta_deg: Option<f64>,
    /// θ_1 at the end, rad.
    pub theta_final: Option<f64>,
    /// θ_1' at the end, rad/s.
    pub theta_dot_final: Option<f64>,
    /// Time of the fall, s.
    pub fell_at: Option<f64>,
    /// 2 sin²(Θ/2), +∞ for a fall or a failure: what the searches minimise.
    pub energy_ratio: f64,
    /// Outcome class.
    pub status: Status,
}

impl Point {
    fn failed(tf: f64, reason: String) -> Self {
        Self {
            tf,
            theta_deg: None,
            theta_final: None,
            theta_dot_final: None,
            fell_at: None,
            energy_ratio: f64::INFINITY,
            status: Status::Failed(reason),
        }
    }
}

/// The fixed part of a sweep: the design, the design model, the simulated plant, the move's
/// displacement and the simulator.
pub struct Case<'a> {
    /// The design method (names checked once).
    pub designer: &'a Designer,
    /// The design model.
    pub model: &'a PlantSpec,
    /// The simulated plant.
    pub truth: &'a dyn Plant,
    /// Displacement, m.
    pub d: f64,
    /// The simulator.
    pub sim: &'a Simulator,
}

/// Designs and simulates the move in `tf`; never fails (failures are a status).
pub fn evaluate(case: &Case<'_>, tf: f64) -> Point {
    let mv = match Move::new(case.d, tf) {
        Ok(m) => m,
        Err(e) => return Point::failed(tf, e.to_string()),
    };
    let designed = match case.designer.design(case.model, mv) {
        Ok(d) => d,
        Err(e) => return Point::failed(tf, e.to_string()),
    };
    let o = match case.sim.simulate(designed.motion(), case.truth) {
        Ok(o) => o,
        Err(e) => return Point::failed(tf, e.to_string()),
    };
    let status = if o.fell() {
        Status::Fell
    } else if o.out_of_range() {
        Status::OutOfRange
    } else {
        Status::Ok
    };
    let ratio = match (&status, o.fictitious) {
        (Status::Fell, _) | (_, None) => f64::INFINITY,
        (_, Some(f)) => FictitiousAngle::energy_ratio(&f),
    };
    Point {
        tf,
        theta_deg: o.fictitious_angle_deg(),
        theta_final: Some(o.theta_final),
        theta_dot_final: Some(o.theta_dot_final),
        fell_at: o.fell_at,
        energy_ratio: if ratio.is_nan() { f64::INFINITY } else { ratio },
        status,
    }
}

/// Every duration of `tfs`, in order, spread over rayon's pool.
pub fn sweep_tf(case: &Case<'_>, tfs: &[f64]) -> Vec<Point> {
    tfs.par_iter().map(|&tf| evaluate(case, tf)).collect()
}

/// A local minimum of Θ(tf).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalMinimum {
    /// Duration, s.
    pub tf: f64,
    /// Θ there, degrees (`None` out of range).
    pub theta_deg: Option<f64>,
}

/// The duration of least Θ.
#[derive(Debug, Clone, PartialEq)]
pub struct Optimal {
    /// The best duration with a defined Θ, s.
    pub tf_opt: Option<f64>,
    /// Θ there, degrees.
    pub theta_deg: Option<f64>,
    /// Every refined local minimum, as found.
    pub local_minima: Vec<LocalMinimum>,
    /// Simulations run.
    pub evaluations: usize,
}

fn theta_of_ratio(r: f64) -> Option<f64> {
    (r.is_finite() && (0.0..=2.0).contains(&r))
        .then(|| (2.0 * (0.5 * r).sqrt().min(1.0).asin()).to_degrees())
}

/// The scan over `xs` (in parallel), every local minimum refined to `xtol` by Brent's method,
/// and the best point seen.
pub fn optimal_tf(case: &Case<'_>, xs: &[f64], xtol: f64) -> Optimal {
    let scan = sweep_tf(case, xs);
    let fs: Vec<f64> = scan.iter().map(|p| p.energy_ratio).collect();
    let mut refined = Vec::new();
    let minima = search::refine_scan(xs, &fs, xtol, |tf| {
        let p = evaluate(case, tf);
        let r = p.energy_ratio;
        refined.push(p);
        r
    });
    let mut best: Option<Point> = None;
    for p in scan.into_iter().chain(refined) {
        let better = match &best {
            None => p.energy_ratio.is_finite(),
            Some(b) => p.energy_ratio < b.energy_ratio,
        };
        if better {
            best = Some(p);
        }
    }
    let (tf_opt, theta_deg) = match &best {
        Some(p) if p.theta_deg.is_some() => (Some(p.tf), p.theta_deg),
        _ => (None, None),
    };
    Optimal {
        tf_opt,
        theta_deg,
        local_minima: minima
            .minima
            .iter()
            .map(|m| LocalMinimum {
                tf: m.x,
                theta_deg: theta_of_ratio(m.f),
            })
            .collect(),
        evaluations: xs.len() + minima.evaluations,
    }
}

/// `points` evenly spaced values from `start` to `end`, the last exactly `end`.
pub fn linspace(start: f64, end: f64, points: usize) -> Vec<f64> {
    (0..points)
        .map(|i| {
            if points == 1 {
                start
            } else if i + 1 == points {
                end
            } else {
                start + (end - start) * i as f64 / (points - 1) as f64
            }
        })
        .collect()
}
