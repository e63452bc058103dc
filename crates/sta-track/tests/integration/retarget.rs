//! A target changed mid-move (`docs/theory.md` §12.2): the re-designed reference ends at rest
//! at the new target on the linear model, by this test's own RK4, and every controller's
//! closed loop on a wrong plant ends near it.

use std::sync::Arc;

use proptest::prelude::*;
use sta_core::bases::Polynomial;
use sta_core::{CartMotion, LinearDesign, Move, Orientation, Pendulum};
use sta_track::{Replan, Retarget, Retargeted, TrackError, Tracking, Trial, TvlqrSettings};

const G: f64 = 9.81;

fn design(l: f64, d: f64, tf: f64, o: Orientation) -> (LinearDesign, Arc<dyn CartMotion>) {
    let design = LinearDesign::new(
        Pendulum::new(l).unwrap().with_orientation(o),
        Move::new(d, tf).unwrap(),
        Polynomial::paper(),
    );
    let motion: Arc<dyn CartMotion> = Arc::new(design.solve().unwrap());
    (design, motion)
}

/// `(x0, x0', θ, θ')` at tf of the cart and the linear pendulum `l θ'' = σ g θ − x0''`
/// (σ = −1 hanging) from rest, driven by `motion`'s acceleration: RK4 with `steps` steps on
/// each side of `at`, so that no step straddles the jerk's jump there.
fn linear_rk4(motion: &dyn CartMotion, l: f64, sigma: f64, at: f64, steps: usize) -> [f64; 4] {
    let f = |t: f64, s: [f64; 4]| {
        let a = motion.acceleration(t);
        [s[1], a, s[3], (sigma * G * s[2] - a) / l]
    };
    let mut s = [0.0; 4];
    for (t0, t1) in [(0.0, at), (at, motion.duration())] {
        let h = (t1 - t0) / steps as f64;
        for k in 0..steps {
            let t = t0 + h * k as f64;
            // the right-hand side just inside each piece: the left piece's value at `at`
            let (ta, tb) = (t, (t + h).min(t1 - 1e-15 * t1.max(1.0)));
            let add = |s: [f64; 4], d: [f64; 4], c: f64| [0, 1, 2, 3].map(|i| s[i] + c * d[i]);
            let k1 = f(ta, s);
            let k2 = f(t + h / 2.0, add(s, k1, h / 2.0));
            let k3 = f(t + h / 2.0, add(s, k2, h / 2.0));
            let k4 = f(tb, add(s, k3, h));
            s = [0, 1, 2, 3].map(|i| s[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        }
    }
    s
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    // the re-design starts from the linear model's own state at S, so on that model the whole
    // flown move ends at rest at the new target
    #[test]
    fn the_redesigned_reference_ends_at_rest_at_the_new_target_on_the_linear_model(
        at in 0.5f64..7.5,
        target in -5.0f64..15.0,
    ) {
        let (l, tf) = (5.0, 8.0);
        let (design, motion) = design(l, 10.0, tf, Orientation::Hanging);
        let r = Retargeted::new(&design, motion.clone(), at, target).unwrap();
        let s = linear_rk4(&r, l, -1.0, at, 8000);
        // errors against the re-designed move's own peaks: a change late in the move asks
        // for large speeds and angles over little time
        let (mut v_peak, mut q_peak, mut w_peak) = (0.0f64, 0.0f64, 0.0f64);
        let mut q = [[0.0; 3]];
        for k in 0..=400 {
            let t = at + (tf - at) * k as f64 / 400.0;
            r.reference(t, &mut q);
            v_peak = v_peak.max(r.cart(t).velocity.abs());
            q_peak = q_peak.max(q[0][0].abs());
            w_peak = w_peak.max(q[0][1].abs());
        }
        let x_scale = (target - motion.cart(at).position).abs().max(1.0);
        prop_assert!((s[0] - target).abs() < 1e-11 * x_scale, "x {s:?}");
        prop_assert!(s[1].abs() < 1e-11 * v_peak, "v {s:?} of {v_peak}");
        prop_assert!(s[2].abs() < 1e-11 * q_peak, "theta {s:?} of {q_peak}");
        prop_assert!(s[3].abs() < 1e-11 * w_peak, "theta' {s:?} of {w_peak}");
        // the move is the design's until S, and continuous there
        let (b, a) = (motion.cart(at - 1e-9), r.cart(at));
        prop_assert!((b.position - a.position).abs() < 1e-8);
        prop_assert!((b.velocity - a.velocity).abs() < 1e-8);
        prop_assert!((b.acceleration - a.acceleration).abs() < 1e-7);
        prop_assert_eq!(r.cart(0.5 * at), motion.cart(0.5 * at));
    }
}

#[test]
fn inverted_the_redesigned_reference_ends_upright_at_the_new_target() {
    let (l, tf) = (10.0, 6.0);
    let (design, motion) = design(l, 2.0, tf, Orientation::Inverted);
    for (at, target) in [(2.0, 1.0), (3.0, 3.0), (4.5, -0.5)] {
        let r = Retargeted::new(&design, motion.clone(), at, target).unwrap();
        let s = linear_rk4(&r, l, 1.0, at, 4000);
        assert!((s[0] - target).abs() < 1e-9, "{at} {target}: {s:?}");
        assert!(
            s[2].abs() < 1e-10 && s[3].abs() < 1e-10,
            "{at} {target}: {s:?}"
        );
    }
}

#[test]
fn every_controller_ends_near_the_new_target_on_a_longer_pendulum() {
    let (design, motion) = design(5.0, 10.0, 8.0, Orientation::Hanging);
    let settings = TvlqrSettings::default();
    let replan = Replan::new(&design, motion.clone(), settings.weights_value()).unwrap();
    let retarget = Retarget::new(&design, motion.clone(), 3.0, 6.0, &settings).unwrap();
    let tracking = Tracking::new(motion, &settings)
        .unwrap()
        .with_replan(replan)
        .with_retarget(retarget)
        .unwrap();
    assert_eq!(tracking.final_target(), 6.0);
    let truth = Pendulum::new(5.25)
        .unwrap()
        .with_orientation(Orientation::Hanging);
    let trial = Trial::default().rate_hz(200.0).settle(30.0);
    let c = tracking.compare(&truth, &trial).unwrap();
    // the open loop's cart is prescribed: it ends at the new target itself
    assert!(c.open_loop.cart_final_error_m < 1e-9, "{:?}", c.open_loop);
    for (name, r) in c.per_controller() {
        assert!(!r.fell, "{name}");
        assert!(r.cart_final_error_m < 0.05, "{name}: {r:?}");
        // the cart never heads on to the old target 10 m away (the LQR alone rushes at it
        // before the change)
        if name != "lqr_only" {
            assert!(r.cart_max_m < 8.0, "{name}: {r:?}");
        }
    }
    for r in [&c.tracked, &c.lqr_only, &c.replan.clone().unwrap()] {
        assert!(r.fictitious_angle_settled_deg.unwrap() < 0.5, "{r:?}");
    }
}

#[test]
fn a_change_outside_the_move_or_to_no_place_is_refused_by_name() {
    let (design, motion) = design(5.0, 10.0, 8.0, Orientation::Hanging);
    for (at, target, name) in [
        (0.0, 6.0, "retarget_at"),
        (8.0, 6.0, "retarget_at"),
        (-1.0, 6.0, "retarget_at"),
        (9.0, 6.0, "retarget_at"),
        (f64::NAN, 6.0, "retarget_at"),
        (3.0, f64::INFINITY, "retarget_d"),
    ] {
        match Retargeted::new(&design, motion.clone(), at, target) {
            Err(TrackError::InvalidInput { name: n, .. }) => assert_eq!(n, name, "{at}"),
            other => panic!("{at} {target}: {other:?}"),
        }
    }
}
