//! The hoisting crane's simulators: the hanging load on a rope whose length l(t) is prescribed,
//! under a prescribed trolley, on the exact model `l θ'' + 2 l' θ' + g sin θ = −x0'' cos θ`
//! (`docs/theory.md` (T11.1)) and the linear one (T11.2), through the crate's DOP853.
//!
//! The length varies in time, so these are not [`Plant`]s (whose right-hand
//! side has no time): the rope is a second input channel, read from its
//! [`HoistProfile`]. The exact model is integrated in the deviation form from the design's
//! own angle (T6.1), the linear one directly, so that a linear design's rest at the end is
//! measured, not assumed. Θ at tf is that of the pendulum of the final length (T11.11).

use sta_core::{CartMotion, HoistProfile, Orientation, Pendulum, Plant};

use crate::dop853::{self, Settings};
use crate::error::SimError;
use crate::fictitious::FictitiousAngle;
use crate::models::FALL_ANGLE;
use crate::outcome::{LinearOutcome, LinkOutcome, LinkTrace, Outcome, Stats, Trace};
use crate::settings::{ErrorControl, Formulation, Method, SimSettings};

/// The figures of a hoisting run on both models.
#[derive(Debug, Clone, PartialEq)]
pub struct HoistOutcome {
    /// θ(tf) on the exact model, rad (at the fall, when it fell).
    pub theta_final: f64,
    /// θ'(tf) on the exact model, rad/s.
    pub theta_dot_final: f64,
    /// Θ of the final state for the final length (T11.11); `None` when the load fell.
    pub fictitious: Option<FictitiousAngle>,
    /// max |θ| over the accepted steps' ends of the exact run, rad.
    pub max_abs_theta: f64,
    /// When |θ| reached π/2, s.
    pub fell_at: Option<f64>,
    /// θ(tf) on the linear model, rad.
    pub linear_theta_final: f64,
    /// θ'(tf) on the linear model, rad/s.
    pub linear_theta_dot_final: f64,
    /// The rope's length at tf, m.
    pub rope_length_final: f64,
    /// Right-hand-side evaluations of both runs.
    pub evaluations: u32,
    /// The exact run's integrator counts.
    pub counts: dop853::Counts,
    /// max |θ| over the accepted steps' ends of the linear run, rad.
    pub linear_max_abs_theta: f64,
}

impl HoistOutcome {
    /// Θ in degrees, when defined.
    pub fn fictitious_angle_deg(&self) -> Option<f64> {
        self.fictitious.and_then(|f| f.degrees())
    }
}

/// A hoisting run sampled at evenly spaced instants: the exact and linear angles.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HoistTrace {
    /// Instants, s.
    pub t: Vec<f64>,
    /// θ on the exact model, rad.
    pub theta: Vec<f64>,
    /// θ' on the exact model, rad/s.
    pub theta_dot: Vec<f64>,
    /// θ on the linear model, rad.
    pub theta_linear: Vec<f64>,
    /// θ' on the linear model, rad/s.
    pub theta_linear_dot: Vec<f64>,
}

/// The designed angle (with its first two derivatives) the exact run departs from.
fn reference<M: CartMotion + ?Sized>(trolley: &M, t: f64) -> [f64; 3] {
    let mut r = [[0.0; 3]; 1];
    trolley.reference(t, &mut r);
    r[0]
}

/// One integration of `[q, q']` with `q'' = accel(t, q, q')`, sampling `samples` (sorted) by the
/// quintic dense output; stops when `|shown(t, q)|` reaches the fall angle, if `falls`. Returns
/// the end state, the largest `|shown(t, q)|` at the steps' ends, the stop time and the
/// integrator's counts.
#[allow(clippy::type_complexity)]
fn run(
    accel: impl Fn(f64, f64, f64) -> f64,
    shown: impl Fn(f64, f64) -> f64,
    falls: bool,
    tf: f64,
    s: &SimSettings,
    samples: &[f64],
    out: &mut Vec<[f64; 2]>,
) -> Result<([f64; 2], f64, Option<f64>, dop853::Counts), SimError> {
    let settings = Settings {
        rtol: s.rtol,
        atol: s.atol,
        h_max: tf,
        max_steps: s.max_steps,
        growth: 0.0,
    };
    let (mut end, mut peak, mut fell, mut bad) = ([0.0; 2], 0.0f64, None, None);
    let mut next = 0;
    let counts = dop853::integrate_steps(
        |t, y: &[f64; 2], dy: &mut [f64; 2]| *dy = [y[1], accel(t, y[0], y[1])],
        0.0,
        tf,
        [0.0; 2],
        &settings,
        |step| {
            let q = step.second_order(0);
            while next < samples.len() && samples[next] <= step.t {
                let ts = samples[next];
                out.push([q.value(ts), q.rate(ts)]);
                next += 1;
            }
            end = *step.y;
            if !(end[0].is_finite() && end[1].is_finite()) {
                bad = Some(step.t);
                return true;
            }
            let th = shown(step.t, end[0]).abs();
            peak = peak.max(th);
            if falls && th >= FALL_ANGLE {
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

/// Simulates `trolley` with the rope following `rope` under gravity `g` (m/s²) on the exact
/// and the linear model, both starting at rest; `points > 1` also samples both runs.
pub fn simulate_hoist(
    trolley: &dyn CartMotion,
    rope: &HoistProfile,
    g: f64,
    settings: &SimSettings,
    points: usize,
) -> Result<(HoistOutcome, HoistTrace), SimError> {
    let tf = trolley.duration();
    let samples: Vec<f64> = if points > 1 {
        (0..points)
            .map(|i| tf * i as f64 / (points - 1) as f64)
            .collect()
    } else {
        Vec::new()
    };
    simulate_hoist_at(trolley, rope, g, settings, &samples)
}

/// As [`simulate_hoist`], sampled at the given `samples` (s, increasing, within `[0, tf]`).
pub fn simulate_hoist_at<M: CartMotion + ?Sized>(
    trolley: &M,
    rope: &HoistProfile,
    g: f64,
    settings: &SimSettings,
    samples: &[f64],
) -> Result<(HoistOutcome, HoistTrace), SimError> {
    hoist_runs(
        trolley.as_cart_motion(),
        rope,
        g,
        settings,
        samples,
        Models::Both,
    )
}

/// Which models a hoisting run integrates: a caller that reports one model's figures does not
/// pay for the other's run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Models {
    /// The exact model alone (the linear figures are zero).
    Exact,
    /// The linear model alone (the exact figures are zero).
    Linear,
    /// Both.
    Both,
}

impl Models {
    fn exact(self) -> bool {
        self != Models::Linear
    }

    fn linear(self) -> bool {
        self != Models::Exact
    }
}

/// The runs of `models` (a model not run has zero figures; the trace is sampled only when
/// both are).
fn hoist_runs(
    trolley: &dyn CartMotion,
    rope: &HoistProfile,
    g: f64,
    settings: &SimSettings,
    samples: &[f64],
    models: Models,
) -> Result<(HoistOutcome, HoistTrace), SimError> {
    let tf = trolley.duration();
    if !(tf.is_finite() && tf > 0.0) {
        return Err(SimError::InvalidInput {
            name: "tf",
            value: tf,
            reason: "the motion's duration must be positive and finite",
        });
    }
    let rope_at = |t: f64| {
        let mut l = [0.0; 2];
        rope.derivatives(t, &mut l);
        l
    };
    // exact model, deviation η = θ − θ_ref from the design's angle (T6.1)
    let mut exact_samples = Vec::with_capacity(samples.len());
    let (e, max_eta_theta, fell, ev_exact) = if !models.exact() {
        ([0.0; 2], 0.0, None, dop853::Counts::default())
    } else {
        run(
            |t, eta, eta_dot| {
                let mut r = [[0.0; 3]; 1];
                let u = trolley.reference_and_acceleration(t, &mut r);
                let r = r[0];
                let (th, thd) = (r[0] + eta, r[1] + eta_dot);
                let [l, ld] = rope_at(t);
                (-u * th.cos() - 2.0 * ld * thd - g * th.sin()) / l - r[2]
            },
            |t, eta| reference(trolley, t)[0] + eta,
            true,
            tf,
            settings,
            samples,
            &mut exact_samples,
        )?
    };
    let t_end = fell.unwrap_or(tf);
    let r = reference(trolley, t_end);
    let (theta_final, theta_dot_final) = (r[0] + e[0], r[1] + e[1]);
    let mut linear_samples = Vec::with_capacity(samples.len());
    let (lin, linear_peak, _, ev_linear) = if !models.linear() {
        ([0.0; 2], 0.0, None, dop853::Counts::default())
    } else {
        run(
            |t, th, thd| {
                let [l, ld] = rope_at(t);
                (-trolley.acceleration(t) - 2.0 * ld * thd - g * th) / l
            },
            |_, th| th,
            // the linear model has no fall
            false,
            tf,
            settings,
            samples,
            &mut linear_samples,
        )?
    };
    let l1 = rope.final_length();
    let fictitious = match fell {
        Some(_) => None,
        None => {
            let p = final_pendulum(l1, g)?;
            Some(FictitiousAngle::from_state(
                &p,
                theta_final,
                theta_dot_final,
            ))
        }
    };
    let mut trace = HoistTrace::default();
    for (i, &t) in samples.iter().enumerate() {
        let (Some(x), Some(y)) = (exact_samples.get(i), linear_samples.get(i)) else {
            break;
        };
        let r = reference(trolley, t);
        trace.t.push(t);
        trace.theta.push(r[0] + x[0]);
        trace.theta_dot.push(r[1] + x[1]);
        trace.theta_linear.push(y[0]);
        trace.theta_linear_dot.push(y[1]);
    }
    Ok((
        HoistOutcome {
            theta_final,
            theta_dot_final,
            fictitious,
            max_abs_theta: max_eta_theta,
            fell_at: fell,
            linear_theta_final: lin[0],
            linear_theta_dot_final: lin[1],
            rope_length_final: rope_at(tf)[0],
            evaluations: ev_exact.evaluations + ev_linear.evaluations,
            counts: ev_exact,
            linear_max_abs_theta: linear_peak,
        },
        trace,
    ))
}

/// The rope and gravity a hoisting move is simulated with on `plant`: the designed rope with
/// the load hung lower below the hook by the plant's length minus the rope's initial one (the
/// offset stays through the move: a true plant of another length is the design's rope with
/// that offset), and the plant's gravity. Only a single hanging point pendulum hoists.
pub fn rope_on<P: Plant + ?Sized>(
    rope: &HoistProfile,
    plant: &P,
    settings: &SimSettings,
) -> Result<(HoistProfile, f64), SimError> {
    if settings.method != Method::Dop853 {
        return Err(SimError::Hoisting {
            what: "is integrated by dop853 only",
        });
    }
    let p = match plant.point_pendulum() {
        Some(p) if plant.coordinates() == 1 && plant.cart_force_model().is_none() => p,
        _ => {
            return Err(SimError::Hoisting {
                what: "is simulated on a single hanging point pendulum without a cart mass only",
            })
        }
    };
    if p.orientation() != Orientation::Hanging {
        return Err(SimError::Hoisting {
            what: "is for the hanging crane",
        });
    }
    let offset = p.l() - rope.initial();
    let (start, end) = rope.interval();
    let shifted = HoistProfile::new(
        rope.initial() + offset,
        rope.final_length() + offset,
        start,
        end,
    )
    .map_err(|_| SimError::InvalidInput {
        name: "l",
        value: p.l(),
        reason: "the rope with the plant's length offset must stay positive",
    })?;
    Ok((if offset == 0.0 { *rope } else { shifted }, p.g()))
}

/// Energy above rest per unit mass of the pendulum of length `l` (m) at `(θ, θ')`, J/kg.
fn energy(l: f64, g: f64, theta: f64, theta_dot: f64) -> f64 {
    0.5 * l * l * theta_dot * theta_dot + g * l * (1.0 - theta.cos())
}

/// The [`Simulator`](crate::Simulator)'s figures of a hoisting run: the exact model's
/// [`Outcome`], the linear model's [`LinearOutcome`] and the [`Trace`] at `samples`.
/// A model not in `models` is not run and its figures are zero (for
/// [`Simulator::simulate`](crate::Simulator::simulate), which reports the exact model's, and
/// [`Simulator::simulate_linear`](crate::Simulator::simulate_linear), the linear one's).
pub(crate) fn simulator_run(
    trolley: &dyn CartMotion,
    rope: &HoistProfile,
    plant: &dyn Plant,
    settings: &SimSettings,
    samples: &[f64],
    models: Models,
) -> Result<(Outcome, LinearOutcome, Trace), SimError> {
    let (rope, g) = rope_on(rope, plant, settings)?;
    let (o, tr) = hoist_runs(trolley, &rope, g, settings, samples, models)?;
    let l1 = rope.final_length();
    let theta_error_estimate_deg = if settings.error_estimate && models.exact() {
        let tight = SimSettings {
            rtol: (settings.rtol / 100.0).max(1e-15),
            atol: (settings.atol / 100.0).max(crate::settings::MIN_ATOL / 100.0),
            max_steps: settings.max_steps.saturating_mul(4),
            ..*settings
        };
        let (fine, _) = hoist_runs(trolley, &rope, g, &tight, &[], Models::Exact)?;
        match (o.fictitious_angle_deg(), fine.fictitious_angle_deg()) {
            (Some(a), Some(b)) => Some((a - b).abs()),
            _ => None,
        }
    } else {
        None
    };
    let outcome = Outcome {
        theta_final: o.theta_final,
        theta_dot_final: o.theta_dot_final,
        fictitious: o.fictitious,
        max_abs_theta: o.max_abs_theta,
        fell_at: o.fell_at,
        stats: Stats {
            evaluations: o.counts.evaluations,
            accepted_steps: o.counts.accepted,
            rejected_steps: o.counts.rejected,
        },
        links: vec![LinkOutcome {
            theta_final: o.theta_final,
            theta_dot_final: o.theta_dot_final,
            max_abs_theta: o.max_abs_theta,
        }],
        excitation_energy: energy(l1, g, o.theta_final, o.theta_dot_final),
        formulation: Formulation::Deviation,
        error_control: ErrorControl::Step,
        theta_error_estimate_deg,
        force: None,
        // a hoisting run starts at rest (refused otherwise) and ends against rest
        end_state_error: None,
    };
    let final_pendulum = final_pendulum(l1, g)?;
    let (lt, ltd) = (o.linear_theta_final, o.linear_theta_dot_final);
    let linear = LinearOutcome {
        theta_final: lt,
        theta_dot_final: ltd,
        fictitious: Some(FictitiousAngle::from_state(&final_pendulum, lt, ltd)),
        links: vec![LinkOutcome {
            theta_final: lt,
            theta_dot_final: ltd,
            max_abs_theta: o.linear_max_abs_theta,
        }],
        excitation_energy: energy(l1, g, lt, ltd),
        force: None,
        end_state_error: None,
    };
    let link = LinkTrace {
        theta: tr.theta.clone(),
        theta_dot: tr.theta_dot.clone(),
        theta_linear: tr.theta_linear.clone(),
        theta_linear_dot: tr.theta_linear_dot.clone(),
    };
    let trace = Trace {
        t: tr.t,
        theta: tr.theta,
        theta_dot: tr.theta_dot,
        theta_linear: tr.theta_linear,
        theta_linear_dot: tr.theta_linear_dot,
        links: vec![link],
        force_n: Vec::new(),
        force_linear_n: Vec::new(),
    };
    Ok((outcome, linear, trace))
}

/// The hanging pendulum of the rope's final length `l1` (m) under `g` (m/s²), on which Θ at tf
/// is measured (`docs/theory.md` §11.1).
fn final_pendulum(l1: f64, g: f64) -> Result<Pendulum, SimError> {
    Ok(Pendulum::new(l1)
        .and_then(|p| p.with_gravity(g))
        .map_err(|_| SimError::InvalidInput {
            name: "l-final",
            value: l1,
            reason: "the final length and g must be positive",
        })?
        .with_orientation(Orientation::Hanging))
}

#[cfg(test)]
mod tests;
