//! The cart's motion as linear maps of the coefficients (`docs/theory.md` (T2.1)–(T2.3), (T4.4)).
//!
//! With α = Σ c_k φ_k(τ), every cart quantity at a given τ is a row vector `r` with
//! quantity = r·c: position (T2.3), velocity (T2.2), acceleration (T2.1) and jerk. These rows
//! are what objectives and limits are built from, since they keep every problem linear in `c`.

use crate::ansatz::{with_buffer, Ansatz};
use crate::movement::Move;
use crate::pendulum::Pendulum;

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

/// The design model and duration that turn α into the cart motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematics {
    /// σ of (T1.1).
    pub sigma: f64,
    /// ω² = g/l of the design model, 1/s².
    pub omega2: f64,
    /// Duration, s.
    pub tf: f64,
}

impl Kinematics {
    /// The kinematics of `mv` designed on `pendulum`.
    pub fn new(pendulum: &Pendulum, mv: &Move) -> Self {
        Self {
            sigma: pendulum.sigma(),
            omega2: pendulum.omega2(),
            tf: mv.tf(),
        }
    }

    /// `σ ω² tf²`, the dimensionless stiffness of the design in τ.
    pub fn stiffness(&self) -> f64 {
        self.sigma * self.omega2 * self.tf * self.tf
    }

    /// Writes the row `r` with `quantity(τ) = r·c` into `out` (length `ansatz.len()`).
    pub fn row(&self, ansatz: &dyn Ansatz, quantity: CartQuantity, tau: f64, out: &mut [f64]) {
        let n = ansatz.len();
        let (tf, s) = (self.tf, self.sigma * self.omega2);
        match quantity {
            CartQuantity::Acceleration => with_buffer(n, |p2| {
                ansatz.basis(tau, 0, out);
                ansatz.basis(tau, 2, p2);
                for k in 0..n {
                    out[k] = s * out[k] - p2[k] / (tf * tf);
                }
            }),
            CartQuantity::Jerk => with_buffer(n, |p3| {
                ansatz.basis(tau, 1, out);
                ansatz.basis(tau, 3, p3);
                for k in 0..n {
                    out[k] = (s * out[k] - p3[k] / (tf * tf)) / tf;
                }
            }),
            CartQuantity::Velocity => with_buffer(n, |first| {
                with_buffer(n, |second| {
                    with_buffer(n, |d0| {
                        ansatz.antiderivatives(tau, first, second);
                        ansatz.basis(tau, 1, out);
                        ansatz.basis(0.0, 1, d0);
                        for k in 0..n {
                            out[k] = (s * tf * tf * first[k] - out[k] + d0[k]) / tf;
                        }
                    })
                })
            }),
            CartQuantity::Position => with_buffer(n, |first| {
                with_buffer(n, |second| {
                    with_buffer(n, |v0| {
                        with_buffer(n, |d0| {
                            ansatz.antiderivatives(tau, first, second);
                            ansatz.basis(tau, 0, out);
                            ansatz.basis(0.0, 0, v0);
                            ansatz.basis(0.0, 1, d0);
                            for k in 0..n {
                                out[k] = s * tf * tf * second[k] - out[k] + v0[k] + d0[k] * tau;
                            }
                        })
                    })
                })
            }),
        }
    }

    /// `quantity(τ)` for coefficients `c`.
    pub fn eval(&self, ansatz: &dyn Ansatz, c: &[f64], quantity: CartQuantity, tau: f64) -> f64 {
        with_buffer(ansatz.len(), |row| {
            self.row(ansatz, quantity, tau, row);
            row.iter().zip(c).map(|(a, b)| a * b).sum()
        })
    }
}
