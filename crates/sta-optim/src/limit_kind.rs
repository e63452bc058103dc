//! The names of the limits (`docs/theory.md` (T4.6)): which bound a constraint row, a report
//! or an error is about. Kept apart from [`Limits`](crate::Limits) so that errors can name a
//! limit without depending on the limits' own validation.

use std::fmt;

use serde::{Deserialize, Serialize};

/// Which limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LimitKind {
    /// `|x0'| ≤ v_max`.
    VMax,
    /// `|x0''| ≤ a_max`.
    AMax,
    /// `|x0'''| ≤ j_max`.
    JMax,
    /// `x0 ≥ x_min`.
    XMin,
    /// `x0 ≤ x_max`.
    XMax,
    /// `|q_i| ≤ sin θ_max` for every coordinate (`|α| ≤ l sin θ_max` for the pendulum).
    ThetaMax,
    /// `|F| ≤ f_max` on the linear force model of a cart with a mass (T10.24).
    FMax,
}

impl LimitKind {
    /// Every kind, in a fixed order.
    pub const ALL: [LimitKind; 7] = [
        LimitKind::VMax,
        LimitKind::AMax,
        LimitKind::JMax,
        LimitKind::XMin,
        LimitKind::XMax,
        LimitKind::ThetaMax,
        LimitKind::FMax,
    ];

    /// The name the CLI and JSON use (`v_max`, …, `theta_max`, `f_max`).
    pub fn as_str(self) -> &'static str {
        match self {
            LimitKind::VMax => "v_max",
            LimitKind::AMax => "a_max",
            LimitKind::JMax => "j_max",
            LimitKind::XMin => "x_min",
            LimitKind::XMax => "x_max",
            LimitKind::ThetaMax => "theta_max",
            LimitKind::FMax => "f_max",
        }
    }
}

impl fmt::Display for LimitKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}
