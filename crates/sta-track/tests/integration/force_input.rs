//! `sta track --input force` (`docs/theory.md` §10.3): the controllers' commands become a force
//! on a free cart, and the coupled cart-and-chain model is driven by it.

use std::sync::Arc;

use sta_core::{bases, Chain, LinearDesign, Move, Orientation, Plant, Protocol};
use sta_sim::{ForceLaw, SimSettings, Simulator};
use sta_track::{Input, TrackError, Tracking, Trial, TvlqrSettings};

fn cart_link(l: f64, orientation: Orientation, cart: f64, friction: f64) -> Chain {
    Chain::new(vec![l], vec![0.5])
        .unwrap()
        .with_orientation(orientation)
        .with_cart(cart, friction)
        .unwrap()
}

fn design(plant: &Chain, d: f64, tf: f64) -> Protocol {
    LinearDesign::new(
        plant.clone(),
        Move::new(d, tf).unwrap(),
        bases::from_name("poly7").unwrap(),
    )
    .solve()
    .unwrap()
}

fn tracking(design: &Protocol) -> Tracking {
    Tracking::new(Arc::new(design.clone()), &TvlqrSettings::default()).unwrap()
}

#[test]
fn without_errors_the_force_driven_track_is_the_acceleration_driven_one() {
    for orientation in [Orientation::Hanging, Orientation::Inverted] {
        let plant = cart_link(1.0, orientation, 2.0, 0.3);
        let d = design(&plant, 0.5, 3.0);
        let trial = Trial::default().settle(1.0);
        let by_acceleration = tracking(&d).runs(&plant, &trial).unwrap();
        let by_force = tracking(&d)
            .force_input(None)
            .unwrap()
            .runs(&plant, &trial)
            .unwrap();
        for (a, f) in [
            (&by_acceleration.tracked, &by_force.tracked),
            (&by_acceleration.open_loop, &by_force.open_loop),
            (&by_acceleration.lqr_only, &by_force.lqr_only),
        ] {
            assert!(a.peak_force.is_none() && f.peak_force.is_some());
            for (x, y) in a.state_end.iter().zip(&f.state_end) {
                assert!((x - y).abs() < 1e-8, "{orientation:?}: {x} vs {y}");
            }
        }
    }
}

#[test]
fn the_peak_force_of_the_unperturbed_track_is_the_designed_forces() {
    let plant = cart_link(1.0, Orientation::Inverted, 1.0, 0.0);
    let d = design(&plant, 0.5, 3.0);
    let c = tracking(&d)
        .force_input(None)
        .unwrap()
        .compare(&plant, &Trial::default().settle(0.5))
        .unwrap();
    assert_eq!(c.input, Some(Input::Force));
    // the designed force on the exact run, sampled finely: an independent path to F(t)
    let sim = Simulator::new(SimSettings::default().rtol(1e-12)).unwrap();
    let force = sim.designed_force(&d, &plant).unwrap();
    let designed_peak = (0..=30_000)
        .map(|k| ForceLaw::force(&force, 3.0 * k as f64 / 30_000.0).abs())
        .fold(0.0, f64::max);
    // the peaks are read where the command is evaluated (the integrator's stages, as the peak
    // acceleration is): the open loop's within 1e-3, the tracker's feedback on the stages'
    // small deviations adds a little more
    let open_peak = c.open_loop.peak_force_n.unwrap();
    assert!(
        (open_peak - designed_peak).abs() < 1e-3 * designed_peak,
        "{open_peak} vs {designed_peak}"
    );
    let tracked_peak = c.tracked.peak_force_n.unwrap();
    assert!(
        (tracked_peak - designed_peak).abs() < 5e-3 * designed_peak,
        "{tracked_peak} vs {designed_peak}"
    );
}

#[test]
fn a_perturbed_plant_tracked_by_force_ends_near_rest() {
    // hanging with an initial tilt, inverted 5 % longer than designed for
    let cases = [
        (Orientation::Hanging, 1.0, vec![3.0]),
        (Orientation::Inverted, 1.05, vec![]),
    ];
    for (orientation, l_true, theta0) in cases {
        let plant = cart_link(1.0, orientation, 1.5, 0.2);
        let truth = cart_link(l_true, orientation, 1.5, 0.2);
        let d = design(&plant, 0.5, 3.0);
        let trial = Trial::default().settle(6.0).theta0_deg(theta0);
        let open = tracking(&d).compare(&truth, &trial).unwrap().open_loop;
        let c = tracking(&d)
            .force_input(None)
            .unwrap()
            .compare(&truth, &trial)
            .unwrap();
        let settled = c.tracked.fictitious_angle_settled_deg.unwrap();
        assert!(!c.tracked.fell, "{orientation:?}");
        assert!(settled < 0.05, "{orientation:?}: Θ = {settled}°");
        assert!(c.tracked.cart_final_error_m < 5e-3, "{orientation:?}");
        if let Some(open) = open.fictitious_angle_settled_deg {
            assert!(settled < open / 5.0, "{orientation:?}: {settled} vs {open}");
        }
    }
}

#[test]
fn a_force_limit_holds_and_is_reported_as_saturation() {
    let plant = cart_link(1.0, Orientation::Hanging, 2.0, 0.0);
    let d = design(&plant, 0.5, 3.0);
    let trial = Trial::default().settle(3.0);
    let free = tracking(&d)
        .force_input(None)
        .unwrap()
        .compare(&plant, &trial)
        .unwrap();
    let limit = 0.7 * free.tracked.peak_force_n.unwrap();
    let c = tracking(&d)
        .force_input(Some(limit))
        .unwrap()
        .compare(&plant, &trial)
        .unwrap();
    let peak = c.tracked.peak_force_n.unwrap();
    assert!(peak <= limit * (1.0 + 1e-12), "{peak} > {limit}");
    assert!(c.tracked.saturated_fraction > 0.0);
    assert_eq!(free.tracked.saturated_fraction, 0.0);
    assert!(!c.tracked.fell);
}

#[test]
fn a_cart_without_mass_cannot_be_driven_by_a_force() {
    let plant = Chain::new(vec![1.0], vec![0.5]).unwrap();
    assert!(plant.cart_force_model().is_none());
    let d = design(&plant, 0.5, 3.0);
    assert_eq!(
        tracking(&d).force_input(None).unwrap_err(),
        TrackError::NoCartMass
    );
    let with_mass = cart_link(1.0, Orientation::Inverted, 1.0, 0.0);
    assert!(matches!(
        tracking(&design(&with_mass, 0.5, 3.0)).force_input(Some(-1.0)),
        Err(TrackError::InvalidInput { .. })
    ));
}
