//! `sta simulate`: validates a design on the exact model (and the linear one) and reports the
//! final excitation, the fall, and the cart's figures.

use std::path::PathBuf;

use clap::Args;
use serde_json::Value;
use sta_core::{number_text, CartMotion};
use sta_design::report::{
    design_params, simulation_params, simulation_report, with_params, SimulationReport,
};
use sta_design::PlantSpec;
use sta_sim::{FictitiousAngle, Outcome};

use crate::args::{Format, SimArgs};
use crate::cmd_design::cart_rows;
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
    /// for a chain theta_k,theta_dot_k,theta_linear_k of every further link k = 2, 3, …; with
    /// --l-final the rope's l_m,l_dot_m_s,l_ddot_m_s2);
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
    /// What drives the cart: the designed acceleration, or the force that realises it on the
    /// design's exact model applied to a free cart (a plant with --cart-mass; the true plant
    /// of --plant-* when given).
    #[arg(long, value_enum, default_value_t = crate::force_input::Input::Acceleration)]
    input: crate::force_input::Input,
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

/// `sta simulate --d X,Y`: the 2-D move on the spherical pendulum (`docs/theory.md` §11.2).
fn simulate_2d(args: &SimulateArgs, d: [f64; 2]) -> Result<(), CliError> {
    crate::cmd_crane2d::refuse_sim(&args.sim)?;
    let refused = [
        (args.sensitivity, "--sensitivity"),
        (
            args.input == crate::force_input::Input::Force,
            "--input force (the trolley is driven by its acceleration)",
        ),
    ];
    if let Some((_, flag)) = refused.iter().find(|(on, _)| *on) {
        return Err(CliError::Usage(format!(
            "a 2-D move (--d X,Y) does not take {flag}"
        )));
    }
    let tf = args
        .source
        .tf
        .ok_or_else(|| CliError::Usage("missing --tf".into()))?;
    let mv = crate::cmd_crane2d::Move2d::new(&args.source.model, d, tf, &args.source.choice)?;
    let truth = args.sim.plant_spec(mv.plant())?;
    let mv = mv.on_plant(&truth)?;
    let sim = args.sim.simulator()?;
    let trace = args.trace.as_deref().map(|p| (p, args.trace_points));
    crate::cmd_crane2d::simulate(&mv, sim.settings(), trace, args.format)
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
    if let Some(d) = args.source.d.and_then(|d| d.axes()) {
        return simulate_2d(args, d);
    }
    let (src, designed) = args.source.design()?;
    if designed.motion().rope().is_some() {
        let trace = args.trace.as_deref().map(|p| (p, args.trace_points));
        return crate::hoist_args::simulate(
            &src,
            &designed,
            &args.sim,
            args.format,
            trace,
            &[
                (args.sensitivity, "--sensitivity"),
                (
                    args.input == crate::force_input::Input::Force,
                    "--input force (the trolley is driven by its acceleration)",
                ),
            ],
        );
    }
    let plant_spec = args.sim.plant_spec(&src.plant)?;
    let plant = plant_spec.build()?;
    let sim = args.sim.simulator()?;
    let sim = src.simulator(sta_sim::Simulator::new(
        (*sim.settings()).error_estimate(true),
    )?)?;
    let deviation = sim.formulation(designed.motion(), &*plant) == sta_sim::Formulation::Deviation;
    let motion = designed.motion();
    if args.input == crate::force_input::Input::Force {
        if args.trace.is_some() || args.sensitivity || args.format == Format::Csv {
            return Err(CliError::Usage(
                "--input force reports the force-driven run only: no --trace, --sensitivity \
                 or --format csv"
                    .into(),
            ));
        }
        let model = src.plant.build()?;
        return crate::force_input::run(
            &sim,
            motion,
            &*model,
            &*plant,
            src.mv.d,
            args.format == Format::Json,
        );
    }
    let (outcome, linear) = match &args.trace {
        Some(path) => {
            let (o, l, trace) = sim
                .trace(motion, &*plant, args.trace_points)
                .map_err(|e| fell_first(&sim, motion, &*plant, e))?;
            let forces = crate::force_column::cart_forces(&*plant, &trace)?;
            write_trace(
                path,
                motion,
                &trace,
                forces.as_deref(),
                src.boundary()?.as_ref(),
            )?;
            if crate::sink::is_stdout(path) {
                return match o.fell_at {
                    Some(t) => Err(crate::fall_hint::fell(
                        &src,
                        &args.sim,
                        &*plant,
                        &plant_spec,
                        t,
                    )),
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
    let figures = crate::cmd_design::measured(motion)?;
    // a robust design's rows come unasked, so only for a plant with lengths to scale
    let sensitivity = if args.sensitivity || (src.choice.robust && plant_spec.scaled(1.0).is_ok()) {
        length_sensitivity(&sim, motion, &plant_spec)?
    } else {
        Vec::new()
    };
    let params = with_params(
        design_params(&src.spec()),
        simulation_params(
            sim.settings(),
            &plant_spec,
            args.sim.high_accuracy,
            deviation,
        ),
    );
    // one report, rendered as JSON, as the CSV's one-row summary and as the table
    let report = simulation_report(
        &outcome,
        &linear,
        &figures,
        &*plant,
        Some(&designed),
        params,
    )
    .with_length_sensitivity(&sensitivity);
    match args.format {
        Format::Json => print_json(&crate::output::to_json(&report)?)?,
        Format::Csv => print_csv(&crate::output::to_json(&report)?)?,
        Format::Table => {
            print_report(&designed.name(), &src.plant, &plant_spec, &outcome, &report)?;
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
    // a move between two states adds the table's end-state rows, on both models
    let ends = [
        "theta_rad",
        "theta_dot_rad_s",
        "cart_position_m",
        "cart_velocity_m_s",
        "cart_acceleration_m_s2",
    ];
    let mut header: Vec<String> = keys.iter().map(|k| k.to_string()).collect();
    let mut row: Vec<String> = keys.iter().map(|k| cell(&v[*k])).collect();
    for (prefix, e) in [
        ("end_state_error", &v["end_state_error"]),
        ("linear_end_state_error", &v["linear"]["end_state_error"]),
    ] {
        if e.is_object() {
            header.extend(ends.iter().map(|k| format!("{prefix}_{k}")));
            row.extend(ends.iter().map(|k| cell(&e[*k])));
        }
    }
    let mut w = csv::Writer::from_writer(crate::embed::stdout());
    let io = |e: csv::Error| CliError::Io {
        path: "stdout".into(),
        source: e.into(),
    };
    w.write_record(&header).map_err(io)?;
    w.write_record(&row).map_err(io)?;
    w.flush().map_err(|source| CliError::Io {
        path: "stdout".into(),
        source,
    })
}

fn print_report(
    name: &str,
    design_plant: &PlantSpec,
    plant: &PlantSpec,
    o: &Outcome,
    r: &SimulationReport,
) -> Result<(), CliError> {
    use std::fmt::Write as _;
    let mut out = String::new();
    let p = &r.params;
    let run = p.simulation.as_ref();
    let theta = match (o.fell_at, o.fictitious) {
        (Some(_), _) => "undefined (the pendulum fell)".to_string(),
        (None, Some(FictitiousAngle::OutOfRange { radicand })) => {
            format!("out of range (excitation {:.3} x 2mgl)", radicand)
        }
        (None, Some(FictitiousAngle::Degrees(d))) if d >= 1e-3 => format!("{d:.10} deg"),
        (None, Some(FictitiousAngle::Degrees(d))) => format!("{d:.6e} deg"),
        (None, None) => "-".into(),
    };
    let _ = writeln!(
        out,
        "simulate {name}: {} {}, design {}, plant {}, g = {} m/s^2, d = {} m, tf = {} s",
        plant.system,
        plant.noun(),
        design_plant.parameters_text(),
        plant.parameters_text(),
        number_text(plant.g),
        number_text(p.design.d),
        p.design.tf.map_or(String::new(), number_text)
    );
    let _ = writeln!(
        out,
        "  integrator {} rtol {} atol {}{}{} ({} evaluations)",
        run.map_or("", |s| s.method),
        run.map_or(String::new(), |s| number_text(s.rtol)),
        run.map_or(String::new(), |s| number_text(s.atol)),
        if run.is_some_and(|s| s.deviation_formulation) {
            ", deviation formulation"
        } else {
            ""
        },
        if r.integrator.error_control == sta_sim::ErrorControl::Final {
            ", tolerances on the final state"
        } else {
            ""
        },
        r.integrator.evaluations
    );
    let mut rows: Vec<(String, String, &str)> = vec![
        ("fictitious angle".into(), theta, ""),
        (
            "Θ error estimate".into(),
            match (r.theta_error_estimate_deg, r.fictitious_angle_deg) {
                (Some(e), Some(t)) if t < e => {
                    format!("{} deg (Θ is below its accuracy floor)", num(e))
                }
                (Some(e), _) => format!("{} deg", num(e)),
                (None, _) => "-".into(),
            },
            "",
        ),
        ("theta(tf)".into(), num(r.theta_final_rad), "rad"),
        ("theta'(tf)".into(), num(r.theta_dot_final_rad_s), "rad/s"),
        ("max |theta|".into(), num(r.max_abs_theta_deg), "deg"),
        (
            "fell".into(),
            r.fell_at_s
                .map_or("no".into(), |t| format!("yes, at t = {} s", num(t))),
            "",
        ),
        (
            "linear theta(tf)".into(),
            num(r.linear.theta_final_rad),
            "rad",
        ),
        (
            "linear theta'(tf)".into(),
            num(r.linear.theta_dot_final_rad_s),
            "rad/s",
        ),
    ];
    if r.links.len() > 1 {
        for (i, k) in r.links.iter().enumerate() {
            let n = i + 1;
            rows.push((
                format!("link {n}: theta{n}(tf)"),
                num(k.theta_final_rad),
                "rad",
            ));
            rows.push((
                format!("link {n}: theta{n}'(tf)"),
                num(k.theta_dot_final_rad_s),
                "rad/s",
            ));
            rows.push((
                format!("link {n}: max |theta{n}|"),
                num(k.max_abs_theta_deg),
                "deg",
            ));
        }
        rows.push((
            "excitation energy".into(),
            num(r.excitation_energy_j_per_kg),
            "J/kg",
        ));
    }
    rows.extend(crate::cmd_design::force_rows("", r.force.as_ref()));
    rows.extend(crate::cmd_design::force_rows(
        "linear ",
        r.linear.force.as_ref(),
    ));
    rows.extend(cart_rows(&r.cart));
    rows.extend(crate::boundary_args::boundary_rows(
        p.design.boundary.as_ref(),
        r.end_state_error.as_ref(),
        r.linear.end_state_error.as_ref(),
    ));
    emit(&out)?;
    print_table("results", &rows)
}

/// The trace CSV; a move between two states adds, per sample, how far each model is from the
/// end state (signed, `docs/theory.md` (T12.9)): the last row's magnitudes are the
/// `end_state_error_*` and `linear_end_state_error_*` of `--format csv`.
fn write_trace(
    path: &std::path::Path,
    motion: &dyn CartMotion,
    trace: &sta_sim::Trace,
    forces: Option<&[f64]>,
    boundary: Option<&sta_core::Boundary>,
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
    if boundary.is_some() {
        for k in 1..=trace.links.len() {
            let link = if k == 1 {
                String::new()
            } else {
                format!("_{k}")
            };
            header.extend([
                format!("end_state_error_theta_rad{link}"),
                format!("end_state_error_theta_dot_rad_s{link}"),
                format!("linear_end_state_error_theta_rad{link}"),
                format!("linear_end_state_error_theta_dot_rad_s{link}"),
            ]);
        }
        header.extend(
            [
                "end_state_error_cart_position_m",
                "end_state_error_cart_velocity_m_s",
                "end_state_error_cart_acceleration_m_s2",
            ]
            .map(String::from),
        );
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
        if let Some(b) = boundary {
            for (k, link) in trace.links.iter().enumerate() {
                let (q, w) = (b.end.theta(k), b.end.omega(k));
                row.extend([
                    link.theta[i] - q,
                    link.theta_dot[i] - w,
                    link.theta_linear[i] - q,
                    link.theta_linear_dot[i] - w,
                ]);
            }
            row.extend([
                c.position - b.end.x,
                c.velocity - b.end.v,
                c.acceleration - b.end.a,
            ]);
        }
        w.write_record(row.iter().map(|v| format!("{v:e}")))
            .map_err(io)?;
    }
    w.flush().map_err(|source| CliError::Io {
        path: path.display().to_string(),
        source,
    })
}
