//! The `f_n` column of `sta export` and `simulate --trace`: the force on a cart with mass that
//! realises the move on the exact model (`docs/theory.md` §10.3, the cart's inverse dynamics
//! (T10.20)) at each sample, as the simulator's trace carries it (`Trace::force_n`: the exact
//! run's `θ, θ'`, `θ''` from the exact equation of motion, the cart's `x0'`, `x0''`).

use sta_core::Plant;
use sta_sim::Trace;

use crate::error::CliError;

/// The column's name (N).
pub const NAME: &str = "f_n";

/// The force at every sample of `trace` (N), `None` when `plant` has no cart mass (no column);
/// a value that is not finite is a numerical error naming its instant.
pub fn cart_forces(plant: &dyn Plant, trace: &Trace) -> Result<Option<Vec<f64>>, CliError> {
    if plant.cart_force_model().is_none() {
        return Ok(None);
    }
    if let Some((k, _)) = trace
        .force_n
        .iter()
        .enumerate()
        .find(|(_, f)| !f.is_finite())
    {
        return Err(CliError::Numerical(format!(
            "the cart force is not finite at t = {} s",
            sta_core::number_text(trace.t.get(k).copied().unwrap_or(f64::NAN))
        )));
    }
    Ok(Some(trace.force_n.clone()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use sta_core::bases::Polynomial;
    use sta_core::{CartForceModel, CartMotion, FlatModel, Kernel, LinearDesign, Move, Pendulum};
    use sta_sim::{SimSettings, Simulator};

    /// The classic cart-pole with a point mass: cart `M`, bob `m` on a massless rod `l`, the
    /// cart force `F = (M + m) x0'' − m l (θ'' cos θ − θ'² sin θ)` (θ from upright), written
    /// here from the Lagrangian independently of the core.
    #[derive(Debug)]
    struct CartPole {
        pendulum: Pendulum,
        cart: f64,
        bob: f64,
    }

    impl Plant for CartPole {
        fn name(&self) -> String {
            "cart-pole".into()
        }
        fn coordinates(&self) -> usize {
            1
        }
        fn flat(&self) -> FlatModel {
            self.pendulum.flat()
        }
        fn acceleration(&self, q: &[f64], qd: &[f64], u: f64, qdd: &mut [f64]) {
            self.pendulum.acceleration(q, qd, u, qdd)
        }
        fn linear_acceleration(&self, q: &[f64], qd: &[f64], u: f64, qdd: &mut [f64]) {
            self.pendulum.linear_acceleration(q, qd, u, qdd)
        }
        fn excitation_energy(&self, q: &[f64], qd: &[f64]) -> f64 {
            self.pendulum.excitation_energy(q, qd)
        }
        fn excitation_range(&self) -> f64 {
            self.pendulum.excitation_range()
        }
        fn kernel(&self) -> Option<Kernel> {
            None
        }
        fn cart_force_model(&self) -> Option<CartForceModel> {
            Some(CartForceModel {
                mass: self.cart + self.bob,
                friction: 0.0,
                coupling: vec![-self.bob * self.pendulum.l()],
            })
        }
        fn cart_force(&self, q: &[f64], qd: &[f64], qdd: &[f64], _v: f64, u: f64) -> Option<f64> {
            let (m, l) = (self.bob, self.pendulum.l());
            Some((self.cart + m) * u - m * l * (qdd[0] * q[0].cos() - qd[0] * qd[0] * q[0].sin()))
        }
    }

    #[test]
    fn the_column_is_the_plants_inverse_dynamics_at_each_exact_state() {
        let pendulum = Pendulum::new(0.5).unwrap();
        let plant = CartPole {
            pendulum,
            cart: 1.0,
            bob: 0.1,
        };
        let mv = Move::new(0.5, 2.0).unwrap();
        let p = LinearDesign::new(pendulum, mv, Polynomial::paper())
            .solve()
            .unwrap();
        let sim = Simulator::new(SimSettings::default()).unwrap();
        let instants: Vec<f64> = (0..=200).map(|k| 0.01 * k as f64).collect();
        let (_, _, trace) = sim.trace_at(&p, &plant, &instants).unwrap();
        let f = cart_forces(&plant, &trace).unwrap().unwrap();
        assert_eq!(f.len(), instants.len());
        for (k, &t) in instants.iter().enumerate() {
            let (th, w) = (trace.theta[k], trace.theta_dot[k]);
            let c = p.cart(t);
            // θ'' of the exact pendulum (T1.1), written out: (g sin θ − x0'' cos θ)/l
            let thdd = (9.81 * th.sin() - c.acceleration * th.cos()) / 0.5;
            let want = 1.1 * c.acceleration - 0.05 * (thdd * th.cos() - w * w * th.sin());
            assert!((f[k] - want).abs() <= 1e-9 * (1.0 + want.abs()), "t = {t}");
        }
        // from rest, with no acceleration at the start: no force
        assert!(f[0].abs() < 1e-9);
        // a plant without a cart mass has no column
        assert!(cart_forces(&pendulum, &trace).unwrap().is_none());
    }
}
