//! The cart driven by a force (`docs/theory.md` §10.3, (T10.22)): the cart free, its state
//! `(x0, x0')` joins the plant's, and a force law F(t) ([`ForceLaw`]) drives the coupled
//! cart-and-chain model. The cart's acceleration `u` is solved from the coupling at each
//! evaluation: the plant's `q''` is affine in `u`, so the exact inverse dynamics (T10.20) is
//! too, and two evaluations of it (at `u = 0` and `u = 1`) give `u` exactly. Integrated with the
//! crate's DOP853 ([`dop853`](crate::dop853)).

// index loops over the coordinates, as in the equations (several arrays per index)
#![allow(clippy::needless_range_loop)]

use serde::Serialize;
use sta_core::{Plant, MAX_COORDINATES};

use crate::dop853;
use crate::error::SimError;
use crate::fictitious::FictitiousAngle;
use crate::force_law::ForceLaw;
use crate::outcome::{LinkOutcome, Stats};
use crate::simulator::Simulator;

/// The figures of a force-driven run: the cart's final state and the plant's.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ForceDrivenOutcome {
    /// x0 at the end (at the duration, or at the fall), m.
    pub cart_position_final_m: f64,
    /// x0' at the end, m/s.
    pub cart_velocity_final_m_s: f64,
    /// Θ (T3.2) / (T7.8) from the final state; `None` when the plant fell or has no fictitious
    /// angle.
    pub fictitious: Option<FictitiousAngle>,
    /// max |q_i| over the run and every coordinate (rad), between steps included.
    pub max_abs_theta: f64,
    /// When the plant fell ([`Plant::fallen`], located on the step's interpolant), if it did.
    pub fell_at: Option<f64>,
    /// Every coordinate, cart outward.
    pub links: Vec<LinkOutcome>,
    /// The energy above the rest state at the end per unit of total mass, J/kg.
    pub excitation_energy: f64,
    /// Integrator statistics.
    pub stats: Stats,
}

impl ForceDrivenOutcome {
    /// Θ in degrees, when defined and in range.
    pub fn fictitious_angle_deg(&self) -> Option<f64> {
        self.fictitious.and_then(|f| f.degrees())
    }
}

impl Simulator {
    /// Integrates `plant` on its free cart from rest at `x0 = 0` under the force `force` for
    /// `duration` s (T10.22): the open-loop check that a designed force
    /// ([`Simulator::designed_force`]) brings the cart to `d` at rest with the plant balanced.
    /// [`SimError::NoCartMass`] when the plant's cart has no mass.
    ///
    /// ```
    /// use sta_core::{bases::Polynomial, Chain, LinearDesign, Move};
    /// use sta_sim::{SimSettings, Simulator};
    /// // a hanging crane load on a 2 kg trolley
    /// let plant = Chain::new(vec![2.0], vec![1.0])?
    ///     .with_orientation(sta_core::Orientation::Hanging)
    ///     .with_cart(2.0, 0.0)?;
    /// let design = LinearDesign::new(plant.clone(), Move::new(1.0, 4.0)?, Polynomial::paper()).solve()?;
    /// let sim = Simulator::new(SimSettings::default().rtol(1e-12))?;
    /// let force = sim.designed_force(&design, &plant)?;
    /// let run = sim.simulate_force_driven(&plant, &force, 4.0)?;
    /// // the force realises the cart's motion exactly: the cart ends at d at rest
    /// assert!((run.cart_position_final_m - 1.0).abs() < 1e-8);
    /// assert!(run.cart_velocity_final_m_s.abs() < 1e-8);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn simulate_force_driven<P, L>(
        &self,
        plant: &P,
        force: &L,
        duration: f64,
    ) -> Result<ForceDrivenOutcome, SimError>
    where
        P: Plant + ?Sized,
        L: ForceLaw,
    {
        self.force_driven_dyn(plant.as_plant(), force, duration)
    }

    /// [`simulate_force_driven`](Simulator::simulate_force_driven) on trait objects: the one
    /// compiled body.
    fn force_driven_dyn(
        &self,
        plant: &dyn Plant,
        force: &dyn ForceLaw,
        duration: f64,
    ) -> Result<ForceDrivenOutcome, SimError> {
        if plant.cart_force_model().is_none() {
            return Err(SimError::NoCartMass);
        }
        if !(duration.is_finite() && duration > 0.0) {
            return Err(SimError::InvalidInput {
                name: "duration",
                value: duration,
                reason: "must be positive and finite",
            });
        }
        let n = plant.coordinates();
        if n == 0 || n > MAX_COORDINATES {
            return Err(SimError::InvalidInput {
                name: "coordinates",
                value: n as f64,
                reason: "a plant needs 1 to 8 coordinates",
            });
        }
        // state [x0, q_1..q_n, x0', q_1'..q_n']
        let m = n + 1;
        let rhs = |t: f64, y: &Vec<f64>, dy: &mut Vec<f64>| {
            let (q, qd, v) = (&y[1..m], &y[m + 1..2 * m], y[m]);
            let (mut a0, mut a1) = ([0.0; MAX_COORDINATES], [0.0; MAX_COORDINATES]);
            plant.acceleration(q, qd, 0.0, &mut a0[..n]);
            plant.acceleration(q, qd, 1.0, &mut a1[..n]);
            let f0 = plant
                .cart_force(q, qd, &a0[..n], v, 0.0)
                .unwrap_or(f64::NAN);
            let f1 = plant
                .cart_force(q, qd, &a1[..n], v, 1.0)
                .unwrap_or(f64::NAN);
            // F is affine in u: F(u) = f0 + (f1 − f0) u, and f1 − f0 is the effective mass (> 0)
            let u = (force.force(t) - f0) / (f1 - f0);
            dy[..m].copy_from_slice(&y[m..]);
            dy[m] = u;
            for i in 0..n {
                dy[m + 1 + i] = a0[i] + u * (a1[i] - a0[i]);
            }
        };
        let s = self.settings();
        let settings = dop853::Settings {
            rtol: s.rtol,
            atol: s.atol,
            h_max: duration,
            max_steps: s.max_steps,
            growth: 0.0,
        };
        let mut end = vec![0.0; 2 * m];
        let mut max_abs = [0.0_f64; MAX_COORDINATES];
        let (mut fell_at, mut non_finite, mut last_t) = (None, false, 0.0);
        let counts =
            dop853::integrate_steps(rhs, 0.0, duration, vec![0.0; 2 * m], &settings, |step| {
                last_t = step.t;
                if !step.y.iter().chain(step.f.iter()).all(|v| v.is_finite()) {
                    non_finite = true;
                    return true;
                }
                let mut hit: Option<f64> = None;
                for i in 0..n {
                    let p = step.second_order(1 + i);
                    max_abs[i] = max_abs[i].max(p.max_abs().1);
                    if let Some(tc) = p.first_crossing(crate::models::FALL_ANGLE) {
                        hit = Some(hit.map_or(tc, |h: f64| h.min(tc)));
                    }
                }
                match hit {
                    Some(tc) => {
                        for i in 0..2 * m {
                            // the state at the fall, on the step's interpolants
                            end[i] = if i < m {
                                step.second_order(i).value(tc)
                            } else {
                                step.second_order(i - m).rate(tc)
                            };
                        }
                        fell_at = Some(tc);
                        true
                    }
                    None => {
                        end.copy_from_slice(step.y);
                        false
                    }
                }
            });
        if non_finite {
            return Err(SimError::NonFinite { t: last_t });
        }
        let counts = counts.map_err(|e| SimError::Integration {
            t: last_t,
            reason: e.to_string(),
        })?;
        let (q, qd) = (&end[1..m], &end[m + 1..]);
        let energy = plant.excitation_energy(q, qd);
        if !energy.is_finite() {
            return Err(SimError::NonFinite { t: last_t });
        }
        let links: Vec<LinkOutcome> = (0..n)
            .map(|i| LinkOutcome {
                theta_final: q[i],
                theta_dot_final: qd[i],
                max_abs_theta: max_abs[i],
            })
            .collect();
        Ok(ForceDrivenOutcome {
            cart_position_final_m: end[0],
            cart_velocity_final_m_s: end[m],
            fictitious: if fell_at.is_some() {
                None
            } else {
                FictitiousAngle::of_plant(plant, q, qd)
            },
            max_abs_theta: max_abs.iter().copied().fold(0.0, f64::max),
            fell_at,
            links,
            excitation_energy: energy,
            stats: Stats {
                evaluations: counts.evaluations,
                accepted_steps: counts.accepted,
                rejected_steps: counts.rejected,
            },
        })
    }
}
