//! `sta track`: the designed move under realistic errors, open loop, with feedforward +
//! time-varying LQR, and with a time-invariant LQR alone (`docs/theory.md` §9, (T9.1)–(T9.6));
//! one run, or a seeded Monte Carlo over drawn errors.

use std::sync::Arc;

use clap::Args;
use serde_json::Value;
use sta_core::CartMotion;
use sta_design::report::track_params;
use sta_track::{
    comparison_json, monte_carlo_json, Comparison, MonteCarlo, MonteCarloReport, TrackError,
    TrackOptions, Tracking, Trial, MAX_RUNS,
};

use crate::args::{count, FloatList, Format, MethodArg, SimArgs};
use crate::design::Designed;
use crate::error::CliError;
use crate::output::{num, print_json, print_table, progress};
use crate::source::{DesignSource, Resolved};

/// Arguments of `sta track`. Here `--a-max` is the saturation of the commanded acceleration
/// |x0''| (m/s²), a property of the drive, not a limit the design is made under.
#[derive(Debug, Clone, Args)]
pub struct TrackArgs {
    #[command(flatten)]
    source: DesignSource,
    /// True lengths of the plant, m, cart outward (default: the design's --l).
    #[arg(long, value_parser = crate::args::parse_list, allow_negative_numbers = true)]
    plant_l: Option<FloatList>,
    /// True masses of the plant, kg (default: the design's --m).
    #[arg(long, value_parser = crate::args::parse_list, allow_negative_numbers = true)]
    plant_m: Option<FloatList>,
    /// True gravity, m/s² (default: the design's --g).
    #[arg(long, allow_negative_numbers = true)]
    plant_g: Option<f64>,
    #[command(flatten)]
    trial: TrialArgs,
    /// Monte Carlo runs (1 to 1000000); one run of the given errors when not given.
    #[arg(long)]
    runs: Option<usize>,
    /// Monte Carlo: relative standard deviation of a common length error.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    l_error_std: f64,
    /// Monte Carlo: standard deviation of each link's initial angle, degrees.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    theta0_std_deg: f64,
    /// Monte Carlo: a run succeeds when it does not fall and Θ after settling is below this, deg.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    success_deg: f64,
    /// Output format (table or json).
    #[arg(long, value_enum, default_value_t = Format::Table)]
    format: Format,
}

/// The feedback and the errors of a closed-loop run, shared by `sta track` and
/// `sta animate --track`.
#[derive(Debug, Clone, PartialEq, Args)]
pub struct TrialArgs {
    /// Time the target is held by the time-invariant LQR after tf, s.
    #[arg(long, default_value_t = 2.0, allow_negative_numbers = true)]
    pub settle: f64,
    /// Weight on the cart's position and speed, on the plant's own scales (dimensionless).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub q_cart: f64,
    /// Weight on the angles, on the plant's own scales (dimensionless).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub q_angle: f64,
    /// Weight on the acceleration command, on the plant's own scales (dimensionless).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub r: f64,
    /// Initial angle of each link, degrees, cart outward (e.g. `1.5,0`).
    #[arg(long, value_parser = crate::args::parse_list, allow_negative_numbers = true)]
    pub theta0_deg: Option<FloatList>,
    /// Standard deviation of Gaussian noise on the measured angles, degrees (needs --rate;
    /// 1000 Hz when --rate is not given).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub noise_deg: f64,
    /// Seed of the noise and of the Monte Carlo draws (same seed, same output).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Controller rate, Hz: the command is held between samples (zero-order hold);
    /// continuous when not given.
    #[arg(long, allow_negative_numbers = true)]
    pub rate: Option<f64>,
    /// Delay between measurement and command, ms (needs --rate; 1000 Hz when not given).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub delay_ms: f64,
    /// Time of a push (an angular-velocity kick on the last link), s.
    #[arg(long, requires = "push_rad_s", allow_negative_numbers = true)]
    pub push_at: Option<f64>,
    /// Size of the push, rad/s.
    #[arg(long, requires = "push_at", allow_negative_numbers = true)]
    pub push_rad_s: Option<f64>,
}

impl TrialArgs {
    /// The options as the library takes them.
    pub fn options(&self) -> TrackOptions {
        TrackOptions {
            settle: self.settle,
            q_cart: self.q_cart,
            q_angle: self.q_angle,
            r: self.r,
            theta0_deg: self.theta0_deg.as_ref().map(|t| t.0.clone()),
            noise_deg: self.noise_deg,
            seed: self.seed,
            rate: self.rate,
            delay_ms: self.delay_ms,
            push: self.push_at.zip(self.push_rad_s),
        }
    }

    /// The three controllers of `motion` (open loop, feedforward + TVLQR, LQR only) with the
    /// weights given.
    pub fn tracking(&self, motion: Arc<dyn CartMotion>) -> Result<Tracking, CliError> {
        self.options().tracking(motion).map_err(track_err)
    }

    /// The errors of the run, with the command saturated at `saturation` (m/s²).
    pub fn trial(&self, saturation: Option<f64>) -> Trial {
        self.options().trial(saturation)
    }
}

/// The design of a tracked move and the command's saturation: `--a-max` saturates the command
/// of the drive, so the design itself is made without that limit.
pub fn tracked_design(
    source: &DesignSource,
) -> Result<(Resolved, Designed, Option<f64>), CliError> {
    let saturation = source.choice.a_max;
    let mut source = source.clone();
    source.choice.a_max = None;
    let (resolved, designed) = source.design()?;
    Ok((resolved, designed, saturation))
}

pub fn track_err(e: TrackError) -> CliError {
    match e {
        TrackError::InvalidInput { .. } | TrackError::Dimension(_) | TrackError::Unsupported(_) => {
            CliError::Usage(e.to_string())
        }
        TrackError::Core(c) => CliError::Core(c),
        other => CliError::Numerical(other.to_string()),
    }
}

/// Runs `sta track`.
pub fn run(args: &TrackArgs) -> Result<(), CliError> {
    let (resolved, designed, saturation) = tracked_design(&args.source)?;
    let sim = SimArgs {
        rtol: 1e-10,
        atol: 1e-12,
        method: MethodArg::Dop853,
        high_accuracy: false,
        plant_l: args.plant_l.clone(),
        plant_m: args.plant_m.clone(),
        plant_g: args.plant_g,
    };
    let truth_spec = sim.plant_spec(&resolved.plant)?;
    let truth = truth_spec.build()?;
    let motion: Arc<dyn CartMotion> = Arc::from(designed.into_motion());
    let tracking = args.trial.tracking(motion)?;
    let trial = args.trial.trial(saturation);
    let header = track_params(&resolved.spec(), &truth_spec);
    match args.runs {
        None => {
            let c = tracking.compare(&*truth, &trial).map_err(track_err)?;
            report_one(&c, header, args.format)
        }
        Some(n) => {
            let n = count("runs", n, 1, MAX_RUNS)?;
            let mc = MonteCarlo::default()
                .runs(n)
                .seed(args.trial.seed)
                .l_error_std(args.l_error_std)
                .theta0_std_deg(args.theta0_std_deg)
                .success_deg(args.success_deg);
            let bar = progress(Some(n as u64), "track", "runs");
            let report = mc
                .run_with_progress(&tracking, &*truth, &trial, &|done, _| {
                    bar.set_position(done as u64)
                })
                .map_err(track_err)?;
            bar.finish_and_clear();
            report_many(&report, header, args.format)
        }
    }
}

fn angle(v: Option<f64>) -> String {
    v.map_or_else(|| "-".into(), num)
}

fn report_one(c: &Comparison, params: Value, format: Format) -> Result<(), CliError> {
    let rows = [
        ("open loop", &c.open_loop),
        ("tracked", &c.tracked),
        ("lqr only", &c.lqr_only),
    ];
    match format {
        Format::Json => print_json(&comparison_json(c, params)),
        _ => {
            for (name, r) in rows {
                let fell = r
                    .fell_at_s
                    .map_or_else(|| "no".to_string(), |t| format!("at {} s", num(t)));
                print_table(
                    name,
                    &[
                        ("Θ at tf".into(), angle(r.fictitious_angle_deg), "deg"),
                        (
                            "Θ after settling".into(),
                            angle(r.fictitious_angle_settled_deg),
                            "deg",
                        ),
                        ("fell".into(), fell, ""),
                        ("cart final error".into(), num(r.cart_final_error_m), "m"),
                        (
                            "peak |x0''| commanded".into(),
                            num(r.peak_acceleration_m_s2),
                            "m/s^2",
                        ),
                        (
                            "cart range".into(),
                            format!("[{}, {}]", num(r.cart_min_m), num(r.cart_max_m)),
                            "m",
                        ),
                        ("max |theta|".into(), num(r.max_abs_theta_deg), "deg"),
                        ("time in saturation".into(), num(r.saturated_fraction), ""),
                    ],
                )?;
            }
            Ok(())
        }
    }
}

fn report_many(r: &MonteCarloReport, params: Value, format: Format) -> Result<(), CliError> {
    match format {
        Format::Json => print_json(&monte_carlo_json(r, params)),
        _ => {
            let per = [
                (
                    "open loop",
                    r.success_rate.open_loop,
                    r.fell_rate.open_loop,
                    &r.quantiles.open_loop,
                ),
                (
                    "tracked",
                    r.success_rate.tracked,
                    r.fell_rate.tracked,
                    &r.quantiles.tracked,
                ),
                (
                    "lqr only",
                    r.success_rate.lqr_only,
                    r.fell_rate.lqr_only,
                    &r.quantiles.lqr_only,
                ),
            ];
            for (name, success, fell, q) in per {
                let s = &q.fictitious_angle_settled_deg;
                print_table(
                    &format!("{name} ({} runs, seed {})", r.runs, r.seed),
                    &[
                        ("success rate".into(), num(success), ""),
                        ("fell".into(), num(fell), ""),
                        (
                            "Θ settled p50 / p95 / max".into(),
                            format!("{} / {} / {}", angle(s.p50), angle(s.p95), angle(s.max)),
                            "deg",
                        ),
                    ],
                )?;
            }
            Ok(())
        }
    }
}
