//! `sta design`: the coefficients of a design, its conditions and the cart's figures.

use clap::Args;
use sta_core::CartFigures;
use sta_design::report::{checked_design_report, CartReport, DesignFigures, DesignReport};
use sta_design::{DesignSpec, PlantSpec};

use crate::args::{Format, ModelArgs, MoveArgs};
use crate::design::DesignChoice;
use crate::error::CliError;
use crate::output::{emit, num, print_json, print_table};

/// Arguments of `sta design`.
#[derive(Debug, Clone, Args)]
pub struct DesignArgs {
    #[command(flatten)]
    model: ModelArgs,
    #[command(flatten)]
    mv: crate::crane2d_args::MoveAxes,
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
    /// Also write the design to this file (JSON) for the `--load` of simulate, export, track,
    /// animate, plot and sensitivity; `-` writes it to standard output instead of the report.
    #[arg(long, value_name = "FILE")]
    save: Option<std::path::PathBuf>,
}

/// The `params` object common to `design` and `simulate`: `l` (and for a chain `m`), `d`,
/// `tf`, `g`, `system` and the design choice ([`sta_design::report::design_params`]).
pub fn params(
    plant: &PlantSpec,
    mv: &MoveArgs,
    choice: &DesignChoice,
) -> sta_design::report::DesignParams {
    let spec = DesignSpec::new(plant.clone(), mv.d, mv.tf).with_choice(choice.choice());
    sta_design::report::design_params(&spec)
}

/// The cart figures, or an error (exit 4) when one cannot be computed: a figure that
/// overflows is an error, never a `-` in a table or a null in JSON
/// ([`sta_design::report::measured`]).
pub fn measured(motion: &dyn sta_core::CartMotion) -> Result<CartFigures, CliError> {
    Ok(sta_design::report::measured(motion)?)
}

/// The force on the cart as one table line (`docs/theory.md` §10), `prefix` naming the model
/// (`""` for the exact one, `"linear "`); no line without a force.
pub fn force_rows(
    prefix: &str,
    force: Option<&sta_sim::ForceFigures>,
) -> Vec<(String, String, &'static str)> {
    force
        .map(|f| {
            (
                format!("{prefix}force: peak, rms"),
                format!(
                    "{}, {} N; positive work {} J; ∫F² dt {} N^2 s",
                    num(f.peak_force_n),
                    num(f.force_rms_n),
                    num(f.positive_work_j),
                    num(f.force_energy_n2_s)
                ),
                "",
            )
        })
        .into_iter()
        .collect()
}

/// Cart figures as table rows.
pub fn cart_rows(c: &CartReport) -> Vec<(String, String, &'static str)> {
    // a position or speed at rounding level of the move's own scale prints as 0 (a crane's
    // cart range starts at 2e-34 m, which is 0 m)
    let xs = c.cart_min_m.abs().max(c.cart_max_m.abs());
    let at_scale = |v: f64, scale: f64| num(if v.abs() <= 1e-12 * scale { 0.0 } else { v });
    vec![
        ("cart at tf".into(), at_scale(c.cart_final_m, xs), "m"),
        (
            "cart velocity at tf".into(),
            at_scale(c.cart_final_velocity_m_s, c.peak_velocity_m_s),
            "m/s",
        ),
        ("peak |velocity|".into(), num(c.peak_velocity_m_s), "m/s"),
        (
            "peak |acceleration|".into(),
            num(c.peak_acceleration_m_s2),
            "m/s^2",
        ),
        ("peak |jerk|".into(), num(c.peak_jerk_m_s3), "m/s^3"),
        (
            "cart range".into(),
            format!(
                "[{}, {}]",
                at_scale(c.cart_min_m, xs),
                at_scale(c.cart_max_m, xs)
            ),
            "m",
        ),
    ]
}

/// Runs `sta design`.
pub fn run(args: &DesignArgs) -> Result<(), CliError> {
    if let Some(d) = args.mv.d.axes() {
        if args.save.is_some() {
            return Err(CliError::Usage(
                "a 2-D move (--d X,Y) does not take --save (a design file holds a planar \
                 design): export its two axes with sta export --d X,Y"
                    .into(),
            ));
        }
        crate::exact_check::validate_tolerance(args.theta_final_max)?;
        let tf = args.grid.round_tf(args.mv.tf)?;
        let mv = crate::cmd_crane2d::Move2d::new(&args.model, d, tf, &args.choice)?;
        if let Some(note) = args.grid.note(args.mv.tf, tf) {
            crate::output::say(&note);
        }
        return crate::cmd_crane2d::design(&mv, args.format, args.theta_final_max);
    }
    let plant = args.model.spec()?;
    let mut mv = args.mv.planar()?;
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
    let range = crate::cmd_sensitivity::range_rows(&designed);
    // the one report Python's Protocol.report renders too
    let report = checked_design_report(&designed, &resolved.spec(), args.theta_final_max)?;
    let printed = match args.format {
        Format::Json => print_json(&crate::output::to_json(&report)?),
        Format::Csv => print_csv(&report.figures),
        Format::Table => {
            print_design_table(&report, plant)?;
            print_table("cart", &cart_rows(&report.cart))?;
            let rope = crate::hoist_args::rope_rows(&report.figures.method);
            if !rope.is_empty() {
                print_table("rope", &rope)?;
            }
            let ends =
                crate::boundary_args::boundary_rows(report.params.boundary.as_ref(), None, None);
            if !ends.is_empty() {
                print_table("start and end", &ends)?;
            }
            if let Some(check) = &report.exact_check {
                print_table("on the exact model", &crate::exact_check::rows(check))?;
            }
            if range.is_empty() {
                Ok(())
            } else {
                print_table("residual over the range", &range)
            }
        }
    };
    printed?;
    if let Some(check) = &report.exact_check {
        crate::exact_check::warn(check, &designed);
    }
    Ok(())
}

fn print_csv(figures: &DesignFigures) -> Result<(), CliError> {
    let basis = match &figures.basis_coefficients {
        sta_design::report::BasisCoefficients::Basis(b) => b.clone(),
        // shooting's corrections per segment, in order
        sta_design::report::BasisCoefficients::Segments(s) => s.concat(),
    };
    let (alpha, cart) = (
        figures.coefficients.clone().unwrap_or_default(),
        figures.cart_coefficients.clone().unwrap_or_default(),
    );
    let mut w = csv::Writer::from_writer(crate::embed::stdout());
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

/// `inverted double pendulum, l = (1, 0.8) m, m = (1, 1) kg`: the plant as the titles of pictures
/// name it.
pub fn plant_text(plant: &PlantSpec) -> String {
    format!(
        "{} {}, {}",
        plant.system,
        plant_noun(plant),
        plant.parameters_text()
    )
}

/// The design part of the table output: the header, the coefficients (of α, z or θ, and the
/// cart's), the condition residuals, the condition number and the objective, all from the
/// report.
pub fn print_design_table(report: &DesignReport, plant: &PlantSpec) -> Result<(), CliError> {
    use std::fmt::Write as _;
    let mut o = String::new();
    let f = &report.figures;
    let _ = writeln!(
        o,
        "design {}: {} {}, {}, g = {} m/s^2, d = {} m, tf = {} s",
        report.label,
        plant.system,
        plant.noun(),
        plant.parameters_text(),
        plant.g,
        report.params.d,
        report.params.tf.map_or(String::new(), |t| t.to_string())
    );
    let output = format!(
        "{}: tau^k coeff [{}]",
        match f.coefficients_of {
            "z" => "z",
            "theta" => "theta",
            "x_L" => "x_L",
            _ => "alpha",
        },
        f.coefficients_unit()
    );
    if let Some(y) = &f.coefficients {
        let cart = f.cart_coefficients.as_deref().unwrap_or_default();
        let _ = writeln!(
            o,
            "  {:>3}  {:>24}  {:>24}",
            "k", output, "x0: tau^k coeff [m]"
        );
        let cell = |x: Option<&f64>| x.map(|x| format!("{x:.12e}")).unwrap_or_default();
        for k in 0..y.len().max(cart.len()) {
            let _ = writeln!(
                o,
                "  {k:>3}  {:>24}  {:>24}",
                cell(y.get(k)),
                cell(cart.get(k))
            );
        }
    } else {
        let list: Vec<String> = match &f.basis_coefficients {
            sta_design::report::BasisCoefficients::Basis(b) => {
                b.iter().map(|x| format!("{x:.6e}")).collect()
            }
            sta_design::report::BasisCoefficients::Segments(s) => s
                .iter()
                .map(|c| format!("[{:.3e}, {:.3e}, {:.3e}, {:.3e}]", c[0], c[1], c[2], c[3]))
                .collect(),
        };
        let unit = match f.basis_coefficients {
            sta_design::report::BasisCoefficients::Basis(_) => f.coefficients_unit(),
            sta_design::report::BasisCoefficients::Segments(_) => "m/s^2, per segment",
        };
        let _ = writeln!(o, "  basis coefficients [{unit}]: {}", list.join(", "));
    }
    let _ = writeln!(o, "  conditions (residual):");
    for c in &f.conditions {
        let _ = writeln!(o, "    {:<24} {:+.3e}", c.name, c.residual);
    }
    if let Some(k) = f.condition_number {
        let _ = writeln!(o, "  condition number  {}", num(k));
    }
    for (kind, names) in f.named_conditions() {
        if !names.is_empty() {
            let _ = writeln!(o, "  {kind}  {}", names.join(", "));
        }
    }
    if let Some(obj) = &f.objective {
        let _ = writeln!(
            o,
            "  objective  {obj} = {}",
            num(f.objective_value.unwrap_or(f64::NAN))
        );
    }
    emit(&o)
}
