//! A finished design, whatever method made it (`docs/theory.md` §4–§5, §8): a trait object
//! ([`DesignKind`]) that answers every question the front ends ask of a design — its motion,
//! its report ([`DesignFigures`]), the coefficients a design file keeps, what its angle limit
//! bounds, and whether the simulator should integrate the deviation from its angles — so that
//! no caller matches on how the design was made. The kinds are in `kinds.rs`.

use sta_core::{CartMotion, Protocol};
use sta_exact::shooting::ShootingProtocol;
use sta_exact::ExactProtocol;
use sta_optim::OptimReport;

use crate::kinds::LinearDesigned;
use crate::report::DesignFigures;

/// What a design is, whatever method made it.
pub trait DesignKind: Send + Sync {
    /// The cart motion, for the simulator and every figure.
    fn motion(&self) -> &dyn CartMotion;
    /// The motion, owned.
    fn into_motion(self: Box<Self>) -> Box<dyn CartMotion>;
    /// What the design says of itself (coefficients, conditions, the method's figures): the
    /// design-specific part of its report.
    fn figures(&self) -> DesignFigures;
    /// The coefficients a design file keeps to check a reloaded design against: the basis
    /// coefficients, or a shooting design's corrections segment by segment.
    fn stored_coefficients(&self) -> Vec<f64>;
    /// What a limit of `deg` degrees on the angles bounds in the design's own coordinates: the
    /// linear designs limit the linear model's coordinate (α/l for one link) by sin θ_max
    ///, the exact designs θ_i itself, in rad.
    fn angle_bound(&self, deg: f64) -> f64;
    /// Whether the motion's reference angles are the exact model's own (an exact design), so
    /// that the deviation from them is what the simulator should integrate.
    fn is_exact(&self) -> bool;
    /// The optimiser's report, when the optimiser made the design.
    fn optimiser(&self) -> Option<&OptimReport> {
        None
    }

    /// x0 in powers of τ = t/tf (m), when the motion is one polynomial (a linear design on a
    /// polynomial basis): what generated controller code evaluates (`docs/theory.md` (T14.20)).
    fn cart_monomials(&self) -> Option<&[f64]> {
        None
    }
}

/// A design: a linear invariant-based one (closed form, or optimised with Clarabel when an
/// objective, a limit or robustness was asked for) or an exact-model one, as a
/// [`DesignKind`].
pub struct Designed(Box<dyn DesignKind>);

impl std::fmt::Debug for Designed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_tuple("Designed").field(&self.name()).finish()
    }
}

impl Designed {
    /// A design of any kind.
    pub fn new(kind: impl DesignKind + 'static) -> Self {
        Self(Box::new(kind))
    }

    /// A linear design, with the optimiser's report when it ran.
    pub fn linear(protocol: Protocol, optimiser: Option<OptimReport>) -> Self {
        Self::new(LinearDesigned {
            protocol,
            optimiser,
        })
    }

    /// An exact-model design (the single pendulum's inversion, (T5.1)).
    pub fn exact(protocol: ExactProtocol) -> Self {
        Self::new(protocol)
    }

    /// An exact-model design by multiple shooting (any plant, `docs/theory.md` §8).
    pub fn shooting(protocol: ShootingProtocol) -> Self {
        Self::new(protocol)
    }

    /// The design's kind.
    pub fn kind(&self) -> &dyn DesignKind {
        self.0.as_ref()
    }

    /// The cart motion, for the simulator and every figure.
    pub fn motion(&self) -> &dyn CartMotion {
        self.0.motion()
    }

    /// The motion, owned.
    pub fn into_motion(self) -> Box<dyn CartMotion> {
        self.0.into_motion()
    }

    /// The design's label (the ansatz name, `exact:poly7 (robust)`, …).
    pub fn name(&self) -> String {
        self.motion().label()
    }

    /// [`DesignKind::is_exact`].
    pub fn is_exact(&self) -> bool {
        self.0.is_exact()
    }

    /// [`DesignKind::figures`].
    pub fn figures(&self) -> DesignFigures {
        self.0.figures()
    }

    /// [`DesignKind::optimiser`].
    pub fn optimiser(&self) -> Option<&OptimReport> {
        self.0.optimiser()
    }

    /// [`DesignKind::cart_monomials`].
    pub fn cart_monomials(&self) -> Option<&[f64]> {
        self.0.cart_monomials()
    }

    /// [`DesignKind::stored_coefficients`].
    pub fn stored_coefficients(&self) -> Vec<f64> {
        self.0.stored_coefficients()
    }

    /// [`DesignKind::angle_bound`].
    pub fn angle_bound(&self, deg: f64) -> f64 {
        self.0.angle_bound(deg)
    }
}
