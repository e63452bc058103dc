//! The start and end states of a move on the command line (`--start-x`, `--start-v`,
//! `--start-a`, `--start-theta-deg`, `--start-omega-deg-s`, `--end-v`; `docs/theory.md` §12.1):
//! a load that already swings, a cart already moving, an arrival at cruising speed. Without
//! any of them a move is the paper's, rest at 0 to rest at d, and every figure is today's.

use clap::Args;
use sta_core::{Boundary, EndState};

use crate::args::{parse_list, FloatList};
use crate::error::CliError;

/// Where the move starts and how it arrives.
#[derive(Debug, Clone, Default, PartialEq, Args)]
pub struct BoundaryArgs {
    /// The cart's position at t = 0, m (default 0; the move ends at --d).
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub start_x: Option<f64>,
    /// The cart's velocity at t = 0, m/s (default 0).
    #[arg(long, value_name = "M/S", allow_negative_numbers = true)]
    pub start_v: Option<f64>,
    /// The cart's acceleration at t = 0, m/s² (default 0).
    #[arg(long, value_name = "M/S2", allow_negative_numbers = true)]
    pub start_a: Option<f64>,
    /// Each link's angle from the vertical at t = 0, degrees, cart outward (one per link:
    /// `5` for one link, `5,-2` for two; default 0).
    #[arg(long, value_name = "D1,D2", value_parser = parse_list, allow_hyphen_values = true)]
    pub start_theta_deg: Option<FloatList>,
    /// Each link's angular rate at t = 0, degrees/s, cart outward (default 0).
    #[arg(long, value_name = "W1,W2", value_parser = parse_list, allow_hyphen_values = true)]
    pub start_omega_deg_s: Option<FloatList>,
    /// Arrive at --d cruising at this velocity, m/s, with no swing (default 0: at rest).
    #[arg(long, value_name = "M/S", allow_negative_numbers = true)]
    pub end_v: Option<f64>,
    /// A loaded design file's boundary, used as saved (its radians, not a round trip through
    /// degrees).
    #[arg(skip)]
    pub saved: Option<Boundary>,
}

impl BoundaryArgs {
    /// The start and end states asked for (the end's `x` is the move's d, set per move), or
    /// `None` when none was given: the rest-to-rest move. Non-finite values are refused (exit 2).
    pub fn ends(&self) -> Result<Option<(EndState, EndState)>, CliError> {
        if let Some(b) = &self.saved {
            return Ok(Some((b.start.clone(), b.end.clone())));
        }
        if *self == Self::default() {
            return Ok(None);
        }
        let degrees = |name: &str, list: &Option<FloatList>| -> Result<Vec<f64>, CliError> {
            let values = list.as_ref().map(|l| l.0.clone()).unwrap_or_default();
            for &v in &values {
                finite(name, v)?;
            }
            Ok(values.into_iter().map(f64::to_radians).collect())
        };
        let value = |name: &str, v: Option<f64>| -> Result<f64, CliError> {
            let v = v.unwrap_or(0.0);
            finite(name, v)?;
            Ok(v)
        };
        let start = EndState {
            x: value("start-x", self.start_x)?,
            v: value("start-v", self.start_v)?,
            a: value("start-a", self.start_a)?,
            theta: degrees("start-theta-deg", &self.start_theta_deg)?,
            omega: degrees("start-omega-deg-s", &self.start_omega_deg_s)?,
        };
        let end = EndState {
            v: value("end-v", self.end_v)?,
            ..EndState::default()
        };
        Ok(Some((start, end)))
    }

    /// The boundary of a move by `d`, m, or `None` for rest to rest.
    pub fn boundary(&self, d: f64) -> Result<Option<Boundary>, CliError> {
        Ok(self.ends()?.map(|(start, end)| Boundary {
            start,
            end: EndState { x: d, ..end },
        }))
    }

    /// Refuses a list of angles or rates whose length is not the plant's number of links
    /// (exit 2).
    pub fn check_links(&self, links: usize) -> Result<(), CliError> {
        for (name, list) in [
            ("start-theta-deg", &self.start_theta_deg),
            ("start-omega-deg-s", &self.start_omega_deg_s),
        ] {
            if let Some(l) = list {
                if l.0.len() != links {
                    return Err(CliError::Usage(format!(
                        "invalid {name} = {}: the plant has {links} link{}, give one value per link",
                        l.0.iter()
                            .map(|v| v.to_string())
                            .collect::<Vec<_>>()
                            .join(","),
                        if links == 1 { "" } else { "s" }
                    )));
                }
            }
        }
        Ok(())
    }

    /// `sim` started at the start state of a move by `d` (m) and judged against its end
    /// state (`docs/theory.md` (T12.8)–(T12.9)); `sim` itself for rest to rest.
    pub fn simulator(
        &self,
        sim: sta_sim::Simulator,
        d: f64,
    ) -> Result<sta_sim::Simulator, CliError> {
        Ok(match self.boundary(d)? {
            Some(b) => sim.between(&b)?,
            None => sim,
        })
    }

    /// Whether the cart starts other than at rest at 0 or arrives moving: figures that assume
    /// a cart from rest to rest (min-time's bang-bang bound, (T4.12)) do not hold then.
    pub fn moves_cart(&self) -> bool {
        [self.start_x, self.start_v, self.start_a, self.end_v]
            .iter()
            .any(Option::is_some)
            || self.saved.as_ref().is_some_and(|b| {
                [b.start.x, b.start.v, b.start.a, b.end.v]
                    .iter()
                    .any(|&v| v != 0.0)
            })
    }

    /// A tracked run's initial angles from `--start-theta-deg` (`sta track` starts the plant
    /// at rest otherwise, or at `--theta0-deg`), which also size the observer's first
    /// uncertainty; [`track_trial`](Self::track_trial) checks the rest.
    pub fn track_start(
        &self,
        builder: sta_track::RunBuilder,
        theta0_given: bool,
    ) -> Result<sta_track::RunBuilder, CliError> {
        self.track_checks(theta0_given)?;
        Ok(match &self.start_theta_deg {
            None => builder,
            Some(t) => builder.theta0_deg(Some(t.0.clone())),
        })
    }

    /// `trial` started at the start state (`docs/theory.md` §12.1), where the reference
    /// designed from it starts: the cart's position and velocity, each link's angle and rate;
    /// the start acceleration is the reference's first command. `--end-v` is refused (exit 2):
    /// after tf the tracker holds the cart at d.
    pub fn track_trial(
        &self,
        trial: sta_track::Trial,
        theta0_given: bool,
    ) -> Result<sta_track::Trial, CliError> {
        self.track_checks(theta0_given)?;
        Ok(match self.ends()? {
            None => trial,
            Some((start, end)) => trial.starting_at(&Boundary { start, end })?,
        })
    }

    fn track_checks(&self, theta0_given: bool) -> Result<(), CliError> {
        if self.end_v.is_some() || self.saved.as_ref().is_some_and(|b| b.end.v != 0.0) {
            return Err(CliError::Usage(
                "a tracked run holds the cart at d after the move: it takes the start state, \
                 not --end-v"
                    .into(),
            ));
        }
        if theta0_given && self.start_theta_deg.is_some() {
            return Err(CliError::Usage(
                "give the initial angles once: --start-theta-deg or --theta0-deg".into(),
            ));
        }
        Ok(())
    }

    /// The options that give `boundary` (a loaded design file's), degrees as typed.
    pub fn from_boundary(boundary: Option<&Boundary>) -> Self {
        let Some(b) = boundary else {
            return Self::default();
        };
        let some = |v: f64| (v != 0.0).then_some(v);
        let list = |v: &[f64]| {
            (!v.is_empty()).then(|| FloatList(v.iter().map(|r| r.to_degrees()).collect()))
        };
        Self {
            start_x: some(b.start.x),
            start_v: some(b.start.v),
            start_a: some(b.start.a),
            start_theta_deg: list(&b.start.theta),
            start_omega_deg_s: list(&b.start.omega),
            end_v: some(b.end.v),
            saved: Some(b.clone()),
        }
    }
}

/// Table rows of a move between two states: the start and end states (degrees as typed) and
/// how far the exact and the linear model ended from the end state; none for rest to rest.
pub fn boundary_rows(
    boundary: Option<&Boundary>,
    exact: Option<&sta_sim::EndStateError>,
    linear: Option<&sta_sim::EndStateError>,
) -> Vec<(String, String, &'static str)> {
    use crate::output::num;
    let Some(b) = boundary else {
        return Vec::new();
    };
    let degrees = |v: &[f64]| {
        if v.is_empty() {
            "0".to_string()
        } else {
            v.iter()
                .map(|r| num(r.to_degrees()))
                .collect::<Vec<_>>()
                .join(", ")
        }
    };
    let mut rows = vec![
        (
            "start: x, v, a".into(),
            format!("{}, {}, {}", num(b.start.x), num(b.start.v), num(b.start.a)),
            "m, m/s, m/s^2",
        ),
        (
            "start: theta, theta'".into(),
            format!("{}; {}", degrees(&b.start.theta), degrees(&b.start.omega)),
            "deg; deg/s",
        ),
        (
            "end: x, v, a".into(),
            format!("{}, {}, {}", num(b.end.x), num(b.end.v), num(b.end.a)),
            "m, m/s, m/s^2",
        ),
    ];
    for (model, e) in [("", exact), ("linear ", linear)] {
        if let Some(e) = e {
            let list = |v: &[f64]| v.iter().map(|x| num(*x)).collect::<Vec<_>>().join(", ");
            rows.push((
                format!("{model}end-state error: |theta - theta_end|; |theta' - omega_end|"),
                format!("{}; {}", list(&e.theta_rad), list(&e.theta_dot_rad_s)),
                "rad; rad/s",
            ));
            rows.push((
                format!("{model}end-state error: cart x, v, a"),
                format!(
                    "{}, {}, {}",
                    num(e.cart_position_m),
                    num(e.cart_velocity_m_s),
                    num(e.cart_acceleration_m_s2)
                ),
                "m, m/s, m/s^2",
            ));
        }
    }
    rows
}

fn finite(name: &str, v: f64) -> Result<(), CliError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(CliError::Usage(format!(
            "invalid {name} = {v}: must be a finite number"
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_option_is_the_rest_to_rest_move_and_options_round_trip() {
        assert_eq!(BoundaryArgs::default().boundary(2.0).unwrap(), None);
        let args = BoundaryArgs {
            start_theta_deg: Some(FloatList(vec![5.0])),
            start_omega_deg_s: Some(FloatList(vec![-3.0])),
            end_v: Some(0.5),
            ..BoundaryArgs::default()
        };
        let b = args.boundary(10.0).unwrap().unwrap();
        assert_eq!(b.end.x, 10.0);
        assert_eq!(b.end.v, 0.5);
        assert!((b.start.theta[0] - 5f64.to_radians()).abs() < 1e-15);
        let back = BoundaryArgs::from_boundary(Some(&b));
        assert!((back.start_theta_deg.unwrap().0[0] - 5.0).abs() < 1e-12);
        assert!(args.check_links(1).is_ok());
        assert!(args.check_links(2).is_err());
        let nan = BoundaryArgs {
            start_v: Some(f64::NAN),
            ..BoundaryArgs::default()
        };
        assert!(nan.ends().is_err());
    }
}
