//! The optimal motion (`docs/theory.md` (T12.29)): the cart in closed form from the converged
//! input, the designed angles from a final tight integration of every interval, behind
//! [`CartMotion`].

use std::sync::Arc;

use serde::Serialize;
use sta_core::{CartMotion, CartState, Plant};
use sta_sim::Quintic;

use crate::input::Grid;

/// How the solve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum OcpStatus {
    /// A KKT point on the finest grid, and the objective changed by less than the refinement
    /// tolerance from the grid before it.
    Converged,
    /// The finest grid's solve converged but the grid limit stopped the refinement before the
    /// objective settled (the objective is that of the finest grid).
    GridLimit,
}

/// One grid of the refinement.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Refinement {
    /// Input intervals `M`.
    pub intervals: usize,
    /// The objective reached on it (m²/s³ for `∫u² dt`, s for least time).
    pub objective: f64,
    /// SQP iterations on it.
    pub iterations: usize,
}

/// What the solve did and reached.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OcpReport {
    /// How it ended.
    pub status: OcpStatus,
    /// `accel-energy` (`∫u² dt`, m²/s³) or `min-time` (`tf`, s).
    pub objective_name: &'static str,
    /// The objective's value on the finest grid.
    pub objective: f64,
    /// `∫u² dt` of the motion, m²/s³ (the objective itself unless least time).
    pub acceleration_energy: f64,
    /// The duration, s.
    pub tf: f64,
    /// Input intervals of the finest grid.
    pub intervals: usize,
    /// SQP iterations, summed over the grids.
    pub iterations: usize,
    /// Every grid's figures, coarse to fine.
    pub refinements: Vec<Refinement>,
    /// The largest matching defect at the solution (rad, rad/s; m, m/s for the cart).
    pub max_defect: f64,
    /// The largest violation of a limit sampled finely along the motion (in the limit's own
    /// unit; 0 when every limit holds).
    pub max_limit_violation: f64,
    /// Whether the end accelerations were free.
    pub free_end_acceleration: bool,
    /// `max_t |θ_i(t)|` per link, degrees.
    pub max_theta_deg: Vec<f64>,
    /// A swing-up's starts and where each led on the first grid
    /// ([`crate::OptimalControl::solve_swing_up`]; their iterations are not in `iterations`,
    /// which counts the refinement of the lowest); empty for a single solve.
    pub starts: Vec<crate::StartOutcome>,
}

/// The designed motion: the cart's acceleration a C¹ cubic spline, its velocity and position
/// integrated exactly, and the angles of the exact model along it.
#[derive(Clone)]
pub struct OptimalMotion {
    pub(crate) plant: Arc<dyn Plant>,
    pub(crate) grid: Grid,
    pub(crate) c: Vec<f64>,
    pub(crate) tf: f64,
    pub(crate) x_start: f64,
    pub(crate) v_start: f64,
    /// Cart `(position, velocity)` at each knot.
    pub(crate) knots: Vec<(f64, f64)>,
    /// Quintic pieces of the angles: `(t0, one per coordinate)`, sorted by `t0`.
    pub(crate) angles: Vec<(f64, Vec<Quintic>)>,
    pub(crate) report: OcpReport,
    pub(crate) label: String,
    /// The last grid's multipliers, which start the curvature of a solve that takes this
    /// motion as its guess on the same grid (`docs/theory.md` (T12.41)).
    pub(crate) multipliers: Option<crate::sqp::Multipliers>,
}

impl std::fmt::Debug for OptimalMotion {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("OptimalMotion")
            .field("label", &self.label)
            .field("report", &self.report)
            .finish()
    }
}

impl OptimalMotion {
    /// The solve's report.
    pub fn report(&self) -> &OcpReport {
        &self.report
    }

    /// The input's Hermite coefficients `(u_j, h du/dτ_j)` per knot, m/s².
    pub fn coefficients(&self) -> &[f64] {
        &self.c
    }

    /// The cart's acceleration at the knots `t_j = j tf / M`, m/s².
    pub fn knot_accelerations(&self) -> Vec<f64> {
        self.c.iter().step_by(2).copied().collect()
    }

    /// The plant it was designed for.
    pub fn plant_arc(&self) -> Arc<dyn Plant> {
        self.plant.clone()
    }

    fn piece(&self, t: f64) -> (usize, f64) {
        self.grid.locate(t / self.tf)
    }
}

impl CartMotion for OptimalMotion {
    fn duration(&self) -> f64 {
        self.tf
    }

    fn cart(&self, t: f64) -> CartState {
        let tf = self.tf;
        if t <= 0.0 {
            return CartState {
                position: self.x_start + self.v_start * t,
                velocity: self.v_start,
                acceleration: 0.0,
                jerk: 0.0,
            };
        }
        if t >= tf {
            let (x, v) = self.knots[self.grid.intervals];
            return CartState {
                position: x + v * (t - tf),
                velocity: v,
                acceleration: 0.0,
                jerk: 0.0,
            };
        }
        let (j, s) = self.piece(t);
        let g = self.grid;
        let h = g.h();
        let p = &self.c[2 * j..2 * j + 4];
        // the cubic in s as a power series, integrated term by term (dt = T h ds)
        let a = [
            p[0],
            p[1],
            -3.0 * p[0] - 2.0 * p[1] + 3.0 * p[2] - p[3],
            2.0 * p[0] + p[1] - 2.0 * p[2] + p[3],
        ];
        let dt = tf * h;
        let (x0, v0) = self.knots[j];
        let mut vel = 0.0;
        let mut pos = 0.0;
        let mut sp = s;
        for (k, ak) in a.iter().enumerate() {
            vel += ak * sp / (k as f64 + 1.0);
            pos += ak * sp * s / ((k as f64 + 1.0) * (k as f64 + 2.0));
            sp *= s;
        }
        CartState {
            position: x0 + v0 * dt * s + dt * dt * pos,
            velocity: v0 + dt * vel,
            acceleration: g.input(&self.c, j, s),
            jerk: g.input_rate(&self.c, j, s) / tf,
        }
    }

    fn reference(&self, t: f64, out: &mut [[f64; 3]]) {
        let t = t.clamp(0.0, self.tf);
        let i = self
            .angles
            .partition_point(|(t0, _)| *t0 <= t)
            .saturating_sub(1);
        let pieces = &self.angles[i].1;
        let n = pieces.len();
        let mut q = [0.0; sta_core::MAX_COORDINATES];
        let mut qd = [0.0; sta_core::MAX_COORDINATES];
        let mut qdd = [0.0; sta_core::MAX_COORDINATES];
        for (k, piece) in pieces.iter().enumerate() {
            q[k] = piece.value(t);
            qd[k] = piece.rate(t);
        }
        // q'' from the model itself, consistent with the interpolated state
        self.plant
            .acceleration(&q[..n], &qd[..n], self.cart(t).acceleration, &mut qdd[..n]);
        for (k, o) in out.iter_mut().take(n).enumerate() {
            *o = [q[k], qd[k], qdd[k]];
        }
    }

    fn reference_is_exact(&self) -> bool {
        true
    }

    fn plant(&self) -> &dyn Plant {
        &*self.plant
    }

    fn label(&self) -> String {
        self.label.clone()
    }
}
