//! One call from names to a design: the library side of `sta design` and `sta simulate`
//! (`docs/theory.md` (T4.4)–(T4.8), (T7.6)–(T7.7)).
//!
//! A [`DesignRequest`] holds what a command line says — a plant, the move, ansatz name,
//! objective, limits, robust flag — and [`DesignRequest::solve`] returns the protocol with its
//! report. The plant is any [`Plant`], held shared; a request is therefore not serialisable
//! itself (a plant is a trait object): a caller that reads requests from files describes the
//! plant in its own terms and builds it, then the request.

use std::fmt;
use std::sync::Arc;

use sta_core::{bases, LinearDesign, Move, Plant};

use crate::design::OptimisedDesign;
use crate::error::OptimError;
use crate::insensitivity::Insensitivity;
use crate::limits::Limits;
use crate::objective::Objective;
use crate::report::Solution;
use crate::settings::OptimSettings;

/// A design asked for by names, on any plant.
///
/// ```
/// use sta_core::{Chain, Move, Orientation, Pendulum};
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
/// // an inverted double pendulum: least peak acceleration, robust (a pair of conditions per mode)
/// let chain = Chain::new(vec![1.0, 0.8], vec![1.0, 1.0])?;
/// let sol = DesignRequest::new(chain, Move::new(0.05, 2.0)?, "bernstein:24")
///     .with_objective(Objective::PeakAcceleration)
///     .with_robust(true)
///     .solve()?;
/// assert_eq!(sol.report.rank, 16); // 10 of z, 2 of the cart, 2 × 2 robust
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone)]
pub struct DesignRequest {
    /// The design model.
    pub plant: Arc<dyn Plant>,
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
    /// A residual bound over a parameter range (T7.12), if any.
    pub insensitivity: Option<Insensitivity>,
    /// Discretisation and solver settings.
    pub settings: OptimSettings,
    /// The start and end states, when not rest to rest (`docs/theory.md` (T12.13)).
    pub boundary: Option<sta_core::Boundary>,
}

impl DesignRequest {
    /// A request for `ansatz` on `plant` (a [`Pendulum`](sta_core::Pendulum), a
    /// [`Chain`](sta_core::Chain), any [`Plant`]) with the default objective, no limits, not
    /// robust.
    pub fn new(plant: impl Plant + 'static, movement: Move, ansatz: impl Into<String>) -> Self {
        Self::shared(Arc::new(plant), movement, ansatz)
    }

    /// As [`DesignRequest::new`], for a plant already shared.
    pub fn shared(plant: Arc<dyn Plant>, movement: Move, ansatz: impl Into<String>) -> Self {
        Self {
            plant,
            movement,
            ansatz: ansatz.into(),
            objective: None,
            limits: Limits::none(),
            robust: false,
            insensitivity: None,
            settings: OptimSettings::default(),
            boundary: None,
        }
    }

    /// From `boundary.start` to `boundary.end` (`docs/theory.md` (T12.13)): the boundary's
    /// values are the right-hand sides of the move's equality rows; the acceleration, jerk and
    /// angle limits and the objectives apply as for a rest-to-rest move.
    pub fn with_boundary(mut self, boundary: sta_core::Boundary) -> Self {
        self.boundary = Some(boundary);
        self
    }

    /// With a residual bound over a parameter range (T7.12), or without (`None`).
    pub fn with_insensitivity(mut self, spec: Option<Insensitivity>) -> Self {
        self.insensitivity = spec;
        self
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
        let mut base = LinearDesign::shared(self.plant.clone(), self.movement, ansatz.into());
        if let Some(b) = &self.boundary {
            base = base.with_boundary(b.clone())?;
        }
        let mut d = OptimisedDesign::new(base)
            .limits(self.limits)
            .robust(self.robust)
            .insensitive(self.insensitivity.clone())
            .settings(self.settings);
        if let Some(o) = self.objective {
            d = d.objective(o);
        }
        d.solve()
    }
}

impl fmt::Debug for DesignRequest {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("DesignRequest")
            .field("plant", &self.plant.describe())
            .field("movement", &self.movement)
            .field("ansatz", &self.ansatz)
            .field("objective", &self.objective)
            .field("limits", &self.limits)
            .field("robust", &self.robust)
            .field(
                "insensitivity",
                &self.insensitivity.as_ref().map(|i| &i.parameter),
            )
            .finish()
    }
}
