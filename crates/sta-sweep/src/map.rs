//! The least Θ over tf on a grid of (d, l): the paper's Fig. 5 (`docs/theory.md` §3, "The
//! paper's figures"; Θ from (T3.2)), for any design; for a chain ([`map_scaled`]) the grid is
//! over d and a common length scale of all links. Cells run in parallel (rayon); an
//! [`Observer`] hears of each finished cell, so a caller can show progress without tying the
//! library to a terminal.
//!
//! Per cell the duration is searched over ω tf ∈ [u_min, u_max] (tf = u/ω, ω = √(g/l) for a
//! pendulum, the slowest mode's for a chain) by
//! [`optimal_tf`](crate::optimal_tf)'s scan-and-refine. What is shared across cells: the
//! design (its ansatz), the simulator and the scan grid in ω tf.

use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;
use serde::Serialize;
use sta_core::{Orientation, STANDARD_GRAVITY};
use sta_design::PlantSpec;
use sta_sim::Simulator;

use crate::design::Design;
use crate::error::SweepError;
use crate::grid::Grid;
use crate::optimal::{optimal_tf_with, TfSearch, DEFAULT_SCAN_PER_OMEGA_TF, DEFAULT_XTOL};
use crate::sweep::{Case, Status};

/// Hears of the progress of a long computation. Called from worker threads.
pub trait Observer: Sync {
    /// `done` of `total` cells are finished.
    fn on_cell_done(&self, done: usize, total: usize);
}

/// An observer that ignores everything.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Observer for Silent {
    fn on_cell_done(&self, _done: usize, _total: usize) {}
}

impl<F: Fn(usize, usize) + Sync> Observer for F {
    fn on_cell_done(&self, done: usize, total: usize) {
        self(done, total)
    }
}

/// Settings of a map.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MapSettings {
    /// Lower end of the search in ω tf.
    pub omega_tf_min: f64,
    /// Upper end of the search in ω tf.
    pub omega_tf_max: f64,
    /// Scan points over `[omega_tf_min, omega_tf_max]`.
    pub scan_points: usize,
    /// Tolerance of each refinement in tf, s.
    pub xtol: f64,
    /// Gravity, m/s² (of the plant, as run).
    pub g: f64,
    /// Orientation of the plant (as run).
    pub orientation: Orientation,
}

impl Default for MapSettings {
    /// ω tf ∈ [1, 25] scanned with 4 points per unit, refined to 1e-6 s; g = 9.81; inverted.
    fn default() -> Self {
        Self {
            omega_tf_min: 1.0,
            omega_tf_max: 25.0,
            scan_points: (24.0 * DEFAULT_SCAN_PER_OMEGA_TF) as usize + 1,
            xtol: DEFAULT_XTOL,
            g: STANDARD_GRAVITY,
            orientation: Orientation::Inverted,
        }
    }
}

/// One cell of a map.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MapCell {
    /// Displacement, m.
    pub d: f64,
    /// Rod length, m (for a chain: the common length scale of [`map_scaled`]).
    pub l: f64,
    /// Optimal duration, s; `None` when no duration of the range gives a defined Θ.
    pub tf_opt: Option<f64>,
    /// Least Θ, degrees.
    pub theta: Option<f64>,
    /// Number of local minima of Θ(tf) found.
    pub local_minima: usize,
    /// Why there is no valid tf, when there is none.
    pub note: Option<String>,
}

/// A map over d × l; `cells` run over l fastest: `cells[i_d * l.len() + i_l]`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Map {
    /// Displacements, m.
    pub d: Vec<f64>,
    /// Rod lengths, m (for a chain: the length scales).
    pub l: Vec<f64>,
    /// The cells.
    pub cells: Vec<MapCell>,
    /// Settings used.
    pub settings: MapSettings,
    /// Simulations spent over the whole map.
    pub evaluations: usize,
}

impl Map {
    /// The cell at `(i_d, i_l)`.
    pub fn cell(&self, i_d: usize, i_l: usize) -> &MapCell {
        &self.cells[i_d * self.l.len() + i_l]
    }
}

/// The least Θ over tf and the tf that reaches it, for every `(d, l)` of the grids: a single
/// pendulum of length `l` under `settings.g`, `settings.orientation`.
///
/// ```
/// use sta_sim::{SimSettings, Simulator};
/// use sta_sweep::{map, Designer, Grid, MapSettings, Silent};
/// let sim = Simulator::new(SimSettings::default())?;
/// let m = map(&Designer::paper(), &Grid::parse("d", "2:4:2")?, &Grid::parse("l", "10")?,
///             &MapSettings::default(), &sim, &Silent)?;
/// assert_eq!(m.cells.len(), 2);
/// assert!(m.cell(0, 0).theta.unwrap() < m.cell(1, 0).theta.unwrap()); // larger d, larger Θ
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn map(
    design: &dyn Design,
    d: &Grid,
    l: &Grid,
    settings: &MapSettings,
    sim: &Simulator,
    observer: &dyn Observer,
) -> Result<Map, SweepError> {
    let base = PlantSpec::pendulum(1.0)
        .with_gravity(settings.g)
        .with_system(settings.orientation);
    map_scaled(design, &base, d, l, settings, sim, observer)
}

/// The least Θ over tf and the tf that reaches it for every `(d, k)` of the grids, the plant
/// being `base` with every length multiplied by `k` ([`PlantSpec::scaled`]); gravity and
/// orientation are the base plant's (and are reported in the map's settings).
///
/// ```
/// use sta_sim::{SimSettings, Simulator};
/// use sta_sweep::{map_scaled, Designer, Grid, MapSettings, PlantSpec, Silent};
/// let sim = Simulator::new(SimSettings::default())?;
/// let crane = PlantSpec::chain(vec![1.0, 1.0], vec![]).hanging();
/// let m = map_scaled(&Designer::default_design(), &crane, &Grid::parse("d", "2")?,
///                    &Grid::parse("l-scale", "1:2:2")?, &MapSettings::default(), &sim, &Silent)?;
/// assert_eq!(m.cells.len(), 2);
/// assert!(m.cells.iter().all(|c| c.theta.is_some()));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn map_scaled(
    design: &dyn Design,
    base: &PlantSpec,
    d: &Grid,
    scale: &Grid,
    settings: &MapSettings,
    sim: &Simulator,
    observer: &dyn Observer,
) -> Result<Map, SweepError> {
    let l = scale;
    // validate everything shared before any work
    let u = Grid::new(
        "omega_tf",
        settings.omega_tf_min,
        settings.omega_tf_max,
        settings.scan_points,
    )?;
    if settings.omega_tf_min <= 0.0 {
        return Err(SweepError::InvalidInput {
            name: "omega_tf_min",
            value: settings.omega_tf_min,
            reason: "must be positive",
        });
    }
    if settings.scan_points < 2 {
        return Err(SweepError::InvalidInput {
            name: "scan_points",
            value: settings.scan_points as f64,
            reason: "the scan needs at least 2 points",
        });
    }
    let (ds, ls) = (d.values(), l.values());
    let plants = ls
        .iter()
        .map(|&k| {
            let spec = base
                .scaled(k)
                .map_err(|e| SweepError::Plant(e.to_string()))?;
            let omega = spec
                .build()
                .map_err(|e| SweepError::Plant(e.to_string()))?
                .flat()
                .modes
                .first()
                .map(|m| m.omega())
                .ok_or_else(|| SweepError::Plant("the plant has no mode".into()))?;
            Ok((spec, omega))
        })
        .collect::<Result<Vec<_>, SweepError>>()?;
    let settings = MapSettings {
        g: base.g,
        orientation: base.system,
        ..*settings
    };
    let total = ds.len() * ls.len();
    let done = AtomicUsize::new(0);
    let evaluations = AtomicUsize::new(0);
    let skipped = AtomicUsize::new(0);
    let cells: Vec<MapCell> = (0..total)
        .into_par_iter()
        .map(|k| {
            let (i_d, i_l) = (k / ls.len(), k % ls.len());
            let (p, omega) = &plants[i_l];
            let omega = *omega;
            let cell = match (
                Case::new(p.clone(), ds[i_d]),
                TfSearch::new(
                    u.start() / omega,
                    u.end() / omega,
                    u.points(),
                    settings.xtol,
                ),
            ) {
                (Ok(case), Ok(search)) => {
                    let r = optimal_tf_with(design, &case, &search, sim, false);
                    evaluations.fetch_add(r.evaluations, Ordering::Relaxed);
                    skipped.fetch_add(r.skipped, Ordering::Relaxed);
                    let note = r.tf_opt.is_none().then(|| match r.best.as_ref() {
                        Some(b) if b.status == Status::OutOfRange => {
                            "excitation beyond the range of the fictitious angle".to_string()
                        }
                        _ => "the pendulum falls (or the run fails) at every duration".to_string(),
                    });
                    MapCell {
                        d: ds[i_d],
                        l: ls[i_l],
                        tf_opt: r.tf_opt,
                        theta: r.theta,
                        local_minima: r.local_minima.len(),
                        note,
                    }
                }
                (Err(e), _) | (_, Err(e)) => MapCell {
                    d: ds[i_d],
                    l: ls[i_l],
                    tf_opt: None,
                    theta: None,
                    local_minima: 0,
                    note: Some(e.to_string()),
                },
            };
            let n = done.fetch_add(1, Ordering::Relaxed) + 1;
            observer.on_cell_done(n, total);
            cell
        })
        .collect();
    let (evaluations, skipped) = (evaluations.into_inner(), skipped.into_inner());
    if skipped > 0 {
        return Err(SweepError::TimeBudget {
            seconds: design.deadline().seconds().unwrap_or(0.0),
            done: evaluations - skipped,
            total: evaluations,
        });
    }
    Ok(Map {
        d: ds,
        l: ls,
        cells,
        settings,
        evaluations,
    })
}
