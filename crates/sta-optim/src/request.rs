//! One call from names to a design: the library side of `sta design` and `sta simulate`.
//!
//! A [`DesignRequest`] holds what a command line or a JSON file says — ansatz name, objective,
//! limits, robust flag — and [`DesignRequest::solve`] returns the protocol with its report.

use serde::{Deserialize, Serialize};
use sta_core::{bases, LinearDesign, Move, Pendulum};

use crate::design::{OptimisedDesign, Solution};
use crate::error::OptimError;
use crate::limits::Limits;
use crate::objective::Objective;
use crate::settings::OptimSettings;

/// A design asked for by names.
///
/// ```
/// use sta_core::{Move, Pendulum};
/// use sta_optim::{DesignRequest, Limits, Objective};
///
/// let req = DesignRequest::new(Pendulum::new(10.0)?, Move::new(2.0, 6.0)?, "bernstein:16")
///     .with_objective(Objective::PeakAcceleration)
///     .with_limits(Limits::none().with_track(-3.0, 5.0))
///     .with_robust(true);
/// let sol = req.solve()?;
/// assert!(sol.report.robust && sol.report.peaks.min_position >= -3.0);
/// // a basis without room for the robustness conditions is a typed error naming one with room
/// let err = DesignRequest::new(Pendulum::new(10.0)?, Move::new(2.0, 6.0)?, "poly7")
///     .with_robust(true)
///     .solve()
///     .unwrap_err();
/// assert!(err.to_string().contains("bernstein:16"));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DesignRequest {
    /// The design model.
    pub pendulum: Pendulum,
    /// The move.
    pub movement: Move,
    /// Ansatz name (`poly7`, `poly:9`, `fourier:8`, `bernstein:20`, …).
    pub ansatz: String,
    /// Objective for spare freedom; `None` means the default (accel-energy).
    pub objective: Option<Objective>,
    /// Limits.
    pub limits: Limits,
    /// Add the robustness conditions (T4.8).
    pub robust: bool,
    /// Discretisation and solver settings.
    pub settings: OptimSettings,
}

impl DesignRequest {
    /// A request for `ansatz` with the default objective, no limits, not robust.
    pub fn new(pendulum: Pendulum, movement: Move, ansatz: impl Into<String>) -> Self {
        Self {
            pendulum,
            movement,
            ansatz: ansatz.into(),
            objective: None,
            limits: Limits::none(),
            robust: false,
            settings: OptimSettings::default(),
        }
    }

    /// With an objective.
    pub fn with_objective(mut self, objective: Objective) -> Self {
        self.objective = Some(objective);
        self
    }

    /// With limits.
    pub fn with_limits(mut self, limits: Limits) -> Self {
        self.limits = limits;
        self
    }

    /// With or without the robustness conditions.
    pub fn with_robust(mut self, robust: bool) -> Self {
        self.robust = robust;
        self
    }

    /// With settings.
    pub fn with_settings(mut self, settings: OptimSettings) -> Self {
        self.settings = settings;
        self
    }

    /// Parses the ansatz name and solves.
    pub fn solve(&self) -> Result<Solution, OptimError> {
        let ansatz = bases::from_name(&self.ansatz)?;
        let base = LinearDesign::with_shared_ansatz(self.pendulum, self.movement, ansatz.into());
        let mut d = OptimisedDesign::new(base)
            .limits(self.limits)
            .robust(self.robust)
            .settings(self.settings);
        if let Some(o) = self.objective {
            d = d.objective(o);
        }
        d.solve()
    }
}
