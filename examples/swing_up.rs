//! The swing-up benchmark (`docs/theory.md` §12.4): from hanging to upright at rest 1 m away,
//! by the exact optimal control of `sta_ocp` (least ∫F² dt on a cart driven by a force with
//! |F| ≤ 20 N, or least ∫u² dt on a kinematic cart), for Kelly's cart-pole (a 1 kg cart, a point
//! mass of 0.3 kg on 0.5 m, 2 s) and, on the kinematic cart, a double pendulum of two such
//! links (3 s), the end
//! accelerations free (Kelly's problem). Each answer is re-simulated by the simulator from the
//! hanging start; the move starts beyond the fall angle, so the run is judged by its end state,
//! not by the fall rule (`docs/theory.md` (T12.10)). Prints the objective, the peak force, the
//! end state's error and the solve's time, and writes the force profile (PNG) and the
//! animation (GIF) of Kelly's case to `docs/figures/swing_up_force.png` and
//! `docs/figures/swing_up.gif` (or into the directory given as first argument).
//!
//! `cargo run --release --example swing_up [-- OUT_DIR]`

use std::f64::consts::PI;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use sta_core::{Boundary, CartMotion, Chain, EndState, Move, Orientation, Plant};
use sta_ocp::{EndAcceleration, OcpObjective, OcpSettings, OptimalControl, OptimalMotion};
use sta_optim::Limits;
use sta_plot::{Animated, AnimationSettings, LineChart, LineStyle, Panel, Scene, Series};
use sta_sim::{FallRule, SimSettings, Simulator, Trace};

/// One case of the benchmark.
struct Case {
    name: &'static str,
    links: usize,
    /// Whether the cart has a mass of 1 kg and is driven by a force.
    force: bool,
    tf: f64,
}

// The double on a force-driven cart is left out: its direct solve's first subproblem is
// infeasible and the continuation does not converge yet (`docs/benchmarks.md`).
const CASES: [Case; 3] = [
    Case {
        name: "single, 1 kg cart (Kelly), ∫F²",
        links: 1,
        force: true,
        tf: 2.0,
    },
    Case {
        name: "single, kinematic cart, ∫u²",
        links: 1,
        force: false,
        tf: 2.0,
    },
    Case {
        name: "double, kinematic cart, ∫u²",
        links: 2,
        force: false,
        tf: 3.0,
    },
];

/// The force limit of the force-driven cases, N.
const F_MAX: f64 = 20.0;

/// `links` point masses of 0.3 kg on 0.5 m, inverted, on a 1 kg cart or a kinematic one.
fn plant(case: &Case) -> Arc<dyn Plant> {
    let chain = Chain::new(vec![0.5; case.links], vec![0.3; case.links])
        .expect("valid chain")
        .with_orientation(Orientation::Inverted);
    if case.force {
        Arc::new(chain.with_cart(1.0, 0.0).expect("valid cart"))
    } else {
        Arc::new(chain)
    }
}

/// From every link hanging (θ = π from upright) at rest at 0 to upright at rest at 1 m.
fn boundary(case: &Case) -> Boundary {
    Boundary {
        start: EndState {
            theta: vec![PI; case.links],
            ..EndState::rest(0.0)
        },
        end: EndState::rest(1.0),
    }
}

fn solve(case: &Case, plant: &Arc<dyn Plant>) -> Result<OptimalMotion, Box<dyn std::error::Error>> {
    let mut ocp = OptimalControl::new(plant.clone(), Move::new(1.0, case.tf)?)
        .boundary(boundary(case))
        .end_acceleration(EndAcceleration::Free)
        .settings(OcpSettings {
            // the large swing makes the Gauss–Newton steps short at first: more iterations
            // than a rest-to-rest move needs, and one doubling of the grid to check it
            max_intervals: 100,
            max_iterations: 2000,
            deadline: sta_core::Deadline::after(600.0)?,
            ..OcpSettings::default()
        });
    if case.force {
        ocp = ocp.objective(OcpObjective::ForceEnergy).limits(Limits {
            f_max: Some(F_MAX),
            ..Limits::none()
        });
    }
    // a swing-up has several local optima: every start, the lowest refined (T12.40)
    Ok(ocp.solve_swing_up()?)
}

/// The re-simulation from the hanging start, sampled for the pictures.
fn rerun(
    case: &Case,
    motion: &OptimalMotion,
    plant: &Arc<dyn Plant>,
) -> Result<(sta_sim::Outcome, Trace), Box<dyn std::error::Error>> {
    let sim = Simulator::new(
        SimSettings::default()
            .rtol(1e-12)
            .atol(1e-14)
            .fall_rule(FallRule::Auto),
    )?
    .between(&boundary(case))?;
    let (outcome, _, trace) = sim.trace(motion, &**plant, 241)?;
    Ok((outcome, trace))
}

/// Samples of the force on the cart, N, at `samples` instants of [0, tf]: the exact force
/// (T10.20) of the solution as it is interpolated — its C¹ cubic input and the exact model's
/// angles along it — so the curve is the solution's, not a polyline through its knots. The
/// ends are taken from inside the move: the motion is at rest outside [0, tf], and with free
/// end accelerations its acceleration jumps there.
fn force_profile(
    motion: &OptimalMotion,
    plant: &dyn Plant,
    samples: usize,
) -> (Vec<f64>, Vec<f64>) {
    let tf = motion.duration();
    let inside = 1e-9 * tf;
    let n = plant.coordinates();
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut reference = vec![[0.0; 3]; n];
    (0..samples)
        .map(|k| {
            let t = tf * k as f64 / (samples - 1) as f64;
            let at = t.clamp(inside, tf - inside);
            let cart = motion.cart(at);
            motion.reference(at, &mut reference);
            for (i, r) in reference.iter().enumerate() {
                (q[i], qd[i]) = (r[0], r[1]);
            }
            plant.acceleration(&q, &qd, cart.acceleration, &mut qdd);
            let f = plant
                .cart_force(&q, &qd, &qdd, cart.velocity, cart.acceleration)
                .unwrap_or(f64::NAN);
            (t, f)
        })
        .unzip()
}

fn pictures(
    motion: &OptimalMotion,
    plant: &dyn Plant,
    trace: &Trace,
    dir: &std::path::Path,
) -> Result<(), Box<dyn std::error::Error>> {
    std::fs::create_dir_all(dir)?;
    let (t, f) = force_profile(motion, plant, 801);
    let tf = motion.duration();
    // both limits in one series (a non-finite point breaks the line): one colour, one entry
    let limits = Series::new(
        "|F| = 20 N",
        vec![
            (0.0, F_MAX),
            (tf, F_MAX),
            (f64::NAN, f64::NAN),
            (0.0, -F_MAX),
            (tf, -F_MAX),
        ],
    )
    .style(LineStyle::Dashed);
    let force = Panel::new("", "t (s)", "F (N)")
        .with(Series::from_xy("F, exact model", &t, &f))
        .with(limits);
    let png = dir.join("swing_up_force.png");
    LineChart::single(force)
        .title("swing-up: least ∫F² dt, |F| ≤ 20 N, 1 m in 2 s")
        // twice the default size: a bitmap's lines are not smoothed, and the picture is shown
        // scaled down, where the curve's pixel steps vanish
        .size(1600, 1120)
        .write_png(&png)?;
    println!("wrote {}", png.display());
    let angles: Vec<Vec<f64>> = (0..trace.t.len())
        .map(|k| trace.links.iter().map(|l| l.theta[k]).collect())
        .collect();
    let cart_x: Vec<f64> = trace.t.iter().map(|&t| motion.cart(t).position).collect();
    // every fourth sample: 61 frames over 2 s
    let keep = |k: &usize| k % 4 == 0;
    let pick = |v: &[f64]| -> Vec<f64> {
        v.iter()
            .enumerate()
            .filter(|(k, _)| keep(k))
            .map(|(_, x)| *x)
            .collect()
    };
    let t = pick(&trace.t);
    let angles: Vec<Vec<f64>> = angles
        .into_iter()
        .enumerate()
        .filter(|(k, _)| keep(k))
        .map(|(_, a)| a)
        .collect();
    let scene = Scene {
        title: "swing-up: 1 kg cart, 0.3 kg on 0.5 m, least ∫F² dt, |F| ≤ 20 N".into(),
        captions: t
            .iter()
            .zip(&angles)
            .map(|(ti, a)| format!("t = {ti:.2} s, θ = {:.1}°", a[0].to_degrees()))
            .collect(),
        cart_x: pick(&cart_x),
        angles,
        lengths: vec![0.5],
        sigma: 1.0,
        marks: vec![0.0, 1.0],
        t,
        ..Scene::default()
    };
    let gif = dir.join("swing_up.gif");
    scene.write_gif(&gif, &AnimationSettings::default())?;
    println!("wrote {}", gif.display());
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("docs/figures"));
    println!(
        "{:<32} {:>12} {:>12} {:>10} {:>10} {:>10} {:>8}",
        "case", "objective", "sim ∫F²", "peak F, N", "end error", "grid/its", "solve s"
    );
    for case in &CASES {
        let p = plant(case);
        let started = Instant::now();
        let motion = match solve(case, &p) {
            Ok(m) => m,
            Err(e) => {
                println!("{:<32} no answer: {e}", case.name);
                continue;
            }
        };
        let seconds = started.elapsed().as_secs_f64();
        let (outcome, trace) = rerun(case, &motion, &p)?;
        let r = motion.report();
        let end = outcome
            .end_state_error
            .as_ref()
            .map_or("-".to_string(), |e| format!("{:.1e}", e.max_link()));
        let (energy, peak) = match &outcome.force {
            Some(f) => (
                format!("{:.6}", f.force_energy_n2_s),
                format!("{:.3}", f.peak_force_n),
            ),
            None => ("-".into(), "-".into()),
        };
        println!(
            "{:<32} {:>12.6} {energy:>12} {peak:>10} {end:>10} {:>10} {seconds:>8.2}",
            case.name,
            r.objective,
            format!("{}/{}", r.intervals, r.iterations),
        );
        if case.links == 1 && case.force {
            pictures(&motion, &*p, &trace, &dir)?;
        }
    }
    Ok(())
}
