//! `sta track`: the designed move under realistic errors, open loop, with feedforward +
//! time-varying LQR, and with a time-invariant LQR alone (`docs/theory.md` §9, (T9.1)–(T9.6));
//! one run, or a seeded Monte Carlo over drawn errors.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use clap::Args;
use serde::Serialize;
use sta_core::{CartMotion, Plant};
use sta_design::report::track_params;
use sta_track::{
    Comparison, Input, MonteCarlo, RunBuilder, RunReport, StudyReport, TrackError, TrackOptions,
    TrackReport, TrackedParams, Tracking, Trial,
};

use crate::args::{FloatList, Format};
use crate::error::CliError;
use crate::output::{num, print_json, print_table, progress, to_json};
use crate::sink;
use crate::source::DesignSource;

/// Arguments of `sta track`. The limits `--v-max`, `--a-max`, `--j-max`, `--x-min`, `--x-max`,
/// `--theta-max` are the design's, as in every command (from the file with `--load`); the
/// drive's saturation is `--drive-a-max` and `--drive-v-max`, and `--x-min`/`--x-max` are also
/// the track a Monte Carlo run must stay on.
#[derive(Debug, Clone, Args)]
pub struct TrackArgs {
    #[command(flatten)]
    source: DesignSource,
    #[command(flatten)]
    truth: crate::args::TruePlantArgs,
    #[command(flatten)]
    trial: TrialArgs,
    #[command(flatten)]
    measure: crate::measure_args::MeasureArgs,
    #[command(flatten)]
    replan: crate::replan_args::ReplanArgs,
    #[command(flatten)]
    retarget: crate::retarget_args::RetargetArgs,
    /// What the controllers command: `acceleration` (x0'', the cart follows it) or `force`
    /// (F, N, on a free cart with a mass: needs --cart-mass). With `force` the LQR stays in
    /// acceleration coordinates and its command is turned into a force by the exact inverse
    /// dynamics of the design's plant at the measured state (on the reference, the designed
    /// force); the true plant's cart acceleration is solved from that force on the coupled
    /// cart-and-chain model.
    #[arg(long, value_enum, default_value_t = InputArg::Acceleration)]
    input: InputArg,
    /// With --input force: the drive's largest force, N (the force is clipped to it, after
    /// --drive-a-max has clipped the acceleration command).
    #[arg(long, allow_negative_numbers = true)]
    drive_f_max: Option<f64>,
    /// Monte Carlo runs (1 to 1000000, and runs × rate × (tf + settle) at most 2e7 controller
    /// samples); one run of the given errors when not given.
    #[arg(long)]
    runs: Option<usize>,
    /// Write the feedforward and the TVLQR's gains K(t) on the control grid (--rate, or
    /// 1000 Hz) to FILE.csv: u = a_ref − K (state − state_ref), K linear between rows.
    #[arg(long, value_name = "FILE.csv")]
    export_gains: Option<std::path::PathBuf>,
    /// Monte Carlo: relative standard deviation of a common length error (below 0.5).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    l_error_std: f64,
    /// Monte Carlo: standard deviation of each link's initial angle, degrees.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    theta0_std_deg: f64,
    /// Monte Carlo: a run succeeds when it does not fall, Θ after settling is below this
    /// (deg), and the cart stays within --x-min/--x-max when given.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    success_deg: f64,
    /// Monte Carlo: write one CSV row per run to FILE (`-`: standard output): its index, seed,
    /// drawn length factor and initial angles, and every figure of each controller.
    #[arg(long, value_name = "FILE", requires = "runs")]
    per_run: Option<PathBuf>,
    /// Output format: table, json, or csv (one run: a row per controller; a Monte Carlo: a
    /// row per run, as --per-run writes).
    #[arg(long, value_enum, default_value_t = Format::Table)]
    format: Format,
}

/// What `sta track`'s controllers command (`--input`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum InputArg {
    /// The cart's acceleration x0'', m/s².
    Acceleration,
    /// A force on the free cart, N.
    Force,
}

/// The feedback and the errors of a closed-loop run, shared by `sta track` and
/// `sta animate --track`.
#[derive(Debug, Clone, PartialEq, Args)]
pub struct TrialArgs {
    /// Time the target is held by the time-invariant LQR after tf, s (default: two periods
    /// of the design plant's slowest mode; at most 100 periods).
    #[arg(long, allow_negative_numbers = true)]
    pub settle: Option<f64>,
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
    /// continuous when not given. At most 1000000 samples per run, rate × (tf + settle).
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
    /// The drive's largest acceleration, m/s²: the command is clipped to it (the applied
    /// |x0''| never exceeds it).
    #[arg(long, allow_negative_numbers = true)]
    pub drive_a_max: Option<f64>,
    /// The drive's largest speed, m/s: it does not accelerate the cart beyond it.
    #[arg(long, allow_negative_numbers = true)]
    pub drive_v_max: Option<f64>,
}

impl TrialArgs {
    /// The settings as the library's one builder of a run takes them.
    pub fn builder(&self) -> RunBuilder {
        TrackOptions::builder()
            .settle(self.settle)
            .q_cart(self.q_cart)
            .q_angle(self.q_angle)
            .r(self.r)
            .theta0_deg(self.theta0_deg.as_ref().map(|t| t.0.clone()))
            .noise_deg(self.noise_deg)
            .seed(self.seed)
            .rate(self.rate)
            .delay_ms(self.delay_ms)
            .push_at(self.push_at)
            .push_rad_s(self.push_rad_s)
            .drive_a_max(self.drive_a_max)
            .drive_v_max(self.drive_v_max)
    }

    /// The options as the library takes them.
    pub fn options(&self) -> Result<TrackOptions, CliError> {
        Ok(self.builder().build().map_err(track_err)?.options)
    }

    /// The three controllers of `motion` (open loop, feedforward + TVLQR, LQR only) with the
    /// weights given.
    pub fn tracking(&self, motion: Arc<dyn CartMotion>) -> Result<Tracking, CliError> {
        self.options()?.tracking(motion).map_err(track_err)
    }

    /// The errors of a run of a move designed for `plant`, with the drive's limits.
    pub fn trial(&self, plant: &(impl Plant + ?Sized)) -> Result<Trial, CliError> {
        Ok(self.options()?.trial(plant))
    }
}

/// A tracking failure as the command's error (its verdict chooses the exit code).
pub fn track_err(e: TrackError) -> CliError {
    CliError::Track(e)
}

/// Runs `sta track`.
pub fn run(args: &TrackArgs) -> Result<(), CliError> {
    if let Some(path) = &args.per_run {
        if sink::is_stdout(path) && args.format != Format::Csv {
            return Err(CliError::Usage(
                "--per-run - writes CSV to standard output: it needs --format csv".into(),
            ));
        }
    }
    let (resolved, designed) = args.source.design()?;
    let sim = crate::args::SimArgs {
        rtol: 1e-10,
        atol: 1e-12,
        method: crate::args::MethodArg::Dop853,
        high_accuracy: false,
        truth: args.truth.clone(),
    };
    let truth_spec = sim.plant_spec(&resolved.plant)?;
    let truth = truth_spec.build()?;
    let design_plant = resolved.plant.build()?;
    let motion: Arc<dyn CartMotion> = Arc::from(designed.into_motion());
    let limits = resolved.spec().choice.limits;
    let plan = args
        .measure
        .apply(
            resolved
                .choice
                .ends
                .track_start(args.trial.builder(), args.trial.theta0_deg.is_some())?,
        )
        .input(match args.input {
            InputArg::Acceleration => Input::Acceleration,
            InputArg::Force => Input::Force,
        })
        .drive_f_max(args.drive_f_max)
        .runs(args.runs)
        .l_error_std(args.l_error_std)
        .theta0_std_deg(args.theta0_std_deg)
        .success_deg(args.success_deg)
        .track(limits.x_min, limits.x_max)
        .build()
        .map_err(track_err)?;
    let options = &plan.options;
    let replan = args.replan.replan(
        &resolved.spec(),
        design_plant.clone(),
        motion.clone(),
        &options.weights(),
    )?;
    let mut tracking = options.tracking(motion).map_err(track_err)?;
    if let Some(r) = replan {
        tracking = tracking.with_replan(r);
    }
    tracking = args.retarget.apply(
        tracking,
        &resolved.spec(),
        design_plant.clone(),
        &options.weights(),
        args.measure.measure == crate::measure_args::MeasureArg::Angle,
    )?;
    if let Some(path) = &args.export_gains {
        if args.retarget.is_given() {
            return Err(CliError::Usage(
                "--export-gains writes the gains along one reference: it is not available \
                 with --retarget-at"
                    .into(),
            ));
        }
        crate::gains_file::write(path, tracking.tracker(), args.trial.rate)?;
    }
    let trial = resolved.choice.ends.track_trial(
        options.trial(&*design_plant),
        args.trial.theta0_deg.is_some(),
    )?;
    let spec = resolved.spec();
    let mut run_params = options.params(&*design_plant);
    (run_params.retarget_at, run_params.retarget_d) =
        (args.retarget.retarget_at, args.retarget.retarget_d);
    let params = TrackedParams::new(track_params(&spec, &truth_spec), run_params);
    if args.format == Format::Table && args.retarget.is_given() {
        print_table("target changed mid-move", &args.retarget.rows())?;
    }
    match &plan.monte_carlo {
        None => {
            let c = tracking.compare(&*truth, &trial).map_err(track_err)?;
            let exact = tracking
                .exact_model_theta(&*design_plant, &*truth)
                .map_err(track_err)?;
            let report = RunReport {
                comparison: c,
                exact_model_theta_deg: exact,
                params,
            };
            report_one(&report, args.format)
        }
        Some(mc) => {
            let n = mc.params().runs;
            let params = params.with_monte_carlo(mc.params());
            let bar = progress(Some(n as u64), "track", "runs");
            let runs = mc
                .comparisons(&tracking, &*truth, &trial, &|done, _| {
                    bar.set_position(done as u64)
                })
                .map_err(track_err)?;
            bar.finish_and_clear();
            let report = StudyReport {
                summary: mc.summarise(&runs),
                params,
            };
            let rows = PerRun {
                mc,
                trial: &trial,
                links: truth.coordinates(),
                runs: &runs,
            };
            if let Some(path) = &args.per_run {
                rows.write(path)?;
            }
            match args.format {
                Format::Csv if args.per_run.as_deref().is_some_and(sink::is_stdout) => Ok(()),
                Format::Csv => rows.write(Path::new("-")),
                _ => report_many(&report, args.format),
            }
        }
    }
}

/// A report's title in the tables.
fn table_name(key: &str) -> &'static str {
    match key {
        "open_loop" => "open loop",
        "tracked" => "tracked",
        "lqr_only" => "lqr only",
        "replan" => "replan",
        _ => "tracked, observed (angles measured, Kalman filter)",
    }
}

fn angle(v: Option<f64>) -> String {
    v.map_or_else(|| "-".into(), num)
}

/// The figures of a [`TrackReport`] as CSV fields, in the order of
/// [`TrackReport::FIGURES`] (empty: undefined; `fell` as true or false).
fn csv_fields(r: &TrackReport) -> Vec<String> {
    TrackReport::FIGURES
        .iter()
        .zip(r.values())
        .map(|(name, v)| match (*name, v) {
            ("fell", _) => r.fell.to_string(),
            (_, Some(x)) => format!("{x}"),
            (_, None) => String::new(),
        })
        .collect()
}

/// Writes CSV `rows` under `header` to `path` (`-`: standard output).
fn write_csv(
    path: &Path,
    header: &[String],
    rows: impl Iterator<Item = Vec<String>>,
) -> Result<(), CliError> {
    let io = |e: csv::Error| sink::io_err(path, e.into());
    let mut w = csv::Writer::from_writer(sink::open(path)?);
    w.write_record(header).map_err(io)?;
    for r in rows {
        w.write_record(&r).map_err(io)?;
    }
    w.flush().map_err(|e| sink::io_err(path, e))
}

/// The per-run rows of a Monte Carlo study: the draws and every controller's figures.
struct PerRun<'a> {
    mc: &'a MonteCarlo,
    trial: &'a Trial,
    links: usize,
    runs: &'a [Comparison],
}

impl PerRun<'_> {
    fn write(&self, path: &Path) -> Result<(), CliError> {
        let mut header: Vec<String> = ["run", "seed", "length_factor"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        header.extend((1..=self.links).map(|i| format!("theta0_deg_{i}")));
        let names: Vec<&str> = match self.runs.first() {
            Some(c) => c.reports().into_iter().map(|(name, _)| name).collect(),
            None => Comparison::CONTROLLERS.to_vec(),
        };
        for c in names {
            header.push(format!("{c}.success"));
            header.extend(TrackReport::FIGURES.iter().map(|f| format!("{c}.{f}")));
        }
        let rows = self.runs.iter().enumerate().map(|(i, c)| {
            let d = self.mc.drawn(self.links, self.trial, i);
            let mut row = vec![
                i.to_string(),
                d.seed.to_string(),
                format!("{}", d.length_factor),
            ];
            row.extend(d.theta0.iter().map(|t| format!("{}", t.to_degrees())));
            for (_, r) in c.reports() {
                row.push(self.mc.succeeded(r).to_string());
                row.extend(csv_fields(r));
            }
            row
        });
        write_csv(path, &header, rows)
    }
}

/// One run's report as a table, CSV (a row per controller) or JSON.
fn report_one(report: &RunReport<impl Serialize>, format: Format) -> Result<(), CliError> {
    let (c, exact) = (&report.comparison, &report.exact_model_theta_deg);
    match format {
        Format::Json => print_json(&to_json(report)?),
        Format::Csv => {
            let mut header = vec!["controller".to_string()];
            header.extend(TrackReport::FIGURES.iter().map(|f| f.to_string()));
            let rows = c.reports().into_iter().map(|(name, r)| {
                let mut row = vec![name.to_string()];
                row.extend(csv_fields(r));
                row
            });
            write_csv(Path::new("-"), &header, rows)
        }
        Format::Table => {
            print_table(
                "design alone on the exact model (from rest, no errors)",
                &[
                    (
                        "Θ at tf, design's plant".into(),
                        angle(exact.design_plant_deg),
                        "deg",
                    ),
                    (
                        "Θ at tf, true plant".into(),
                        angle(exact.true_plant_deg),
                        "deg",
                    ),
                ],
            )?;
            for (key, r) in c.reports() {
                let name = table_name(key);
                let fell = r
                    .fell_at_s
                    .map_or_else(|| "no".to_string(), |t| format!("at {} s", num(t)));
                let force = r
                    .peak_force_n
                    .map(|f| ("peak |F| applied".to_string(), num(f), "N"));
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
                            "peak |x0''| applied".into(),
                            num(r.peak_applied_acceleration_m_s2),
                            "m/s^2",
                        ),
                        ("peak |x0'|".into(), num(r.peak_speed_m_s), "m/s"),
                        (
                            "cart range".into(),
                            format!("[{}, {}]", num(r.cart_min_m), num(r.cart_max_m)),
                            "m",
                        ),
                        ("max |theta|".into(), num(r.max_abs_theta_deg), "deg"),
                        ("time in saturation".into(), num(r.saturated_fraction), ""),
                    ]
                    .into_iter()
                    .chain(force)
                    .collect::<Vec<_>>(),
                )?;
            }
            Ok(())
        }
    }
}

/// A study's report as tables (one per controller) or JSON.
fn report_many(report: &StudyReport<impl Serialize>, format: Format) -> Result<(), CliError> {
    let r = &report.summary;
    match format {
        Format::Json => print_json(&to_json(report)?),
        _ => {
            let pick = |v: &sta_track::PerController<f64>, k: usize| {
                v.named().get(k).map_or(f64::NAN, |(_, x)| *x)
            };
            for (k, (key, q)) in r.quantiles.named().into_iter().enumerate() {
                let name = table_name(key);
                let q = &q;
                let s = &q.fictitious_angle_settled_deg;
                let lo = &q.cart_min_m;
                let hi = &q.cart_max_m;
                print_table(
                    &format!("{name} ({} runs, seed {})", r.runs, r.seed),
                    &[
                        ("success rate".into(), num(pick(&r.success_rate, k)), ""),
                        ("fell".into(), num(pick(&r.fell_rate, k)), ""),
                        ("off the track".into(), num(pick(&r.off_track_rate, k)), ""),
                        (
                            "drive saturated".into(),
                            num(pick(&r.saturated_rate, k)),
                            "",
                        ),
                        (
                            "Θ settled p50 / p95 / max".into(),
                            format!("{} / {} / {}", angle(s.p50), angle(s.p95), angle(s.max)),
                            "deg",
                        ),
                        (
                            "cart min p50 / p95 / least".into(),
                            format!("{} / {} / {}", angle(lo.p50), angle(lo.p95), angle(lo.max)),
                            "m",
                        ),
                        (
                            "cart max p50 / p95 / max".into(),
                            format!("{} / {} / {}", angle(hi.p50), angle(hi.p95), angle(hi.max)),
                            "m",
                        ),
                    ],
                )?;
            }
            Ok(())
        }
    }
}
