//! A shaped load path under the trolley's limits and objectives (`docs/theory.md` §11.1,
//! (T11.24)–(T11.26)): for a given rope profile the trolley's position, velocity, acceleration
//! and jerk (T11.22) and the designed angle (T11.3) are affine in y's coefficients, so the
//! optimiser of §4 takes them as the rows of an [`AffineMap`] and spends the freedom of the
//! ten rest conditions (T11.21) on least acceleration energy or least peak acceleration under
//! any of `--v-max`, `--a-max`, `--j-max`, `--x-min`, `--x-max` and `--theta-max`.

use std::sync::Arc;

use sta_core::{Ansatz, CartMotion, CartQuantity, HoistMove};
use sta_optim::{AffineDesign, AffineMap, Limits, Objective, OptimReport};

use super::HoistDesignError;

/// The trolley and the angle of the load path `d·a1 + y` on one rope, as rows in y's
/// coefficients (T11.22) with `d·a1`'s own figures as offsets.
struct TrolleyMap {
    /// The `d·a1` design on the rope.
    base: HoistMove,
    ansatz: Arc<dyn Ansatz>,
}

impl AffineMap for TrolleyMap {
    fn ansatz(&self) -> &dyn Ansatz {
        &*self.ansatz
    }

    fn duration(&self) -> f64 {
        self.base.movement().tf()
    }

    fn distance(&self) -> f64 {
        self.base.movement().d()
    }

    fn cart_row(&self, quantity: CartQuantity, tau: f64, out: &mut [f64]) -> f64 {
        self.base.trolley_row(&*self.ansatz, quantity, tau, out);
        let s = self.base.cart(tau * self.duration());
        match quantity {
            CartQuantity::Position => s.position,
            CartQuantity::Velocity => s.velocity,
            CartQuantity::Acceleration => s.acceleration,
            CartQuantity::Jerk => s.jerk,
        }
    }

    fn coordinates(&self) -> usize {
        1
    }

    fn coordinate_row(&self, _: usize, tau: f64, out: &mut [f64]) -> f64 {
        self.base.angle_row(&*self.ansatz, tau, out);
        self.base.designed_angle(tau * self.duration())[0]
    }

    fn motion(&self, c: &[f64]) -> Box<dyn CartMotion> {
        Box::new(self.shaped(c.to_vec(), None))
    }

    fn output(&self, c: &[f64], tau: f64) -> f64 {
        let mut x = [0.0];
        self.base.load_path(tau * self.duration(), &mut x);
        x[0] + self.ansatz.eval(c, tau, 0)
    }
}

impl TrolleyMap {
    fn shaped(&self, c: Vec<f64>, objective: Option<(String, f64)>) -> HoistMove {
        self.base
            .clone()
            .with_path(self.ansatz.clone(), c, objective)
    }
}

/// The load path `d·a1 + y` on the rope of `linear` (the `d·a1` design), y in `ansatz`
/// minimising `objective` under `limits` (T11.24)–(T11.26); the limits no such y meets are
/// named in an [`OptimError::Infeasible`](sta_optim::OptimError::Infeasible). Returns the
/// design and the optimiser's report (the LP's grid peak, the true peaks, the solver's figures).
pub fn shape_load_path(
    linear: HoistMove,
    ansatz: Arc<dyn Ansatz>,
    limits: Limits,
    objective: Objective,
) -> Result<(HoistMove, OptimReport), HoistDesignError> {
    let (system, red) = linear.path_conditions(&*ansatz)?;
    let energy = linear.path_energy(&*ansatz);
    let map = TrolleyMap {
        base: linear,
        ansatz,
    };
    let solution = AffineDesign::new(&map, &system, &red, &energy)
        .objective(objective)
        .limits(limits)
        .solve()?;
    // accel-energy's figure is the trolley's own (cᵀQc + 2bᵀc + e cancels for monomials)
    let named = match objective {
        Objective::AccelerationEnergy => None,
        _ => solution
            .report
            .objective
            .clone()
            .zip(solution.report.objective_value),
    };
    Ok((map.shaped(solution.coefficients, named), solution.report))
}
