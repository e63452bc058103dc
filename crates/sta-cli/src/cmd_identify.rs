//! `sta identify --trace FILE.csv`: the plant fitted from a measured swing, free or forced by
//! the cart's measured motion (`sta_identify`, `docs/theory.md` §14.1): the modes (ω, ζ) with
//! 95 % intervals and, for one
//! link, its effective length and joint damping, written with `--save-plant FILE.json` as the
//! plant description every command takes with `--plant-file`.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use sta_identify::{identify, IdentifyError, IdentifySettings, PlantFile, Trace};

use crate::args::{FloatList, Format};
use crate::error::CliError;
use crate::output::{num, print_json, print_table, to_json};
use crate::sink;

/// Arguments of `sta identify`.
#[derive(Debug, Clone, Args)]
#[command(
    after_help = "Example:\n  sta identify --trace swing.csv --m 2 --save-plant crane.json\n  \
                        sta design --plant-file crane.json --d 2 --tf 6"
)]
pub struct IdentifyArgs {
    /// The measured swing: CSV with a header of names with units — `t_s` and `theta_deg` or
    /// `theta_rad` (`theta1_…`, `theta2_…` for a chain), or the load's position `x_load_m`;
    /// optionally the cart's measured position `x_m` (one link: the swing it forces is
    /// fitted); lines starting with `#` are comments.
    #[arg(long, value_name = "FILE.csv")]
    trace: PathBuf,
    /// Links: 1 fits the exact free swing (length, damping), 2 a hanging double's two modes.
    #[arg(long, default_value_t = 1)]
    links: usize,
    /// Link masses, kg (the damping in N m s/rad is for them; default 1).
    #[arg(long, value_parser = crate::args::parse_list, allow_negative_numbers = true)]
    m: Option<FloatList>,
    /// Gravity g, m/s².
    #[arg(long, default_value_t = sta_core::STANDARD_GRAVITY, allow_negative_numbers = true)]
    g: f64,
    /// Write the identified plant (one link) to FILE.json, for `--plant-file`.
    #[arg(long, value_name = "FILE.json")]
    save_plant: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    format: Format,
}

fn err(e: IdentifyError) -> CliError {
    match e {
        IdentifyError::NoFit(_) => CliError::Numerical(e.to_string()),
        _ => CliError::Usage(e.to_string()),
    }
}

/// Runs `sta identify`.
pub fn run(args: &IdentifyArgs) -> Result<(), CliError> {
    let text = std::fs::read_to_string(&args.trace).map_err(|e| sink::io_err(&args.trace, e))?;
    let trace = Trace::parse(&text).map_err(err)?;
    let settings = IdentifySettings {
        g: args.g,
        links: args.links,
        masses: args.m.as_ref().map(|m| m.0.clone()).unwrap_or_default(),
    };
    let found = identify(&trace, &settings).map_err(err)?;
    if let Some(path) = &args.save_plant {
        let plant = found.plant.clone().ok_or_else(|| {
            CliError::Usage(
                "--save-plant: a chain's lengths are not identified from its modes (one link only)"
                    .into(),
            )
        })?;
        let file = PlantFile::new(plant, Some(found.report.clone()));
        let json =
            serde_json::to_string_pretty(&file).map_err(|e| CliError::Numerical(e.to_string()))?;
        let mut w = sink::open(path)?;
        writeln!(w, "{json}")
            .and_then(|()| w.flush())
            .map_err(|e| sink::io_err(path, e))?;
    }
    let r = &found.report;
    match args.format {
        Format::Json => print_json(&to_json(r)?),
        Format::Csv => {
            let mut s = String::from("quantity,value,std,lo95,hi95,unit\n");
            let mut row = |name: String, e: &sta_identify::Estimate, unit: &str| {
                s.push_str(&format!(
                    "{name},{:e},{:e},{:e},{:e},{unit}\n",
                    e.value, e.std, e.lo, e.hi
                ));
            };
            for (k, m) in r.modes.iter().enumerate() {
                row(format!("omega{}", k + 1), &m.omega_rad_s, "rad/s");
                row(format!("zeta{}", k + 1), &m.zeta, "");
            }
            for (k, e) in r.length_m.iter().enumerate() {
                row(format!("l{}", k + 1), e, "m");
            }
            for (k, e) in r.damping_n_m_s_rad.iter().enumerate() {
                row(format!("damping{}", k + 1), e, "N m s/rad");
            }
            let mut out = crate::embed::stdout();
            out.write_all(s.as_bytes())
                .map_err(|e| sink::io_err(std::path::Path::new("-"), e))
        }
        Format::Table => {
            let ci = |e: &sta_identify::Estimate| {
                format!("{}  (95 %: {} to {})", num(e.value), num(e.lo), num(e.hi))
            };
            let mut rows = vec![("model".to_owned(), r.model.clone(), "")];
            for (k, m) in r.modes.iter().enumerate() {
                rows.push((format!("omega {}", k + 1), ci(&m.omega_rad_s), "rad/s"));
                rows.push((format!("zeta {}", k + 1), ci(&m.zeta), ""));
            }
            for e in &r.length_m {
                rows.push(("length".into(), ci(e), "m"));
            }
            for (e, m) in r.damping_n_m_s_rad.iter().zip(&r.mass_kg) {
                rows.push((format!("damping (m = {} kg)", num(*m)), ci(e), "N m s/rad"));
            }
            rows.push(("largest |theta|".into(), num(r.amplitude_deg), "deg"));
            rows.push((
                "residual std".into(),
                num(r.residual_std),
                if r.residual_unit == "m" { "m" } else { "rad" },
            ));
            rows.push(("samples".into(), r.samples.to_string(), ""));
            rows.push(("iterations".into(), r.iterations.to_string(), ""));
            print_table("identified plant", &rows)
        }
    }
}
