//! The robust exact design of chains by shooting (`docs/theory.md` (T8.7)), validated by the
//! project's simulator — never the design's own segment trajectories: on the nominal plant the
//! design ends at rest, and on plants whose lengths are all off by `e` its final excitation Θ
//! is second order in `e` (halving `e` quarters Θ) where the plain exact design's is first
//! order (halving `e` halves Θ).

use sta_core::{CartMotion, Chain, Move, Orientation, Plant};
use sta_exact::shooting::{ShootingDesign, ShootingError, ShootingStatus};
use sta_sim::{Formulation, SimSettings, Simulator};

fn chain(l: &[f64], orientation: Orientation) -> Chain {
    Chain::new(l.to_vec(), vec![1.0; l.len()])
        .unwrap()
        .with_orientation(orientation)
}

fn simulator(rtol: f64, atol: f64) -> Simulator {
    Simulator::new(
        SimSettings::default()
            .rtol(rtol)
            .atol(atol)
            .max_steps(1_000_000)
            .formulation(Formulation::Direct),
    )
    .unwrap()
}

/// The largest `|θ_i(tf)|`, `|θ_i'(tf)|` of `motion` simulated on `plant` from rest.
fn rest_residual(sim: &Simulator, motion: &dyn CartMotion, plant: &Chain) -> f64 {
    let out = sim.simulate(motion, plant).unwrap();
    assert!(!out.fell());
    out.links
        .iter()
        .map(|l| l.theta_final.abs().max(l.theta_dot_final.abs()))
        .fold(0.0, f64::max)
}

/// Θ (degrees) of `motion` on `plant` with every length multiplied by `1 + e`.
fn theta_off(sim: &Simulator, motion: &dyn CartMotion, plant: &Chain, e: f64) -> f64 {
    let wrong = plant.with_length_factor(1.0 + e).unwrap();
    let out = sim.simulate(motion, &wrong).unwrap();
    out.fictitious_angle_deg()
        .expect("the wrong plant neither falls nor leaves Θ's range")
}

/// Θ at `e = −1 %, −0.5 %, +0.5 %, +1 %`.
fn sensitivity(sim: &Simulator, motion: &dyn CartMotion, plant: &Chain) -> [f64; 4] {
    [-0.01, -0.005, 0.005, 0.01].map(|e| theta_off(sim, motion, plant, e))
}

/// Designs `mv` on `plant` plainly and robustly and checks both against the simulator.
fn robust_beats_plain(plant: Chain, mv: Move) {
    let sim = simulator(1e-12, 1e-14);
    let plain = ShootingDesign::new(plant.clone(), mv).solve().unwrap();
    let robust = ShootingDesign::new(plant.clone(), mv)
        .robust(true)
        .solve()
        .unwrap();
    let r = robust.report();
    assert!(r.robust);
    assert_eq!(r.status, ShootingStatus::Feasible);
    assert_eq!(r.robust_residuals.len(), 2 * plant.coordinates());
    assert!(r.max_end_residual() <= 1e-9, "{r:?}");
    assert!(r.robust_residuals.iter().all(|x| x.abs() <= 1e-9), "{r:?}");
    // the cart conditions hold exactly by construction
    let end = robust.cart(mv.tf());
    assert!((end.position - mv.d()).abs() < 1e-12 * mv.d().max(1.0));
    assert!(end.velocity.abs() < 1e-11);

    for p in [&plain as &dyn CartMotion, &robust] {
        let rest = rest_residual(&sim, p, &plant);
        assert!(rest <= 1e-9, "{}: rest residual {rest:e}", p.label());
    }
    let tp = sensitivity(&sim, &plain, &plant);
    let tr = sensitivity(&sim, &robust, &plant);
    eprintln!(
        "{}, d = {}, tf = {}: plain Θ {tp:?}, robust Θ {tr:?}",
        plant.describe(),
        mv.d(),
        mv.tf()
    );
    // halving e: the plain design's Θ halves (first order), the robust one's quarters
    for (full, half) in [(0, 1), (3, 2)] {
        let plain_ratio = tp[full] / tp[half];
        let robust_ratio = tr[full] / tr[half];
        assert!(
            (1.8..=2.2).contains(&plain_ratio),
            "plain ratio {plain_ratio}"
        );
        assert!(
            (3.5..=4.5).contains(&robust_ratio),
            "robust ratio {robust_ratio}"
        );
        // and at ±1 % the robust design leaves far less
        assert!(tr[full] < 0.1 * tp[full], "{tr:?} vs {tp:?}");
    }
}

#[test]
fn hanging_crane_double() {
    robust_beats_plain(
        chain(&[1.0, 1.0], Orientation::Hanging),
        Move::new(2.0, 3.0).unwrap(),
    );
}

#[test]
fn hanging_crane_long_hook() {
    robust_beats_plain(
        chain(&[5.0, 2.0], Orientation::Hanging),
        Move::new(8.0, 6.0).unwrap(),
    );
}

#[test]
fn hanging_triple() {
    robust_beats_plain(
        chain(&[1.0, 1.0, 1.0], Orientation::Hanging),
        Move::new(1.0, 5.0).unwrap(),
    );
}

/// The inverted double pendulum of `l = (1, 1)` m in 2 s: the robust linear design of a 5 cm
/// move already needs about 137 m/s² (the first-order conditions of both unstable modes in so
/// short a time), and no robust exact design is found — an honest typed error, with the
/// largest displacement reached, never a false claim.
#[test]
fn inverted_double_robust_failure_is_honest() {
    let plant = chain(&[1.0, 1.0], Orientation::Inverted);
    let err = ShootingDesign::new(plant, Move::new(0.05, 2.0).unwrap())
        .robust(true)
        .solve()
        .unwrap_err();
    match err {
        ShootingError::NoSolution {
            d_target,
            d_reached,
            ..
        } => {
            assert_eq!(d_target, 0.05);
            assert!((0.0..0.05).contains(&d_reached), "{d_reached}");
        }
        e => panic!("expected NoSolution, got {e}"),
    }
}

/// A smaller move on the same inverted plant is found, and it is robust: Θ second order in
/// the length error. Its rest is short of the plain designs' 1e-9: re-simulated at rtol 1e-14
/// (the direct form's own error grows like `e^{ω_N tf}`, about 1e5 here) it ends at about
/// 6e-9 rad/s — the design's integration error at its 10° swing, amplified alike — so the
/// bound checked here is 1e-8 (`docs/theory.md` §8.6).
#[test]
fn inverted_double_small_move() {
    let plant = chain(&[1.0, 1.0], Orientation::Inverted);
    let mv = Move::new(0.005, 2.0).unwrap();
    let robust = ShootingDesign::new(plant.clone(), mv)
        .robust(true)
        .solve()
        .unwrap();
    let rest = rest_residual(&simulator(1e-14, 1e-16), &robust, &plant);
    eprintln!("inverted d = 0.005 m: robust rest residual {rest:.2e}");
    assert!(rest <= 1e-8, "rest residual {rest:e}");
    let sim = simulator(1e-12, 1e-14);
    let tr = sensitivity(&sim, &robust, &plant);
    eprintln!("inverted d = 0.005 m: robust Θ {tr:?}");
    for (full, half) in [(0, 1), (3, 2)] {
        let ratio = tr[full] / tr[half];
        assert!((3.5..=4.5).contains(&ratio), "robust ratio {ratio}");
    }
}
