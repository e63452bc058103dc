//! The hoist's options (`--l-final`, `--hoist-start`, `--hoist-end`, `--hoist-v-max`,
//! `--hoist-a-max`, `docs/theory.md` §11.1) and `sta simulate` of a hoisting move.
//!
//! A `--l-final` equal to `--l` is no hoisting at all: the command then takes its usual path,
//! so its figures are today's to the bit.

use std::path::Path;

use clap::Args;
use sta_core::{number_text, CartMotion, Move};
use sta_design::hoist::{design_hoist, HoistReport, HoistSpec, TrolleyLimits};

use crate::args::{Format, MethodArg, SimArgs, SystemArg};
use crate::error::CliError;
use crate::output::{emit, num, print_json, print_table, to_json};
use crate::source::DesignSource;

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
    /// The hoist for a move starting at length `l0` (m) of duration `tf` (s), or `None` when
    /// the length does not change.
    pub fn spec(&self, l0: f64, tf: f64) -> Option<HoistSpec> {
        let l1 = self.l_final?;
        // the same length: today's single-input path, untouched
        if l1 == l0 {
            return None;
        }
        Some(HoistSpec {
            l0,
            l1,
            start: self.hoist_start.unwrap_or(0.0),
            end: self.hoist_end.unwrap_or(tf),
            v_max: self.hoist_v_max,
            a_max: self.hoist_a_max,
        })
    }

    /// Whether hoisting was asked for (and the length changes).
    pub fn active(&self, source: &DesignSource) -> bool {
        let l0 = first_length(source);
        match (self.l_final, l0) {
            (Some(l1), Some(l0)) => l1 != l0,
            (Some(_), None) => true,
            _ => false,
        }
    }
}

/// The design plant's first length, m, when it has one (asked of its plant kind).
fn first_length(source: &DesignSource) -> Option<f64> {
    let plant = source.model.spec().ok()?;
    plant.values("l").ok()?.first().copied()
}

/// The design options a hoisting move does not take, refused by name.
fn refuse_unsupported(source: &DesignSource, sim: &SimArgs) -> Result<(), CliError> {
    let c = &source.choice;
    let refusals = [
        (source.load.is_some(), "--load (a design file has no hoist)"),
        (
            c.robust,
            "--robust (a length offset of the load below the hook is not designed for yet)",
        ),
        (c.objective.is_some(), "--objective (the design is unique)"),
        (
            c.j_max.is_some() || c.x_min.is_some() || c.x_max.is_some(),
            "--j-max, --x-min, --x-max (only --v-max and --a-max are checked)",
        ),
        (c.f_max.is_some(), "--f-max"),
        (c.theta_max.is_some(), "--theta-max"),
        (c.insensitive.is_some(), "--insensitive"),
        (
            sim.mismatched(),
            "--plant-* (the simulated rope is the designed one)",
        ),
        (
            sim.method != MethodArg::Dop853,
            "--method (the hoisting crane is integrated by dop853)",
        ),
        (
            sim.high_accuracy,
            "--high-accuracy (the exact run is in the deviation form already)",
        ),
        (
            source.model.bodies.plant.is_some(),
            "--plant (the hoisting crane is a single hanging link: --l)",
        ),
    ];
    match refusals.iter().find(|(given, _)| *given) {
        Some((_, what)) => Err(CliError::Usage(format!(
            "with hoisting (--l-final), {what} is not available"
        ))),
        None => Ok(()),
    }
}

/// `sta simulate` of a hoisting move.
pub fn simulate(
    source: &DesignSource,
    hoist: &HoistArgs,
    sim: &SimArgs,
    format: Format,
    trace: Option<(&Path, usize)>,
) -> Result<(), CliError> {
    refuse_unsupported(source, sim)?;
    let plant = source.model.spec()?;
    let l =
        match plant.values("l")?.as_slice() {
            [l] => *l,
            _ => return Err(CliError::Usage(
                "hoisting (--l-final) takes a single link: one --l, the rope's length at the start"
                    .into(),
            )),
        };
    if source.model.system != SystemArg::Hanging {
        return Err(CliError::Usage(
            "hoisting (--l-final) is for the hanging crane: give --system hanging".into(),
        ));
    }
    let missing = |name: &str| CliError::Usage(format!("missing --{name}"));
    let (d, tf) = (
        source.d.ok_or_else(|| missing("d"))?,
        source.tf.ok_or_else(|| missing("tf"))?,
    );
    let mv = Move::new(d, tf)?;
    let exact = match source.choice.ansatz.as_deref() {
        None | Some("poly7") => false,
        Some("exact") => true,
        Some(other) => {
            return Err(CliError::Usage(format!(
                "with hoisting (--l-final), --ansatz {other} is not available: the load path \
                 d·a1 (the default) or exact"
            )))
        }
    };
    let spec = hoist.spec(l, tf).ok_or_else(|| missing("l-final"))?;
    let g = source.model.g;
    let limits = TrolleyLimits {
        v_max: source.choice.v_max,
        a_max: source.choice.a_max,
    };
    let designed = design_hoist(mv, &spec, g, exact, limits)?;
    let settings = *sim.simulator()?.settings();
    let points = trace.map_or(0, |(_, n)| n);
    let (outcome, traced) =
        sta_sim::simulate_hoist(designed.motion(), designed.rope(), g, &settings, points)?;
    if let Some((path, _)) = trace {
        write_trace(path, designed.motion(), designed.rope(), &traced)?;
        if crate::sink::is_stdout(path) {
            return outcome.fell_at.map_or(Ok(()), |t| Err(CliError::Fell(t)));
        }
    }
    let report = HoistReport::new(&designed, &outcome, (settings.rtol, settings.atol));
    match format {
        Format::Json => print_json(&to_json(&report)?)?,
        Format::Csv => print_csv(&to_json(&report)?)?,
        Format::Table => print_report(&report, g)?,
    }
    outcome.fell_at.map_or(Ok(()), |t| Err(CliError::Fell(t)))
}

fn print_csv(v: &serde_json::Value) -> Result<(), CliError> {
    let serde_json::Value::Object(map) = v else {
        return Ok(());
    };
    let io = |e: csv::Error| CliError::Io {
        path: "stdout".into(),
        source: e.into(),
    };
    let mut w = csv::Writer::from_writer(std::io::stdout());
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
