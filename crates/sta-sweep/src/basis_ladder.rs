//! The shortest move as a property of the limits, not of a basis guess (`docs/theory.md`
//! §4.12, §4.11 for the nesting of the Bernstein bases).
//!
//! `bernstein:N` contains `bernstein:M` for every M ≤ N (degree elevation), so the least
//! feasible tf can only fall as the degree grows. [`converge_over_basis`] runs a least-time
//! search on the starting basis and then on Bernstein bases of growing degree (×1.5 a step, up
//! to [`MAX_LADDER_DEGREE`]), each searched only below the best duration so far (where the
//! larger basis is feasible too), until the least tf changes by less than a relative
//! tolerance. Every step is kept, so a report can show the sequence.

use serde::Serialize;

/// The largest Bernstein size the ladder climbs to: beyond it the rows of the optimiser lose
/// accuracy (an end condition missed by 1e-9 at 81 coefficients on a crane) and each search
/// takes tens of seconds.
pub const MAX_LADDER_DEGREE: usize = 60;

/// The default relative tolerance on the change of the least tf between two steps.
pub const DEFAULT_BASIS_RTOL: f64 = 2e-3;

/// One basis of the ladder and its least tf.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BasisStep {
    /// The basis name (`poly7`, `bernstein:24`, …).
    pub ansatz: String,
    /// Its least feasible tf, s; `None` (left out of JSON) when its search found none below
    /// the best so far.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tf_s: Option<f64>,
    /// Why not, when `tf_s` is `None`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
}

/// The ladder's result: every step, the best one, and whether the sequence settled.
#[derive(Debug, Clone)]
pub struct Ladder<T> {
    /// Every basis tried, in order.
    pub steps: Vec<BasisStep>,
    /// The step with the least tf and what its search returned; `None` when no basis found a
    /// feasible duration.
    pub best: Option<(usize, T)>,
    /// Whether the last two feasible steps differ by at most the tolerance.
    pub converged: bool,
}

/// The Bernstein sizes after a starting size `n` (or from 16 after another basis), ×1.5 a
/// step, up to [`MAX_LADDER_DEGREE`].
///
/// ```
/// use sta_sweep::basis_ladder::ladder_sizes;
/// assert_eq!(ladder_sizes(Some(24)), vec![36, 54]);
/// assert_eq!(ladder_sizes(Some(16)), vec![24, 36, 54]);
/// assert_eq!(ladder_sizes(Some(8)), vec![12, 18, 27, 41]);
/// assert_eq!(ladder_sizes(Some(25)), vec![38, 57]);
/// assert_eq!(ladder_sizes(None), vec![16, 24, 36, 54]);
/// assert!(ladder_sizes(Some(41)).is_empty());
/// ```
pub fn ladder_sizes(start: Option<usize>) -> Vec<usize> {
    let mut out = Vec::new();
    let mut n = match start {
        Some(n) => (n * 3).div_ceil(2),
        None => 16,
    };
    while n <= MAX_LADDER_DEGREE {
        out.push(n);
        n = (n * 3).div_ceil(2);
    }
    out
}

/// Runs `search(ansatz, ceiling)` on `start` (ceiling `tf_max`) and then on the Bernstein
/// ladder after it, each below the least tf found so far (see the module documentation).
/// `search` returns the least tf and its result, a note when it found no duration up to the
/// ceiling, or an error, which ends the ladder. Stops once two successive feasible steps
/// differ by at most `rtol` times the least tf (or `xtol`, whichever is larger).
pub fn converge_over_basis<T, E>(
    start: &str,
    tf_max: f64,
    rtol: f64,
    xtol: f64,
    mut search: impl FnMut(&str, f64) -> Result<Result<(f64, T), String>, E>,
) -> Result<Ladder<T>, E> {
    let start_size = start
        .strip_prefix("bernstein:")
        .and_then(|n| n.parse::<usize>().ok());
    let names = std::iter::once(start.to_string()).chain(
        ladder_sizes(start_size)
            .into_iter()
            .map(|n| format!("bernstein:{n}")),
    );
    let mut steps = Vec::new();
    let mut best: Option<(usize, f64, T)> = None;
    let mut last: Option<f64> = None;
    let mut converged = false;
    for name in names {
        // the larger basis is feasible wherever a smaller one was: search below the best
        let ceiling = best.as_ref().map_or(tf_max, |b| b.1);
        match search(&name, ceiling)? {
            Ok((tf, t)) => {
                steps.push(BasisStep {
                    ansatz: name,
                    tf_s: Some(tf),
                    note: None,
                });
                let settled = last.is_some_and(|l| (l - tf).abs() <= (rtol * tf).max(xtol));
                last = Some(tf);
                if best.as_ref().is_none_or(|b| tf < b.1) {
                    best = Some((steps.len() - 1, tf, t));
                }
                if settled {
                    converged = true;
                    break;
                }
            }
            Err(note) => steps.push(BasisStep {
                ansatz: name,
                tf_s: None,
                note: Some(note),
            }),
        }
    }
    Ok(Ladder {
        steps,
        best: best.map(|(i, _, t)| (i, t)),
        converged,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A model of nested bases: the least tf of `bernstein:n` is `t∞ + c/n²`, of another
    /// basis `other`.
    fn model(other: f64) -> impl FnMut(&str, f64) -> Result<Result<(f64, String), String>, ()> {
        move |name, ceiling| {
            let tf = match name.strip_prefix("bernstein:") {
                Some(n) => 17.0 + 300.0 / n.parse::<f64>().unwrap().powi(2),
                None => other,
            };
            Ok(if tf <= ceiling {
                Ok((tf, name.to_string()))
            } else {
                Err(format!("none below {ceiling}"))
            })
        }
    }

    #[test]
    fn the_ladder_climbs_from_any_basis_to_the_same_answer() {
        for start in ["poly:11", "bernstein:16", "bernstein:24"] {
            let r = converge_over_basis(start, 1000.0, 2e-2, 1e-4, model(37.6)).unwrap();
            let (i, name) = r.best.unwrap();
            let tf = r.steps[i].tf_s.unwrap();
            assert_eq!(r.steps[i].ansatz, name);
            // converged: within the tolerance of the limit 17 + 300/60²
            assert!(r.converged, "{start}: {:?}", r.steps);
            assert!((tf - 17.0) / 17.0 < 0.03, "{start}: {tf}");
            assert_eq!(r.steps[0].ansatz, start);
        }
    }

    #[test]
    fn a_start_without_answer_leaves_the_ladder_to_decide() {
        let r = converge_over_basis("poly7", 30.0, 1e-3, 1e-4, model(50.0)).unwrap();
        assert_eq!(r.steps[0].tf_s, None);
        assert!(r.steps[0].note.is_some());
        assert!(r.best.is_some());
        let none = converge_over_basis("poly7", 1.0, 1e-3, 1e-4, model(50.0)).unwrap();
        assert!(none.best.is_none() && !none.converged);
        assert_eq!(none.steps.len(), 1 + ladder_sizes(None).len());
    }
}
