//! `sta simulate --input force`: the designed move's force on the cart (inverse dynamics on the
//! design's exact model, `docs/theory.md` (T10.20)) applied to the true plant with its cart free
//! (the coupled cart-and-chain model, (T10.22)), as the open-loop check of the whole chain of
//! models: the cart must reach `d` at rest with the plant balanced.

use serde::Serialize;
use sta_core::{CartMotion, Plant};
use sta_sim::{ForceDrivenOutcome, Simulator};

use crate::error::CliError;
use crate::output::{num, print_json, print_table};

/// What the cart is driven by in `sta simulate`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Input {
    /// The designed cart acceleration is imposed (the cart follows the motion).
    #[default]
    Acceleration,
    /// The force that realises the design on its exact model drives a free cart (needs
    /// --cart-mass).
    Force,
}

/// The report of a force-driven run.
#[derive(Debug, Clone, Serialize)]
struct ForceDrivenReport<'a> {
    /// Always `"force"`.
    input: &'static str,
    /// The move's distance, m.
    d: f64,
    /// Its duration, s.
    tf: f64,
    /// `x0(tf) − d`, m.
    cart_position_error_m: f64,
    /// Θ after the move in degrees, when defined.
    fictitious_angle_deg: Option<f64>,
    /// The run's figures.
    #[serde(flatten)]
    outcome: &'a ForceDrivenOutcome,
}

/// Drives `truth` on its free cart by the force that realises `motion` on the exact model of
/// `model`, and prints the result; a fall is exit 3.
pub fn run(
    sim: &Simulator,
    motion: &dyn CartMotion,
    model: &(dyn Plant + 'static),
    truth: &(dyn Plant + 'static),
    d: f64,
    json: bool,
) -> Result<(), CliError> {
    let force = sim.designed_force(motion, model)?;
    let tf = motion.duration();
    let out = sim.simulate_force_driven(truth, &force, tf)?;
    let report = ForceDrivenReport {
        input: "force",
        d,
        tf,
        cart_position_error_m: out.cart_position_final_m - d,
        fictitious_angle_deg: out.fictitious_angle_deg(),
        outcome: &out,
    };
    if json {
        print_json(&crate::output::to_json(&report)?)?;
    } else {
        let theta = match (out.fell_at, out.fictitious_angle_deg()) {
            (Some(t), _) => format!("undefined (fell at t = {} s)", num(t)),
            (None, Some(deg)) => num(deg),
            (None, None) => "not defined".into(),
        };
        let rows = vec![
            (
                "cart position at tf".to_string(),
                num(out.cart_position_final_m),
                "m",
            ),
            (
                "cart position - d".to_string(),
                num(report.cart_position_error_m),
                "m",
            ),
            (
                "cart velocity at tf".to_string(),
                num(out.cart_velocity_final_m_s),
                "m/s",
            ),
            ("Θ after the move".to_string(), theta, "deg"),
            (
                "max |theta| of any link".to_string(),
                num(out.max_abs_theta.to_degrees()),
                "deg",
            ),
        ];
        print_table("driven by the designed force (cart free)", &rows)?;
    }
    match out.fell_at {
        Some(t) => Err(CliError::Fell(t)),
        None => Ok(()),
    }
}
