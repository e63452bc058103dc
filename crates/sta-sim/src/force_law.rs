//! A force on the cart as a function of time (`docs/theory.md` §10.3, (T10.22)): the input of a
//! force-driven run ([`Simulator::simulate_force_driven`](crate::Simulator::simulate_force_driven)).
//! [`DesignedForce`] is a designed move's own force, the exact inverse dynamics (T10.20)
//! evaluated along the move's exact response at any instant (on the integrator's dense output,
//! error O(h⁶)); any `Fn(f64) -> f64` is a force law too.

use sta_core::{CartMotion, Plant, MAX_COORDINATES};

use crate::force::{force_at, ForceOf, StepLog};

/// A horizontal force on the cart, N, at time `t` (s).
pub trait ForceLaw {
    /// F(t), N.
    fn force(&self, t: f64) -> f64;
}

impl<F: Fn(f64) -> f64> ForceLaw for F {
    fn force(&self, t: f64) -> f64 {
        self(t)
    }
}

/// The force that realises `motion` on `plant`'s exact model (T10.20), on the exact run's
/// accepted steps; 0 outside `[0, tf]` (the cart at rest). Made by
/// [`Simulator::designed_force`](crate::Simulator::designed_force).
pub struct DesignedForce<'a, M: ?Sized, P: ?Sized> {
    pub(crate) motion: &'a M,
    pub(crate) plant: &'a P,
    pub(crate) log: StepLog,
    pub(crate) deviation: bool,
    pub(crate) duration: f64,
}

impl<M: CartMotion + ?Sized, P: Plant + ?Sized> DesignedForce<'_, M, P> {
    /// The move's duration `tf`, s.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// F at `samples ≥ 2` evenly spaced instants of `[0, tf]`, N.
    pub fn sample(&self, samples: usize) -> Vec<f64> {
        let count = samples.max(2);
        (0..count)
            .map(|i| self.force(self.duration * i as f64 / (count - 1) as f64))
            .collect()
    }
}

impl<M: CartMotion + ?Sized, P: Plant + ?Sized> ForceLaw for DesignedForce<'_, M, P> {
    fn force(&self, t: f64) -> f64 {
        if !(0.0..=self.duration).contains(&t) {
            return 0.0;
        }
        let n = self.log.coordinates();
        let (mut q, mut qd) = ([0.0; MAX_COORDINATES], [0.0; MAX_COORDINATES]);
        if !self.log.state(t, &mut q[..n], &mut qd[..n]) {
            return f64::NAN;
        }
        if self.deviation {
            let mut r = [[0.0; 3]; MAX_COORDINATES];
            self.motion.reference(t, &mut r[..n]);
            for i in 0..n {
                q[i] += r[i][0];
                qd[i] += r[i][1];
            }
        }
        let of = ForceOf::Exact { deviation: false };
        force_at(self.plant, self.motion, of, t, &q[..n], &qd[..n]).0
    }
}
