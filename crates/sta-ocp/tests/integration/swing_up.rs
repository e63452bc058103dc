//! The force-energy objective, the force limit and the swing-up (`docs/theory.md` §12.4),
//! each answer re-simulated by a fixed-step RK4 of the exact model written here, which knows
//! nothing of the solver, with the force read off the same integration by (T10.20).

use std::f64::consts::PI;
use std::sync::Arc;

use sta_core::{Boundary, CartMotion, Chain, EndState, Move, Orientation, Plant};
use sta_ocp::{
    EndAcceleration, OcpError, OcpObjective, OptimalControl, OptimalMotion, SwingUpStart,
};
use sta_optim::Limits;

/// What an RK4 of the exact model under the designed cart acceleration gives: the end state's
/// largest |θ_i − θ_target|, |θ_i'|, and `(∫F² dt, max |F|)` by the trapezoidal rule on its
/// steps.
pub(crate) struct Rerun {
    pub(crate) end_error: f64,
    pub(crate) force_energy: f64,
    pub(crate) peak_force: f64,
}

pub(crate) fn rerun(
    motion: &dyn CartMotion,
    plant: &dyn Plant,
    start: &[f64],
    steps: usize,
) -> Rerun {
    let n = plant.coordinates();
    let tf = motion.duration();
    let h = tf / steps as f64;
    let mut x = start.to_vec();
    let rhs = |t: f64, x: &[f64]| {
        // just inside [0, tf]: a free end's acceleration steps to zero outside
        let u = motion.cart(t.clamp(1e-12, tf - 1e-12)).acceleration;
        let mut d = x[n..].to_vec();
        let mut qdd = vec![0.0; n];
        plant.acceleration(&x[..n], &x[n..], u, &mut qdd);
        d.extend(qdd);
        d
    };
    let force = |t: f64, x: &[f64]| {
        let c = motion.cart(t.clamp(1e-12, tf - 1e-12));
        let mut qdd = vec![0.0; n];
        plant.acceleration(&x[..n], &x[n..], c.acceleration, &mut qdd);
        plant
            .cart_force(&x[..n], &x[n..], &qdd, c.velocity, c.acceleration)
            .unwrap_or(0.0)
    };
    let (mut energy, mut peak) = (0.0, 0.0_f64);
    let mut f_prev = force(0.0, &x);
    peak = peak.max(f_prev.abs());
    for k in 0..steps {
        let t = k as f64 * h;
        let add = |a: &[f64], b: &[f64], s: f64| -> Vec<f64> {
            a.iter().zip(b).map(|(p, q)| p + s * q).collect()
        };
        let k1 = rhs(t, &x);
        let k2 = rhs(t + 0.5 * h, &add(&x, &k1, 0.5 * h));
        let k3 = rhs(t + 0.5 * h, &add(&x, &k2, 0.5 * h));
        let k4 = rhs(t + h, &add(&x, &k3, h));
        for i in 0..2 * n {
            x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        let f = force(t + h, &x);
        energy += 0.5 * h * (f * f + f_prev * f_prev);
        peak = peak.max(f.abs());
        f_prev = f;
    }
    let end_error = x.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    Rerun {
        end_error,
        force_energy: energy,
        peak_force: peak,
    }
}

/// Kelly's cart-pole (SIAM Review 59(4), 2017): cart 1 kg, a point mass of 0.3 kg on 0.5 m.
pub(crate) fn kelly() -> Arc<dyn Plant> {
    Arc::new(
        Chain::new(vec![0.5], vec![0.3])
            .unwrap()
            .with_orientation(Orientation::Inverted)
            .with_cart(1.0, 0.0)
            .unwrap(),
    )
}

/// Kelly's swing-up's ends: from hanging (θ = π on the inverted plant) at rest at 0 to upright
/// at rest at 1 m.
pub(crate) fn kelly_boundary() -> Boundary {
    Boundary {
        start: EndState {
            theta: vec![PI],
            ..EndState::rest(0.0)
        },
        end: EndState::rest(1.0),
    }
}

/// Kelly's problem on `plant`: 1 m in 2 s, least ∫F² dt, |F| ≤ 20 N, free end forces, the grid
/// refined to `max_intervals`.
pub(crate) fn kelly_problem(plant: &Arc<dyn Plant>, max_intervals: usize) -> OptimalControl {
    OptimalControl::new(plant.clone(), Move::new(1.0, 2.0).unwrap())
        .boundary(kelly_boundary())
        .objective(OcpObjective::ForceEnergy)
        .end_acceleration(EndAcceleration::Free)
        .limits(Limits {
            f_max: Some(20.0),
            ..Limits::none()
        })
        .settings(sta_ocp::OcpSettings {
            max_intervals,
            ..Default::default()
        })
}

/// Kelly's swing-up (`docs/theory.md` §12.4): from hanging (θ = π on the inverted plant) to
/// upright at rest 1 m away in 2 s, least ∫F² dt with |F| ≤ 20 N and free end forces, from a
/// zero input and the angle joined linearly (the linear design means nothing this far out).
#[test]
fn kellys_swing_up_ends_upright_at_rest() {
    let plant = kelly();
    // one grid; with the constraints' curvature in the QP (T12.37) the swing of 230° converges
    // in tens of SQP iterations (the Gauss–Newton Hessian alone took ~360)
    let m = kelly_problem(&plant, 50)
        .settings(sta_ocp::OcpSettings {
            max_intervals: 50,
            max_iterations: 40,
            ..Default::default()
        })
        .solve()
        .unwrap();
    let r = m.report();
    assert!(r.max_defect < 1e-11);
    assert!(r.max_theta_deg[0] > 180.0, "it swings through: {r:?}");
    let run = rerun(&m, &*plant, &[PI, 0.0], 20_000);
    // from θ = π the pendulum ends at θ = 0: the re-run's end error is the state itself
    assert!(run.end_error < 1e-8, "{}", run.end_error);
    assert!(run.peak_force <= 20.0 * (1.0 + 1e-3));
    // Simpson's sum on 50 intervals against the re-run's fine trapezoid
    assert!((r.objective - run.force_energy).abs() < 3e-3 * run.force_energy);
    let end = m.cart(2.0);
    assert!((end.position - 1.0).abs() < 1e-9 && end.velocity.abs() < 1e-9);
}

/// A hanging pendulum of 0.3 kg on 1 m under a 1 kg cart, 0.5 m in 3 s.
fn hanging_on_a_cart() -> Arc<dyn Plant> {
    Arc::new(
        Chain::new(vec![1.0], vec![0.3])
            .unwrap()
            .with_orientation(Orientation::Hanging)
            .with_cart(1.0, 0.0)
            .unwrap(),
    )
}

#[test]
fn the_least_force_energy_is_below_the_least_acceleration_energys_force() {
    let plant = hanging_on_a_cart();
    let mv = Move::new(0.5, 3.0).unwrap();
    let free = |o: OptimalControl| o.end_acceleration(EndAcceleration::Free);
    let f = free(OptimalControl::new(plant.clone(), mv).objective(OcpObjective::ForceEnergy))
        .solve()
        .unwrap();
    let a = free(OptimalControl::new(plant.clone(), mv))
        .solve()
        .unwrap();
    let (rf, ra) = (
        rerun(&f, &*plant, &[0.0, 0.0], 20_000),
        rerun(&a, &*plant, &[0.0, 0.0], 20_000),
    );
    assert_eq!(f.report().objective_name, "force-energy");
    assert!(rf.end_error < 1e-9, "{}", rf.end_error);
    // the solver's Simpson sum is the re-run's ∫F² dt
    let j = f.report().objective;
    assert!(
        (j - rf.force_energy).abs() < 1e-3 * j,
        "{j} vs {}",
        rf.force_energy
    );
    // optimal in ∫F²: below the ∫u² optimum's force energy, which is a feasible point of it
    assert!(
        rf.force_energy < ra.force_energy,
        "{} vs {}",
        rf.force_energy,
        ra.force_energy
    );
    // a force limit below the free optimum's peak binds, holds on the re-run to the sampling,
    // and costs force energy
    let f_max = 0.8 * rf.peak_force;
    let limited = free(
        OptimalControl::new(plant.clone(), mv)
            .objective(OcpObjective::ForceEnergy)
            .limits(Limits {
                f_max: Some(f_max),
                ..Limits::none()
            }),
    )
    .solve()
    .unwrap();
    let rl = rerun(&limited, &*plant, &[0.0, 0.0], 20_000);
    assert!(rl.end_error < 1e-9);
    assert!(
        rl.peak_force <= f_max * (1.0 + 1e-3),
        "{} vs {f_max}",
        rl.peak_force
    );
    assert!(rl.force_energy > rf.force_energy);
}

#[test]
fn the_force_needs_a_cart_mass() {
    let plant: Arc<dyn Plant> = Arc::new(Chain::new(vec![1.0], vec![0.3]).unwrap());
    let mv = Move::new(0.5, 3.0).unwrap();
    let e = OptimalControl::new(plant.clone(), mv)
        .objective(OcpObjective::ForceEnergy)
        .solve()
        .unwrap_err();
    assert_eq!(e.exit_code(), 2);
    let e = OptimalControl::new(plant, mv)
        .limits(Limits {
            f_max: Some(1.0),
            ..Limits::none()
        })
        .solve()
        .unwrap_err();
    assert!(e.to_string().contains("--cart-mass"), "{e}");
}

/// Two links of 0.3 kg on 0.5 m, inverted, on a 1 kg cart or on a kinematic cart.
fn double(cart: bool) -> Arc<dyn Plant> {
    let chain = Chain::new(vec![0.5, 0.5], vec![0.3, 0.3])
        .unwrap()
        .with_orientation(Orientation::Inverted);
    if cart {
        Arc::new(chain.with_cart(1.0, 0.0).unwrap())
    } else {
        Arc::new(chain)
    }
}

/// The double swing-up (both links hanging at 0, both upright at rest 1 m away) on one grid
/// of 50 intervals, from `start` or, without one, from every start, the best kept.
fn double_swing_up(cart: bool, start: Option<SwingUpStart>) -> Result<OptimalMotion, OcpError> {
    let boundary = Boundary {
        start: EndState {
            theta: vec![PI, PI],
            ..EndState::rest(0.0)
        },
        end: EndState::rest(1.0),
    };
    let mut ocp = OptimalControl::new(double(cart), Move::new(1.0, 3.0).unwrap())
        .boundary(boundary)
        .end_acceleration(EndAcceleration::Free)
        .settings(sta_ocp::OcpSettings {
            max_intervals: 50,
            max_iterations: 1500,
            ..Default::default()
        });
    if cart {
        ocp = ocp.objective(OcpObjective::ForceEnergy).limits(Limits {
            f_max: Some(20.0),
            ..Limits::none()
        });
    }
    match start {
        Some(s) => ocp.solve_from(s),
        None => ocp.solve_swing_up(),
    }
}

/// `∫u² dt` of `m`'s own input by the trapezoid on 40 000 steps.
fn acceleration_energy(m: &dyn CartMotion) -> f64 {
    let (steps, tf) = (40_000, m.duration());
    let h = tf / steps as f64;
    (0..=steps)
        .map(|k| {
            let t = (k as f64 * h).clamp(1e-12, tf - 1e-12);
            let w = if k == 0 || k == steps { 0.5 } else { 1.0 };
            w * h * m.cart(t).acceleration.powi(2)
        })
        .sum()
}

/// CasADi + IPOPT on the kinematic double in 3 s (`benches/casadi_optimal.py
/// swingchain:0.5,0.5:0.3,0.3:kin:1:3:-:200`), m²/s³.
const CASADI_KINEMATIC: f64 = 58.5967;

/// Both links of a double pendulum from hanging to upright at rest 1 m away in 3 s on a
/// kinematic cart, least ∫u² dt, from every start (T12.40): the direct start lands in a local
/// optimum 6.7 % above CasADi's, the shorter move in CasADi's, and that one is kept. The RK4
/// re-run ends upright to its floor, the round-off of one integration from start to end
/// amplified by the faster mode's e^{ω₂ tf} ≈ 5e10 (ω₂ = √((2 + √2) g / l) ≈ 8.2 rad/s):
/// ≈ 1e-6 whatever the step.
#[test]
fn double_swing_up_on_a_kinematic_cart_reaches_the_reference_optimum() {
    let m = double_swing_up(false, None).unwrap();
    let r = m.report();
    assert!(r.max_defect < 1e-11, "{r:?}");
    assert!(
        r.max_theta_deg.iter().all(|&t| t >= 180.0),
        "both links turn over: {r:?}"
    );
    let found: Vec<_> = r.starts.iter().map(|s| (s.start, s.objective)).collect();
    assert_eq!(r.starts.len(), 2, "{found:?}");
    let lowest = r
        .starts
        .iter()
        .filter_map(|s| s.objective)
        .fold(f64::INFINITY, f64::min);
    assert!((r.objective - lowest).abs() < 1e-6 * lowest, "{found:?}");
    assert!(
        (r.objective - CASADI_KINEMATIC).abs() < 1e-3 * CASADI_KINEMATIC,
        "{found:?}"
    );
    let run = rerun(&m, &*double(false), &[PI, PI, 0.0, 0.0], 20_000);
    assert!(run.end_error < 1e-5, "{}", run.end_error);
    let energy = acceleration_energy(&m);
    assert!(
        (energy - r.objective).abs() < 1e-5 * energy,
        "{energy} vs {}",
        r.objective
    );
    let end = m.cart(3.0);
    assert!((end.position - 1.0).abs() < 1e-9 && end.velocity.abs() < 1e-9);
}

/// CasADi + IPOPT on the force-driven double in 3 s (`benches/casadi_optimal.py
/// swingchain:0.5,0.5:0.3,0.3:1:1:3:20:200`; 138.21406 on 400 and 800 intervals too), N² s.
const CASADI_FORCE: f64 = 138.214;

/// The force-driven double (a 1 kg cart, least ∫F² dt, |F| ≤ 20 N) from the shorter move
/// (T12.40): the direct start's first subproblem has no solution, and the ∫u² optimum of 2.7 s
/// walked to 3 s under ∫F² lands in CasADi's optimum; the re-run's ∫F² and peak are the test's
/// own.
#[test]
fn double_swing_up_on_a_force_driven_cart_from_a_shorter_move_is_casadis() {
    let m = double_swing_up(true, Some(SwingUpStart::ShorterMove)).unwrap();
    let r = m.report();
    assert!(r.max_defect < 1e-11, "{r:?}");
    let run = rerun(&m, &*double(true), &[PI, PI, 0.0, 0.0], 20_000);
    assert!(run.end_error < 1e-5, "{}", run.end_error);
    // the limit binds: held at the four samples per interval (T12.34), overshot between them
    // by 0.3 % on 50 intervals
    assert!(run.peak_force <= 20.0 * (1.0 + 5e-3), "{}", run.peak_force);
    // the input of 50 intervals costs 1.0e-3 more than CasADi's optimum (the same on 200, 400
    // and 800 intervals to 3e-7: `docs/benchmarks.md`)
    assert!(
        (run.force_energy - CASADI_FORCE).abs() < 2e-3 * CASADI_FORCE,
        "{} vs {CASADI_FORCE}",
        run.force_energy
    );
    // Simpson's sum on 50 intervals against the re-run's fine trapezoid
    assert!((r.objective - run.force_energy).abs() < 3e-3 * run.force_energy);
    let end = m.cart(3.0);
    assert!((end.position - 1.0).abs() < 1e-9 && end.velocity.abs() < 1e-9);
}

/// Every start of the force-driven double (T12.40): the direct one fails (its first subproblem
/// has no solution), every start is reported, and the lowest that converged is the answer; it
/// meets the limit on the test's own re-run and costs no more than CasADi's optimum (to the
/// 50-interval input's 2e-3). The ∫u² optimum's start, which reached a lower optimum
/// (107.8 N² s) before the refined grids took the curvature, now spends its 1500 iterations.
#[test]
#[ignore = "about 60 s of CPU in the dev profile; the command is in docs/benchmarks.md"]
fn double_swing_up_on_a_force_driven_cart_keeps_the_lowest_start() {
    let m = double_swing_up(true, None).unwrap();
    let r = m.report();
    let found: Vec<_> = r.starts.iter().map(|s| (s.start, s.objective)).collect();
    assert_eq!(r.starts.len(), 3, "{found:?}");
    assert!(r.starts[0].failure.is_some(), "{found:?}");
    for s in &r.starts {
        assert_eq!(s.objective.is_none(), s.failure.is_some(), "{found:?}");
    }
    let lowest = r
        .starts
        .iter()
        .filter_map(|s| s.objective)
        .fold(f64::INFINITY, f64::min);
    assert!((r.objective - lowest).abs() < 1e-6 * lowest, "{found:?}");
    let run = rerun(&m, &*double(true), &[PI, PI, 0.0, 0.0], 20_000);
    assert!(run.end_error < 1e-5, "{}", run.end_error);
    assert!(run.peak_force <= 20.0 * (1.0 + 5e-3), "{}", run.peak_force);
    assert!(
        run.force_energy < CASADI_FORCE * (1.0 + 2e-3),
        "{} vs {CASADI_FORCE}",
        run.force_energy
    );
    // Simpson's sum on 50 intervals against the re-run's fine trapezoid
    assert!(
        (r.objective - run.force_energy).abs() < 5e-3 * run.force_energy,
        "{} vs {} (peak {}, end {})",
        r.objective,
        run.force_energy,
        run.peak_force,
        run.end_error
    );
}

/// The kinematic cart-pole's swing-up (Kelly's plant without the cart's mass, least ∫u² dt)
/// from the shorter move alone (T12.40), on one grid of 50 intervals: each stage after the
/// first starts from the stage before's multipliers (T12.41) and converges in a few Newton
/// steps, so the three stages take far fewer SQP iterations than the ~60 they took from no
/// multipliers; the answer is the direct start's optimum, checked by the test's own RK4 and
/// quadrature of ∫u².
#[test]
fn a_shorter_moves_stages_start_from_the_stage_befores_multipliers() {
    let plant: Arc<dyn Plant> = Arc::new(
        Chain::new(vec![0.5], vec![0.3])
            .unwrap()
            .with_orientation(Orientation::Inverted),
    );
    let ocp = OptimalControl::new(plant.clone(), Move::new(1.0, 2.0).unwrap())
        .boundary(kelly_boundary())
        .end_acceleration(EndAcceleration::Free)
        .settings(sta_ocp::OcpSettings {
            max_intervals: 50,
            ..Default::default()
        });
    let m = ocp.solve_from(SwingUpStart::ShorterMove).unwrap();
    let r = m.report();
    assert!(r.max_defect < 1e-11, "{r:?}");
    // the first stage (0.9 tf from a zero input) alone takes ~14
    assert!(r.iterations <= 35, "{r:?}");
    let run = rerun(&m, &*plant, &[PI, 0.0], 20_000);
    assert!(run.end_error < 1e-8, "{}", run.end_error);
    let energy = acceleration_energy(&m);
    assert!(
        (energy - r.objective).abs() < 1e-6 * energy,
        "{energy} vs {}",
        r.objective
    );
    // CasADi + IPOPT's optimum of the same move (`benches/casadi_optimal.py`, 200 intervals)
    assert!((r.objective - 40.6027).abs() < 1e-5 * 40.6027, "{r:?}");
}
