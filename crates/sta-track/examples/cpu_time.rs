//! Scratch: CPU time (not wall time) of the bench's pieces on a loaded machine.
use sta_core::{bases, CartMotion, Chain, LinearDesign, Move, Pendulum};
use sta_track::{simulate, Trial, Tvlqr, TvlqrSettings};
use std::sync::Arc;

fn cpu() -> f64 {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").unwrap();
    s.split_whitespace().next().unwrap().parse::<f64>().unwrap() * 1e-9
}

fn main() {
    let single: Arc<dyn CartMotion> = Arc::new(
        LinearDesign::new(
            Pendulum::new(10.0).unwrap(),
            Move::new(2.0, 6.0).unwrap(),
            bases::from_name("poly7").unwrap(),
        )
        .solve()
        .unwrap(),
    );
    let chain = Chain::new(vec![1.0, 1.0], vec![1.0, 1.0]).unwrap();
    let dbl: Arc<dyn CartMotion> = Arc::new(
        LinearDesign::new(
            chain.clone(),
            Move::new(0.05, 2.0).unwrap(),
            bases::from_name("poly:11").unwrap(),
        )
        .solve()
        .unwrap(),
    );
    let truth = Pendulum::new(10.5).unwrap();
    for nodes in [400usize, 20] {
        let settings = TvlqrSettings::default().nodes(nodes);
        let n = 200;
        let t0 = cpu();
        for _ in 0..n {
            std::hint::black_box(Tvlqr::new(single.clone(), &settings).unwrap());
        }
        let t1 = cpu();
        for _ in 0..n {
            std::hint::black_box(Tvlqr::new(dbl.clone(), &settings).unwrap());
        }
        let t2 = cpu();
        let ts = Tvlqr::new(single.clone(), &settings).unwrap();
        let td = Tvlqr::new(dbl.clone(), &settings).unwrap();
        let mut out = vec![];
        for trial in [
            Trial::default(),
            Trial::default().rate_hz(100.0).noise_deg(0.05),
        ] {
            let a = cpu();
            let mut r1 = None;
            let mut r2 = None;
            for _ in 0..n {
                r1 = Some(simulate(&truth, &ts, 6.0, 2.0, &trial).unwrap());
            }
            let b = cpu();
            let trial = trial.theta0_deg(vec![1.5, 0.0]);
            for _ in 0..n {
                r2 = Some(simulate(&chain, &td, 2.0, 0.05, &trial).unwrap());
            }
            let c = cpu();
            let r1 = r1.unwrap();
            let r2 = r2.unwrap();
            let th1 = sta_track::TrackReport::from_run(&truth, &r1, 2.0)
                .fictitious_angle_settled_deg
                .unwrap();
            let th2 = sta_track::TrackReport::from_run(&chain, &r2, 0.05)
                .fictitious_angle_settled_deg
                .unwrap();
            out.push(format!("sim single {:.3} ms ({} evals, Θs {th1:.6}) double {:.3} ms ({} evals, Θs {th2:.6})", (b - a) / n as f64 * 1e3, r1.evaluations, (c - b) / n as f64 * 1e3, r2.evaluations));
        }
        println!("nodes {nodes}: riccati single {:.3} ms ({} nodes, {} evals), double {:.3} ms ({} nodes, {} evals)", (t1 - t0) / n as f64 * 1e3, ts.nodes(), ts.evaluations(), (t2 - t1) / n as f64 * 1e3, td.nodes(), td.evaluations());
        for o in out {
            println!("  {o}");
        }
    }
}
