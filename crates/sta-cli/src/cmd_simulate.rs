//! `sta simulate`: validates a design on the exact model (and the linear one) and reports the
//! final excitation, the fall, and the cart's figures.

use std::path::PathBuf;

use clap::Args;
use serde_json::Value;
use sta_core::{CartFigures, CartMotion};
use sta_design::report::{
    add_length_sensitivity, design_params, simulation_params, simulation_report, with_params,
};
use sta_design::PlantSpec;
use sta_sim::{FictitiousAngle, LinearOutcome, Outcome};

use crate::args::{Format, SimArgs};
use crate::cmd_design::{cart_rows, plant_noun};
use crate::error::CliError;
use crate::output::{emit, num, print_json, print_table};
use crate::source::DesignSource;

/// Arguments of `sta simulate`.
#[derive(Debug, Clone, Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    source: DesignSource,
    #[command(flatten)]
    sim: SimArgs,
    /// Also write the trajectory to this CSV file (t,x0,v,a,theta,theta_dot,theta_linear, and
    /// for a chain theta_k,theta_dot_k,theta_linear_k of every further link k = 2, 3, …);
    /// `-` writes it to standard output instead of the report.
    #[arg(long)]
    trace: Option<PathBuf>,
    /// Number of evenly spaced samples in the trace (2 to 1000000).
    #[arg(long, default_value_t = 601)]
    trace_points: usize,
    /// Also report Θ when the true length is 1 % and 5 % shorter or longer (on by default with
    /// --robust).
    #[arg(long)]
    sensitivity: bool,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    format: Format,
}

/// Relative length errors of the sensitivity report.
const LENGTH_ERRORS: [f64; 4] = [-0.05, -0.01, 0.01, 0.05];

/// Θ of the exact model on plants whose lengths are all off by each of [`LENGTH_ERRORS`]
/// (a common length error); the first link's length is reported.
fn length_sensitivity(
    sim: &sta_sim::Simulator,
    motion: &dyn CartMotion,
    plant: &PlantSpec,
) -> Result<Vec<(f64, f64, Outcome)>, CliError> {
    LENGTH_ERRORS
        .iter()
        .map(|&e| {
            let p = plant.scaled(1.0 + e)?;
            let built = p.build()?;
            Ok((e, p.values("l")?[0], sim.simulate(motion, &*built)?))
        })
        .collect()
}

/// The error of a run that failed after the exact model fell: the fall (exit 3, as `sweep`
/// reports it), else `e`. The linear model has no fall, so on an unstable plant its state can
/// overflow long after the exact one fell (ω tf in the hundreds), and that overflow must not
/// turn the fall into a numerical failure.
fn fell_first(
    sim: &sta_sim::Simulator,
    motion: &dyn sta_core::CartMotion,
    plant: &(dyn sta_core::Plant + 'static),
    e: sta_sim::SimError,
) -> CliError {
    match sim.simulate(motion, plant) {
        Ok(o) => o.fell_at.map_or(e.into(), CliError::Fell),
        Err(_) => e.into(),
    }
}

/// Runs `sta simulate`.
pub fn run(args: &SimulateArgs) -> Result<(), CliError> {
    // settings checked before the (possibly long) design
    args.sim.simulator()?;
    if args.trace.is_some() {
        crate::args::count(
            "trace-points",
            args.trace_points,
            2,
            crate::args::MAX_TRACE_POINTS,
        )?;
    }
    let (src, designed) = args.source.design()?;
    let plant_spec = args.sim.plant_spec(&src.plant)?;
    let plant = plant_spec.build()?;
    let sim = args.sim.simulator()?;
    let sim = sta_sim::Simulator::new((*sim.settings()).error_estimate(true))?;
    let deviation = sim.formulation(designed.motion(), &*plant) == sta_sim::Formulation::Deviation;
    let motion = designed.motion();
    let (outcome, linear) = match &args.trace {
        Some(path) => {
            let (o, l, trace) = sim
                .trace(motion, &*plant, args.trace_points)
                .map_err(|e| fell_first(&sim, motion, &*plant, e))?;
            let forces = crate::force_column::cart_forces(&*plant, motion, &trace)?;
            write_trace(path, motion, &trace, forces.as_deref())?;
            if crate::sink::is_stdout(path) {
                return match o.fell_at {
                    Some(t) => Err(CliError::Fell(t)),
                    None => Ok(()),
                };
            }
            (o, l)
        }
        None => {
            let exact = sim.simulate(motion, &*plant)?;
            match sim.simulate_linear(motion, &*plant) {
                Ok(linear) => (exact, linear),
                Err(e) => return Err(exact.fell_at.map_or(e.into(), CliError::Fell)),
            }
        }
    };
    let error_estimate = outcome.theta_error_estimate_deg;
    let figures = crate::cmd_design::measured(motion)?;
    // a robust design's rows come unasked, so only for a plant with lengths to scale
    let sensitivity = if args.sensitivity || (src.choice.robust && plant_spec.scaled(1.0).is_ok()) {
        length_sensitivity(&sim, motion, &plant_spec)?
    } else {
        Vec::new()
    };
    let p = with_params(
        design_params(&src.spec()),
        simulation_params(
            sim.settings(),
            &plant_spec,
            args.sim.high_accuracy,
            deviation,
        ),
    );
    // the JSON of the Python package's simulate, and the CSV its one-row summary
    let report = |p| simulation_report(&outcome, &linear, &figures, &*plant, Some(&designed), p);
    match args.format {
        Format::Json => {
            let mut v = report(p);
            add_length_sensitivity(&mut v, &sensitivity);
            print_json(&v)?
        }
        Format::Csv => print_csv(&report(p))?,
        Format::Table => {
            print_report(
                &designed.name(),
                &plant_spec,
                &outcome,
                &linear,
                &figures,
                &p,
                error_estimate,
            )?;
            if !sensitivity.is_empty() {
                let rows: Vec<(String, String, &str)> = sensitivity
                    .iter()
                    .map(|(e, l, out)| {
                        let value = match (out.fell_at, out.fictitious_angle_deg()) {
                            (Some(_), _) => "fell".to_string(),
                            (None, Some(d)) => num(d),
                            (None, None) => "out of range".to_string(),
                        };
                        (
                            format!("Θ at l {:+.0} % ({} m)", e * 100.0, num(*l)),
                            value,
                            "deg",
                        )
                    })
                    .collect();
                print_table("sensitivity to the length (exact model)", &rows)?;
            }
        }
    }
    match outcome.fell_at {
        Some(t) => Err(CliError::Fell(t)),
        None => Ok(()),
    }
}

fn print_csv(v: &Value) -> Result<(), CliError> {
    let keys = [
        "fictitious_angle_deg",
        "theta_error_estimate_deg",
        "excitation_out_of_range",
        "theta_final_rad",
        "theta_dot_final_rad_s",
        "max_abs_theta_deg",
        "fell",
        "fell_at_s",
        "cart_final_m",
        "cart_final_velocity_m_s",
        "peak_velocity_m_s",
        "peak_acceleration_m_s2",
        "peak_jerk_m_s3",
        "cart_min_m",
        "cart_max_m",
    ];
    let cell = |x: &Value| match x {
        Value::Null => String::new(),
        Value::Number(n) => n.to_string(),
        other => other.to_string(),
    };
    let mut w = csv::Writer::from_writer(std::io::stdout());
    let io = |e: csv::Error| CliError::Io {
        path: "stdout".into(),
        source: e.into(),
    };
    w.write_record(keys).map_err(io)?;
    w.write_record(keys.iter().map(|k| cell(&v[*k])))
        .map_err(io)?;
    w.flush().map_err(|source| CliError::Io {
        path: "stdout".into(),
        source,
    })
}

fn print_report(
    name: &str,
    plant: &PlantSpec,
    o: &Outcome,
    lin: &LinearOutcome,
    f: &CartFigures,
    p: &Value,
    error_estimate: Option<f64>,
) -> Result<(), CliError> {
    use std::fmt::Write as _;
    let mut out = String::new();
    let theta = match (o.fell_at, o.fictitious) {
        (Some(_), _) => "undefined (the pendulum fell)".to_string(),
        (None, Some(FictitiousAngle::OutOfRange { radicand })) => {
            format!("out of range (excitation {:.3} x 2mgl)", radicand)
        }
        (None, Some(FictitiousAngle::Degrees(d))) if d >= 1e-3 => format!("{d:.10} deg"),
        (None, Some(FictitiousAngle::Degrees(d))) => format!("{d:.6e} deg"),
        (None, None) => "-".into(),
    };
    // a plant kind without lengths is named by its parameters
    let parameters = if p["l"].is_null() {
        format!("plant {}", plant.parameters_text())
    } else {
        format!(
            "design l = {} m, plant l = {} m{}",
            list_of(&p["l"]),
            list_of(&p["plant_l"]),
            crate::cmd_design::masses_text(plant)
        )
    };
    let _ = writeln!(
        out,
        "simulate {name}: {} {}, {parameters}, g = {} m/s^2, d = {} m, tf = {} s",
        p["system"].as_str().unwrap_or(""),
        plant_noun(plant),
        p["plant_g"],
        p["d"],
        p["tf"]
    );
    let _ = writeln!(
        out,
        "  integrator {} rtol {} atol {}{}{} ({} evaluations)",
        p["method"].as_str().unwrap_or(""),
        p["rtol"],
        p["atol"],
        if p["deviation_formulation"].as_bool() == Some(true) {
            ", deviation formulation"
        } else {
            ""
        },
        if o.error_control == sta_sim::ErrorControl::Final {
            ", tolerances on the final state"
        } else {
            ""
        },
        o.stats.evaluations
    );
    let mut rows: Vec<(String, String, &str)> = vec![
        ("fictitious angle".into(), theta, ""),
        (
            "Θ error estimate".into(),
            match (error_estimate, o.fictitious_angle_deg()) {
                (Some(e), Some(t)) if t < e => {
                    format!("{} deg (Θ is below its accuracy floor)", num(e))
                }
                (Some(e), _) => format!("{} deg", num(e)),
                (None, _) => "-".into(),
            },
            "",
        ),
        ("theta(tf)".into(), num(o.theta_final), "rad"),
        ("theta'(tf)".into(), num(o.theta_dot_final), "rad/s"),
        (
            "max |theta|".into(),
            num(o.max_abs_theta.to_degrees()),
            "deg",
        ),
        (
            "fell".into(),
            o.fell_at
                .map_or("no".into(), |t| format!("yes, at t = {} s", num(t))),
            "",
        ),
        ("linear theta(tf)".into(), num(lin.theta_final), "rad"),
        (
            "linear theta'(tf)".into(),
            num(lin.theta_dot_final),
            "rad/s",
        ),
    ];
    if o.links.len() > 1 {
        for (i, k) in o.links.iter().enumerate() {
            let n = i + 1;
            rows.push((format!("link {n}: theta{n}(tf)"), num(k.theta_final), "rad"));
            rows.push((
                format!("link {n}: theta{n}'(tf)"),
                num(k.theta_dot_final),
                "rad/s",
            ));
            rows.push((
                format!("link {n}: max |theta{n}|"),
                num(k.max_abs_theta.to_degrees()),
                "deg",
            ));
        }
        rows.push(("excitation energy".into(), num(o.excitation_energy), "J/kg"));
    }
    rows.extend(cart_rows(f));
    emit(&out)?;
    print_table("results", &rows)
}

/// A `params` length as the command line gave it: `10` or `1,0.8`.
fn list_of(v: &Value) -> String {
    match v.as_array() {
        Some(a) => a
            .iter()
            .map(|x| x.to_string())
            .collect::<Vec<_>>()
            .join(","),
        None => v.to_string(),
    }
}

fn write_trace(
    path: &std::path::Path,
    motion: &dyn CartMotion,
    trace: &sta_sim::Trace,
    forces: Option<&[f64]>,
) -> Result<(), CliError> {
    let io = |e: csv::Error| CliError::Io {
        path: path.display().to_string(),
        source: e.into(),
    };
    let mut w = csv::Writer::from_writer(crate::sink::open(path)?);
    // link 1 keeps the single pendulum's column names
    let mut header: Vec<String> = ["t", "x0", "v", "a", "theta", "theta_dot", "theta_linear"]
        .map(String::from)
        .to_vec();
    for k in 2..=trace.links.len() {
        header.extend([
            format!("theta_{k}"),
            format!("theta_dot_{k}"),
            format!("theta_linear_{k}"),
        ]);
    }
    if forces.is_some() {
        header.push(crate::force_column::NAME.into());
    }
    w.write_record(&header).map_err(io)?;
    for i in 0..trace.t.len() {
        let c = motion.cart(trace.t[i]);
        let mut row = vec![
            trace.t[i],
            c.position,
            c.velocity,
            c.acceleration,
            trace.theta[i],
            trace.theta_dot[i],
            trace.theta_linear[i],
        ];
        for link in trace.links.iter().skip(1) {
            row.extend([link.theta[i], link.theta_dot[i], link.theta_linear[i]]);
        }
        if let Some(f) = forces {
            row.push(f[i]);
        }
        w.write_record(row.iter().map(|v| format!("{v:e}")))
            .map_err(io)?;
    }
    w.flush().map_err(|source| CliError::Io {
        path: path.display().to_string(),
        source,
    })
}
