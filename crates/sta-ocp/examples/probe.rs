use sta_core::{Move, Pendulum, Plant};
use sta_ocp::{OcpObjective, OcpSettings, OptimalControl};
use sta_optim::Limits;
use std::sync::Arc;
fn main() {
    let plant: Arc<dyn Plant> = Arc::new(Pendulum::new(10.0).unwrap());
    let t = std::time::Instant::now();
    let m = OptimalControl::new(plant, Move::new(2.0, 7.0).unwrap())
        .limits(Limits::none().with_a_max(1.0))
        .objective(OcpObjective::MinimumTime)
        .settings(OcpSettings {
            max_intervals: 200,
            ..OcpSettings::default()
        })
        .solve();
    println!("{:?} {:?}", t.elapsed(), m.map(|m| m.report().clone()));
}
