//! The 2-D crane's simulator: a hanging load on a rope of constant length below a trolley that
//! moves in x and y, the spherical pendulum on a moving support (`docs/theory.md` §11.2,
//! (T11.30)–(T11.36)), on the exact model (T11.32)–(T11.33) and the linear one (T11.34), through
//! the crate's DOP853.
//!
//! The trolley's two axes are two [`CartMotion`]s (the y axis a second input channel, as the
//! rope is for hoisting), so every single-input design can drive either axis. The swing is
//! written in two Cardan angles, α in the x–z plane and β out of it, which are regular at the
//! hanging rest. Θ at tf comes from the total energy above rest (T11.35)–(T11.36).

use sta_core::{CartMotion, Orientation, Pendulum};

use crate::dop853::{self, Settings};
use crate::error::SimError;
use crate::fictitious::FictitiousAngle;
use crate::models::FALL_ANGLE;
use crate::settings::{Method, SimSettings};

/// The swing at the start of a 2-D move: the Cardan angles of (T11.30) and their rates.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SwingState {
    /// α, the swing in the x–z plane, rad.
    pub alpha: f64,
    /// α', rad/s.
    pub alpha_dot: f64,
    /// β, the swing out of the x–z plane (towards +y), rad.
    pub beta: f64,
    /// β', rad/s.
    pub beta_dot: f64,
}

impl SwingState {
    /// The state as the integrator's `[α, β, α', β']`.
    fn as_array(self) -> [f64; 4] {
        [self.alpha, self.beta, self.alpha_dot, self.beta_dot]
    }

    /// The state from the integrator's `[α, β, α', β']`.
    fn from_array(y: [f64; 4]) -> Self {
        Self {
            alpha: y[0],
            beta: y[1],
            alpha_dot: y[2],
            beta_dot: y[3],
        }
    }

    /// The energy above rest per unit mass of the load on a rope of length `l` (m) under `g`
    /// (m/s²), J/kg (T11.35).
    pub fn energy(&self, l: f64, g: f64) -> f64 {
        let cb = self.beta.cos();
        // 1 − cos α cos β in half angles: the difference loses every digit near rest
        let (ha, hb) = ((0.5 * self.alpha).sin(), (0.5 * self.beta).sin());
        let drop = 2.0 * ha * ha + self.alpha.cos() * 2.0 * hb * hb;
        0.5 * l * l * (cb * cb * self.alpha_dot * self.alpha_dot + self.beta_dot * self.beta_dot)
            + g * l * drop
    }

    /// The rope's angle from the vertical, φ with `cos φ = cos α cos β`, rad.
    pub fn rope_angle(&self) -> f64 {
        (self.alpha.cos() * self.beta.cos()).clamp(-1.0, 1.0).acos()
    }

    /// Whether every component is finite.
    fn is_finite(&self) -> bool {
        self.as_array().iter().all(|v| v.is_finite())
    }
}

/// The figures of a 2-D run on both models.
#[derive(Debug, Clone, PartialEq)]
pub struct Crane2dOutcome {
    /// The exact model's swing at tf (at the fall, when it fell).
    pub end: SwingState,
    /// The linear model's swing at tf.
    pub linear_end: SwingState,
    /// Θ of the exact model's end state (T11.36); `None` when the load fell.
    pub fictitious: Option<FictitiousAngle>,
    /// Θ of the linear model's end state (T11.36).
    pub linear_fictitious: Option<FictitiousAngle>,
    /// The energy above rest per unit mass at tf on the exact model, J/kg (T11.35).
    pub excitation_energy: f64,
    /// max φ, the rope's angle from the vertical, over the accepted steps' ends, rad.
    pub max_rope_angle: f64,
    /// When φ reached 90°, s.
    pub fell_at: Option<f64>,
    /// The exact run's integrator counts.
    pub counts: dop853::Counts,
}

impl Crane2dOutcome {
    /// Θ in degrees on the exact model, when defined.
    pub fn fictitious_angle_deg(&self) -> Option<f64> {
        self.fictitious.and_then(|f| f.degrees())
    }
}

/// A 2-D run sampled at the asked instants: both models' swings.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Crane2dTrace {
    /// Instants, s.
    pub t: Vec<f64>,
    /// The exact model's swing.
    pub exact: Vec<SwingState>,
    /// The linear model's swing.
    pub linear: Vec<SwingState>,
}

/// The exact model's accelerations `[α'', β'']` (T11.32)–(T11.33) at the swing `y = [α, β, α',
/// β']` under the trolley's accelerations `ux`, `uy` (m/s²).
#[inline]
pub fn exact_accelerations(l: f64, g: f64, y: &[f64; 4], ux: f64, uy: f64) -> [f64; 2] {
    let [a, b, ad, bd] = *y;
    let (sa, ca) = a.sin_cos();
    let (sb, cb) = b.sin_cos();
    let add = (2.0 * l * sb * ad * bd - ux * ca - g * sa) / (l * cb);
    let bdd = (ux * sa * sb - uy * cb - g * ca * sb) / l - sb * cb * ad * ad;
    [add, bdd]
}

/// The one integration of a 2-D swing from `start` over `[0, tf]`, sampling `samples` by the
/// quintic dense output; stops at the fall when `falls`. Returns the end state, max φ, the fall
/// time and the counts.
#[allow(clippy::too_many_arguments)]
fn run(
    accel: impl Fn(f64, &[f64; 4]) -> [f64; 2],
    falls: bool,
    start: SwingState,
    tf: f64,
    s: &SimSettings,
    samples: &[f64],
    out: &mut Vec<SwingState>,
) -> Result<(SwingState, f64, Option<f64>, dop853::Counts), SimError> {
    let settings = Settings {
        rtol: s.rtol,
        atol: s.atol,
        h_max: tf,
        max_steps: s.max_steps,
        growth: 0.0,
    };
    let mut end = start;
    let (mut peak, mut fell, mut bad) = (start.rope_angle(), None, None);
    let mut next = 0;
    let counts = dop853::integrate_steps(
        |t, y: &[f64; 4], dy: &mut [f64; 4]| {
            let [add, bdd] = accel(t, y);
            *dy = [y[2], y[3], add, bdd];
        },
        0.0,
        tf,
        start.as_array(),
        &settings,
        |step| {
            let (qa, qb) = (step.second_order(0), step.second_order(1));
            while next < samples.len() && samples[next] <= step.t {
                let ts = samples[next];
                out.push(SwingState {
                    alpha: qa.value(ts),
                    alpha_dot: qa.rate(ts),
                    beta: qb.value(ts),
                    beta_dot: qb.rate(ts),
                });
                next += 1;
            }
            end = SwingState::from_array(*step.y);
            if !end.is_finite() {
                bad = Some(step.t);
                return true;
            }
            let phi = end.rope_angle();
            peak = peak.max(phi);
            if falls && (phi >= FALL_ANGLE || end.beta.abs() >= FALL_ANGLE) {
                fell = Some(step.t);
                return true;
            }
            false
        },
    )
    .map_err(|e| SimError::Integration {
        t: tf,
        reason: e.to_string(),
    })?;
    if let Some(t) = bad {
        return Err(SimError::NonFinite { t });
    }
    Ok((end, peak, fell, counts))
}

/// Simulates the trolley driven by `x` along x and `y` along y (each at rest outside its own
/// `[0, tf]`; the run lasts the longer of the two) with the load on `pendulum` (its length and
/// gravity; hanging only), from the swing `start`, on the exact model (T11.32)–(T11.33) and the
/// linear one (T11.34); `samples` (s, increasing, within `[0, tf]`) are traced on both.
pub fn simulate_crane2d(
    x: &dyn CartMotion,
    y: &dyn CartMotion,
    pendulum: &Pendulum,
    start: SwingState,
    settings: &SimSettings,
    samples: &[f64],
) -> Result<(Crane2dOutcome, Crane2dTrace), SimError> {
    let tf = check(x, y, pendulum, start, settings)?;
    let (l, g) = (pendulum.l(), pendulum.g());
    let mut exact = Vec::with_capacity(samples.len());
    let (end, max_rope_angle, fell_at, counts) = run(
        |t, q| exact_accelerations(l, g, q, x.acceleration(t), y.acceleration(t)),
        true,
        start,
        tf,
        settings,
        samples,
        &mut exact,
    )?;
    let mut linear = Vec::with_capacity(samples.len());
    let (linear_end, _, _, _) = run(
        |t, q| {
            [
                -(x.acceleration(t) + g * q[0]) / l,
                -(y.acceleration(t) + g * q[1]) / l,
            ]
        },
        false,
        start,
        tf,
        settings,
        samples,
        &mut linear,
    )?;
    let range = 2.0 * g * l;
    let excitation_energy = end.energy(l, g);
    let fictitious = match fell_at {
        Some(_) => None,
        None => FictitiousAngle::from_energy(excitation_energy, range),
    };
    let n = exact.len().min(linear.len());
    let trace = Crane2dTrace {
        t: samples[..n].to_vec(),
        exact: exact[..n].to_vec(),
        linear: linear[..n].to_vec(),
    };
    Ok((
        Crane2dOutcome {
            end,
            linear_end,
            fictitious,
            linear_fictitious: FictitiousAngle::from_energy(linear_end.energy(l, g), range),
            excitation_energy,
            max_rope_angle,
            fell_at,
            counts,
        },
        trace,
    ))
}

/// The exact model's end state alone of [`simulate_crane2d`]'s run (to the bit), and when the
/// load fell: what a shooting residual needs, without the linear model's integration.
pub fn crane2d_exact_end(
    x: &dyn CartMotion,
    y: &dyn CartMotion,
    pendulum: &Pendulum,
    start: SwingState,
    settings: &SimSettings,
) -> Result<(SwingState, Option<f64>), SimError> {
    let tf = check(x, y, pendulum, start, settings)?;
    let (l, g) = (pendulum.l(), pendulum.g());
    let (end, _, fell_at, _) = run(
        |t, q| exact_accelerations(l, g, q, x.acceleration(t), y.acceleration(t)),
        true,
        start,
        tf,
        settings,
        &[],
        &mut Vec::new(),
    )?;
    Ok((end, fell_at))
}

/// What [`simulate_crane2d`] refuses; the run's duration, s.
fn check(
    x: &dyn CartMotion,
    y: &dyn CartMotion,
    pendulum: &Pendulum,
    start: SwingState,
    settings: &SimSettings,
) -> Result<f64, SimError> {
    if pendulum.orientation() != Orientation::Hanging {
        return Err(SimError::Crane2d {
            what: "is for the hanging crane",
        });
    }
    if settings.method != Method::Dop853 {
        return Err(SimError::Crane2d {
            what: "is integrated by dop853 only",
        });
    }
    let tf = x.duration().max(y.duration());
    if !(tf.is_finite() && tf > 0.0) {
        return Err(SimError::InvalidInput {
            name: "tf",
            value: tf,
            reason: "the motion's duration must be positive and finite",
        });
    }
    if !start.is_finite() {
        return Err(SimError::InvalidInput {
            name: "start swing",
            value: f64::NAN,
            reason: "the start angles and rates must be finite",
        });
    }
    if start.rope_angle() >= FALL_ANGLE || start.beta.abs() >= FALL_ANGLE {
        return Err(SimError::Crane2d {
            what: "starts below the trolley's plane (the rope's angle from the vertical must \
                   be under 90°)",
        });
    }
    Ok(tf)
}

#[cfg(test)]
mod tests;
