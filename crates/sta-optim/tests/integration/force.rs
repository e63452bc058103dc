//! The force on the cart in optimised designs (`docs/theory.md` §10.3, (T10.24)–(T10.25)): a
//! force limit binds and holds on the linear force model, the least-force-energy design spends
//! less ∫F² dt than the least-acceleration-energy one, and both need a cart with a mass.

use sta_core::{CartMotion, Chain, Move, Orientation, Pendulum, Plant};
use sta_optim::{DesignRequest, Limits, Objective, OptimError, Solution};

const MASS: f64 = 3.0;
const FRICTION: f64 = 0.5;

/// A crane: a 1 kg load on 2 m below a 3 kg trolley with friction.
fn crane() -> Chain {
    Chain::new(vec![2.0], vec![1.0])
        .unwrap()
        .with_orientation(Orientation::Hanging)
        .with_cart(MASS, FRICTION)
        .unwrap()
}

fn mv() -> Move {
    Move::new(1.0, 3.0).unwrap()
}

/// F(t) on the linear force model at `points` even instants, written out here: the whole mass
/// times x0'', the friction times x0', and the load's first moment times θ'' of the design's
/// own (linear-model) angle.
fn force_samples(sol: &Solution, points: usize) -> Vec<f64> {
    let p = &sol.protocol;
    let tf = p.duration();
    (0..points)
        .map(|i| {
            let t = tf * i as f64 / (points - 1) as f64;
            let c = p.cart(t);
            let mut r = [[0.0; 3]];
            p.reference(t, &mut r);
            (MASS + 1.0) * c.acceleration + FRICTION * c.velocity + 2.0 * r[0][2]
        })
        .collect()
}

/// `∫ F² dt` by Simpson's rule on 4001 points.
fn force_energy(sol: &Solution) -> f64 {
    let f = force_samples(sol, 4001);
    let h = sol.protocol.duration() / 4000.0;
    let n = f.len() - 1;
    let s: f64 = (0..=n)
        .map(|i| {
            let w = if i == 0 || i == n {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            w * f[i] * f[i]
        })
        .sum();
    s * h / 3.0
}

fn peak(sol: &Solution) -> f64 {
    force_samples(sol, 20_001)
        .iter()
        .fold(0.0, |m, f| m.max(f.abs()))
}

#[test]
fn a_force_limit_binds_and_holds_on_the_linear_force_model() {
    let free = DesignRequest::new(crane(), mv(), "bernstein:16")
        .solve()
        .unwrap();
    let f0 = peak(&free);
    let reported = free.report.peaks.peak_force_n.unwrap();
    assert!((reported - f0).abs() < 1e-6 * f0, "{reported} vs {f0}");
    let f_max = 0.8 * f0;
    let sol = DesignRequest::new(crane(), mv(), "bernstein:16")
        .with_limits(Limits::none().with_f_max(f_max))
        .solve()
        .unwrap();
    let f = peak(&sol);
    assert!(
        f <= f_max * (1.0 + 1e-9),
        "peak {f} above the limit {f_max}"
    );
    assert!(
        f >= f_max * (1.0 - 1e-3),
        "peak {f} well below the active limit {f_max}"
    );
    assert!(sol
        .report
        .active_limits
        .contains(&sta_optim::LimitKind::FMax));
}

#[test]
fn the_least_force_energy_design_spends_no_more_force_energy_than_the_least_acceleration_one() {
    let accel = DesignRequest::new(crane(), mv(), "bernstein:16")
        .solve()
        .unwrap();
    let force = DesignRequest::new(crane(), mv(), "bernstein:16")
        .with_objective(Objective::ForceEnergy)
        .solve()
        .unwrap();
    let (ea, ef) = (force_energy(&accel), force_energy(&force));
    assert!(
        ef <= ea * (1.0 + 1e-9),
        "force-energy {ef} vs accel-energy {ea}"
    );
    assert!(
        ef < ea * 0.999,
        "friction and the load make the two designs differ: {ef} {ea}"
    );
    let (name, value) = (
        force.report.objective.clone().unwrap(),
        force.report.objective_value.unwrap(),
    );
    assert_eq!(name, "force-energy");
    assert!(
        (value - ef).abs() < 1e-8 * ef,
        "objective {value} vs ∫F² {ef}"
    );
    // and under a limit too (the QP path)
    let limited = DesignRequest::new(crane(), mv(), "bernstein:16")
        .with_objective(Objective::ForceEnergy)
        .with_limits(Limits::none().with_v_max(0.6))
        .solve()
        .unwrap();
    assert!(limited.report.peaks.peak_velocity <= 0.6 * (1.0 + 1e-9));
    assert!(force_energy(&limited) >= ef * (1.0 - 1e-9));
}

#[test]
fn force_limits_and_force_energy_need_a_cart_with_a_mass() {
    assert_eq!(
        "force-energy".parse::<Objective>().unwrap(),
        Objective::ForceEnergy
    );
    let bare = Chain::new(vec![2.0], vec![1.0]).unwrap();
    assert!(bare.cart_force_model().is_none());
    let pendulum = Pendulum::new(2.0).unwrap();
    for err in [
        DesignRequest::new(bare, mv(), "bernstein:16")
            .with_limits(Limits::none().with_f_max(5.0))
            .solve()
            .unwrap_err(),
        DesignRequest::new(pendulum, mv(), "bernstein:16")
            .with_objective(Objective::ForceEnergy)
            .solve()
            .unwrap_err(),
    ] {
        assert!(matches!(err, OptimError::InvalidInput { .. }), "{err}");
        assert!(err.to_string().contains("cart"), "{err}");
    }
    assert!(Limits::none().with_f_max(-1.0).validate().is_err());
    assert!(Limits::none().with_f_max(f64::NAN).validate().is_err());
}
