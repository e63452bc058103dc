use proptest::prelude::*;
use sta_core::bases::Polynomial;
use sta_core::{CartState, LinearDesign, Move, Plant, Protocol};

use super::*;
use crate::Simulator;

fn hanging(l: f64) -> Pendulum {
    Pendulum::new(l)
        .unwrap()
        .with_orientation(Orientation::Hanging)
}

fn tight() -> SimSettings {
    SimSettings::default().rtol(1e-12).atol(1e-15)
}

fn poly7(p: &Pendulum, d: f64, tf: f64) -> Protocol {
    LinearDesign::new(*p, Move::new(d, tf).unwrap(), Polynomial::paper())
        .solve()
        .unwrap()
}

/// A trolley standing still for `tf`.
struct Still(f64, Pendulum);

impl CartMotion for Still {
    fn duration(&self) -> f64 {
        self.0
    }
    fn cart(&self, _t: f64) -> CartState {
        CartState::default()
    }
    fn reference(&self, _t: f64, out: &mut [[f64; 3]]) {
        out.iter_mut().for_each(|o| *o = [0.0; 3]);
    }
    fn plant(&self) -> &dyn Plant {
        &self.1
    }
    fn label(&self) -> String {
        "still".into()
    }
}

/// (T11.35) written out again from the load's position (T11.30) by finite differences of its
/// Cartesian velocity would be circular with the formula; here it is the sum of the kinetic
/// energy of the Cartesian velocity (from the chain rule of (T11.30) by hand) and the height.
fn energy_by_hand(l: f64, g: f64, s: &SwingState) -> f64 {
    let (a, b, ad, bd) = (s.alpha, s.beta, s.alpha_dot, s.beta_dot);
    let vx = l * (a.cos() * b.cos() * ad - a.sin() * b.sin() * bd);
    let vy = l * b.cos() * bd;
    let vz = l * (a.sin() * b.cos() * ad + a.cos() * b.sin() * bd);
    0.5 * (vx * vx + vy * vy + vz * vz) + g * (l - l * a.cos() * b.cos())
}

#[test]
fn the_energy_is_conserved_with_the_trolley_at_rest() {
    let p = hanging(4.0);
    let start = SwingState {
        alpha: 0.6,
        alpha_dot: 0.3,
        beta: -0.4,
        beta_dot: 0.5,
    };
    let e0 = energy_by_hand(4.0, p.g(), &start);
    assert!((start.energy(4.0, p.g()) - e0).abs() < 1e-12 * e0);
    // each run ends on a step's end, where the integrator's tolerance holds
    for tf in [3.7, 11.2, 30.0] {
        let still = Still(tf, p);
        let samples: Vec<f64> = (0..=20).map(|i| tf * i as f64 / 20.0).collect();
        let (o, tr) = simulate_crane2d(&still, &still, &p, start, &tight(), &samples).unwrap();
        let e = energy_by_hand(4.0, p.g(), &o.end);
        assert!((e - e0).abs() < 1e-10 * e0, "{e} against {e0} at {tf} s");
        // a swing out of the plane, not a planar one in disguise
        assert!(tr.exact.iter().any(|s| s.beta.abs() > 0.3));
        assert!(o.fell_at.is_none());
        let theta = o.fictitious_angle_deg().unwrap();
        let by_hand = (2.0 * (e0 / (2.0 * p.g() * 4.0)).sqrt().asin()).to_degrees();
        assert!((theta - by_hand).abs() < 1e-7);
    }
}

#[test]
fn with_y_at_rest_it_is_the_planar_model() {
    let p = hanging(5.0);
    let m = poly7(&p, 10.0, 8.0);
    let still = Still(8.0, p);
    let sim = Simulator::new(tight()).unwrap();
    let planar = sim.simulate(&m, &p).unwrap();
    let linear = sim.simulate_linear(&m, &p).unwrap();
    let (o, _) = simulate_crane2d(&m, &still, &p, SwingState::default(), &tight(), &[]).unwrap();
    assert!((o.end.alpha - planar.theta_final).abs() < 1e-10);
    assert!((o.end.alpha_dot - planar.theta_dot_final).abs() < 1e-10);
    assert_eq!((o.end.beta, o.end.beta_dot), (0.0, 0.0));
    let (a, b) = (
        o.fictitious_angle_deg().unwrap(),
        planar.fictitious.unwrap().degrees().unwrap(),
    );
    assert!((a - b).abs() < 1e-10, "{a} against {b}");
    assert!((o.linear_end.alpha - linear.theta_final).abs() < 1e-10);
    assert!((o.linear_end.alpha_dot - linear.theta_dot_final).abs() < 1e-10);
    // the move leaves a residual on the exact model: the comparison is not of zeros
    assert!(a > 1e-3);
}

#[test]
fn the_exact_end_alone_is_the_full_runs_to_the_bit() {
    let p = hanging(5.0);
    let (x, y) = (poly7(&p, 10.0, 8.0), poly7(&p, -4.0, 8.0));
    let start = SwingState {
        beta: 0.05,
        alpha_dot: -0.01,
        ..SwingState::default()
    };
    let (o, _) = simulate_crane2d(&x, &y, &p, start, &tight(), &[1.0, 2.0]).unwrap();
    let (end, fell) = crane2d_exact_end(&x, &y, &p, start, &tight()).unwrap();
    assert_eq!(end, o.end);
    assert_eq!(fell, o.fell_at);
    let inverted = p.with_orientation(Orientation::Inverted);
    assert!(crane2d_exact_end(&x, &y, &inverted, start, &tight()).is_err());
}

#[test]
fn an_inverted_pendulum_or_a_start_above_the_plane_is_refused() {
    let p = hanging(5.0);
    let still = Still(8.0, p);
    let inverted = p.with_orientation(Orientation::Inverted);
    let e = simulate_crane2d(
        &still,
        &still,
        &inverted,
        SwingState::default(),
        &tight(),
        &[],
    );
    assert!(matches!(e, Err(SimError::Crane2d { .. })));
    let up = SwingState {
        alpha: 2.0,
        beta: 0.3,
        ..SwingState::default()
    };
    let e = simulate_crane2d(&still, &still, &p, up, &tight(), &[]);
    assert!(e.unwrap_err().is_input_error());
    let nan = SwingState {
        beta_dot: f64::NAN,
        ..SwingState::default()
    };
    assert!(simulate_crane2d(&still, &still, &p, nan, &tight(), &[]).is_err());
}

/// The swing's rate in the plane of the line `(c, s)`: φ' = ((sin α cos β)' c + (sin β)' s) / cos φ.
fn st_rate(st: &SwingState, c: f64, s: f64) -> f64 {
    let (a, b) = (st.alpha, st.beta);
    let dx = a.cos() * b.cos() * st.alpha_dot - a.sin() * b.sin() * st.beta_dot;
    let dy = b.cos() * st.beta_dot;
    (dx * c + dy * s) / (a.cos() * b.cos())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

    /// §11.2's symmetry (T11.37): proportional profiles swing the load in the vertical plane of
    /// the line, as the planar move of length D along it.
    #[test]
    fn a_proportional_diagonal_move_is_the_planar_move_along_its_line(
        dx in -12.0f64..12.0,
        dy in 0.5f64..8.0,
        tf in 4.0f64..12.0,
        l in 2.0f64..10.0,
    ) {
        let p = hanging(l);
        let big = (dx * dx + dy * dy).sqrt();
        let (mx, my, md) = (poly7(&p, dx, tf), poly7(&p, dy, tf), poly7(&p, big, tf));
        let samples: Vec<f64> = (0..=16).map(|i| tf * i as f64 / 16.0).collect();
        let (o, tr) =
            simulate_crane2d(&mx, &my, &p, SwingState::default(), &tight(), &samples).unwrap();
        let sim = Simulator::new(tight()).unwrap();
        let planar = sim.trace_at(&md, &p, &samples).unwrap();
        let whole = sim.simulate(&md, &p).unwrap();
        let (c, s) = (dx / big, dy / big);
        // (T11.37) at the end (the steps' ends: to 1e-10) and along the move (the dense
        // output between steps: to its quintic accuracy)
        let on_line = |st: &SwingState, phi: f64, tol: f64| {
            (st.beta.sin() - phi.sin() * s).abs() < tol
                && (st.alpha.sin() * st.beta.cos() - phi.sin() * c).abs() < tol
                && (st.alpha.cos() * st.beta.cos() - phi.cos()).abs() < tol
        };
        prop_assert!(on_line(&o.end, whole.theta_final, 1e-10));
        let rate = st_rate(&o.end, c, s);
        prop_assert!((rate - whole.theta_dot_final).abs() < 1e-10);
        for (k, st) in tr.exact.iter().enumerate() {
            prop_assert!(on_line(st, planar.2.theta[k], 1e-8));
        }
        let (a, b) = (
            o.fictitious_angle_deg().unwrap(),
            whole.fictitious.unwrap().degrees().unwrap(),
        );
        prop_assert!((a - b).abs() < 1e-10, "{} against {}", a, b);
    }
}
