//! What a sweep sweeps: a design method that turns a pendulum model and a move into a
//! prescribed cart motion (`docs/theory.md` §2 for the paper's design (T2.7)–(T2.8), §4 for the
//! other ansätze, §5 for exact-model designs).
//!
//! Any `Fn(&PlantSpec, Move) -> Result<Box<dyn CartMotion>, E>` is a [`Design`]; the
//! canonical one, from a design description to a motion for any plant, is the facade's
//! [`Designer`] (closed form, optimiser or exact design, names parsed once).

use std::fmt::Display;

use sta_core::{CartMotion, Deadline, Move};
use sta_design::{Designed, Designer, PlantSpec};

/// A design method: builds the cart motion of `mv` for the model `plant`.
///
/// Implemented for the facade's [`Designer`] and for every closure
/// `Fn(&PlantSpec, Move) -> Result<Box<dyn CartMotion>, E>` with a displayable error, so other
/// design methods plug in without a wrapper.
pub trait Design: Send + Sync {
    /// The motion, or why it cannot be designed (the sweep records the reason).
    fn motion(&self, plant: &PlantSpec, mv: Move) -> Result<Box<dyn CartMotion>, String>;

    /// A short label (the ansatz name), for reports and legends.
    fn name(&self) -> String {
        "custom".into()
    }

    /// The wall-time budget of the designs (default none): a sweep stops designing and
    /// simulating when it runs out and fails with [`SweepError::TimeBudget`](crate::SweepError::TimeBudget).
    fn deadline(&self) -> Deadline {
        Deadline::none()
    }
}

impl<F, E> Design for F
where
    F: Fn(&PlantSpec, Move) -> Result<Box<dyn CartMotion>, E> + Send + Sync,
    E: Display,
{
    fn motion(&self, plant: &PlantSpec, mv: Move) -> Result<Box<dyn CartMotion>, String> {
        self(plant, mv).map_err(|e| e.to_string())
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
    fn motion(&self, plant: &PlantSpec, mv: Move) -> Result<Box<dyn CartMotion>, String> {
        self.inner.motion(plant, mv)
    }
    fn name(&self) -> String {
        self.name.clone()
    }
    fn deadline(&self) -> Deadline {
        self.inner.deadline()
    }
}

impl Design for Designer {
    fn motion(&self, plant: &PlantSpec, mv: Move) -> Result<Box<dyn CartMotion>, String> {
        self.design(plant, mv)
            .map(Designed::into_motion)
            .map_err(|e| e.to_string())
    }

    fn deadline(&self) -> Deadline {
        Designer::deadline(self)
    }

    fn name(&self) -> String {
        let c = self.choice();
        let name = c.ansatz.clone().unwrap_or_else(|| "default".into());
        if c.robust {
            format!("{name} (robust)")
        } else {
            name
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sta_core::{bases, LinearDesign, Orientation, Pendulum, Protocol};
    use std::sync::Arc;

    fn agree(a: &dyn CartMotion, b: &Protocol) {
        let tf = b.movement().tf();
        for i in 0..=20 {
            let t = tf * i as f64 / 20.0;
            let (x, y) = (a.cart(t), b.cart(t));
            let s = 1.0 + y.acceleration.abs() + y.position.abs();
            assert!((x.position - y.position).abs() < 1e-10 * s, "{t}");
            assert!((x.acceleration - y.acceleration).abs() < 1e-10 * s, "{t}");
        }
    }

    #[test]
    fn the_designer_matches_the_full_solve() {
        for name in ["poly7", "poly:9", "fourier:8", "bernstein:12"] {
            let design = Designer::named(name).unwrap();
            let ansatz: Arc<dyn sta_core::Ansatz> = bases::from_name(name).unwrap().into();
            for (l, d, tf, o) in [
                (10.0, 2.0, 6.0, Orientation::Inverted),
                (1.0, -0.5, 1.5, Orientation::Inverted),
                (16.0, 12.0, 3.0, Orientation::Hanging),
            ] {
                let p = Pendulum::new(l).unwrap().with_orientation(o);
                let m = Move::new(d, tf).unwrap();
                let fast = design.motion(&p.into(), m).unwrap();
                let full = LinearDesign::shared(Arc::new(p), m, ansatz.clone())
                    .solve()
                    .unwrap();
                agree(&*fast, &full);
                assert!((fast.cart(tf).position - d).abs() < 1e-9 * (1.0 + d.abs()));
            }
        }
        assert_eq!(Designer::paper().name(), "poly7");
    }
}
