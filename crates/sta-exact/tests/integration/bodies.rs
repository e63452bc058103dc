//! Exact designs on rigid and damped links (`docs/theory.md` §10.1–§10.2): the single-pendulum
//! design on a rod through its point pendulum (T10.9), and shooting on damped links, each
//! re-simulated on the plant's own exact model.

use sta_core::bases::{Bernstein, Polynomial};
use sta_core::{
    robust::robustness_conditions, CartMotion, Chain, LinearDesign, Move, Orientation, Plant,
};
use sta_exact::shooting::ShootingDesign;
use sta_exact::{ExactDesign, ExactError};
use sta_sim::{Formulation, Outcome, SimSettings, Simulator};

fn simulate(p: &dyn CartMotion, plant: &(dyn Plant + 'static)) -> Outcome {
    Simulator::new(
        SimSettings::default()
            .rtol(1e-12)
            .atol(1e-14)
            .formulation(Formulation::Deviation),
    )
    .unwrap()
    .simulate(p, plant)
    .unwrap()
}

/// The uniform rod of the check: L = 1 m, m = 3 kg, c = 0.5 m, J = 0.25 kg m² (m L²/12).
fn rod(o: Orientation) -> Chain {
    Chain::new(vec![1.0], vec![3.0])
        .unwrap()
        .with_orientation(o)
        .with_bodies(vec![0.5], vec![0.25])
        .unwrap()
}

#[test]
fn the_exact_design_ends_at_rest_on_the_rod() {
    let rod = rod(Orientation::Inverted);
    let mv = Move::new(0.2, 2.5).unwrap();
    let p = ExactDesign::for_plant(&rod, mv).unwrap().solve().unwrap();
    let out = simulate(&p, &rod);
    let theta = out.fictitious_angle_deg().unwrap();
    eprintln!("exact design on the rod: Θ = {theta:e}°");
    assert!(theta < 1e-8, "Θ = {theta:e}°");
    // designed as if for a point mass at the rod's end, the same move is far from rest
    let naive = sta_core::Pendulum::new(1.0).unwrap();
    let wrong = ExactDesign::new(naive, mv).solve().unwrap();
    let off = simulate(&wrong, &rod);
    assert!(off.fell() || off.fictitious_angle_deg().is_none_or(|t| t > 1.0));
}

/// Any linear design leaves the rod with the Θ of its point pendulum of length
/// `(J + m c²)/(m c) = 2/3 m`; designed for a point mass at the rod's end it is far off.
#[test]
fn a_rod_has_the_excitation_of_its_point_pendulum() {
    for o in [Orientation::Inverted, Orientation::Hanging] {
        let rod = rod(o);
        let point = rod.point_pendulum().unwrap();
        assert!((point.l() - 2.0 / 3.0).abs() < 1e-15);
        let mv = Move::new(0.2, 2.5).unwrap();
        let paper = LinearDesign::new(point, mv, Polynomial::paper())
            .solve()
            .unwrap();
        let robust = LinearDesign::new(point, mv, Bernstein::new(14).unwrap())
            .with_conditions(robustness_conditions(&point, &mv))
            .solve()
            .unwrap();
        // designed on the rod itself: the same protocol
        let on_rod = LinearDesign::new(rod.clone(), mv, Polynomial::paper())
            .solve()
            .unwrap();
        for (p, name) in [(&paper, "paper"), (&robust, "robust"), (&on_rod, "on rod")] {
            let a = simulate(p, &rod).fictitious_angle_deg().unwrap();
            let b = simulate(p, &point).fictitious_angle_deg().unwrap();
            eprintln!("{o} {name}: rod Θ = {a:e}°, point pendulum Θ = {b:e}°");
            assert!(a > 1e-6, "{o} {name}: Θ = {a:e}°");
            // to 1e-10 relative, or 1e-10° where Θ is below a degree (the integration's own
            // error at rtol 1e-12 is about 1e-12°)
            assert!(
                (a - b).abs() <= 1e-10 * b.max(1.0),
                "{o} {name}: {a:e}° vs {b:e}°"
            );
        }
    }
}

#[test]
fn a_damped_link_is_designed_by_shooting() {
    let damped = rod(Orientation::Inverted).with_damping(vec![0.4]).unwrap();
    let mv = Move::new(0.2, 2.5).unwrap();
    match ExactDesign::for_plant(&damped, mv) {
        Err(ExactError::InvalidName { reason, .. }) => assert!(reason.contains("shooting")),
        other => panic!("{other:?}"),
    }
    let p = ShootingDesign::new(damped.clone(), mv).solve().unwrap();
    let theta = simulate(&p, &damped).fictitious_angle_deg().unwrap();
    eprintln!("shooting on the damped inverted rod: Θ = {theta:e}°");
    assert!(theta < 1e-6, "Θ = {theta:e}°");
    // the undamped rod's exact design is not at rest on the damped one
    let undamped = ExactDesign::for_plant(&rod(Orientation::Inverted), mv)
        .unwrap()
        .solve()
        .unwrap();
    let off = simulate(&undamped, &damped);
    assert!(off.fell() || off.fictitious_angle_deg().is_none_or(|t| t > 1e-3));
}

#[test]
fn shooting_ends_at_rest_on_a_damped_rod_crane() {
    let crane = Chain::new(vec![1.0, 0.6], vec![2.0, 1.0])
        .unwrap()
        .with_orientation(Orientation::Hanging)
        .with_bodies(vec![0.5, 0.3], vec![1.0 / 6.0, 0.03])
        .unwrap()
        .with_damping(vec![0.5, 0.2])
        .unwrap();
    let mv = Move::new(1.0, 2.0).unwrap();
    let p = ShootingDesign::new(crane.clone(), mv).solve().unwrap();
    let theta = simulate(&p, &crane).fictitious_angle_deg().unwrap();
    eprintln!("shooting on the damped hanging double rod: Θ = {theta:e}°");
    assert!(theta < 1e-6, "Θ = {theta:e}°");
    let linear = LinearDesign::new(crane.clone(), mv, Polynomial::new(11).unwrap())
        .solve()
        .unwrap();
    assert!(simulate(&linear, &crane).fictitious_angle_deg().unwrap() > 1e-3);
}
