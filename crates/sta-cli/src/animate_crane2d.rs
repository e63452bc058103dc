//! `sta animate --d X,Y`: the 2-D crane's move drawn frame by frame (`docs/theory.md` §11.2) —
//! a top view of the trolley's path with the load's projection and a side view along the
//! move, the load placed by (T11.30) from the spherical pendulum's run (T11.32)–(T11.33) — with
//! the time, α, β and Θ of the current state ((T11.35)–(T11.36) evaluated at t, the final Θ at
//! tf). The drawing is `sta_plot::Crane2dScene`; the frame counts and the writing are
//! `cmd_animate.rs`'s.

use sta_core::{figure_text, CartMotion};
use sta_plot::Crane2dScene;
use sta_sim::{FictitiousAngle, SwingState};

use crate::cmd_animate::{frame_counts, no_minus_zero, write, AnimateArgs, Kind};
use crate::cmd_crane2d::Move2d;
use crate::error::CliError;

/// The readout of one frame: t, α, β (degrees) and Θ of `state` on a rope of `l` m under `g`.
fn caption(t: f64, state: &SwingState, l: f64, g: f64) -> String {
    let deg = |v: f64| format!("{}°", no_minus_zero(v.to_degrees(), 2));
    let big = FictitiousAngle::from_energy(state.energy(l, g), 2.0 * g * l)
        .and_then(|f| f.degrees())
        .map_or("out of range".to_string(), |d| {
            format!("{}°", no_minus_zero(d, 3))
        });
    format!(
        "t = {t:.2} s   α = {}  β = {}   Θ = {big}",
        deg(state.alpha),
        deg(state.beta)
    )
}

/// Runs `sta animate` of the 2-D move `d` (m): the open-loop move on its plant (or the true
/// one of `--plant-*`); a fall is exit 3, a strip naming the frames it shows.
pub fn run(args: &AnimateArgs, kind: Kind, d: [f64; 2]) -> Result<(), CliError> {
    crate::cmd_crane2d::refuse_sim(&args.sim)?;
    let source = &args.source;
    let tf = source
        .tf
        .ok_or_else(|| CliError::Usage("missing --tf".into()))?;
    let (samples, hold_frames) = frame_counts(args, kind, tf)?;
    let mv = Move2d::new(&source.model, d, tf, &source.choice)?;
    let truth = args.sim.plant_spec(mv.plant())?;
    let designed_for = if truth == *mv.plant() {
        String::new()
    } else {
        format!(" (designed for {})", mv.plant().parameters_text())
    };
    let mv = mv.on_plant(&truth)?;
    let sim = args.sim.simulator()?;
    let run = mv.traced(sim.settings(), samples)?;
    let (l, g) = (run.pendulum.l(), run.pendulum.g());
    let tr = &run.trace;
    let cart = |axis: &dyn CartMotion| -> Vec<f64> {
        tr.t.iter().map(|&t| axis.cart(t).position).collect()
    };
    let (xs, ys) = (cart(run.trolley.x.as_ref()), cart(run.trolley.y.as_ref()));
    let labels = [run.trolley.x.label(), run.trolley.y.label()];
    let design = match (mv.is_exact(), &labels) {
        (true, _) => "exact 2-D".to_string(),
        (false, [x, y]) if x == y => x.clone(),
        (false, [x, y]) => format!("{x}, {y}"),
    };
    let scene = Crane2dScene {
        title: format!(
            "{design}: 2-D crane, l = {} m{designed_for}, d = ({}, {}) m, tf = {} s",
            figure_text(l),
            figure_text(mv.d()[0]),
            figure_text(mv.d()[1]),
            figure_text(tf),
        ),
        trolley: xs.iter().zip(&ys).map(|(&x, &y)| [x, y]).collect(),
        swing: tr.exact.iter().map(|s| [s.alpha, s.beta]).collect(),
        rope_length: l,
        target: mv.d(),
        captions: tr
            .t
            .iter()
            .zip(&tr.exact)
            .map(|(&t, s)| caption(t, s, l, g))
            .collect(),
        fell_at: run.outcome.fell_at,
        t: tr.t.clone(),
    };
    let shown = write(&scene, args, kind, hold_frames)?;
    match run.outcome.fell_at {
        Some(t) if shown < args.frames => Err(CliError::Fell(t).with_fall_note(&format!(
            "the strip shows {shown} of the {} frames asked for",
            args.frames
        ))),
        Some(t) => Err(CliError::Fell(t)),
        None => Ok(()),
    }
}
