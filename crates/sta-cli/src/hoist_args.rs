//! The hoist's options (`--l-final`, `--hoist-start`, `--hoist-end`, `--hoist-v-max`,
//! `--hoist-a-max`, `docs/theory.md` §11.1), part of every command's design choice, and
//! `sta simulate`'s report of a hoisting move.
//!
//! A `--l-final` equal to `--l` is no hoisting at all: the designer then makes the usual
//! design, so every figure is today's to the bit.

use std::path::Path;

use clap::Args;
use sta_core::{number_text, CartMotion};
use sta_design::hoist::{HoistChoice, HoistReport};
use sta_design::report::MethodFigures;
use sta_design::Designed;

use crate::args::{Format, MethodArg, SimArgs};
use crate::error::CliError;
use crate::output::{emit, num, print_json, print_table, to_json};
use crate::source::Resolved;

/// The rope's length as a second input: hoisting during the move.
#[derive(Debug, Clone, Default, Args)]
pub struct HoistArgs {
    /// Hoist during the move: the rope's length at tf, m (a single hanging link; --l is the
    /// length at the start). The hoist follows the degree-7 rest-to-rest profile.
    #[arg(long, allow_negative_numbers = true)]
    pub l_final: Option<f64>,
    /// Start of the hoisting, s (default 0).
    #[arg(
        long,
        value_name = "S",
        requires = "l_final",
        allow_negative_numbers = true
    )]
    pub hoist_start: Option<f64>,
    /// End of the hoisting, s (default tf).
    #[arg(
        long,
        value_name = "S",
        requires = "l_final",
        allow_negative_numbers = true
    )]
    pub hoist_end: Option<f64>,
    /// Limit on the hoist's speed |l'|, m/s (a profile that breaks it is refused).
    #[arg(long, requires = "l_final", allow_negative_numbers = true)]
    pub hoist_v_max: Option<f64>,
    /// Limit on the hoist's acceleration |l''|, m/s² (a profile that breaks it is refused).
    #[arg(long, requires = "l_final", allow_negative_numbers = true)]
    pub hoist_a_max: Option<f64>,
}

impl HoistArgs {
    /// The hoist as a design choice, when `--l-final` is given (a final length equal to the
    /// start's is no hoisting: the designer makes today's design, `DesignChoice::for_plant`).
    pub fn choice(&self) -> Option<HoistChoice> {
        Some(HoistChoice {
            l_final: self.l_final?,
            start: self.hoist_start,
            end: self.hoist_end,
            v_max: self.hoist_v_max,
            a_max: self.hoist_a_max,
        })
    }

    /// The options of a design file's choice.
    pub fn from_choice(c: Option<&HoistChoice>) -> Self {
        Self {
            l_final: c.map(|h| h.l_final),
            hoist_start: c.and_then(|h| h.start),
            hoist_end: c.and_then(|h| h.end),
            hoist_v_max: c.and_then(|h| h.v_max),
            hoist_a_max: c.and_then(|h| h.a_max),
        }
    }
}

/// The simulation options a hoisting move does not take, refused by name.
fn refuse_unsupported(sim: &SimArgs, extra: &[(bool, &str)]) -> Result<(), CliError> {
    let mut refusals = vec![
        (
            sim.method != MethodArg::Dop853,
            "--method (the hoisting crane is integrated by dop853)",
        ),
        (
            sim.high_accuracy,
            "--high-accuracy (the exact run is in the deviation form already)",
        ),
    ];
    refusals.extend_from_slice(extra);
    match refusals.iter().find(|(given, _)| *given) {
        Some((_, what)) => Err(CliError::Usage(format!(
            "with hoisting (--l-final), {what} is not available"
        ))),
        None => Ok(()),
    }
}

/// `sta simulate` of a hoisting move: the design made by the designer (its motion has a
/// rope), simulated on the plant of `--plant-*` (a longer or shorter plant is the load hung
/// that much lower or higher below the hook: `sta_sim::hoist::rope_on`).
pub fn simulate(
    src: &Resolved,
    designed: &Designed,
    sim: &SimArgs,
    format: Format,
    trace: Option<(&Path, usize)>,
    extra: &[(bool, &str)],
) -> Result<(), CliError> {
    refuse_unsupported(sim, extra)?;
    let motion = designed.motion();
    let Some(designed_rope) = motion.rope() else {
        return Err(CliError::Usage(
            "no hoisting (--l-final) to simulate".into(),
        ));
    };
    let plant = sim.plant_spec(&src.plant)?.build()?;
    let settings = *sim.simulator()?.settings();
    let (rope, g) = sta_sim::hoist::rope_on(designed_rope, &*plant, &settings)?;
    let points = trace.map_or(0, |(_, n)| n);
    let (outcome, traced) = sta_sim::simulate_hoist(motion, &rope, g, &settings, points)?;
    if let Some((path, _)) = trace {
        write_trace(path, motion, &rope, &traced)?;
        if crate::sink::is_stdout(path) {
            return outcome.fell_at.map_or(Ok(()), |t| Err(CliError::Fell(t)));
        }
    }
    let report = HoistReport::new(motion, &rope, &outcome, (settings.rtol, settings.atol));
    match format {
        Format::Json => print_json(&to_json(&report)?)?,
        Format::Csv => print_csv(&to_json(&report)?)?,
        Format::Table => print_report(&report, g)?,
    }
    outcome.fell_at.map_or(Ok(()), |t| Err(CliError::Fell(t)))
}

/// The rope's figures of a hoisting design as table rows; none for any other design.
pub fn rope_rows(method: &MethodFigures) -> Vec<(String, String, &'static str)> {
    let MethodFigures::Hoist {
        rope_length_m,
        rope_length_final_m,
        hoist_start_s,
        hoist_end_s,
        hoist_peak_velocity_m_s,
        hoist_peak_acceleration_m_s2,
        newton_iterations,
    } = method
    else {
        return Vec::new();
    };
    let mut rows = vec![
        (
            "rope length".into(),
            format!("{} -> {}", num(*rope_length_m), num(*rope_length_final_m)),
            "m",
        ),
        (
            "hoisting over".into(),
            format!("[{}, {}]", num(*hoist_start_s), num(*hoist_end_s)),
            "s",
        ),
        (
            "hoist peak |l'|".into(),
            num(*hoist_peak_velocity_m_s),
            "m/s",
        ),
        (
            "hoist peak |l''|".into(),
            num(*hoist_peak_acceleration_m_s2),
            "m/s^2",
        ),
    ];
    if let Some(n) = newton_iterations {
        rows.push(("newton iterations".into(), n.to_string(), ""));
    }
    rows
}

fn print_csv(v: &serde_json::Value) -> Result<(), CliError> {
    let serde_json::Value::Object(map) = v else {
        return Ok(());
    };
    let io = |e: csv::Error| CliError::Io {
        path: "stdout".into(),
        source: e.into(),
    };
    let mut w = csv::Writer::from_writer(crate::embed::stdout());
    w.write_record(map.keys()).map_err(io)?;
    w.write_record(map.values().map(|x| match x {
        serde_json::Value::Null => String::new(),
        serde_json::Value::String(s) => s.clone(),
        other => other.to_string(),
    }))
    .map_err(io)?;
    w.flush().map_err(|source| CliError::Io {
        path: "stdout".into(),
        source,
    })
}

fn print_report(r: &HoistReport, g: f64) -> Result<(), CliError> {
    emit(&format!(
        "simulate {}: hanging crane hoisting l = {} -> {} m over [{}, {}] s, g = {} m/s^2, d = {} m, tf = {} s\n  integrator dop853 rtol {} atol {}, deviation formulation\n",
        r.design,
        number_text(r.rope_length_m),
        number_text(r.rope_length_final_m),
        number_text(r.hoist_start_s),
        number_text(r.hoist_end_s),
        number_text(g),
        number_text(r.d_m),
        number_text(r.tf_s),
        number_text(r.rtol),
        number_text(r.atol),
    ))?;
    let theta = match (r.fell, r.fictitious_angle_deg) {
        (true, _) => "undefined (the load fell)".to_string(),
        (false, Some(d)) => format!("{} deg", num(d)),
        (false, None) => "out of range".to_string(),
    };
    let rows: Vec<(String, String, &str)> = vec![
        ("fictitious angle (final length)".into(), theta, ""),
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
            num(r.linear_theta_final_rad),
            "rad",
        ),
        (
            "linear theta'(tf)".into(),
            num(r.linear_theta_dot_final_rad_s),
            "rad/s",
        ),
        ("rope length at tf".into(), num(r.rope_length_final_m), "m"),
        (
            "hoist peak |l'|".into(),
            num(r.hoist_peak_velocity_m_s),
            "m/s",
        ),
        (
            "hoist peak |l''|".into(),
            num(r.hoist_peak_acceleration_m_s2),
            "m/s^2",
        ),
        ("x0(tf)".into(), num(r.cart_final_m), "m"),
        ("peak |x0'|".into(), num(r.peak_velocity_m_s), "m/s"),
        ("peak |x0''|".into(), num(r.peak_acceleration_m_s2), "m/s^2"),
        ("peak |x0'''|".into(), num(r.peak_jerk_m_s3), "m/s^3"),
        ("min x0".into(), num(r.cart_min_m), "m"),
        ("max x0".into(), num(r.cart_max_m), "m"),
    ];
    print_table("results", &rows)
}

/// The trace: `simulate`'s columns and the rope's `l_m, l_dot_m_s, l_ddot_m_s2`.
fn write_trace(
    path: &Path,
    motion: &dyn CartMotion,
    rope: &sta_core::HoistProfile,
    trace: &sta_sim::HoistTrace,
) -> Result<(), CliError> {
    let io = |e: csv::Error| CliError::Io {
        path: path.display().to_string(),
        source: e.into(),
    };
    let mut w = csv::Writer::from_writer(crate::sink::open(path)?);
    w.write_record([
        "t",
        "x0",
        "v",
        "a",
        "theta",
        "theta_dot",
        "theta_linear",
        "l_m",
        "l_dot_m_s",
        "l_ddot_m_s2",
    ])
    .map_err(io)?;
    for i in 0..trace.t.len() {
        let t = trace.t[i];
        let (c, l) = (motion.cart(t), rope.state(t));
        let row = [
            t,
            c.position,
            c.velocity,
            c.acceleration,
            trace.theta[i],
            trace.theta_dot[i],
            trace.theta_linear[i],
            l.position,
            l.velocity,
            l.acceleration,
        ];
        w.write_record(row.iter().map(|v| format!("{v:e}")))
            .map_err(io)?;
    }
    w.flush().map_err(|source| CliError::Io {
        path: path.display().to_string(),
        source,
    })
}
