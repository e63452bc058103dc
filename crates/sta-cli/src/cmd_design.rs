//! `sta design`: the coefficients of a design, its conditions and the cart's figures.

use clap::Args;
use serde_json::json;
use sta_core::{CartFigures, Pendulum};

use crate::args::{Format, ModelArgs, MoveArgs};
use crate::design::{DesignChoice, Designed};
use crate::error::CliError;
use crate::output::{emit, num, print_json, print_table};

/// Arguments of `sta design`.
#[derive(Debug, Clone, Args)]
pub struct DesignArgs {
    #[command(flatten)]
    model: ModelArgs,
    #[command(flatten)]
    mv: MoveArgs,
    #[command(flatten)]
    choice: DesignChoice,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    format: Format,
}

/// The `params` object common to `design` and `simulate`.
pub fn params(
    model: &ModelArgs,
    mv: &MoveArgs,
    choice: &DesignChoice,
    pendulum: &Pendulum,
) -> serde_json::Value {
    let mut p = json!({
        "l": pendulum.l(), "d": mv.d, "tf": mv.tf, "g": pendulum.g(),
        "system": pendulum.orientation().as_str(),
    });
    let _ = model;
    if let (Some(p), Some(c)) = (p.as_object_mut(), choice.params().as_object()) {
        p.extend(c.clone());
    }
    p
}

/// The cart figures as JSON keys.
pub fn cart_json(f: &CartFigures) -> serde_json::Value {
    json!({
        "cart_final_m": f.final_position,
        "cart_final_velocity_m_s": f.final_velocity,
        "peak_velocity_m_s": f.peak_velocity,
        "peak_acceleration_m_s2": f.peak_acceleration,
        "peak_jerk_m_s3": f.peak_jerk,
        "cart_min_m": f.min_position,
        "cart_max_m": f.max_position,
    })
}

/// The cart figures, or an error (exit 4) when one cannot be computed: a figure that
/// overflows is an error, never a `-` in a table or a null in JSON.
pub fn measured(motion: &dyn sta_core::CartMotion) -> Result<CartFigures, CliError> {
    let f = CartFigures::measure(motion, CartFigures::DEFAULT_POINTS);
    let all = [
        ("peak velocity", f.peak_velocity),
        ("peak acceleration", f.peak_acceleration),
        ("peak jerk", f.peak_jerk),
        ("lowest cart position", f.min_position),
        ("highest cart position", f.max_position),
        ("final cart position", f.final_position),
        ("final cart velocity", f.final_velocity),
    ];
    match all.iter().find(|(_, v)| !v.is_finite()) {
        Some((name, v)) => Err(CliError::Core(sta_core::CoreError::Numerical(format!(
            "the {name} of the cart cannot be computed in double precision ({v:e})"
        )))),
        None => Ok(f),
    }
}

/// Cart figures as table rows.
pub fn cart_rows(f: &CartFigures) -> Vec<(String, String, &'static str)> {
    vec![
        ("cart at tf".into(), num(f.final_position), "m"),
        ("cart velocity at tf".into(), num(f.final_velocity), "m/s"),
        ("peak |velocity|".into(), num(f.peak_velocity), "m/s"),
        (
            "peak |acceleration|".into(),
            num(f.peak_acceleration),
            "m/s^2",
        ),
        ("peak |jerk|".into(), num(f.peak_jerk), "m/s^3"),
        (
            "cart range".into(),
            format!("[{}, {}]", num(f.min_position), num(f.max_position)),
            "m",
        ),
    ]
}

/// Runs `sta design`.
pub fn run(args: &DesignArgs) -> Result<(), CliError> {
    let pendulum = args.model.pendulum()?;
    let mv = args.mv.movement()?;
    let designed = args.choice.design(pendulum, mv)?;
    let figures = measured(designed.motion())?;
    match args.format {
        Format::Json => {
            let mut v = designed.json();
            if let (Some(o), Some(c)) = (v.as_object_mut(), cart_json(&figures).as_object()) {
                o.extend(c.clone());
                o.insert(
                    "params".into(),
                    params(&args.model, &args.mv, &args.choice, &pendulum),
                );
            }
            print_json(&v)
        }
        Format::Csv => print_csv(&designed),
        Format::Table => {
            print_design_table(&designed, &pendulum, &args.mv)?;
            print_table("cart", &cart_rows(&figures))
        }
    }
}

fn print_csv(designed: &Designed) -> Result<(), CliError> {
    let v = designed.json();
    let list = |k: &str| -> Vec<f64> {
        v[k].as_array()
            .map(|a| a.iter().filter_map(|x| x.as_f64()).collect())
            .unwrap_or_default()
    };
    let (alpha, cart, basis) = (
        list("coefficients"),
        list("cart_coefficients"),
        list("basis_coefficients"),
    );
    let mut w = csv::Writer::from_writer(std::io::stdout());
    let io = |e: csv::Error| CliError::Io {
        path: "stdout".into(),
        source: e.into(),
    };
    w.write_record([
        "k",
        "basis_coefficient",
        "alpha_coefficient_m",
        "cart_coefficient_m",
    ])
    .map_err(io)?;
    let n = alpha.len().max(cart.len()).max(basis.len());
    let cell = |x: &[f64], k: usize| x.get(k).map(|v| format!("{v:e}")).unwrap_or_default();
    for k in 0..n {
        w.write_record([
            k.to_string(),
            cell(&basis, k),
            cell(&alpha, k),
            cell(&cart, k),
        ])
        .map_err(io)?;
    }
    w.flush().map_err(|source| CliError::Io {
        path: "stdout".into(),
        source,
    })
}

/// The design part of the table output.
pub fn print_design_table(
    designed: &Designed,
    pendulum: &Pendulum,
    mv: &MoveArgs,
) -> Result<(), CliError> {
    use std::fmt::Write as _;
    let mut o = String::new();
    let v = designed.json();
    let _ = writeln!(
        o,
        "design {}: {} pendulum, l = {} m, g = {} m/s^2, d = {} m, tf = {} s",
        designed.name(),
        pendulum.orientation(),
        pendulum.l(),
        pendulum.g(),
        mv.d,
        mv.tf
    );
    if let Some(alpha) = v["coefficients"].as_array() {
        let cart = v["cart_coefficients"]
            .as_array()
            .cloned()
            .unwrap_or_default();
        let _ = writeln!(
            o,
            "  {:>3}  {:>24}  {:>24}",
            "k", "alpha: tau^k coeff [m]", "x0: tau^k coeff [m]"
        );
        for k in 0..alpha.len().max(cart.len()) {
            let f = |a: Option<&serde_json::Value>| {
                a.and_then(|x| x.as_f64())
                    .map(|x| format!("{x:.12e}"))
                    .unwrap_or_default()
            };
            let _ = writeln!(
                o,
                "  {k:>3}  {:>24}  {:>24}",
                f(alpha.get(k)),
                f(cart.get(k))
            );
        }
    } else if let Some(b) = v["basis_coefficients"].as_array() {
        let list: Vec<String> = b
            .iter()
            .filter_map(|x| x.as_f64())
            .map(|x| format!("{x:.6e}"))
            .collect();
        let _ = writeln!(o, "  basis coefficients [m]: {}", list.join(", "));
    }
    if let Some(conds) = v["conditions"].as_array() {
        let _ = writeln!(o, "  conditions (residual):");
        for c in conds {
            let _ = writeln!(
                o,
                "    {:<24} {:+.3e}",
                c["name"].as_str().unwrap_or(""),
                c["residual"].as_f64().unwrap_or(f64::NAN)
            );
        }
    }
    if let Some(k) = v["condition_number"].as_f64() {
        let _ = writeln!(o, "  condition number  {}", num(k));
    }
    for key in ["identically_met", "redundant"] {
        if let Some(list) = v[key].as_array().filter(|a| !a.is_empty()) {
            let names: Vec<&str> = list.iter().filter_map(|x| x.as_str()).collect();
            let _ = writeln!(o, "  {}  {}", key.replace('_', " "), names.join(", "));
        }
    }
    if let Some(obj) = v["objective"].as_str() {
        let _ = writeln!(
            o,
            "  objective  {obj} = {}",
            num(v["objective_value"].as_f64().unwrap_or(f64::NAN))
        );
    }
    emit(&o)
}
