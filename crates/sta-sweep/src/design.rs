//! What a sweep sweeps: a design method that turns a pendulum model and a move into a
//! prescribed cart motion (`docs/theory.md` §2 for the paper's design (T2.7)–(T2.8), §4 for the
//! other ansätze, §5 for exact-model designs).
//!
//! Any `Fn(Pendulum, Move) -> Result<Box<dyn CartMotion>, E>` is a [`Design`]; the linear
//! invariant-based design in any ansatz of `sta_core::bases` is [`AnsatzDesign`].

use std::fmt::Display;
use std::sync::Arc;

use sta_core::{bases, Ansatz, CartMotion, LinearDesign, Move, Pendulum};

use crate::error::SweepError;

/// A design method: builds the cart motion of `mv` for the model `pendulum`.
///
/// Implemented for every closure `Fn(Pendulum, Move) -> Result<Box<dyn CartMotion>, E>` with a
/// displayable error, so other design methods plug in without a wrapper.
pub trait Design: Send + Sync {
    /// The motion, or why it cannot be designed (the sweep records the reason).
    fn motion(&self, pendulum: Pendulum, mv: Move) -> Result<Box<dyn CartMotion>, String>;

    /// A short label (the ansatz name), for reports and legends.
    fn name(&self) -> String {
        "custom".into()
    }
}

impl<F, E> Design for F
where
    F: Fn(Pendulum, Move) -> Result<Box<dyn CartMotion>, E> + Send + Sync,
    E: Display,
{
    fn motion(&self, pendulum: Pendulum, mv: Move) -> Result<Box<dyn CartMotion>, String> {
        self(pendulum, mv).map_err(|e| e.to_string())
    }
}

/// A design with a name attached (see [`named`]).
pub struct Named<D> {
    name: String,
    inner: D,
}

/// Gives a design (typically a closure) a name for reports.
pub fn named<D: Design>(name: impl Into<String>, design: D) -> Named<D> {
    Named {
        name: name.into(),
        inner: design,
    }
}

impl<D: Design> Design for Named<D> {
    fn motion(&self, pendulum: Pendulum, mv: Move) -> Result<Box<dyn CartMotion>, String> {
        self.inner.motion(pendulum, mv)
    }
    fn name(&self) -> String {
        self.name.clone()
    }
}

/// The linear invariant-based design ([`LinearDesign`]) in one ansatz, with the default
/// objective for any spare freedom. The ansatz is shared across every design it makes.
///
/// ```
/// use sta_sweep::{AnsatzDesign, Design};
/// use sta_core::{Move, Pendulum};
/// let poly7 = AnsatzDesign::paper();
/// let m = poly7.motion(Pendulum::new(10.0)?, Move::new(2.0, 6.0)?).unwrap();
/// assert!((m.cart(6.0).position - 2.0).abs() < 1e-12);
/// assert!(AnsatzDesign::from_name("fourier:8").is_ok());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone)]
pub struct AnsatzDesign {
    ansatz: Arc<dyn Ansatz>,
}

impl AnsatzDesign {
    /// The paper's degree-7 polynomial (T2.7).
    pub fn paper() -> Self {
        Self::new(Arc::new(bases::Polynomial::paper()))
    }

    /// Any ansatz.
    pub fn new(ansatz: Arc<dyn Ansatz>) -> Self {
        Self { ansatz }
    }

    /// An ansatz by its CLI name (`poly7`, `poly:N`, `fourier:N`, `bernstein:N`, …).
    pub fn from_name(name: &str) -> Result<Self, SweepError> {
        Ok(Self::new(Arc::from(bases::from_name(name)?)))
    }

    /// The ansatz.
    pub fn ansatz(&self) -> &Arc<dyn Ansatz> {
        &self.ansatz
    }
}

impl Design for AnsatzDesign {
    fn motion(&self, pendulum: Pendulum, mv: Move) -> Result<Box<dyn CartMotion>, String> {
        LinearDesign::with_shared_ansatz(pendulum, mv, self.ansatz.clone())
            .solve()
            .map(|p| Box::new(p) as Box<dyn CartMotion>)
            .map_err(|e| e.to_string())
    }

    fn name(&self) -> String {
        self.ansatz.name()
    }
}
