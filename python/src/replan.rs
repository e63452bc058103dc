//! `sta.Replanner`: re-planning a linear design from a measured state at control rate
//! (`sta_core::Replanner`, `docs/theory.md` §12.2, (T12.14)–(T12.19)): the conditions are
//! factored once, and each `replan(t, state)` is a right-hand side and a refined solve.

use std::sync::Arc;

use numpy::{AllowTypeChange, PyArray1, PyArrayLike1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use sta_core::{bases, EndState, LinearDesign, Move, Plan, Replanner};

use crate::errors::design_err;
use crate::protocol::PyProtocol;

/// A linear design's re-planner: Replanner(protocol) factors the conditions of the protocol's
/// plant and ansatz once (a plain linear design: no robust, objective, limits or start and end
/// states); replan(t, state) plans from a measured state over the remaining time [t, tf] to the
/// target; with_target(d) is the same re-planner aimed at another cart position.
#[pyclass(frozen, module = "sta", name = "Replanner")]
pub(crate) struct PyReplanner {
    inner: Arc<Replanner>,
}

/// A plan of Replanner.replan: the ansatz's coefficients on [start_time, tf] scaled to
/// [0, 1], the planned acceleration(s) and state(s) at a time s (s).
#[pyclass(module = "sta", name = "Plan")]
pub(crate) struct PyPlan {
    replanner: Arc<Replanner>,
    plan: Plan,
}

fn core_err(e: sta_core::CoreError) -> PyErr {
    design_err(sta_design::DesignError::from(e))
}

#[pymethods]
impl PyReplanner {
    #[new]
    fn new(py: Python<'_>, protocol: &Bound<'_, PyProtocol>) -> PyResult<Self> {
        let spec = &protocol.get().spec;
        let c = &spec.choice;
        if c.robust
            || c.objective.is_some()
            || c.limits != sta_optim::Limits::none()
            || c.insensitive.is_some()
            || c.hoist.is_some()
            || spec.boundary.is_some()
        {
            return Err(PyValueError::new_err(
                "Replanner re-plans the plain linear design of an ansatz: design it without \
                 robust, objective, limits, insensitive, hoisting or start and end states",
            ));
        }
        let name = c
            .ansatz
            .clone()
            .unwrap_or_else(|| spec.plant.default_ansatz());
        let ansatz = bases::from_name(&name).map_err(|_| {
            PyValueError::new_err(format!(
                "Replanner re-plans a linear design in an ansatz (such as poly7), not '{name}'"
            ))
        })?;
        let plant = spec.plant.build().map_err(design_err)?;
        let mv = Move::new(spec.d, spec.tf).map_err(core_err)?;
        let design = LinearDesign::shared(plant, mv, Arc::from(ansatz));
        let inner = py
            .allow_threads(|| Replanner::new(&design))
            .map_err(core_err)?;
        Ok(Self {
            inner: Arc::new(inner),
        })
    }

    /// The same re-planner aimed at the cart position `d` (m) at rest.
    fn with_target(&self, d: f64) -> PyResult<Self> {
        let inner = (*self.inner).clone().with_target(d).map_err(core_err)?;
        Ok(Self {
            inner: Arc::new(inner),
        })
    }

    /// The target cart position, m.
    #[getter]
    fn target(&self) -> f64 {
        self.inner.target()
    }

    /// The end of the move, s.
    #[getter]
    fn tf(&self) -> f64 {
        self.inner.tf()
    }

    /// The condition number of the factored conditions.
    #[getter]
    fn condition_number(&self) -> f64 {
        self.inner.condition_number()
    }

    /// Plans from `state` at time `t` (s): `state` is (x, v, a, theta_1 … theta_n,
    /// omega_1 … omega_n) — the cart's position (m), velocity (m/s) and acceleration (m/s²),
    /// each link's angle (rad) and rate (rad/s), cart outward. Returns a Plan. ValueError for
    /// a state of the wrong length, a non-finite value or a t too close to tf.
    fn replan(&self, t: f64, state: PyArrayLike1<'_, f64, AllowTypeChange>) -> PyResult<PyPlan> {
        let s: Vec<f64> = state.as_array().iter().copied().collect();
        let links = self.inner.plant().coordinates();
        if s.len() != 3 + 2 * links {
            return Err(PyValueError::new_err(format!(
                "state has {} values: give x, v, a, then {links} angle(s) and {links} rate(s) \
                 ({} values)",
                s.len(),
                3 + 2 * links
            )));
        }
        let end = EndState {
            x: s[0],
            v: s[1],
            a: s[2],
            theta: s[3..3 + links].to_vec(),
            omega: s[3 + links..].to_vec(),
        };
        let mut plan = self.inner.plan();
        self.inner.replan(t, &end, &mut plan).map_err(core_err)?;
        Ok(PyPlan {
            replanner: self.inner.clone(),
            plan,
        })
    }

    fn __repr__(&self) -> String {
        format!(
            "Replanner(target={}, tf={}, links={})",
            self.inner.target(),
            self.inner.tf(),
            self.inner.plant().coordinates()
        )
    }
}

#[pymethods]
impl PyPlan {
    /// The coefficients in the ansatz on [start_time, tf] scaled to [0, 1].
    #[getter]
    fn coefficients<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.plan.coefficients())
    }
    /// The plan's start, s.
    #[getter]
    fn start_time(&self) -> f64 {
        self.plan.start_time()
    }
    /// The time it plans over, tf − start_time, s.
    #[getter]
    fn remaining(&self) -> f64 {
        self.plan.remaining()
    }
    /// The planned cart acceleration at time `s` (s, clamped to the plan), m/s².
    fn acceleration(&mut self, s: f64) -> f64 {
        self.plan.acceleration(&self.replanner, s)
    }
    /// The planned state at time `s` (s, clamped to the plan): (x0, x0', q_1 … q_n,
    /// q_1' … q_n') in SI units, as a numpy array.
    fn state<'py>(&mut self, py: Python<'py>, s: f64) -> Bound<'py, PyArray1<f64>> {
        let n = 2 + 2 * self.replanner.plant().coordinates();
        let mut x = vec![0.0; n];
        self.plan.state(&self.replanner, s, &mut x);
        PyArray1::from_vec(py, x)
    }
}
