//! One run of a model: the integration of its right-hand side with the method of the settings
//! (the crate's DOP853 on a fixed-size state, or `ode_solvers`' DOP853 / Dopri5 with time as the
//! last state component), every accepted step reported to the tracker, and the exact run's
//! figures collected from it (`docs/theory.md` §3, §6, (T7.8)). The [`Simulator`] resolves what
//! to run; this is how it runs.
//!
//! [`Simulator`]: crate::Simulator

use ode_solvers::{DVector, Dop853, Dopri5, System};
use sta_core::{CartMotion, Plant};

use crate::dop853;
use crate::ends::Ends;
use crate::error::SimError;
use crate::fictitious::FictitiousAngle;
use crate::force::{self, ForceOf, StepLog};
use crate::models::Model;
use crate::outcome::{Outcome, Stats};
use crate::settings::{ErrorControl, Formulation, Method, SimSettings};
use crate::tracker::{Samples, Tracker};

/// How an exact run integrates: the resolved settings.
#[derive(Debug, Clone, Copy)]
pub(crate) struct How {
    /// The form integrated: the coordinates or the deviation from the design's reference.
    pub(crate) formulation: Formulation,
    /// What the tolerances bound: each step or the final state.
    pub(crate) error_control: ErrorControl,
    /// The growth rate the tolerances are weighted by (1/s; 0 for per-step control).
    pub(crate) growth: f64,
}

/// The fastest rate (1/s) at which the linear model of `plant` amplifies a perturbation: the
/// largest real part of its modes' roots, 0 when none grows.
pub(crate) fn growth_rate<P: Plant + ?Sized>(plant: &P) -> f64 {
    plant
        .flat()
        .modes
        .iter()
        .map(|m| m.root().0)
        .filter(|r| r.is_finite())
        .fold(0.0, f64::max)
}

/// Integrates the exact `model` of `plant` under `motion` and collects the figures.
#[allow(clippy::too_many_arguments)]
pub(crate) fn run_exact<const D: usize, R: Model, M: CartMotion + ?Sized, P: Plant + ?Sized>(
    model: &R,
    motion: &M,
    plant: &P,
    q0: &[f64],
    qd0: &[f64],
    grid: Option<&[f64]>,
    settings: &SimSettings,
    how: How,
    ends: &Ends,
) -> Result<(Outcome, Option<Samples>, Option<StepLog>), SimError> {
    let n = D / 2;
    let mut tracker = Tracker::new(model, q0, qd0, grid);
    // a start beyond the fall angle (a swing-up) is judged by its end state, not the rule
    tracker.detect_fall &= settings.fall_rule.applies(model.fallen(q0));
    if plant.cart_force_model().is_some() {
        tracker.log = Some(StepLog::new(n));
    }
    let stats = integrate::<D, _>(model, &mut tracker, model.duration(), settings, how.growth)?;
    let (q, qd) = tracker.final_state();
    let (dq, dqd) = ends.relative(&q[..n], &qd[..n]);
    let energy = plant.excitation_energy(&dq[..n], &dqd[..n]);
    if !energy.is_finite() {
        return Err(SimError::NonFinite { t: tracker.last_t });
    }
    let links = tracker.links(&q, &qd);
    let outcome = Outcome {
        theta_final: q[0],
        theta_dot_final: qd[0],
        fictitious: if tracker.fell_at.is_some() {
            None
        } else {
            FictitiousAngle::of_plant(plant, &dq[..n], &dqd[..n])
        },
        end_state_error: match tracker.fell_at {
            Some(_) => None,
            None => ends.error(motion, &q[..n], &qd[..n]),
        },
        max_abs_theta: links.iter().map(|l| l.max_abs_theta).fold(0.0, f64::max),
        fell_at: tracker.fell_at,
        stats,
        links,
        excitation_energy: energy,
        formulation: how.formulation,
        error_control: how.error_control,
        theta_error_estimate_deg: None,
        force: tracker.log.as_ref().and_then(|log| {
            let of = ForceOf::Exact {
                deviation: how.formulation == Formulation::Deviation,
            };
            let t_end = tracker.fell_at.unwrap_or(model.duration());
            force::figures(plant, motion, of, log, t_end)
        }),
    };
    Ok((outcome, tracker.samples.take(), tracker.log.take()))
}

/// Integrates `model` from the tracker's state to `tf` with the method of `s`, reporting every
/// accepted step to the tracker; `growth` > 0 weights the tolerances for the final state's
/// error ([`ErrorControl::Final`]).
pub(crate) fn integrate<const D: usize, R: Model>(
    model: &R,
    tracker: &mut Tracker,
    tf: f64,
    s: &SimSettings,
    growth: f64,
) -> Result<Stats, SimError> {
    let fail = |tracker: &Tracker, reason: String| SimError::Integration {
        t: tracker.last_t,
        reason,
    };
    if !(tf.is_finite() && tf > 0.0) {
        return Err(SimError::InvalidInput {
            name: "tf",
            value: tf,
            reason: "the motion's duration must be positive and finite",
        });
    }
    if s.method == Method::Dop853 {
        let settings = dop853::Settings {
            rtol: s.rtol,
            atol: s.atol,
            h_max: tf,
            max_steps: s.max_steps,
            growth,
        };
        let mut y0 = [0.0; D];
        y0.copy_from_slice(&tracker.last_y[..D]);
        let result = dop853::integrate(
            |t, y: &[f64; D], dy: &mut [f64; D]| model.rhs(t, y, dy),
            0.0,
            tf,
            y0,
            &settings,
            |t, y, dy| tracker.step::<D, R>(model, t, y, dy),
        );
        if tracker.non_finite {
            return Err(SimError::NonFinite { t: tracker.last_t });
        }
        return result
            .map(|c| Stats {
                evaluations: c.evaluations,
                accepted_steps: c.accepted,
                rejected_steps: c.rejected,
            })
            .map_err(|e| fail(tracker, e.to_string()));
    }
    let mut y0 = DVector::zeros(D + 1);
    y0.as_mut_slice()[..D].copy_from_slice(&tracker.last_y[..D]);
    let upstream = Upstream::<R, D> {
        model,
        tracker: &mut *tracker,
    };
    let dop853 = s.method == Method::Dop853OdeSolvers;
    // ode_solvers keeps its tolerances for the whole run: the weight of the first step
    let w = dop853::tolerance_weight(growth, tf, s.rtol);
    let (rtol, atol) = (s.rtol * w, s.atol * w);
    let (fac1, fac2) = if dop853 { (0.333, 6.0) } else { (0.2, 10.0) };
    macro_rules! go {
        ($solver:ident) => {{
            let mut solver = $solver::from_param(
                upstream,
                0.0,
                tf,
                tf,
                y0,
                rtol,
                atol,
                0.9,
                0.0,
                fac1,
                fac2,
                tf,
                0.0,
                s.max_steps,
                1000,
                ode_solvers::dop_shared::OutputType::Sparse,
            );
            solver.integrate().map(|st| Stats {
                evaluations: st.num_eval,
                accepted_steps: st.accepted_steps,
                rejected_steps: st.rejected_steps,
            })
        }};
    }
    let result = if dop853 { go!(Dop853) } else { go!(Dopri5) };
    if tracker.non_finite {
        return Err(SimError::NonFinite { t: tracker.last_t });
    }
    result.map_err(|e| fail(tracker, e.to_string()))
}

/// The `ode_solvers` view of a model: state `[q, q', t]`.
struct Upstream<'a, R, const D: usize> {
    model: &'a R,
    tracker: &'a mut Tracker,
}

impl<R: Model, const D: usize> System<f64, DVector<f64>> for Upstream<'_, R, D> {
    fn system(&self, _x: f64, y: &DVector<f64>, dy: &mut DVector<f64>) {
        let n = self.model.n();
        let (y, dy) = (y.as_slice(), dy.as_mut_slice());
        let t = y[2 * n];
        let (dq, rest) = dy.split_at_mut(n);
        dq.copy_from_slice(&y[n..2 * n]);
        self.model.accel(t, &y[..n], &y[n..2 * n], &mut rest[..n]);
        rest[n] = 1.0;
    }

    fn solout(&mut self, _x: f64, y: &DVector<f64>, dy: &DVector<f64>) -> bool {
        let n = self.model.n();
        let (y, dy) = (y.as_slice(), dy.as_slice());
        self.tracker
            .step::<D, R>(self.model, y[2 * n], &y[..2 * n], &dy[..2 * n])
    }
}
