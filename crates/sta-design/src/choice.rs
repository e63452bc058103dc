//! What to design: the ansatz by name, the objective for spare freedom, the limits and the
//! robustness conditions (`docs/theory.md` §4, §5), and the move on a plant.

use serde::{Deserialize, Serialize};
use sta_core::Boundary;
use sta_optim::{Limits, Objective};

use crate::insensitive::InsensitivitySpec;
use crate::plant::PlantSpec;

/// How to design a move, independent of the plant and the move.
///
/// `ansatz` names a basis (`poly7`, `poly:N`, `fourier:N`, `bernstein:N`) or an exact design
/// (`exact`, `exact:BASIS`); `None` is the plant's unique polynomial design
/// ([`PlantSpec::default_ansatz`]).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct DesignChoice {
    /// Ansatz name; `None` for the plant's default.
    #[serde(default)]
    pub ansatz: Option<String>,
    /// Objective for spare freedom; `None` is least acceleration energy.
    #[serde(default)]
    pub objective: Option<Objective>,
    /// Limits on the cart and the angles.
    #[serde(default)]
    pub limits: Limits,
    /// First-order insensitivity to a common length error (a pair of conditions per mode).
    #[serde(default)]
    pub robust: bool,
    /// A bound on the residual Θ over a range of one parameter (T7.12), if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub insensitive: Option<InsensitivitySpec>,
    /// Hoisting during the move: the rope's final length and profile (`docs/theory.md`
    /// §11.1), if the length changes.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hoist: Option<crate::hoist::HoistChoice>,
}

impl DesignChoice {
    /// The plain design in ansatz `name`.
    pub fn named(name: impl Into<String>) -> Self {
        Self {
            ansatz: Some(name.into()),
            ..Self::default()
        }
    }

    /// With an objective.
    pub fn objective(mut self, objective: Objective) -> Self {
        self.objective = Some(objective);
        self
    }

    /// With limits.
    pub fn limits(mut self, limits: Limits) -> Self {
        self.limits = limits;
        self
    }

    /// With the robustness conditions.
    pub fn robust(mut self) -> Self {
        self.robust = true;
        self
    }

    /// With a residual bound over a parameter range.
    pub fn insensitive(mut self, spec: InsensitivitySpec) -> Self {
        self.insensitive = Some(spec);
        self
    }

    /// The ansatz name for `plant`: the one given, or the plant's default — with a residual
    /// bound over a range, which needs freedom beyond the conditions, `bernstein:(4N+16)` for
    /// N links.
    pub fn ansatz_for(&self, plant: &PlantSpec) -> String {
        match (&self.ansatz, &self.insensitive) {
            (Some(a), _) => a.clone(),
            (None, Some(_)) => format!("bernstein:{}", 4 * plant.links().max(1) + 16),
            (None, None) => plant.default_ansatz(),
        }
    }

    /// The choice as it applies to `plant`: a hoist to the plant's own first length is no
    /// hoisting (`docs/theory.md` (T11.7)), so the single-input design is made, to the bit.
    pub fn for_plant(&self, plant: &PlantSpec) -> std::borrow::Cow<'_, DesignChoice> {
        let same = match (&self.hoist, plant.values("l")) {
            (Some(h), Ok(l)) => l.first() == Some(&h.l_final),
            _ => false,
        };
        if same {
            std::borrow::Cow::Owned(DesignChoice {
                hoist: None,
                ..self.clone()
            })
        } else {
            std::borrow::Cow::Borrowed(self)
        }
    }

    /// Whether an objective, a limit, robustness or a residual bound asks for the optimiser.
    pub fn optimised(&self) -> bool {
        self.objective.is_some()
            || self.robust
            || !self.limits.is_empty()
            || self.insensitive.is_some()
    }
}

/// A whole design description: plant, move (`d` in m, `tf` in s) and choice.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DesignSpec {
    /// The design model.
    pub plant: PlantSpec,
    /// Displacement, m.
    pub d: f64,
    /// Duration, s.
    pub tf: f64,
    /// How to design.
    #[serde(default)]
    pub choice: DesignChoice,
    /// The states the move starts from and ends in, when not rest at 0 to rest at `d`
    /// (`docs/theory.md` §12).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub boundary: Option<Boundary>,
}

impl DesignSpec {
    /// The plant's default design of a move by `d` in `tf`.
    pub fn new(plant: PlantSpec, d: f64, tf: f64) -> Self {
        Self {
            plant,
            d,
            tf,
            choice: DesignChoice::default(),
            boundary: None,
        }
    }

    /// With a design choice.
    pub fn with_choice(mut self, choice: DesignChoice) -> Self {
        self.choice = choice;
        self
    }

    /// With a start and an end state other than rest to rest.
    pub fn with_boundary(mut self, boundary: Boundary) -> Self {
        self.boundary = Some(boundary);
        self
    }
}
