//! `sta design`, `sta simulate` and `sta export` of a 2-D move (`--d X,Y`, `docs/theory.md` §11.2): the
//! linear design per axis with one tf (T11.34) or the exact design by shooting with both inputs
//! (T11.38)–(T11.40), simulated on the spherical pendulum (T11.32)–(T11.33) and on the linear
//! model, Θ from the total energy (T11.35)–(T11.36).
//!
//! The library does the work (`sta_design::crane2d`); this module maps the options onto a
//! [`Crane2dSpec`] and renders its figures as a table, CSV or JSON. An option the 2-D move
//! cannot honour is refused by name (exit 2); `--plant-*` simulates the design on a true
//! plant of another length or gravity, as for the planar move.

use std::io::Write;
use std::path::Path;

use serde::Serialize;
use sta_core::{CartFigures, MultiChannelMotion, Pendulum};
use sta_design::crane2d::{design_exact, design_linear, Crane2dSpec, Trolley2d};
use sta_design::PlantSpec;
use sta_sim::{Crane2dOutcome, SimSettings, SwingState};

use crate::args::{Format, ModelArgs};
use crate::design::DesignChoice;
use crate::error::CliError;
use crate::output::{emit, num, print_json, print_table};

/// The ansatz that asks for the 2-D exact design.
const EXACT: &str = "exact";

/// A 2-D move resolved from the options.
pub struct Move2d {
    spec: Crane2dSpec,
    exact: bool,
    /// The simulated plant's pendulum when it is not the design's (`--plant-*`).
    truth: Option<Pendulum>,
}

impl Move2d {
    /// The move of `d` (m, x and y) in `tf` (s) on the plant of `model` with the choice's
    /// per-axis limits, magnitude limits and start swing; what a 2-D move cannot take is
    /// refused (exit 2).
    pub fn new(
        model: &ModelArgs,
        d: [f64; 2],
        tf: f64,
        choice: &DesignChoice,
    ) -> Result<Self, CliError> {
        let e = &choice.ends;
        if e.start_x.is_some() || e.start_v.is_some() || e.start_a.is_some() || e.end_v.is_some() {
            return Err(CliError::Usage(
                "a 2-D move (--d X,Y) starts and ends with the trolley at rest: it takes only \
                 the swing at the start (--start-theta-deg, --start-omega-deg-s in the x-z \
                 plane, --start-theta-y-deg, --start-omega-y-deg-s out of it)"
                    .into(),
            ));
        }
        let refused = [
            (
                choice.theta_max.is_some(),
                "--theta-max (it bounds one plane's angle: the report gives the rope's largest \
                 angle from the vertical)",
            ),
            (
                choice.max_seconds != crate::design::DEFAULT_MAX_SECONDS,
                "--max-seconds (its designs are bounded work: the exact one stops after a \
                 fixed number of Newton steps)",
            ),
        ];
        if let Some((_, flag)) = refused.iter().find(|(on, _)| *on) {
            return Err(CliError::Usage(format!(
                "a 2-D move (--d X,Y) does not take {flag}"
            )));
        }
        choice.end_accel.check(choice.ansatz.as_deref())?;
        let exact = choice.ansatz.as_deref() == Some(EXACT);
        let axis = |k: usize| {
            let mut c = choice.for_axis(k);
            if exact {
                // the 2-D exact design starts from the linear design per axis
                c.ansatz = None;
            }
            c.choice()
        };
        let plant = model.spec()?;
        let mut spec = Crane2dSpec::new(plant, d, tf, axis(0));
        spec.choice[1] = axis(1);
        spec.magnitude = choice.crane2d.magnitude()?;
        spec.start = start_swing(choice)?;
        Ok(Self {
            spec,
            exact,
            truth: None,
        })
    }

    /// The design's plant.
    pub fn plant(&self) -> &PlantSpec {
        &self.spec.plant
    }

    /// The same move simulated on `truth` (the design's plant with `--plant-*` applied): the
    /// design is made on the design's plant and tried on the true one.
    pub fn on_plant(mut self, truth: &PlantSpec) -> Result<Self, CliError> {
        if *truth == self.spec.plant {
            return Ok(self);
        }
        let spec = Crane2dSpec {
            plant: truth.clone(),
            ..self.spec.clone()
        };
        let pendulum = spec.pendulum().map_err(|_| {
            CliError::Usage(
                "the true plant of a 2-D move (--plant-*) is a single hanging point pendulum \
                 without a cart mass or damping: give one --plant-l and --plant-g"
                    .into(),
            )
        })?;
        self.truth = Some(pendulum);
        Ok(self)
    }

    /// The move designed and simulated on the simulated plant (`--plant-*`, else the
    /// design's), traced at `samples` evenly spaced instants of `[0, tf]` up to a fall.
    pub fn traced(&self, settings: &SimSettings, samples: usize) -> Result<Traced2d, CliError> {
        let (trolley, _) = self.design(settings)?;
        let pendulum = self.truth.map_or_else(|| self.spec.pendulum(), Ok)?;
        let tf = trolley.duration();
        let n = samples.max(2);
        let at: Vec<f64> = (0..n).map(|i| tf * i as f64 / (n - 1) as f64).collect();
        let (outcome, trace) = trolley.simulate(&pendulum, self.spec.start, settings, &at)?;
        Ok(Traced2d {
            trolley,
            outcome,
            trace,
            pendulum,
        })
    }

    /// The design's pendulum.
    pub fn pendulum(&self) -> Result<Pendulum, CliError> {
        Ok(self.spec.pendulum()?)
    }

    /// Whether the move is the 2-D exact design.
    pub fn is_exact(&self) -> bool {
        self.exact
    }

    /// `(d_x, d_y)`, m.
    pub fn d(&self) -> [f64; 2] {
        self.spec.d
    }

    /// `trolley` simulated on the simulated plant (`--plant-*`, else the design's).
    pub fn simulated(
        &self,
        trolley: &Trolley2d,
        settings: &SimSettings,
    ) -> Result<Crane2dOutcome, CliError> {
        let pendulum = self.truth.map_or_else(|| self.spec.pendulum(), Ok)?;
        Ok(trolley
            .simulate(&pendulum, self.spec.start, settings, &[])?
            .0)
    }

    /// The trolley's design, with the shooting's figures for the exact one.
    pub fn design(
        &self,
        settings: &SimSettings,
    ) -> Result<(Trolley2d, Option<Shooting>), CliError> {
        if self.exact {
            let e = design_exact(&self.spec, settings)?;
            let shooting = Shooting {
                iterations: e.iterations,
                residual: e.residual,
            };
            Ok((e.trolley, Some(shooting)))
        } else {
            Ok((design_linear(&self.spec)?, None))
        }
    }
}

/// The integrator's options a 2-D move cannot honour, refused by name (exit 2): the deviation
/// form (`--high-accuracy`) and another method than dop853.
pub fn refuse_sim(sim: &crate::args::SimArgs) -> Result<(), CliError> {
    let refused = [
        (
            sim.high_accuracy,
            "--high-accuracy (its angles are integrated directly)",
        ),
        (
            sim.method != crate::args::MethodArg::Dop853,
            "--method other than dop853 (the spherical pendulum is integrated by dop853)",
        ),
    ];
    match refused.iter().find(|(on, _)| *on) {
        Some((_, flag)) => Err(CliError::Usage(format!(
            "a 2-D move (--d X,Y) does not take {flag}"
        ))),
        None => Ok(()),
    }
}

/// A 2-D move designed, simulated and traced.
pub struct Traced2d {
    /// The trolley's two axes.
    pub trolley: Trolley2d,
    /// The run's figures.
    pub outcome: Crane2dOutcome,
    /// The swing at the traced instants (up to a fall).
    pub trace: sta_sim::Crane2dTrace,
    /// The pendulum it was simulated on.
    pub pendulum: Pendulum,
}

/// The swing at the start: the existing start flags in the x–z plane, the 2-D ones out of it.
fn start_swing(choice: &DesignChoice) -> Result<SwingState, CliError> {
    let one = |name: &str, v: Option<&crate::args::FloatList>| -> Result<f64, CliError> {
        match v.map(|l| l.0.as_slice()) {
            None => Ok(0.0),
            Some([x]) if x.is_finite() => Ok(x.to_radians()),
            Some(_) => Err(CliError::Usage(format!(
                "a 2-D move has one link: give one finite value of --{name}"
            ))),
        }
    };
    let finite = |name: &str, v: Option<f64>| match v {
        None => Ok(0.0),
        Some(x) if x.is_finite() => Ok(x.to_radians()),
        Some(x) => Err(CliError::Usage(format!("--{name} must be finite, got {x}"))),
    };
    let c = &choice.crane2d;
    Ok(SwingState {
        alpha: one("start-theta-deg", choice.ends.start_theta_deg.as_ref())?,
        alpha_dot: one("start-omega-deg-s", choice.ends.start_omega_deg_s.as_ref())?,
        beta: finite("start-theta-y-deg", c.start_theta_y_deg)?,
        beta_dot: finite("start-omega-y-deg-s", c.start_omega_y_deg_s)?,
    })
}

/// How the exact design's shooting ended.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Shooting {
    /// Newton iterations taken.
    pub iterations: usize,
    /// The largest end residual on the exact model (rad, and rad/s times √(l/g)).
    pub residual: f64,
}

/// What the 2-D move is.
#[derive(Debug, Clone, Serialize)]
pub struct Crane2dParams {
    /// Rope length, m.
    pub rope_length_m: f64,
    /// Gravity, m/s².
    pub g: f64,
    /// `[d_x, d_y]`, m.
    pub d: [f64; 2],
    /// Duration, s.
    pub tf: f64,
    /// `linear` (per axis, (T11.34)) or `exact` (shooting, (T11.38)–(T11.40)).
    pub design: String,
    /// Each axis's motion label.
    pub ansatz: [String; 2],
    /// The swing at the start: α, α' (x–z plane), β, β' (out of it), degrees and degrees/s.
    pub start_deg: [f64; 4],
    /// The simulated plant when it is not the design's (`--plant-*`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub plant: Option<TruePlant>,
}

/// The pendulum a 2-D design was simulated on when it is not the design's.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct TruePlant {
    /// Rope length, m.
    pub rope_length_m: f64,
    /// Gravity, m/s².
    pub g: f64,
}

/// The peaks of the trolley's vector.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct MagnitudePeaks {
    /// max √(x0'² + y0'²), m/s.
    pub velocity_m_s: f64,
    /// max √(x0''² + y0''²), m/s².
    pub acceleration_m_s2: f64,
    /// max √(x0'''² + y0'''²), m/s³.
    pub jerk_m_s3: f64,
}

/// One model's swing at tf.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct SwingEnd {
    /// Θ from the total energy above rest (T11.36), degrees; `None` when the load fell.
    pub theta_final_deg: Option<f64>,
    /// α, degrees.
    pub alpha_deg: f64,
    /// α', degrees/s.
    pub alpha_dot_deg_s: f64,
    /// β, degrees.
    pub beta_deg: f64,
    /// β', degrees/s.
    pub beta_dot_deg_s: f64,
}

impl SwingEnd {
    fn of(end: &SwingState, theta: Option<f64>) -> Self {
        Self {
            theta_final_deg: theta,
            alpha_deg: end.alpha.to_degrees(),
            alpha_dot_deg_s: end.alpha_dot.to_degrees(),
            beta_deg: end.beta.to_degrees(),
            beta_dot_deg_s: end.beta_dot.to_degrees(),
        }
    }
}

/// The report of a 2-D move: the design, both axes' figures and both models' end swing.
#[derive(Debug, Clone, Serialize)]
pub struct Crane2dReport {
    /// The move.
    pub params: Crane2dParams,
    /// The exact design's shooting (absent for the linear design).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shooting: Option<Shooting>,
    /// The x axis's figures.
    pub cart_x: CartFigures,
    /// The y axis's figures.
    pub cart_y: CartFigures,
    /// The peaks of the trolley's vector.
    pub magnitude: MagnitudePeaks,
    /// The exact model's swing at tf.
    pub exact: SwingEnd,
    /// The linear model's swing at tf.
    pub linear: SwingEnd,
    /// The energy above rest per unit mass at tf on the exact model, J/kg (T11.35).
    pub excitation_energy_j_kg: f64,
    /// The largest angle of the rope from the vertical on the exact model, degrees.
    pub max_rope_angle_deg: f64,
}

/// Designs the move, simulates it with `settings` and builds the report; a fall is exit 3.
fn report(mv: &Move2d, settings: &SimSettings) -> Result<(Crane2dReport, Trolley2d), CliError> {
    let (trolley, shooting) = mv.design(settings)?;
    let design = mv.spec.pendulum()?;
    let pendulum = mv.truth.unwrap_or(design);
    let (out, _) = trolley.simulate(&pendulum, mv.spec.start, settings, &[])?;
    if let Some(t) = out.fell_at {
        return Err(CliError::Fell(t));
    }
    let [v, a, j] = trolley.peak_magnitudes(CartFigures::DEFAULT_POINTS);
    let s = mv.spec.start;
    let report = Crane2dReport {
        params: Crane2dParams {
            rope_length_m: design.l(),
            g: design.g(),
            d: mv.spec.d,
            tf: mv.spec.tf,
            design: if mv.exact { "exact" } else { "linear" }.into(),
            ansatz: [trolley.x.label(), trolley.y.label()],
            start_deg: [s.alpha, s.alpha_dot, s.beta, s.beta_dot].map(f64::to_degrees),
            plant: mv.truth.map(|p| TruePlant {
                rope_length_m: p.l(),
                g: p.g(),
            }),
        },
        shooting,
        cart_x: crate::cmd_design::measured(trolley.x.as_ref())?,
        cart_y: crate::cmd_design::measured(trolley.y.as_ref())?,
        magnitude: MagnitudePeaks {
            velocity_m_s: v,
            acceleration_m_s2: a,
            jerk_m_s3: j,
        },
        exact: SwingEnd::of(&out.end, out.fictitious_angle_deg()),
        linear: SwingEnd::of(
            &out.linear_end,
            out.linear_fictitious.and_then(|f| f.degrees()),
        ),
        excitation_energy_j_kg: out.excitation_energy,
        max_rope_angle_deg: out.max_rope_angle.to_degrees(),
    };
    finite(&report, &out)?;
    Ok((report, trolley))
}

/// A figure that is not finite is an error (exit 4), never a NaN in the output.
fn finite(r: &Crane2dReport, out: &Crane2dOutcome) -> Result<(), CliError> {
    let all = [
        r.magnitude.velocity_m_s,
        r.magnitude.acceleration_m_s2,
        r.magnitude.jerk_m_s3,
        r.excitation_energy_j_kg,
        r.max_rope_angle_deg,
        out.end.alpha,
        out.end.beta,
        out.end.alpha_dot,
        out.end.beta_dot,
        out.linear_end.alpha,
        out.linear_end.beta,
        out.linear_end.alpha_dot,
        out.linear_end.beta_dot,
    ];
    if all.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(CliError::Numerical(
            "the 2-D move's figures are not finite".into(),
        ))
    }
}

/// `sta design --d X,Y`: the design checked on the exact model with the default settings, a
/// warning line when Θ there is beyond `theta_final_max` (degrees, `--theta-final-max`).
pub fn design(mv: &Move2d, format: Format, theta_final_max: f64) -> Result<(), CliError> {
    let (r, _) = report(mv, &SimSettings::default())?;
    render(&r, format)?;
    let left = match r.exact.theta_final_deg {
        Some(t) if t <= theta_final_max => return Ok(()),
        Some(t) => format!("is left with Θ = {} deg", num(t)),
        None => "ends out of the range where Θ is defined".into(),
    };
    let fix = if mv.exact {
        "feedback (`sta track`) can hold it"
    } else {
        "the exact design (--ansatz exact) ends at rest on it"
    };
    crate::output::say(&format!(
        "warning: the exact model {left} after this {} design (tolerance {} deg, \
         --theta-final-max): {fix}",
        r.params.design,
        num(theta_final_max)
    ));
    Ok(())
}

/// `sta simulate --d X,Y`: the same report with the integrator's settings, and the trace of
/// both axes (`--trace`, `trace_points` samples).
pub fn simulate(
    mv: &Move2d,
    settings: &SimSettings,
    trace: Option<(&Path, usize)>,
    format: Format,
) -> Result<(), CliError> {
    let (r, trolley) = report(mv, settings)?;
    if let Some((path, points)) = trace {
        write_trace(mv, &trolley, settings, path, points)?;
        if crate::sink::is_stdout(path) {
            return Ok(());
        }
    }
    render(&r, format)
}

/// `sta export --d X,Y`: the trolley's two axes sampled on `grid` as CSV, the design checked
/// on the exact model with the default settings like the planar export's.
pub fn export(mv: &Move2d, grid: &sta_core::TimeGrid, path: &Path) -> Result<(), CliError> {
    let (trolley, _) = mv.design(&SimSettings::default())?;
    let mut out = crate::sink::open(path)?;
    let io = |e| crate::sink::io_err(path, e);
    writeln!(out, "t_s,x_m,v_m_s,a_m_s2,y_m,v_y_m_s,a_y_m_s2").map_err(io)?;
    for t in grid.instants() {
        let (x, y) = (trolley.x.cart(t), trolley.y.cart(t));
        writeln!(
            out,
            "{t},{},{},{},{},{},{}",
            x.position, x.velocity, x.acceleration, y.position, y.velocity, y.acceleration
        )
        .map_err(io)?;
    }
    out.flush().map_err(io)
}

/// The trace of a 2-D run: both axes' trolley and both models' swing.
fn write_trace(
    mv: &Move2d,
    trolley: &Trolley2d,
    settings: &SimSettings,
    path: &Path,
    points: usize,
) -> Result<(), CliError> {
    let tf = trolley.duration();
    let n = points.max(2);
    let samples: Vec<f64> = (0..n).map(|i| tf * i as f64 / (n - 1) as f64).collect();
    let pendulum = mv.truth.map_or_else(|| mv.spec.pendulum(), Ok)?;
    let (_, tr) = trolley.simulate(&pendulum, mv.spec.start, settings, &samples)?;
    let mut out = crate::sink::open(path)?;
    let io = |e| crate::sink::io_err(path, e);
    writeln!(
        out,
        "t,x0,vx,ax,y0,vy,ay,alpha,alpha_dot,beta,beta_dot,alpha_linear,beta_linear"
    )
    .map_err(io)?;
    for ((t, e), l) in tr.t.iter().zip(&tr.exact).zip(&tr.linear) {
        let (x, y) = (trolley.x.cart(*t), trolley.y.cart(*t));
        writeln!(
            out,
            "{t:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e}",
            x.position,
            x.velocity,
            x.acceleration,
            y.position,
            y.velocity,
            y.acceleration,
            e.alpha,
            e.alpha_dot,
            e.beta,
            e.beta_dot,
            l.alpha,
            l.beta
        )
        .map_err(io)?;
    }
    out.flush().map_err(io)
}

fn render(r: &Crane2dReport, format: Format) -> Result<(), CliError> {
    match format {
        Format::Json => print_json(&crate::output::to_json(r)?),
        Format::Csv => emit(&csv(r)),
        Format::Table => table(r),
    }
}

fn theta_text(t: Option<f64>) -> String {
    t.map(num).unwrap_or_else(|| "undefined".into())
}

fn csv(r: &Crane2dReport) -> String {
    let t = |v: Option<f64>| v.map(|v| format!("{v:e}")).unwrap_or_default();
    format!(
        "d_x,d_y,tf,design,theta_final_deg,theta_final_linear_deg,alpha_deg,alpha_dot_deg_s,\
         beta_deg,beta_dot_deg_s,peak_v_x,peak_a_x,peak_v_y,peak_a_y,peak_v_norm,peak_a_norm,\
         peak_j_norm\n{:e},{:e},{:e},{},{},{},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e}\n",
        r.params.d[0],
        r.params.d[1],
        r.params.tf,
        r.params.design,
        t(r.exact.theta_final_deg),
        t(r.linear.theta_final_deg),
        r.exact.alpha_deg,
        r.exact.alpha_dot_deg_s,
        r.exact.beta_deg,
        r.exact.beta_dot_deg_s,
        r.cart_x.peak_velocity,
        r.cart_x.peak_acceleration,
        r.cart_y.peak_velocity,
        r.cart_y.peak_acceleration,
        r.magnitude.velocity_m_s,
        r.magnitude.acceleration_m_s2,
        r.magnitude.jerk_m_s3,
    )
}

fn table(r: &Crane2dReport) -> Result<(), CliError> {
    let p = &r.params;
    let row = |k: &str, v: String, u: &'static str| (k.to_string(), v, u);
    let mut head = vec![
        row("rope length", num(p.rope_length_m), "m"),
        row(
            "move d (x, y)",
            format!("{}, {}", num(p.d[0]), num(p.d[1])),
            "m",
        ),
        row("duration tf", num(p.tf), "s"),
    ];
    if let Some(t) = &p.plant {
        head.push(row(
            "simulated on",
            format!("l = {} m, g = {} m/s^2", num(t.rope_length_m), num(t.g)),
            "",
        ));
    }
    head.extend([
        row("design", p.design.clone(), ""),
        row(
            "ansatz (x, y)",
            format!("{}, {}", p.ansatz[0], p.ansatz[1]),
            "",
        ),
    ]);
    if let Some(s) = &r.shooting {
        head.push(row("shooting iterations", s.iterations.to_string(), ""));
        head.push(row("shooting residual", num(s.residual), ""));
    }
    print_table("2-D move", &head)?;
    let axis = |c: &CartFigures| [c.peak_velocity, c.peak_acceleration, c.peak_jerk];
    print_table(
        "trolley: peak speed, acceleration, jerk",
        &peak_rows(axis(&r.cart_x), axis(&r.cart_y), &r.magnitude),
    )?;
    let swing = |e: &SwingEnd| {
        format!(
            "{}, {}, {}, {}",
            num(e.alpha_deg),
            num(e.alpha_dot_deg_s),
            num(e.beta_deg),
            num(e.beta_dot_deg_s)
        )
    };
    print_table(
        "at tf",
        &[
            row(
                "final excitation Θ (exact)",
                theta_text(r.exact.theta_final_deg),
                "deg",
            ),
            row(
                "final excitation Θ (linear)",
                theta_text(r.linear.theta_final_deg),
                "deg",
            ),
            row("α, α', β, β' (exact)", swing(&r.exact), "deg, deg/s"),
            row("α, α', β, β' (linear)", swing(&r.linear), "deg, deg/s"),
            row("max rope angle (exact)", num(r.max_rope_angle_deg), "deg"),
        ],
    )
}

/// The rows of a trolley's peaks table: peak speed, acceleration and jerk of the x axis, the y
/// axis (each `[m/s, m/s², m/s³]`) and the vector's magnitude.
pub(crate) fn peak_rows(
    x: [f64; 3],
    y: [f64; 3],
    magnitude: &MagnitudePeaks,
) -> Vec<(String, String, &'static str)> {
    let m = magnitude;
    [
        ("x axis", x),
        ("y axis", y),
        (
            "magnitude",
            [m.velocity_m_s, m.acceleration_m_s2, m.jerk_m_s3],
        ),
    ]
    .into_iter()
    .map(|(label, [v, a, j])| {
        (
            label.to_string(),
            format!("{}, {}, {}", num(v), num(a), num(j)),
            "m/s, m/s^2, m/s^3",
        )
    })
    .collect()
}
