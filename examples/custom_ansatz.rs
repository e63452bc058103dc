//! A new basis outside the framework crates: Chebyshev polynomials `T_k(2τ − 1)`, designed
//! with least acceleration energy and validated by the exact simulator.
//!
//! `cargo run --release --example custom_ansatz`

use sta_core::{Ansatz, CartMotion, LinearDesign, Move, Pendulum};
use sta_sim::{SimSettings, Simulator};

/// α = Σ_{k<n} c_k T_k(2τ − 1).
struct Chebyshev(usize);

impl Ansatz for Chebyshev {
    fn name(&self) -> String {
        format!("chebyshev:{}", self.0)
    }
    fn len(&self) -> usize {
        self.0
    }
    fn basis(&self, tau: f64, order: usize, out: &mut [f64]) {
        // T_{k+1} = 2x T_k − T_{k−1}, differentiated `order` times (d/dτ = 2 d/dx)
        let x = 2.0 * tau - 1.0;
        let mut t = vec![vec![0.0; self.0]; order + 1];
        for j in 0..=order {
            for k in 0..self.0 {
                t[j][k] = match k {
                    0 => (j == 0) as u8 as f64,
                    1 => [x, 2.0, 0.0][j.min(2)],
                    _ => {
                        2.0 * x * t[j][k - 1] - t[j][k - 2]
                            + if j > 0 {
                                4.0 * j as f64 * t[j - 1][k - 1]
                            } else {
                                0.0
                            }
                    }
                };
            }
        }
        out[..self.0].copy_from_slice(&t[order]);
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (pendulum, mv) = (Pendulum::new(10.0)?, Move::new(2.0, 6.0)?);
    let protocol = LinearDesign::new(pendulum, mv, Chebyshev(14)).solve()?;
    let r = protocol.report();
    println!(
        "{}: rank {}, condition number {:.1}, {:?}",
        protocol.label(),
        r.rank,
        r.condition_number,
        r.objective
    );
    assert!((protocol.cart(mv.tf()).position - mv.d()).abs() < 1e-9);
    let out = Simulator::new(SimSettings::default().rtol(1e-12))?.simulate(&protocol, &pendulum)?;
    println!(
        "exact model: Θ = {:.4}°, max |θ| = {:.3}°",
        out.fictitious_angle_deg().unwrap_or(f64::INFINITY),
        out.max_abs_theta.to_degrees()
    );
    Ok(())
}
