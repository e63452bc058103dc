//! `sta sensitivity`: the exact model's residual Θ (`docs/theory.md` (T3.2), (T7.8)) of one or
//! more designs against the ratio of a plant parameter's true value to its design value — the
//! residual-versus-error curve of input shaping (§7.8) — as a table, CSV, JSON and, with
//! `--out`, a figure; and the residual-over-range rows other commands print for a design made
//! with `--insensitive` (T7.12)–(T7.13).

use std::path::PathBuf;

use clap::Args;
use rayon::prelude::*;
use serde::Serialize;
use sta_design::insensitive::{exact_residual, perturbed, RangeParameter};
use sta_design::{Designed, PlantSpec};
use sta_optim::RangeReport;
use sta_plot::{residual_chart, RangeBound, ResidualCurve};
use sta_sim::{SimSettings, Simulator};

use crate::args::{count, Format, MAX_POINTS};
use crate::cmd_design::plant_text;
use crate::error::CliError;
use crate::output::{cell, emit, say};
use crate::source::{DesignSource, Resolved};

/// Arguments of `sta sensitivity`.
#[derive(Debug, Clone, Args)]
pub struct SensitivityArgs {
    /// The design(s): the options of `sta design`, where --ansatz may list several designs
    /// separated by commas (poly7,bernstein:20), each made with the other options; or --load.
    #[command(flatten)]
    source: DesignSource,
    /// The parameter varied: l (every length), lK (link K's length), g or mK (link K's mass),
    /// K = 1 at the cart.
    #[arg(long, default_value = "l")]
    param: String,
    /// The range of the ratio true/design value, LO:HI.
    #[arg(long, value_name = "LO:HI", default_value = "0.5:1.5")]
    ratio: String,
    /// Ratios sampled over the range, evenly (2 to 100000); one exact simulation each per design.
    #[arg(long, default_value_t = 101)]
    points: usize,
    /// Also each design made without --robust and --insensitive, to show what they buy.
    #[arg(long)]
    also_plain: bool,
    /// Output format of the curves.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    format: Format,
    /// Also draw the curves to this file (.png or .svg).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
}

/// One design's curve.
#[derive(Debug, Clone, Serialize)]
struct Curve {
    label: String,
    /// Θ at each ratio, degrees; null where it fell or left the measure's range.
    theta_deg: Vec<Option<f64>>,
    /// Whether the exact model fell at each ratio.
    fell: Vec<bool>,
    /// The largest Θ over the ratios, degrees (null when some ratio has none).
    max_theta_deg: Option<f64>,
    /// The range of ratios the design was made insensitive over, with its bound.
    #[serde(skip_serializing_if = "Option::is_none")]
    insensitive: Option<Bound>,
    /// The largest Θ over the sampled ratios inside that range, degrees.
    #[serde(skip_serializing_if = "Option::is_none")]
    range_max_theta_deg: Option<f64>,
}

#[derive(Debug, Clone, Copy, Serialize)]
struct Bound {
    ratio_min: f64,
    ratio_max: f64,
    residual_max_deg: f64,
}

#[derive(Debug, Clone, Serialize)]
struct Params {
    parameter: String,
    ratio_min: f64,
    ratio_max: f64,
    points: usize,
    plant: PlantSpec,
    d: f64,
    tf: f64,
}

/// The JSON document of `sta sensitivity`.
#[derive(Debug, Clone, Serialize)]
struct Report {
    params: Params,
    ratio: Vec<f64>,
    designs: Vec<Curve>,
}

/// Parses `LO:HI` of positive ratios, LO < HI.
fn ratio_range(text: &str) -> Result<(f64, f64), CliError> {
    let bad = || {
        CliError::Usage(format!(
            "invalid ratio '{text}': write LO:HI with 0 < LO < HI, e.g. 0.5:1.5"
        ))
    };
    let (a, b) = text.split_once(':').ok_or_else(bad)?;
    let (a, b) = (
        a.trim().parse::<f64>().map_err(|_| bad())?,
        b.trim().parse::<f64>().map_err(|_| bad())?,
    );
    if !(a.is_finite() && b.is_finite() && a > 0.0 && a < b && b <= 100.0) {
        return Err(bad());
    }
    Ok((a, b))
}

/// The designs asked for: one per listed ansatz (and its plain variant), or the loaded one.
fn designs(source: &DesignSource, also_plain: bool) -> Result<Vec<(Resolved, Designed)>, CliError> {
    let base = source.clone();
    let names: Vec<Option<String>> = match &base.choice.ansatz {
        Some(list) if base.load.is_none() => list
            .split(',')
            .map(|s| Some(s.trim().to_string()))
            .collect(),
        other => vec![other.clone()],
    };
    let mut out = Vec::new();
    for name in names {
        let mut src = base.clone();
        src.choice.ansatz = name;
        let (resolved, designed) = src.design()?;
        let constrained = resolved.choice.robust || resolved.choice.insensitive.is_some();
        out.push((resolved, designed));
        if also_plain && constrained && base.load.is_none() {
            let mut plain = src.clone();
            plain.choice.robust = false;
            plain.choice.insensitive = None;
            plain.choice.residual_max = None;
            plain.choice.range_samples = None;
            out.push(plain.design()?);
        }
    }
    Ok(out)
}

/// The exact model's Θ (degrees, `None` beyond range or fallen) and fall of `designed` at each
/// ratio of `parameter`, in parallel over the ratios.
fn curve(
    sim: &Simulator,
    designed: &Designed,
    plant: &PlantSpec,
    parameter: RangeParameter,
    ratios: &[f64],
) -> Result<Vec<(Option<f64>, bool)>, CliError> {
    ratios
        .par_iter()
        .map(|&r| {
            let truth = perturbed(parameter, plant, r)?.build()?;
            exact_residual(sim, designed.motion(), &*truth)
        })
        .collect::<Result<Vec<_>, sta_design::DesignError>>()
        .map_err(CliError::from)
}

/// Runs `sta sensitivity`.
pub fn run(args: &SensitivityArgs) -> Result<(), CliError> {
    if let Some(out) = &args.out {
        crate::cmd_plot::image_kind(out)?;
    }
    let sim = Simulator::new(SimSettings::default())?;
    let report = compute(
        &args.source,
        args.also_plain,
        &sim,
        &args.param,
        &args.ratio,
        args.points,
    )?;
    if let Some(out) = &args.out {
        draw(&report, out)?;
    }
    match args.format {
        Format::Json => {
            let v =
                serde_json::to_value(&report).map_err(|e| CliError::Numerical(e.to_string()))?;
            crate::output::print_json(&v)
        }
        Format::Csv => print_csv(&report),
        Format::Table => print_table(&report),
    }
}

/// `sta plot --sensitivity`: the curve of the design of `source` drawn to `out`.
pub fn plot(
    source: &DesignSource,
    sim: &Simulator,
    param: &str,
    ratio: &str,
    points: usize,
    out: &std::path::Path,
) -> Result<(), CliError> {
    let report = compute(source, false, sim, param, ratio, points)?;
    draw(&report, out)
}

/// The curves of every design of `source` over `points` ratios of `param` in `ratio`.
fn compute(
    source: &DesignSource,
    also_plain: bool,
    sim: &Simulator,
    param: &str,
    ratio: &str,
    points: usize,
) -> Result<Report, CliError> {
    let parameter = RangeParameter::parse(param)?;
    let (lo, hi) = ratio_range(ratio)?;
    let points = count("points", points, 2, MAX_POINTS)?;
    let ratios: Vec<f64> = (0..points)
        .map(|i| lo + (hi - lo) * i as f64 / (points - 1) as f64)
        .collect();
    let designs = designs(source, also_plain)?;
    let first = &designs[0].0;
    let mut curves = Vec::new();
    for (resolved, designed) in &designs {
        // a design between two states: each ratio's run starts at its start state and its Θ is
        // measured against its end state (docs/theory.md (T12.8)–(T12.9))
        let sim = resolved.simulator(*sim)?;
        let values = curve(&sim, designed, &resolved.plant, parameter, &ratios)?;
        let theta: Vec<Option<f64>> = values.iter().map(|v| v.0).collect();
        let max = theta.iter().try_fold(0.0f64, |m, v| v.map(|x| m.max(x)));
        let bound = resolved
            .choice
            .insensitive
            .as_ref()
            .filter(|s| s.parameter == param)
            .map(|s| Bound {
                ratio_min: 1.0 + s.lo,
                ratio_max: 1.0 + s.hi,
                residual_max_deg: resolved.choice.residual_max.unwrap_or(f64::NAN),
            });
        let range_max = bound.and_then(|b| {
            ratios
                .iter()
                .zip(&theta)
                .filter(|(r, _)| **r >= b.ratio_min && **r <= b.ratio_max)
                .try_fold(0.0f64, |m, (_, v)| v.map(|x| m.max(x)))
        });
        // the design's label with what it was made insensitive to (two designs of one basis,
        // with and without the bound, side by side)
        let label = match (
            designed.is_exact(),
            sta_design::Designer::new(resolved.choice.choice()),
        ) {
            (false, Ok(d)) => d.label(&resolved.plant),
            _ => designed.name(),
        };
        curves.push(Curve {
            label,
            theta_deg: theta,
            fell: values.iter().map(|v| v.1).collect(),
            max_theta_deg: max,
            insensitive: bound,
            range_max_theta_deg: range_max,
        });
    }
    Ok(Report {
        params: Params {
            parameter: param.to_string(),
            ratio_min: lo,
            ratio_max: hi,
            points,
            plant: first.plant.clone(),
            d: first.mv.d,
            tf: first.mv.tf,
        },
        ratio: ratios,
        designs: curves,
    })
}

/// A Θ cell: the figure, `fell`, or `>range`.
fn theta_cell(v: Option<f64>, fell: bool) -> String {
    match (v, fell) {
        (_, true) => "fell".into(),
        (Some(x), _) => cell(x),
        (None, _) => ">range".into(),
    }
}

fn print_table(r: &Report) -> Result<(), CliError> {
    use std::fmt::Write as _;
    let mut o = String::new();
    let _ = writeln!(
        o,
        "exact-model Θ (deg) against {} (true) / {} (design): {}, d = {} m, tf = {} s",
        r.params.parameter,
        r.params.parameter,
        plant_text(&r.params.plant),
        r.params.d,
        r.params.tf
    );
    for (i, c) in r.designs.iter().enumerate() {
        let _ = writeln!(o, "  [{}] {}", i + 1, c.label);
    }
    let _ = write!(o, "  {:>9}", "ratio");
    for i in 0..r.designs.len() {
        let _ = write!(o, "  {:>9}", format!("[{}]", i + 1));
    }
    o.push('\n');
    for (k, ratio) in r.ratio.iter().enumerate() {
        let _ = write!(o, "  {:>9}", format!("{ratio:.4}"));
        for c in &r.designs {
            let _ = write!(o, "  {:>9}", theta_cell(c.theta_deg[k], c.fell[k]));
        }
        o.push('\n');
    }
    for (i, c) in r.designs.iter().enumerate() {
        if let (Some(b), Some(m)) = (c.insensitive, c.range_max_theta_deg) {
            let _ = writeln!(
                o,
                "  [{}] max Θ over {:.4}..{:.4}: {} deg (bound {} deg)",
                i + 1,
                b.ratio_min,
                b.ratio_max,
                cell(m),
                b.residual_max_deg
            );
        }
    }
    emit(&o)
}

fn print_csv(r: &Report) -> Result<(), CliError> {
    let mut w = csv::Writer::from_writer(crate::embed::stdout());
    let io = |e: csv::Error| CliError::Io {
        path: "stdout".into(),
        source: e.into(),
    };
    let mut header = vec!["ratio".to_string()];
    header.extend(r.designs.iter().map(|c| format!("theta_deg {}", c.label)));
    w.write_record(&header).map_err(io)?;
    for (k, ratio) in r.ratio.iter().enumerate() {
        let mut row = vec![format!("{ratio:e}")];
        row.extend(r.designs.iter().map(|c| match (c.theta_deg[k], c.fell[k]) {
            (_, true) => "fell".to_string(),
            (Some(x), _) => format!("{x:e}"),
            (None, _) => "out_of_range".to_string(),
        }));
        w.write_record(&row).map_err(io)?;
    }
    w.flush().map_err(|source| CliError::Io {
        path: "stdout".into(),
        source,
    })
}

fn draw(r: &Report, out: &std::path::Path) -> Result<(), CliError> {
    let curves: Vec<ResidualCurve> = r
        .designs
        .iter()
        .map(|c| ResidualCurve {
            label: c.label.clone(),
            ratio: r.ratio.clone(),
            theta_deg: c.theta_deg.clone(),
        })
        .collect();
    let bounds: Vec<RangeBound> = r
        .designs
        .iter()
        .filter_map(|c| c.insensitive)
        .map(|b| RangeBound {
            lo: b.ratio_min,
            hi: b.ratio_max,
            deg: b.residual_max_deg,
        })
        .collect();
    let title = format!(
        "{}, d = {} m, tf = {} s",
        plant_text(&r.params.plant),
        r.params.d,
        r.params.tf
    );
    let chart = residual_chart(title, &r.params.parameter, &curves, &bounds);
    crate::cmd_plot::write_chart(&chart, out)
}

/// The table rows of a design's residual over its range (nothing for a design without one);
/// when the exact model exceeds the bound, one `warning:` line on stderr says so (the design
/// stands: exit 0, with `exact_met` false in the report).
pub fn range_rows(designed: &Designed) -> Vec<(String, String, &'static str)> {
    let Some(report) = designed.optimiser() else {
        return Vec::new();
    };
    let Some(range) = &report.range else {
        return Vec::new();
    };
    if range.exact_met() == Some(false) {
        let worst = match range.exact_max_deg {
            Some(v) if v.is_finite() => format!("{v:.4} deg"),
            _ => "more than the measure's range (or a fall)".into(),
        };
        say(&format!(
            "warning: the exact model leaves {worst} at {} ratio {} where {} deg was asked \
             (the linear model's bound: {:.4} deg); see the report",
            range.parameter,
            range
                .exact_worst_ratio
                .map_or("-".into(), |x| format!("{x:.4}")),
            range.residual_max_deg,
            range.linear_bound_deg
        ));
    }
    rows(range)
}

fn rows(r: &RangeReport) -> Vec<(String, String, &'static str)> {
    let worst = |v: Option<f64>| v.map_or("-".to_string(), |x| format!("{x:.4}"));
    let mut out = vec![
        (
            format!(
                "residual bound over {} ({} samples)",
                r.parameter,
                r.samples.len()
            ),
            format!("{}", r.residual_max_deg),
            "deg",
        ),
        (
            "linear model: max residual".into(),
            cell(r.linear_max_deg),
            "deg",
        ),
    ];
    if r.linear_bound_deg != r.residual_max_deg {
        out.push((
            "linear bound, tightened for the exact model".into(),
            cell(r.linear_bound_deg),
            "deg",
        ));
    }
    if let Some(m) = r.exact_max_deg {
        out.push((
            "exact model: max residual".into(),
            format!("{} deg at ratio {}", cell(m), worst(r.exact_worst_ratio)),
            "",
        ));
        out.push((
            "exact model meets the bound".into(),
            if r.exact_met() == Some(true) {
                "yes"
            } else {
                "no"
            }
            .into(),
            "",
        ));
    }
    out
}
