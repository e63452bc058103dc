//! Optimised designs: objectives and limits solved with Clarabel (`docs/theory.md`
//! (T4.4)–(T4.6), with the robustness conditions (T4.8)).
//!
//! The conditions of the linear design (T4.3) are assembled by the core builder and reduced to
//! their independent rows; every solution is then `c = c_p + N z` (particular solution plus
//! the orthonormal null space), so the conditions hold to rounding whatever the solver's
//! tolerance and Clarabel sees only the free coordinates `z` and the inequalities — no
//! equality block that redundant or identically met conditions could make singular.
//!
//! - least acceleration energy (T4.4): `min cᵀQc`, a QP (without limits the closed-form
//!   null-space solution of the core is used);
//! - least peak acceleration (T4.5): `min s` with `−s ≤ x0''(τ_i) ≤ s` on the grid, an LP;
//! - limits (T4.6): two inequalities per grid point and limit.
//!
//! Each problem is solved by cutting planes (`OptimSettings::coarse_start`, on by default):
//! first on every 8th constraint-grid point, then with the grid points its solution breaks
//! added, until it breaks none. A reduced problem is a relaxation of the full one, so a
//! solution of it that meets the whole grid is the full grid's optimum (to solver
//! tolerance); Clarabel sees about 150 rows instead of 1000 for the least-peak LP.
//!
//! After each solve the cart is measured on the check grid; points where a limit is broken
//! join the constraint grid and the problem is solved again (an exchange method), so a
//! returned design meets every limit on the check grid. Infeasible limits are named by
//! re-solving feasibility problems with each limit on its own and with each one dropped.

use std::collections::BTreeMap;
use std::sync::Arc;
use std::time::Instant;

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
};
use nalgebra::{DMatrix, DVector};
use serde::Serialize;
use sta_core::builder::Reduction;
use sta_core::design::ROOMY_BASIS;
use sta_core::objective::Objective as _;
use sta_core::{
    robustness_conditions, AccelerationEnergy, Ansatz, CartQuantity, Kinematics, LinearDesign,
    LinearSystem, Orientation, Protocol, SolveReport,
};

use crate::error::OptimError;
use crate::limits::{LimitKind, Limits};
use crate::measure::{Peaks, Samples};
use crate::objective::Objective;
use crate::settings::OptimSettings;

/// Relative excess of the true peak |x0''| over the least-peak LP's value at which the
/// exchange stops adding points.
pub const PEAK_GAP: f64 = 1e-5;

/// A linear design whose spare freedom is spent on an [`Objective`] under [`Limits`].
///
/// ```
/// use sta_core::{bases::Bernstein, LinearDesign, Move, Pendulum};
/// use sta_optim::{Limits, Objective, OptimisedDesign};
///
/// let base = LinearDesign::new(Pendulum::new(10.0)?, Move::new(2.0, 6.0)?, Bernstein::new(20)?);
/// let sol = OptimisedDesign::new(base)
///     .objective(Objective::PeakAcceleration)
///     .limits(Limits::none().with_v_max(0.9))
///     .solve()?;
/// assert!(sol.report.peaks.peak_velocity <= 0.9);
/// assert!(sol.report.peaks.peak_acceleration < 1.5); // the paper's poly7 peaks at ≈ 1.50 m/s²
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone)]
pub struct OptimisedDesign {
    design: LinearDesign,
    objective: Option<Objective>,
    limits: Limits,
    robust: bool,
    settings: OptimSettings,
}

/// A designed protocol and how it was found.
#[derive(Debug, Clone)]
pub struct Solution {
    /// The protocol (validate it with the exact simulator).
    pub protocol: Protocol,
    /// Objective, limits, true peaks, solver figures.
    pub report: OptimReport,
}

/// What Clarabel did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SolverSummary {
    /// Final status of the last solve (`Solved`, `AlmostSolved`).
    pub status: String,
    /// Interior-point iterations of the last solve.
    pub iterations: u32,
    /// Solves done (1 + refinement rounds).
    pub solves: usize,
    /// Clarabel solves in all: the cutting-plane rounds of every solve (and any retry with
    /// iterative refinement).
    pub lp_solves: usize,
    /// Constraint rows of the last Clarabel solve (with `coarse_start`, the rows of the last
    /// cutting-plane round, a subset of the constraint grid's).
    pub rows: usize,
    /// Variables of the last solve.
    pub variables: usize,
}

/// The report of an optimised design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OptimReport {
    /// Ansatz name.
    pub ansatz: String,
    /// Objective that fixed the spare freedom; `None` when the conditions left none.
    pub objective: Option<Objective>,
    /// Objective value: `∫x0''² dt` (m²/s³) or the true peak |x0''| (m/s²).
    pub objective_value: Option<f64>,
    /// Whether the robustness conditions (T4.8) were imposed.
    pub robust: bool,
    /// The limits imposed.
    pub limits: Limits,
    /// Limits at their bound (within 0.1 %) on the check grid.
    pub active_limits: Vec<LimitKind>,
    /// Coefficients of the ansatz.
    pub coefficients: usize,
    /// Independent conditions.
    pub rank: usize,
    /// Coefficients left free by the conditions.
    pub free: usize,
    /// Condition number of the row-scaled independent conditions.
    pub condition_number: f64,
    /// Points of the constraint grid (plus those added by refinement).
    pub grid_points: usize,
    /// Peak |x0''| on the constraint grid (the LP's epigraph variable), m/s².
    pub grid_peak_acceleration: Option<f64>,
    /// The true figures, measured on the check grid.
    pub peaks: Peaks,
    /// Clarabel's figures, when it was used.
    pub solver: Option<SolverSummary>,
    /// Non-fatal remarks (e.g. an `AlmostSolved` status).
    pub warnings: Vec<String>,
    /// Wall time of the design, s.
    pub design_time_s: f64,
}

impl OptimisedDesign {
    /// Optimises `design` (its ansatz, move, pendulum and extra conditions) with the default
    /// objective (least acceleration energy), no limits, default settings.
    pub fn new(design: LinearDesign) -> Self {
        Self {
            design,
            objective: None,
            limits: Limits::none(),
            robust: false,
            settings: OptimSettings::default(),
        }
    }

    /// Sets the objective for spare freedom.
    pub fn objective(mut self, objective: Objective) -> Self {
        self.objective = Some(objective);
        self
    }

    /// Sets the limits.
    pub fn limits(mut self, limits: Limits) -> Self {
        self.limits = limits;
        self
    }

    /// Adds the two robustness conditions (T4.8) when `yes`.
    pub fn robust(mut self, yes: bool) -> Self {
        self.robust = yes;
        self
    }

    /// Sets the discretisation and solver settings.
    pub fn settings(mut self, settings: OptimSettings) -> Self {
        self.settings = settings;
        self
    }

    /// Solves the design.
    pub fn solve(&self) -> Result<Solution, OptimError> {
        let start = Instant::now();
        self.limits.validate()?;
        self.settings.validate()?;
        let design = if self.robust {
            let (p, m) = (*self.design.pendulum(), *self.design.movement());
            self.design
                .clone()
                .with_conditions(robustness_conditions(&p, &m))
        } else {
            self.design.clone()
        };
        let ansatz = design.ansatz().clone();
        let kin = Kinematics::new(design.pendulum(), design.movement());
        let conditions = design.conditions();
        let system = LinearSystem::assemble(&*ansatz, &conditions);
        let red = system.reduce()?;
        let mut warnings = Vec::new();

        if red.free() == 0 {
            // nothing to optimise: the unique design (the core names a roomy basis when extra
            // conditions do not fit), checked against the limits
            let protocol = design.solve()?;
            let samples = Samples::take(&protocol, self.settings.fine_points());
            let broken = self.broken(&design, &samples, 0.0);
            if !broken.is_empty() {
                return Err(OptimError::Infeasible {
                    detail: format!(
                        "'{}' has no freedom left after its conditions, and its unique design \
                         breaks them; a basis with room such as {ROOMY_BASIS} can be optimised \
                         under limits",
                        ansatz.name()
                    ),
                    limits: broken,
                    alone: true,
                });
            }
            let report = self.report(
                &design, &red, &samples, None, None, None, None, warnings, start,
            );
            sta_core::verify_end_conditions(&protocol, design.movement().d())?;
            return Ok(Solution { protocol, report });
        }
        red.check_dropped(&system, &red.particular)?;

        let objective = self.objective.unwrap_or_default();
        let q = if objective == Objective::AccelerationEnergy {
            AccelerationEnergy.hessian(&kin, &*ansatz)
        } else {
            DMatrix::zeros(0, 0)
        };
        let (c, samples, solver, grid_peak, extra_points) =
            if objective == Objective::AccelerationEnergy && self.limits.is_empty() {
                let c = red.minimise(&q)?;
                let samples = self.sample(&design, c.as_slice());
                (c, samples, None, None, 0)
            } else {
                let ctx = Context::new(&design, &kin, &*ansatz, &red, &q, &self.settings);
                let mut extra = Extra::default();
                let mut solves = 0;
                let mut lp_solves = 0;
                loop {
                    solves += 1;
                    let out = match ctx.solve(&self.limits, Some(objective), &extra)? {
                        Outcome::Solved(s) => s,
                        Outcome::Infeasible => {
                            return Err(self.diagnose(&ctx, &extra, &design)?);
                        }
                    };
                    lp_solves += out.lp_solves;
                    if out.status == SolverStatus::AlmostSolved {
                        if !self.settings.accept_almost_solved {
                            return Err(OptimError::Solver {
                                status: "AlmostSolved".into(),
                                detail: "reduced accuracy, and accept_almost_solved is off".into(),
                            });
                        }
                        warnings
                            .push("Clarabel reported AlmostSolved (reduced accuracy)".to_string());
                    }
                    let c = red.project(&ctx.coefficients(&out.y));
                    let samples = self.sample(&design, c.as_slice());
                    let mut added = self.exchange(&ctx, &design, &samples, &mut extra);
                    if objective == Objective::PeakAcceleration {
                        added += self.peak_exchange(&samples, out.peak, &mut extra);
                    }
                    if added == 0 || solves > self.settings.refinements {
                        let summary = SolverSummary {
                            status: format!("{:?}", out.status),
                            iterations: out.iterations,
                            solves,
                            lp_solves,
                            rows: out.rows,
                            variables: out.variables,
                        };
                        let n_extra = extra.points.values().map(Vec::len).sum();
                        break (c, samples, Some(summary), out.peak, n_extra);
                    }
                }
            };
        if c.iter().any(|v| !v.is_finite()) {
            return Err(OptimError::Solver {
                status: "NumericalError".into(),
                detail: "the solution has non-finite coefficients".into(),
            });
        }
        if let Some((limit, value, bound, tau)) = self.worst_violation(&design, &samples) {
            return Err(OptimError::LimitNotMet {
                limit,
                value,
                bound,
                t: tau * kin.tf,
                refinements: self.settings.refinements,
            });
        }
        let value = match objective {
            Objective::AccelerationEnergy => c.dot(&(&q * &c)),
            Objective::PeakAcceleration => samples.peaks(design.pendulum().l()).peak_acceleration,
        };
        let core_report = core_report(&system, &red, &c, objective, value);
        let protocol = Protocol::from_coefficients(
            *design.pendulum(),
            *design.movement(),
            ansatz.clone(),
            c.iter().copied().collect(),
            core_report,
        );
        let mut report = self.report(
            &design,
            &red,
            &samples,
            Some(objective),
            Some(value),
            solver,
            grid_peak,
            warnings,
            start,
        );
        report.grid_points += extra_points;
        sta_core::verify_end_conditions(&protocol, design.movement().d())?;
        Ok(Solution { protocol, report })
    }

    /// The check-grid samples of coefficients `c` of `design`.
    fn sample(&self, design: &LinearDesign, c: &[f64]) -> Samples {
        let protocol = Protocol::from_coefficients(
            *design.pendulum(),
            *design.movement(),
            design.ansatz().clone(),
            c.to_vec(),
            SolveReport::default(),
        );
        Samples::take(&protocol, self.settings.fine_points())
    }

    /// `(kind, values on the check grid, bound)` with every limit as `value ≤ bound`.
    fn limit_series(
        &self,
        design: &LinearDesign,
        samples: &Samples,
    ) -> Vec<(LimitKind, Vec<f64>, f64, f64)> {
        let l = design.pendulum().l();
        let mut out = Vec::new();
        let scale = position_scale(&self.limits, design.movement().d());
        for kind in self.limits.kinds() {
            let b = self.limits.get(kind).unwrap_or(0.0);
            let abs = |i: usize| {
                samples.values[i]
                    .iter()
                    .map(|v| v.abs())
                    .collect::<Vec<_>>()
            };
            let (values, bound, s) = match kind {
                LimitKind::VMax => (abs(1), b, b),
                LimitKind::AMax => (abs(2), b, b),
                LimitKind::JMax => (abs(3), b, b),
                LimitKind::ThetaMax => {
                    let bound = l * b.to_radians().sin();
                    (abs(4), bound, bound)
                }
                LimitKind::XMax => (samples.values[0].clone(), b, scale),
                LimitKind::XMin => (samples.values[0].iter().map(|v| -v).collect(), -b, scale),
            };
            out.push((kind, values, bound, s));
        }
        out
    }

    /// Kinds broken on the check grid by more than `slack` of their scale.
    fn broken(&self, design: &LinearDesign, samples: &Samples, slack: f64) -> Vec<LimitKind> {
        self.limit_series(design, samples)
            .into_iter()
            .filter(|(_, v, b, s)| {
                local_peaks(v, &samples.taus)
                    .iter()
                    .any(|(_, x)| *x > b + slack * s + 1e-12 * s)
            })
            .map(|(k, ..)| k)
            .collect()
    }

    fn worst_violation(
        &self,
        design: &LinearDesign,
        samples: &Samples,
    ) -> Option<(LimitKind, f64, f64, f64)> {
        let mut worst: Option<(LimitKind, f64, f64, f64, f64)> = None;
        for (kind, v, b, s) in self.limit_series(design, samples) {
            for (t, x) in local_peaks(&v, &samples.taus) {
                let excess = (x - b) / s;
                if excess > 1e-12 && worst.map_or(true, |w| excess > w.4) {
                    let value = if kind == LimitKind::XMin { -x } else { x };
                    let bound = if kind == LimitKind::XMin { -b } else { b };
                    worst = Some((kind, value, bound, t, excess));
                }
            }
        }
        worst.map(|w| (w.0, w.1, w.2, w.3))
    }

    /// Adds the check-grid local maxima that break a limit (beyond half the margin) to the
    /// constraint grid; returns how many were added.
    ///
    /// The margin is the one the problem imposes at that point: a fraction of the bound, and
    /// for a track limit a fraction of the room the position row has there (it shrinks
    /// towards the fixed ends). Where a point added earlier (within half a check-grid step)
    /// did not cure the violation — a limit active over an interval, bulging between grid
    /// points — that limit's margin grows to 1.5 times the bulge.
    fn exchange(
        &self,
        ctx: &Context<'_>,
        design: &LinearDesign,
        samples: &Samples,
        extra: &mut Extra,
    ) -> usize {
        let step = 1.0 / (self.settings.fine_points() - 1) as f64;
        let mut added = 0;
        for (kind, v, b, s) in self.limit_series(design, samples) {
            let m = extra.margin(kind, self.settings.limit_margin);
            let track = matches!(kind, LimitKind::XMin | LimitKind::XMax);
            let mut bulge: f64 = 0.0;
            let list = extra.points.entry(kind).or_default();
            for (t, x) in local_peaks(&v, &samples.taus) {
                // anything but a peak close to the bound is cleared without a row evaluation
                if x <= b - 0.5 * m * s {
                    continue;
                }
                // (rounding is allowed for, as in the final check: the ends are fixed)
                let room = if track {
                    ctx.position_room(t, s).max(1e-9 * s)
                } else {
                    s
                };
                if x <= b - 0.5 * m * room + 1e-12 * s {
                    continue;
                }
                if list.iter().any(|&u| (u - t).abs() < 0.5 * step) {
                    bulge = bulge.max((x - (b - m * room)) / room);
                }
                // the peak and a half check-grid step either side pin a sharp peak at once
                for u in [t, t - 0.5 * step, t + 0.5 * step] {
                    let u = u.clamp(0.0, 1.0);
                    if !list.iter().any(|&w| (w - u).abs() < 1e-12) {
                        list.push(u);
                        added += 1;
                    }
                }
            }
            if bulge > 0.0 {
                extra.margins.insert(kind, m.max(1.5 * bulge));
                added += 1;
            }
        }
        added
    }

    /// Exchange for the least-peak objective: the LP bounds |x0''| on the grid only, so the
    /// true peak between grid points can exceed the LP's value. Every local peak of |x0''| on
    /// the fine check grid above the LP value by more than [`PEAK_GAP`] joins the rows (with a
    /// half check-grid step either side), until the true peak is within that of the LP value.
    fn peak_exchange(&self, samples: &Samples, lp_peak: Option<f64>, extra: &mut Extra) -> usize {
        let Some(s) = lp_peak.filter(|s| s.is_finite() && *s > 0.0) else {
            return 0;
        };
        let step = 1.0 / (self.settings.fine_points() - 1) as f64;
        let v: Vec<f64> = samples.values[2].iter().map(|x| x.abs()).collect();
        let list = extra.points.entry(LimitKind::AMax).or_default();
        let mut added = 0;
        for (t, x) in local_peaks(&v, &samples.taus) {
            if x <= s * (1.0 + 0.5 * PEAK_GAP) {
                continue;
            }
            for u in [t, t - 0.5 * step, t + 0.5 * step] {
                let u = u.clamp(0.0, 1.0);
                if !list.iter().any(|&w| (w - u).abs() < 1e-12) {
                    list.push(u);
                    added += 1;
                }
            }
        }
        added
    }

    /// Names the limits responsible for an infeasible problem.
    fn diagnose(
        &self,
        ctx: &Context<'_>,
        extra: &Extra,
        design: &LinearDesign,
    ) -> Result<OptimError, OptimError> {
        let kinds = self.limits.kinds();
        let feasible = |l: &Limits| -> Result<bool, OptimError> {
            Ok(matches!(ctx.solve(l, None, extra)?, Outcome::Solved(_)))
        };
        let describe = |ks: &[LimitKind]| {
            ks.iter()
                .map(|k| {
                    let v = self.limits.get(*k).unwrap_or(0.0);
                    let unit = match k {
                        LimitKind::VMax => "m/s",
                        LimitKind::AMax => "m/s²",
                        LimitKind::JMax => "m/s³",
                        LimitKind::ThetaMax => "deg",
                        _ => "m",
                    };
                    format!("{k} = {v} {unit}")
                })
                .collect::<Vec<_>>()
                .join(", ")
        };
        let hint = {
            let d = design.movement().d();
            let inverted = design.pendulum().orientation() == Orientation::Inverted;
            let xmin_blocks = self.limits.x_min.is_some_and(|x| d > 0.0 && x >= 0.0)
                || self.limits.x_min.is_some_and(|x| d < 0.0 && x >= d);
            let xmax_blocks = self.limits.x_max.is_some_and(|x| d > 0.0 && x <= d)
                || self.limits.x_max.is_some_and(|x| d < 0.0 && x <= 0.0);
            if inverted && (xmin_blocks || xmax_blocks) {
                " (an inverted pendulum's cart must first move against the direction of travel \
                 and overshoot the target: the track must extend beyond [0, d])"
            } else {
                ""
            }
        };
        if kinds.len() > 1 {
            let mut alone = Vec::new();
            for &k in &kinds {
                if !feasible(&self.limits.only(|j| j == k))? {
                    alone.push(k);
                }
            }
            if !alone.is_empty() {
                return Ok(OptimError::Infeasible {
                    detail: format!(
                        "{} cannot be met in '{}'{}{hint}",
                        describe(&alone),
                        ctx.ansatz.name(),
                        if alone.len() == 1 {
                            " even on its own"
                        } else {
                            ", each even on its own"
                        }
                    ),
                    limits: alone,
                    alone: true,
                });
            }
            let mut needed = Vec::new();
            for &k in &kinds {
                if feasible(&self.limits.only(|j| j != k))? {
                    needed.push(k);
                }
            }
            let (limits, detail) = if needed.is_empty() {
                (
                    kinds.clone(),
                    format!(
                        "{} cannot all be met in '{}'; no single one is to blame",
                        describe(&kinds),
                        ctx.ansatz.name()
                    ),
                )
            } else {
                (
                    needed.clone(),
                    format!(
                        "{} conflict in '{}': relaxing or dropping any one of them makes the \
                         rest feasible",
                        describe(&needed),
                        ctx.ansatz.name()
                    ),
                )
            };
            return Ok(OptimError::Infeasible {
                limits,
                alone: false,
                detail,
            });
        }
        Ok(OptimError::Infeasible {
            detail: format!(
                "{} cannot be met in '{}'{hint}",
                describe(&kinds),
                ctx.ansatz.name()
            ),
            limits: kinds,
            alone: true,
        })
    }

    #[allow(clippy::too_many_arguments)]
    fn report(
        &self,
        design: &LinearDesign,
        red: &Reduction,
        samples: &Samples,
        objective: Option<Objective>,
        objective_value: Option<f64>,
        solver: Option<SolverSummary>,
        grid_peak: Option<f64>,
        warnings: Vec<String>,
        start: Instant,
    ) -> OptimReport {
        let active = self
            .limit_series(design, samples)
            .into_iter()
            .filter(|(_, v, b, s)| {
                local_peaks(v, &samples.taus)
                    .iter()
                    .any(|(_, x)| *x >= b - 1e-3 * s)
            })
            .map(|(k, ..)| k)
            .collect();
        OptimReport {
            ansatz: design.ansatz().name(),
            objective,
            objective_value,
            robust: self.robust,
            limits: self.limits,
            active_limits: active,
            coefficients: design.ansatz().len(),
            rank: red.rank(),
            free: red.free(),
            condition_number: red.condition_number,
            grid_points: self.settings.grid_points,
            grid_peak_acceleration: grid_peak,
            peaks: samples.peaks(design.pendulum().l()),
            solver,
            warnings,
            design_time_s: start.elapsed().as_secs_f64(),
        }
    }
}

/// What the exchange rounds add: points per limit, and grown margins.
#[derive(Debug, Clone, Default)]
struct Extra {
    points: BTreeMap<LimitKind, Vec<f64>>,
    margins: BTreeMap<LimitKind, f64>,
}

impl Extra {
    fn margin(&self, kind: LimitKind, default: f64) -> f64 {
        self.margins.get(&kind).copied().unwrap_or(default)
    }
}

/// The local maxima of samples `v` at even `taus`, each refined by the parabola through it
/// and its neighbours: `(τ*, v*)` with `v*` never below the sample.
fn local_peaks(v: &[f64], taus: &[f64]) -> Vec<(f64, f64)> {
    let n = v.len();
    let mut out = Vec::new();
    for i in 0..n {
        let left = i == 0 || v[i] >= v[i - 1];
        let right = i + 1 == n || v[i] >= v[i + 1];
        if !(left && right) {
            continue;
        }
        if i == 0 || i + 1 == n {
            out.push((taus[i], v[i]));
            continue;
        }
        let (a, b, c) = (v[i - 1], v[i], v[i + 1]);
        let denom = a - 2.0 * b + c;
        if denom < 0.0 {
            let shift = 0.5 * (a - c) / denom; // in grid steps, within [−½, ½]
            let h = taus[i + 1] - taus[i];
            let peak = b - (a - c) * (a - c) / (8.0 * denom);
            out.push(((taus[i] + shift * h).clamp(0.0, 1.0), peak.max(b)));
        } else {
            out.push((taus[i], b));
        }
    }
    out
}

/// A scale for track limits: the largest of |d|, |x_min|, |x_max| (1 m when all vanish).
fn position_scale(limits: &Limits, d: f64) -> f64 {
    let s = [Some(d), limits.x_min, limits.x_max]
        .into_iter()
        .flatten()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    if s > 0.0 {
        s
    } else {
        1.0
    }
}

fn core_report(
    system: &LinearSystem,
    red: &Reduction,
    c: &DVector<f64>,
    objective: Objective,
    value: f64,
) -> SolveReport {
    SolveReport::new(
        system,
        red,
        c,
        Some((objective.as_str().to_string(), value)),
    )
}

/// The quantity a limit bounds, and its row at τ.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Quantity {
    Cart(u8),
    Alpha,
}

impl Quantity {
    fn of(kind: LimitKind) -> Self {
        match kind {
            LimitKind::VMax => Quantity::Cart(1),
            LimitKind::AMax => Quantity::Cart(2),
            LimitKind::JMax => Quantity::Cart(3),
            LimitKind::XMin | LimitKind::XMax => Quantity::Cart(0),
            LimitKind::ThetaMax => Quantity::Alpha,
        }
    }
}

/// Rows of one quantity in the free coordinates and their offsets: `(R N, R c_p)`.
type Block = Arc<(DMatrix<f64>, DVector<f64>)>;

struct Solved {
    y: Vec<f64>,
    status: SolverStatus,
    iterations: u32,
    peak: Option<f64>,
    rows: usize,
    variables: usize,
    /// Clarabel solves behind this one (the cutting-plane rounds, with retries).
    lp_solves: usize,
}

enum Outcome {
    Solved(Solved),
    Infeasible,
}

/// Every inequality row of one problem, dense and scaled: `G_f y (− s) ≤ h` with
/// `y = (z / c_ref, s)`. Rows come in families (one quantity and sign); a family holds its
/// constraint-grid points in order, then its extra points.
struct Rows {
    free: usize,
    /// Row-major, `len × free`: the free-coordinate part of each row.
    g: Vec<f64>,
    /// Whether a row carries `− s` (the epigraph rows).
    with_s: Vec<bool>,
    h: Vec<f64>,
    /// `(first row, grid points, extra points)` of each family.
    families: Vec<(usize, usize, usize)>,
}

impl Rows {
    fn len(&self) -> usize {
        self.h.len()
    }

    fn row(&self, i: usize) -> &[f64] {
        &self.g[i * self.free..(i + 1) * self.free]
    }

    /// `G_i y (− s) − h_i`: how far row `i` is broken at `y` (≤ 0 when met).
    fn excess(&self, i: usize, y: &[f64]) -> f64 {
        let mut v: f64 = self.row(i).iter().zip(y).map(|(a, b)| a * b).sum();
        if self.with_s[i] {
            v -= y[self.free];
        }
        v - self.h[i]
    }
}

/// The cutting-plane start: every `COARSE_STRIDE`-th constraint-grid point, and the last.
const COARSE_STRIDE: usize = 8;
/// Cutting-plane rounds after which the full problem is solved instead.
const COARSE_ROUNDS: usize = 40;
/// A limit row whose norm is below this fraction of its family's largest is left out of the
/// cutting-plane start.
const SMALL_ROW: f64 = 0.1;

/// Everything the Clarabel problems of one design share: scalings, the grid, the rows.
struct Context<'a> {
    kin: Kinematics,
    ansatz: &'a dyn Ansatz,
    red: &'a Reduction,
    q: &'a DMatrix<f64>,
    settings: &'a OptimSettings,
    l: f64,
    d: f64,
    grid: Vec<f64>,
    c_ref: f64,
    rows: std::cell::RefCell<BTreeMap<Quantity, Block>>,
    /// The final working set of the last solve with an objective, as `(family, point)`: the
    /// next exchange round starts from it.
    warm: std::cell::RefCell<Vec<(usize, usize)>>,
}

impl<'a> Context<'a> {
    fn new(
        design: &LinearDesign,
        kin: &Kinematics,
        ansatz: &'a dyn Ansatz,
        red: &'a Reduction,
        q: &'a DMatrix<f64>,
        settings: &'a OptimSettings,
    ) -> Self {
        let n = settings.grid_points;
        let grid = (0..n).map(|i| i as f64 / (n - 1) as f64).collect();
        let cmax = red.particular.amax();
        Self {
            kin: *kin,
            ansatz,
            red,
            q,
            settings,
            l: design.pendulum().l(),
            d: design.movement().d(),
            grid,
            c_ref: if cmax > 0.0 { cmax } else { 1.0 },
            rows: Default::default(),
            warm: Default::default(),
        }
    }

    /// Rows of `quantity` at `taus`, in the free coordinates: `(R N, R c_p)`.
    fn rows_at(&self, quantity: Quantity, taus: &[f64]) -> (DMatrix<f64>, DVector<f64>) {
        let n = self.ansatz.len();
        let mut r = DMatrix::zeros(taus.len(), n);
        let mut row = vec![0.0; n];
        for (i, &t) in taus.iter().enumerate() {
            match quantity {
                Quantity::Alpha => self.ansatz.basis(t, 0, &mut row),
                Quantity::Cart(k) => {
                    let q = [
                        CartQuantity::Position,
                        CartQuantity::Velocity,
                        CartQuantity::Acceleration,
                        CartQuantity::Jerk,
                    ][k as usize];
                    self.kin.row(self.ansatz, q, t, &mut row)
                }
            }
            for (k, v) in row.iter().enumerate() {
                r[(i, k)] = *v;
            }
        }
        (&r * &self.red.null_space, &r * &self.red.particular)
    }

    /// The grid rows of `quantity` (cached), then those at the extra points.
    fn rows(&self, quantity: Quantity, extra: &[f64]) -> Vec<Block> {
        let base = self
            .rows
            .borrow_mut()
            .entry(quantity)
            .or_insert_with(|| Arc::new(self.rows_at(quantity, &self.grid)))
            .clone();
        let mut out = vec![base];
        if !extra.is_empty() {
            out.push(Arc::new(self.rows_at(quantity, extra)));
        }
        out
    }

    /// How far a row `r` (in the free coordinates) can move its quantity, capped at `scale`:
    /// a track limit's margin shrinks with it, as the ends are fixed at 0 and d.
    fn room(&self, r: impl Iterator<Item = f64>, scale: f64) -> f64 {
        (r.map(|v| v * v).sum::<f64>().sqrt() * self.c_ref).min(scale)
    }

    /// [`Self::room`] of the cart-position row at `tau`.
    fn position_room(&self, tau: f64, scale: f64) -> f64 {
        let (rz, _) = self.rows_at(Quantity::Cart(0), &[tau]);
        self.room(rz.row(0).iter().copied(), scale)
    }

    fn coefficients(&self, y: &[f64]) -> DVector<f64> {
        let free = self.red.free();
        let z = DVector::from_iterator(free, y.iter().take(free).map(|v| v * self.c_ref));
        &self.red.particular + &self.red.null_space * z
    }

    /// The inequality rows of `objective` (`None`: feasibility only) under `limits`, and the
    /// acceleration scale of the epigraph variable.
    fn inequalities(&self, limits: &Limits, peak: bool, extra: &Extra) -> (Rows, f64) {
        let free = self.red.free();
        let mut rows = Rows {
            free,
            g: Vec::new(),
            with_s: Vec::new(),
            h: Vec::new(),
            families: Vec::new(),
        };
        // one inequality `sign · (r·z)/scale (− s) ≤ rhs(offset, room)` per row of each
        // block, `room` being how far the row can move the quantity
        let mut push = |blocks: &[Block],
                        sign: f64,
                        scale: f64,
                        rhs: &dyn Fn(f64, f64) -> f64,
                        with_s: bool| {
            let first = rows.h.len();
            for blk in blocks {
                let (rz, off) = (&blk.0, &blk.1);
                for i in 0..rz.nrows() {
                    let row = rz.row(i);
                    let room = self.room(row.iter().copied(), scale);
                    rows.g
                        .extend(row.iter().map(|v| sign * v * self.c_ref / scale));
                    rows.with_s.push(with_s);
                    rows.h.push(rhs(off[i], room) / scale);
                }
            }
            let grid = blocks[0].0.nrows();
            rows.families
                .push((first, grid, rows.h.len() - first - grid));
        };
        let no_extra = Vec::new();
        let extra_of = |k: LimitKind| extra.points.get(&k).unwrap_or(&no_extra);
        let mut a_ref = 1.0;
        if peak {
            let blocks = self.rows(Quantity::Cart(2), extra_of(LimitKind::AMax));
            let amax = blocks[0].1.amax();
            a_ref = if amax > 0.0 { amax } else { 1.0 };
            push(&blocks, 1.0, a_ref, &|o, _| -o, true);
            push(&blocks, -1.0, a_ref, &|o, _| o, true);
        }
        let pscale = position_scale(limits, self.d);
        for kind in limits.kinds() {
            let v = limits.get(kind).unwrap_or(0.0);
            let margin = extra.margin(kind, self.settings.limit_margin);
            let blocks = self.rows(Quantity::of(kind), extra_of(kind));
            match kind {
                // the ends are fixed at 0 and d: the margin shrinks with the room a row has
                LimitKind::XMax => {
                    push(
                        &blocks,
                        1.0,
                        pscale,
                        &|o, room| v - margin * room - o,
                        false,
                    );
                }
                LimitKind::XMin => {
                    push(
                        &blocks,
                        -1.0,
                        pscale,
                        &|o, room| o - v - margin * room,
                        false,
                    );
                }
                _ => {
                    let bound = if kind == LimitKind::ThetaMax {
                        self.l * v.to_radians().sin()
                    } else {
                        v
                    };
                    let eff = bound * (1.0 - margin);
                    push(&blocks, 1.0, bound, &|o, _| eff - o, false);
                    push(&blocks, -1.0, bound, &|o, _| eff + o, false);
                }
            }
        }
        (rows, a_ref)
    }

    /// Solves one problem: `objective` (`None`: feasibility only) under `limits`.
    ///
    /// With `coarse_start` (the default) this is a cutting-plane method: the problem is first
    /// solved on a subset of its rows — every [`COARSE_STRIDE`]-th constraint-grid point, the
    /// last, every extra point, and the working set the previous exchange round ended with —
    /// then the rows the solution breaks (beyond the solver tolerance; the worst of each run
    /// of neighbouring grid points, and every broken extra point) join, and it is solved
    /// again, until no row of the constraint grid is broken. Each reduced problem is a
    /// relaxation of the full one (the same objective under a subset of its constraints), so
    /// its optimum is never worse; a solution of it that meets every row is feasible for the
    /// full problem and hence optimal for it too: the method returns the full problem's
    /// optimum, to solver tolerance. A reduced problem that is infeasible proves the full
    /// one infeasible.
    fn solve(
        &self,
        limits: &Limits,
        objective: Option<Objective>,
        extra: &Extra,
    ) -> Result<Outcome, OptimError> {
        let free = self.red.free();
        let peak = objective == Some(Objective::PeakAcceleration);
        let nv = free + usize::from(peak);
        let (rows, a_ref) = self.inequalities(limits, peak, extra);
        let m = rows.len();
        if m == 0 {
            // nothing to bound (feasibility of no limits): trivially feasible
            return Ok(Outcome::Solved(Solved {
                y: vec![0.0; nv],
                status: SolverStatus::Solved,
                iterations: 0,
                peak: None,
                rows: 0,
                variables: nv,
                lp_solves: 0,
            }));
        }
        let (p, qv) = self.objective_terms(objective, nv);
        let mut active = vec![!self.settings.coarse_start; m];
        for &(first, grid, extras) in &rows.families {
            // a limit row far smaller than its family's largest (a position or velocity
            // near the fixed ends) can hardly be active, and as a near-zero row with a wide
            // slack it doubles Clarabel's iterations (the track-limit case took 25 instead
            // of 13): it starts outside and joins only if broken
            let norm = |j: usize| rows.row(first + j).iter().map(|v| v * v).sum::<f64>();
            let big = (0..grid).map(norm).fold(0.0f64, f64::max);
            for j in (0..grid).step_by(COARSE_STRIDE).chain([grid - 1]) {
                if rows.with_s[first + j] || norm(j) >= SMALL_ROW * SMALL_ROW * big {
                    active[first + j] = true;
                }
            }
            active[first + grid..first + grid + extras].fill(true);
        }
        if objective.is_some() {
            for &(f, j) in self.warm.borrow().iter() {
                if let Some(&(first, grid, extras)) = rows.families.get(f) {
                    if j < grid + extras {
                        active[first + j] = true;
                    }
                }
            }
        }
        let tol = self.settings.tolerance;
        let mut lp_solves = 0;
        let mut round = 0;
        loop {
            round += 1;
            if round > COARSE_ROUNDS {
                active.fill(true);
            }
            let subset: Vec<usize> = (0..m).filter(|&i| active[i]).collect();
            let (outcome, solves) = self.solve_rows(&rows, &subset, &p, &qv, nv, peak, a_ref)?;
            lp_solves += solves;
            let mut out = match outcome {
                Outcome::Solved(s) => s,
                // a relaxation of the full problem is infeasible: so is the full problem
                Outcome::Infeasible => return Ok(Outcome::Infeasible),
            };
            let broken = if subset.len() == m {
                Vec::new()
            } else {
                broken_rows(&rows, &active, &out.y, tol)
            };
            if broken.is_empty() {
                if objective.is_some() {
                    let mut warm = self.warm.borrow_mut();
                    warm.clear();
                    for (f, &(first, grid, extras)) in rows.families.iter().enumerate() {
                        for j in 0..grid + extras {
                            if active[first + j] {
                                warm.push((f, j));
                            }
                        }
                    }
                }
                out.lp_solves = lp_solves;
                return Ok(Outcome::Solved(out));
            }
            for i in broken {
                active[i] = true;
            }
        }
    }

    /// The objective `½yᵀPy + qᵀy` in the scaled coordinates.
    fn objective_terms(
        &self,
        objective: Option<Objective>,
        nv: usize,
    ) -> (CscMatrix<f64>, Vec<f64>) {
        let free = self.red.free();
        match objective {
            Some(Objective::AccelerationEnergy) => {
                let n = &self.red.null_space;
                let cp = &self.red.particular;
                let e = cp.dot(&(self.q * cp));
                let e_ref = if e > 0.0 { e } else { 1.0 };
                let h = n.transpose() * self.q * n * (2.0 * self.c_ref * self.c_ref / e_ref);
                let g = n.transpose() * (self.q * cp) * (2.0 * self.c_ref / e_ref);
                let (mut pr, mut pc, mut pv) = (Vec::new(), Vec::new(), Vec::new());
                for j in 0..free {
                    for i in 0..=j {
                        let v = 0.5 * (h[(i, j)] + h[(j, i)]);
                        if v != 0.0 {
                            pr.push(i);
                            pc.push(j);
                            pv.push(v);
                        }
                    }
                }
                (
                    CscMatrix::new_from_triplets(nv, nv, pr, pc, pv),
                    g.iter().copied().collect::<Vec<_>>(),
                )
            }
            Some(Objective::PeakAcceleration) => {
                let mut q = vec![0.0; nv];
                q[free] = 1.0;
                (CscMatrix::zeros((nv, nv)), q)
            }
            None => (CscMatrix::zeros((nv, nv)), vec![0.0; nv]),
        }
    }

    /// Solves the problem on the rows `subset`; when Clarabel stalls without iterative
    /// refinement, once more with it. Returns the outcome and the Clarabel solves it took.
    #[allow(clippy::too_many_arguments)]
    fn solve_rows(
        &self,
        rows: &Rows,
        subset: &[usize],
        p: &CscMatrix<f64>,
        qv: &[f64],
        nv: usize,
        peak: bool,
        a_ref: f64,
    ) -> Result<(Outcome, usize), OptimError> {
        let refine = self.settings.iterative_refinement;
        match self.clarabel(rows, subset, p, qv, nv, peak, a_ref, refine) {
            Err(OptimError::Solver { .. }) if !refine => self
                .clarabel(rows, subset, p, qv, nv, peak, a_ref, true)
                .map(|o| (o, 2)),
            other => other.map(|o| (o, 1)),
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn clarabel(
        &self,
        rows: &Rows,
        subset: &[usize],
        p: &CscMatrix<f64>,
        qv: &[f64],
        nv: usize,
        peak: bool,
        a_ref: f64,
        refine: bool,
    ) -> Result<Outcome, OptimError> {
        let free = rows.free;
        let m = subset.len();
        let cap = m * nv;
        let (mut ri, mut ci, mut vals) = (
            Vec::with_capacity(cap),
            Vec::with_capacity(cap),
            Vec::with_capacity(cap),
        );
        let mut b = Vec::with_capacity(m);
        for (k, &i) in subset.iter().enumerate() {
            let row = rows.row(i);
            let big = row.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            for (j, v) in row.iter().enumerate() {
                if v.abs() > 1e-14 * big && *v != 0.0 {
                    ri.push(k);
                    ci.push(j);
                    vals.push(*v);
                }
            }
            if rows.with_s[i] {
                ri.push(k);
                ci.push(free);
                vals.push(-1.0);
            }
            b.push(rows.h[i]);
        }
        let a = CscMatrix::new_from_triplets(m, nv, ri, ci, vals);
        let tol = self.settings.tolerance;
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .max_iter(self.settings.max_iter)
            .tol_gap_abs(tol)
            .tol_gap_rel(tol)
            .tol_feas(tol)
            .iterative_refinement_enable(refine)
            .build()
            .map_err(|e| OptimError::Solver {
                status: "SettingsError".into(),
                detail: e.to_string(),
            })?;
        let cones = [NonnegativeConeT(m)];
        let mut solver = DefaultSolver::new(p, qv, &a, &b, &cones, settings).map_err(|e| {
            OptimError::Solver {
                status: "SetupError".into(),
                detail: format!("{e:?}"),
            }
        })?;
        solver.solve();
        let sol = &solver.solution;
        match sol.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {
                let y = sol.x.clone();
                if y.iter().any(|v| !v.is_finite()) {
                    return Err(OptimError::Solver {
                        status: format!("{:?}", sol.status),
                        detail: "non-finite solution".into(),
                    });
                }
                Ok(Outcome::Solved(Solved {
                    peak: peak.then(|| y[free] * a_ref),
                    y,
                    status: sol.status,
                    iterations: sol.iterations,
                    rows: m,
                    variables: nv,
                    lp_solves: 1,
                }))
            }
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                Ok(Outcome::Infeasible)
            }
            SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible => {
                Err(OptimError::Solver {
                    status: format!("{:?}", sol.status),
                    detail: "the problem is unbounded (the objective does not see some free \
                             direction); this should not happen for these objectives"
                        .into(),
                })
            }
            other => Err(OptimError::Solver {
                status: format!("{other:?}"),
                detail: match other {
                    SolverStatus::MaxIterations => {
                        "iteration limit reached; raise max_iter or loosen tolerance".into()
                    }
                    SolverStatus::NumericalError | SolverStatus::InsufficientProgress => {
                        "the interior-point iteration lost accuracy on this badly scaled problem; \
                         try a basis with fewer coefficients (e.g. bernstein:16) or looser limits"
                            .into()
                    }
                    _ => "no solution and no infeasibility certificate".into(),
                },
            }),
        }
    }
}

/// The rows outside the working set `active` that `y` breaks by more than `tol` (relative to
/// the row's right-hand side): every broken extra point, and of each run of neighbouring
/// broken grid points the worst (the local maxima of the excess) with its two neighbours.
fn broken_rows(rows: &Rows, active: &[bool], y: &[f64], tol: f64) -> Vec<usize> {
    let mut out = Vec::new();
    for &(first, grid, extras) in &rows.families {
        let excess = |j: usize| {
            let i = first + j;
            let e = rows.excess(i, y);
            if !active[i] && e > tol * (1.0 + rows.h[i].abs()) {
                e
            } else {
                f64::NEG_INFINITY
            }
        };
        let mut prev = f64::NEG_INFINITY;
        let mut here = if grid > 0 {
            excess(0)
        } else {
            f64::NEG_INFINITY
        };
        for j in 0..grid {
            let next = if j + 1 < grid {
                excess(j + 1)
            } else {
                f64::NEG_INFINITY
            };
            if here > f64::NEG_INFINITY && here >= prev && here >= next {
                // with its neighbours: the peak between grid points is pinned in one round
                out.push(first + j);
                if j > 0 && !active[first + j - 1] {
                    out.push(first + j - 1);
                }
                if j + 1 < grid && !active[first + j + 1] {
                    out.push(first + j + 1);
                }
            }
            (prev, here) = (here, next);
        }
        for j in grid..grid + extras {
            if excess(j) > f64::NEG_INFINITY {
                out.push(first + j);
            }
        }
    }
    out
}
