//! The exact design by shooting (`docs/theory.md` §8), validated by independent
//! re-simulation: the chain's exact model integrated from rest under the protocol's cart
//! acceleration by DOP853 at rtol 1e-14 (the project's simulator and `ode_solvers`), never the
//! design's own segment trajectories.
//!
//! Two re-simulations: the direct one integrates θ itself (its own error grows like
//! `e^{ω_N tf}` on inverted chains, about 5e-11 rad/s for the inverted double pendulum below at
//! this tolerance, 4e-9 for the triple); the deviation one integrates `η = θ − θ_ref` from the protocol's designed
//! angles (any smooth reference gives the same exact solution `θ_ref + η`; its error scales
//! with `η`, so it resolves the end state far below the direct one's error, `docs/theory.md` §6).

use std::cell::Cell;

use ode_solvers::{DVector, Dop853, OutputType, System};
use sta_core::{bases, CartMotion, Chain, LinearDesign, Move, Orientation, Pendulum, Plant};
use sta_exact::shooting::{
    Continuation, ShootingDesign, ShootingError, ShootingFailure, ShootingProtocol, ShootingStatus,
};
use sta_exact::ExactDesign;
use sta_sim::{Formulation, SimSettings, Simulator};

struct Direct<'a> {
    motion: &'a dyn CartMotion,
    plant: &'a dyn Plant,
    deviation: bool,
    fell: Cell<bool>,
}

impl System<f64, DVector<f64>> for Direct<'_> {
    fn system(&self, _x: f64, y: &DVector<f64>, dy: &mut DVector<f64>) {
        // time is carried in the state (ode_solvers' DOP853 evaluates stage 12 at a wrong time)
        let n = self.plant.coordinates();
        let y = y.as_slice();
        let t = y[0];
        dy[0] = 1.0;
        let u = self.motion.acceleration(t);
        let mut r = vec![[0.0; 3]; n];
        if self.deviation {
            self.motion.reference(t, &mut r);
        }
        let q: Vec<f64> = (0..n).map(|i| r[i][0] + y[1 + i]).collect();
        let qd: Vec<f64> = (0..n).map(|i| r[i][1] + y[1 + n + i]).collect();
        let mut a = vec![0.0; n];
        self.plant.acceleration(&q, &qd, u, &mut a);
        for i in 0..n {
            dy[1 + i] = y[1 + n + i];
            dy[1 + n + i] = a[i] - r[i][2];
        }
    }

    fn solout(&mut self, _x: f64, y: &DVector<f64>, _dy: &DVector<f64>) -> bool {
        let n = self.plant.coordinates();
        if !self.deviation && self.plant.fallen(&y.as_slice()[1..1 + n]) {
            self.fell.set(true);
            return true;
        }
        false
    }
}

/// The final state `(θ_1..θ_N, θ_1'..θ_N')` of the exact model from rest, or `None` if it fell.
fn resimulate(
    motion: &dyn CartMotion,
    plant: &(dyn Plant + 'static),
    deviation: bool,
) -> Option<Vec<f64>> {
    let n = plant.coordinates();
    let tf = motion.duration();
    let sys = Direct {
        motion,
        plant,
        deviation,
        fell: Cell::new(false),
    };
    let mut solver = Dop853::new(sys, 0.0, tf, tf, DVector::zeros(2 * n + 1), 1e-14, 1e-16);
    solver.set_output(OutputType::Sparse);
    solver.integrate().expect("the re-simulation integrates");
    let last = solver.y_out().last().expect("a final state").as_slice()[1..].to_vec();
    if !deviation && plant.fallen(&last[..n]) {
        return None;
    }
    let mut end = last;
    if deviation {
        let mut r = vec![[0.0; 3]; n];
        motion.reference(tf, &mut r);
        for i in 0..n {
            end[i] += r[i][0];
            end[n + i] += r[i][1];
        }
    }
    Some(end)
}

/// The final state by the project's simulator (`None` if it fell): its own choice
/// ([`Formulation::Auto`]: the direct form, tolerances on the final state) at rtol 1e-12 and
/// atol 1e-14, or the deviation form at rtol 1e-13 and atol 1e-18 (it integrates
/// `η = θ − θ_ref`, of the size of the design's defects, so only an absolute tolerance far
/// below them resolves it; it is blind to the defects themselves, the jumps of the reference
/// at the knots).
fn simulate(
    motion: &dyn CartMotion,
    plant: &(dyn Plant + 'static),
    formulation: Formulation,
) -> Option<Vec<f64>> {
    let (rtol, atol) = match formulation {
        Formulation::Deviation => (1e-13, 1e-18),
        _ => (1e-12, 1e-14),
    };
    let sim = Simulator::new(
        SimSettings::default()
            .rtol(rtol)
            .atol(atol)
            .max_steps(1_000_000)
            .formulation(formulation),
    )
    .unwrap();
    let out = sim.simulate(motion, plant).unwrap();
    if out.fell() {
        return None;
    }
    let mut end: Vec<f64> = out.links.iter().map(|l| l.theta_final).collect();
    end.extend(out.links.iter().map(|l| l.theta_dot_final));
    Some(end)
}

/// Θ (T7.8) of a final state, degrees.
fn theta_deg(plant: &(dyn Plant + 'static), end: &[f64]) -> f64 {
    let n = plant.coordinates();
    let e = plant.excitation_energy(&end[..n], &end[n..]);
    (2.0 * (e / plant.excitation_range()).sqrt().min(1.0).asin()).to_degrees()
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |a, x| a.max(x.abs()))
}

fn chain(l: &[f64], orientation: Orientation) -> Chain {
    Chain::new(l.to_vec(), vec![1.0; l.len()])
        .unwrap()
        .with_orientation(orientation)
}

/// Checks a converged design: cart at `d` at rest, end residuals, and the re-simulations:
/// the project's simulator (direct and deviation forms) and, as an independent implementation,
/// `ode_solvers`' DOP853 in the direct form, whose end state is bounded by `direct_limit` (its
/// own integration error, amplified by `e^{ω_N tf}` on inverted chains).
fn check(
    p: &ShootingProtocol,
    plant: &(dyn Plant + 'static),
    d: f64,
    direct_limit: f64,
    theta_limit: f64,
) {
    let tf = p.duration();
    let r = p.report();
    assert!(r.max_end_residual() <= 1e-9, "{r:?}");
    assert!(r.max_defect <= 1e-10, "{r:?}");
    let end = p.cart(tf);
    assert!(
        (end.position - d).abs() < 1e-12 * d.abs().max(1.0),
        "{end:?}"
    );
    let near = p.cart(tf * (1.0 - 1e-13));
    assert!(
        near.velocity.abs() < 1e-11 && near.acceleration.abs() < 1e-9,
        "{near:?}"
    );
    assert!(p.cart(0.0).acceleration == 0.0 && p.acceleration(1e-14).abs() < 1e-9);
    let deviation = simulate(p, plant, Formulation::Deviation).expect("does not fall");
    let direct = simulate(p, plant, Formulation::Auto).expect("does not fall");
    let other = resimulate(p, plant, false).expect("does not fall");
    eprintln!(
        "{}: deviation {:.2e} (Θ {:.2e}°), direct {:.2e} (Θ {:.2e}°), ode_solvers {:.2e} (Θ {:.2e}°)",
        plant.describe(),
        max_abs(&deviation),
        theta_deg(plant, &deviation),
        max_abs(&direct),
        theta_deg(plant, &direct),
        max_abs(&other),
        theta_deg(plant, &other)
    );
    assert!(max_abs(&direct) <= direct_limit, "direct {direct:?}");
    assert!(theta_deg(plant, &direct) < theta_limit);
    // the deviation form and the independent integrator agree to their own errors
    assert!(
        max_abs(&deviation) <= 100.0 * direct_limit,
        "deviation {deviation:?}"
    );
    assert!(
        max_abs(&other) <= 100.0 * direct_limit,
        "ode_solvers {other:?}"
    );
}

#[test]
fn inverted_double_pendulum_where_the_linear_design_fails() {
    let plant = chain(&[1.0, 1.0], Orientation::Inverted);
    let mv = Move::new(0.2, 2.0).unwrap();
    let linear = LinearDesign::new(plant.clone(), mv, bases::from_name("poly:11").unwrap())
        .solve()
        .unwrap();
    // the unique linear design (T7.9) ends with Θ ≈ 97° here (or falls)
    let lin = resimulate(&linear, &plant, false).map(|e| theta_deg(&plant, &e));
    assert!(lin.is_none_or(|t| t > 45.0), "{lin:?}");
    let p = ShootingDesign::new(plant.clone(), mv).solve().unwrap();
    assert!(p.report().newton_iterations <= 10, "{:?}", p.report());
    // the defects polished to ~1e-14: the end state from rest at 5e-11 (it was 2e-9 with the
    // defects left at the 1e-12 where the iteration first met its tolerance)
    check(&p, &plant, 0.2, 1e-9, 1e-6);
    assert!(p.report().max_abs_theta_deg() < 20.0);
}

#[test]
fn hanging_crane_double() {
    for (l, d, tf) in [([1.0, 1.0], 2.0, 3.0), ([5.0, 2.0], 8.0, 6.0)] {
        let plant = chain(&l, Orientation::Hanging);
        let p = ShootingDesign::new(plant.clone(), Move::new(d, tf).unwrap())
            .solve()
            .unwrap();
        assert_eq!(p.report().status, ShootingStatus::Solved);
        assert!(p.report().newton_iterations <= 8, "{:?}", p.report());
        check(&p, &plant, d, 1e-9, 1e-6);
        // least energy: never above the linear design it started from by much, and here below
        assert!(p.report().objective <= p.report().linear_objective);
    }
}

#[test]
fn hard_hanging_case() {
    let plant = chain(&[0.5, 0.5], Orientation::Hanging);
    let p = ShootingDesign::new(plant.clone(), Move::new(1.0, 1.5).unwrap())
        .solve()
        .unwrap();
    check(&p, &plant, 1.0, 2e-9, 1e-6);
    assert!(p.report().max_abs_theta_deg() > 30.0);
}

#[test]
fn triple_chains_both_orientations() {
    let hanging = chain(&[1.0, 1.0, 1.0], Orientation::Hanging);
    let p = ShootingDesign::new(hanging.clone(), Move::new(2.0, 3.0).unwrap())
        .solve()
        .unwrap();
    check(&p, &hanging, 2.0, 1e-9, 1e-6);
    let inverted = chain(&[1.0, 1.0, 1.0], Orientation::Inverted);
    let p = ShootingDesign::new(inverted.clone(), Move::new(0.05, 2.0).unwrap())
        .solve()
        .unwrap();
    // e^{ω_3 tf} ≈ 1e7 here: round-off of double precision, so amplified, leaves the
    // re-simulation at 4e-9 whatever its tolerances (2e-9 to 5e-9 at rtol 1e-10 to 1e-13)
    check(&p, &inverted, 0.05, 1e-8, 1e-6);
    // a faster move of the same chain, e^{ω_3 tf} ≈ 1e5: at rest to 1e-9 at rtol 1e-12
    let p = ShootingDesign::new(inverted.clone(), Move::new(0.05, 1.5).unwrap())
        .solve()
        .unwrap();
    check(&p, &inverted, 0.05, 1e-9, 1e-6);
}

#[test]
fn inverted_double_other_masses_and_lengths() {
    let plant = Chain::new(vec![0.8, 0.5], vec![2.0, 1.0]).unwrap();
    let p = ShootingDesign::new(plant.clone(), Move::new(0.3, 2.5).unwrap())
        .solve()
        .unwrap();
    // e^{ω_2 tf} ≈ 5e6: the re-simulation's own floor, 3e-9 at rtol 1e-12 with tolerances on
    // the final state (7e-10 at rtol 1e-13)
    check(&p, &plant, 0.3, 1e-8, 1e-6);
}

#[test]
fn a_move_too_fast_for_theta_max_is_a_clear_error() {
    let plant = chain(&[0.5, 0.5], Orientation::Hanging);
    let err = ShootingDesign::new(plant, Move::new(1.0, 1.5).unwrap())
        .theta_max_deg(30.0)
        .solve()
        .unwrap_err();
    match &err {
        ShootingError::NoSolution {
            d_target,
            d_reached,
            cause: ShootingFailure::Limit { name, limit, value },
            ..
        } => {
            assert_eq!(*d_target, 1.0);
            assert!(*d_reached > 0.0 && *d_reached < 1.0, "{err}");
            assert_eq!(*name, "theta_max");
            assert!((*limit - 30.0).abs() < 1e-9);
            assert!(*value > 30.0);
        }
        other => panic!("unexpected {other:?}"),
    }
    assert!(err.to_string().contains("no exact solution found"), "{err}");
    // the same with continuation off: no d reached is claimed
    let plant = chain(&[0.5, 0.5], Orientation::Hanging);
    let err = ShootingDesign::new(plant, Move::new(1.0, 1.5).unwrap())
        .theta_max_deg(30.0)
        .continuation(Continuation::Off)
        .solve()
        .unwrap_err();
    assert_eq!(err.d_reached(), Some(0.0));
}

#[test]
fn other_limits_are_checked_on_the_result() {
    let plant = chain(&[1.0, 1.0], Orientation::Inverted);
    let mv = Move::new(0.2, 2.0).unwrap();
    // `docs/theory.md` §4.7: an inverted pendulum's cart must back up first, so x_min = 0
    // cannot be met
    let err = ShootingDesign::new(plant.clone(), mv)
        .x_min(0.0)
        .solve()
        .unwrap_err();
    assert!(
        matches!(
            err,
            ShootingError::NoSolution {
                cause: ShootingFailure::Limit { name: "x_min", .. },
                ..
            }
        ),
        "{err}"
    );
    let err = ShootingDesign::new(plant.clone(), mv)
        .a_max(0.1)
        .solve()
        .unwrap_err();
    assert!(err.to_string().contains("a_max"), "{err}");
    // generous limits pass
    assert!(ShootingDesign::new(plant, mv)
        .a_max(100.0)
        .theta_max_deg(45.0)
        .x_min(-1.0)
        .x_max(1.0)
        .solve()
        .is_ok());
}

#[test]
fn invalid_options_are_typed_errors() {
    let plant = chain(&[1.0, 1.0], Orientation::Hanging);
    let mv = Move::new(1.0, 3.0).unwrap();
    for design in [
        ShootingDesign::new(plant.clone(), mv).segments(1),
        ShootingDesign::new(plant.clone(), mv).tolerance(f64::NAN),
        ShootingDesign::new(plant.clone(), mv).theta_max_deg(120.0),
        ShootingDesign::new(plant.clone(), mv).a_max(-1.0),
        ShootingDesign::new(plant.clone(), mv).x_min(1.0).x_max(0.0),
        ShootingDesign::new(plant.clone(), mv).max_iterations(0),
        ShootingDesign::new(plant.clone(), mv).continuation(Continuation::Steps(0)),
    ] {
        assert!(matches!(
            design.solve(),
            Err(ShootingError::InvalidInput { .. })
        ));
    }
}

#[test]
fn continuation_in_d_reaches_the_same_solution() {
    let plant = chain(&[1.0, 1.0], Orientation::Inverted);
    let mv = Move::new(0.2, 2.0).unwrap();
    let direct = ShootingDesign::new(plant.clone(), mv).solve().unwrap();
    let stepped = ShootingDesign::new(plant.clone(), mv)
        .continuation(Continuation::Steps(4))
        .solve()
        .unwrap();
    assert_eq!(direct.report().continuation_steps, 0);
    assert_eq!(stepped.report().continuation_steps, 4);
    let rel =
        (direct.report().objective - stepped.report().objective).abs() / direct.report().objective;
    assert!(rel < 1e-6, "{rel}");
    check(&stepped, &plant, 0.2, 1e-8, 1e-6);
}

#[test]
fn designed_angles_follow_the_exact_model() {
    let plant = chain(&[1.0, 1.0], Orientation::Hanging);
    let p = ShootingDesign::new(plant.clone(), Move::new(2.0, 3.0).unwrap())
        .solve()
        .unwrap();
    // the re-simulated state at intermediate times against the dense designed angles
    let n = 2;
    for t_end in [0.37, 1.1, 1.5, 2.23] {
        let sys = Direct {
            motion: &p,
            plant: &plant,
            deviation: false,
            fell: Cell::new(false),
        };
        let mut solver = Dop853::new(
            sys,
            0.0,
            t_end,
            t_end,
            DVector::zeros(2 * n + 1),
            1e-12,
            1e-14,
        );
        solver.set_output(OutputType::Sparse);
        solver.integrate().unwrap();
        let y = solver.y_out().last().unwrap().as_slice()[1..].to_vec();
        let mut r = vec![[0.0; 3]; n];
        p.reference(t_end, &mut r);
        for i in 0..n {
            assert!((r[i][0] - y[i]).abs() < 1e-9, "t {t_end}: {r:?} {y:?}");
            assert!((r[i][1] - y[n + i]).abs() < 1e-9, "t {t_end}: {r:?} {y:?}");
        }
        // and θ'' is the model's own
        let u = p.acceleration(t_end);
        let mut a = vec![0.0; n];
        plant.acceleration(&[r[0][0], r[1][0]], &[r[0][1], r[1][1]], u, &mut a);
        let err = (a[0] - r[0][2]).abs().max((a[1] - r[1][2]).abs());
        assert!(err < 1e-6, "theta'' {err:e}");
    }
    let mut r = vec![[1.0; 3]; n];
    p.reference(-1.0, &mut r);
    assert_eq!(r, vec![[0.0; 3]; n]);
}

#[test]
fn single_pendulum_by_both_methods() {
    // the exact inversion (§5) and shooting (§8) on the same move: both end at rest
    let pendulum = Pendulum::new(10.0).unwrap();
    let mv = Move::new(10.0, 6.0).unwrap();
    let inversion = ExactDesign::new(pendulum, mv).solve().unwrap();
    let shooting = ShootingDesign::new(pendulum, mv).solve().unwrap();
    check(&shooting, &pendulum, 10.0, 1e-9, 1e-6);
    let a = resimulate(&inversion, &pendulum, false).unwrap();
    let b = resimulate(&shooting, &pendulum, false).unwrap();
    assert!(max_abs(&a) < 1e-9 && max_abs(&b) < 1e-9, "{a:?} {b:?}");
    // different bases (θ polynomial against least-energy input): close peaks
    let peak_inv = inversion.report().max_theta_deg;
    let peak_sh = shooting.report().max_abs_theta_deg();
    assert!(
        (peak_inv - peak_sh).abs() < 0.15 * peak_inv,
        "{peak_inv} {peak_sh}"
    );
    let fa = sta_core::CartFigures::measure(&inversion, 2001);
    let fb = sta_core::CartFigures::measure(&shooting, 2001);
    assert!(
        (fa.peak_acceleration - fb.peak_acceleration).abs() < 0.25 * fa.peak_acceleration,
        "{fa:?} {fb:?}"
    );
    // (l = 10 m, d = 10 m, tf = 6 s: 14.6° against 12.7°, 7.7 against 6.3 m/s, the cart's
    // excursions -1.79 / 11.79 against -1.72 / 11.72 m)
    assert!((fa.peak_velocity - fb.peak_velocity).abs() < 0.25 * fa.peak_velocity);
    assert!((fa.min_position - fb.min_position).abs() < 0.05 * fa.min_position.abs());
    assert!((fa.max_position - fb.max_position).abs() < 0.05 * fa.max_position.abs());
}

/// A pendulum that does not say how its lengths scale (no `with_length_factor`).
#[derive(Debug)]
struct NoLengths(Pendulum);

impl Plant for NoLengths {
    fn name(&self) -> String {
        "no-lengths".into()
    }
    fn coordinates(&self) -> usize {
        1
    }
    fn flat(&self) -> sta_core::FlatModel {
        self.0.flat()
    }
    fn acceleration(&self, q: &[f64], qd: &[f64], u: f64, qdd: &mut [f64]) {
        self.0.acceleration(q, qd, u, qdd)
    }
    fn linear_acceleration(&self, q: &[f64], qd: &[f64], u: f64, qdd: &mut [f64]) {
        self.0.linear_acceleration(q, qd, u, qdd)
    }
    fn excitation_energy(&self, q: &[f64], qd: &[f64]) -> f64 {
        self.0.excitation_energy(q, qd)
    }
    fn excitation_range(&self) -> f64 {
        self.0.excitation_range()
    }
}

#[test]
fn robust_design_needs_lengths_to_scale() {
    // (T8.7) differentiates the plant in a common length factor: a plant without one is a
    // typed error at once, not a run
    let plant = NoLengths(Pendulum::new(1.0).unwrap());
    let err = ShootingDesign::new(plant, Move::new(1.0, 3.0).unwrap())
        .robust(true)
        .solve()
        .unwrap_err();
    assert!(
        matches!(err, ShootingError::InvalidInput { name: "robust", .. }),
        "{err}"
    );
    // a chain has lengths: the robust design is solved and says so
    let p = ShootingDesign::new(
        chain(&[1.0, 1.0], Orientation::Hanging),
        Move::new(2.0, 3.0).unwrap(),
    )
    .robust(true)
    .solve()
    .unwrap();
    assert!(p.report().robust && p.report().robust_residuals.len() == 4);
}

#[test]
fn report_serialises() {
    let plant = chain(&[1.0, 1.0], Orientation::Hanging);
    let p = ShootingDesign::new(plant, Move::new(2.0, 3.0).unwrap())
        .solve()
        .unwrap();
    let json = serde_json::to_value(&p).unwrap();
    let r = &json["report"];
    for key in [
        "newton_iterations",
        "continuation_steps",
        "shooting_segments",
        "end_residuals",
        "objective",
        "max_theta_deg",
        "status",
    ] {
        assert!(!r[key].is_null(), "{key} missing in {json}");
    }
    assert_eq!(r["end_residuals"].as_array().unwrap().len(), 4);
    assert_eq!(json["label"], "exact-shooting");
    assert_eq!(p.label(), "exact-shooting");
}

#[test]
fn zero_move_is_the_rest_motion() {
    let plant = chain(&[1.0, 1.0], Orientation::Inverted);
    let p = ShootingDesign::new(plant, Move::new(0.0, 2.0).unwrap())
        .solve()
        .unwrap();
    assert_eq!(p.report().max_end_residual(), 0.0);
    assert_eq!(p.cart(1.0).position, 0.0);
}

/// The shooting grid is bounded before any allocation: a link of 1 nm needs 70,036 segments
/// (the dense KKT system would take 157 GB), refused with the bound; the bound allows the
/// documented unknowns.
#[test]
fn a_grid_beyond_the_bound_is_refused_before_it_is_built() {
    let plant = Chain::new(vec![1.0, 1e-9], vec![1.0, 1.0]).unwrap();
    let design = ShootingDesign::new(plant, Move::new(0.02, 1.0).unwrap());
    assert_eq!(design.max_segments(), 299);
    match design.solve() {
        Err(ShootingError::TooManySegments {
            segments, limit, ..
        }) => assert!(segments > 70_000 && limit == 299, "{segments} {limit}"),
        other => panic!("{:?}", other.map(|_| ())),
    }
    let m = 4;
    let unknowns = 299 * (2 * m + 2) + 6 - m;
    assert!(unknowns <= sta_exact::shooting::MAX_UNKNOWNS);
}

/// A spent time budget ends the SQP with the iterations and the defect it reached.
#[test]
fn a_spent_time_budget_stops_the_sqp() {
    let budget = sta_core::Deadline::after(1e-9).unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1));
    let plant = Chain::new(vec![1.0, 1.0], vec![1.0, 1.0]).unwrap();
    let err = ShootingDesign::new(plant, Move::new(0.2, 2.0).unwrap())
        .deadline(budget)
        .solve()
        .unwrap_err();
    match err {
        ShootingError::NoSolution {
            cause: ShootingFailure::TimeBudget { iterations, .. },
            ..
        } => assert_eq!(iterations, 0),
        other => panic!("{other}"),
    }
}
