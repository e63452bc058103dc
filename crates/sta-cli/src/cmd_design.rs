//! `sta design`: the coefficients of a design, its conditions and the cart's figures.

use clap::Args;
use sta_core::CartFigures;
pub use sta_design::report::cart_json;
use sta_design::{DesignSpec, PlantSpec};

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
    #[command(flatten)]
    grid: crate::drive_grid::SampleRateArgs,
    /// Tolerance on the final excitation Θ on the exact model, degrees: the design is
    /// simulated on the exact model and beyond this a warning line names what holds instead.
    #[arg(long, value_name = "DEG", default_value_t = sta_design::DEFAULT_THETA_FINAL_MAX_DEG, allow_negative_numbers = true)]
    theta_final_max: f64,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    format: Format,
    /// Also write the design to this file (JSON) for `simulate --load` and `export --load`;
    /// `-` writes it to standard output instead of the report.
    #[arg(long, value_name = "FILE")]
    save: Option<std::path::PathBuf>,
}

/// The `params` object common to `design` and `simulate`: `l` (and for a chain `m`), `d`,
/// `tf`, `g`, `system` and the design choice ([`sta_design::report::design_params`]).
pub fn params(plant: &PlantSpec, mv: &MoveArgs, choice: &DesignChoice) -> serde_json::Value {
    let spec = DesignSpec::new(plant.clone(), mv.d, mv.tf).with_choice(choice.choice());
    sta_design::report::design_params(&spec)
}

/// The cart figures, or an error (exit 4) when one cannot be computed: a figure that
/// overflows is an error, never a `-` in a table or a null in JSON
/// ([`sta_design::report::measured`]).
pub fn measured(motion: &dyn sta_core::CartMotion) -> Result<CartFigures, CliError> {
    Ok(sta_design::report::measured(motion)?)
}

/// Cart figures as table rows.
pub fn cart_rows(f: &CartFigures) -> Vec<(String, String, &'static str)> {
    // a position or speed at rounding level of the move's own scale prints as 0 (a crane's
    // cart range starts at 2e-34 m, which is 0 m)
    let xs = f.min_position.abs().max(f.max_position.abs());
    let at_scale = |v: f64, scale: f64| num(if v.abs() <= 1e-12 * scale { 0.0 } else { v });
    vec![
        ("cart at tf".into(), at_scale(f.final_position, xs), "m"),
        (
            "cart velocity at tf".into(),
            at_scale(f.final_velocity, f.peak_velocity),
            "m/s",
        ),
        ("peak |velocity|".into(), num(f.peak_velocity), "m/s"),
        (
            "peak |acceleration|".into(),
            num(f.peak_acceleration),
            "m/s^2",
        ),
        ("peak |jerk|".into(), num(f.peak_jerk), "m/s^3"),
        (
            "cart range".into(),
            format!(
                "[{}, {}]",
                at_scale(f.min_position, xs),
                at_scale(f.max_position, xs)
            ),
            "m",
        ),
    ]
}

/// Runs `sta design`.
pub fn run(args: &DesignArgs) -> Result<(), CliError> {
    let plant = args.model.spec()?;
    let mut mv = args.mv.clone();
    mv.tf = args.grid.round_tf(mv.tf)?;
    crate::exact_check::validate_tolerance(args.theta_final_max)?;
    let resolved = crate::source::Resolved {
        plant,
        mv: mv.clone(),
        choice: args.choice.clone(),
    };
    let designed = resolved.design()?;
    let plant = &resolved.plant;
    if let Some(note) = args.grid.note(args.mv.tf, mv.tf) {
        crate::output::say(&note);
    }
    if let Some(path) = &args.save {
        crate::source::save(path, &resolved, &designed)?;
        if crate::sink::is_stdout(path) {
            return Ok(());
        }
    }
    let figures = measured(designed.motion())?;
    let range = crate::cmd_sensitivity::range_rows(&designed);
    let sim = sta_sim::Simulator::new(sta_sim::SimSettings::default())?;
    let check = crate::exact_check::check(&designed, plant, None, &sim, args.theta_final_max)?;
    let printed = match args.format {
        Format::Json => {
            let mut v = designed.json();
            if let (Some(o), Some(c)) = (v.as_object_mut(), cart_json(&figures).as_object()) {
                o.extend(c.clone());
                o.insert("params".into(), params(plant, &mv, &args.choice));
                o.insert("exact_check".into(), crate::output::to_json(&check)?);
            }
            print_json(&v)
        }
        Format::Csv => print_csv(&designed),
        Format::Table => {
            print_design_table(&designed, plant, &mv)?;
            print_table("cart", &cart_rows(&figures))?;
            print_table("on the exact model", &crate::exact_check::rows(&check))?;
            if range.is_empty() {
                Ok(())
            } else {
                print_table("residual over the range", &range)
            }
        }
    };
    printed?;
    crate::exact_check::warn(&check, &designed);
    Ok(())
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

/// `pendulum` for one link, `N-link chain` for more.
pub fn plant_noun(plant: &PlantSpec) -> String {
    plant.noun()
}

/// `inverted double pendulum, l = 1,0.8 m, m = 1,1 kg`: the plant as the titles of pictures
/// name it.
pub fn plant_text(plant: &PlantSpec) -> String {
    format!(
        "{} {}, {}",
        plant.system,
        plant_noun(plant),
        plant.parameters_text()
    )
}

pub use sta_design::list_text;

/// `, m = 1,1 kg` for a chain, nothing for one link.
pub fn masses_text(plant: &PlantSpec) -> String {
    match plant.values("m") {
        Ok(m) if plant.links() > 1 => format!(", m = {} kg", list_text(&m)),
        _ => String::new(),
    }
}

/// The design part of the table output.
pub fn print_design_table(
    designed: &Designed,
    plant: &PlantSpec,
    mv: &MoveArgs,
) -> Result<(), CliError> {
    use std::fmt::Write as _;
    let mut o = String::new();
    let v = designed.json();
    let _ = writeln!(
        o,
        "design {}: {} {}, {}, g = {} m/s^2, d = {} m, tf = {} s",
        designed.name(),
        plant.system,
        plant_noun(plant),
        plant.parameters_text(),
        plant.g,
        mv.d,
        mv.tf
    );
    let output = match v["coefficients_of"].as_str() {
        Some("z") => "z: tau^k coeff [m]",
        _ => "alpha: tau^k coeff [m]",
    };
    if let Some(alpha) = v["coefficients"].as_array() {
        let cart = v["cart_coefficients"]
            .as_array()
            .cloned()
            .unwrap_or_default();
        let _ = writeln!(
            o,
            "  {:>3}  {:>24}  {:>24}",
            "k", output, "x0: tau^k coeff [m]"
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
