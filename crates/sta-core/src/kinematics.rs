//! The cart's motion and the plant's coordinates as linear maps of the coefficients
//! (`docs/theory.md` (T2.1)–(T2.3), (T4.4), (T7.4)–(T7.5)).
//!
//! With `y = Σ c_k φ_k(τ)` (α for the single pendulum, z for a chain) and the plant's flat form
//! `x0'' = Σ_j a_j y^(j)`, every cart quantity at a given τ is a row vector `r` with
//! quantity = r·c: position, velocity, acceleration and jerk (T7.4, integrated from rest), and
//! so is every coordinate `q_i = Σ_j c_ij y^(j)` (T7.5). These rows are what conditions,
//! objectives and limits are built from, since they keep every problem linear in `c`.

use crate::ansatz::{with_buffer, Ansatz};
use crate::movement::Move;
use crate::plant::Plant;

/// A cart quantity, in SI units.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CartQuantity {
    /// Position x0, m.
    Position,
    /// Velocity x0', m/s.
    Velocity,
    /// Acceleration x0'', m/s².
    Acceleration,
    /// Jerk x0''', m/s³.
    Jerk,
}

/// The design model's flat form and the duration, which turn `y` into the cart motion.
#[derive(Debug, Clone, PartialEq)]
pub struct Kinematics {
    /// `a_j` of `x0'' = Σ_j a_j y^(j)` (T7.4), SI.
    pub accel: Vec<f64>,
    /// `c_ij` of `q_i = Σ_j c_ij y^(j)` (T7.5).
    pub coordinates: Vec<Vec<f64>>,
    /// Duration, s.
    pub tf: f64,
}

impl Kinematics {
    /// The kinematics of `mv` designed on `plant`.
    pub fn new(plant: &(impl Plant + ?Sized), mv: &Move) -> Self {
        let flat = plant.flat();
        Self {
            accel: flat.accel,
            coordinates: flat.coordinates,
            tf: mv.tf(),
        }
    }

    /// `a_0 tf²`, the factor between `∫₀¹ (1 − τ) y dτ` and the cart's displacement (T2.6),
    /// (T7.6); `σ ω² tf²` for the single pendulum.
    pub fn stiffness(&self) -> f64 {
        self.accel[0] * self.tf * self.tf
    }

    /// `b_j = a_j tf^(2−j)`: the flat operator in τ, `tf² x0'' = Σ_j b_j d^j y/dτ^j`.
    pub fn tau_operator(&self) -> Vec<f64> {
        self.accel
            .iter()
            .enumerate()
            .map(|(j, &a)| a * self.tf.powi(2 - j as i32))
            .collect()
    }

    /// Writes the row `r` with `quantity(τ) = r·c` into `out` (length `ansatz.len()`).
    pub fn row(&self, ansatz: &dyn Ansatz, quantity: CartQuantity, tau: f64, out: &mut [f64]) {
        let n = ansatz.len();
        let tf = self.tf;
        out[..n].iter_mut().for_each(|v| *v = 0.0);
        with_buffer(n, |buf| match quantity {
            CartQuantity::Acceleration | CartQuantity::Jerk => {
                let shift = usize::from(quantity == CartQuantity::Jerk);
                for (j, &a) in self.accel.iter().enumerate() {
                    if a == 0.0 {
                        continue;
                    }
                    ansatz.basis(tau, j + shift, buf);
                    let f = a / tf.powi((j + shift) as i32);
                    for k in 0..n {
                        out[k] += f * buf[k];
                    }
                }
            }
            CartQuantity::Velocity | CartQuantity::Position => with_buffer(n, |b0| {
                // the a_0 term needs the antiderivatives; a_j, j ≥ 1, integrate to boundary
                // terms of lower derivatives
                let pos = quantity == CartQuantity::Position;
                with_buffer(n, |second| {
                    ansatz.antiderivatives(tau, buf, second);
                    let (src, f): (&[f64], f64) = if pos {
                        (second, self.accel[0] * tf * tf)
                    } else {
                        (buf, self.accel[0] * tf)
                    };
                    for k in 0..n {
                        out[k] += f * src[k];
                    }
                    if pos && self.accel.len() > 1 && self.accel[1] != 0.0 {
                        // ∫₀^τ (τ − s) y' ds = ∫₀^τ y ds − τ y(0)
                        ansatz.basis(0.0, 0, b0);
                        for k in 0..n {
                            out[k] += self.accel[1] * tf * (buf[k] - tau * b0[k]);
                        }
                    }
                });
                let first_j = if pos { 2 } else { 1 };
                for (j, &a) in self.accel.iter().enumerate().skip(first_j) {
                    if a == 0.0 {
                        continue;
                    }
                    let lower = j - first_j;
                    let f = a / tf.powi(lower as i32);
                    ansatz.basis(tau, lower, buf);
                    ansatz.basis(0.0, lower, b0);
                    for k in 0..n {
                        out[k] += f * (buf[k] - b0[k]);
                    }
                    if pos {
                        ansatz.basis(0.0, lower + 1, b0);
                        for k in 0..n {
                            out[k] -= f * tau * b0[k];
                        }
                    }
                }
            }),
        });
    }

    /// Writes the row `r` with `d^order q_i/dt^order (τ) = r·c` (T7.5) into `out`: the angle of
    /// link `i` (rad) and its rates.
    pub fn coordinate_row(
        &self,
        ansatz: &dyn Ansatz,
        i: usize,
        order: usize,
        tau: f64,
        out: &mut [f64],
    ) {
        let n = ansatz.len();
        out[..n].iter_mut().for_each(|v| *v = 0.0);
        with_buffer(n, |buf| {
            for (j, &c) in self.coordinates[i].iter().enumerate() {
                if c == 0.0 {
                    continue;
                }
                ansatz.basis(tau, j + order, buf);
                let f = c / self.tf.powi((j + order) as i32);
                for k in 0..n {
                    out[k] += f * buf[k];
                }
            }
        });
    }

    /// `quantity(τ)` for coefficients `c`.
    pub fn eval(&self, ansatz: &dyn Ansatz, c: &[f64], quantity: CartQuantity, tau: f64) -> f64 {
        with_buffer(ansatz.len(), |row| {
            self.row(ansatz, quantity, tau, row);
            row.iter().zip(c).map(|(a, b)| a * b).sum()
        })
    }

    /// `d^order q_i/dt^order (τ)` for coefficients `c`.
    pub fn eval_coordinate(
        &self,
        ansatz: &dyn Ansatz,
        c: &[f64],
        i: usize,
        order: usize,
        tau: f64,
    ) -> f64 {
        with_buffer(ansatz.len(), |row| {
            self.coordinate_row(ansatz, i, order, tau, row);
            row.iter().zip(c).map(|(a, b)| a * b).sum()
        })
    }
}
