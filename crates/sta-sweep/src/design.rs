//! What a sweep sweeps: a design method that turns a pendulum model and a move into a
//! prescribed cart motion (`docs/theory.md` §2 for the paper's design (T2.7)–(T2.8), §4 for the
//! other ansätze, §5 for exact-model designs).
//!
//! Any `Fn(Pendulum, Move) -> Result<Box<dyn CartMotion>, E>` is a [`Design`]; the linear
//! invariant-based design in any ansatz of `sta_core::bases` is [`AnsatzDesign`].

use std::fmt::Display;
use std::sync::{Arc, OnceLock};

use sta_core::{bases, Ansatz, CartMotion, LinearDesign, Move, Orientation, Pendulum, Protocol};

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
/// Reuse across a sweep: when the conditions fix every coefficient (no objective involved, as
/// for `poly7` and `poly:N`), the conditions' matrix does not depend on the pendulum or the
/// move and only the right-hand side of (T2.6) does, as `d/(σω²tf²)`; so the solution for
/// `d/(σω²tf²) = 1` is computed once and scaled (checked on construction against a second full
/// solve; designs with spare freedom are solved in full every time).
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
    unit: Arc<OnceLock<Option<Protocol>>>,
}

impl AnsatzDesign {
    /// The paper's degree-7 polynomial (T2.7).
    pub fn paper() -> Self {
        Self::new(Arc::new(bases::Polynomial::paper()))
    }

    /// Any ansatz.
    pub fn new(ansatz: Arc<dyn Ansatz>) -> Self {
        Self {
            ansatz,
            unit: Arc::new(OnceLock::new()),
        }
    }

    /// The full solve, as [`LinearDesign::solve`] does it.
    pub fn solve(&self, pendulum: Pendulum, mv: Move) -> Result<Protocol, String> {
        LinearDesign::with_shared_ansatz(pendulum, mv, self.ansatz.clone())
            .solve()
            .map_err(|e| e.to_string())
    }

    /// The solution for `d/(σω²tf²) = 1`, when the design is determined and scales.
    fn unit(&self) -> Option<&Protocol> {
        self.unit
            .get_or_init(|| {
                let p1 = Pendulum::new(1.0).and_then(|p| p.with_gravity(1.0)).ok()?;
                let unit = self.solve(p1, Move::new(1.0, 1.0).ok()?).ok()?;
                if unit.report().objective.is_some() {
                    return None;
                }
                // check the scaling on an unrelated case, hanging, before trusting it
                let p2 = Pendulum::new(3.7)
                    .and_then(|p| p.with_gravity(9.81))
                    .ok()?
                    .with_orientation(Orientation::Hanging);
                let m2 = Move::new(-2.3, 4.1).ok()?;
                let full = self.solve(p2, m2).ok()?;
                let k = m2.d() / (p2.sigma() * p2.omega2() * m2.tf() * m2.tf());
                let scale = full
                    .coefficients()
                    .iter()
                    .fold(0.0f64, |a, c| a.max(c.abs()));
                let ok = full
                    .coefficients()
                    .iter()
                    .zip(unit.coefficients())
                    .all(|(c, u)| (c - k * u).abs() <= 1e-9 * scale);
                ok.then_some(unit)
            })
            .as_ref()
    }

    /// The protocol of `mv` on `pendulum`: scaled from the unit solution when the design is
    /// determined, solved in full otherwise.
    pub fn protocol(&self, pendulum: Pendulum, mv: Move) -> Result<Protocol, String> {
        let Some(unit) = self.unit() else {
            return self.solve(pendulum, mv);
        };
        let k = mv.d() / (pendulum.sigma() * pendulum.omega2() * mv.tf() * mv.tf());
        let mut report = unit.report().clone();
        for c in &mut report.conditions {
            c.target *= k;
            c.residual *= k;
        }
        let protocol = Protocol::from_coefficients(
            std::sync::Arc::new(pendulum),
            mv,
            self.ansatz.clone(),
            unit.coefficients().iter().map(|c| k * c).collect(),
            report,
        );
        sta_core::verify_end_conditions(&protocol, mv.d()).map_err(|e| e.to_string())?;
        Ok(protocol)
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
        self.protocol(pendulum, mv)
            .map(|p| Box::new(p) as Box<dyn CartMotion>)
    }

    fn name(&self) -> String {
        self.ansatz.name()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn agree(a: &Protocol, b: &Protocol) {
        let tf = a.movement().tf();
        for i in 0..=20 {
            let t = tf * i as f64 / 20.0;
            let (x, y) = (a.cart(t), b.cart(t));
            let s = 1.0 + y.acceleration.abs() + y.position.abs();
            assert!((x.position - y.position).abs() < 1e-10 * s, "{t}");
            assert!((x.acceleration - y.acceleration).abs() < 1e-10 * s, "{t}");
        }
    }

    #[test]
    fn scaled_unit_solution_matches_the_full_solve() {
        for name in ["poly7", "poly:9", "fourier:8", "bernstein:12"] {
            let design = AnsatzDesign::from_name(name).unwrap();
            for (l, d, tf, o) in [
                (10.0, 2.0, 6.0, Orientation::Inverted),
                (1.0, -0.5, 1.5, Orientation::Inverted),
                (16.0, 12.0, 3.0, Orientation::Hanging),
            ] {
                let p = Pendulum::new(l).unwrap().with_orientation(o);
                let m = Move::new(d, tf).unwrap();
                let fast = design.protocol(p, m).unwrap();
                let full = design.solve(p, m).unwrap();
                agree(&fast, &full);
                assert!((fast.cart(tf).position - d).abs() < 1e-9 * (1.0 + d.abs()));
            }
        }
        // determined families use the cache, families with spare freedom do not
        assert!(AnsatzDesign::paper().unit().is_some());
        assert!(AnsatzDesign::from_name("bernstein:12")
            .unwrap()
            .unit()
            .is_none());
    }
}
