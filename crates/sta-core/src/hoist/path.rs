//! The hoisting crane's load path in any ansatz (`docs/theory.md` §11.1, (T11.21)–(T11.23)):
//! `x_L = d·a1(τ) + y(τ)`, `y = Σ c_k φ_k(τ)` in the ansatz's basis, with the ten rest conditions
//! (T11.5) on x_L met by `d·a1` and asked of y as homogeneous ones,
//! `y^(k)(0) = y^(k)(1) = 0`, k = 0..4 (T11.21), through the generic builder.
//!
//! The trolley `x0 = x_L + m x_L''`, `m = l/(g − l'')` (T11.4), is affine in c with
//! coefficients that vary in time through l: `x0^(q) = x0_a1^(q) + r_q(τ)·c` with
//! `r_q·c = y^(q) + Σ_i C(q,i) m^(i) y^(2+q−i)` (T11.22), sampled on the nodes the objectives'
//! quadrature uses; the least acceleration energy is then `cᵀQc + 2bᵀc + e` (T11.23), whose
//! linear term carries `d·a1`'s trolley. The design is the builder's minimiser of it.

use std::sync::Arc;

use super::{jet_mul, jet_recip, HoistError, HoistMove, Jet};
use crate::ansatz::{with_buffer, Ansatz};
use crate::builder::{LinearSystem, Reduction};
use crate::condition::Condition;
use crate::design::same_point_condition;
use crate::kinematics::CartQuantity;
use crate::motion::CartMotion;
use crate::objective::{quadratic_of, Quadratic};

/// The ansatz's part `y = Σ c_k φ_k(τ)` of a load path (T11.21), m.
#[derive(Clone)]
pub(crate) struct PathShape {
    pub(crate) ansatz: Arc<dyn Ansatz>,
    pub(crate) coefficients: Vec<f64>,
    /// The acceleration energy reached, `∫ x0''² dt` (m²/s³), and d·a1's own.
    pub(crate) energy: (f64, f64),
    /// The objective that chose the coefficients and its value (m²/s³ for `accel-energy`,
    /// m/s² for `peak-accel`).
    pub(crate) objective: Option<(String, f64)>,
}

impl std::fmt::Debug for PathShape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PathShape")
            .field("ansatz", &self.ansatz.name())
            .field("coefficients", &self.coefficients)
            .field("energy", &self.energy)
            .field("objective", &self.objective)
            .finish()
    }
}

/// Binomial coefficients C(q, i), q ≤ 3.
const BINOMIAL: [[f64; 4]; 4] = [
    [1.0, 0.0, 0.0, 0.0],
    [1.0, 1.0, 0.0, 0.0],
    [1.0, 2.0, 1.0, 0.0],
    [1.0, 3.0, 3.0, 1.0],
];

impl HoistMove {
    /// The load path `d·a1 + y` with y in `ansatz` chosen by least acceleration energy of the
    /// trolley (T11.21)–(T11.23); `self` is the move's `d·a1` design. An ansatz that leaves no
    /// freedom after (T11.21) gives y = 0, the load path `d·a1` itself.
    pub fn shaped(mut self, ansatz: Arc<dyn Ansatz>) -> Result<Self, HoistError> {
        self.shape = None;
        let (system, red) = self.path_conditions(&*ansatz)?;
        let energy = self.path_energy(&*ansatz);
        let c = if red.free() > 0 {
            red.conditioned_for(&energy.q)?
                .minimise_affine(&energy.q, Some(&energy.b))?
        } else {
            red.particular.clone()
        };
        red.check_dropped(&system, &c)?;
        if c.iter().any(|v| !v.is_finite()) {
            return Err(crate::CoreError::Numerical(
                "the load path's coefficients are not finite".into(),
            )
            .into());
        }
        Ok(self.with_path(ansatz, c.iter().copied().collect(), None))
    }

    /// The ten homogeneous rest conditions (T11.21) on y in `ansatz`, with the ansatz's own
    /// (poly:N's higher end derivatives, (T4.9)), assembled and reduced by the generic builder:
    /// every admissible y is `c_p + N z` of the reduction.
    pub fn path_conditions(
        &self,
        ansatz: &dyn Ansatz,
    ) -> Result<(LinearSystem, Reduction), HoistError> {
        let mut conditions = Condition::vanishing_at_ends_of("y", 0..5);
        for c in ansatz.extra_conditions() {
            // poly:11 pins y''' and y'''' at the ends again: a repeat is no other condition
            if !conditions.iter().any(|e| same_point_condition(e, &c)) {
                conditions.push(c);
            }
        }
        let system = LinearSystem::assemble(ansatz, &conditions);
        let red = system.reduce()?;
        Ok((system, red))
    }

    /// The load path `d·a1 + y`, y = Σ c_k φ_k in `ansatz` (coefficients in m), on the rope of
    /// `self` (whose own shape, if any, is replaced); `objective` names the objective that
    /// chose c and its value (default: the acceleration energy reached, `accel-energy`). The
    /// coefficients are taken as given: they should meet [`Self::path_conditions`].
    pub fn with_path(
        mut self,
        ansatz: Arc<dyn Ansatz>,
        coefficients: Vec<f64>,
        objective: Option<(String, f64)>,
    ) -> Self {
        self.shape = None;
        let tf = self.mv.tf();
        let energy_of =
            |m: &Self| quadratic_of(&*ansatz, tf, |_, _| {}, |tau| m.acceleration(tau * tf)).e;
        let base = energy_of(&self);
        let mut shaped = Self {
            shape: Some(Arc::new(PathShape {
                ansatz: ansatz.clone(),
                coefficients,
                energy: (0.0, base),
                objective: None,
            })),
            ..self
        };
        // the energy reached, from the trolley itself on the objective's nodes: cᵀQc + 2bᵀc + e
        // cancels to the size of |c|², which a monomial basis makes large
        let reached = energy_of(&shaped);
        if let Some(s) = shaped.shape.as_mut().and_then(Arc::get_mut) {
            s.energy.0 = reached;
            s.objective = Some(objective.unwrap_or_else(|| ("accel-energy".into(), reached)));
        }
        shaped
    }

    /// The trolley's acceleration energy as a quadratic in y's coefficients in `ansatz`
    /// (T11.23): `∫₀^tf x0''² dt = cᵀQc + 2bᵀc + e` (m²/s³), beside the trolley of `self`, the
    /// `d·a1` design.
    pub fn path_energy(&self, ansatz: &dyn Ansatz) -> Quadratic {
        let tf = self.mv.tf();
        quadratic_of(
            ansatz,
            tf,
            |tau, row| self.trolley_row(ansatz, CartQuantity::Acceleration, tau, row),
            |tau| self.acceleration(tau * tf),
        )
    }

    /// The row `r` with `quantity(τ) = x0_a1(τ) + r·c` of the trolley in the coefficients of y
    /// (T11.22), SI units.
    pub fn trolley_row(
        &self,
        ansatz: &dyn Ansatz,
        quantity: CartQuantity,
        tau: f64,
        out: &mut [f64],
    ) {
        let q = match quantity {
            CartQuantity::Position => 0,
            CartQuantity::Velocity => 1,
            CartQuantity::Acceleration => 2,
            CartQuantity::Jerk => 3,
        };
        let n = ansatz.len();
        let tf = self.mv.tf();
        let m = self.lever(tau * tf);
        out[..n].iter_mut().for_each(|v| *v = 0.0);
        with_buffer(n, |buf| {
            // y^(q) itself, then C(q,i) m^(i) y^(2+q−i)
            let mut add = |order: usize, f: f64| {
                if f == 0.0 {
                    return;
                }
                ansatz.basis(tau, order, buf);
                let f = f / tf.powi(order as i32);
                for (o, b) in out.iter_mut().zip(buf.iter()) {
                    *o += f * b;
                }
            };
            add(q, 1.0);
            for i in 0..=q {
                add(2 + q - i, BINOMIAL[q][i] * m[i]);
            }
        });
    }

    /// The row `r` with `θ(τ) = θ_a1(τ) + r·c` of the designed angle on the linear model in the
    /// coefficients of y, `θ = −x_L''/(g − l'')` (T11.3), rad per m.
    pub fn angle_row(&self, ansatz: &dyn Ansatz, tau: f64, out: &mut [f64]) {
        let n = ansatz.len();
        let tf = self.mv.tf();
        let mut l = [0.0; 3];
        self.rope.derivatives(tau * tf, &mut l);
        ansatz.basis(tau, 2, &mut out[..n]);
        let f = -1.0 / (tf * tf * (self.g - l[2]));
        out[..n].iter_mut().for_each(|v| *v *= f);
    }

    /// The jet of `m = l/(g − l'')` at t (m/s^k): the lever of (T11.4).
    fn lever(&self, t: f64) -> Jet {
        let mut l = [0.0; 6];
        self.rope.derivatives(t, &mut l);
        let w = jet_recip([self.g - l[2], -l[3], -l[4], -l[5]]);
        jet_mul([l[0], l[1], l[2], l[3]], w)
    }

    /// The ansatz's part of the load path, when it has one: `y`'s ansatz and coefficients (m).
    pub fn shape(&self) -> Option<(&Arc<dyn Ansatz>, &[f64])> {
        self.shape
            .as_ref()
            .map(|s| (&s.ansatz, s.coefficients.as_slice()))
    }

    /// The trolley's acceleration energy `∫₀^tf x0''² dt` (m²/s³) reached by a shaped load
    /// path, and that of `d·a1` on the same rope, by the objective's quadrature.
    pub fn acceleration_energy(&self) -> Option<(f64, f64)> {
        self.shape.as_ref().map(|s| s.energy)
    }

    /// The objective that chose a shaped load path's coefficients and its value
    /// (`accel-energy` in m²/s³, `peak-accel` in m/s²).
    pub fn path_objective(&self) -> Option<(&str, f64)> {
        self.shape
            .as_ref()
            .and_then(|s| s.objective.as_ref())
            .map(|(n, v)| (n.as_str(), *v))
    }

    /// Adds y's `out[k] = y^(k)(t)` (m/s^k) to the load path's derivatives.
    pub(super) fn add_shape(&self, tau: f64, out: &mut [f64]) {
        let Some(s) = &self.shape else { return };
        let tf = self.mv.tf();
        let mut scale = 1.0;
        for (k, o) in out.iter_mut().enumerate() {
            *o += s.ansatz.eval(&s.coefficients, tau, k) * scale;
            scale /= tf;
        }
    }
}
