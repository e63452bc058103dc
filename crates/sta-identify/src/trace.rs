//! A measured trace (`docs/theory.md` §14.1): CSV whose header names each column with its unit
//! — `t_s`, and the angle of a link (`theta_deg`/`theta_rad`, `theta1_…`, `theta2_…` for a
//! chain, from the vertical) or the load's horizontal position `x_load_m`, and optionally the
//! cart's measured position `x_m` (a forced swing) — read into SI.

use crate::IdentifyError;

/// What the trace measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Measured {
    /// The angle of the link (rad).
    Angle,
    /// The load's horizontal position relative to the pivot (m).
    LoadPosition,
}

/// A trace: instants (s, increasing) and one signal per measured column, SI.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    /// Instants, s.
    pub t: Vec<f64>,
    /// What the signal is.
    pub measured: Measured,
    /// The signal of each link or of the load: rad for an angle, m for a position.
    pub signals: Vec<Vec<f64>>,
    /// The cart's measured position at each instant, m (`x_m`), when it moved during the
    /// trace; `None`: a free swing from a cart at rest.
    pub cart_x: Option<Vec<f64>>,
}

/// The most rows a trace may have.
pub const MAX_ROWS: usize = 1_000_000;

fn unit_of(name: &str) -> Option<(usize, f64, Measured)> {
    let deg = std::f64::consts::PI / 180.0;
    let angle = |link: usize, unit: &str| match unit {
        "deg" => Some((link, deg, Measured::Angle)),
        "rad" => Some((link, 1.0, Measured::Angle)),
        _ => None,
    };
    if name == "x_load_m" {
        return Some((0, 1.0, Measured::LoadPosition));
    }
    let rest = name.strip_prefix("theta")?;
    let (link, unit) = rest.split_once('_')?;
    match link {
        "" | "1" => angle(0, unit),
        "2" => angle(1, unit),
        _ => None,
    }
}

impl Trace {
    /// Parses CSV `text` (lines starting with `#` are comments; other columns are ignored).
    ///
    /// # Errors
    /// [`IdentifyError::Trace`] naming the line or the column that is missing or wrong.
    pub fn parse(text: &str) -> Result<Self, IdentifyError> {
        let bad = |m: String| Err(IdentifyError::Trace(m));
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim_start().starts_with('#') && !l.trim().is_empty());
        let Some((_, header)) = lines.next() else {
            return bad("empty (a header line `t_s,theta_deg` and rows are needed)".into());
        };
        let names: Vec<&str> = header.split(',').map(str::trim).collect();
        let Some(ti) = names.iter().position(|n| *n == "t_s") else {
            return bad(format!(
                "no `t_s` column in the header {header:?} (time in seconds)"
            ));
        };
        let cart = names.iter().position(|n| *n == "x_m");
        let mut columns: Vec<(usize, usize, f64)> = Vec::new();
        let mut measured = None;
        for (i, n) in names.iter().enumerate() {
            if let Some((link, factor, m)) = unit_of(n) {
                if measured.is_some_and(|x| x != m) {
                    return bad("give angles or the load position, not both".into());
                }
                if columns.iter().any(|c| c.1 == link) {
                    return bad(format!("two columns for the same link ({n})"));
                }
                measured = Some(m);
                columns.push((i, link, factor));
            }
        }
        let Some(measured) = measured else {
            return bad(format!(
                "no measured column in {header:?}: theta_deg or theta_rad (theta1_, theta2_ for \
                 a chain), or x_load_m"
            ));
        };
        columns.sort_by_key(|c| c.1);
        if columns.iter().enumerate().any(|(k, c)| c.1 != k) {
            return bad("theta2 is given without theta1".into());
        }
        let mut t = Vec::new();
        let mut signals = vec![Vec::new(); columns.len()];
        let mut cart_x = Vec::new();
        for (no, line) in lines {
            if t.len() == MAX_ROWS {
                return bad(format!("more than {MAX_ROWS} rows"));
            }
            let cells: Vec<&str> = line.split(',').map(str::trim).collect();
            let cell = |i: usize| -> Result<f64, IdentifyError> {
                let v: f64 = cells
                    .get(i)
                    .and_then(|c| c.parse().ok())
                    .filter(|v: &f64| v.is_finite())
                    .ok_or_else(|| {
                        IdentifyError::Trace(format!(
                            "line {}: column {} is not a finite number",
                            no + 1,
                            names[i]
                        ))
                    })?;
                Ok(v)
            };
            let ti_v = cell(ti)?;
            if t.last().is_some_and(|&last| ti_v <= last) {
                return bad(format!("line {}: t_s does not increase", no + 1));
            }
            t.push(ti_v);
            for (k, &(i, _, factor)) in columns.iter().enumerate() {
                signals[k].push(cell(i)? * factor);
            }
            if let Some(i) = cart {
                cart_x.push(cell(i)?);
            }
        }
        if t.len() < 20 {
            return bad(format!("{} rows: at least 20 are needed", t.len()));
        }
        Ok(Self {
            t,
            measured,
            signals,
            cart_x: cart.map(|_| cart_x),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_units_and_refuses_what_is_missing() {
        let mut text = String::from("# a swing\nt_s,theta_deg,other\n");
        for i in 0..30 {
            text.push_str(&format!("{},{},7\n", i as f64 * 0.1, 90.0));
        }
        let tr = Trace::parse(&text).unwrap();
        assert_eq!(tr.measured, Measured::Angle);
        assert!((tr.signals[0][3] - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert!(Trace::parse("t_s,x\n0,1\n").is_err());
        assert!(Trace::parse("time,theta_deg\n0,1\n").is_err());
        assert!(Trace::parse(&text.replace("0.2,", "0.05,")).is_err());
        assert_eq!(tr.cart_x, None);
        let cart = Trace::parse(&text.replace("other", "x_m")).unwrap();
        assert_eq!(cart.cart_x.as_deref().map(|x| x[4]), Some(7.0));
    }
}
