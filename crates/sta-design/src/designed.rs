//! A finished design, whatever method made it (`docs/theory.md` §4–§5, §8); its report is
//! [`DesignFigures`].

use sta_core::{CartMotion, Protocol};
use sta_exact::shooting::ShootingProtocol;
use sta_exact::ExactProtocol;
use sta_optim::OptimReport;

use crate::report::DesignFigures;

/// A design: a linear invariant-based one (closed form, or optimised with Clarabel when an
/// objective, a limit or robustness was asked for) or an exact-model one.
pub enum Designed {
    /// A linear design, with the optimiser's report when it ran.
    Linear(Box<Protocol>, Option<Box<OptimReport>>),
    /// An exact-model design (the single pendulum's inversion, (T5.1)).
    Exact(Box<ExactProtocol>),
    /// An exact-model design by multiple shooting (any plant, `docs/theory.md` §8).
    Shooting(Box<ShootingProtocol>),
}

impl std::fmt::Debug for Designed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_tuple("Designed").field(&self.name()).finish()
    }
}

impl Designed {
    /// The cart motion, for the simulator and every figure.
    pub fn motion(&self) -> &dyn CartMotion {
        match self {
            Designed::Linear(p, _) => p.as_ref(),
            Designed::Exact(p) => p.as_ref(),
            Designed::Shooting(p) => p.as_ref(),
        }
    }

    /// The motion, owned.
    pub fn into_motion(self) -> Box<dyn CartMotion> {
        match self {
            Designed::Linear(p, _) => p,
            Designed::Exact(p) => p,
            Designed::Shooting(p) => p,
        }
    }

    /// The design's label (the ansatz name, `exact:poly7 (robust)`, …).
    pub fn name(&self) -> String {
        self.motion().label()
    }

    /// Whether the motion's reference angles are the exact model's own (an exact design), so
    /// that the deviation from them is what the simulator should integrate.
    pub fn is_exact(&self) -> bool {
        matches!(self, Designed::Exact(_) | Designed::Shooting(_))
    }

    /// What the design says of itself (coefficients, conditions, the method's figures): the
    /// design-specific part of its report.
    pub fn figures(&self) -> DesignFigures {
        DesignFigures::of(self)
    }
}
