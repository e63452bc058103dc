//! # sta-sweep: sweeps over tf, the optimal tf, and maps over (d, l)
//!
//! The questions of `docs/theory.md` §3: how does the final excitation Θ (T3.2) depend on the
//! duration ([`sweep_tf`], the paper's Fig. 4), which duration is best ([`optimal_tf`]: scan,
//! then Brent refinement of every local minimum), and how good is the best over an operating
//! range ([`map()`], the paper's Fig. 5). Any design method plugs in through [`Design`]; every
//! run is validated by the exact simulator of `sta-sim`, keeping only final figures.
//!
//! ```
//! use sta_sim::{SimSettings, Simulator};
//! use sta_sweep::{optimal_tf, Case, Designer, PlantSpec, TfSearch};
//! let p = PlantSpec::pendulum(10.0);
//! let sim = Simulator::new(SimSettings::default())?;
//! let best = optimal_tf(&Designer::paper(), &Case::new(p, 2.0)?,
//!                       &TfSearch::new(2.0, 12.0, 41, 1e-6)?, &sim)?;
//! assert!(best.theta.unwrap() < 0.4); // better than the paper's tf = 6 s example
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![warn(missing_docs)]

pub mod basis_ladder;
pub mod design;
pub mod error;
pub mod grid;
pub mod map;
pub mod min_time;
pub mod optimal;
pub mod report;
pub mod search;
pub mod sweep;

pub use basis_ladder::{converge_over_basis, BasisStep, Ladder, DEFAULT_BASIS_RTOL};
pub use design::{named, Design, Named};
pub use error::SweepError;
pub use grid::Grid;
pub use map::{map, map_scaled, Map, MapCell, MapSettings, Observer, Silent};
pub use min_time::{
    kinematic_lower_bound, min_time, optimal_min_time, Attempt, MinTime, MinTimeError,
    MinTimeSearch, Verdict, DEFAULT_MIN_TIME_XTOL, FREE_FINAL_TIME,
};
pub use optimal::{optimal_tf, LocalMinimum, OptimalTf, TfSearch, DEFAULT_XTOL};
pub use search::{scan_minimize, Minima, Minimum};
pub use sta_design::{Designer, PlantSpec};
pub use sweep::{evaluate, sweep_tf, Case, Status, SweepPoint};
