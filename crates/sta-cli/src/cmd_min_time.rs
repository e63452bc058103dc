//! `sta min-time`: the shortest move under limits — the least tf for which the chosen design
//! meets every limit on the cart (`docs/theory.md` §4.6) and, with `--theta-final-max`, leaves
//! a final excitation Θ (T3.2) on the exact model no larger than asked. The search is
//! `sta_sweep::min_time`: from the time-optimal bang-bang bound up, bracket, bisect, and check
//! the design at the result and `xtol` below it. A 2-D move (`--d X,Y`) is searched by
//! `min_time_2d.rs` with the same search.

use std::path::PathBuf;

use clap::Args;
use serde::Serialize;
use serde_json::Value;
use sta_core::{CartFigures, Move};
use sta_design::PlantSpec;
use sta_sweep::{kinematic_lower_bound, min_time, MinTime, MinTimeError, MinTimeSearch, Verdict};

use crate::args::{Format, ModelArgs, MoveArgs, SimArgs};
use crate::cmd_design::cart_rows;
use crate::design::DesignChoice;
use crate::error::CliError;
use crate::min_time_verdict::{
    broken_limit, excitation_broken, infeasible_here, no_solution_advice, provably_infeasible,
};
use crate::output::{emit, num, print_json, print_table};

/// Arguments of `sta min-time`.
#[derive(Debug, Clone, Args)]
pub struct MinTimeArgs {
    #[command(flatten)]
    pub(crate) model: ModelArgs,
    /// Cart displacement d, m; `X,Y` is a 2-D move of the trolley in x and y
    /// (`docs/theory.md` §11.2, `min_time_2d.rs`).
    #[arg(long, value_name = "D", allow_negative_numbers = true, value_parser = crate::crane2d_args::parse_axes)]
    pub(crate) d: crate::crane2d_args::AxisPair,
    #[command(flatten)]
    pub(crate) choice: DesignChoice,
    /// Largest final excitation Θ allowed on the exact model, degrees (simulated at every
    /// attempt with the integrator options, on the true plant too with --plant-*). Without it
    /// the answer is still checked on the exact model and a Θ above 1 degree is reported in a
    /// warning line naming what holds instead.
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    pub(crate) theta_final_max: Option<f64>,
    #[command(flatten)]
    pub(crate) sim: SimArgs,
    /// Width of the final bracket, s.
    #[arg(long, default_value = "1e-4", allow_negative_numbers = true)]
    pub(crate) xtol: f64,
    /// Start of the search, s, and the least duration it may answer (default: the
    /// time-optimal bang-bang bound under --v-max, --a-max and --j-max; without them a tenth of
    /// the slowest mode's period 2π/ω, from which the search steps down while a design is
    /// feasible there).
    #[arg(long, allow_negative_numbers = true)]
    pub(crate) tf_min: Option<f64>,
    /// Longest duration tried, s.
    #[arg(long, default_value_t = 1000.0, allow_negative_numbers = true)]
    pub(crate) tf_max: f64,
    /// Ratio between successive durations of the bracketing scan.
    #[arg(long, default_value_t = 1.1, allow_negative_numbers = true)]
    pub(crate) growth: f64,
    /// Search only the given basis. By default the least tf is converged over the basis: after
    /// the given one, Bernstein bases of growing size (×1.5 a step, up to bernstein:60, each
    /// containing the smaller) until the least tf changes by less than --basis-rtol.
    #[arg(long)]
    pub(crate) fixed_basis: bool,
    /// Relative change of the least tf between two bases below which the basis is converged.
    #[arg(long, default_value_t = sta_sweep::DEFAULT_BASIS_RTOL, allow_negative_numbers = true)]
    pub(crate) basis_rtol: f64,
    /// Leave the jerk unlimited when --a-max is given without --j-max. By default (but for the
    /// exact designs, which take no jerk limit) the jerk is limited to 20 a-max / T, T the bang-bang bound under --v-max and --a-max (the
    /// acceleration may ramp in a twentieth of the shortest move): without it the least tf
    /// only approaches a bang-bang acceleration as the basis grows, with a jerk growing
    /// without bound.
    #[arg(long)]
    pub(crate) free_jerk: bool,
    /// Also write the design at the least tf to this file (for `--load`; not `-`: the report
    /// is on standard output).
    #[arg(long, value_name = "FILE")]
    pub(crate) save: Option<PathBuf>,
    /// The least tf on the drive's grid: every duration tried is a whole number of samples.
    #[command(flatten)]
    pub(crate) grid: crate::drive_grid::SampleRateArgs,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub(crate) format: Format,
}

/// Runs `sta min-time`.
pub fn run(args: &MinTimeArgs) -> Result<(), CliError> {
    if let Some(d) = args.d.axes() {
        return crate::min_time_2d::run(args, d);
    }
    let spec = args.model.spec()?;
    crate::source::refuse_save_to_stdout(args.save.as_deref(), "min-time")?;
    args.grid.round_tf(1.0)?;
    args.sim.simulator()?;
    let plant = args.sim.plant_spec(&spec)?.build()?;
    Move::new(args.d.x, 1.0)?;
    if args.d.x == 0.0 {
        return Err(CliError::Usage(
            "invalid d = 0: there is no move to time".into(),
        ));
    }
    if let Some(t) = args.theta_final_max {
        crate::exact_check::validate_tolerance(t)?;
    }
    if !(args.basis_rtol.is_finite() && args.basis_rtol > 0.0 && args.basis_rtol < 1.0) {
        return Err(CliError::Usage(format!(
            "invalid basis-rtol = {}: must be in (0, 1)",
            sta_core::number_text(args.basis_rtol)
        )));
    }
    let given = args.choice.limits();
    // a hoisting move (--l-final): its design is unique, so no default jerk limit and no
    // larger basis; the hoist's own limits bound tf too
    let hoisting = args.choice.choice().for_plant(&spec).hoist.is_some();
    let hoist_limit = hoisting
        && (args.choice.hoist.hoist_v_max.is_some() || args.choice.hoist.hoist_a_max.is_some());
    let has_limit =
        given != sta_optim::Limits::none() || args.theta_final_max.is_some() || hoist_limit;
    if !has_limit {
        return Err(CliError::Usage(
            "min-time needs a limit (--v-max, --a-max, --j-max, --x-min, --x-max, --theta-max or --theta-final-max; with --l-final also --hoist-v-max or --hoist-a-max): without one every tf > 0 has a design".into(),
        ));
    }
    // the design choice must make sense at all (names, robust room, limit domains)
    args.choice.sweep_design(&spec)?;
    // one time budget for the whole search, over every basis tried
    let deadline = sta_core::Deadline::after(args.choice.max_seconds)?;
    let mut base_choice = args.choice.clone();
    let default_jerk = default_jerk(args, &given).filter(|_| !hoisting);
    if default_jerk.is_some() {
        base_choice.j_max = default_jerk.map(crate::crane2d_args::AxisPair::planar);
    }
    let l = base_choice.limits();
    // Θ on the exact model as `sta simulate` measures it (the deviation form for an exact
    // design)
    let sim = args
        .choice
        .ends
        .simulator(args.sim.simulator()?, args.d.x)?;
    // a cart that starts moving or elsewhere, or arrives moving, is not bound by the
    // rest-to-rest bang-bang bound nor by the rest-to-rest track rules: the search starts from
    // the period's guess and each tf is judged by its design alone
    let rest_to_rest = !args.choice.ends.moves_cart();
    if let Some(why) = provably_infeasible(&args.choice, &spec, args.d.x).filter(|_| rest_to_rest) {
        return Err(CliError::Usage(why));
    }
    let bound = kinematic_lower_bound(args.d.x, l.v_max, l.a_max, l.j_max).filter(|_| rest_to_rest);
    // the limits as given name the cause; the default jerk limit only adds to it
    let given_bound = kinematic_lower_bound(args.d.x, given.v_max, given.a_max, given.j_max)
        .filter(|_| rest_to_rest);
    for (b, choice, extra) in [
        (given_bound, &args.choice, ""),
        (
            bound,
            &base_choice,
            " (with the default jerk limit; --free-jerk lifts it)",
        ),
    ] {
        if let Some(b) = b.filter(|&b| b >= args.tf_max) {
            return Err(CliError::Usage(format!(
                "no move of d = {} m under {}{extra} is shorter than {} s, the time-optimal \
                 bang-bang bound (docs/theory.md (T4.12)), which is beyond --tf-max = {} s: \
                 raise --tf-max or relax the limits",
                sta_core::number_text(args.d.x),
                describe_limits(choice, None, None).trim_start_matches("limits "),
                num(b),
                sta_core::number_text(args.tf_max)
            )));
        }
    }
    let (tf_lower, start_kind, floor) = match (args.tf_min, bound) {
        (Some(t), _) => (t, "--tf-min", Some("--tf-min")),
        (None, Some(b)) => (b, BANG_BANG, Some("the time-optimal bang-bang bound")),
        (None, None) => (
            0.1 * std::f64::consts::TAU / crate::args::slowest_omega(&spec)?,
            if spec.links() == 1 {
                "a tenth of the period 2π/ω"
            } else {
                "a tenth of the slowest mode's period 2π/ω1"
            },
            None,
        ),
    };
    let mut search = MinTimeSearch::new(tf_lower, args.tf_max);
    if let Some(what) = floor {
        search = search.with_floor(what);
    }
    search.xtol = args.xtol;
    search.growth = args.growth;
    // the attempt closest to meeting --theta-final-max, for a search that fails: (Θ, tf)
    let closest = std::cell::Cell::new(None::<(f64, f64)>);
    let search_in = |choice: &DesignChoice, tf_max: f64| -> Result<MinTime, CliError> {
        let mut search = search;
        search.tf_max = tf_max;
        // a guessed start (no floor) above the ceiling of a later basis: start below it
        if search.floor.is_none() && search.tf_lower >= tf_max {
            search.tf_lower = tf_max / search.growth;
        }
        let designer = choice.sweep_design(&spec)?.with_deadline(deadline);
        let feasible = |tf: f64| -> Result<Verdict, CliError> {
            let tf = args.grid.round_tf(tf)?;
            let designed = match designer
                .design(&spec, Move::new(args.d.x, tf)?)
                .map_err(CliError::from)
            {
                Ok(d) => d,
                Err(e) if infeasible_here(&e) => return Ok(Verdict::Infeasible(e.to_string())),
                Err(e) => return Err(e),
            };
            if let Some(why) = broken_limit(choice, &designed) {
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
                let theta = out.fictitious_angle_deg();
                if let Some(t) = theta.filter(|t| t.is_finite()) {
                    if closest.get().is_none_or(|(best, _)| t < best) {
                        closest.set(Some((t, tf)));
                    }
                }
                if let Some(why) = excitation_broken(theta, max) {
                    return Ok(Verdict::Infeasible(why));
                }
            }
            Ok(Verdict::Feasible)
        };
        min_time(&search, feasible)
    };
    let optimal = base_choice
        .ansatz
        .as_deref()
        .is_some_and(sta_design::optimal::is_optimal_name);
    if optimal {
        if args.save.is_some() {
            return Err(CliError::Usage(
                "--save keeps a design of given tf: save the optimal design with `sta design \
                 --ansatz optimal --tf T` at the least tf found here"
                    .into(),
            ));
        }
        // the free-final-time problem (T12.31), from twice the bang-bang bound
        let guess = bound.map_or(tf_lower * 10.0, |b| 2.0 * b).min(args.tf_max);
        let (found, designed) =
            sta_sweep::optimal_min_time(&base_choice.choice(), deadline, &spec, args.d.x, guess)?;
        if found.tf > args.tf_max {
            return Err(CliError::MinTime(MinTimeError::beyond_tf_max(
                args.tf_max,
                found.tf,
            )));
        }
        return finish(
            args,
            &spec,
            &base_choice,
            found,
            None,
            designed,
            Finish {
                bound,
                tf_lower,
                start_kind,
                search,
                default_jerk,
                sim: &sim,
            },
        );
    }
    let first = match search_in(&base_choice, args.tf_max) {
        Err(CliError::MinTime(e)) => {
            return Err(CliError::MinTime(e.with_advice(|| {
                no_solution_advice(closest.get(), &base_choice, &spec)
            })))
        }
        other => other?,
    };
    let start = base_choice
        .ansatz
        .clone()
        .unwrap_or_else(|| spec.default_ansatz());
    let climb = !args.fixed_basis && !start.starts_with("exact") && !hoisting;
    let (choice, found, ladder) = if climb {
        let mut first = Some(first);
        let ladder = sta_sweep::converge_over_basis(
            &start,
            args.tf_max,
            args.basis_rtol,
            args.xtol,
            |name, ceiling| -> Result<LadderStep, CliError> {
                let mut c = base_choice.clone();
                c.ansatz = Some(name.to_string());
                let r = match first.take() {
                    Some(f) => Ok(f),
                    // a larger basis that cannot improve, or fails, leaves the best as it is
                    None if search.floor.is_none() || ceiling > search.tf_lower + args.xtol => {
                        search_in(&c, ceiling)
                    }
                    None => return Ok(Err("no room below the best so far".into())),
                };
                Ok(match r {
                    Ok(f) => Ok((f.tf, (c, f))),
                    Err(e) => Err(e.to_string()),
                })
            },
        )?;
        // the first step is feasible, so some step is best
        let Some((_, (choice, found))) = ladder.best.clone() else {
            return Err(CliError::Numerical(
                "the basis ladder lost its first step".into(),
            ));
        };
        (choice, found, Some(ladder))
    } else {
        (base_choice.clone(), first, None)
    };
    // the verdicts were those of the rounded durations
    let mut found = found;
    found.tf = args.grid.round_tf(found.tf)?;
    found.tf_below = args.grid.round_tf(found.tf_below)?;
    let resolved = crate::source::Resolved {
        plant: spec.clone(),
        mv: MoveArgs {
            d: args.d.x,
            tf: found.tf,
        },
        choice: choice.clone(),
    };
    let designed = resolved.design()?;
    if let Some(path) = &args.save {
        crate::source::save(path, &resolved, &designed)?;
    }
    finish(
        args,
        &spec,
        &choice,
        found,
        ladder,
        designed,
        Finish {
            bound,
            tf_lower,
            start_kind,
            search,
            default_jerk,
            sim: &sim,
        },
    )
}

/// What the report needs besides the answer.
struct Finish<'a> {
    bound: Option<f64>,
    tf_lower: f64,
    start_kind: &'static str,
    search: MinTimeSearch,
    default_jerk: Option<f64>,
    sim: &'a sta_sim::Simulator,
}

/// Checks the answer on the exact model and prints its report.
fn finish(
    args: &MinTimeArgs,
    spec: &PlantSpec,
    choice: &DesignChoice,
    found: MinTime,
    ladder: Option<sta_sweep::Ladder<(DesignChoice, MinTime)>>,
    designed: sta_design::Designed,
    f: Finish<'_>,
) -> Result<(), CliError> {
    let Finish {
        bound,
        tf_lower,
        start_kind,
        search,
        default_jerk,
        sim,
    } = f;
    let sim = *sim;
    let mv = MoveArgs {
        d: args.d.x,
        tf: found.tf,
    };
    let figures = CartFigures::measure(designed.motion(), CartFigures::DEFAULT_POINTS);
    let truth = args.sim.plant_spec(spec)?;
    let check = crate::exact_check::check(
        &designed,
        spec,
        Some(&truth),
        &sim,
        args.theta_final_max
            .unwrap_or(sta_design::DEFAULT_THETA_FINAL_MAX_DEG),
        choice.limits().f_max,
    )?;
    // Θ where the search measured it: the true plant when one is given
    let theta = if args.sim.mismatched() {
        check.plant_fictitious_angle_deg
    } else {
        check.fictitious_angle_deg
    };
    let mut design = crate::cmd_design::params(spec, &mv, choice);
    // the duration is the answer, not an input
    design.tf = None;
    let params = MinTimeParams {
        design,
        theta_final_max_deg: args.theta_final_max,
        xtol: search.xtol,
        tf_max: search.tf_max,
        growth: search.growth,
        fixed_basis: args.fixed_basis,
        basis_rtol: args.basis_rtol,
        j_max_default: default_jerk.is_some(),
    };
    let report = Report {
        tf_s: found.tf,
        tf_below_s: found.tf_below,
        below_reason: found.below_reason.clone(),
        lower_bound_s: bound,
        lower_bound: bound.map(|_| BANG_BANG),
        gap_to_lower_bound: bound.map(|b| found.tf / b - 1.0),
        search_from_s: tf_lower,
        search_from: start_kind,
        attempts: found.attempts.len(),
        design: designed.name(),
        fictitious_angle_deg: theta,
        exact_check: check.clone(),
        basis_sequence: ladder.as_ref().map(|l| l.steps.clone()),
        basis_converged: ladder.as_ref().map(|l| l.converged),
        params,
        cart: (&figures).into(),
    };
    match args.format {
        Format::Json => print_json(&crate::output::to_json(&report)?)?,
        Format::Csv => print_csv(&crate::output::to_json(&report)?)?,
        Format::Table => {
            emit(&format!(
                "min-time {}: {}, g = {} m/s^2, d = {} m; {}\n",
                designed.name(),
                crate::cmd_design::plant_text(spec),
                spec.g,
                args.d.x,
                describe_limits(choice, args.theta_final_max, default_jerk)
            ))?;
            let mut rows: Vec<(String, String, &str)> = vec![(
                "least tf".into(),
                format!("{:.6}", found.tf),
                "s (feasible)",
            )];
            if found.below_reason == sta_sweep::FREE_FINAL_TIME {
                // one solve of the free-final-time problem: no duration below was tried
                rows.push(("  by".into(), found.below_reason.clone(), ""));
            } else {
                rows.push((
                    if found.tf_below < found.tf - 0.5 * search.xtol {
                        "tf - xtol".into()
                    } else {
                        "floor".into()
                    },
                    format!("{:.6}", found.tf_below),
                    "s (infeasible)",
                ));
                rows.push(("  because".into(), found.below_reason.clone(), ""));
            }
            if let Some(b) = bound {
                rows.push((
                    "lower bound".into(),
                    format!(
                        "{} s ({BANG_BANG}); least tf {} % above it",
                        num(b),
                        num(100.0 * (found.tf / b - 1.0))
                    ),
                    "",
                ));
            }
            rows.push((
                "search from".into(),
                format!("{} s ({start_kind})", num(tf_lower)),
                "",
            ));
            rows.push((
                "design attempts".into(),
                found.attempts.len().to_string(),
                "",
            ));
            if let Some(l) = &ladder {
                let seq: Vec<String> = l
                    .steps
                    .iter()
                    .map(|s| match s.tf_s {
                        Some(t) => format!("{} {}", s.ansatz, num(t)),
                        None => format!("{} -", s.ansatz),
                    })
                    .collect();
                rows.push((
                    if l.converged {
                        "bases (converged)".into()
                    } else {
                        "bases (NOT converged)".into()
                    },
                    seq.join(", "),
                    "s",
                ));
            }
            if choice.j_max.is_none() {
                rows.push((
                    "peak |jerk|".into(),
                    format!("{} m/s^3 (not limited: --j-max)", num(figures.peak_jerk)),
                    "",
                ));
            }
            print_table("result", &rows)?;
            print_table("cart at the least tf", &cart_rows(&(&figures).into()))?;
            print_table("on the exact model", &crate::exact_check::rows(&check))?;
        }
    }
    crate::exact_check::warn(&check, &designed);
    Ok(())
}

/// What the least-time search reports (`--format json`; `--format csv` is its scalar keys).
#[derive(Serialize)]
struct Report {
    /// The least duration with a feasible design, s.
    tf_s: f64,
    /// The duration below it found infeasible, s.
    tf_below_s: f64,
    /// Why the design there is infeasible.
    below_reason: String,
    /// The time-optimal bang-bang bound (T4.12), s: no move meeting the limits is faster;
    /// `null` without a speed, acceleration or jerk limit.
    lower_bound_s: Option<f64>,
    /// What the lower bound is.
    #[serde(skip_serializing_if = "Option::is_none")]
    lower_bound: Option<&'static str>,
    /// `tf_s / lower_bound_s − 1`.
    #[serde(skip_serializing_if = "Option::is_none")]
    gap_to_lower_bound: Option<f64>,
    /// Where the search started, s.
    search_from_s: f64,
    /// Why there.
    search_from: &'static str,
    /// Designs attempted.
    attempts: usize,
    /// The design's name.
    design: String,
    /// Θ after the move on the exact model (on the true plant with --plant-*), deg.
    fictitious_angle_deg: Option<f64>,
    /// The answer checked on the exact model.
    exact_check: sta_design::ExactCheck,
    /// The bases searched and the least tf of each (left out with --fixed-basis).
    #[serde(skip_serializing_if = "Option::is_none")]
    basis_sequence: Option<Vec<sta_sweep::BasisStep>>,
    /// Whether the last two bases agreed to --basis-rtol.
    #[serde(skip_serializing_if = "Option::is_none")]
    basis_converged: Option<bool>,
    /// The inputs.
    params: MinTimeParams,
    /// The cart's figures at the least tf.
    #[serde(flatten)]
    cart: sta_design::report::CartReport,
}

/// The inputs of a search: the design description without its duration, and the search's
/// own settings.
#[derive(Serialize)]
struct MinTimeParams {
    /// The design description (no `tf`: it is the answer).
    #[serde(flatten)]
    design: sta_design::report::DesignParams,
    /// The tolerance on Θ after the move, deg (`null` for the default).
    theta_final_max_deg: Option<f64>,
    /// The bisection's tolerance on tf, s.
    xtol: f64,
    /// The longest duration tried, s.
    tf_max: f64,
    /// The factor between durations tried before bisecting.
    growth: f64,
    /// Whether the basis was kept fixed.
    fixed_basis: bool,
    /// The relative agreement of two bases' least tf that ends the climb.
    basis_rtol: f64,
    /// Whether the jerk limit is the default one.
    j_max_default: bool,
}

/// The default jerk limit (see `--free-jerk`): 20 a-max / T, T the bang-bang bound under the
/// speed and acceleration limits; `None` with --j-max, --free-jerk, an exact design or
/// without --a-max.
fn default_jerk(args: &MinTimeArgs, given: &sta_optim::Limits) -> Option<f64> {
    // the exact designs take no jerk limit (their jerk follows from the exact model)
    let exact = args
        .choice
        .ansatz
        .as_deref()
        .is_some_and(|a| a.starts_with("exact") || sta_design::optimal::is_optimal_name(a));
    if args.free_jerk || given.j_max.is_some() || exact {
        return None;
    }
    let a = given.a_max?;
    let t = kinematic_lower_bound(args.d.x, given.v_max, Some(a), None)?;
    Some(20.0 * a / t).filter(|j| j.is_finite() && *j > 0.0)
}

/// One basis of the ladder: its least tf with the choice and the search, or why none.
type LadderStep = Result<(f64, (DesignChoice, MinTime)), String>;

/// The lower bound's name in reports.
const BANG_BANG: &str = "time-optimal bang-bang profile under the limits";

fn describe_limits(
    choice: &DesignChoice,
    theta_final: Option<f64>,
    default_jerk: Option<f64>,
) -> String {
    let l = choice.limits();
    let mut parts = Vec::new();
    let mut add = |name: &str, v: Option<f64>, unit: &str| {
        if let Some(v) = v {
            parts.push(format!("{name} = {} {unit}", sta_core::number_text(v)));
        }
    };
    add("v-max", l.v_max, "m/s");
    add("a-max", l.a_max, "m/s^2");
    add(
        "j-max",
        l.j_max,
        if default_jerk.is_some() {
            "m/s^3 (default: 20 a-max / T)"
        } else {
            "m/s^3"
        },
    );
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
