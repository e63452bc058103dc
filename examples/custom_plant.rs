//! A cart carrying a damped mode `e'' + 2ζω e' + ω² e = −x0''` (a printer head, a flexible
//! arm), written by a user as a `Plant`: z = −ω² e, x0'' = z + (2ζ/ω) z' + z''/ω². Designed
//! with `LinearDesign`, validated by the simulator (docs/custom-plant.md).
use sta_core::{bases::Polynomial, CartMotion, FlatModel, LinearDesign, Mode, Move, Plant};
use sta_sim::{SimSettings, Simulator};

#[derive(Debug, Clone, Copy)]
struct DampedMode {
    omega: f64,
    zeta: f64,
}

impl Plant for DampedMode {
    fn name(&self) -> String {
        format!("damped mode ω = {:.1} rad/s, ζ = {}", self.omega, self.zeta)
    }
    fn coordinates(&self) -> usize {
        1
    }
    fn flat(&self) -> FlatModel {
        let w = self.omega;
        FlatModel {
            accel: vec![1.0, 2.0 * self.zeta / w, 1.0 / (w * w)],
            coordinates: vec![vec![-1.0 / (w * w)]],
            modes: vec![Mode::Oscillatory {
                omega: w,
                zeta: self.zeta,
            }],
            output: "z",
        }
    }
    fn acceleration(&self, q: &[f64], qd: &[f64], u: f64, qdd: &mut [f64]) {
        self.linear_acceleration(q, qd, u, qdd) // the mode is linear: its own exact model
    }
    fn linear_acceleration(&self, q: &[f64], qd: &[f64], u: f64, qdd: &mut [f64]) {
        let w = self.omega;
        qdd[0] = -u - 2.0 * self.zeta * w * qd[0] - w * w * q[0];
    }
    fn excitation_energy(&self, q: &[f64], qd: &[f64]) -> f64 {
        0.5 * qd[0] * qd[0] + 0.5 * self.omega * self.omega * q[0] * q[0]
    }
    fn excitation_range(&self) -> f64 {
        f64::INFINITY // no fictitious angle: the residual amplitude is the figure here
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let sim = Simulator::new(SimSettings::default().rtol(1e-12).atol(1e-15))?;
    // a 20 Hz mode with 2 % damping; the head moves 0.1 m in 50 ms
    let (w, mv) = (2.0 * std::f64::consts::PI * 20.0, Move::new(0.1, 0.05)?);
    let plant = DampedMode {
        omega: w,
        zeta: 0.02,
    };
    let design = |model: DampedMode| LinearDesign::new(model, mv, Polynomial::paper()).solve();
    let rows = [
        ("designed for this mode", plant),
        (
            "designed ignoring the damping",
            DampedMode { zeta: 0.0, ..plant },
        ),
        (
            "designed for ω 20 % low",
            DampedMode {
                omega: 0.8 * w,
                ..plant
            },
        ),
    ];
    println!("{}: 0.1 m in 50 ms; residual vibration (m)", plant.name());
    for (label, model) in rows {
        let motion = design(model)?;
        assert!((motion.cart(mv.tf()).position - mv.d()).abs() < 1e-12);
        let out = sim.simulate(&motion, &plant)?; // the free vibration's amplitude:
        let left = (2.0 * out.excitation_energy).sqrt() / w;
        println!("  {label:<32} {left:>12.3e}");
        assert!(label != rows[0].0 || left < 1e-9 * mv.d(), "{left} m left");
    }
    Ok(())
}
