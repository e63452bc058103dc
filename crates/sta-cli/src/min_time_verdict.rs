//! The verdicts of `sta min-time` on one duration (`docs/theory.md` §4.6): whether a design
//! breaks a limit, measured independently of the optimiser's own grid; which failures of a
//! design say "infeasible at this tf" (and so let the search go on) rather than stop it; and
//! the limits that no duration can meet (`docs/theory.md` §4.7), refused before any search; and
//! what to say when no duration is feasible.

use sta_core::{CartFigures, Orientation, Verdict};
use sta_design::PlantSpec;

use crate::design::{DesignChoice, Designed};
use crate::error::CliError;
use crate::output::num;

/// Relative slack of the independent limit check (the optimiser works to a check grid; the
/// figures here are measured on another grid).
pub(crate) const CHECK_RTOL: f64 = 1e-6;

/// Why a design breaks a limit, or `None` when it meets every limit.
pub(crate) fn broken_limit(choice: &DesignChoice, designed: &Designed) -> Option<String> {
    let f = CartFigures::measure(designed.motion(), CartFigures::DEFAULT_POINTS);
    let over = |v: f64, bound: f64| v > bound * (1.0 + CHECK_RTOL);
    let l = choice.limits();
    let checks = [
        ("peak |v|", f.peak_velocity, l.v_max, "m/s"),
        ("peak |a|", f.peak_acceleration, l.a_max, "m/s^2"),
        ("peak |jerk|", f.peak_jerk, l.j_max, "m/s^3"),
    ];
    for (name, v, bound, unit) in checks {
        if let Some(b) = bound.filter(|&b| over(v, b)) {
            return Some(format!("{name} = {} {unit} > {} {unit}", num(v), num(b)));
        }
    }
    let scale = f.max_position - f.min_position;
    if let Some(x) = l.x_min.filter(|&x| f.min_position < x - CHECK_RTOL * scale) {
        return Some(format!(
            "cart min {} m < x-min {} m",
            num(f.min_position),
            num(x)
        ));
    }
    if let Some(x) = l.x_max.filter(|&x| f.max_position > x + CHECK_RTOL * scale) {
        return Some(format!(
            "cart max {} m > x-max {} m",
            num(f.max_position),
            num(x)
        ));
    }
    if let Some(deg) = l.theta_max_deg {
        // the designed angle of every link: the linear model's coordinate (α/l for one link,
        // limited as |q_i| ≤ sin θ_max), θ_i itself for an exact design
        let bound = designed.angle_bound(deg);
        let motion = designed.motion();
        let tf = motion.duration();
        let n = CartFigures::DEFAULT_POINTS;
        let mut r = vec![[0.0; 3]; motion.plant().coordinates()];
        let mut peak = vec![0.0f64; r.len()];
        for i in 0..n {
            motion.reference(tf * i as f64 / (n - 1) as f64, &mut r);
            for (p, q) in peak.iter_mut().zip(&r) {
                *p = p.max(q[0].abs());
            }
        }
        if let Some(k) = peak.iter().position(|&p| over(p, bound)) {
            let link = if peak.len() > 1 {
                format!(" of link {}", k + 1)
            } else {
                String::new()
            };
            return Some(format!("designed angle{link} exceeds theta-max {deg} deg"));
        }
    }
    None
}

/// Why a duration's final excitation breaks `--theta-final-max` (`theta`: Θ at tf, deg, `None`
/// when out of range; `max`, deg), or `None` when it holds.
pub(crate) fn excitation_broken(theta: Option<f64>, max: f64) -> Option<String> {
    match theta {
        Some(theta) if theta <= max => None,
        Some(theta) => Some(format!(
            "final excitation {} deg > {} deg",
            num(theta),
            num(max)
        )),
        None => Some("final excitation out of range".into()),
    }
}

/// Whether a failed design at one tf means "infeasible there" (and not bad input): limits the
/// optimiser cannot meet, or a design (the optimiser, Newton for one link, shooting for a
/// chain) that finds no solution at that duration. The budget running out says nothing of the
/// duration, and stops the search.
pub(crate) fn infeasible_here(e: &CliError) -> bool {
    match e {
        CliError::Optim(_) | CliError::Exact(_) | CliError::Design(_) => matches!(
            e.verdict(),
            Some(Verdict::Infeasible | Verdict::NoSolution | Verdict::Numerical)
        ),
        _ => false,
    }
}

/// Track limits that no duration can meet: the cart starts at 0 and ends at d, and an
/// inverted pendulum's cart must back up and overshoot (`docs/theory.md` §4.7; for a chain the
/// same argument holds at each mode ω_k, whose final state is the transform of x0'' at ±ω_k,
/// §7.5).
pub(crate) fn provably_infeasible(choice: &DesignChoice, p: &PlantSpec, d: f64) -> Option<String> {
    let (lo, hi) = (d.min(0.0), d.max(0.0));
    let inverted = p.system == Orientation::Inverted;
    if let Some(x) = choice.x_min {
        if x > lo || (inverted && x >= lo && d != 0.0) {
            return Some(format!(
                "x-min = {} m cannot be met at any tf: the cart starts at 0 and ends at d{}",
                sta_core::number_text(x),
                if inverted {
                    ", and an inverted pendulum's cart must first move against the direction of travel (docs/theory.md §4.7)"
                } else {
                    ""
                }
            ));
        }
    }
    if let Some(x) = choice.x_max {
        if x < hi || (inverted && x <= hi && d != 0.0) {
            return Some(format!(
                "x-max = {} m cannot be met at any tf: the cart starts at 0 and ends at d{}",
                sta_core::number_text(x),
                if inverted {
                    ", and an inverted pendulum's cart must overshoot the target (docs/theory.md §4.7)"
                } else {
                    ""
                }
            ));
        }
    }
    None
}

/// What to say when no duration up to --tf-max is feasible: the closest Θ reached, and the
/// design that ends at rest on the exact model.
pub(crate) fn no_solution_advice(
    closest: Option<(f64, f64)>,
    choice: &DesignChoice,
    spec: &PlantSpec,
) -> String {
    let mut out = String::new();
    if let Some((theta, tf)) = closest {
        out.push_str(&format!(
            "; the least Θ reached was {} deg at tf = {} s",
            num(theta),
            num(tf)
        ));
    }
    let exact = choice
        .ansatz
        .as_deref()
        .is_some_and(|a| a.starts_with("exact") || sta_design::optimal::is_optimal_name(a));
    if closest.is_some() && !exact {
        out.push_str(&format!(
            "; the exact design ends at rest on the {}: --ansatz exact",
            if spec.links() == 1 {
                "exact model"
            } else {
                "exact chain (by multiple shooting)"
            }
        ));
    }
    out
}
