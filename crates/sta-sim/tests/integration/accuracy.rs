//! Accuracy semantics (`docs/theory.md` §6, (T6.1)): the Auto formulation picks the deviation
//! form for a motion whose reference is exact, every deviation-form figure is the total
//! q_r + η at its instant, and the optional error estimate brackets the true error.

use sta_core::{
    bases::Polynomial, CartMotion, CartState, LinearDesign, Move, Pendulum, Plant, Protocol,
};
use sta_sim::{Formulation, SimSettings, Simulator};

/// A linear design that claims its reference is exact (as an exact-model design does).
struct Claims(Protocol);
impl CartMotion for Claims {
    fn duration(&self) -> f64 {
        self.0.duration()
    }
    fn cart(&self, t: f64) -> CartState {
        self.0.cart(t)
    }
    fn acceleration(&self, t: f64) -> f64 {
        self.0.acceleration(t)
    }
    fn reference(&self, t: f64, out: &mut [[f64; 3]]) {
        self.0.reference(t, out)
    }
    fn reference_is_exact(&self) -> bool {
        true
    }
    fn plant(&self) -> &dyn Plant {
        self.0.plant()
    }
    fn label(&self) -> String {
        self.0.label()
    }
}

fn fig3() -> (Pendulum, Protocol) {
    let p = Pendulum::new(10.0).unwrap();
    let d = LinearDesign::new(p, Move::new(5.0, 6.0).unwrap(), Polynomial::paper())
        .solve()
        .unwrap();
    (p, d)
}

#[test]
fn auto_is_direct_for_linear_designs_and_deviation_for_exact_ones() {
    let (p, d) = fig3();
    let sim = Simulator::new(SimSettings::default().rtol(1e-12).atol(1e-14)).unwrap();
    assert_eq!(SimSettings::default().formulation, Formulation::Auto);
    let direct = sim.simulate(&d, &p).unwrap();
    assert_eq!(direct.formulation, Formulation::Direct);
    let exact = Claims(d.clone());
    let dev = sim.simulate(&exact, &p).unwrap();
    assert_eq!(dev.formulation, Formulation::Deviation);
    let (a, b) = (
        direct.fictitious_angle_deg().unwrap(),
        dev.fictitious_angle_deg().unwrap(),
    );
    assert!(((a - b) / b).abs() < 1e-6, "{a} vs {b}");
    // the maximum is the total's at its instant, not an interpolant of the total
    assert!((direct.max_abs_theta - dev.max_abs_theta).abs() < 1e-8 * dev.max_abs_theta);
}

#[test]
fn deviation_trace_is_the_total_at_each_sample() {
    let (p, d) = fig3();
    let run = |f| {
        Simulator::new(
            SimSettings::default()
                .rtol(1e-12)
                .atol(1e-14)
                .formulation(f),
        )
        .unwrap()
        .trace(&d, &p, 241)
        .unwrap()
    };
    let ((o1, _, t1), (o2, _, t2)) = (run(Formulation::Direct), run(Formulation::Deviation));
    assert_eq!(o1.formulation, Formulation::Direct);
    assert_eq!(o2.formulation, Formulation::Deviation);
    // the trace's last sample is the outcome's final state
    assert!((t2.theta.last().unwrap() - o2.theta_final).abs() < 1e-12);
    assert!((o1.theta_final - o2.theta_final).abs() < 1e-8);
    for k in 0..t1.t.len() {
        assert!((t1.theta[k] - t2.theta[k]).abs() < 1e-8, "t = {}", t1.t[k]);
        assert!(
            (t1.theta_dot[k] - t2.theta_dot[k]).abs() < 1e-8,
            "t = {}",
            t1.t[k]
        );
    }
}

#[test]
fn error_estimate_bounds_the_error() {
    let (p, d) = fig3();
    let truth = Simulator::new(
        SimSettings::default()
            .rtol(1e-13)
            .atol(1e-15)
            .formulation(Formulation::Deviation),
    )
    .unwrap()
    .simulate(&d, &p)
    .unwrap()
    .fictitious_angle_deg()
    .unwrap();
    let plain = Simulator::new(SimSettings::default().rtol(1e-7).atol(1e-9)).unwrap();
    assert!(plain
        .simulate(&d, &p)
        .unwrap()
        .theta_error_estimate_deg
        .is_none());
    let sim = Simulator::new(
        SimSettings::default()
            .rtol(1e-7)
            .atol(1e-9)
            .error_estimate(true),
    )
    .unwrap();
    let out = sim.simulate(&d, &p).unwrap();
    let est = out.theta_error_estimate_deg.unwrap();
    let err = (out.fictitious_angle_deg().unwrap() - truth).abs();
    assert!(est > 0.0 && est < 1e-3, "estimate {est}");
    assert!(err <= 2.0 * est, "error {err} vs estimate {est}");
}
