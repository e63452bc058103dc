//! Segment trajectories and their sensitivities (`docs/theory.md` (T8.3)).
//!
//! On segment `j` the state starts at the unknown `s_j` and ends at `F_j(s_j, c)`. Newton's
//! method needs `A_j = ∂F_j/∂s_j` and `B_j = ∂F_j/∂c` (only the segment's four spline
//! coefficients act on it), which obey the variational equations
//!
//! ```text
//! Φ' = A(x, u) Φ,            Φ(t_j) = I
//! Ψ' = A(x, u) Ψ + b(x, u) φ(τ)ᵀ,   Ψ(t_j) = 0
//! ```
//!
//! integrated alongside the state by the same DOP853 (`A = ∂f/∂x`, `b = ∂f/∂u`,
//! `φ = (H00, H10, H01, H11)`): `A_j = Φ(t_{j+1})`, `B_j = Ψ(t_{j+1})`. The residuals are
//! integrated on their own at the tight tolerance; the sensitivities only steer Newton's method
//! and are integrated at a looser one.

// Index loops over banded and block structure read as the formulas they implement.
#![allow(clippy::needless_range_loop)]

use std::cell::RefCell;

use super::dynamics::Dynamics;
use super::integrate::{dop853, Record, Stop, Tolerance};
use super::segments::{hermite, Grid};

/// Integrates the segments of one grid for one system.
pub(crate) struct Shooter<'a> {
    pub dynamics: &'a dyn Dynamics,
    pub grid: &'a Grid,
    /// Tolerance of the residual (state-only) integrations.
    pub tight: Tolerance,
    /// Tolerance of the sensitivity integrations.
    pub loose: Tolerance,
}

impl Shooter<'_> {
    /// The end state of segment `j` from `start` under `(lambda, c)` into `end`.
    pub fn end(
        &self,
        lambda: f64,
        c: &[f64],
        j: usize,
        start: &[f64],
        end: &mut [f64],
        record: Option<&mut Record>,
    ) -> Result<usize, Stop> {
        let (g, dynamics) = (self.grid, self.dynamics);
        let f = |t: f64, x: &[f64], dx: &mut [f64]| {
            dynamics.rhs(x, g.input(lambda, c, j, t), dx);
        };
        let stop = |x: &[f64]| dynamics.fallen(x);
        dop853(
            &f,
            g.knot(j),
            g.knot(j + 1),
            start,
            self.tight,
            &stop,
            end,
            record,
        )
    }

    #[allow(clippy::too_many_arguments)]
    /// The end state of segment `j` with `A_j` (row-major `m×m`) and `B_j` (row-major `m×4`).
    pub fn sensitivities(
        &self,
        lambda: f64,
        c: &[f64],
        j: usize,
        start: &[f64],
        end: &mut [f64],
        a_out: &mut [f64],
        b_out: &mut [f64],
    ) -> Result<usize, Stop> {
        let (g, dynamics) = (self.grid, self.dynamics);
        let m = dynamics.dim();
        let cols = m + 4;
        let size = m * (1 + cols);
        let t0 = g.knot(j);
        // the Jacobian's scratch, sized to the system once per segment (zeroing the largest
        // size at every evaluation cost as much as the model itself)
        let scratch = RefCell::new((vec![0.0; m * m], vec![0.0; m]));
        let f = |t: f64, y: &[f64], dy: &mut [f64]| {
            let u = g.input(lambda, c, j, t);
            let (x, rest) = y.split_at(m);
            let (dx, drest) = dy.split_at_mut(m);
            dynamics.rhs(x, u, dx);
            let mut guard = scratch.borrow_mut();
            let (a, b) = &mut *guard;
            dynamics.jacobian(x, u, a, b);
            let phi = hermite((t - t0) / g.h);
            for col in 0..cols {
                let v = &rest[col * m..(col + 1) * m];
                let dv = &mut drest[col * m..(col + 1) * m];
                let forcing = if col >= m { phi[col - m] } else { 0.0 };
                for i in 0..m {
                    let row = &a[i * m..(i + 1) * m];
                    let mut s = forcing * b[i];
                    for (aik, vk) in row.iter().zip(v) {
                        s += aik * vk;
                    }
                    dv[i] = s;
                }
            }
        };
        let mut y0 = vec![0.0; size];
        y0[..m].copy_from_slice(start);
        for k in 0..m {
            y0[m + k * m + k] = 1.0;
        }
        let mut y1 = vec![0.0; size];
        let stop = |x: &[f64]| dynamics.fallen(&x[..m]);
        let steps = dop853(&f, t0, g.knot(j + 1), &y0, self.loose, &stop, &mut y1, None)?;
        end.copy_from_slice(&y1[..m]);
        for col in 0..cols {
            for i in 0..m {
                let v = y1[m + col * m + i];
                if col < m {
                    a_out[i * m + col] = v;
                } else {
                    b_out[i * 4 + col - m] = v;
                }
            }
        }
        Ok(steps)
    }
}
