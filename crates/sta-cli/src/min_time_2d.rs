//! `sta min-time --d X,Y`: the least tf for which the 2-D move's design (`docs/theory.md`
//! §11.2: the linear design per axis (T11.34), or the exact design by shooting (T11.38)–(T11.40)
//! with `--ansatz exact`) meets the limits per axis (`--a-max 0.5,0.3`, `--v-max`, `--j-max`),
//! on the trolley's vector (`--a-max-norm`, …, split along the line by (T11.41)) and, with
//! `--theta-final-max`, Θ (T11.36) on the spherical pendulum. The search is the planar one,
//! `sta_sweep::min_time`, its floor the larger of the per-axis time-optimal bang-bang bounds
//! (T4.12) (each axis under its own limit and the magnitude's, which bounds every component:
//! (T11.42)).
//!
//! Each attempt's limits are checked on the design's own samples, independently of the way
//! the design met them.

use serde::Serialize;
use sta_core::{CartFigures, Deadline};
use sta_sweep::{kinematic_lower_bound, min_time, MinTime, MinTimeSearch, Verdict};

use crate::args::Format;
use crate::cmd_crane2d::{peak_rows, MagnitudePeaks, Move2d};
use crate::cmd_min_time::MinTimeArgs;
use crate::error::CliError;
use crate::min_time_verdict::{excitation_broken, infeasible_here, CHECK_RTOL};
use crate::output::{emit, num, print_json, print_table};

/// What the lower bound is, in reports.
const BOUND: &str = "the larger of the per-axis time-optimal bang-bang bounds";

/// The limits of one axis, `[v, a, j]` (m/s, m/s², m/s³): its own, the magnitude's bounding
/// every component.
fn axis_limits(args: &MinTimeArgs, axis: usize) -> Result<[Option<f64>; 3], CliError> {
    let c = &args.choice;
    let m = c.crane2d.magnitude()?;
    let own = [c.v_max, c.a_max, c.j_max].map(|l| l.map(|l| l.axis(axis)));
    let both = |a: Option<f64>, b: Option<f64>| match (a, b) {
        (Some(a), Some(b)) => Some(a.min(b)),
        (a, b) => a.or(b),
    };
    Ok([
        both(own[0], m.v_max),
        both(own[1], m.a_max),
        both(own[2], m.j_max),
    ])
}

/// Why the trolley of a design breaks a limit, or `None` when it meets every one: each axis's
/// peaks against its own limits and the vector's against the magnitude limits, sampled on
/// [`CartFigures::DEFAULT_POINTS`] instants.
fn broken(args: &MinTimeArgs, trolley: &sta_design::crane2d::Trolley2d) -> Option<String> {
    let c = &args.choice;
    let over = |v: f64, bound: f64| v > bound * (1.0 + CHECK_RTOL);
    for (axis, name, motion) in [(0, "x", &trolley.x), (1, "y", &trolley.y)] {
        let f = CartFigures::measure(motion.as_ref(), CartFigures::DEFAULT_POINTS);
        let checks = [
            ("|v|", f.peak_velocity, c.v_max, "m/s"),
            ("|a|", f.peak_acceleration, c.a_max, "m/s^2"),
            ("|jerk|", f.peak_jerk, c.j_max, "m/s^3"),
        ];
        for (what, v, limit, unit) in checks {
            if let Some(b) = limit.map(|l| l.axis(axis)).filter(|&b| over(v, b)) {
                return Some(format!(
                    "peak {what} along {name} = {} {unit} > {} {unit}",
                    num(v),
                    num(b)
                ));
            }
        }
        if axis == 0 {
            let scale = f.max_position - f.min_position;
            if let Some(x) = c.x_min.filter(|&x| f.min_position < x - CHECK_RTOL * scale) {
                return Some(format!(
                    "trolley min x {} m < x-min {} m",
                    num(f.min_position),
                    num(x)
                ));
            }
            if let Some(x) = c.x_max.filter(|&x| f.max_position > x + CHECK_RTOL * scale) {
                return Some(format!(
                    "trolley max x {} m > x-max {} m",
                    num(f.max_position),
                    num(x)
                ));
            }
        }
    }
    let peaks = trolley.peak_magnitudes(CartFigures::DEFAULT_POINTS);
    let m = &c.crane2d;
    let norms = [
        ("speed", m.v_max_norm, "m/s"),
        ("acceleration", m.a_max_norm, "m/s^2"),
        ("jerk", m.j_max_norm, "m/s^3"),
    ];
    for ((what, limit, unit), v) in norms.into_iter().zip(peaks) {
        if let Some(b) = limit.filter(|&b| over(v, b)) {
            return Some(format!(
                "peak {what} magnitude = {} {unit} > {} {unit}",
                num(v),
                num(b)
            ));
        }
    }
    None
}

/// The peaks of one axis, in the report.
#[derive(Debug, Clone, Copy, Serialize)]
struct AxisPeaks {
    /// Peak |x0'|, m/s.
    velocity_m_s: f64,
    /// Peak |x0''|, m/s².
    acceleration_m_s2: f64,
    /// Peak |x0'''|, m/s³.
    jerk_m_s3: f64,
}

/// The inputs of a 2-D search.
#[derive(Debug, Clone, Serialize)]
struct Params2d {
    /// Rope length, m.
    rope_length_m: f64,
    /// Gravity, m/s².
    g: f64,
    /// `[d_x, d_y]`, m.
    d: [f64; 2],
    /// Each axis's limits `[v, a, j]` as searched (its own and the magnitude's), SI.
    axis_limits: [[Option<f64>; 3]; 2],
    /// The limits on the trolley's vector `[v, a, j]`, SI.
    magnitude_limits: [Option<f64>; 3],
    /// The tolerance on Θ after the move, deg.
    theta_final_max_deg: Option<f64>,
    /// The bisection's tolerance on tf, s.
    xtol: f64,
    /// The longest duration tried, s.
    tf_max: f64,
    /// The factor between durations tried before bisecting.
    growth: f64,
}

/// What the 2-D search reports (`--format json`; `--format csv` is its scalar figures).
#[derive(Debug, Clone, Serialize)]
struct Report2d {
    /// The least duration with a feasible design, s.
    tf_s: f64,
    /// The duration below it found infeasible, s.
    tf_below_s: f64,
    /// Why the design there is infeasible.
    below_reason: String,
    /// [`BOUND`], s: no move meeting the limits is faster; `null` without a kinematic limit.
    lower_bound_s: Option<f64>,
    /// Each axis's time-optimal bang-bang bound (T4.12), s.
    lower_bound_axes_s: [Option<f64>; 2],
    /// `tf_s / lower_bound_s − 1`.
    #[serde(skip_serializing_if = "Option::is_none")]
    gap_to_lower_bound: Option<f64>,
    /// Where the search started, s.
    search_from_s: f64,
    /// Why there.
    search_from: &'static str,
    /// Designs attempted.
    attempts: usize,
    /// `linear` (per axis) or `exact` (shooting).
    design: &'static str,
    /// Each axis's motion label.
    ansatz: [String; 2],
    /// The x axis's peaks at the least tf.
    peaks_x: AxisPeaks,
    /// The y axis's peaks at the least tf.
    peaks_y: AxisPeaks,
    /// The trolley's vector's peaks at the least tf.
    magnitude: MagnitudePeaks,
    /// Θ after the move on the exact model (on the true plant with --plant-*), deg.
    fictitious_angle_deg: Option<f64>,
    /// The inputs.
    params: Params2d,
}

/// The options of the planar search that a 2-D one cannot honour, refused by name.
fn refuse(args: &MinTimeArgs) -> Result<(), CliError> {
    crate::cmd_crane2d::refuse_sim(&args.sim)?;
    let refused = [
        (
            args.save.is_some(),
            "--save (a design file holds a planar design)",
        ),
        (
            args.basis_rtol != sta_sweep::DEFAULT_BASIS_RTOL,
            "--basis-rtol (the 2-D search keeps the given basis: it climbs none)",
        ),
    ];
    match refused.iter().find(|(on, _)| *on) {
        Some((_, flag)) => Err(CliError::Usage(format!(
            "min-time of a 2-D move (--d X,Y) does not take {flag}"
        ))),
        None => Ok(()),
    }
}

/// Runs `sta min-time --d X,Y`.
pub fn run(args: &MinTimeArgs, d: [f64; 2]) -> Result<(), CliError> {
    refuse(args)?;
    args.grid.round_tf(1.0)?;
    args.sim.simulator()?;
    if let Some(t) = args.theta_final_max {
        crate::exact_check::validate_tolerance(t)?;
    }
    if !d.iter().all(|v| v.is_finite()) || d == [0.0; 2] {
        return Err(CliError::Usage(format!(
            "invalid d = {}, {}: a 2-D move to time has a finite length above 0",
            sta_core::number_text(d[0]),
            sta_core::number_text(d[1])
        )));
    }
    let spec = args.model.spec()?;
    let limits = [axis_limits(args, 0)?, axis_limits(args, 1)?];
    if limits.iter().flatten().all(Option::is_none)
        && args.choice.x_min.is_none()
        && args.choice.x_max.is_none()
        && args.theta_final_max.is_none()
    {
        return Err(CliError::Usage(
            "min-time needs a limit (--v-max, --a-max, --j-max, one per axis or one for both, \
             --v-max-norm, --a-max-norm, --j-max-norm, --x-min, --x-max or --theta-final-max): \
             without one every tf > 0 has a design"
                .into(),
        ));
    }
    // the search's budget is --max-seconds; each design's is the 2-D move's own
    let deadline = Deadline::after(args.choice.max_seconds)?;
    let choice = crate::design::DesignChoice {
        max_seconds: crate::design::DEFAULT_MAX_SECONDS,
        ..args.choice.clone()
    };
    // the options are checked once, on a duration the limits do not enter
    Move2d::new(&args.model, d, 1.0, &choice)?.on_plant(&args.sim.plant_spec(&spec)?)?;
    let bounds = [0, 1].map(|k| {
        let [v, a, j] = limits[k];
        kinematic_lower_bound(d[k], v, a, j)
    });
    let bound = bounds.iter().flatten().copied().reduce(f64::max);
    if let Some(b) = bound.filter(|&b| b >= args.tf_max) {
        return Err(CliError::Usage(format!(
            "no 2-D move under these limits is shorter than {} s ({BOUND}), which is beyond \
             --tf-max = {} s: raise --tf-max or relax the limits",
            num(b),
            sta_core::number_text(args.tf_max)
        )));
    }
    let (tf_lower, search_from, floor) = match (args.tf_min, bound) {
        (Some(t), _) => (t, "--tf-min", Some("--tf-min")),
        (None, Some(b)) => (b, BOUND, Some("the time-optimal bang-bang bound")),
        (None, None) => (
            0.1 * std::f64::consts::TAU / crate::args::slowest_omega(&spec)?,
            "a tenth of the period 2π/ω",
            None,
        ),
    };
    let mut search = MinTimeSearch::new(tf_lower, args.tf_max);
    if let Some(what) = floor {
        search = search.with_floor(what);
    }
    search.xtol = args.xtol;
    search.growth = args.growth;
    let sim = args.sim.simulator()?;
    let settings = *sim.settings();
    let truth = args.sim.plant_spec(&spec)?;
    let attempt =
        |tf: f64| -> Result<(Move2d, Result<sta_design::crane2d::Trolley2d, String>), CliError> {
            let tf = args.grid.round_tf(tf)?;
            let mv = Move2d::new(&args.model, d, tf, &choice)?.on_plant(&truth)?;
            let designed = match mv.design(&settings) {
                Ok((trolley, _)) => Ok(trolley),
                Err(e) if infeasible_here(&e) => Err(e.to_string()),
                Err(e) => return Err(e),
            };
            Ok((mv, designed))
        };
    let feasible = |tf: f64| -> Result<Verdict, CliError> {
        if deadline.expired() {
            return Err(CliError::Numerical(format!(
                "the search ran out of its time budget (--max-seconds {} s) before a verified \
                 bracket",
                num(args.choice.max_seconds)
            )));
        }
        let (mv, trolley) = match attempt(tf)? {
            (_, Err(why)) => return Ok(Verdict::Infeasible(why)),
            (mv, Ok(t)) => (mv, t),
        };
        if let Some(why) = broken(args, &trolley) {
            return Ok(Verdict::Infeasible(why));
        }
        if let Some(max) = args.theta_final_max {
            let out = mv.simulated(&trolley, &settings)?;
            if let Some(t) = out.fell_at {
                return Ok(Verdict::Infeasible(format!(
                    "the load falls at t = {} s",
                    num(t)
                )));
            }
            if let Some(why) = excitation_broken(out.fictitious_angle_deg(), max) {
                return Ok(Verdict::Infeasible(why));
            }
        }
        Ok(Verdict::Feasible)
    };
    let mut found: MinTime = min_time(&search, feasible)?;
    found.tf = args.grid.round_tf(found.tf)?;
    found.tf_below = args.grid.round_tf(found.tf_below)?;
    let (mv, trolley) = match attempt(found.tf)? {
        (mv, Ok(t)) => (mv, t),
        (_, Err(why)) => {
            return Err(CliError::Numerical(format!(
                "the design at the least tf found failed on a second attempt: {why}"
            )))
        }
    };
    let out = mv.simulated(&trolley, &settings)?;
    let peaks = |m: &dyn sta_core::CartMotion| {
        let f = CartFigures::measure(m, CartFigures::DEFAULT_POINTS);
        AxisPeaks {
            velocity_m_s: f.peak_velocity,
            acceleration_m_s2: f.peak_acceleration,
            jerk_m_s3: f.peak_jerk,
        }
    };
    let [v, a, j] = trolley.peak_magnitudes(CartFigures::DEFAULT_POINTS);
    let pendulum = mv.pendulum()?;
    let m = args.choice.crane2d.magnitude()?;
    let report = Report2d {
        tf_s: found.tf,
        tf_below_s: found.tf_below,
        below_reason: found.below_reason.clone(),
        lower_bound_s: bound,
        lower_bound_axes_s: bounds,
        gap_to_lower_bound: bound.map(|b| found.tf / b - 1.0),
        search_from_s: tf_lower,
        search_from,
        attempts: found.attempts.len(),
        design: if mv.is_exact() { "exact" } else { "linear" },
        ansatz: [trolley.x.label(), trolley.y.label()],
        peaks_x: peaks(trolley.x.as_ref()),
        peaks_y: peaks(trolley.y.as_ref()),
        magnitude: MagnitudePeaks {
            velocity_m_s: v,
            acceleration_m_s2: a,
            jerk_m_s3: j,
        },
        fictitious_angle_deg: out.fictitious_angle_deg(),
        params: Params2d {
            rope_length_m: pendulum.l(),
            g: pendulum.g(),
            d,
            axis_limits: limits,
            magnitude_limits: [m.v_max, m.a_max, m.j_max],
            theta_final_max_deg: args.theta_final_max,
            xtol: search.xtol,
            tf_max: search.tf_max,
            growth: search.growth,
        },
    };
    let all = [
        v,
        a,
        j,
        report.peaks_x.acceleration_m_s2,
        report.peaks_y.acceleration_m_s2,
    ];
    if !all.iter().all(|x| x.is_finite()) {
        return Err(CliError::Numerical(
            "the 2-D move's figures at the least tf are not finite".into(),
        ));
    }
    match args.format {
        Format::Json => print_json(&crate::output::to_json(&report)?),
        Format::Csv => csv(&report),
        Format::Table => table(&report),
    }
}

fn csv(r: &Report2d) -> Result<(), CliError> {
    let o = |v: Option<f64>| v.map(|v| format!("{v:e}")).unwrap_or_default();
    emit(&format!(
        "tf_s,tf_below_s,lower_bound_s,lower_bound_x_s,lower_bound_y_s,attempts,\
         fictitious_angle_deg,peak_a_x,peak_a_y,peak_v_norm,peak_a_norm,peak_j_norm\n\
         {:e},{:e},{},{},{},{},{},{:e},{:e},{:e},{:e},{:e}\n",
        r.tf_s,
        r.tf_below_s,
        o(r.lower_bound_s),
        o(r.lower_bound_axes_s[0]),
        o(r.lower_bound_axes_s[1]),
        r.attempts,
        o(r.fictitious_angle_deg),
        r.peaks_x.acceleration_m_s2,
        r.peaks_y.acceleration_m_s2,
        r.magnitude.velocity_m_s,
        r.magnitude.acceleration_m_s2,
        r.magnitude.jerk_m_s3,
    ))
}

fn table(r: &Report2d) -> Result<(), CliError> {
    let p = &r.params;
    emit(&format!(
        "min-time {} 2-D ({}, {}): l = {} m, g = {} m/s^2, d = ({}, {}) m\n",
        r.design,
        r.ansatz[0],
        r.ansatz[1],
        num(p.rope_length_m),
        num(p.g),
        num(p.d[0]),
        num(p.d[1])
    ))?;
    let row = |k: &str, v: String, u: &'static str| (k.to_string(), v, u);
    let mut rows = vec![
        row("least tf", format!("{:.6}", r.tf_s), "s (feasible)"),
        row(
            if r.tf_below_s < r.tf_s - 0.5 * p.xtol {
                "tf - xtol"
            } else {
                "floor"
            },
            format!("{:.6}", r.tf_below_s),
            "s (infeasible)",
        ),
        row("  because", r.below_reason.clone(), ""),
    ];
    let axis = |b: Option<f64>| b.map_or("-".to_string(), num);
    if let (Some(b), Some(gap)) = (r.lower_bound_s, r.gap_to_lower_bound) {
        rows.push(row(
            "lower bound",
            format!(
                "{} s ({BOUND}: x {} s, y {} s); least tf {} % above it",
                num(b),
                axis(r.lower_bound_axes_s[0]),
                axis(r.lower_bound_axes_s[1]),
                num(100.0 * gap)
            ),
            "",
        ));
    }
    rows.push(row(
        "search from",
        format!("{} s ({})", num(r.search_from_s), r.search_from),
        "",
    ));
    rows.push(row("design attempts", r.attempts.to_string(), ""));
    print_table("result", &rows)?;
    let peaks = |a: &AxisPeaks| [a.velocity_m_s, a.acceleration_m_s2, a.jerk_m_s3];
    let mut rows = peak_rows(peaks(&r.peaks_x), peaks(&r.peaks_y), &r.magnitude);
    rows.push(row(
        "final excitation Θ (exact)",
        r.fictitious_angle_deg.map_or("out of range".into(), num),
        "deg",
    ));
    print_table(
        "trolley at the least tf: peak speed, acceleration, jerk",
        &rows,
    )
}
