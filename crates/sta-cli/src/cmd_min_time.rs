//! `sta min-time`: the shortest move under limits — the least tf for which the chosen design
//! meets every limit on the cart (`docs/theory.md` §4.6) and, with `--theta-final-max`, leaves
//! a final excitation Θ (T3.2) on the exact model no larger than asked. The search is
//! `sta_sweep::min_time`: from the time-optimal bang-bang bound up, bracket, bisect, and check
//! the design at the result and `xtol` below it.

use std::path::PathBuf;

use clap::Args;
use serde_json::{json, Value};
use sta_core::{CartFigures, Move, Orientation};
use sta_design::PlantSpec;
use sta_sweep::{kinematic_lower_bound, min_time, MinTimeSearch, Verdict};

use crate::args::{Format, ModelArgs, MoveArgs, SimArgs};
use crate::cmd_design::{cart_json, cart_rows};
use crate::design::{DesignChoice, Designed};
use crate::error::CliError;
use crate::output::{emit, num, print_json, print_table};

/// Relative slack of the independent limit check (the optimiser works to a check grid; the
/// figures here are measured on another grid).
const CHECK_RTOL: f64 = 1e-6;

/// Arguments of `sta min-time`.
#[derive(Debug, Clone, Args)]
pub struct MinTimeArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Cart displacement d, m.
    #[arg(long, allow_negative_numbers = true)]
    d: f64,
    #[command(flatten)]
    choice: DesignChoice,
    /// Largest final excitation Θ allowed on the exact model, degrees (simulated at every
    /// attempt with the integrator options).
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    theta_final_max: Option<f64>,
    #[command(flatten)]
    sim: SimArgs,
    /// Width of the final bracket, s.
    #[arg(long, default_value = "1e-4", allow_negative_numbers = true)]
    xtol: f64,
    /// Start of the search, s (default: the time-optimal bang-bang bound under --v-max, --a-max
    /// and --j-max, or a tenth of the slowest mode's period 2π/ω without them).
    #[arg(long, allow_negative_numbers = true)]
    tf_min: Option<f64>,
    /// Longest duration tried, s.
    #[arg(long, default_value_t = 1000.0, allow_negative_numbers = true)]
    tf_max: f64,
    /// Ratio between successive durations of the bracketing scan.
    #[arg(long, default_value_t = 1.1, allow_negative_numbers = true)]
    growth: f64,
    /// Also write the design at the least tf to this file (for `--load`; not `-`: the report
    /// is on standard output).
    #[arg(long, value_name = "FILE")]
    save: Option<PathBuf>,
    /// The least tf on the drive's grid: every duration tried is a whole number of samples.
    #[command(flatten)]
    grid: crate::drive_grid::SampleRateArgs,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    format: Format,
}

/// Why a design breaks a limit, or `None` when it meets every limit.
fn broken_limit(choice: &DesignChoice, designed: &Designed) -> Option<String> {
    let f = CartFigures::measure(designed.motion(), CartFigures::DEFAULT_POINTS);
    let over = |v: f64, bound: f64| v > bound * (1.0 + CHECK_RTOL);
    let l = choice.limits();
    let checks = [
        ("peak |v|", f.peak_velocity, l.v_max, "m/s"),
        ("peak |a|", f.peak_acceleration, l.a_max, "m/s^2"),
        ("peak |jerk|", f.peak_jerk, l.j_max, "m/s^3"),
    ];
    for (name, v, bound, unit) in checks {
        if let Some(b) = bound.filter(|&b| over(v, b)) {
            return Some(format!("{name} = {} {unit} > {} {unit}", num(v), num(b)));
        }
    }
    let scale = f.max_position - f.min_position;
    if let Some(x) = l.x_min.filter(|&x| f.min_position < x - CHECK_RTOL * scale) {
        return Some(format!(
            "cart min {} m < x-min {} m",
            num(f.min_position),
            num(x)
        ));
    }
    if let Some(x) = l.x_max.filter(|&x| f.max_position > x + CHECK_RTOL * scale) {
        return Some(format!(
            "cart max {} m > x-max {} m",
            num(f.max_position),
            num(x)
        ));
    }
    if let Some(deg) = l.theta_max_deg {
        // the designed angle of every link: the linear model's coordinate (α/l for one link,
        // limited as |q_i| ≤ sin θ_max), θ_i itself for an exact design
        let bound = match designed {
            Designed::Linear(..) => deg.to_radians().sin(),
            Designed::Exact(_) | Designed::Shooting(_) => deg.to_radians(),
        };
        let motion = designed.motion();
        let tf = motion.duration();
        let n = CartFigures::DEFAULT_POINTS;
        let mut r = vec![[0.0; 3]; motion.plant().coordinates()];
        let mut peak = vec![0.0f64; r.len()];
        for i in 0..n {
            motion.reference(tf * i as f64 / (n - 1) as f64, &mut r);
            for (p, q) in peak.iter_mut().zip(&r) {
                *p = p.max(q[0].abs());
            }
        }
        if let Some(k) = peak.iter().position(|&p| over(p, bound)) {
            let link = if peak.len() > 1 {
                format!(" of link {}", k + 1)
            } else {
                String::new()
            };
            return Some(format!("designed angle{link} exceeds theta-max {deg} deg"));
        }
    }
    None
}

/// Whether a failed design at one tf means "infeasible there" (and not bad input): limits the
/// optimiser cannot meet, or an exact design (Newton for one link, shooting for a chain) that
/// finds no solution at that duration.
fn infeasible_here(e: &CliError) -> bool {
    use sta_design::DesignError as D;
    use sta_exact::ExactError as X;
    use sta_optim::OptimError as O;
    match e {
        // the budget stops the search; it says nothing of this duration
        CliError::Design(d) if d.is_time_budget() => false,
        CliError::Optim(o) | CliError::Design(D::Optim(o)) => matches!(
            o,
            O::Infeasible { .. } | O::LimitNotMet { .. } | O::NoSolution { .. }
        ),
        CliError::Exact(x) | CliError::Design(D::Exact(x)) => !matches!(
            x,
            X::Core(_)
                | X::InvalidInput { .. }
                | X::InvalidName { .. }
                | X::NotEnoughFreedom { .. }
        ),
        CliError::Design(d @ D::Shooting(_)) => !d.is_input_error(),
        _ => false,
    }
}

/// Track limits that no duration can meet: the cart starts at 0 and ends at d, and an
/// inverted pendulum's cart must back up and overshoot (`docs/theory.md` §4.7; for a chain the
/// same argument holds at each mode ω_k, whose final state is the transform of x0'' at ±ω_k,
/// §7.5).
fn provably_infeasible(choice: &DesignChoice, p: &PlantSpec, d: f64) -> Option<String> {
    let (lo, hi) = (d.min(0.0), d.max(0.0));
    let inverted = p.system == Orientation::Inverted;
    if let Some(x) = choice.x_min {
        if x > lo || (inverted && x >= lo && d != 0.0) {
            return Some(format!(
                "x-min = {} m cannot be met at any tf: the cart starts at 0 and ends at d{}",
                sta_core::number_text(x),
                if inverted {
                    ", and an inverted pendulum's cart must first move against the direction of travel (docs/theory.md §4.7)"
                } else {
                    ""
                }
            ));
        }
    }
    if let Some(x) = choice.x_max {
        if x < hi || (inverted && x <= hi && d != 0.0) {
            return Some(format!(
                "x-max = {} m cannot be met at any tf: the cart starts at 0 and ends at d{}",
                sta_core::number_text(x),
                if inverted {
                    ", and an inverted pendulum's cart must overshoot the target (docs/theory.md §4.7)"
                } else {
                    ""
                }
            ));
        }
    }
    None
}

/// Runs `sta min-time`.
pub fn run(args: &MinTimeArgs) -> Result<(), CliError> {
    let spec = args.model.spec()?;
    crate::source::refuse_save_to_stdout(args.save.as_deref(), "min-time")?;
    args.grid.round_tf(1.0)?;
    args.sim.simulator()?;
    let plant = args.sim.plant_spec(&spec)?.build()?;
    Move::new(args.d, 1.0)?;
    if args.d == 0.0 {
        return Err(CliError::Usage(
            "invalid d = 0: there is no move to time".into(),
        ));
    }
    if let Some(t) = args.theta_final_max {
        if !(t.is_finite() && t > 0.0) {
            return Err(CliError::Usage(format!(
                "invalid theta-final-max = {}: must be a positive number of degrees",
                sta_core::number_text(t)
            )));
        }
    }
    let l = args.choice.limits();
    let has_limit = l != sta_optim::Limits::none() || args.theta_final_max.is_some();
    if !has_limit {
        return Err(CliError::Usage(
            "min-time needs a limit (--v-max, --a-max, --j-max, --x-min, --x-max, --theta-max or --theta-final-max): without one every tf > 0 has a design".into(),
        ));
    }
    // the design choice must make sense at all (names, robust room, limit domains)
    let designer = args.choice.sweep_design(&spec)?;
    // Θ on the exact model as `sta simulate` measures it (the deviation form for an exact
    // design)
    let sim = args.sim.simulator()?;
    if let Some(why) = provably_infeasible(&args.choice, &spec, args.d) {
        return Err(CliError::Usage(why));
    }
    let bound = kinematic_lower_bound(args.d, l.v_max, l.a_max, l.j_max);
    let (tf_lower, lower_kind) = match (args.tf_min, bound) {
        (Some(t), _) => (t, "--tf-min"),
        (None, Some(b)) => (b, "time-optimal bang-bang profile under the limits"),
        (None, None) => (
            0.1 * std::f64::consts::TAU / crate::args::slowest_omega(&spec)?,
            if spec.links() == 1 {
                "a tenth of the period 2π/ω"
            } else {
                "a tenth of the slowest mode's period 2π/ω1"
            },
        ),
    };
    let mut search = MinTimeSearch::new(tf_lower, args.tf_max);
    search.xtol = args.xtol;
    search.growth = args.growth;
    let feasible = |tf: f64| -> Result<Verdict, CliError> {
        let tf = args.grid.round_tf(tf)?;
        let designed = match designer
            .design(&spec, Move::new(args.d, tf)?)
            .map_err(CliError::from)
        {
            Ok(d) => d,
            Err(e) if infeasible_here(&e) => return Ok(Verdict::Infeasible(e.to_string())),
            Err(e) => return Err(e),
        };
        if let Some(why) = broken_limit(&args.choice, &designed) {
            return Ok(Verdict::Infeasible(why));
        }
        if let Some(max) = args.theta_final_max {
            let out = sim.simulate(designed.motion(), &*plant)?;
            if let Some(t) = out.fell_at {
                return Ok(Verdict::Infeasible(format!(
                    "the plant falls at t = {} s",
                    num(t)
                )));
            }
            match out.fictitious_angle_deg() {
                Some(theta) if theta <= max => {}
                Some(theta) => {
                    return Ok(Verdict::Infeasible(format!(
                        "final excitation {} deg > {} deg",
                        num(theta),
                        num(max)
                    )))
                }
                None => return Ok(Verdict::Infeasible("final excitation out of range".into())),
            }
        }
        Ok(Verdict::Feasible)
    };
    let mut found = min_time(&search, feasible)?;
    // the verdicts were those of the rounded durations
    found.tf = args.grid.round_tf(found.tf)?;
    found.tf_below = args.grid.round_tf(found.tf_below)?;
    let mv = MoveArgs {
        d: args.d,
        tf: found.tf,
    };
    let resolved = crate::source::Resolved {
        plant: spec.clone(),
        mv: mv.clone(),
        choice: args.choice.clone(),
    };
    let designed = resolved.design()?;
    if let Some(path) = &args.save {
        crate::source::save(path, &resolved, &designed)?;
    }
    let figures = CartFigures::measure(designed.motion(), CartFigures::DEFAULT_POINTS);
    let theta = match args.theta_final_max {
        Some(_) => sim
            .simulate(designed.motion(), &*plant)?
            .fictitious_angle_deg(),
        None => None,
    };
    let mut params = crate::cmd_design::params(&spec, &mv, &args.choice);
    if let Some(o) = params.as_object_mut() {
        o.remove("tf");
        o.insert("theta_final_max_deg".into(), json!(args.theta_final_max));
        o.insert("xtol".into(), json!(search.xtol));
        o.insert("tf_max".into(), json!(search.tf_max));
        o.insert("growth".into(), json!(search.growth));
    }
    match args.format {
        Format::Json | Format::Csv => {
            let mut v = json!({
                "tf_s": found.tf,
                "tf_below_s": found.tf_below,
                "below_reason": found.below_reason,
                "lower_bound_s": tf_lower,
                "lower_bound": lower_kind,
                "attempts": found.attempts.len(),
                "design": designed.name(),
                "fictitious_angle_deg": theta,
                "params": params,
            });
            if let (Some(o), Some(c)) = (v.as_object_mut(), cart_json(&figures).as_object()) {
                o.extend(c.clone());
            }
            if args.format == Format::Csv {
                return print_csv(&v);
            }
            print_json(&v)
        }
        Format::Table => {
            emit(&format!(
                "min-time {}: {}{}, g = {} m/s^2, d = {} m; {}\n",
                designed.name(),
                crate::cmd_design::plant_text(&spec),
                crate::cmd_design::masses_text(&spec),
                spec.g,
                args.d,
                describe_limits(&args.choice, args.theta_final_max)
            ))?;
            let mut rows: Vec<(String, String, &str)> = vec![
                (
                    "least tf".into(),
                    format!("{:.6}", found.tf),
                    "s (feasible)",
                ),
                (
                    "tf - xtol".into(),
                    format!("{:.6}", found.tf_below),
                    "s (infeasible)",
                ),
                ("  because".into(), found.below_reason.clone(), ""),
                (
                    "search from".into(),
                    format!("{} s ({lower_kind})", num(tf_lower)),
                    "",
                ),
                (
                    "design attempts".into(),
                    found.attempts.len().to_string(),
                    "",
                ),
            ];
            if let Some(t) = theta {
                rows.push(("fictitious angle".into(), num(t), "deg"));
            }
            print_table("result", &rows)?;
            print_table("cart at the least tf", &cart_rows(&figures))
        }
    }
}

fn describe_limits(choice: &DesignChoice, theta_final: Option<f64>) -> String {
    let l = choice.limits();
    let mut parts = Vec::new();
    let mut add = |name: &str, v: Option<f64>, unit: &str| {
        if let Some(v) = v {
            parts.push(format!("{name} = {v} {unit}"));
        }
    };
    add("v-max", l.v_max, "m/s");
    add("a-max", l.a_max, "m/s^2");
    add("j-max", l.j_max, "m/s^3");
    add("x-min", l.x_min, "m");
    add("x-max", l.x_max, "m");
    add("theta-max", l.theta_max_deg, "deg");
    add("theta-final-max", theta_final, "deg");
    format!("limits {}", parts.join(", "))
}

fn print_csv(v: &Value) -> Result<(), CliError> {
    let keys = [
        "tf_s",
        "tf_below_s",
        "lower_bound_s",
        "attempts",
        "fictitious_angle_deg",
        "peak_velocity_m_s",
        "peak_acceleration_m_s2",
        "peak_jerk_m_s3",
        "cart_min_m",
        "cart_max_m",
    ];
    let mut text = keys.join(",");
    text.push('\n');
    let cells: Vec<String> = keys
        .iter()
        .map(|k| match &v[*k] {
            Value::Null => String::new(),
            x => x.to_string(),
        })
        .collect();
    text.push_str(&cells.join(","));
    text.push('\n');
    crate::sink::write_text(&PathBuf::from("-"), &text)
}
