//! What a fall means for the run that fell: a crane's load run with the default
//! `--system inverted` falls, and the one stderr line should say what was likely meant. The
//! decision is the run's own, not a guess from the plant's kind: a plant with an unstable mode
//! (inverted, `docs/theory.md` (T7.7)) that falls within the first half of the move
//! ([`EARLY_FALL`]) and whose same move — designed the same way and simulated the same way,
//! every link hanging instead — ends without falling gets "did you mean --system hanging?".
//! A late fall is the inverted design's own limit (a move too fast for the exact model), and
//! gets no hint.

use sta_core::{Mode, Orientation, Plant};
use sta_design::PlantSpec;

use crate::args::SimArgs;
use crate::error::CliError;
use crate::source::Resolved;

/// The note a fall gets when the plant was most likely meant to hang.
pub const HANGING_HINT: &str = "did you mean --system hanging?";

/// The share of the move before which a fall counts as early: a crane's slow move run inverted
/// falls once the unstable mode's growth e^{ωt} has amplified the integration's rounding, long
/// before its end (l = 8 m, 20 m in 60 s: at 26 s), while an inverted design that asks too much
/// of the exact model falls near its end, where its angles peak (l = 1 m, 2 m in 3 s: at 2.7 s).
pub const EARLY_FALL: f64 = 0.5;

/// The error of a fall at `at` (s) of the design `src` run on `plant` (built from
/// `plant_spec`) by `sim`: [`CliError::Fell`], or with [`HANGING_HINT`] when the plant is
/// inverted, fell early, and the same run hanging does not fall.
pub fn fell(
    src: &Resolved,
    sim: &SimArgs,
    plant: &dyn Plant,
    plant_spec: &PlantSpec,
    at: f64,
) -> CliError {
    let unstable = plant.flat().modes.iter().any(Mode::is_unstable);
    if unstable && at < EARLY_FALL * src.mv.tf && hanging_holds(src, sim, plant_spec) {
        CliError::Fell(at).with_fall_note(HANGING_HINT)
    } else {
        CliError::Fell(at)
    }
}

/// Whether the move of `src`, designed and simulated with every link hanging, ends standing
/// (any failure on the way answers no: the hint is only given when it is known to help).
fn hanging_holds(src: &Resolved, sim: &SimArgs, plant_spec: &PlantSpec) -> bool {
    hanging_run(src, sim, plant_spec).unwrap_or(false)
}

/// The hanging run of [`hanging_holds`]: `Some(true)` when it ends standing, `None` when it
/// could not be designed or simulated.
fn hanging_run(src: &Resolved, sim: &SimArgs, plant_spec: &PlantSpec) -> Option<bool> {
    let hanging = Resolved {
        plant: src.plant.clone().with_system(Orientation::Hanging),
        mv: src.mv.clone(),
        choice: src.choice.clone(),
    };
    let designed = hanging.design().ok()?;
    let plant = plant_spec
        .clone()
        .with_system(Orientation::Hanging)
        .build()
        .ok()?;
    let outcome = sim
        .simulator()
        .ok()?
        .simulate(designed.motion(), &*plant)
        .ok()?;
    Some(outcome.fell_at.is_none())
}
