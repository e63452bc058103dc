//! The classic cart-pole (Barto, Sutton and Anderson 1983; Gym's `CartPole`: cart 1.0 kg, pole
//! 0.1 kg, force input) moved 0.5 m in 2 s by an exact design (`docs/theory.md` §10.3): its force,
//! read off the exact inverse dynamics (T10.20) and sampled at 1 kHz, integrated on the
//! published equations (Florian 2007) by an RK4 written here, ends with the pole upright at rest
//! and the cart at 0.5 m at rest. Also: the library's own force-driven run (T10.22), and the
//! force figures (T10.23) against a quadrature of the design's own angles.

use sta_core::{CartMotion, Chain, Move, Pendulum, Plant};
use sta_exact::ExactDesign;
use sta_sim::{SimSettings, Simulator};

const CART: f64 = 1.0;
const POLE: f64 = 0.1;
const D: f64 = 0.5;
const TF: f64 = 2.0;
const RATE: f64 = 1000.0;

fn simulator() -> Simulator {
    Simulator::new(SimSettings::default().rtol(1e-12).atol(1e-14)).unwrap()
}

#[path = "../../../../tests/cli/common/florian.rs"]
mod florian;
use florian::CartPole;

/// The exact design for the pole whose equivalent point pendulum has length `k`, its force on
/// `plant` sampled at 1 kHz, and Florian's equations integrated under it.
fn classic_check(plant: &Chain, k: f64, c: f64) {
    let design = ExactDesign::new(Pendulum::new(k).unwrap(), Move::new(D, TF).unwrap())
        .solve()
        .unwrap();
    let sim = simulator();
    let force = sim.designed_force(&design, plant).unwrap();
    let samples = force.sample((RATE * TF) as usize + 1);
    assert!(samples.iter().all(|f| f.is_finite()));
    let pole = CartPole {
        cart: CART,
        pole: POLE,
        c,
        k,
    };
    let [x, v, theta, omega] = pole.integrate(&samples, RATE, TF, 20_000);
    assert!(theta.abs() < 1e-6, "θ(tf) = {theta:e} rad");
    assert!(omega.abs() < 1e-6, "θ'(tf) = {omega:e} rad/s");
    assert!((x - D).abs() < 1e-6, "x(tf) = {x}");
    assert!(v.abs() < 1e-6, "x'(tf) = {v:e}");
    // the library's own force-driven run on the same plant
    let run = sim.simulate_force_driven(plant, &force, TF).unwrap();
    assert!((run.cart_position_final_m - D).abs() < 1e-7, "{run:?}");
    assert!(run.cart_velocity_final_m_s.abs() < 1e-7, "{run:?}");
    assert!(run.links[0].theta_final.abs() < 1e-7, "{run:?}");
    assert!(run.fictitious_angle_deg().unwrap() < 1e-5, "{run:?}");
}

#[test]
fn the_classic_cart_pole_with_a_point_mass_pole_ends_upright_at_rest_on_florians_equations() {
    let plant = Chain::new(vec![1.0], vec![POLE])
        .unwrap()
        .with_cart(CART, 0.0)
        .unwrap();
    classic_check(&plant, 1.0, 1.0);
}

#[test]
fn the_classic_cart_pole_with_its_uniform_rod_ends_upright_at_rest_on_florians_equations() {
    // half-length 0.5 m: L = 1, c = 0.5, J = m L²/12; the equivalent pendulum is 4/3 c long
    let plant = Chain::new(vec![1.0], vec![POLE])
        .unwrap()
        .with_bodies(vec![0.5], vec![POLE / 12.0])
        .unwrap()
        .with_cart(CART, 0.0)
        .unwrap();
    classic_check(&plant, 4.0 / 3.0 * 0.5, 0.5);
}

#[test]
fn the_force_figures_match_a_quadrature_of_the_designs_own_angles() {
    let (mass, friction) = (2.0, 0.3);
    let plant = Chain::new(vec![1.0], vec![POLE])
        .unwrap()
        .with_cart(mass, friction)
        .unwrap();
    let design = ExactDesign::new(Pendulum::new(1.0).unwrap(), Move::new(D, TF).unwrap())
        .solve()
        .unwrap();
    let out = simulator().simulate(&design, &plant).unwrap();
    let figures = out.force.expect("a cart with a mass has force figures");
    // (T10.20) on the design's own exact angles, Simpson's rule on 40001 points
    let n = 40_000;
    let h = TF / n as f64;
    let (mut energy, mut work, mut peak) = (0.0, 0.0, 0.0_f64);
    for i in 0..=n {
        let t = i as f64 * h;
        let cart = design.cart(t);
        let mut r = [[0.0; 3]];
        design.reference(t, &mut r);
        let [th, om, al] = r[0];
        let f = (mass + POLE) * cart.acceleration
            + friction * cart.velocity
            + POLE * (al * th.cos() - om * om * th.sin());
        let w = if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        energy += w * f * f * h / 3.0;
        work += w * (f * cart.velocity).max(0.0) * h / 3.0;
        peak = peak.max(f.abs());
    }
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    assert!(
        rel(figures.force_energy_n2_s, energy) < 1e-9,
        "{figures:?} {energy}"
    );
    assert!(rel(figures.force_rms_n, (energy / TF).sqrt()) < 1e-9);
    // the kinks of max(P, 0) cost Simpson's rule its order: 1e-7 is its accuracy here
    assert!(
        rel(figures.positive_work_j, work) < 1e-7,
        "{figures:?} {work}"
    );
    assert!(rel(figures.peak_force_n, peak) < 1e-7, "{figures:?} {peak}");
    // no cart mass, no force figures
    let bare = Chain::new(vec![1.0], vec![POLE]).unwrap();
    assert!(simulator()
        .simulate(&design, &bare)
        .unwrap()
        .force
        .is_none());
    assert!(bare.cart_force_model().is_none());
}
