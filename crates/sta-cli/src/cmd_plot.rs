//! `sta plot`: one figure of a move — θ(t) of every link on the exact model (T1.1), (T7.1)
//! against the linear one (T1.2), (T7.3), the phase portraits, and the cart's position,
//! velocity, acceleration and jerk (T2.3) — as PNG or SVG, for any design on any plant; with
//! `--sensitivity`, the residual Θ against a parameter ratio instead (`sta sensitivity`).

use std::path::PathBuf;

use clap::Args;
use sta_core::figure_text;
use sta_plot::{LineChart, LineStyle, Panel, Series, PALETTE};

use crate::args::SimArgs;
use crate::cmd_design::plant_text;
use crate::error::CliError;
use crate::source::DesignSource;

/// Arguments of `sta plot`.
#[derive(Debug, Clone, Args)]
pub struct PlotArgs {
    #[command(flatten)]
    source: DesignSource,
    #[command(flatten)]
    sim: SimArgs,
    /// Output file: `.png` or `.svg`; `-` writes a PNG to standard output.
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    /// Samples per curve (with --sensitivity: parameter ratios, one exact simulation each).
    #[arg(long, default_value_t = 1201)]
    points: usize,
    /// Draw instead the exact model's Θ against the ratio of this parameter's true value to
    /// its design value (l, lK, g or mK, as `sta sensitivity --param`), over --ratio.
    #[arg(long, value_name = "PARAM")]
    sensitivity: Option<String>,
    /// The ratio range of --sensitivity, LO:HI.
    #[arg(
        long,
        value_name = "LO:HI",
        default_value = "0.5:1.5",
        requires = "sensitivity"
    )]
    ratio: String,
    /// Also draw the same move (the plant, d, tf, start and end states and rope of the design
    /// above) designed in these ansätze, comma-separated, dotted, beside the move's own curves:
    /// `poly7` is the paper's design. On the exact model, as the move's own solid curves.
    #[arg(
        long,
        value_name = "ANSATZ",
        value_delimiter = ',',
        conflicts_with = "sensitivity"
    )]
    beside: Vec<String>,
}

/// The same move as `src` (plant, d, tf, ends, rope and time budget) designed in ansatz `name`.
fn beside_design(
    src: &crate::source::Resolved,
    name: &str,
) -> Result<(crate::source::Resolved, crate::design::Designed), CliError> {
    let mut choice = crate::design::DesignChoice::named(name.trim());
    choice.hoist = src.choice.hoist.clone();
    choice.ends = src.choice.ends.clone();
    choice.max_seconds = src.choice.max_seconds;
    let other = crate::source::Resolved {
        plant: src.plant.clone(),
        mv: src.mv.clone(),
        choice,
    };
    let designed = other.design()?;
    Ok((other, designed))
}

/// Whether `out` names an SVG (true) or a PNG (false, also for `-`, standard output); any other
/// extension is refused.
pub fn image_kind(out: &std::path::Path) -> Result<bool, CliError> {
    let ext = out
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        _ if crate::sink::is_stdout(out) => Ok(false),
        Some("svg") => Ok(true),
        Some("png") => Ok(false),
        _ => Err(CliError::Usage(format!(
            "invalid out = {}: the file must end in .png or .svg",
            out.display()
        ))),
    }
}

/// Writes `chart` to `out`: SVG or PNG by its extension, a PNG to standard output for `-`.
pub fn write_chart(chart: &LineChart, out: &std::path::Path) -> Result<(), CliError> {
    if crate::sink::is_stdout(out) {
        let tmp = std::env::temp_dir().join(format!("sta-plot-{}.png", std::process::id()));
        chart.write_png(&tmp)?;
        let bytes = std::fs::read(&tmp).map_err(|e| crate::sink::io_err(&tmp, e));
        std::fs::remove_file(&tmp).ok();
        crate::sink::write_bytes(out, &bytes?)?;
    } else if image_kind(out)? {
        chart.write_svg(out)?;
    } else {
        chart.write_png(out)?;
    }
    Ok(())
}

/// Runs `sta plot`.
pub fn run(args: &PlotArgs) -> Result<(), CliError> {
    image_kind(&args.out)?;
    if !(2..=100_000).contains(&args.points) {
        return Err(CliError::Usage(format!(
            "invalid points = {}: must be 2 to 100000",
            args.points
        )));
    }
    args.sim.simulator()?;
    if let Some(param) = &args.sensitivity {
        return crate::cmd_sensitivity::plot(
            &args.source,
            &args.sim.simulator()?,
            param,
            &args.ratio,
            args.points,
            &args.out,
        );
    }
    let (src, designed) = args.source.design()?;
    let plant_spec = args.sim.plant_spec(&src.plant)?;
    let plant = plant_spec.build()?;
    // the simulator of `sta simulate` (the deviation form for an exact design)
    let sim = src.simulator(args.sim.simulator()?)?;
    let (outcome, _, tr) = sim.trace(designed.motion(), &*plant, args.points)?;
    let deg = |v: &[f64]| v.iter().map(|x| x.to_degrees()).collect::<Vec<_>>();
    let m = designed.motion();
    // the ends are sampled just inside [0, tf]: a design whose jerk steps there shows its
    // one-sided value rather than the rest outside
    let inside = src.mv.tf * 1e-12;
    let cart: Vec<_> =
        tr.t.iter()
            .map(|&t| m.cart(t.clamp(inside, src.mv.tf - inside)))
            .collect();
    let col = |f: &dyn Fn(&sta_core::CartState) -> f64| cart.iter().map(f).collect::<Vec<_>>();
    // one colour per link: its exact model solid, its linear model dashed
    let one = tr.links.len() == 1;
    let (y_theta, x_phase, y_phase) = if one {
        ("θ (deg)", "θ (deg)", "θ' (deg/s)")
    } else {
        ("θi (deg)", "θi (deg)", "θi' (deg/s)")
    };
    let mut theta = Panel::new("swing angle", "t (s)", y_theta);
    let mut phase = Panel::new("phase portrait", x_phase, y_phase);
    for (i, k) in tr.links.iter().enumerate() {
        let (th, thd) = (deg(&k.theta), deg(&k.theta_dot));
        let (tl, tld) = (deg(&k.theta_linear), deg(&k.theta_linear_dot));
        let (exact, linear) = if one {
            ("exact model".to_string(), "linear model".to_string())
        } else {
            (
                format!("link {}, exact model", i + 1),
                format!("link {}, linear model", i + 1),
            )
        };
        let color = PALETTE[i % PALETTE.len()];
        theta = theta
            .with(Series::from_xy(exact.clone(), &tr.t, &th).color(color))
            .with(
                Series::from_xy(linear.clone(), &tr.t, &tl)
                    .color(color)
                    .style(LineStyle::Dashed),
            );
        phase = phase
            .with(Series::from_xy(exact, &th, &thd).color(color))
            .with(
                Series::from_xy(linear, &tl, &tld)
                    .color(color)
                    .style(LineStyle::Dashed),
            );
    }
    // the other designs of the same move: one colour each after the links', dotted
    let mut others = Vec::new();
    for (j, name) in args
        .beside
        .iter()
        .filter(|n| !n.trim().is_empty())
        .enumerate()
    {
        let (other, od) = beside_design(&src, name)?;
        let (_, _, otr) =
            other
                .simulator(args.sim.simulator()?)?
                .trace(od.motion(), &*plant, args.points)?;
        let color = PALETTE[(tr.links.len() + j) % PALETTE.len()];
        for (i, k) in otr.links.iter().enumerate() {
            let label = if one {
                od.name()
            } else {
                format!("link {}, {}", i + 1, od.name())
            };
            let (th, thd) = (deg(&k.theta), deg(&k.theta_dot));
            let dotted = |s: Series| s.color(color).style(LineStyle::Dotted);
            theta = theta.with(dotted(Series::from_xy(label.clone(), &otr.t, &th)));
            phase = phase.with(dotted(Series::from_xy(label, &th, &thd)));
        }
        let om = od.motion();
        let states: Vec<_> = otr
            .t
            .iter()
            .map(|&t| om.cart(t.clamp(inside, src.mv.tf - inside)))
            .collect();
        others.push((od.name(), otr.t, states, color));
    }
    // the cart's panels: the move's own curve, labelled when others are beside it
    let own = if others.is_empty() {
        String::new()
    } else {
        designed.name()
    };
    let cart_panel = |title: &str, y: &str, f: &dyn Fn(&sta_core::CartState) -> f64| {
        let mut p =
            Panel::new(title, "t (s)", y).with(Series::from_xy(own.clone(), &tr.t, &col(f)));
        for (name, t, states, color) in &others {
            let v: Vec<f64> = states.iter().map(f).collect();
            p = p.with(
                Series::from_xy(name.clone(), t, &v)
                    .color(*color)
                    .style(LineStyle::Dotted),
            );
        }
        p
    };
    let theta_txt = match (outcome.fell_at, outcome.fictitious_angle_deg()) {
        (Some(t), _) => format!("falls at t = {} s", figure_text(t)),
        (None, Some(d)) => format!("Θ = {}°", figure_text(d)),
        (None, None) if outcome.out_of_range() => "Θ out of range".into(),
        (None, None) => "no Θ for this plant".into(),
    };
    let chart = LineChart {
        title: format!(
            "{}{}: {} (plant {}), d = {} m, tf = {} s; {theta_txt}",
            designed.name(),
            others
                .iter()
                .map(|o| format!(" and {} (dotted)", o.0))
                .collect::<String>(),
            plant_text(&src.plant),
            plant_spec.parameters_text(),
            figure_text(src.mv.d),
            figure_text(src.mv.tf)
        ),
        panels: vec![
            theta,
            phase,
            cart_panel("cart position", "x (m)", &|c| c.position),
            cart_panel("cart velocity", "v (m/s)", &|c| c.velocity),
            cart_panel("cart acceleration", "a (m/s²)", &|c| c.acceleration),
            cart_panel("cart jerk", "jerk (m/s³)", &|c| c.jerk),
        ],
        cols: 3,
        size: (1500, 900),
    };
    write_chart(&chart, &args.out)?;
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
