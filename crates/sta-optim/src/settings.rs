//! Settings of the optimised designs, with a builder in the style of Clarabel's
//! `DefaultSettingsBuilder`: every field has a documented default, `build()` validates.

use serde::{Deserialize, Serialize};

use crate::error::OptimError;

/// How the optimisation problems are discretised and solved.
///
/// ```
/// use sta_optim::OptimSettings;
/// let s = OptimSettings::builder().grid_points(800).fine_factor(20).build()?;
/// assert_eq!(s.fine_points(), 16_000);
/// assert!(OptimSettings::builder().grid_points(3).build().is_err());
/// # Ok::<(), sta_optim::OptimError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OptimSettings {
    /// Points of the constraint grid on `[0, tf]`, ends included. Default 500.
    pub grid_points: usize,
    /// The check grid has `grid_points × fine_factor` points (at least 10). Default 10.
    pub fine_factor: usize,
    /// Rounds in which check-grid points that break a limit (or exceed the least-peak LP's
    /// value) join the constraint grid and a persisting overshoot tightens its limit's margin.
    /// Default 16: a limit met only after its margin has grown needs a few rounds more than
    /// the points alone.
    pub refinements: usize,
    /// Limits are imposed tightened by this fraction, so that solver tolerance cannot break
    /// them. Default 1e-6.
    pub limit_margin: f64,
    /// Clarabel's iteration limit. Default 200.
    pub max_iter: u32,
    /// Clarabel's gap and feasibility tolerances (absolute and relative). Default 1e-8.
    pub tolerance: f64,
    /// Accept Clarabel's `AlmostSolved` (with a warning in the report). Default true.
    pub accept_almost_solved: bool,
    /// Clarabel's iterative refinement of each KKT solve. Default false: it doubles the solve
    /// time here, and the conditions do not depend on it (they hold by construction) nor do
    /// the limits (they are checked on the check grid, with a margin).
    pub iterative_refinement: bool,
    /// Solve each problem by cutting planes: first on every 8th constraint-grid point (and
    /// the last), then with the points the solution breaks added, until it breaks none. The
    /// optimum is the full grid's (to solver tolerance), as each reduced problem is a
    /// relaxation of it; false solves on the whole grid at once. Default true.
    #[serde(default = "yes")]
    pub coarse_start: bool,
}

fn yes() -> bool {
    true
}

impl Default for OptimSettings {
    fn default() -> Self {
        Self {
            grid_points: 500,
            fine_factor: 10,
            refinements: 16,
            limit_margin: 1e-6,
            max_iter: 200,
            tolerance: 1e-8,
            accept_almost_solved: true,
            iterative_refinement: false,
            coarse_start: true,
        }
    }
}

impl OptimSettings {
    /// A builder starting from the defaults.
    pub fn builder() -> OptimSettingsBuilder {
        OptimSettingsBuilder(Self::default())
    }

    /// Points of the check grid.
    pub fn fine_points(&self) -> usize {
        self.grid_points * self.fine_factor
    }

    /// Checks every setting is in its domain.
    pub fn validate(&self) -> Result<(), OptimError> {
        let bad = |name, value: f64, reason| {
            Err(OptimError::InvalidSetting {
                name,
                value,
                reason,
            })
        };
        if !(10..=1_000_000).contains(&self.grid_points) {
            return bad(
                "grid_points",
                self.grid_points as f64,
                "must be between 10 and 1e6",
            );
        }
        if self.fine_factor < 10 || self.fine_points() > 10_000_000 {
            return bad(
                "fine_factor",
                self.fine_factor as f64,
                "must be at least 10 (and the check grid at most 1e7 points)",
            );
        }
        if !(0.0..0.1).contains(&self.limit_margin) {
            return bad("limit_margin", self.limit_margin, "must be in [0, 0.1)");
        }
        if self.max_iter == 0 {
            return bad("max_iter", 0.0, "must be positive");
        }
        if !(self.tolerance > 0.0 && self.tolerance < 1e-2) {
            return bad("tolerance", self.tolerance, "must be in (0, 1e-2)");
        }
        Ok(())
    }
}

/// Builder of [`OptimSettings`]; see the field docs there for the defaults.
#[derive(Debug, Clone, Copy)]
pub struct OptimSettingsBuilder(OptimSettings);

impl OptimSettingsBuilder {
    /// Points of the constraint grid (default 500).
    pub fn grid_points(mut self, n: usize) -> Self {
        self.0.grid_points = n;
        self
    }
    /// Check-grid refinement factor (default 10, at least 10).
    pub fn fine_factor(mut self, f: usize) -> Self {
        self.0.fine_factor = f;
        self
    }
    /// Refinement rounds (default 6).
    pub fn refinements(mut self, r: usize) -> Self {
        self.0.refinements = r;
        self
    }
    /// Relative tightening of the limits (default 1e-6).
    pub fn limit_margin(mut self, m: f64) -> Self {
        self.0.limit_margin = m;
        self
    }
    /// Clarabel's iteration limit (default 200).
    pub fn max_iter(mut self, n: u32) -> Self {
        self.0.max_iter = n;
        self
    }
    /// Clarabel's tolerances (default 1e-8).
    pub fn tolerance(mut self, t: f64) -> Self {
        self.0.tolerance = t;
        self
    }
    /// Whether `AlmostSolved` is accepted (default true).
    pub fn accept_almost_solved(mut self, yes: bool) -> Self {
        self.0.accept_almost_solved = yes;
        self
    }
    /// Clarabel's iterative refinement (default false).
    pub fn iterative_refinement(mut self, yes: bool) -> Self {
        self.0.iterative_refinement = yes;
        self
    }
    /// Cutting-plane solves from a coarse subset of the constraint grid (default true).
    pub fn coarse_start(mut self, yes: bool) -> Self {
        self.0.coarse_start = yes;
        self
    }
    /// The settings, validated.
    pub fn build(self) -> Result<OptimSettings, OptimError> {
        self.0.validate()?;
        Ok(self.0)
    }
}
