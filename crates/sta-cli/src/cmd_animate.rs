//! `sta animate`: the move drawn frame by frame — the cart on its rail and every link of the
//! pendulum or chain as the exact model (`docs/theory.md` (T1.1), (T7.1)) swings it, with the
//! time, the angle of each link and the excitation Θ of the current state ((T3.2), (T7.8)
//! evaluated at t, which is the final Θ at tf) — as an animated GIF or an SVG strip of frames.
//! The drawing is `sta_plot::Scene`, which takes any sampled trajectory; this command fills it
//! from a design simulated on its plant. A 2-D move (`--d X,Y`) is drawn by
//! `sta_plot::Crane2dScene` (`animate_crane2d.rs`), written by the same frame machinery.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use clap::{Args, ValueEnum};
use sta_core::{figure_text, CartMotion, Plant};
use sta_plot::{Animated, AnimationSettings, Scene};
use sta_sim::FictitiousAngle;
use sta_track::Run;

use crate::args::SimArgs;
use crate::cmd_design::plant_text;
use crate::cmd_track::{track_err, TrialArgs};
use crate::design::Designed;
use crate::error::CliError;
use crate::sink;
use crate::source::DesignSource;

/// Arguments of `sta animate`.
#[derive(Debug, Clone, Args)]
pub struct AnimateArgs {
    #[command(flatten)]
    pub(crate) source: DesignSource,
    #[command(flatten)]
    pub(crate) sim: SimArgs,
    /// Output file: `.gif` (animated), `.svg` (a strip of frames, or animated with --smil) or
    /// `.png` (a strip of frames); `-` writes a GIF to standard output.
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    /// Frames per second of the GIF.
    #[arg(long, default_value_t = 12.0, allow_negative_numbers = true)]
    fps: f64,
    /// Playing time of the move in the GIF, s (default: real time, tf, or tf + --settle with
    /// --track).
    #[arg(long, allow_negative_numbers = true)]
    duration: Option<f64>,
    /// Seconds the final state stays on screen at the end of the GIF or animated SVG (its
    /// frames count in the 3000 at most: fps × (duration + hold) ≤ 3000).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    hold: f64,
    /// With an `.svg` output: an animated SVG (SMIL, at --fps) instead of a strip of frames.
    #[arg(long)]
    smil: bool,
    /// Frames of the SVG or PNG strip (2 to 3000; the strip at most 6·10^7 pixels).
    #[arg(long, default_value_t = 8)]
    pub(crate) frames: usize,
    /// Columns of the SVG or PNG strip.
    #[arg(long, default_value_t = 4)]
    cols: usize,
    /// Frame width, px.
    #[arg(long, default_value_t = 480)]
    width: u32,
    /// Frame height, px.
    #[arg(long, default_value_t = 300)]
    height: u32,
    /// Draw a closed-loop run of `sta track` on the plant instead of the open-loop move: the
    /// design tracked by feedforward + time-varying LQR (`tracked`), the design alone
    /// (`open-loop`) or the time-invariant LQR alone (`lqr-only`), for tf + --settle, under the
    /// options of `sta track` below (the drive's limits are --drive-a-max and --drive-v-max;
    /// --a-max and the other limits are the design's, as in `sta track`).
    #[arg(
        long,
        value_enum,
        value_name = "CONTROLLER",
        conflicts_with_all = ["rtol", "atol", "method", "high_accuracy"]
    )]
    track: Option<Controller>,
    #[command(flatten, next_help_heading = "Tracking (with --track)")]
    trial: TrialArgs,
}

/// The run of `sta track` that `--track` draws.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Controller {
    /// Feedforward + time-varying LQR.
    Tracked,
    /// The design alone.
    OpenLoop,
    /// The time-invariant LQR at the target alone.
    LqrOnly,
}

/// The trial options at their defaults: given without `--track` they would change nothing.
fn default_trial() -> TrialArgs {
    #[derive(clap::Parser)]
    struct Only {
        #[command(flatten)]
        trial: TrialArgs,
    }
    <Only as clap::Parser>::parse_from(["sta"]).trial
}

/// A sampled move to draw: the cart and the state of every link at each instant.
struct Frames {
    t: Vec<f64>,
    cart_x: Vec<f64>,
    q: Vec<Vec<f64>>,
    qd: Vec<Vec<f64>>,
    fell_at: Option<f64>,
}

/// The design simulated open loop on `plant` at `samples` instants of [0, tf] (as `sta simulate`
/// does: the deviation form for an exact design, so that the last frame's Θ is the one
/// `sta simulate` reports).
fn open_loop(
    sim: sta_sim::Simulator,
    designed: &Designed,
    plant: &(dyn Plant + 'static),
    samples: usize,
) -> Result<Frames, CliError> {
    let (outcome, _, trace) = sim.trace(designed.motion(), plant, samples)?;
    let at = |i: usize| -> (Vec<f64>, Vec<f64>) {
        trace
            .links
            .iter()
            .map(|k| (k.theta[i], k.theta_dot[i]))
            .unzip()
    };
    let (q, qd) = (0..trace.t.len()).map(at).unzip();
    Ok(Frames {
        cart_x: trace
            .t
            .iter()
            .map(|&t| designed.motion().cart(t).position)
            .collect(),
        t: trace.t,
        q,
        qd,
        fell_at: outcome.fell_at,
    })
}

/// The closed-loop run of `controller` on `plant` (the run `sta track` reports), at `samples`
/// instants of [0, tf + settle] up to a fall, interpolated linearly between the integrator's
/// steps (at most (tf + settle)/400 apart).
fn tracked(
    options: &TrialArgs,
    ends: &crate::boundary_args::BoundaryArgs,
    controller: Controller,
    motion: Arc<dyn CartMotion>,
    plant: &(dyn Plant + 'static),
    samples: usize,
) -> Result<Frames, CliError> {
    let trial = ends.track_trial(
        options.trial(motion.plant())?.record(true),
        options.theta0_deg.is_some(),
    )?;
    let tracking = options.tracking(motion)?;
    let runs = tracking.runs(plant, &trial).map_err(track_err)?;
    let run = match controller {
        Controller::Tracked => runs.tracked,
        Controller::OpenLoop => runs.open_loop,
        Controller::LqrOnly => runs.lqr_only,
    };
    let span = run.tf + trial.settle_value();
    let times: Vec<f64> = (0..samples)
        .map(|k| span * k as f64 / (samples - 1) as f64)
        .filter(|&t| t <= run.t_end * (1.0 + 1e-12))
        .collect();
    Ok(resample(&run, plant.coordinates(), &times))
}

/// The recorded states of `run` (`(x0, x0', q, q')`, `n` coordinates) at `times` (increasing),
/// linearly interpolated.
fn resample(run: &Run, n: usize, times: &[f64]) -> Frames {
    let s = &run.samples;
    let mut j = 0;
    let mut frames = Frames {
        t: times.to_vec(),
        cart_x: Vec::with_capacity(times.len()),
        q: Vec::with_capacity(times.len()),
        qd: Vec::with_capacity(times.len()),
        fell_at: run.fell_at,
    };
    for &t in times {
        while j + 1 < s.len() && s[j + 1].t < t {
            j += 1;
        }
        let x: Vec<f64> = match (s.get(j), s.get(j + 1)) {
            (Some(a), Some(b)) => {
                let w = if b.t > a.t {
                    ((t - a.t) / (b.t - a.t)).clamp(0.0, 1.0)
                } else {
                    1.0
                };
                a.x.iter().zip(&b.x).map(|(u, v)| u + w * (v - u)).collect()
            }
            (Some(a), None) => a.x.clone(),
            _ => run.state_end.clone(),
        };
        frames.cart_x.push(x[0]);
        frames.q.push(x[2..2 + n].to_vec());
        frames.qd.push(x[2 + n..2 + 2 * n].to_vec());
    }
    frames
}

/// The most frames a GIF or an animated SVG may have, the held ones included, and the most
/// frames of a strip.
const MAX_FRAMES: usize = 3000;

/// The most pixels of a strip of frames (6·10^7: 180 MB of RGB for a PNG).
const MAX_STRIP_PIXELS: u64 = 60_000_000;

/// Checks the size of a strip of `frames` frames of `width` × `height` px in `cols` columns
/// (laid out as `sta_plot::Scene::strip_size` does) against [`MAX_STRIP_PIXELS`].
fn strip_pixels(frames: usize, cols: usize, width: u32, height: u32) -> Result<(), CliError> {
    let cols = cols.clamp(1, frames.max(1));
    let rows = frames.div_ceil(cols);
    let px = u64::from(width) * cols as u64 * u64::from(height) * rows as u64;
    if px > MAX_STRIP_PIXELS {
        return Err(CliError::Usage(format!(
            "invalid strip: {frames} frames of {width} × {height} px in {cols} columns make {px}              pixels, at most {MAX_STRIP_PIXELS} (fewer frames, columns or pixels)"
        )));
    }
    Ok(())
}

/// The kind of picture `--out` asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kind {
    /// An animated GIF.
    Gif,
    /// An SVG: a strip of frames, or animated with `--smil`.
    Svg,
    /// A PNG strip of frames.
    Png,
}

fn kind(path: &Path) -> Result<Kind, CliError> {
    if sink::is_stdout(path) {
        return Ok(Kind::Gif);
    }
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
    {
        Some(e) if e == "gif" => Ok(Kind::Gif),
        Some(e) if e == "svg" => Ok(Kind::Svg),
        Some(e) if e == "png" => Ok(Kind::Png),
        _ => Err(CliError::Usage(format!(
            "invalid out = {}: the file must end in .gif, .svg or .png",
            path.display()
        ))),
    }
}

/// `v` with `decimals` decimals, never `-0.00`, a negative number with the true minus
/// (`sta_plot::ticks::MINUS`: the hyphen is a short raised dash in the embedded font).
pub(crate) fn no_minus_zero(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    match s.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| matches!(c, '0' | '.')) => rest.to_string(),
        Some(rest) => format!("{}{rest}", sta_plot::ticks::MINUS),
        None => s,
    }
}

/// The readout of one frame: the time, the angle of each link (of link 1 and the largest one
/// beyond three links) and Θ of the state `(q, q')` on `plant` ((T3.2), (T7.8)).
fn caption(plant: &dyn Plant, t: f64, q: &[f64], qd: &[f64]) -> String {
    let deg = |v: f64| format!("{}°", no_minus_zero(v.to_degrees(), 2));
    let angles = match q {
        [th] => format!("θ = {}", deg(*th)),
        _ if q.len() <= 3 => q
            .iter()
            .enumerate()
            .map(|(k, &th)| format!("θ{} = {}", k + 1, deg(th)))
            .collect::<Vec<_>>()
            .join("  "),
        _ => {
            let top = q.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            format!("θ1 = {}  max |θi| = {}", deg(q[0]), deg(top))
        }
    };
    let big = match FictitiousAngle::of_plant(plant, q, qd) {
        Some(f) => f.degrees().map_or("out of range".to_string(), |d| {
            format!("{}°", no_minus_zero(d, 3))
        }),
        None => "-".into(),
    };
    format!("t = {t:.2} s   {angles}   Θ = {big}")
}

/// Runs `sta animate`.
pub fn run(args: &AnimateArgs) -> Result<(), CliError> {
    let kind = kind(&args.out)?;
    args.sim.simulator()?;
    if !(16..=4000).contains(&args.width) || !(16..=4000).contains(&args.height) {
        return Err(CliError::Usage(
            "invalid width/height: frames must be 16 to 4000 px".into(),
        ));
    }
    if !(args.fps.is_finite() && args.fps > 0.0 && args.fps <= 100.0) {
        return Err(CliError::Usage(format!(
            "invalid fps = {}: must be in (0, 100]",
            sta_core::number_text(args.fps)
        )));
    }
    if !(args.hold.is_finite() && args.hold >= 0.0) {
        return Err(CliError::Usage(format!(
            "invalid hold = {}: must be a non-negative number of seconds",
            sta_core::number_text(args.hold)
        )));
    }
    if args.track.is_none() && args.trial != default_trial() {
        return Err(CliError::Usage(
            "the options of sta track (--settle, --rate, --noise-deg, --theta0-deg, …) need --track"
                .into(),
        ));
    }
    if let (Some(_), Some(settle)) = (args.track, args.trial.settle) {
        if !(settle.is_finite() && settle >= 0.0) {
            return Err(CliError::Usage(format!(
                "invalid settle = {}: must be a non-negative number of seconds",
                sta_core::number_text(settle)
            )));
        }
    }
    if let Some(d) = args.source.d.and_then(|d| d.axes()) {
        if args.track.is_some() {
            return Err(CliError::Usage(
                "a 2-D move (--d X,Y) does not take --track (sta track drives one axis): \
                 animate the open-loop move"
                    .into(),
            ));
        }
        return crate::animate_crane2d::run(args, kind, d);
    }
    let (src, designed) = args.source.design()?;
    let settle = args.trial.options()?.settle_for(designed.motion().plant());
    let plant_spec = args.sim.plant_spec(&src.plant)?;
    let plant = plant_spec.build()?;
    let tf = src.mv.tf;
    let span = match args.track {
        Some(_) => tf + settle,
        None => tf,
    };
    let (samples, hold_frames) = frame_counts(args, kind, span)?;
    let name = designed.name();
    let hoisting = designed.motion().rope().copied();
    if hoisting.is_some() && args.track.is_some() {
        return Err(CliError::Usage(
            "with hoisting (--l-final), --track is not available: the frames of a tracked run \
             do not draw the rope yet (sta track reports the tracked hoisting crane; animate \
             the open-loop move)"
                .into(),
        ));
    }
    let (who, frames) = match args.track {
        None => (
            name,
            open_loop(
                src.simulator(args.sim.simulator()?)?,
                &designed,
                &*plant,
                samples,
            )?,
        ),
        Some(c) => {
            let who = match c {
                Controller::Tracked => format!("{name} + TVLQR"),
                Controller::OpenLoop => format!("{name}, open loop"),
                Controller::LqrOnly => "LQR only".to_string(),
            };
            let motion: Arc<dyn CartMotion> = Arc::from(designed.into_motion());
            let frames = tracked(&args.trial, &src.choice.ends, c, motion, &*plant, samples)?;
            (who, frames)
        }
    };
    let drawing = plant_spec.drawing()?;
    // a hoisting rope: its length at each frame, the load as far below the hook as the
    // simulated plant's is (`sta_sim::hoist::rope_on`), and Θ for the length of the frame
    let rope: Vec<f64> = match &hoisting {
        Some(r) => {
            let offset = drawing.links[0].length - r.initial();
            frames
                .t
                .iter()
                .map(|&t| r.state(t).position + offset)
                .collect()
        }
        None => Vec::new(),
    };
    let g = plant
        .point_pendulum()
        .map_or(sta_core::STANDARD_GRAVITY, |p| p.g());
    let captions = frames
        .t
        .iter()
        .zip(frames.q.iter().zip(&frames.qd))
        .enumerate()
        .map(|(i, (&t, (q, qd)))| match rope.get(i) {
            Some(&l) => {
                let at = sta_core::Pendulum::new(l)
                    .and_then(|p| p.with_gravity(g))
                    .map(|p| p.with_orientation(sta_core::Orientation::Hanging))?;
                Ok(format!("{}   l = {l:.2} m", caption(&at, t, q, qd)))
            }
            None => Ok(caption(&*plant, t, q, qd)),
        })
        .collect::<Result<Vec<String>, sta_core::CoreError>>()?;
    let designed_for = if plant_spec == src.plant {
        String::new()
    } else {
        format!(" (designed for {})", src.plant.parameters_text())
    };
    let settling = match args.track {
        Some(_) => format!(", settle {} s", figure_text(settle)),
        None => String::new(),
    };
    let limits = src.spec().choice.limits;
    let scene = Scene {
        title: format!(
            "{who}: {}{designed_for}, d = {} m, tf = {} s{settling}",
            plant_text(&plant_spec),
            figure_text(src.mv.d),
            figure_text(tf),
        ),
        cart_x: frames.cart_x,
        angles: frames.q,
        lengths: drawing.links.iter().map(|k| k.length).collect(),
        centres_of_mass: drawing.links.iter().map(|k| k.centre_of_mass).collect(),
        sigma: drawing.sigma,
        captions,
        marks: vec![0.0, src.mv.d],
        rope,
        limits: (limits.x_min, limits.x_max),
        fell_at: frames.fell_at,
        t: frames.t,
    };
    let shown = write(&scene, args, kind, hold_frames)?;
    match frames.fell_at {
        Some(t) if shown < args.frames => {
            Err(
                crate::fall_hint::fell(&src, &args.sim, &*plant, &plant_spec, t).with_fall_note(
                    &format!(
                        "the strip shows {shown} of the {} frames asked for",
                        args.frames
                    ),
                ),
            )
        }
        Some(t) => Err(crate::fall_hint::fell(
            &src,
            &args.sim,
            &*plant,
            &plant_spec,
            t,
        )),
        None => Ok(()),
    }
}

/// The samples to draw and the held final frames of a move of `span` s (`--fps` ×
/// `--duration`, or `--frames` of a strip), each within [`MAX_FRAMES`].
pub(crate) fn frame_counts(
    args: &AnimateArgs,
    kind: Kind,
    span: f64,
) -> Result<(usize, usize), CliError> {
    let playing = args.duration.unwrap_or(span);
    if !(playing.is_finite() && playing > 0.0) {
        return Err(CliError::Usage(format!(
            "invalid duration = {}: must be positive",
            sta_core::number_text(playing)
        )));
    }
    let samples = match kind {
        Kind::Gif => (args.fps * playing).round() as usize + 1,
        Kind::Svg if args.smil => (args.fps * playing).round() as usize + 1,
        Kind::Svg | Kind::Png => args.frames,
    };
    if !(2..=MAX_FRAMES).contains(&samples) {
        return Err(CliError::Usage(format!(
            "invalid frame count {samples}: fps × duration (or --frames) must give 2 to {MAX_FRAMES} frames"
        )));
    }
    // the held frames are drawn (GIF) or written (SMIL) like the others
    let hold_frames = match kind {
        Kind::Gif => (args.hold * args.fps).round(),
        Kind::Svg if args.smil => (args.hold * args.fps).round(),
        Kind::Svg | Kind::Png => 0.0,
    };
    if samples as f64 + hold_frames > MAX_FRAMES as f64 {
        return Err(CliError::Usage(format!(
            "invalid hold = {}: fps × (duration + hold) gives {} frames, at most {MAX_FRAMES}",
            sta_core::number_text(args.hold),
            sta_core::number_text(samples as f64 + hold_frames)
        )));
    }
    let hold_frames = hold_frames as usize;
    if let Kind::Svg | Kind::Png = kind {
        if !args.smil {
            strip_pixels(samples, args.cols, args.width, args.height)?;
        }
    }
    Ok((samples, hold_frames))
}

/// Writes `scene` to `--out` as `kind` asks; returns the frames a strip shows of the ones asked
/// for (`--frames`; all of them for a GIF or an animated SVG).
pub(crate) fn write(
    scene: &impl Animated,
    args: &AnimateArgs,
    kind: Kind,
    hold_frames: usize,
) -> Result<usize, CliError> {
    let strip = match kind {
        Kind::Svg => !args.smil,
        Kind::Png => true,
        Kind::Gif => false,
    };
    let size = (args.width, args.height);
    let to_stdout = sink::is_stdout(&args.out);
    let target = if to_stdout {
        std::env::temp_dir().join(format!("sta-animate-{}.gif", std::process::id()))
    } else {
        args.out.clone()
    };
    match kind {
        Kind::Gif => {
            let settings = AnimationSettings {
                size,
                fps: args.fps,
                hold_frames,
            };
            scene.write_gif(&target, &settings)?;
        }
        Kind::Svg if args.smil => {
            let settings = AnimationSettings {
                size,
                fps: args.fps,
                hold_frames,
            };
            scene.write_svg_smil(&target, &settings)?
        }
        Kind::Svg => scene.write_svg_strip(&target, args.frames, args.cols, size)?,
        Kind::Png => scene.write_png_strip(&target, args.frames, args.cols, size)?,
    }
    if to_stdout {
        let bytes = std::fs::read(&target).map_err(|e| sink::io_err(&target, e));
        std::fs::remove_file(&target).ok();
        sink::write_bytes(&args.out, &bytes?)?;
    }
    Ok(if strip {
        scene.strip_frames_shown(args.frames)
    } else {
        args.frames
    })
}
