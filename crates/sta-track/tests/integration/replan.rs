//! The receding-horizon re-planner (`docs/theory.md` §12.2): on the linear model from the
//! design's own start it flies the open loop's move; from an initial angle error or after a
//! push it ends nearer rest than the open loop.

use std::sync::Arc;

use sta_core::bases::Polynomial;
use sta_core::{CartMotion, FlatModel, LinearDesign, Move, Orientation, Pendulum, Plant};
use sta_track::{simulate, OpenLoop, Replan, Tracking, Trial, TvlqrSettings, Weights};

/// The pendulum's linear model as a true plant, `l θ'' = σ g θ − x0''` (T1.3): the model the
/// design is exact on.
#[derive(Debug, Clone, Copy)]
struct Linear(Pendulum);

impl Plant for Linear {
    fn name(&self) -> String {
        "linear pendulum".into()
    }
    fn coordinates(&self) -> usize {
        1
    }
    fn flat(&self) -> FlatModel {
        self.0.flat()
    }
    fn acceleration(&self, q: &[f64], _qd: &[f64], u: f64, qdd: &mut [f64]) {
        qdd[0] = (self.0.sigma() * self.0.g() * q[0] - u) / self.0.l();
    }
    fn linear_acceleration(&self, q: &[f64], qd: &[f64], u: f64, qdd: &mut [f64]) {
        self.acceleration(q, qd, u, qdd)
    }
    fn excitation_energy(&self, q: &[f64], qd: &[f64]) -> f64 {
        self.0.excitation_energy(q, qd)
    }
    fn excitation_range(&self) -> f64 {
        self.0.excitation_range()
    }
}

fn design(orientation: Orientation) -> (LinearDesign, Arc<dyn CartMotion>) {
    let design = LinearDesign::new(
        Pendulum::new(10.0).unwrap().with_orientation(orientation),
        Move::new(2.0, 6.0).unwrap(),
        Polynomial::paper(),
    );
    let motion: Arc<dyn CartMotion> = Arc::new(design.solve().unwrap());
    (design, motion)
}

#[test]
fn on_the_linear_model_the_nominal_run_is_the_open_loops() {
    for orientation in [Orientation::Hanging, Orientation::Inverted] {
        let (design, motion) = design(orientation);
        let replan = Replan::new(&design, motion.clone(), &Weights::default()).unwrap();
        let truth = Linear(Pendulum::new(10.0).unwrap().with_orientation(orientation));
        // the re-planner's handover is after the last instant compared
        let trial = Trial::default().settle(0.0).rtol(1e-12);
        let open = simulate(&truth, &OpenLoop::new(motion.clone()), 6.0, 2.0, &trial).unwrap();
        let sampled = trial.clone().rate_hz(100.0);
        let planned = simulate(&truth, &replan, 6.0, 2.0, &sampled).unwrap();
        let (a, b) = (open.state_tf.unwrap(), planned.state_tf.unwrap());
        // the handover to the LQR near tf acts on a state that is the design's: no command
        let scale = [2.0, 1.0, 0.01, 0.01];
        for i in 0..4 {
            assert!(
                (a[i] - b[i]).abs() < 1e-9 * scale[i],
                "{orientation:?} {i}: {a:?} vs {b:?}"
            );
        }
    }
}

#[test]
fn from_an_angle_error_or_a_push_replan_ends_nearer_rest_than_the_open_loop() {
    let (design, motion) = design(Orientation::Hanging);
    let weights = Weights::default();
    let tracking = Tracking::new(motion.clone(), &TvlqrSettings::default())
        .unwrap()
        .with_replan(Replan::new(&design, motion, &weights).unwrap());
    let truth = Pendulum::new(10.0)
        .unwrap()
        .with_orientation(Orientation::Hanging);
    for trial in [
        Trial::default().theta0_deg(vec![2.0]).rate_hz(200.0),
        Trial::default().push(2.0, 0.05).rate_hz(200.0),
    ] {
        let c = tracking.compare(&truth, &trial).unwrap();
        let replan = c.replan.as_ref().unwrap();
        let (open, planned) = (
            c.open_loop.fictitious_angle_deg.unwrap(),
            replan.fictitious_angle_deg.unwrap(),
        );
        assert!(
            planned < open / 5.0,
            "Θ(tf): replan {planned} vs open {open}"
        );
        assert!(replan.cart_final_error_m.abs() < 0.05, "{replan:?}");
        assert!(!replan.fell);
    }
}

#[test]
fn an_inverted_pole_with_an_angle_error_stays_up_under_replan() {
    let (design, motion) = design(Orientation::Inverted);
    let replan = Replan::new(&design, motion.clone(), &Weights::default()).unwrap();
    let truth = Pendulum::new(10.0)
        .unwrap()
        .with_orientation(Orientation::Inverted);
    let trial = Trial::default().theta0_deg(vec![1.0]);
    let open = simulate(&truth, &OpenLoop::new(motion), 6.0, 2.0, &trial).unwrap();
    let planned = simulate(&truth, &replan, 6.0, 2.0, &trial).unwrap();
    assert!(open.fell, "the open loop falls from 1°");
    assert!(!planned.fell, "{planned:?}");
}

#[test]
fn a_design_with_spare_freedom_is_refused() {
    let design = LinearDesign::new(
        Pendulum::new(10.0).unwrap(),
        Move::new(2.0, 6.0).unwrap(),
        sta_core::bases::Bernstein::new(16).unwrap(),
    );
    let motion: Arc<dyn CartMotion> = Arc::new(design.solve().unwrap());
    let err = Replan::new(&design, motion, &Weights::default()).unwrap_err();
    assert!(err.to_string().contains("free"), "{err}");
}
